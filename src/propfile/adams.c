/* adams.c: what the blocks of an Adams/Car property file mean (see adams.h). Each reader
 * checks the header and the units, allows only its own blocks, and turns each curve into a
 * tabular Law in SI with the row checks the inline tables get. */
#include "propfile/adams.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <strings.h>

#include "propfile/teimorbit.h"

typedef struct {
  const char *kind;
  const char *name;
  double si;
} UnitName;

/* The unit names of Adams' [UNITS] block, and the SI value of one of each. */
static const UnitName UNITS[] = {
    {"LENGTH", "mm", 1e-3},           {"LENGTH", "millimeter", 1e-3},     {"LENGTH", "cm", 1e-2},
    {"LENGTH", "centimeter", 1e-2},   {"LENGTH", "m", 1.0},               {"LENGTH", "meter", 1.0},
    {"LENGTH", "km", 1e3},            {"LENGTH", "kilometer", 1e3},       {"LENGTH", "in", 0.0254},
    {"LENGTH", "inch", 0.0254},       {"LENGTH", "ft", 0.3048},           {"LENGTH", "foot", 0.3048},
    {"FORCE", "newton", 1.0},         {"FORCE", "n", 1.0},                {"FORCE", "kilo_newton", 1e3},
    {"FORCE", "knewton", 1e3},        {"FORCE", "kn", 1e3},               {"FORCE", "millinewton", 1e-3},
    {"FORCE", "pound_force", 4.4482216152605}, {"FORCE", "lbf", 4.4482216152605},
    {"FORCE", "kpound_force", 4448.2216152605}, {"FORCE", "kg_force", 9.80665},
    {"FORCE", "dyne", 1e-5},          {"ANGLE", "deg", M_PI / 180},       {"ANGLE", "degree", M_PI / 180},
    {"ANGLE", "degrees", M_PI / 180}, {"ANGLE", "rad", 1.0},              {"ANGLE", "radian", 1.0},
    {"ANGLE", "radians", 1.0},        {"MASS", "kg", 1.0},                {"MASS", "kilogram", 1.0},
    {"MASS", "g", 1e-3},              {"MASS", "gram", 1e-3},             {"MASS", "tonne", 1e3},
    {"MASS", "pound_mass", 0.45359237}, {"MASS", "lbm", 0.45359237},     {"MASS", "slug", 14.593902937},
    {"TIME", "sec", 1.0},             {"TIME", "second", 1.0},            {"TIME", "s", 1.0},
    {"TIME", "millisecond", 1e-3},    {"TIME", "ms", 1e-3},               {"TIME", "minute", 60.0},
    {"TIME", "min", 60.0},            {"TIME", "hour", 3600.0},
};

double adams_unit(const char *kind, const char *name) {
  for (size_t i = 0; i < sizeof UNITS / sizeof UNITS[0]; i++)
    if (strcasecmp(UNITS[i].kind, kind) == 0 && strcasecmp(UNITS[i].name, name) == 0) return UNITS[i].si;
  return 0.0;
}

static int fail(char *err, size_t errlen, const TeimFile *f, int line, int col, const char *fmt, ...)
    __attribute__((format(printf, 6, 7)));
static int fail(char *err, size_t errlen, const TeimFile *f, int line, int col, const char *fmt, ...) {
  const int k = snprintf(err, errlen, "%s:%d:%d: ", f->file, line, col);
  va_list ap;
  va_start(ap, fmt);
  if (k >= 0 && (size_t)k < errlen) vsnprintf(err + k, errlen - (size_t)k, fmt, ap);
  va_end(ap);
  return -1;
}

/* [MDI_HEADER] FILE_TYPE = 'type'; only the blocks in `allowed` (NULL-terminated). */
static int check_layout(const TeimFile *f, const char *type, const char *const *allowed, char *err, size_t errlen) {
  const TeimBlock *h = teim_block(f, "MDI_HEADER");
  if (!h) return fail(err, errlen, f, 1, 1, "no [MDI_HEADER] block: not an Adams property file");
  const TeimEntry *t = teim_entry(h, "FILE_TYPE");
  if (!t || !t->is_text) return fail(err, errlen, f, h->line, h->col, "[MDI_HEADER] has no FILE_TYPE = '%s'", type);
  if (strcasecmp(t->text, type) != 0)
    return fail(err, errlen, f, t->line, t->value_col, "FILE_TYPE is '%s': a .%s property file is wanted here", t->text,
                type);
  for (int i = 0; i < f->nblock; i++) {
    const TeimBlock *b = &f->block[i];
    int known = strcasecmp(b->name, "MDI_HEADER") == 0 || strcasecmp(b->name, "UNITS") == 0;
    for (int k = 0; allowed[k] && !known; k++) known = strcasecmp(b->name, allowed[k]) == 0;
    if (!known) {
      char list[256] = "";
      for (int k = 0; allowed[k]; k++) snprintf(list + strlen(list), sizeof list - strlen(list), "%s[%s]", k ? ", " : "", allowed[k]);
      return fail(err, errlen, f, b->line, b->col, "[%s] is not a block of a .%s file (known: [MDI_HEADER], [UNITS], %s)",
                  b->name, type, list);
    }
    for (int k = 0; k < i; k++)
      if (strcasecmp(f->block[k].name, b->name) == 0)
        return fail(err, errlen, f, b->line, b->col, "[%s] is given twice (first at line %d)", b->name, f->block[k].line);
  }
  return 0;
}

static int read_units(const TeimFile *f, AdamsUnits *u, char *err, size_t errlen) {
  const TeimBlock *b = teim_block(f, "UNITS");
  if (!b) return fail(err, errlen, f, 1, 1, "no [UNITS] block: the file's units must be stated");
  static const char *const kinds[] = {"LENGTH", "FORCE", "ANGLE", "MASS", "TIME"};
  double *slot[] = {&u->length, &u->force, &u->angle, &u->mass, &u->time};
  for (int i = 0; i < b->nentry; i++) {
    const TeimEntry *e = &b->entry[i];
    int k = 0;
    while (k < 5 && strcasecmp(e->key, kinds[k]) != 0) k++;
    if (k == 5) return fail(err, errlen, f, e->line, e->col, "%s is not a unit of [UNITS] (LENGTH, FORCE, ANGLE, MASS, TIME)", e->key);
    const double si = e->is_text ? adams_unit(kinds[k], e->text) : 0.0;
    if (si <= 0.0)
      return fail(err, errlen, f, e->line, e->value_col, "'%s' is not a %s unit ctbarig knows", e->is_text ? e->text : "",
                  kinds[k]);
    *slot[k] = si;
  }
  u->mass = u->mass > 0.0 ? u->mass : 1.0; /* no property this reads has a mass in it */
  for (int k = 0; k < 5; k++)
    if (k != 3 && *slot[k] <= 0.0) return fail(err, errlen, f, b->line, b->col, "[UNITS] has no %s", kinds[k]);
  return 0;
}

/* The block's one table of two columns as a tabular law, x and y scaled to SI. */
static int read_curve(const TeimFile *f, const char *block, double xs, double ys, Law *law, char *err, size_t errlen) {
  const TeimBlock *b = teim_block(f, block);
  if (!b) return fail(err, errlen, f, 1, 1, "no [%s] block", block);
  if (b->nentry > 0) return fail(err, errlen, f, b->entry[0].line, b->entry[0].col, "[%s] holds a table only", block);
  const TeimTable *t = NULL;
  for (int i = 0; i < b->ntable; i++)
    if (!b->table[i].text) {
      if (t) return fail(err, errlen, f, b->table[i].line, b->table[i].col, "[%s] holds one table", block);
      t = &b->table[i];
    }
  if (!t || t->nrow < 2)
    return fail(err, errlen, f, t ? t->line : b->line, t ? t->col : b->col, "[%s] needs a table of at least 2 rows", block);
  if (t->ncol != 2)
    return fail(err, errlen, f, t->line, t->col, "[%s] is a table of 2 columns (x, force), this one has %d", block, t->ncol);
  if (t->nrow > TABLE_MAX)
    return fail(err, errlen, f, t->row_line[TABLE_MAX], 1, "[%s] has %d rows, at most %d are taken", block, t->nrow, TABLE_MAX);
  memset(law, 0, sizeof *law);
  law->tabular = 1;
  law->table.n = t->nrow;
  for (int r = 0; r < t->nrow; r++) {
    const double x = t->v[2 * r] * xs, y = t->v[2 * r + 1] * ys;
    if (!isfinite(x) || !isfinite(y)) return fail(err, errlen, f, t->row_line[r], 1, "a value that is not finite");
    if (r > 0 && !(x > law->table.x[r - 1]))
      return fail(err, errlen, f, t->row_line[r], 1, "the first column must increase from row to row");
    law->table.x[r] = x, law->table.y[r] = y;
  }
  return 0;
}

/* A required or optional number entry, scaled. */
static int read_number(const TeimFile *f, const TeimBlock *b, const char *key, int required, double scale, double *out,
                       char *err, size_t errlen) {
  const TeimEntry *e = teim_entry(b, key);
  if (!e && !required) return 0;
  if (!e) return fail(err, errlen, f, b->line, b->col, "[%s] has no %s", b->name, key);
  if (e->is_text || !isfinite(e->number))
    return fail(err, errlen, f, e->line, e->value_col, "%s must be a finite number", key);
  *out = e->number * scale;
  return 0;
}

/* Only the listed keys in block b. */
static int only_keys(const TeimFile *f, const TeimBlock *b, const char *const *keys, char *err, size_t errlen) {
  for (int i = 0; b && i < b->nentry; i++) {
    int known = 0;
    for (int k = 0; keys[k] && !known; k++) known = strcasecmp(b->entry[i].key, keys[k]) == 0;
    if (!known) return fail(err, errlen, f, b->entry[i].line, b->entry[i].col, "%s is not a key of [%s]", b->entry[i].key, b->name);
  }
  if (b && b->ntable > 0) return fail(err, errlen, f, b->table[0].line, b->table[0].col, "[%s] holds no table", b->name);
  return 0;
}

/* Reads the file and checks its header and units; the caller frees f. */
static int open_file(const char *path, const char *type, const char *const *allowed, TeimFile *f, AdamsUnits *u,
                     char *err, size_t errlen) {
  if (teim_read(path, f, err, errlen)) return -1;
  if (check_layout(f, type, allowed, err, errlen) || read_units(f, u, err, errlen)) {
    teim_free(f);
    return -1;
  }
  return 0;
}

int adams_read_bushing(const char *path, AdamsBushing *out, char *err, size_t errlen) {
  static const char *const blocks[] = {"SHAPE", "DAMPING", "FX_CURVE", "FY_CURVE", "FZ_CURVE",
                                       "TX_CURVE", "TY_CURVE", "TZ_CURVE", NULL};
  static const char *const curves[6] = {"FX_CURVE", "FY_CURVE", "FZ_CURVE", "TX_CURVE", "TY_CURVE", "TZ_CURVE"};
  static const char *const damping[] = {"FX_DAMPING", "FY_DAMPING", "FZ_DAMPING",
                                        "TX_DAMPING", "TY_DAMPING", "TZ_DAMPING", NULL};
  TeimFile f;
  AdamsUnits u = {0};
  memset(out, 0, sizeof *out);
  if (open_file(path, "bus", blocks, &f, &u, err, errlen)) return -1;
  const TeimBlock *d = teim_block(&f, "DAMPING");
  int rc = only_keys(&f, d, damping, err, errlen);
  for (int k = 0; rc == 0 && k < 6; k++) {
    const int rot = k >= 3;
    const double xs = rot ? u.angle : u.length, ys = rot ? u.force * u.length : u.force;
    rc = read_curve(&f, curves[k], xs, ys, &out->stiffness[k], err, errlen);
    double c = 0.0;
    if (rc == 0 && d) rc = read_number(&f, d, damping[k], 0, 1.0, &c, err, errlen);
    if (rc == 0 && c < 0.0)
      rc = fail(err, errlen, &f, teim_entry(d, damping[k])->line, teim_entry(d, damping[k])->value_col, "%s must be >= 0",
                damping[k]);
    out->damping[k] = c * ys * u.time / xs; /* in this order, as the rig compiler converts inline damping */
  }
  teim_free(&f);
  return rc;
}

int adams_read_spring(const char *path, AdamsSpring *out, char *err, size_t errlen) {
  static const char *const blocks[] = {"SPRING_DATA", "CURVE", NULL};
  static const char *const keys[] = {"FREE_LENGTH", NULL};
  TeimFile f;
  AdamsUnits u = {0};
  memset(out, 0, sizeof *out);
  if (open_file(path, "spr", blocks, &f, &u, err, errlen)) return -1;
  const TeimBlock *s = teim_block(&f, "SPRING_DATA");
  int rc = s ? only_keys(&f, s, keys, err, errlen) : fail(err, errlen, &f, 1, 1, "no [SPRING_DATA] block (its FREE_LENGTH)");
  if (rc == 0) rc = read_number(&f, s, "FREE_LENGTH", 1, u.length, &out->free_length, err, errlen);
  if (rc == 0 && !(out->free_length > 0.0))
    rc = fail(err, errlen, &f, teim_entry(s, "FREE_LENGTH")->line, teim_entry(s, "FREE_LENGTH")->value_col,
              "FREE_LENGTH must be > 0");
  if (rc == 0) rc = read_curve(&f, "CURVE", u.length, u.force, &out->force, err, errlen);
  teim_free(&f);
  return rc;
}

/* A .dpr or .bum: a header, units and one [CURVE]. */
static int read_one_curve(const char *path, const char *type, double (*xs)(const AdamsUnits *), Law *law, char *err,
                          size_t errlen) {
  static const char *const blocks[] = {"CURVE", NULL};
  TeimFile f;
  AdamsUnits u = {0};
  memset(law, 0, sizeof *law);
  if (open_file(path, type, blocks, &f, &u, err, errlen)) return -1;
  const int rc = read_curve(&f, "CURVE", xs(&u), u.force, law, err, errlen);
  teim_free(&f);
  return rc;
}

static double velocity_unit(const AdamsUnits *u) { return u->length / u->time; }
static double length_unit(const AdamsUnits *u) { return u->length; }

int adams_read_damper(const char *path, AdamsDamper *out, char *err, size_t errlen) {
  return read_one_curve(path, "dpr", velocity_unit, &out->force, err, errlen);
}

int adams_read_bumpstop(const char *path, AdamsBumpStop *out, char *err, size_t errlen) {
  return read_one_curve(path, "bum", length_unit, &out->force, err, errlen);
}
