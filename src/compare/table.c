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

/* The delimiter of a table from its header line: the most frequent of ',', ';' and tab outside
 * quotes (',' on a tie or when there is none: one column). */
static char detect_delimiter(const char *line) {
  int comma = 0, semi = 0, tab = 0, quoted = 0;
  for (const char *p = line; *p; p++) {
    if (*p == '"') quoted = !quoted;
    else if (!quoted) comma += *p == ',', semi += *p == ';', tab += *p == '\t';
  }
  if (semi > comma && semi >= tab) return ';';
  if (tab > comma && tab > semi) return '\t';
  return ',';
}

/* Splits line (in place) at delim into at most max cells, unquoting "..." cells ("" is a quote
 * inside one); at[c] is the 0-based column where cell c starts in the line. The number of
 * cells, or -1 (an unclosed quote, at[0] where it opened). */
static int split_cells(char *line, char delim, char **cell, int *at, int max) {
  int n = 0;
  char *p = line;
  for (;;) {
    while (*p == ' ' || (*p == '\t' && delim != '\t')) p++;
    at[n] = (int)(p - line);
    if (n == max) return n + 1; /* more than max: the caller says so */
    if (*p == '"') {
      char *w = p, *r = p + 1;
      cell[n] = w;
      for (;; r++) {
        if (!*r) {
          at[0] = at[n];
          return -1;
        }
        if (*r == '"' && r[1] == '"') *w++ = '"', r++;
        else if (*r == '"') break;
        else *w++ = *r;
      }
      *w = '\0';
      p = r + 1;
      while (*p && *p != delim) p++; /* what follows a closing quote up to the delimiter: ignored if blank */
    } else {
      cell[n] = p;
      while (*p && *p != delim) p++;
    }
    n++;
    if (!*p) return n;
    *p++ = '\0';
  }
}

/* A value cell: trimmed; with ';' or tab delimiters a decimal comma (1,5) is a decimal point. */
static int value_of(char *cell, char delim, double *v) {
  char *s = trim(cell);
  if (delim != ',' && strchr(s, ',') && !strchr(s, '.')) *strchr(s, ',') = '.';
  return number_parse(s, v) == 0 && isfinite(*v) ? 0 : -1;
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
  int lineno = 0, rc = 0, max = 0;
  char delim = ',', **cell = NULL;
  int *at = NULL;
  for (char *line = text, *next; rc == 0 && line < text + len; line = next) {
    char *nl = memchr(line, '\n', (size_t)(text + len - line));
    next = nl ? nl + 1 : text + len;
    if (nl) *nl = '\0';
    lineno++;
    if (strlen(line) != (size_t)((nl ? nl : text + len) - line)) {
      rc = fail(err, errlen, path, lineno, (int)strlen(line) + 1, "a NUL byte: not a text table");
      break;
    }
    if (nl && nl > line && nl[-1] == '\r') nl[-1] = '\0'; /* CRLF */
    const size_t lead = strspn(line, " \t");
    char *s = line + lead;
    if (!*trim(s) || *s == '#') continue;
    if (t->ncol == 0) { /* the header */
      delim = detect_delimiter(s);
      max = 1;
      for (char *p = s; *p; p++) max += *p == delim;
      t->col = calloc((size_t)max, sizeof *t->col);
      cell = calloc((size_t)max + 1, sizeof *cell);
      at = calloc((size_t)max + 1, sizeof *at);
      if (!t->col || !cell || !at) { rc = fail(err, errlen, path, lineno, 1, "out of memory"); break; }
      const int n = split_cells(s, delim, cell, at, max);
      if (n < 0) { rc = fail(err, errlen, path, lineno, at[0] + 1, "a quote that is not closed"); break; }
      for (int c = 0; c < n; c++) {
        if (header_cell(cell[c], &t->col[c])) {
          rc = fail(err, errlen, path, lineno, at[c] + 1, "bad column name: want 'name', 'name [unit]' or 'name (unit)'");
          break;
        }
        for (int k = 0; k < c; k++)
          if (strcmp(t->col[k].name, t->col[c].name) == 0) {
            rc = fail(err, errlen, path, lineno, at[c] + 1, "a column of this name exists already");
            break;
          }
        if (rc) break;
        t->ncol = c + 1;
      }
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
    const int linelen = (int)strlen(s);
    const int n = split_cells(s, delim, cell, at, t->ncol);
    if (n < 0) { rc = fail(err, errlen, path, lineno, (int)lead + at[0] + 1, "a quote that is not closed"); break; }
    for (int c = 0; c < n && c < t->ncol; c++) {
      double v;
      if (value_of(cell[c], delim, &v)) {
        const int col = (int)lead + at[c] + (int)strspn(cell[c], " \t") + 1;
        rc = fail(err, errlen, path, lineno, col, "expected a finite decimal number");
        break;
      }
      t->col[c].v[t->nrow] = v;
    }
    if (rc) break;
    if (n < t->ncol) {
      char msg[96];
      snprintf(msg, sizeof msg, "row has %d values, the header %d columns", n, t->ncol);
      rc = fail(err, errlen, path, lineno, (int)lead + linelen + 1, msg);
      break;
    }
    if (n > t->ncol) {
      rc = fail(err, errlen, path, lineno, (int)lead + at[t->ncol] + 1, "more values than the header has columns");
      break;
    }
    t->nrow++;
  }
  free(text);
  free(cell);
  free(at);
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
