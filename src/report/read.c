/* read.c (report): the run's and study's files as the reports read them (see read.h). */
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "report/read.h"
#include "output/output.h"
#include "util/file.h"

json_t *report_read_json(const char *dir, const char *name, char *err, size_t errlen) {
  char *path = output_join(dir, name), *buf = NULL, why[256];
  size_t len = 0;
  json_t *j = NULL;
  if (!path) {
    snprintf(err, errlen, "%s/%s: out of memory", dir, name);
    return NULL;
  }
  if (file_read(path, FILE_READ_MAX, &buf, &len, why, sizeof why)) {
    snprintf(err, errlen, "%s: %s", path, why);
  } else {
    json_error_t je;
    j = json_loadb(buf, len, 0, &je);
    if (!j) snprintf(err, errlen, "%s:%d:%d: %s", path, je.line, je.column, je.text);
    else if (!json_is_object(j)) snprintf(err, errlen, "%s: not a JSON object", path), json_decref(j), j = NULL;
  }
  free(buf);
  free(path);
  return j;
}

const char *report_jstr(json_t *o, const char *key) {
  const char *s = json_string_value(json_object_get(o, key));
  return s ? s : "";
}

double report_jnum(json_t *o, const char *key) {
  json_t *v = json_object_get(o, key);
  return json_is_number(v) ? json_number_value(v) : NAN;
}

int report_exists(const char *dir, const char *name) {
  char *path = output_join(dir, name);
  struct stat st;
  const int yes = path && stat(path, &st) == 0;
  free(path);
  return yes;
}

static int by_name(const void *a, const void *b) { return strcmp(*(char *const *)a, *(char *const *)b); }

int report_list(const char *dir, const char *prefix, const char *suffix, char ***names) {
  *names = NULL;
  DIR *d = opendir(dir);
  if (!d) return 0;
  int n = 0, cap = 0;
  struct dirent *e;
  const size_t ls = strlen(suffix), lp = prefix ? strlen(prefix) : 0;
  while ((e = readdir(d))) {
    const size_t len = strlen(e->d_name);
    if (len < ls + lp || strcmp(e->d_name + len - ls, suffix) || (prefix && strncmp(e->d_name, prefix, lp))) continue;
    if (n == cap) {
      cap = cap ? 2 * cap : 16;
      char **grown = realloc(*names, (size_t)cap * sizeof *grown);
      if (!grown) break;
      *names = grown;
    }
    if (!((*names)[n] = strdup(e->d_name))) break;
    n++;
  }
  closedir(d);
  if (n > 1) qsort(*names, (size_t)n, sizeof **names, by_name);
  return n;
}

void report_list_free(char **names, int n) {
  for (int i = 0; i < n; i++) free(names[i]);
  free(names);
}
