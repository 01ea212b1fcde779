/* compile_cases.c: a wheel_travel test's load-case file (`input: file`, `file: CASES.csv`):
 * one quasi-static point per row, the pads' heights and the loads at the wheels, read with the
 * project's CSV reader (compare/table.c: a header of "name [unit]" cells, '#' comments,
 * decimal numbers, FILE:LINE:COL on a bad line) and checked here against the columns a load
 * case has and the kind of their units (converted by util/units.c; README, "Load-case files"). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "compare/table.h"
#include "model/compile.h"
#include "util/file.h"
#include "util/units.h"

typedef struct {
  const char *name;
  int kind; /* 0 length, 1 force, 2 moment */
} CaseColumn;

static const CaseColumn columns[CASE_COLS] = {
    {"pad_z_L", 0},          {"pad_z_R", 0},          {"patch_force_x_L", 1},  {"patch_force_y_L", 1},
    {"patch_force_x_R", 1},  {"patch_force_y_R", 1},  {"centre_force_x_L", 1}, {"centre_force_y_L", 1},
    {"centre_force_x_R", 1}, {"centre_force_y_R", 1}, {"moment_z_L", 2},       {"moment_z_R", 2}};

/* Each kind's SI unit (util/units.c converts any compatible one: mm, kN, N-mm, lbf ...) and
 * what a message names. */
static const char *const kind_si[3] = {"m", "N", "N m"};
static const char *const kind_units[3] = {"a length (mm, m, ...)", "a force (N, kN, ...)", "a moment (N mm, N m, kN m, ...)"};

/* Where the header's cells and the rows are in the file (the reader's own rules: blank and '#'
 * lines skipped, the first other line the header). */
typedef struct {
  int header_line;
  int cell_col[64];         /* 1-based column of each header cell (the first 64) */
  int row_line[MODEL_MAX_CASES + 1];
} CaseLayout;

static int skip(const char *s, const char *end) {
  while (s < end && (*s == ' ' || *s == '\t' || *s == '\r')) s++;
  return s == end || *s == '#';
}

static int layout(const char *path, CaseLayout *lay) {
  char *text, why[128];
  size_t len;
  memset(lay, 0, sizeof *lay);
  if (file_read(path, FILE_READ_MAX, &text, &len, why, sizeof why)) return -1;
  int lineno = 0, rows = 0;
  for (const char *line = text, *next; line < text + len && rows <= MODEL_MAX_CASES; line = next) {
    const char *nl = memchr(line, '\n', (size_t)(text + len - line)), *end = nl ? nl : text + len;
    next = nl ? nl + 1 : text + len;
    lineno++;
    if (skip(line, end)) continue;
    if (!lay->header_line) {
      lay->header_line = lineno;
      int cell = 0;
      const char *s = line;
      while (s < end && (*s == ' ' || *s == '\t')) s++;
      const char *start = s;
      int count[3] = {0, 0, 0};
      for (const char *q = s; q < end; q++) count[0] += *q == ',', count[1] += *q == ';', count[2] += *q == '\t';
      const char delim = count[1] > count[0] && count[1] >= count[2] ? ';' : count[2] > count[0] ? '\t' : ',';
      lay->cell_col[cell++] = 1;
      for (; s < end && cell < 64; s++)
        if (*s == delim) {
          const char *t = s + 1;
          while (t < end && (*t == ' ' || *t == '\t')) t++;
          lay->cell_col[cell++] = (int)(t - start) + 1;
        }
      continue;
    }
    lay->row_line[rows++] = lineno;
  }
  free(text);
  return 0;
}

static int fail(Compiler *c, const char *path, int line, int col, const char *msg) {
  const int n = snprintf(c->err->msg, sizeof c->err->msg, "%.400s:%d:%d: %.300s", path, line, col, msg);
  (void)n;
  return -1;
}

/* The column's SI factor from its unit, or -1 with the error. */
static int column_scale(Compiler *c, const char *path, const CaseLayout *lay, int cell, const CmpColumn *col, int k,
                        double *si) {
  char msg[240];
  const int at = cell < 64 ? lay->cell_col[cell] : 1;
  if (!col->unit[0]) {
    snprintf(msg, sizeof msg, "column %s has no unit: write '%s [%s]' (%s)", col->name, col->name,
             columns[k].kind == 0 ? "mm" : columns[k].kind == 1 ? "N" : "N mm", kind_units[columns[k].kind]);
    return fail(c, path, lay->header_line, at, msg);
  }
  if (unit_conversion(col->unit, kind_si[columns[k].kind], si) == 0) return 0;
  snprintf(msg, sizeof msg, "column %s is in '%s': want %s", col->name, col->unit, kind_units[columns[k].kind]);
  return fail(c, path, lay->header_line, at, msg);
}

/* The bodies and points the loads act at: the contact patches (a tyre's; -1 without) and the
 * wheel centres, on the knuckles. */
static void load_points(Compiler *c, ModelTest *t) {
  const Model *m = c->m;
  for (int w = 0; w < 2; w++) {
    const int patch = m->wheel[w].patch_point, centre = m->wheel[w].centre;
    t->case_body[w] = patch >= 0 ? m->point[patch].body : -1;
    if (patch >= 0) v3_copy(t->case_at[w], m->point[patch].p);
    t->case_body[2 + w] = m->point[centre].body;
    v3_copy(t->case_at[2 + w], m->point[centre].p);
  }
}

int compile_load_cases(Compiler *c, const SpecNode *test, ModelTest *t) {
  const SpecNode *f = spec_get(test, "file");
  if (!f) return spec_fail(c->err, c->spec, test, "input: file needs 'file', the load-case CSV (README, \"Load-case files\")");
  if (f->kind != SPEC_SCALAR || !f->text[0]) return spec_fail(c->err, c->spec, f, "file is the path of a load-case CSV");
  char path[1024];
  compile_rig_path(c, f, path, sizeof path);
  CmpTable tab;
  if (cmp_table_read(path, &tab, c->err->msg, sizeof c->err->msg)) return -1;
  CaseLayout *lay = malloc(sizeof *lay);
  int rc = lay ? layout(path, lay) : -1;
  if (rc) snprintf(c->err->msg, sizeof c->err->msg, "%.700s: cannot read", path);
  memset(t->cases, 0, sizeof t->cases);
  load_points(c, t);
  int have[CASE_COLS] = {0};
  for (int i = 0; rc == 0 && i < tab.ncol; i++) {
    int k = 0;
    while (k < CASE_COLS && strcmp(columns[k].name, tab.col[i].name) != 0) k++;
    const int at = i < 64 ? lay->cell_col[i] : 1;
    if (k == CASE_COLS) {
      char msg[300];
      snprintf(msg, sizeof msg, "unknown column '%s' (a load case has pad_z_L, pad_z_R, patch_force_{x,y}_{L,R}, "
               "centre_force_{x,y}_{L,R}, moment_z_{L,R})", tab.col[i].name);
      rc = fail(c, path, lay->header_line, at, msg);
      break;
    }
    if (k >= CASE_PATCH_FX_L && k <= CASE_PATCH_FY_R && t->case_body[(k - CASE_PATCH_FX_L) / 2] < 0) {
      rc = fail(c, path, lay->header_line, at, "a patch force needs a contact patch: the ctba has no 'tyre' (use "
                "centre_force_*)");
      break;
    }
    double si;
    if ((rc = column_scale(c, path, lay, i, &tab.col[i], k, &si))) break;
    have[k] = 1;
    if (tab.nrow > MODEL_MAX_CASES) {
      char msg[120];
      snprintf(msg, sizeof msg, "more than %d load cases", MODEL_MAX_CASES);
      rc = fail(c, path, lay->row_line[MODEL_MAX_CASES], 1, msg);
      break;
    }
    for (size_t r = 0; r < tab.nrow; r++) t->cases[r][k] = si * tab.col[i].v[r];
  }
  if (rc == 0 && (!have[CASE_PAD_L] || !have[CASE_PAD_R]))
    rc = fail(c, path, lay->header_line, 1, "a load-case file needs the columns pad_z_L [mm] and pad_z_R [mm] (the "
              "pads' heights from the design)");
  if (rc == 0 && tab.nrow < 2)
    rc = fail(c, path, lay->row_line[0], 1, "a load-case file needs at least 2 rows (one per point)");
  if (rc == 0) {
    t->points = (int)tab.nrow;
    for (int r = 0; r < t->points; r++)
      t->amplitude = fmax(t->amplitude, fmax(fabs(t->cases[r][CASE_PAD_L]), fabs(t->cases[r][CASE_PAD_R])));
  }
  free(lay);
  cmp_table_free(&tab);
  return rc;
}
