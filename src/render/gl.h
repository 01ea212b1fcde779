/* gl.h: the OpenGL 3.3 core renderer in an off-screen OSMesa context (llvmpipe, no GPU, no
 * display). One context per run; each frame draws a Scene into a 4x MSAA framebuffer with a
 * depth buffer, resolves it into the OSMesa buffer and hands back its pixels. */
#ifndef CTBARIG_RENDER_GL_H
#define CTBARIG_RENDER_GL_H

#include <stddef.h>

#include "render/scene.h"

typedef struct GlContext GlContext;

/* A context for width x height frames. NULL with err when OSMesa or GL 3.3 core is missing. */
GlContext *gl_context_create(int width, int height, char *err, size_t errlen);
void gl_context_free(GlContext *g);

/* Draws the scene (triangles lit by one key light with ambient, Blinn-Phong; lines unlit)
 * on `background` (RGB 0..1). *rgba gets the frame: width x height RGBA bytes, rows from the
 * bottom up, owned by the context and valid until the next call. 0, or -1 with err. */
int gl_context_draw(GlContext *g, const Scene *s, const SceneCamera *cam, const double background[3],
                    unsigned char **rgba, char *err, size_t errlen);

#endif
