/* dl.h: a shared library's symbols at run time (dlopen, dlsym), for the parts of ctbarig that
 * map a large library only when they need it: assimp (model/mesh.c, cli/version.c), cairo
 * (output/plot.c) and the renderer module (render/gl_load.c). A library or a symbol that is
 * missing is an error with dlerror's text, never a crash. */
#ifndef CTBARIG_UTIL_DL_H
#define CTBARIG_UTIL_DL_H

#include <stddef.h>

/* A symbol to look up and where its address goes: `to` points at a function pointer or an
 * object pointer (POSIX makes dlsym's object pointer a function pointer; it is copied as bytes). */
typedef struct {
  const char *name;
  void *to;
} DlSymbol;

/* dlopen(lib, flags): the handle, or NULL with err = dlerror's text ("LIB: cannot open shared
 * object file: ..."). */
void *dl_open(const char *lib, int flags, char *err, size_t errlen);

/* Each sym[i].name of h into *sym[i].to. 0, or -1 with err = dlerror's text for the first one
 * missing ("LIB: undefined symbol: NAME") and every *sym[i].to NULL. */
int dl_symbols(void *h, const DlSymbol *sym, int n, char *err, size_t errlen);

/* dl_open and dl_symbols: the handle (the library stays loaded until dlclose), or NULL with
 * err = dlerror's text, the library closed and every *sym[i].to NULL. */
void *dl_load(const char *lib, int flags, const DlSymbol *sym, int n, char *err, size_t errlen);

#endif
