/* sandbox.h (fuzz): the scratch directory the fuzz targets' files live in, and the guard that
 * keeps the code under test from reading anything outside it.
 *
 * A fuzzed rig names files (`!include PATH`, a mesh's `file:`, a `property_file:`) that the
 * loader and the compiler open; the targets give the rig a name inside this directory, so
 * relative paths resolve there, and link with -Wl,--wrap=open,--wrap=fopen so that, while
 * armed, a read of any file whose real path (links and ".." resolved) is not in the directory
 * or in the shipped rigs/ and assets/ fails with EACCES, like an unreadable file: no fuzz
 * input reads the machine's files (src/util/file.c refuses FIFOs and devices; this also keeps
 * /etc/passwd out of libyaml and assimp, and big files out of the run). The directory holds
 * links to the files the shipped rigs include, so the seed rigs load whole. It is removed at
 * exit. */
#ifndef CTBARIG_FUZZ_SANDBOX_H
#define CTBARIG_FUZZ_SANDBOX_H

#include <stddef.h>
#include <stdint.h>

/* The directory (made on the first call). */
const char *sandbox_dir(void);
/* sandbox_dir()/name into out. */
void sandbox_path(const char *name, char *out, size_t len);
/* A new empty file sandbox_dir()/name-XXXXXX (mkstemp), removed at exit; its path into out.
 * Returns its fd. */
int sandbox_file(const char *name, char *out, size_t len);
/* Replaces the whole content of the file behind fd with the size bytes. Aborts on failure. */
void sandbox_rewrite(int fd, const uint8_t *data, size_t size);
/* While on, open and fopen for reading outside the directory, rigs/ and assets/ fail. */
void sandbox_arm(int on);
/* Aborts (a finding) unless msg is one non-empty line: every error the targets reach must be
 * the one-line "FILE:LINE:COL: what is wrong" the project promises. With CTBARIG_FUZZ_VERBOSE
 * set in the environment it also prints msg (to see what a replayed input does). */
void sandbox_check_error(const char *msg);

#endif
