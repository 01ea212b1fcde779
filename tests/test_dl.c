/* test_dl.c: util/dl.c, the one dlopen/dlsym wrapper (assimp, cairo, the renderer module):
 *  - a library that is not there, or a symbol it does not have, is an error with dlerror's
 *    text and every pointer asked for NULL, never a crash;
 *  - the symbols found are the library's own (libm's cos gives cos);
 *  - the renderer module's loader says which of the two went wrong. */
#define _POSIX_C_SOURCE 200809L
#include <dlfcn.h>
#include <math.h>
#include <stdlib.h>

#include "check.h"
#include "render/gl.h"
#include "util/dl.h"

static void test_missing_library(void) {
  char err[512] = "";
  double (*fn)(double) = cos;
  const DlSymbol sym = {"cos", &fn};
  CHECK(dl_load("libctbarig_no_such_library.so.1", RTLD_NOW | RTLD_LOCAL, &sym, 1, err, sizeof err) == NULL);
  CHECK_STR_CONTAINS(err, "libctbarig_no_such_library.so.1: cannot open shared object file");
  CHECK(fn == NULL);
  printf("missing library: %s\n", err);
}

static void test_symbols(void) {
  char err[512] = "";
  double (*c)(double) = NULL, (*s)(double) = NULL;
  const DlSymbol sym[] = {{"cos", &c}, {"sin", &s}};
  void *h = dl_load("libm.so.6", RTLD_NOW | RTLD_LOCAL, sym, 2, err, sizeof err);
  CHECK(h != NULL && c != NULL && s != NULL);
  if (h && c && s) {
    CHECK(c(0.5) == cos(0.5)); /* the same libm the test links */
    CHECK(s(0.5) == sin(0.5));
    dlclose(h);
  }
  /* one symbol missing: the library closed, none of the pointers set (cos included) */
  const DlSymbol bad[] = {{"cos", &c}, {"ctbarig_no_such_symbol", &s}};
  CHECK(dl_load("libm.so.6", RTLD_NOW | RTLD_LOCAL, bad, 2, err, sizeof err) == NULL);
  CHECK_STR_CONTAINS(err, "undefined symbol: ctbarig_no_such_symbol");
  CHECK(c == NULL && s == NULL);
  printf("missing symbol: %s\n", err);
}

/* The renderer module's loader through dl.c: a path with no library, then a library without
 * the module's table. */
static void test_renderer_module(void) {
  char err[2048] = "";
  setenv("CTBARIG_GL_MODULE", "/nonexistent/ctbarig_gl.so", 1);
  CHECK(gl_context_create(64, 64, err, sizeof err) == NULL);
  CHECK_STR_CONTAINS(err, "--frames needs the renderer module, which cannot be loaded: /nonexistent/ctbarig_gl.so: "
                          "cannot open shared object file");
  setenv("CTBARIG_GL_MODULE", "libm.so.6", 1);
  CHECK(gl_context_create(64, 64, err, sizeof err) == NULL);
  CHECK_STR_CONTAINS(err, "libm.so.6 is not this build's renderer module (");
  CHECK_STR_CONTAINS(err, "undefined symbol: " GL_MODULE_SYMBOL "): rebuild ctbarig");
  printf("renderer module: %s\n", err);
  unsetenv("CTBARIG_GL_MODULE");
}

int main(void) {
  test_missing_library();
  test_symbols();
  test_renderer_module();
  return check_report("test_dl");
}
