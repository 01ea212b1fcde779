/* rundir.c: the run directory is written as DIR.partial and renamed when complete. */
#define _XOPEN_SOURCE 700 /* nftw */
#include <dirent.h>
#include <errno.h>
#include <ftw.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "output/output.h"

static int remove_entry(const char *path, const struct stat *sb, int flag, struct FTW *ftw) {
  (void)sb; (void)flag; (void)ftw;
  return remove(path);
}

static int remove_tree(const char *path) {
  return nftw(path, remove_entry, 16, FTW_DEPTH | FTW_PHYS);
}

static int is_dir(const char *path) {
  struct stat st;
  return stat(path, &st) == 0 && S_ISDIR(st.st_mode);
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

/* mkdir -p for the parents of `dir`. */
static int make_parents(const char *dir) {
  char buf[1024];
  snprintf(buf, sizeof buf, "%s", dir);
  for (char *p = buf + 1; *p; p++) {
    if (*p != '/') continue;
    *p = '\0';
    if (mkdir(buf, 0777) != 0 && errno != EEXIST) return -1;
    *p = '/';
  }
  return 0;
}

int output_begin(const char *dir, char *partial, size_t len, char *err, size_t errlen) {
  if (snprintf(partial, len, "%s.partial", dir) >= (int)len) {
    snprintf(err, errlen, "%s: output path too long", dir);
    return -1;
  }
  if (is_dir(partial) && remove_tree(partial) != 0) {
    snprintf(err, errlen, "%s: cannot remove a stale partial run: %s", partial, strerror(errno));
    return -1;
  }
  if (make_parents(partial) != 0 || mkdir(partial, 0777) != 0) {
    snprintf(err, errlen, "%s: cannot create: %s", partial, strerror(errno));
    return -1;
  }
  return 0;
}

int output_commit(const char *dir, const char *partial, char *err, size_t errlen) {
  if (is_dir(dir)) {
    char summary[1100];
    snprintf(summary, sizeof summary, "%s/summary.json", dir);
    if (access(summary, F_OK) != 0 && !is_empty_dir(dir)) {
      snprintf(err, errlen, "%s exists and is not a ctbarig run directory; not replacing it", dir);
      return -1;
    }
    if (remove_tree(dir) != 0) {
      snprintf(err, errlen, "%s: cannot remove the previous run: %s", dir, strerror(errno));
      return -1;
    }
  }
  if (rename(partial, dir) != 0) {
    snprintf(err, errlen, "%s: cannot rename to %s: %s", partial, dir, strerror(errno));
    return -1;
  }
  return 0;
}
