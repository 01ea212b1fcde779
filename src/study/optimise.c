/* optimise.c (study): target seeking with a derivative-free optimiser from NLopt (BOBYQA by
 * default; COBYLA, Nelder-Mead, Sbplx), over the chosen parameters within their ranges.
 *
 * The objective is the sum over the targets of the squared miss in units of the target's scale:
 * ((kpi - value) / tolerance)^2 for a value target, ((min - kpi) / scale)^2 below a min and
 * ((kpi - max) / scale)^2 above a max (scale: the target's tolerance, else 1 % of the bound),
 * 1e12 per target for a design whose test did not give the KPI. Each evaluation is one design
 * through every test, its tests in parallel in the engine's workers; all of them go to
 * DIR/optimise.csv in the order NLopt asked for them (NLopt is deterministic: the same study
 * gives the same file). The best design is written as one rig file per test (the base rig
 * plus its overrides, study_write_rig) in DIR/best/ and run there in full by `ctbarig run`.
 *
 * Every evaluation is journalled as it completes: DIR/optimise.jsonl, a header with the study's
 * fingerprint, then one line per evaluation (the design, exact, and every test's result,
 * exact), appended and flushed. An optimisation run again into DIR (after a kill, a crash, or
 * to see it again) takes an evaluation NLopt asks for from the journal when the journal has
 * that design bit for bit, and runs the others: NLopt is deterministic, so it asks for the
 * same designs, gets the same numbers, and writes the same optimise.csv and best design. A
 * last line cut short is dropped; a journal of another study is replaced. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <jansson.h>
#include <nlopt.h>

#include "output/output.h"
#include "study/study.h"
#include "util/file.h"

#define MISSING_PENALTY 1e12

double study_objective(const Study *st, const TestResult *tests) {
  double f = 0.0;
  for (int i = 0; i < st->ntarget; i++) {
    const StudyTarget *g = &st->target[i];
    int t = 0;
    while (strcmp(st->test[t].name, g->test)) t++;
    const double v = study_kpi_value(&tests[t], g->kpi);
    double miss = 0.0;
    if (!isfinite(v)) {
      f += MISSING_PENALTY;
      continue;
    }
    if (g->kind == TARGET_VALUE) miss = (v - g->value) / g->scale;
    else if (v < g->min) miss = (g->min - v) / g->scale;
    else if (v > g->max) miss = (v - g->max) / g->scale;
    f += miss * miss;
  }
  return f;
}

/* ---- the journal ---- */

typedef struct {
  int n, cap;
  double *x;          /* n designs of nparam values */
  TestResult *r;      /* n x ntest */
  FILE *f;            /* appended */
  char *path;
} OptJournal;

static char *journal_header(const Study *st) {
  char *text = malloc(256);
  if (text)
    snprintf(text, 256, "{\"optimise\":\"%s\",\"fingerprint\":\"%016llx\",\"parameters\":%d,\"tests\":%d}", st->name,
             (unsigned long long)st->fingerprint, st->nparam, st->ntest);
  return text;
}

static char *journal_line(const Study *st, const double *x, const TestResult *r) {
  json_t *xs = json_array(), *tests = json_array();
  for (int j = 0; xs && j < st->nparam; j++) json_array_append_new(xs, json_real(x[j]));
  for (int t = 0; tests && t < st->ntest; t++) json_array_append_new(tests, study_test_json(&r[t]));
  json_t *line = json_pack("{s:o, s:o}", "x", xs, "tests", tests);
  char *text = line ? json_dumps(line, JSON_COMPACT | JSON_PRESERVE_ORDER | JSON_REAL_PRECISION(17)) : NULL;
  json_decref(line);
  return text;
}

static int journal_push(OptJournal *J, const Study *st, const double *x, const TestResult *r) {
  if (J->n == J->cap) {
    const int cap = J->cap ? 2 * J->cap : 64;
    double *nx = realloc(J->x, (size_t)cap * (size_t)(st->nparam + 1) * sizeof *nx);
    if (nx) J->x = nx;
    TestResult *nr = nx ? realloc(J->r, (size_t)cap * (size_t)st->ntest * sizeof *nr) : NULL;
    if (!nr) return -1;
    J->r = nr, J->cap = cap;
  }
  memcpy(J->x + (size_t)J->n * st->nparam, x, (size_t)st->nparam * sizeof *x);
  memcpy(J->r + (size_t)J->n * st->ntest, r, (size_t)st->ntest * sizeof *r);
  J->n++;
  return 0;
}

/* One line into the journal's memory; -1 if it is not an evaluation of this study. */
static int journal_parse(OptJournal *J, const Study *st, const char *line, double *x, TestResult *r) {
  json_error_t je;
  json_t *j = json_loads(line, 0, &je), *xs = json_object_get(j, "x"), *tests = json_object_get(j, "tests");
  int rc = json_array_size(xs) == (size_t)st->nparam && json_array_size(tests) == (size_t)st->ntest ? 0 : -1;
  for (int k = 0; rc == 0 && k < st->nparam; k++) {
    const json_t *v = json_array_get(xs, (size_t)k);
    if (json_is_number(v)) x[k] = json_number_value(v);
    else rc = -1;
  }
  for (int t = 0; rc == 0 && t < st->ntest; t++) rc = study_test_from_json(json_array_get(tests, (size_t)t), &r[t]);
  if (rc == 0) rc = journal_push(J, st, x, r);
  json_decref(j);
  return rc;
}

/* Reads DIR/optimise.jsonl (the complete lines of this study's), rewrites it with them (a line
 * cut short dropped) and opens it for appending. 0, or -1 with err. */
static int journal_open(OptJournal *J, const Study *st, const char *dir, char *err, size_t errlen) {
  memset(J, 0, sizeof *J);
  J->path = output_join(dir, "optimise.jsonl");
  char *header = journal_header(st), *text = NULL, why[256], *tmp = J->path ? malloc(strlen(J->path) + 5) : NULL;
  double *x = calloc((size_t)st->nparam + 1, sizeof *x);
  TestResult *r = calloc((size_t)st->ntest, sizeof *r);
  size_t len = 0;
  int rc = header && tmp && x && r ? 0 : -1;
  if (rc) snprintf(err, errlen, "out of memory");
  struct stat sb;
  if (rc == 0 && stat(J->path, &sb) == 0 && file_read(J->path, FILE_READ_MAX, &text, &len, why, sizeof why))
    rc = -1, snprintf(err, errlen, "%s: cannot read: %s", J->path, why);
  const size_t hl = header ? strlen(header) : 0;
  if (rc == 0 && text && len > hl && strncmp(text, header, hl) == 0 && text[hl] == '\n') /* this study's: its complete lines */
    for (char *p = text + hl + 1, *end; (end = strchr(p, '\n')); p = end + 1) {
      *end = '\0';
      if (journal_parse(J, st, p, x, r)) break;
    }
  free(text);
  if (rc == 0) {
    sprintf(tmp, "%s.tmp", J->path);
    FILE *f = fopen(tmp, "w");
    int bad = !f || fprintf(f, "%s\n", header) < 0;
    for (int i = 0; !bad && i < J->n; i++) {
      char *line = journal_line(st, J->x + (size_t)i * st->nparam, J->r + (size_t)i * st->ntest);
      bad = !line || fprintf(f, "%s\n", line) < 0;
      free(line);
    }
    if (f && output_fclose(f, tmp, why, sizeof why)) bad = 1;
    if (bad || rename(tmp, J->path) || !(J->f = fopen(J->path, "a")))
      rc = -1, snprintf(err, errlen, "%s: cannot write: %s", J->path, strerror(errno));
  }
  free(header), free(tmp), free(x), free(r);
  return rc;
}

/* The journalled results of design x (nparam values), the hint-th evaluation first. */
static const TestResult *journal_find(const OptJournal *J, const Study *st, const double *x, int hint) {
  const size_t size = (size_t)st->nparam * sizeof *x;
  if (hint >= 0 && hint < J->n && memcmp(J->x + (size_t)hint * st->nparam, x, size) == 0) return J->r + (size_t)hint * st->ntest;
  for (int i = 0; i < J->n; i++)
    if (memcmp(J->x + (size_t)i * st->nparam, x, size) == 0) return J->r + (size_t)i * st->ntest;
  return NULL;
}

static int journal_append(OptJournal *J, const Study *st, const double *x, const TestResult *r, char *err, size_t errlen) {
  char *line = journal_line(st, x, r);
  const int bad = !line || fprintf(J->f, "%s\n", line) < 0 || fflush(J->f) || ferror(J->f) || journal_push(J, st, x, r);
  free(line);
  if (bad) snprintf(err, errlen, "%s: write failed: %s", J->path, strerror(errno));
  return bad ? -1 : 0;
}

static void journal_close(OptJournal *J) {
  if (J->f) fclose(J->f);
  free(J->x), free(J->r), free(J->path);
  memset(J, 0, sizeof *J);
}

typedef struct {
  Engine *e;
  const Study *st;
  double *x;          /* the full design being evaluated (the other parameters at x0's) */
  TestResult *r;      /* ntest */
  FILE *csv;
  int count;
  double best_f;
  double *best;
  int failed;         /* the engine failed: stop */
  char *err;
  size_t errlen;
  OptJournal journal;
  int replayed;       /* evaluations taken from the journal */
  nlopt_opt nl;
} OptState;

static void csv_header(FILE *f, const Study *st) {
  fputs("evaluation", f);
  for (int j = 0; j < st->nparam; j++) fprintf(f, ",%s", st->param[j].name);
  fputs(",objective,targets", f);
  for (int i = 0; i < st->ntarget; i++) fprintf(f, ",%s.%s", st->target[i].test, st->target[i].kpi);
  fputs(",status\n", f);
}

static void csv_row(FILE *f, const OptState *o, double obj) {
  const Study *st = o->st;
  fprintf(f, "%d", o->count);
  for (int j = 0; j < st->nparam; j++) fprintf(f, ",%.10g", o->x[j]);
  fprintf(f, ",%.10g,%s", obj, study_targets_met(st, o->r) ? "met" : "missed");
  for (int i = 0; i < st->ntarget; i++) {
    int t = 0;
    while (strcmp(st->test[t].name, st->target[i].test)) t++;
    const double v = study_kpi_value(&o->r[t], st->target[i].kpi);
    fputc(',', f);
    if (isfinite(v)) fprintf(f, "%.10g", v);
  }
  int all = 1;
  for (int t = 0; t < st->ntest; t++) all &= o->r[t].status == TEST_OK;
  fprintf(f, ",%s\n", all ? "ok" : "failed");
}

static double objective(unsigned n, const double *v, double *grad, void *data) {
  OptState *o = data;
  (void)grad;
  for (unsigned k = 0; k < n; k++) o->x[o->st->opt.param[k]] = v[k];
  const int id = -(++o->count);
  const TestResult *kept = journal_find(&o->journal, o->st, o->x, o->count - 1);
  if (kept) {
    memcpy(o->r, kept, (size_t)o->st->ntest * sizeof *o->r);
    o->replayed++;
  } else if (engine_run(o->e, 1, &id, o->x, 1, o->r, NULL, NULL, o->err, o->errlen) ||
             journal_append(&o->journal, o->st, o->x, o->r, o->err, o->errlen)) {
    o->failed = 1;
    nlopt_force_stop(o->nl);
    return HUGE_VAL;
  }
  const double f = study_objective(o->st, o->r);
  csv_row(o->csv, o, f);
  if (f < o->best_f) {
    o->best_f = f;
    memcpy(o->best, o->x, (size_t)o->st->nparam * sizeof *o->best);
  }
  if (isatty(STDERR_FILENO))
    fprintf(stderr, "\rctbarig study %s: optimising, evaluation %d, objective %.6g (best %.6g)   ", o->st->name, o->count, f,
            o->best_f);
  return f;
}

static nlopt_algorithm algorithm_of(OptAlgorithm a) {
  static const nlopt_algorithm list[] = {NLOPT_LN_BOBYQA, NLOPT_LN_COBYLA, NLOPT_LN_NELDERMEAD, NLOPT_LN_SBPLX};
  return list[a];
}

static const char *algorithm_name(OptAlgorithm a) {
  static const char *const names[] = {"bobyqa", "cobyla", "neldermead", "sbplx"};
  return names[a];
}

/* The best design's rig files and their full runs in DIR/best/: the rigs' paths and statuses. */
static int write_best(const Study *st, const char *dir, const double *best, json_t *runs, char *err, size_t errlen) {
  char *bdir = output_join(dir, "best");
  if (!bdir || (mkdir(bdir, 0777) && errno != EEXIST)) {
    snprintf(err, errlen, "%s: cannot create", bdir ? bdir : "best");
    free(bdir);
    return -1;
  }
  int rc = 0;
  for (int t = 0; rc == 0 && t < st->ntest; t++) {
    char rig[4400], out[4400], log[4400];
    snprintf(rig, sizeof rig, "%s/%s.yaml", bdir, st->test[t].name);
    snprintf(out, sizeof out, "%s/%s", bdir, st->test[t].name);
    snprintf(log, sizeof log, "%s/%s.out", bdir, st->test[t].name);
    rc = study_write_rig(st, t, best, rig, err, errlen);
    char *argv[] = {(char *)st->exe, "run", rig, "--out", out, "--no-compare", "--quiet", NULL};
    const int exit_code = rc == 0 ? study_spawn(argv, log, err, errlen) : -1;
    if (rc == 0 && exit_code < 0) rc = -1;
    if (rc == 0)
      json_array_append_new(runs, json_pack("{s:s, s:s, s:s, s:i}", "test", st->test[t].name, "rig", rig, "run", out, "exit",
                                            exit_code));
  }
  free(bdir);
  return rc;
}

int study_optimise(Engine *e, const Study *st, const char *dir, const double *x0, double *best, char **json, char *err,
                   size_t errlen) {
  const StudyOptimise *opt = &st->opt;
  const unsigned n = (unsigned)opt->nparam;
  double lb[STUDY_PARAM_MAX], ub[STUDY_PARAM_MAX], v[STUDY_PARAM_MAX], f = HUGE_VAL;
  OptState o = {e, st, calloc((size_t)st->nparam + 1, sizeof(double)), calloc((size_t)st->ntest, sizeof(TestResult)), NULL,
                0, HUGE_VAL, best, 0, err, errlen, {0, 0, NULL, NULL, NULL, NULL}, 0, NULL};
  char *csv_path = output_join(dir, "optimise.csv"), *tmp = csv_path ? malloc(strlen(csv_path) + 5) : NULL;
  if (tmp) sprintf(tmp, "%s.tmp", csv_path);
  o.csv = tmp ? fopen(tmp, "w") : NULL;
  nlopt_opt nl = nlopt_create(algorithm_of(opt->algorithm), n);
  o.nl = nl;
  int rc = o.x && o.r && o.csv && nl ? 0 : -1;
  if (rc) snprintf(err, errlen, "optimise: cannot start (out of memory, or %s cannot be written)", csv_path ? csv_path : "optimise.csv");
  if (rc == 0 && journal_open(&o.journal, st, dir, err, errlen)) rc = -1;
  if (rc == 0 && o.journal.n)
    fprintf(stderr, "ctbarig study %s: %d evaluations in %s, taken from it where NLopt asks for them again\n", st->name,
            o.journal.n, o.journal.path);
  if (rc == 0) {
    memcpy(o.x, x0, (size_t)st->nparam * sizeof *o.x);
    memcpy(best, x0, (size_t)st->nparam * sizeof *best);
    csv_header(o.csv, st);
    for (unsigned k = 0; k < n; k++) {
      const StudyParam *p = &st->param[opt->param[k]];
      lb[k] = p->lo, ub[k] = p->hi, v[k] = fmin(fmax(x0[opt->param[k]], p->lo), p->hi);
    }
    nlopt_set_lower_bounds(nl, lb);
    nlopt_set_upper_bounds(nl, ub);
    nlopt_set_min_objective(nl, objective, &o);
    nlopt_set_xtol_rel(nl, opt->xtol);
    nlopt_set_maxeval(nl, opt->max_evaluations);
  }
  const nlopt_result result = rc == 0 ? nlopt_optimize(nl, v, &f) : NLOPT_FAILURE;
  if (rc == 0 && isatty(STDERR_FILENO)) fprintf(stderr, "\n");
  if (rc == 0 && o.failed) rc = -1;
  if (rc == 0 && result < 0 && o.count == 0) rc = -1, snprintf(err, errlen, "optimise: NLopt failed: %s", nlopt_result_to_string(result));
  if (o.csv) {
    char werr[512];
    const int closed = output_fclose(o.csv, tmp, werr, sizeof werr);
    if (rc == 0 && closed) rc = -1, snprintf(err, errlen, "%s", werr);
    if (rc == 0 && rename(tmp, csv_path)) rc = -1, snprintf(err, errlen, "%s: cannot rename", tmp);
  }
  json_t *runs = json_array(), *bestj = json_object(), *startj = json_object(), *kpis = json_object();
  if (rc == 0) rc = write_best(st, dir, best, runs, err, errlen);
  if (rc == 0) { /* the best design's target KPIs (the runs in best/ give the same) */
    memcpy(o.x, best, (size_t)st->nparam * sizeof *o.x);
    const int id = -(o.count + 1);
    const TestResult *kept = journal_find(&o.journal, st, o.x, -1); /* it was evaluated: the same numbers */
    if (kept) memcpy(o.r, kept, (size_t)st->ntest * sizeof *o.r);
    else rc = engine_run(e, 1, &id, o.x, 1, o.r, NULL, NULL, err, errlen);
    for (int i = 0; rc == 0 && i < st->ntarget; i++) {
      int t = 0;
      char name[STUDY_NAME + STUDY_KPI_NAME + 2];
      while (strcmp(st->test[t].name, st->target[i].test)) t++;
      snprintf(name, sizeof name, "%s.%s", st->target[i].test, st->target[i].kpi);
      const double k = study_kpi_value(&o.r[t], st->target[i].kpi);
      json_object_set_new(kpis, name, isfinite(k) ? json_real(k) : json_null());
    }
  }
  for (int j = 0; j < st->nparam; j++) {
    json_object_set_new(bestj, st->param[j].name, json_real(best[j]));
    json_object_set_new(startj, st->param[j].name, json_real(x0[j]));
  }
  json_t *names = json_array();
  for (unsigned k = 0; k < n; k++) json_array_append_new(names, json_string(st->param[opt->param[k]].name));
  json_t *j = json_pack("{s:s, s:o, s:i, s:f, s:s, s:i, s:i, s:f, s:o, s:o, s:o, s:b, s:o}", "algorithm",
                        algorithm_name(opt->algorithm), "parameters", names, "max_evaluations", opt->max_evaluations, "xtol",
                        opt->xtol, "result", nlopt_result_to_string(result), "evaluations", o.count, "from_journal", o.replayed,
                        "objective", o.best_f, "start", startj, "best", bestj, "best_kpis", kpis, "targets_met",
                        rc == 0 && study_targets_met(st, o.r) == 1, "best_runs", runs);
  *json = j ? json_dumps(j, JSON_COMPACT | JSON_REAL_PRECISION(17)) : NULL;
  json_decref(j);
  if (rc == 0)
    fprintf(stderr, "ctbarig study %s: optimum after %d evaluations (%s): objective %.6g; rigs and runs in %s/best/\n", st->name,
            o.count, nlopt_result_to_string(result), o.best_f, dir);
  if (nl) nlopt_destroy(nl);
  journal_close(&o.journal);
  free(o.x), free(o.r), free(csv_path), free(tmp);
  return rc;
}
