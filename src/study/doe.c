/* doe.c (study): designs of experiments. Full factorial (every combination of the parameters'
 * levels, the first parameter varying slowest), Latin hypercube (seeded, with the study's own
 * xoshiro256** generator so designs never depend on libc), one at a time (the base, then each
 * parameter at the low and at the high end of its range, the others at their base) and an
 * explicit CSV of designs (a column per parameter). Design ids are the rows' order, from 1. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "study/study.h"
#include "util/file.h"
#include "util/number.h"

static uint64_t splitmix64(uint64_t *x) {
  uint64_t z = (*x += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

void study_rng_seed(StudyRng *r, uint64_t seed) {
  for (int i = 0; i < 4; i++) r->s[i] = splitmix64(&seed);
}

static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

uint64_t study_rng_next(StudyRng *r) {
  uint64_t *s = r->s;
  const uint64_t result = rotl(s[1] * 5, 7) * 9, t = s[1] << 17;
  s[2] ^= s[0];
  s[3] ^= s[1];
  s[1] ^= s[2];
  s[0] ^= s[3];
  s[2] ^= t;
  s[3] = rotl(s[3], 45);
  return result;
}

double study_rng_uniform(StudyRng *r) { return (double)(study_rng_next(r) >> 11) * 0x1.0p-53; }

/* An unbiased integer in [0, n) (Lemire's rejection on the top bits). */
static uint64_t below(StudyRng *r, uint64_t n) {
  const uint64_t limit = UINT64_MAX - UINT64_MAX % n;
  uint64_t v;
  do v = study_rng_next(r);
  while (v >= limit);
  return v % n;
}

void study_latin_hypercube(int n, int p, uint64_t seed, double *u) {
  StudyRng r;
  study_rng_seed(&r, seed);
  int *perm = malloc((size_t)n * sizeof *perm);
  if (!perm) return;
  for (int j = 0; j < p; j++) {
    for (int i = 0; i < n; i++) perm[i] = i;
    for (int i = n - 1; i > 0; i--) { /* Fisher-Yates */
      const int k = (int)below(&r, (uint64_t)i + 1), tmp = perm[i];
      perm[i] = perm[k], perm[k] = tmp;
    }
    for (int i = 0; i < n; i++) u[(size_t)i * p + j] = (perm[i] + study_rng_uniform(&r)) / n;
  }
  free(perm);
}

static int fail(SpecError *err, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static int fail(SpecError *err, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(err->msg, sizeof err->msg, fmt, ap);
  va_end(ap);
  return -1;
}

static int allocate(Study *st, long n, SpecError *err) {
  if (n < 1 || n > STUDY_DESIGN_MAX) return fail(err, "%s: %ld designs; a study may have 1 to %d", st->file, n, STUDY_DESIGN_MAX);
  st->ndesign = (int)n;
  st->x = calloc((size_t)n * (size_t)(st->nparam ? st->nparam : 1), sizeof *st->x);
  return st->x ? 0 : fail(err, "out of memory");
}

static double level(const Study *st, const StudyParam *p, int k) {
  if (p->nlevel) return p->levels[k];
  return k == st->levels - 1 ? p->hi : p->lo + (p->hi - p->lo) * k / (st->levels - 1);
}

static int full_factorial(Study *st, SpecError *err) {
  long n = 1;
  for (int j = 0; j < st->nparam && n <= STUDY_DESIGN_MAX; j++) n *= st->param[j].nlevel ? st->param[j].nlevel : st->levels;
  if (allocate(st, n, err)) return -1;
  for (long d = 0; d < n; d++) {
    long rest = d;
    for (int j = st->nparam - 1; j >= 0; j--) { /* the last parameter varies fastest */
      const StudyParam *p = &st->param[j];
      const int L = p->nlevel ? p->nlevel : st->levels;
      st->x[d * st->nparam + j] = level(st, p, (int)(rest % L));
      rest /= L;
    }
  }
  return 0;
}

static int latin_hypercube(Study *st, SpecError *err) {
  if (allocate(st, st->samples, err)) return -1;
  study_latin_hypercube(st->samples, st->nparam, st->seed, st->x);
  for (int d = 0; d < st->samples; d++)
    for (int j = 0; j < st->nparam; j++) {
      const StudyParam *p = &st->param[j];
      double *v = &st->x[(size_t)d * st->nparam + j];
      *v = p->lo + (p->hi - p->lo) * *v;
    }
  return 0;
}

static int one_at_a_time(Study *st, SpecError *err) {
  if (allocate(st, 1 + 2L * st->nparam, err)) return -1;
  for (int d = 0; d < st->ndesign; d++) {
    for (int j = 0; j < st->nparam; j++) st->x[(size_t)d * st->nparam + j] = st->param[j].base;
    if (d > 0) {
      const StudyParam *p = &st->param[(d - 1) / 2];
      st->x[(size_t)d * st->nparam + (d - 1) / 2] = (d - 1) % 2 ? p->hi : p->lo;
    }
  }
  return 0;
}

/* ---- CSV designs ---- */
typedef struct {
  const char *file;
  const char *p;
  int line, col;
} Cursor;

/* The next field of the line (up to ',' or the line's end), trimmed, into buf. */
static void field(Cursor *c, char *buf, size_t size) {
  while (*c->p == ' ' || *c->p == '\t') c->p++, c->col++;
  const char *start = c->p;
  while (*c->p && *c->p != ',' && *c->p != '\n' && *c->p != '\r') c->p++;
  size_t n = (size_t)(c->p - start);
  while (n > 0 && (start[n - 1] == ' ' || start[n - 1] == '\t')) n--;
  snprintf(buf, size, "%.*s", (int)(n < size ? n : size - 1), start);
}

static int end_of_line(const Cursor *c) { return *c->p == '\n' || *c->p == '\r' || !*c->p; }

static void next_line(Cursor *c) {
  while (*c->p && *c->p != '\n') c->p++;
  if (*c->p) c->p++;
  c->line++, c->col = 1;
}

static int blank_or_comment(const char *p) {
  while (*p == ' ' || *p == '\t' || *p == '\r') p++;
  return *p == '\n' || *p == '#' || !*p;
}

/* The header: one column per parameter, any order. col_of[k] = parameter of column k. */
static int csv_header(Study *st, Cursor *c, int *col_of, int *ncol, SpecError *err) {
  int seen[STUDY_PARAM_MAX] = {0};
  char name[256];
  *ncol = 0;
  for (;;) {
    const int col = c->col;
    const char *start = c->p;
    field(c, name, sizeof name);
    c->col += (int)(c->p - start);
    int j = -1;
    for (int i = 0; i < st->nparam; i++)
      if (strcmp(st->param[i].name, name) == 0) j = i;
    if (j < 0) return fail(err, "%s:%d:%d: '%s' is not a parameter of the study", c->file, c->line, col, name);
    if (seen[j]) return fail(err, "%s:%d:%d: column %s is given twice", c->file, c->line, col, name);
    if (*ncol >= STUDY_PARAM_MAX) return fail(err, "%s:%d:%d: too many columns", c->file, c->line, col);
    seen[j] = 1;
    col_of[(*ncol)++] = j;
    if (end_of_line(c)) break;
    c->p++, c->col++;
  }
  for (int i = 0; i < st->nparam; i++)
    if (!seen[i]) return fail(err, "%s:%d:1: no column for parameter %s", c->file, c->line, st->param[i].name);
  return 0;
}

static int csv_row(Study *st, Cursor *c, const int *col_of, int ncol, double *x, SpecError *err) {
  char text[256];
  for (int k = 0; k < ncol; k++) {
    const int col = c->col;
    const char *start = c->p;
    field(c, text, sizeof text);
    c->col += (int)(c->p - start);
    double v = 0.0;
    if (number_parse(text, &v) || !isfinite(v))
      return fail(err, "%s:%d:%d: '%s' is not a number (%s)", c->file, c->line, col, text, st->param[col_of[k]].name);
    x[col_of[k]] = v;
    const int last = k == ncol - 1;
    if (last != end_of_line(c))
      return fail(err, "%s:%d:%d: this row has %s fields than the header's %d", c->file, c->line, c->col,
                  last ? "more" : "fewer", ncol);
    if (!last) c->p++, c->col++;
  }
  return 0;
}

static int csv_designs(Study *st, SpecError *err) {
  char *text = NULL, why[256];
  size_t len = 0;
  if (file_read(st->csv, FILE_READ_MAX, &text, &len, why, sizeof why))
    return fail(err, "%s: cannot read the designs file: %s", st->csv, why);
  Cursor c = {st->csv, text, 1, 1};
  int col_of[STUDY_PARAM_MAX], ncol = 0, rc = 0;
  while (*c.p && blank_or_comment(c.p)) next_line(&c);
  if (!*c.p) rc = fail(err, "%s: no header (a column per parameter)", st->csv);
  if (!rc) rc = csv_header(st, &c, col_of, &ncol, err);
  long rows = 0;
  for (Cursor k = c; !rc && *k.p;) { /* count the rows first */
    next_line(&k);
    if (*k.p && !blank_or_comment(k.p)) rows++;
  }
  if (!rc) rc = allocate(st, rows, err);
  for (long d = 0; !rc && d < rows;) {
    next_line(&c);
    if (!*c.p || blank_or_comment(c.p)) continue;
    rc = csv_row(st, &c, col_of, ncol, &st->x[d * st->nparam], err);
    d++;
  }
  free(text);
  return rc;
}

int study_make_designs(Study *st, SpecError *err) {
  switch (st->doe) {
  case DOE_FULL_FACTORIAL: return full_factorial(st, err);
  case DOE_LATIN_HYPERCUBE: return latin_hypercube(st, err);
  case DOE_ONE_AT_A_TIME: return one_at_a_time(st, err);
  case DOE_CSV: return csv_designs(st, err);
  case DOE_NONE: break;
  }
  st->ndesign = 0; /* an optimisation only */
  st->x = calloc((size_t)(st->nparam ? st->nparam : 1), sizeof *st->x);
  return st->x ? 0 : fail(err, "out of memory");
}
