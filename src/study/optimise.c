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
 * plus its overrides, study_write_rig) in DIR/best/ and run there in full by `ctbarig run`. */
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
  if (engine_run(o->e, 1, &id, o->x, 1, o->r, NULL, NULL, o->err, o->errlen)) {
    o->failed = 1;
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
                0, HUGE_VAL, best, 0, err, errlen};
  char *csv_path = output_join(dir, "optimise.csv"), *tmp = csv_path ? malloc(strlen(csv_path) + 5) : NULL;
  if (tmp) sprintf(tmp, "%s.tmp", csv_path);
  o.csv = tmp ? fopen(tmp, "w") : NULL;
  nlopt_opt nl = nlopt_create(algorithm_of(opt->algorithm), n);
  int rc = o.x && o.r && o.csv && nl ? 0 : -1;
  if (rc) snprintf(err, errlen, "optimise: cannot start (out of memory, or %s cannot be written)", csv_path ? csv_path : "optimise.csv");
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
  if (rc == 0) { /* the best design's target KPIs, from a fresh evaluation (the runs in best/ give the same) */
    memcpy(o.x, best, (size_t)st->nparam * sizeof *o.x);
    const int id = -(o.count + 1);
    rc = engine_run(e, 1, &id, o.x, 1, o.r, NULL, NULL, err, errlen);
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
  json_t *j = json_pack("{s:s, s:o, s:i, s:f, s:s, s:i, s:f, s:o, s:o, s:o, s:b, s:o}", "algorithm", algorithm_name(opt->algorithm),
                        "parameters", names, "max_evaluations", opt->max_evaluations, "xtol", opt->xtol, "result",
                        nlopt_result_to_string(result), "evaluations", o.count, "objective", o.best_f, "start", startj, "best",
                        bestj, "best_kpis", kpis, "targets_met", rc == 0 && study_targets_met(st, o.r) == 1, "best_runs", runs);
  *json = j ? json_dumps(j, JSON_COMPACT | JSON_REAL_PRECISION(17)) : NULL;
  json_decref(j);
  if (rc == 0)
    fprintf(stderr, "ctbarig study %s: optimum after %d evaluations (%s): objective %.6g; rigs and runs in %s/best/\n", st->name,
            o.count, nlopt_result_to_string(result), o.best_f, dir);
  if (nl) nlopt_destroy(nl);
  free(o.x), free(o.r), free(csv_path), free(tmp);
  return rc;
}
