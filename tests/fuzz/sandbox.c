/* sandbox.c (fuzz): the fuzz targets' scratch directory and read guard (see sandbox.h). */
#include "sandbox.h"

#include <errno.h>
#include <fcntl.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* What -Wl,--wrap=open,--wrap=fopen redirect to (the linker defines the __real_ ones). */
int __real_open(const char *path, int flags, ...);
FILE *__real_fopen(const char *path, const char *mode);
int __wrap_open(const char *path, int flags, ...);
FILE *__wrap_fopen(const char *path, const char *mode);

#define MAX_MADE 16

static char dir[256];
static size_t dirlen;
static char made[MAX_MADE][320]; /* files and links to remove at exit */
static int nmade;
static int armed;

static void remove_all(void) {
  while (nmade > 0) unlink(made[--nmade]);
  if (dirlen) rmdir(dir);
}

static void die(const char *what) {
  perror(what);
  abort();
}

static void remember(const char *path) {
  if (nmade == MAX_MADE) die("sandbox: too many files");
  snprintf(made[nmade++], sizeof made[0], "%s", path);
}

/* The files the shipped rigs include (the rigs in rigs/, and rigs/models/torsion_beam.yaml, a seed
 * of its own), links to rigs/ under the names they include them by. */
static void link_includes(void) {
  static const char *const names[][2] = {{"ctba_reference.yaml", "ctba_reference.yaml"},
                                         {"models", "models"},
                                         {"torsion_beam_profiles.yaml", "models/torsion_beam_profiles.yaml"}};
  for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
    char from[512], to[320];
    snprintf(from, sizeof from, "%s/rigs/%s", CTBARIG_SOURCE_DIR, names[i][1]);
    sandbox_path(names[i][0], to, sizeof to);
    if (symlink(from, to)) die(to);
    remember(to);
  }
}

const char *sandbox_dir(void) {
  if (dirlen) return dir;
  const char *tmp = getenv("TMPDIR");
  snprintf(dir, sizeof dir, "%s/ctbarig-fuzz-XXXXXX", tmp && *tmp ? tmp : "/tmp");
  if (!mkdtemp(dir)) die("sandbox: mkdtemp");
  dirlen = strlen(dir);
  atexit(remove_all);
  link_includes();
  return dir;
}

void sandbox_path(const char *name, char *out, size_t len) {
  snprintf(out, len, "%s/%s", sandbox_dir(), name);
}

int sandbox_file(const char *name, char *out, size_t len) {
  char tmpl[320];
  snprintf(tmpl, sizeof tmpl, "%s/%s-XXXXXX", sandbox_dir(), name);
  const int fd = mkstemp(tmpl);
  if (fd < 0) die("sandbox: mkstemp");
  remember(tmpl);
  snprintf(out, len, "%s", tmpl);
  return fd;
}

/* Over the old content, then cut to size (truncating to 0 first costs the page cache more). */
void sandbox_rewrite(int fd, const uint8_t *data, size_t size) {
  size_t done = 0;
  while (done < size) {
    const ssize_t n = pwrite(fd, data + done, size - done, (off_t)done);
    if (n <= 0) die("sandbox: pwrite");
    done += (size_t)n;
  }
  if (ftruncate(fd, (off_t)size)) die("sandbox: ftruncate");
}

void sandbox_arm(int on) { armed = on; }

/* The real paths reads may reach: the directory and the shipped rigs and assets (its links
 * point there, and the shipped models name their property files as ../../assets/...). */
static char roots[3][4096];

static void resolve_roots(void) {
  static const char *const shipped[] = {CTBARIG_SOURCE_DIR "/rigs", CTBARIG_SOURCE_DIR "/assets"};
  if (!realpath(sandbox_dir(), roots[0])) die("sandbox: realpath");
  for (int i = 0; i < 2; i++)
    if (!realpath(shipped[i], roots[i + 1])) die(shipped[i]);
}

/* 1 when path, resolved (symbolic links, ".."), is under one of the roots; else 0 with errno:
 * EACCES, or realpath's (ENOENT for a missing file, as open would say). */
static int allowed(const char *path) {
  char real[4096];
  if (!roots[0][0]) resolve_roots();
  if (!realpath(path, real)) return 0;
  for (int i = 0; i < 3; i++) {
    const size_t n = strlen(roots[i]);
    if (strncmp(real, roots[i], n) == 0 && (real[n] == '/' || real[n] == '\0')) return 1;
  }
  errno = EACCES;
  return 0;
}

/* Only reads are refused: the code under test writes nothing here, and libFuzzer writes its
 * crash reproducers from inside the armed call. */
int __wrap_open(const char *path, int flags, ...) {
  mode_t mode = 0;
  if (flags & O_CREAT) {
    va_list ap;
    va_start(ap, flags);
    mode = (mode_t)va_arg(ap, int);
    va_end(ap);
  }
  if (armed && (flags & O_ACCMODE) == O_RDONLY && !allowed(path)) return -1;
  return __real_open(path, flags, mode);
}

FILE *__wrap_fopen(const char *path, const char *mode) {
  if (armed && mode[0] == 'r' && !allowed(path)) return NULL;
  return __real_fopen(path, mode);
}

void sandbox_check_error(const char *msg) {
  static int verbose = -1;
  if (verbose < 0) verbose = getenv("CTBARIG_FUZZ_VERBOSE") != NULL;
  if (verbose) fprintf(stderr, "fuzz: error: %s\n", msg);
  if (!msg[0] || strchr(msg, '\n')) {
    fprintf(stderr, "fuzz: the error is not one non-empty line: \"%s\"\n", msg);
    abort();
  }
}
