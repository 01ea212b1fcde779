/* version.c (cli): `ctbarig --version`: the project's version and the git revision it was
 * configured from (CMake, at configure time), and the libraries': Bullet and OSMesa as built
 * against (pkg-config at configure time; OSMesa is in the GL module, loaded for --frames
 * only, so it is not loaded here), PLplot as linked (plgver), assimp as loaded just to ask
 * (aiGetVersion*: the library meshes are read with, found under the same name). */
#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

#include <plplot.h>

#include "cli/cli.h"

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
#ifndef CTBARIG_GL_MODULE
#define CTBARIG_GL_MODULE "ctbarig_gl.so"
#endif
#ifndef CTBARIG_ASSIMP_SONAME
#define CTBARIG_ASSIMP_SONAME "libassimp.so"
#endif

/* assimp's version by loading it (and unloading it): "5.2.4", or why not. */
static void assimp_version(char *buf, size_t len) {
  void *lib = dlopen(CTBARIG_ASSIMP_SONAME, RTLD_LAZY | RTLD_LOCAL);
  if (!lib) {
    snprintf(buf, len, "not found (%s): rigs with meshes cannot run", CTBARIG_ASSIMP_SONAME);
    return;
  }
  unsigned (*major)(void), (*minor)(void), (*patch)(void);
  *(void **)&major = dlsym(lib, "aiGetVersionMajor");
  *(void **)&minor = dlsym(lib, "aiGetVersionMinor");
  *(void **)&patch = dlsym(lib, "aiGetVersionPatch");
  if (major && minor && patch) snprintf(buf, len, "%u.%u.%u (%s)", major(), minor(), patch(), CTBARIG_ASSIMP_SONAME);
  else snprintf(buf, len, "%s has no aiGetVersion*", CTBARIG_ASSIMP_SONAME);
  dlclose(lib);
}

int cli_version(void) {
  char plplot[80] = "", assimp[200];
  plgver(plplot);
  assimp_version(assimp, sizeof assimp);
  const char *module = getenv("CTBARIG_GL_MODULE");
  if (!module || !*module) module = CTBARIG_GL_MODULE;
  printf("ctbarig %s (git %s)\n", CTBARIG_VERSION, CTBARIG_GIT_REVISION);
  printf("Bullet %s (double precision, built against)\n", CTBARIG_BULLET_VERSION);
  printf("PLplot %s\n", plplot);
  printf("assimp %s\n", assimp);
  printf("OSMesa %s (built against; in the GL module %s, %s, loaded for --frames only)\n", CTBARIG_OSMESA_VERSION,
         module, access(module, R_OK) == 0 ? "present" : "MISSING");
  return 0;
}
