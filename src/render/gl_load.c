/* gl_load.c: gl.h's functions for the rest of ctbarig, forwarded to the renderer module (gl.c,
 * built as a shared module with OSMesa), which is loaded with dlopen on the first context.
 * The module stays loaded until the process ends (Mesa is not made to be unloaded); loading
 * is done by the thread that makes the contexts (render.c: the main thread). */
#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>

#include "render/gl.h"
#include "util/dl.h"

#ifndef CTBARIG_GL_MODULE
#error "CTBARIG_GL_MODULE (the path of the built renderer module) is set by CMakeLists.txt"
#endif

static const GlModule *module;

const char *gl_module_path(void) {
  const char *env = getenv("CTBARIG_GL_MODULE");
  return env && *env ? env : CTBARIG_GL_MODULE;
}

/* The module's table, loaded once. NULL with err. */
static const GlModule *load(char *err, size_t errlen) {
  if (module) return module;
  const char *path = gl_module_path();
  char why[1024];
  void *h = dl_open(path, RTLD_NOW | RTLD_LOCAL, why, sizeof why);
  if (!h) {
    snprintf(err, errlen, "--frames needs the renderer module, which cannot be loaded: %.900s", why);
    return NULL;
  }
  const GlModule *m = NULL;
  const DlSymbol sym = {GL_MODULE_SYMBOL, &m};
  if (dl_symbols(h, &sym, 1, why, sizeof why) || m->abi != GL_MODULE_ABI || m->scene_size != sizeof(Scene) ||
      m->camera_size != sizeof(SceneCamera) || m->vertex_size != sizeof(SceneVertex)) {
    snprintf(err, errlen, "%.900s is not this build's renderer module (%.900s): rebuild ctbarig", path,
             m ? "another version" : why);
    dlclose(h);
    return NULL;
  }
  return module = m;
}

GlContext *gl_context_create(int width, int height, char *err, size_t errlen) {
  const GlModule *m = load(err, errlen);
  return m ? m->create(width, height, err, errlen) : NULL;
}

void gl_context_free(GlContext *g) {
  if (g) module->destroy(g); /* a context exists only once the module is loaded */
}

int gl_context_draw(GlContext *g, const Scene *s, const SceneCamera *cam, const double background[3],
                    unsigned char **rgba, char *err, size_t errlen) {
  return module->draw(g, s, cam, background, rgba, err, errlen);
}
