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
 * due (Model.render.fps): drawn, and queued to be written to dir/frame_NNNNNN.png (numbered
 * from 1) by the writer thread. 0, or -1 with err (also when an earlier frame could not be
 * written: its file and the reason). Its signature is a ScenarioFrame's (scenario.h). */
int render_frame(void *renderer, const SimData *d, const Channels *ch, char *err, size_t errlen);

/* Waits until every queued frame is on disk (the wait counts in render_seconds). 0, or -1
 * with the first failed frame's file and reason. */
int render_flush(Renderer *r, char *err, size_t errlen);

/* After the last frame: render_flush, then dir/contact_sheet.png of up to six key frames
 * (sheet.h: the first, the last, the main channel's extremes, then evenly between), labelled
 * with their simulated time. Nothing without frames. 0, or -1 with err. */
int render_finish(Renderer *r, char *err, size_t errlen);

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
