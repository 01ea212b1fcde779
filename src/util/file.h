/* file.h: reading input files safely (rig files, includes, reference CSV/JSON, meshes).
 *
 * Every file ctbarig reads as input goes through file_read (or file_check, for a file a
 * library opens itself): it must be a regular file, it is opened without blocking (a FIFO or
 * a device is refused, never waited on) and it may hold at most FILE_READ_MAX bytes. A file
 * that grows past the cap while it is read is refused too. */
#ifndef CTBARIG_UTIL_FILE_H
#define CTBARIG_UTIL_FILE_H

#include <stddef.h>

/* The largest input file: 64 MiB (a reference CSV is a few hundred kB, a mesh a few MB). Rig
 * files and their includes have a cap of their own (SPEC_FILE_MAX in spec.c). */
#define FILE_READ_MAX ((size_t)64 << 20)

/* Reads the whole regular file `path` of at most `cap` bytes (FILE_READ_MAX or less) into a new
 * NUL-terminated buffer (*buf, *len without the NUL). 0, or -1 with why (e.g. "not a regular
 * file (a FIFO)", "68157440 bytes, more than the 64 MiB this file may have", strerror) and
 * nothing allocated. */
int file_read(const char *path, size_t cap, char **buf, size_t *len, char *why, size_t whylen);

/* The checks of file_read without reading: a readable regular file of at most FILE_READ_MAX
 * bytes. 0, or -1 with why. */
int file_check(const char *path, char *why, size_t whylen);

/* A short excerpt of untrusted text for a message: at most `max` bytes of `text` (cut at a
 * UTF-8 boundary, "..." added when cut), control characters and invalid bytes as \xNN. */
const char *file_excerpt(const char *text, size_t len, size_t max, char *buf, size_t size);

#endif
