/* render.h: the frames of a run (`ctbarig run --frames`): model + state -> scene (scene.c,
 * GL-free) -> OpenGL in OSMesa (gl.c) -> caption and legend (overlay in render.c, font.c)
 * -> DIR/frame_000001.png ... (png.c). Settings: Model.render (the rig's `render:` block). */
#ifndef CTBARIG_RENDER_RENDER_H
#define CTBARIG_RENDER_RENDER_H

#include <stddef.h>

#include "channels/channels.h"
#include "model/model.h"
#include "render/scene.h"
#include "sim/sim.h"

typedef struct Renderer Renderer;

/* A renderer for the model, writing into dir (created if missing; NULL: render_image only).
 * The camera and the floor are fixed from the design pose. NULL with err. */
Renderer *render_create(const Model *m, const char *dir, char *err, size_t errlen);
void render_free(Renderer *r);

/* The frame of the state just recorded (the last row of ch gives the caption), when it is
 * due (Model.render.fps): recorded (the bodies' poses, the caption, the contact sheet's label:
 * the test's input, the channel after "time", e.g. travel_input, and the time), to be drawn by
 * render_flush, once the twist colour range of the whole run is known. 0, or -1 with err.
 * Its signature is a ScenarioFrame's (scenario.h). */
int render_frame(void *renderer, const SimData *d, const Channels *ch, char *err, size_t errlen);

/* Draws every recorded frame not drawn yet into dir/frame_NNNNNN.png (numbered from 1), the
 * beam twist coloured on one range for all of them (scene_twist_scale of the largest extent
 * recorded, unless render_fix_twist_range set one), each PNG compressed by the writer thread
 * while the next is drawn; then waits until every frame is on disk (all of it counts in
 * render_seconds). 0, or -1 with the first failed frame's file and reason. */
int render_flush(Renderer *r, char *err, size_t errlen);

/* After the last frame: render_flush, then dir/contact_sheet.png of up to six key frames
 * (sheet.h: the first, the last, the main channel's extremes, then evenly between), each with
 * a label strip under it: frame number, the test's input and simulated time. Nothing without
 * frames. 0, or -1 with err. */
int render_finish(Renderer *r, char *err, size_t errlen);

/* The twist colour range (rad) every frame is drawn with: 0 until render_flush (or
 * render_fix_twist_range) fixes it, before which each render_image has its own. */
double render_twist_range(const Renderer *r);
void render_fix_twist_range(Renderer *r, double range);

/* Draws the bodies at `pose` with the caption of time t and the last row of ch (may be NULL)
 * into memory: *rgba is width x height RGBA, rows bottom-up, valid until the next call. */
int render_image(Renderer *r, const Pose *pose, double t, const Channels *ch, const unsigned char **rgba, char *err,
                 size_t errlen);

/* What the camera of the run is (for projecting points onto frames). */
const SceneCamera *render_camera(const Renderer *r);

/* Frames drawn so far, and the wall time (s) the run spent on them: drawing, reading, handing
 * the pixels to the writer (and waiting for it when it is behind), render_flush. */
int render_count(const Renderer *r);
double render_seconds(const Renderer *r);

#endif
