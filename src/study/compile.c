/* compile.c (study): the study file -> Study. Read with src/spec/, so every error is one line
 * "FILE:LINE:COL: what is wrong"; every rig file of the study is loaded once here, with its own
 * set: list and the test's overrides, to find the parameters' base values (a path that does
 * not exist, or is not a number, is an error at the parameter). The designs are made by
 * doe.c, the fingerprint (of the designs and of every rig's tree) last. */
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "study/study.h"
#include "util/number.h"

static const char *const TOP_KEYS[] = {"study", "description", "tests", "parameters", "design", "targets",
                                       "optimise", "plots", "timeout", NULL};

const SpecNode *study_lookup(const SpecNode *root, const char *path) {
  const SpecNode *cur = root;
  const char *p = path;
  while (cur && *p) {
    const char *dot = strchr(p, '.');
    const size_t len = dot ? (size_t)(dot - p) : strlen(p);
    const SpecNode *next = NULL;
    if (len == 0) return NULL;
    if (cur->kind == SPEC_MAP) {
      for (int i = 0; i < cur->n && !next; i++)
        if (strlen(cur->keys[i]->text) == len && strncmp(cur->keys[i]->text, p, len) == 0) next = cur->items[i];
    } else if (cur->kind == SPEC_SEQ) {
      if (strspn(p, "0123456789") >= len) {
        const long index = len > 9 ? LONG_MAX : strtol(p, NULL, 10);
        if (index < cur->n) next = cur->items[index];
      } else {
        for (int i = 0; i < cur->n && !next; i++) {
          const SpecNode *name = spec_get(cur->items[i], "name");
          if (name && name->kind == SPEC_SCALAR && strlen(name->text) == len && strncmp(name->text, p, len) == 0)
            next = cur->items[i];
        }
      }
    }
    cur = next;
    p += len + (dot ? 1 : 0);
    if (dot && !*p) return NULL;
  }
  return cur;
}

/* "FILE:LINE:COL: " of a node, for messages made later (a design that fails its check). */
static void position_of(const Spec *s, const SpecNode *node, char *at, size_t size) {
  SpecError e;
  spec_fail(&e, s, node, "%s", "");
  snprintf(at, size, "%s", e.msg);
}

static int name_ok(const char *name) {
  if (!name[0] || strlen(name) >= STUDY_NAME) return 0;
  for (const char *c = name; *c; c++)
    if (!(*c == '_' || *c == '-' || (*c >= '0' && *c <= '9') || (*c >= 'a' && *c <= 'z') || (*c >= 'A' && *c <= 'Z')))
      return 0;
  return 1;
}

/* A path relative to the study file's directory, as a path from the current directory. */
static void relative_to(const char *file, const char *path, char *out, size_t size) {
  const char *slash = strrchr(file, '/');
  if (path[0] == '/' || !slash) snprintf(out, size, "%s", path);
  else snprintf(out, size, "%.*s/%s", (int)(slash - file), file, path);
}

/* A list of strings (or one string) into out[max][len]; *n of them. */
static int string_list(const Spec *s, const SpecNode *node, const char *what, int max, char *out, size_t len, int *n,
                       SpecError *err) {
  *n = 0;
  if (node->kind == SPEC_SCALAR) {
    if (strlen(node->text) >= len) return spec_fail(err, s, node, "%s is too long (at most %zu characters)", what, len - 1);
    snprintf(out, len, "%s", node->text);
    *n = 1;
    return 0;
  }
  if (node->kind != SPEC_SEQ || node->n == 0) return spec_fail(err, s, node, "expected a %s or a list of them", what);
  if (node->n > max) return spec_fail(err, s, node, "at most %d %ss, got %d", max, what, node->n);
  for (int i = 0; i < node->n; i++) {
    const SpecNode *item = node->items[i];
    if (item->kind != SPEC_SCALAR) return spec_fail(err, s, item, "expected a %s", what);
    if (strlen(item->text) >= len) return spec_fail(err, s, item, "%s is too long (at most %zu characters)", what, len - 1);
    snprintf(out + (size_t)i * len, len, "%s", item->text);
  }
  *n = node->n;
  return 0;
}

/* A rig with its own set: and the test's overrides applied; NULL with err at `where`. */
static Spec *load_test_rig(const Study *st, const StudyTest *t, const Spec *s, const SpecNode *where, SpecError *err) {
  SpecError inner;
  Spec *rig = spec_load_in(t->rig, st->include_root, &inner);
  if (!rig) {
    *err = inner;
    return NULL;
  }
  int rc = spec_apply_sets(rig, "set", &inner);
  for (int i = 0; rc == 0 && i < t->nset; i++) rc = spec_set(rig, t->set[i], &inner);
  if (rc) {
    spec_fail(err, s, where, "test %s: %s", t->name, inner.msg);
    spec_free(rig);
    return NULL;
  }
  return rig;
}

/* The command line's --set for this test (the test's name is known once its rig is loaded,
 * so "TEST:" sets are matched against the name given in the file, or the rig file's name). */
static const char *const *cli_sets;
static int cli_nset;

static int add_command_line_sets(Study *st, StudyTest *t, const Spec *s, const SpecNode *item, SpecError *err) {
  (void)st;
  const SpecNode *given = spec_get(item, "name");
  const char *slash = strrchr(t->rig, '/'), *base = slash ? slash + 1 : t->rig;
  for (int i = 0; i < cli_nset; i++) {
    const char *a = cli_sets[i], *eq = strchr(a, '='), *colon = strchr(a, ':');
    if (colon && eq && colon < eq) {
      const size_t n = (size_t)(colon - a);
      const int mine = given && given->kind == SPEC_SCALAR ? strlen(given->text) == n && !strncmp(given->text, a, n)
                                                           : strncmp(base, a, n) == 0 && !strcmp(base + n, ".yaml");
      if (!mine) continue;
      a = colon + 1;
    }
    if (t->nset >= STUDY_SET_MAX) return spec_fail(err, s, item, "more than %d overrides for this test", STUDY_SET_MAX);
    snprintf(t->set[t->nset++], sizeof t->set[0], "%s", a);
  }
  return 0;
}

static int compile_test(Study *st, const Spec *s, const SpecNode *item, StudyTest *t, SpecError *err) {
  static const char *const keys[] = {"rig", "name", "set", NULL};
  const char *rig = NULL, *name = NULL;
  if (spec_check_keys(s, item, "tests[]", keys, err) || spec_string(s, item, "rig", 1, &rig, err) < 0 ||
      spec_string(s, item, "name", 0, &name, err) < 0)
    return -1;
  relative_to(st->file, rig, t->rig, sizeof t->rig);
  const SpecNode *set = spec_get(item, "set");
  if (set && string_list(s, set, "path=value string", STUDY_SET_MAX, t->set[0], sizeof t->set[0], &t->nset, err))
    return -1;
  for (int i = 0; i < t->nset; i++)
    if (!strchr(t->set[i], '=')) return spec_fail(err, s, set, "set '%s': expected PATH=VALUE", t->set[i]);
  if (add_command_line_sets(st, t, s, item, err)) return -1;
  Spec *spec = load_test_rig(st, t, s, set ? set : item, err);
  if (!spec) return -1;
  const SpecNode *rig_name = spec_get(spec_root(spec), "rig");
  if (!name) name = rig_name && rig_name->kind == SPEC_SCALAR ? rig_name->text : "";
  int rc = 0;
  if (!name_ok(name))
    rc = spec_fail(err, s, spec_get(item, "name") ? spec_get(item, "name") : item,
                   "test name '%s' must be 1 to %d letters, digits, '_' or '-'", name, STUDY_NAME - 1);
  else snprintf(t->name, sizeof t->name, "%s", name);
  spec_free(spec);
  return rc;
}

static int compile_levels(const Spec *s, const SpecNode *node, StudyParam *p, SpecError *err) {
  if (node->kind != SPEC_SEQ || node->n < 2) return spec_fail(err, s, node, "levels: expected a list of at least 2 numbers");
  p->levels = calloc((size_t)node->n, sizeof *p->levels);
  if (!p->levels) return spec_fail(err, s, node, "out of memory");
  p->nlevel = node->n;
  for (int i = 0; i < node->n; i++) {
    if (spec_node_number(s, node->items[i], &p->levels[i], err)) return -1;
    for (int j = 0; j < i; j++)
      if (p->levels[j] == p->levels[i]) return spec_fail(err, s, node->items[i], "level %.10g is given twice", p->levels[i]);
  }
  p->lo = p->hi = p->levels[0];
  for (int i = 1; i < p->nlevel; i++) p->lo = fmin(p->lo, p->levels[i]), p->hi = fmax(p->hi, p->levels[i]);
  return 0;
}

/* The parameter's base value in every test's rig: the same number in all of them. */
static int parameter_base(Study *st, const Spec *s, const SpecNode *item, StudyParam *p, SpecError *err) {
  const SpecNode *path_node = spec_get(item, "path");
  for (int t = 0; t < st->ntest; t++) {
    Spec *rig = load_test_rig(st, &st->test[t], s, item, err);
    if (!rig) return -1;
    int rc = 0;
    for (int k = 0; rc == 0 && k < p->npath; k++) {
      const SpecNode *n = study_lookup(spec_root(rig), p->path[k]);
      double v = 0.0;
      if (!n) rc = spec_fail(err, s, path_node, "%s: no such value in test %s (%s)", p->path[k], st->test[t].name, st->test[t].rig);
      else if (n->kind != SPEC_SCALAR || number_parse(n->text, &v) || !isfinite(v))
        rc = spec_fail(err, s, path_node, "%s is not a number in test %s (%s); a parameter sets one number", p->path[k],
                       st->test[t].name, st->test[t].rig);
      else if (t == 0 && k == 0) p->base = v;
      else if (v != p->base)
        rc = spec_fail(err, s, path_node, "%s is %.10g in test %s but %.10g in test %s: a parameter has one base value",
                       p->path[k], v, st->test[t].name, p->base, st->test[0].name);
    }
    spec_free(rig);
    if (rc) return -1;
  }
  return 0;
}

static int compile_parameter(Study *st, const Spec *s, const SpecNode *item, StudyParam *p, SpecError *err) {
  static const char *const keys[] = {"name", "path", "unit", "range", "delta", "levels", NULL};
  const char *name = NULL, *unit = NULL;
  if (spec_check_keys(s, item, "parameters[]", keys, err) || spec_string(s, item, "name", 1, &name, err) < 0 ||
      spec_string(s, item, "unit", 0, &unit, err) < 0)
    return -1;
  position_of(s, item, p->at, sizeof p->at);
  if (!name_ok(name))
    return spec_fail(err, s, spec_get(item, "name"), "parameter name '%s' must be 1 to %d letters, digits, '_' or '-'", name,
                     STUDY_NAME - 1);
  snprintf(p->name, sizeof p->name, "%s", name);
  if (unit && strlen(unit) >= sizeof p->unit) return spec_fail(err, s, spec_get(item, "unit"), "unit is too long");
  if (unit) snprintf(p->unit, sizeof p->unit, "%s", unit);
  const SpecNode *path = spec_get(item, "path");
  if (!path) return spec_fail(err, s, item, "missing required key 'path' in parameters[] (a dotted --set path)");
  if (string_list(s, path, "path", STUDY_PATH_MAX, p->path[0], sizeof p->path[0], &p->npath, err)) return -1;
  if (parameter_base(st, s, item, p, err)) return -1;
  const SpecNode *range = spec_get(item, "range"), *delta = spec_get(item, "delta"), *levels = spec_get(item, "levels");
  if (!!range + !!delta + !!levels != 1)
    return spec_fail(err, s, item, "parameter %s needs exactly one of range: [lo, hi], delta: D (about the base %.10g) "
                     "or levels: [...]", p->name, p->base);
  if (range) {
    double r[2];
    if (spec_vector(s, item, "range", 1, 2, r, err)) return -1;
    if (!(r[0] < r[1])) return spec_fail(err, s, range, "range [%.10g, %.10g]: the first must be below the second", r[0], r[1]);
    p->lo = r[0], p->hi = r[1];
  } else if (delta) {
    double d = 0.0;
    if (spec_number(s, item, "delta", 1, &d, err)) return -1;
    if (!(d > 0)) return spec_fail(err, s, delta, "delta must be > 0, got %.10g", d);
    p->lo = p->base - d, p->hi = p->base + d;
  } else if (compile_levels(s, levels, p, err)) {
    return -1;
  }
  return 0;
}

/* "test.kpi" of a target or a plot: the test must be one of the study's. */
static int split_kpi(const Study *st, const Spec *s, const SpecNode *node, char *test, char *kpi, SpecError *err) {
  const char *dot = node->kind == SPEC_SCALAR ? strchr(node->text, '.') : NULL;
  if (!dot || dot == node->text || !dot[1] || (size_t)(dot - node->text) >= STUDY_NAME || strlen(dot + 1) >= STUDY_KPI_NAME)
    return spec_fail(err, s, node, "expected TEST.KPI, e.g. %s.roll_stiffness_Nm_per_deg", st->test[0].name);
  snprintf(test, STUDY_NAME, "%.*s", (int)(dot - node->text), node->text);
  snprintf(kpi, STUDY_KPI_NAME, "%s", dot + 1);
  for (int t = 0; t < st->ntest; t++)
    if (strcmp(st->test[t].name, test) == 0) return 0;
  char names[512] = "";
  for (int t = 0; t < st->ntest; t++)
    snprintf(names + strlen(names), sizeof names - strlen(names), "%s%s", t ? ", " : "", st->test[t].name);
  return spec_fail(err, s, node, "no test named '%s' (the tests: %s)", test, names);
}

static int compile_target(Study *st, const Spec *s, const SpecNode *item, StudyTarget *g, SpecError *err) {
  static const char *const keys[] = {"kpi", "value", "tolerance", "min", "max", NULL};
  if (spec_check_keys(s, item, "targets[]", keys, err)) return -1;
  const SpecNode *kpi = spec_get(item, "kpi"), *tol = spec_get(item, "tolerance");
  if (!kpi) return spec_fail(err, s, item, "missing required key 'kpi' in targets[] (TEST.KPI)");
  if (split_kpi(st, s, kpi, g->test, g->kpi, err)) return -1;
  position_of(s, item, g->at, sizeof g->at);
  const int has_value = spec_get(item, "value") != NULL, has_min = spec_get(item, "min") != NULL,
            has_max = spec_get(item, "max") != NULL;
  double t = 0.0;
  int relative = 0;
  if (tol && (tol->kind != SPEC_SCALAR || number_parse_tolerance(tol->text, &t, &relative)))
    return spec_fail(err, s, tol, "tolerance: expected a number > 0 or a percentage, e.g. 0.5 or 1%%");
  if (has_value) {
    if (has_min || has_max) return spec_fail(err, s, item, "a target has value: (and tolerance:) or min:/max:, not both");
    if (!tol) return spec_fail(err, s, item, "a value target needs a tolerance: (absolute, or a percentage)");
    if (spec_number(s, item, "value", 1, &g->value, err)) return -1;
    g->kind = TARGET_VALUE;
    g->tol = relative ? t * fabs(g->value) : t;
    if (!(g->tol > 0)) return spec_fail(err, s, tol, "a relative tolerance of a target at 0 is 0; give it absolute");
    g->scale = g->tol;
    return 0;
  }
  if (!has_min && !has_max) return spec_fail(err, s, item, "a target needs value: and tolerance:, or min: and/or max:");
  g->kind = TARGET_RANGE;
  g->min = -HUGE_VAL, g->max = HUGE_VAL;
  if (spec_number(s, item, "min", 0, &g->min, err) < 0 || spec_number(s, item, "max", 0, &g->max, err) < 0) return -1;
  if (has_min && has_max && !(g->min < g->max)) return spec_fail(err, s, item, "min %.10g must be below max %.10g", g->min, g->max);
  const double bound = has_min ? g->min : g->max;
  g->scale = tol ? (relative ? t * fabs(bound) : t) : 0.01 * fabs(bound);
  if (!(g->scale > 0)) g->scale = 1.0;
  return 0;
}

static int compile_design(Study *st, const Spec *s, const SpecNode *d, SpecError *err) {
  static const char *const keys[] = {"type", "levels", "samples", "seed", "file", NULL};
  static const char *const types[] = {"full_factorial", "latin_hypercube", "one_at_a_time", "csv", NULL};
  int type = 0;
  if (spec_check_keys(s, d, "design", keys, err) || spec_enum(s, d, "type", 1, types, &type, err)) return -1;
  st->doe = (DoeType)(type + 1);
  const char *need = st->doe == DOE_LATIN_HYPERCUBE ? "samples" : st->doe == DOE_CSV ? "file" : NULL;
  for (const char *const *k = keys + 1; *k; k++) {
    const int mine = (st->doe == DOE_FULL_FACTORIAL && strcmp(*k, "levels") == 0) ||
                     (st->doe == DOE_LATIN_HYPERCUBE && (strcmp(*k, "samples") == 0 || strcmp(*k, "seed") == 0)) ||
                     (st->doe == DOE_CSV && strcmp(*k, "file") == 0);
    if (!mine && spec_get(d, *k)) return spec_fail(err, s, spec_get(d, *k), "'%s' does not apply to design type %s", *k, types[type]);
  }
  if (need && !spec_get(d, need)) return spec_fail(err, s, d, "design type %s needs '%s'", types[type], need);
  st->levels = 3;
  if (spec_int(s, d, "levels", 0, &st->levels, err) < 0) return -1;
  if (st->levels < 2 || st->levels > 100) return spec_fail(err, s, spec_get(d, "levels"), "levels must be 2 to 100, got %d", st->levels);
  if (spec_int(s, d, "samples", 0, &st->samples, err) < 0) return -1;
  if (st->doe == DOE_LATIN_HYPERCUBE && (st->samples < 2 || st->samples > STUDY_DESIGN_MAX))
    return spec_fail(err, s, spec_get(d, "samples"), "samples must be 2 to %d, got %d", STUDY_DESIGN_MAX, st->samples);
  double seed = 1.0;
  if (spec_number(s, d, "seed", 0, &seed, err) < 0) return -1;
  if (!(seed >= 0 && seed <= 9007199254740992.0 && seed == floor(seed)))
    return spec_fail(err, s, spec_get(d, "seed"), "seed must be a whole number from 0 to 2^53");
  st->seed = (uint64_t)seed;
  const char *file = NULL;
  if (spec_string(s, d, "file", 0, &file, err) < 0) return -1;
  if (file) relative_to(st->file, file, st->csv, sizeof st->csv);
  return 0;
}

static int param_index(const Study *st, const char *name) {
  for (int i = 0; i < st->nparam; i++)
    if (strcmp(st->param[i].name, name) == 0) return i;
  return -1;
}

static int compile_optimise(Study *st, const Spec *s, const SpecNode *o, SpecError *err) {
  static const char *const keys[] = {"parameters", "algorithm", "max_evaluations", "xtol", NULL};
  static const char *const algorithms[] = {"bobyqa", "cobyla", "neldermead", "sbplx", NULL};
  StudyOptimise *opt = &st->opt;
  int algorithm = 0;
  if (spec_check_keys(s, o, "optimise", keys, err) || spec_enum(s, o, "algorithm", 0, algorithms, &algorithm, err) < 0)
    return -1;
  position_of(s, o, opt->at, sizeof opt->at);
  if (st->ntarget == 0) return spec_fail(err, s, o, "optimise needs targets: (its objective is their squared misses)");
  opt->enabled = 1;
  opt->algorithm = (OptAlgorithm)algorithm;
  opt->max_evaluations = 100;
  opt->xtol = 1e-4;
  if (spec_int(s, o, "max_evaluations", 0, &opt->max_evaluations, err) < 0 || spec_number(s, o, "xtol", 0, &opt->xtol, err) < 0)
    return -1;
  if (opt->max_evaluations < 1 || opt->max_evaluations > 100000)
    return spec_fail(err, s, spec_get(o, "max_evaluations"), "max_evaluations must be 1 to 100000");
  if (!(opt->xtol > 0 && opt->xtol < 1)) return spec_fail(err, s, spec_get(o, "xtol"), "xtol must be in (0, 1)");
  const SpecNode *ps = spec_get(o, "parameters");
  if (!ps) {
    opt->nparam = st->nparam;
    for (int i = 0; i < st->nparam; i++) opt->param[i] = i;
    return 0;
  }
  if (ps->kind != SPEC_SEQ || ps->n == 0) return spec_fail(err, s, ps, "expected a list of parameter names");
  for (int i = 0; i < ps->n; i++) {
    const int k = ps->items[i]->kind == SPEC_SCALAR ? param_index(st, ps->items[i]->text) : -1;
    if (k < 0) return spec_fail(err, s, ps->items[i], "not a parameter of this study");
    for (int j = 0; j < opt->nparam; j++)
      if (opt->param[j] == k) return spec_fail(err, s, ps->items[i], "parameter %s is named twice", st->param[k].name);
    opt->param[opt->nparam++] = k;
  }
  return 0;
}

static int compile_list(Study *st, const Spec *s, const char *key, int max, SpecError *err,
                        int (*one)(Study *, const Spec *, const SpecNode *, int, SpecError *)) {
  const SpecNode *list = spec_get(spec_root(s), key);
  if (!list) return 0;
  if (list->kind != SPEC_SEQ || list->n == 0) return spec_fail(err, s, list, "%s: expected a list", key);
  if (list->n > max) return spec_fail(err, s, list, "%s: at most %d, got %d", key, max, list->n);
  for (int i = 0; i < list->n; i++)
    if (one(st, s, list->items[i], i, err)) return -1;
  return 0;
}

static int one_test(Study *st, const Spec *s, const SpecNode *item, int i, SpecError *err) {
  if (compile_test(st, s, item, &st->test[i], err)) return -1;
  for (int j = 0; j < i; j++)
    if (strcmp(st->test[j].name, st->test[i].name) == 0)
      return spec_fail(err, s, item, "two tests are named %s; give one a name:", st->test[i].name);
  st->ntest = i + 1;
  return 0;
}

static int one_param(Study *st, const Spec *s, const SpecNode *item, int i, SpecError *err) {
  st->nparam = i + 1; /* so that study_free frees its levels whatever happens */
  if (compile_parameter(st, s, item, &st->param[i], err)) return -1;
  if (param_index(st, st->param[i].name) != i) return spec_fail(err, s, item, "two parameters are named %s", st->param[i].name);
  return 0;
}

static int one_target(Study *st, const Spec *s, const SpecNode *item, int i, SpecError *err) {
  if (compile_target(st, s, item, &st->target[i], err)) return -1;
  st->ntarget = i + 1;
  return 0;
}

static int one_plot(Study *st, const Spec *s, const SpecNode *item, int i, SpecError *err) {
  char test[STUDY_NAME], kpi[STUDY_KPI_NAME];
  if (split_kpi(st, s, item, test, kpi, err)) return -1;
  snprintf(st->plot[i], sizeof st->plot[i], "%s.%s", test, kpi);
  st->nplot = i + 1;
  return 0;
}

/* FNV-1a over a spec tree: what a test runs, includes and sets applied. */
static uint64_t fnv(uint64_t h, const void *data, size_t n) {
  const unsigned char *p = data;
  for (size_t i = 0; i < n; i++) h = (h ^ p[i]) * 0x100000001b3ULL;
  return h;
}

static uint64_t hash_tree(uint64_t h, const SpecNode *n) {
  const int kind = (int)n->kind;
  h = fnv(h, &kind, sizeof kind);
  if (n->kind == SPEC_SCALAR) return fnv(h, n->text, strlen(n->text) + 1);
  for (int i = 0; i < n->n; i++) {
    if (n->kind == SPEC_MAP) h = fnv(h, n->keys[i]->text, strlen(n->keys[i]->text) + 1);
    h = hash_tree(h, n->items[i]);
  }
  return h;
}

static int fingerprint(Study *st, const Spec *s, SpecError *err) {
  uint64_t h = 0xcbf29ce484222325ULL;
  h = fnv(h, st->name, strlen(st->name) + 1);
  for (int t = 0; t < st->ntest; t++) {
    Spec *rig = load_test_rig(st, &st->test[t], s, spec_root(s), err);
    if (!rig) return -1;
    h = fnv(h, st->test[t].name, strlen(st->test[t].name) + 1);
    h = hash_tree(h, spec_root(rig));
    spec_free(rig);
  }
  for (int i = 0; i < st->nparam; i++) {
    h = fnv(h, st->param[i].name, strlen(st->param[i].name) + 1);
    h = fnv(h, st->param[i].unit, strlen(st->param[i].unit) + 1);
    for (int k = 0; k < st->param[i].npath; k++) h = fnv(h, st->param[i].path[k], strlen(st->param[i].path[k]) + 1);
  }
  h = fnv(h, &st->ndesign, sizeof st->ndesign);
  for (long i = 0; i < (long)st->ndesign * st->nparam; i++) h = fnv(h, &st->x[i], sizeof st->x[i]);
  st->fingerprint = h;
  return 0;
}

int study_compile(const char *path, const char *include_root, const char *const *sets, int nset, Study *st, SpecError *err) {
  memset(st, 0, sizeof *st);
  cli_sets = sets, cli_nset = nset;
  if (nset > 16) {
    snprintf(err->msg, sizeof err->msg, "ctbarig study: at most 16 --set, got %d", nset);
    return -1;
  }
  for (int i = 0; i < nset; i++) {
    if (strlen(sets[i]) >= sizeof st->cli_set[0]) {
      snprintf(err->msg, sizeof err->msg, "--set %.100s...: too long", sets[i]);
      return -1;
    }
    snprintf(st->cli_set[i], sizeof st->cli_set[0], "%s", sets[i]);
  }
  st->ncli_set = nset;
  st->include_root = include_root;
  snprintf(st->file, sizeof st->file, "%s", path);
  if (!realpath(path, st->abs_file)) snprintf(st->abs_file, sizeof st->abs_file, "%s", path);
  Spec *s = spec_load_in(path, include_root, err);
  if (!s) return -1;
  const SpecNode *root = spec_root(s);
  const char *name = NULL;
  int rc = spec_check_keys(s, root, "the study file", TOP_KEYS, err) || spec_string(s, root, "study", 1, &name, err) < 0;
  if (!rc && !name_ok(name))
    rc = spec_fail(err, s, spec_get(root, "study"), "study name '%s' must be 1 to %d letters, digits, '_' or '-'", name,
                   STUDY_NAME - 1);
  if (!rc) snprintf(st->name, sizeof st->name, "%s", name);
  if (!rc && !spec_get(root, "tests")) rc = spec_fail(err, s, root, "missing required key 'tests' (the rig files every design runs)");
  if (!rc && !spec_get(root, "parameters")) rc = spec_fail(err, s, root, "missing required key 'parameters'");
  rc = rc || compile_list(st, s, "tests", STUDY_TEST_MAX, err, one_test) ||
       compile_list(st, s, "parameters", STUDY_PARAM_MAX, err, one_param) ||
       compile_list(st, s, "targets", STUDY_TARGET_MAX, err, one_target) || compile_list(st, s, "plots", 64, err, one_plot);
  const SpecNode *design = spec_get(root, "design"), *opt = spec_get(root, "optimise");
  if (!rc && !design && !opt) rc = spec_fail(err, s, root, "a study needs design: (its designs) or optimise: or both");
  st->timeout = STUDY_TIMEOUT_DEFAULT;
  if (!rc && spec_number(s, root, "timeout", 0, &st->timeout, err) < 0) rc = -1;
  if (!rc && !(st->timeout >= 0 && st->timeout <= 1e6))
    rc = spec_fail(err, s, spec_get(root, "timeout"), "timeout must be 0 (none) to 1e6 s, got %g", st->timeout);
  if (!rc && design) rc = compile_design(st, s, design, err);
  if (!rc && opt) rc = compile_optimise(st, s, opt, err);
  if (!rc) rc = study_make_designs(st, err) || fingerprint(st, s, err);
  spec_free(s);
  if (rc) study_free(st);
  return rc ? -1 : 0;
}

void study_free(Study *st) {
  for (int i = 0; i < st->nparam; i++) free(st->param[i].levels), st->param[i].levels = NULL;
  free(st->x);
  st->x = NULL;
}
