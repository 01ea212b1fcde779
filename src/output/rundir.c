/* rundir.c: the run directory. A run locks DIR, writes DIR.partial and, once it is complete,
 * swaps it in: DIR -> DIR.old, DIR.partial -> DIR, DIR.old removed, so that a crash at any
 * moment leaves the old run or the new one whole (see output.h). */
#define _XOPEN_SOURCE 700 /* nftw */
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <ftw.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include "output/output.h"

static int remove_entry(const char *path, const struct stat *sb, int flag, struct FTW *ftw) {
  (void)sb; (void)flag; (void)ftw;
  return remove(path);
}

static int remove_tree(const char *path) {
  struct stat st;
  if (lstat(path, &st) != 0) return errno == ENOENT ? 0 : -1;
  return nftw(path, remove_entry, 16, FTW_DEPTH | FTW_PHYS);
}

static int exists(const char *path) {
  struct stat st;
  return lstat(path, &st) == 0;
}

static int is_empty_dir(const char *path) {
  DIR *d = opendir(path);
  if (!d) return 0;
  struct dirent *e;
  int n = 0;
  while ((e = readdir(d)))
    if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) n++;
  closedir(d);
  return n == 0;
}

static int fail(char *err, size_t errlen, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static int fail(char *err, size_t errlen, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(err, errlen, fmt, ap);
  va_end(ap);
  return -1;
}

char *output_join(const char *dir, const char *name) {
  const size_t a = strlen(dir), b = strlen(name);
  char *p = malloc(a + b + 2);
  if (p) {
    memcpy(p, dir, a);
    p[a] = '/';
    memcpy(p + a + 1, name, b + 1);
  }
  return p;
}

static char *with_suffix(const char *dir, const char *suffix) {
  const size_t a = strlen(dir), b = strlen(suffix);
  char *p = malloc(a + b + 1);
  if (p) memcpy(p, dir, a), memcpy(p + a, suffix, b + 1);
  return p;
}

/* mkdir -p for the parents of `dir`. */
static int make_parents(const char *dir) {
  char *buf = with_suffix(dir, "");
  int rc = buf ? 0 : -1;
  for (char *p = buf ? buf + 1 : NULL; rc == 0 && p && *p; p++) {
    if (*p != '/') continue;
    *p = '\0';
    if (mkdir(buf, 0777) != 0 && errno != EEXIST) rc = -1;
    *p = '/';
  }
  free(buf);
  return rc;
}

/* DIR may be replaced: absent, an empty directory or a previous run (it has a summary.json). */
static int check_target(const char *dir, char *err, size_t errlen) {
  struct stat st;
  if (lstat(dir, &st) != 0) return errno == ENOENT ? 0 : fail(err, errlen, "%s: %s", dir, strerror(errno));
  if (S_ISLNK(st.st_mode))
    return fail(err, errlen, "%s is a symbolic link%s; give the directory itself as --out", dir,
                stat(dir, &st) != 0 ? " to nothing" : "");
  if (!S_ISDIR(st.st_mode)) return fail(err, errlen, "%s exists and is not a directory; not replacing it", dir);
  char *summary = output_join(dir, "summary.json");
  const int ours = summary && access(summary, F_OK) == 0;
  free(summary);
  if (!ours && !is_empty_dir(dir))
    return fail(err, errlen, "%s exists and is not a ctbarig run directory (no summary.json); not replacing it", dir);
  return 0;
}

/* The lock file is removed when its holder ends (output_unlock), so a lock taken on a file
 * another process has just removed is taken again on the file the name holds now. */
int output_lock(const char *lock, const char *dir, const char *who, int *fd_out, char *err, size_t errlen) {
  *fd_out = -1;
  for (int tries = 0; tries < 100; tries++) {
    const int fd = open(lock, O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (fd < 0) return fail(err, errlen, "%s: cannot create the lock file: %s", lock, strerror(errno));
    if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int e = errno;
      close(fd);
      if (e == EWOULDBLOCK)
        return fail(err, errlen, "another ctbarig %s is writing %s (it holds %s); wait for it or use another --out", who,
                    dir, lock);
      return fail(err, errlen, "%s: cannot lock: %s", lock, strerror(e));
    }
    struct stat held, named;
    if (fstat(fd, &held) == 0 && stat(lock, &named) == 0 && held.st_ino == named.st_ino && held.st_dev == named.st_dev) {
      *fd_out = fd;
      return 0;
    }
    close(fd); /* removed or replaced while we waited */
  }
  return fail(err, errlen, "%s: cannot take the lock", lock);
}

void output_unlock(const char *lock, int fd) {
  if (fd < 0) return;
  unlink(lock); /* while still holding it: see output_lock */
  close(fd);
}

/* A crash between the two renames of a commit left DIR.old and no DIR: that was the previous
 * run, whole; it is put back. Beside a DIR, a DIR.old is a finished commit's leftover. */
static int recover(RunDir *rd, char *err, size_t errlen) {
  if (!exists(rd->old)) return 0;
  if (!exists(rd->dir)) {
    if (rename(rd->old, rd->dir) != 0)
      return fail(err, errlen, "%s: cannot restore the previous run: %s", rd->old, strerror(errno));
    return 0;
  }
  if (remove_tree(rd->old) != 0) return fail(err, errlen, "%s: cannot remove: %s", rd->old, strerror(errno));
  return 0;
}

int output_open(RunDir *rd, const char *dir, char *err, size_t errlen) {
  memset(rd, 0, sizeof *rd);
  rd->lock_fd = -1;
  size_t n = strlen(dir);
  while (n > 1 && dir[n - 1] == '/') n--; /* "out/run/" is the directory out/run */
  if (n == 0) return fail(err, errlen, "--out is empty");
  if (n > OUTPUT_DIR_MAX)
    return fail(err, errlen, "--out is %zu characters long, more than the %d a run directory may have", n,
                OUTPUT_DIR_MAX);
  rd->dir = with_suffix(dir, "");
  if (rd->dir) rd->dir[n] = '\0';
  rd->partial = rd->dir ? with_suffix(rd->dir, ".partial") : NULL;
  rd->old = rd->dir ? with_suffix(rd->dir, ".old") : NULL;
  rd->lock = rd->dir ? with_suffix(rd->dir, ".lock") : NULL;
  if (!rd->partial || !rd->old || !rd->lock) return fail(err, errlen, "out of memory");
  if (check_target(rd->dir, err, errlen)) return -1;
  if (make_parents(rd->dir) != 0) return fail(err, errlen, "%s: cannot create its parents: %s", rd->dir, strerror(errno));
  if (output_lock(rd->lock, rd->dir, "run", &rd->lock_fd, err, errlen) || recover(rd, err, errlen) ||
      check_target(rd->dir, err, errlen))
    return -1;
  if (remove_tree(rd->partial) != 0) /* a run that died; nobody else writes it while we hold the lock */
    return fail(err, errlen, "%s: cannot remove a stale partial run: %s", rd->partial, strerror(errno));
  if (mkdir(rd->partial, 0777) != 0) return fail(err, errlen, "%s: cannot create: %s", rd->partial, strerror(errno));
  return 0;
}

int output_commit(RunDir *rd, char *err, size_t errlen) {
  if (check_target(rd->dir, err, errlen)) return -1; /* changed by hand during the run */
  const int had = exists(rd->dir);
  if (had && rename(rd->dir, rd->old) != 0)
    return fail(err, errlen, "%s: cannot move the previous run aside: %s", rd->dir, strerror(errno));
  if (rename(rd->partial, rd->dir) != 0) {
    const int e = errno;
    if (had) rename(rd->old, rd->dir); /* put the previous run back */
    return fail(err, errlen, "%s: cannot rename to %s: %s", rd->partial, rd->dir, strerror(e));
  }
  if (had && remove_tree(rd->old) != 0)
    return fail(err, errlen, "%s: cannot remove the previous run: %s", rd->old, strerror(errno));
  return 0;
}

void output_close(RunDir *rd) {
  output_unlock(rd->lock, rd->lock_fd);
  free(rd->dir);
  free(rd->partial);
  free(rd->old);
  free(rd->lock);
  memset(rd, 0, sizeof *rd);
  rd->lock_fd = -1;
}

int output_fclose(FILE *f, const char *path, char *err, size_t errlen) {
  const int failed_before = ferror(f), e = errno; /* a write that failed earlier left its errno */
  errno = 0;
  const int failed_now = fclose(f) != 0;
  if (!failed_before && !failed_now) return 0;
  const int why = failed_now && errno ? errno : e ? e : EIO;
  return fail(err, errlen, "%s: write failed: %s", path, strerror(why));
}
