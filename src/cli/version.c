/* version.c (cli): `ctbarig --version`: the project's version and the git revision it was
 * configured from (CMake, at configure time), and the libraries': Bullet and OSMesa as built
 * against (pkg-config at configure time; OSMesa is in the GL module, loaded for --frames
 * only, so it is not loaded here), PLplot as linked (plgver), assimp as loaded just to ask
 * (aiGetVersion*: the library meshes are read with, found under the same name). */
#include <dlfcn.h>
#include <stdio.h>
#include <unistd.h>

#include <plplot.h>

#include "cli/cli.h"
#include "render/gl.h"
#include "util/dl.h"

#ifndef CTBARIG_VERSION
#define CTBARIG_VERSION "unknown"
#endif
#ifndef CTBARIG_GIT_REVISION
#define CTBARIG_GIT_REVISION "unknown"
#endif
#ifndef CTBARIG_BULLET_VERSION
#define CTBARIG_BULLET_VERSION "unknown"
#endif
#ifndef CTBARIG_OSMESA_VERSION
#define CTBARIG_OSMESA_VERSION "unknown"
#endif
#ifndef CTBARIG_ASSIMP_SONAME
#define CTBARIG_ASSIMP_SONAME "libassimp.so"
#endif

/* assimp's version by loading it (and unloading it): "5.2.4", or why not (dlerror's text). */
static void assimp_version(char *buf, size_t len) {
  char why[512];
  void *lib = dl_open(CTBARIG_ASSIMP_SONAME, RTLD_LAZY | RTLD_LOCAL, why, sizeof why);
  if (!lib) {
    snprintf(buf, len, "not found (%s): rigs with meshes cannot run", why);
    return;
  }
  unsigned (*major)(void), (*minor)(void), (*patch)(void);
  const DlSymbol sym[] = {{"aiGetVersionMajor", &major}, {"aiGetVersionMinor", &minor}, {"aiGetVersionPatch", &patch}};
  if (dl_symbols(lib, sym, 3, why, sizeof why) == 0)
    snprintf(buf, len, "%u.%u.%u (%s)", major(), minor(), patch(), CTBARIG_ASSIMP_SONAME);
  else
    snprintf(buf, len, "%s has no aiGetVersion* (%s)", CTBARIG_ASSIMP_SONAME, why);
  dlclose(lib);
}

int cli_version(void) {
  char plplot[80] = "", assimp[800];
  plgver(plplot);
  assimp_version(assimp, sizeof assimp);
  const char *module = gl_module_path();
  printf("ctbarig %s (git %s)\n", CTBARIG_VERSION, CTBARIG_GIT_REVISION);
  printf("Bullet %s (double precision, built against)\n", CTBARIG_BULLET_VERSION);
  printf("PLplot %s\n", plplot);
  printf("assimp %s\n", assimp);
  printf("OSMesa %s (built against; in the GL module %s, %s, loaded for --frames only)\n", CTBARIG_OSMESA_VERSION,
         module, access(module, R_OK) == 0 ? "present" : "MISSING");
  return 0;
}
