/* gl.h: the OpenGL 3.3 core renderer in an off-screen OSMesa context (llvmpipe, no GPU, no
 * display). One context per run; each frame draws a Scene into a 4x MSAA framebuffer with a
 * depth buffer, resolves it into the OSMesa buffer and hands back its pixels.
 *
 * The renderer (gl.c) is a shared module of its own, the one part of ctbarig linked with
 * OSMesa (and through it LLVM): gl_load.c loads it with dlopen when the first context is
 * made, so a run without --frames never maps them (they cost ~60 ms of start-up). */
#ifndef CTBARIG_RENDER_GL_H
#define CTBARIG_RENDER_GL_H

#include <stddef.h>

#include "render/scene.h"

typedef struct GlContext GlContext;

/* A context for width x height frames. NULL with err when the renderer module cannot be
 * loaded (its path in the message), or OSMesa or GL 3.3 core is missing. */
GlContext *gl_context_create(int width, int height, char *err, size_t errlen);
void gl_context_free(GlContext *g);

/* Draws the scene (triangles lit by one key light with ambient, Blinn-Phong; lines unlit)
 * on `background` (RGB 0..1). *rgba gets the frame: width x height RGBA bytes, rows from the
 * bottom up, owned by the context and valid until the next call. 0, or -1 with err. */
int gl_context_draw(GlContext *g, const Scene *s, const SceneCamera *cam, const double background[3],
                    unsigned char **rgba, char *err, size_t errlen);

/* --- the module's interface --------------------------------------------------------------
 * The module exports one symbol, GL_MODULE_SYMBOL, a GlModule. The loader refuses a module
 * built against other versions of these declarations (abi, and the sizes of what is passed). */
#define GL_MODULE_SYMBOL "ctbarig_gl_module"
#define GL_MODULE_ABI 1

typedef struct {
  int abi;                              /* GL_MODULE_ABI */
  size_t scene_size, camera_size, vertex_size; /* sizeof Scene, SceneCamera, SceneVertex */
  GlContext *(*create)(int width, int height, char *err, size_t errlen);
  void (*destroy)(GlContext *g);
  int (*draw)(GlContext *g, const Scene *s, const SceneCamera *cam, const double background[3], unsigned char **rgba,
              char *err, size_t errlen);
} GlModule;

/* Where the module is: $CTBARIG_GL_MODULE if set, else the path it was built at. */
const char *gl_module_path(void);

#endif
