/* files.h: reading and writing whole files, for the tests that drive the binary. */
#ifndef CTBARIG_TESTS_FILES_H
#define CTBARIG_TESTS_FILES_H

#include <stdio.h>
#include <stdlib.h>

/* The file's bytes, NUL-terminated (malloc'd), or NULL if it cannot be read. */
static inline char *read_file(const char *path) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  fseek(f, 0, SEEK_END);
  const long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  char *b = malloc((size_t)(n < 0 ? 0 : n) + 1);
  if (b) b[fread(b, 1, (size_t)(n < 0 ? 0 : n), f)] = '\0';
  fclose(f);
  return b;
}

static inline void write_file(const char *path, const char *text) {
  FILE *f = fopen(path, "wb");
  if (!f) return;
  fputs(text, f);
  fclose(f);
}

#endif
