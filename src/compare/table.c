/* table.c (compare): reading CSV tables with a header (see table.h). */
#include "compare/table.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "util/file.h"
#include "util/number.h"

static char *trim(char *s) {
  while (isspace((unsigned char)*s)) s++;
  char *e = s + strlen(s);
  while (e > s && isspace((unsigned char)e[-1])) *--e = '\0';
  return s;
}

/* "name [unit]" or "name (unit)" or "name". */
static int header_cell(char *cell, CmpColumn *c) {
  char *s = trim(cell);
  char *open = strpbrk(s, "[(");
  c->unit[0] = '\0';
  if (open) {
    const char close = *open == '[' ? ']' : ')';
    char *end = strchr(open, close);
    if (!end) return -1;
    *end = '\0';
    snprintf(c->unit, sizeof c->unit, "%s", trim(open + 1));
    *open = '\0';
  }
  s = trim(s);
  if (!*s || strlen(s) >= CMP_NAME) return -1;
  snprintf(c->name, sizeof c->name, "%s", s);
  return 0;
}

static int fail(char *err, size_t errlen, const char *path, int line, int col, const char *msg) {
  snprintf(err, errlen, "%s:%d:%d: %s", path, line, col, msg);
  return -1;
}

int cmp_table_read(const char *path, CmpTable *t, char *err, size_t errlen) {
  memset(t, 0, sizeof *t);
  char *text, why[128];
  size_t len;
  if (file_read(path, FILE_READ_MAX, &text, &len, why, sizeof why)) {
    snprintf(err, errlen, "%s: cannot read: %s", path, why);
    return -1;
  }
  size_t rows_cap = 0;
  int lineno = 0, rc = 0;
  for (char *line = text, *next; rc == 0 && line < text + len; line = next) {
    char *nl = memchr(line, '\n', (size_t)(text + len - line));
    next = nl ? nl + 1 : text + len;
    if (nl) *nl = '\0';
    lineno++;
    if (strlen(line) != (size_t)((nl ? nl : text + len) - line)) {
      rc = fail(err, errlen, path, lineno, (int)strlen(line) + 1, "a NUL byte: not a text table");
      break;
    }
    char *s = trim(line);
    if (!*s || *s == '#') continue;
    if (t->ncol == 0) { /* the header */
      int n = 1;
      for (char *p = s; *p; p++) n += *p == ',';
      t->col = calloc((size_t)n, sizeof *t->col);
      if (!t->col) { rc = fail(err, errlen, path, lineno, 1, "out of memory"); break; }
      char *cell = s;
      for (int c = 0; c < n; c++) {
        char *comma = strchr(cell, ',');
        if (comma) *comma = '\0';
        if (header_cell(cell, &t->col[c])) {
          rc = fail(err, errlen, path, lineno, (int)(cell - s) + 1, "bad column name: want 'name', 'name [unit]' or 'name (unit)'");
          break;
        }
        for (int k = 0; k < c; k++)
          if (strcmp(t->col[k].name, t->col[c].name) == 0) {
            rc = fail(err, errlen, path, lineno, (int)(cell - s) + 1, "a column of this name exists already");
            break;
          }
        if (rc) break;
        t->ncol = c + 1;
        cell = comma ? comma + 1 : cell + strlen(cell);
      }
      if (rc) break;
      continue;
    }
    if (t->nrow == rows_cap) {
      rows_cap = rows_cap ? 2 * rows_cap : 256;
      for (int c = 0; c < t->ncol; c++) {
        double *v = realloc(t->col[c].v, rows_cap * sizeof *v);
        if (!v) { rc = fail(err, errlen, path, lineno, 1, "out of memory"); break; }
        t->col[c].v = v;
      }
      if (rc) break;
    }
    char *p = s;
    for (int c = 0; c < t->ncol; c++) {
      double v;
      while (isspace((unsigned char)*p)) p++;
      const size_t n = number_scan(p, &v);
      char *end = p + n;
      if (n == 0 || !isfinite(v)) {
        rc = fail(err, errlen, path, lineno, (int)(p - s) + 1, "expected a finite decimal number");
        break;
      }
      while (isspace((unsigned char)*end)) end++;
      if (c + 1 < t->ncol && *end != ',') {
        char msg[96];
        snprintf(msg, sizeof msg, "row has %d values, the header %d columns", c + 1, t->ncol);
        rc = fail(err, errlen, path, lineno, (int)(end - s) + 1, msg);
        break;
      }
      if (c + 1 == t->ncol && *end) {
        rc = fail(err, errlen, path, lineno, (int)(end - s) + 1, "more values than the header has columns");
        break;
      }
      t->col[c].v[t->nrow] = v;
      p = end + 1;
    }
    if (rc) break;
    t->nrow++;
  }
  free(text);
  if (!rc && t->ncol == 0) rc = fail(err, errlen, path, 1, 1, "no header line");
  if (!rc && t->nrow == 0) rc = fail(err, errlen, path, lineno, 1, "no rows of numbers");
  if (rc) cmp_table_free(t);
  return rc;
}

void cmp_table_free(CmpTable *t) {
  for (int c = 0; t->col && c < t->ncol; c++) free(t->col[c].v);
  free(t->col);
  memset(t, 0, sizeof *t);
}

int cmp_table_find(const CmpTable *t, const char *name) {
  for (int c = 0; c < t->ncol; c++)
    if (strcmp(t->col[c].name, name) == 0) return c;
  return -1;
}

static int by_x(const void *a, const void *b) {
  const double u = ((const CmpPoint *)a)->x, v = ((const CmpPoint *)b)->x;
  return (u > v) - (u < v);
}

CmpPoint *cmp_curve(const double *x, const double *y, size_t n) {
  CmpPoint *p = malloc((n ? n : 1) * sizeof *p);
  if (!p) return NULL;
  for (size_t i = 0; i < n; i++) p[i].x = x[i], p[i].y = y[i];
  qsort(p, n, sizeof *p, by_x);
  return p;
}

/* Mean y of the pairs at exactly x = p[k].x (they are adjacent after sorting). */
static double mean_at(const CmpPoint *p, size_t n, size_t k) {
  size_t a = k, b = k;
  while (a > 0 && p[a - 1].x == p[k].x) a--;
  while (b + 1 < n && p[b + 1].x == p[k].x) b++;
  double s = 0.0;
  for (size_t i = a; i <= b; i++) s += p[i].y;
  return s / (double)(b - a + 1);
}

double cmp_curve_at(const CmpPoint *p, size_t n, double x) {
  if (x <= p[0].x) return mean_at(p, n, 0);
  if (x >= p[n - 1].x) return mean_at(p, n, n - 1);
  size_t lo = 0, hi = n - 1; /* p[lo].x <= x < p[hi].x */
  while (hi - lo > 1) {
    const size_t mid = (lo + hi) / 2;
    if (p[mid].x <= x) lo = mid;
    else hi = mid;
  }
  if (p[lo].x == x) return mean_at(p, n, lo);
  const double ylo = mean_at(p, n, lo), yhi = mean_at(p, n, hi);
  return ylo + (x - p[lo].x) / (p[hi].x - p[lo].x) * (yhi - ylo);
}
