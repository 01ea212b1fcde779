/* dl.c: a shared library's symbols at run time (see dl.h). */
#include "util/dl.h"

#include <dlfcn.h>
#include <stdio.h>
#include <string.h>

_Static_assert(sizeof(void *) == sizeof(void (*)(void)), "function pointers are data pointers (POSIX)");

/* err = dlerror's text, or `otherwise` when it has none. */
static void dl_error(char *err, size_t errlen, const char *otherwise) {
  const char *why = dlerror();
  snprintf(err, errlen, "%s", why ? why : otherwise);
}

void *dl_open(const char *lib, int flags, char *err, size_t errlen) {
  dlerror(); /* clear an earlier error */
  void *h = dlopen(lib, flags);
  if (!h) dl_error(err, errlen, lib);
  return h;
}

/* *to = p, copied as the bytes of a pointer. */
static void set_pointer(void *to, void *p) {
  memcpy(to, &p, sizeof p);
}

/* Every *sym[i].to NULL. */
static void clear(const DlSymbol *sym, int n) {
  for (int i = 0; i < n; i++) set_pointer(sym[i].to, NULL);
}

int dl_symbols(void *h, const DlSymbol *sym, int n, char *err, size_t errlen) {
  for (int i = 0; i < n; i++) {
    dlerror();
    void *p = dlsym(h, sym[i].name);
    if (!p) {
      char why[160];
      snprintf(why, sizeof why, "%s is NULL", sym[i].name);
      dl_error(err, errlen, why);
      clear(sym, n);
      return -1;
    }
    set_pointer(sym[i].to, p);
  }
  return 0;
}

void *dl_load(const char *lib, int flags, const DlSymbol *sym, int n, char *err, size_t errlen) {
  void *h = dl_open(lib, flags, err, errlen);
  if (h && dl_symbols(h, sym, n, err, errlen) == 0) return h;
  if (h) dlclose(h);
  clear(sym, n);
  return NULL;
}
