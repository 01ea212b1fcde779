/* read.c (report): the run's and study's files as the reports read them (see read.h). */
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <csv.h>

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

/* libcsv's callbacks: a field, the end of a row. */
typedef struct {
  ReportCsv *t;
  int cap_rows, cap_cells, failed;
} CsvBuild;

static void csv_field(void *data, size_t len, void *user) {
  CsvBuild *b = user;
  ReportCsv *t = b->t;
  if (b->failed) return;
  if (b->cap_cells < 0) { /* the first field of a new row */
    if (t->nrow == b->cap_rows) {
      const int cap = b->cap_rows ? 2 * b->cap_rows : 64;
      int *nc = realloc(t->ncell, (size_t)cap * sizeof *nc);
      if (nc) t->ncell = nc;
      char ***c = nc ? realloc(t->cell, (size_t)cap * sizeof *c) : NULL;
      if (!c) {
        b->failed = 1;
        return;
      }
      t->cell = c;
      b->cap_rows = cap;
    }
    t->ncell[t->nrow] = 0;
    t->cell[t->nrow] = NULL;
    t->nrow++;
    b->cap_cells = 0;
  }
  const int r = t->nrow - 1;
  if (t->ncell[r] == b->cap_cells) {
    const int cap = b->cap_cells ? 2 * b->cap_cells : 16;
    char **c = realloc(t->cell[r], (size_t)cap * sizeof *c);
    if (!c) {
      b->failed = 1;
      return;
    }
    t->cell[r] = c;
    b->cap_cells = cap;
  }
  char *v = malloc(len + 1);
  if (!v) {
    b->failed = 1;
    return;
  }
  if (len) memcpy(v, data, len);
  v[len] = '\0';
  t->cell[r][t->ncell[r]++] = v;
}

static void csv_row(int c, void *user) {
  (void)c;
  CsvBuild *b = user;
  b->cap_cells = -1; /* the next field starts a row */
}

int report_read_csv(const char *dir, const char *name, ReportCsv *t, char *err, size_t errlen) {
  memset(t, 0, sizeof *t);
  char *path = output_join(dir, name), *buf = NULL, why[256];
  size_t len = 0;
  if (!path || file_read(path, FILE_READ_MAX, &buf, &len, why, sizeof why)) {
    snprintf(err, errlen, "%s/%s: %s", dir, name, path ? why : "out of memory");
    free(path);
    return -1;
  }
  struct csv_parser p;
  CsvBuild b = {t, 0, -1, 0};
  int rc = csv_init(&p, CSV_STRICT | CSV_STRICT_FINI | CSV_APPEND_NULL) ? -1 : 0; /* ctbarig quotes as RFC 4180 does */
  if (rc == 0 && (csv_parse(&p, buf, len, csv_field, csv_row, &b) != len || csv_fini(&p, csv_field, csv_row, &b) || b.failed))
    rc = -1;
  if (rc) snprintf(err, errlen, "%s: %s", path, b.failed ? "out of memory" : csv_strerror(csv_error(&p)));
  csv_free(&p);
  free(buf);
  free(path);
  if (rc) report_csv_free(t);
  return rc;
}

void report_csv_free(ReportCsv *t) {
  for (int r = 0; r < t->nrow; r++) {
    for (int i = 0; i < t->ncell[r]; i++) free(t->cell[r][i]);
    free(t->cell[r]);
  }
  free(t->cell);
  free(t->ncell);
  memset(t, 0, sizeof *t);
}

int report_csv_column(const ReportCsv *t, const char *name) {
  for (int i = 0; t->nrow > 0 && i < t->ncell[0]; i++)
    if (!strcmp(t->cell[0][i], name)) return i;
  return -1;
}

const char *report_csv_cell(const ReportCsv *t, int row, int col) {
  return row >= 0 && row < t->nrow && col >= 0 && col < t->ncell[row] ? t->cell[row][col] : "";
}
