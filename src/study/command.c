/* command.c (study): the command line of design studies.
 *
 *   ctbarig study STUDY.yaml [--out DIR] [--jobs N] [--shard I/N] [--keep-runs] [--set ...]
 *                 [--verify-fe [--nlgeom] [--mesh-size MM]] [--include-root DIR]
 *   ctbarig study STUDY.yaml --slurm [--shards N] [--submit] [--out DIR] [--jobs N]
 *   ctbarig study merge SHARD_DIR... --out DIR
 *
 * The order of a study: compile the file (exit 2 with FILE:LINE:COL), fork the workers, check
 * every design of this shard (exit 2, nothing written, if one does not compile), open DIR
 * (lock, journal: designs already complete are skipped), run the rest, then write results.csv,
 * the sensitivities and plots (from this process only), the optimisation and the FE check,
 * study.json. Exit 0 when the study is complete (designs that failed are rows of results.csv
 * with their status, not a failure of the study: a Slurm merge waits on afterok), 1 usage, 2
 * a bad study file or design, 3 the study could not be completed or written. */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include <getopt.h>
#include <jansson.h>

#include "cli/cli.h"
#include "output/output.h"
#include "report/report.h"
#include "study/study.h"
#include "util/number.h"

#define EXIT_USAGE 1
#define EXIT_INPUT 2
#define EXIT_RUN 3

static const char *const USAGE =
    "usage: ctbarig study STUDY.yaml [--out DIR] [--jobs N] [--shard I/N] [--keep-runs]\n"
    "                     [--set [TEST:]PATH=VALUE ...] [--verify-fe [--nlgeom] [--mesh-size MM]]\n"
    "                     [--include-root DIR] [--timeout S]\n"
    "       ctbarig study STUDY.yaml --slurm [--shards N] [--submit] [--out DIR] [--jobs N]\n"
    "       ctbarig study merge SHARD_DIR... --out DIR\n"
    "\n"
    "Runs every design of the study file through every test (rig file) it names, in a pool of\n"
    "worker processes, and writes DIR (default out/STUDYNAME):\n"
    "  results.csv        one row per design: id, the parameters, targets met, and per test its\n"
    "                     status, every KPI with its unit and the message of a failed one\n"
    "  study.json         the study, counts, wall time, the engine\n"
    "  sensitivity.csv    one-at-a-time swings, or standardised regression coefficients\n"
    "  plots/             tornado_TEST.KPI.png and scatter_TEST.KPI.png per KPI\n"
    "  designs.jsonl      the journal: a study run again into DIR skips the designs it has\n"
    "  optimise.csv, best/  with optimise: every evaluation; the best design's rig files and runs\n"
    "  fe.csv             with --verify-fe: the beam model's KPIs beside CalculiX's shells\n"
    "\n"
    "options:\n"
    "  --jobs N           worker processes (default: the number of cores)\n"
    "  --set PATH=VALUE   override every test's rig (TEST:PATH=VALUE: only that test's), after\n"
    "                     the test's own set: e.g. --set opposite:test.points=9 for a quick look\n"
    "  --shard I/N        only the designs whose id - 1 is I - 1 modulo N (1 <= I <= N)\n"
    "  --timeout S        the most one test of a design may take, in s (default: the study's\n"
    "                     timeout:, else 600; 0: no limit): past it the test is stopped and\n"
    "                     fails with why, the other designs go on\n"
    "  --keep-runs        also keep every design's run directories (DIR/runs/ID/TEST/, each\n"
    "                     run by `ctbarig run` in a process of its own, with its rig file)\n"
    "  --verify-fe        run the whole-axle CalculiX deck (export-ccx --run) of the base and\n"
    "                     the best design for every CTBA wheel-travel test; --nlgeom for the\n"
    "                     nonlinear deck, --mesh-size MM (default 20)\n"
    "  --slurm            write DIR/slurm/array.sbatch (one array task per shard),\n"
    "                     merge.sbatch and submit.sh; --shards N (default 16), --submit runs\n"
    "                     sbatch (the merge with --dependency=afterok)\n"
    "  merge DIR...       the journals of the shards into --out DIR (results, plots, study.json)\n"
    "\n"
    "Exit status: 0 the study is complete (failed designs are in results.csv), 1 usage error,\n"
    "2 invalid study file or a design that does not compile, 3 the study could not be completed.\n";

typedef struct {
  const char *file;
  const char *out;
  const char *include_root;
  int jobs;
  int shard, nshard;
  int keep_runs;
  int verify_fe, nlgeom;
  double mesh_size;
  double timeout;              /* --timeout, or < 0: the study file's */
  int slurm, shards, submit;
  int merge;
  const char **dirs;
  int ndir;
  const char **sets;
  int nset;
} StudyArgs;

static int usage_error(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
static int usage_error(const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  fprintf(stderr, "ctbarig study: ");
  vfprintf(stderr, fmt, ap);
  fprintf(stderr, "\n(see 'ctbarig study --help')\n");
  va_end(ap);
  return EXIT_USAGE;
}

static int whole(const char *text, int lo, int hi, int *out) {
  double v = 0.0;
  if (number_parse(text, &v) || v != floor(v) || v < lo || v > hi) return -1;
  *out = (int)v;
  return 0;
}

static int parse_shard(const char *text, StudyArgs *a) {
  const char *slash = strchr(text, '/');
  char i[32];
  if (!slash || (size_t)(slash - text) >= sizeof i) return -1;
  snprintf(i, sizeof i, "%.*s", (int)(slash - text), text);
  if (whole(i, 1, STUDY_DESIGN_MAX, &a->shard) || whole(slash + 1, 1, STUDY_DESIGN_MAX, &a->nshard)) return -1;
  return a->shard <= a->nshard ? 0 : -1;
}

static int parse(int argc, char **argv, StudyArgs *a) {
  memset(a, 0, sizeof *a);
  a->mesh_size = 20.0;
  a->timeout = -1.0;
  a->shards = 16;
  const long cores = sysconf(_SC_NPROCESSORS_ONLN);
  a->jobs = cores > 0 ? (int)cores : 1;
  a->dirs = calloc((size_t)argc, sizeof *a->dirs);
  a->sets = calloc((size_t)argc, sizeof *a->sets);
  if (!a->dirs || !a->sets) return usage_error("out of memory");
  enum { OUT = CLI_OPT_OWN, JOBS, SHARD, SHARDS, MESH, TIMEOUT, KEEP, VERIFY, NLGEOM, SLURM, SUBMIT };
  static const struct option options[] = {
      {"out", required_argument, NULL, OUT},        {"jobs", required_argument, NULL, JOBS},
      {"shard", required_argument, NULL, SHARD},    {"shards", required_argument, NULL, SHARDS},
      {"mesh-size", required_argument, NULL, MESH}, {"timeout", required_argument, NULL, TIMEOUT},
      {"keep-runs", no_argument, NULL, KEEP},       {"verify-fe", no_argument, NULL, VERIFY},
      {"nlgeom", no_argument, NULL, NLGEOM},        {"slurm", no_argument, NULL, SLURM},
      {"submit", no_argument, NULL, SUBMIT},        {"set", required_argument, NULL, CLI_OPT_SET},
      {"include-root", required_argument, NULL, CLI_OPT_INCLUDE_ROOT},
      {"help", no_argument, NULL, 'h'},             {0}};
  /* getopt over "study ARGS" or "merge ARGS" (argv[0] the command, as the other commands') */
  a->merge = argc > 2 && strcmp(argv[2], "merge") == 0;
  const int skip = a->merge ? 2 : 1;
  int rc = 0, c;
  double v = 0.0;
  optind = 0;
  while (rc == 0 && (c = cli_getopt(argc - skip, argv + skip, options, &rc)) != -1) {
    if (c == 'h') {
      fputs(USAGE, stdout);
      exit(0);
    } else if (c == OUT) a->out = optarg;
    else if (c == CLI_OPT_SET) {
      if (!strchr(optarg, '=')) return usage_error("--set needs [TEST:]PATH=VALUE, got '%s'", optarg);
      a->sets[a->nset++] = optarg;
    } else if (c == CLI_OPT_INCLUDE_ROOT) a->include_root = optarg;
    else if (c == JOBS) {
      if (whole(optarg, 1, 1024, &a->jobs)) return usage_error("--jobs needs a whole number from 1 to 1024, got '%s'", optarg);
    } else if (c == SHARDS) {
      if (whole(optarg, 1, 10000, &a->shards)) return usage_error("--shards needs a whole number from 1 to 10000, got '%s'", optarg);
    } else if (c == SHARD) {
      if (parse_shard(optarg, a)) return usage_error("--shard needs I/N with 1 <= I <= N, got '%s'", optarg);
    } else if (c == MESH) {
      if (number_parse(optarg, &v) || !(v > 0) || v > 1e4) return usage_error("--mesh-size needs a size in mm, got '%s'", optarg);
      a->mesh_size = v;
    } else if (c == TIMEOUT) {
      if (number_parse(optarg, &v) || !(v >= 0) || v > 1e6) return usage_error("--timeout needs seconds from 0 (no limit) to 1e6, got '%s'", optarg);
      a->timeout = v;
    } else if (c == KEEP) a->keep_runs = 1;
    else if (c == VERIFY) a->verify_fe = 1;
    else if (c == NLGEOM) a->nlgeom = 1;
    else if (c == SLURM) a->slurm = 1;
    else if (c == SUBMIT) a->submit = 1;
    else if (c == 1 && a->merge) a->dirs[a->ndir++] = optarg;
    else if (c == 1 && !a->file) a->file = optarg;
    else if (c == 1) return usage_error("more than one study file ('%s' and '%s')", a->file, optarg);
  }
  if (rc) return rc; /* cli_getopt said what was wrong (did you mean ...) */
  if (a->merge && (a->ndir == 0 || !a->out)) return usage_error("merge needs the shards' directories and --out DIR");
  if (a->merge && a->nset) return usage_error("merge takes the --set of the shards (in their study.json), not its own");
  if (!a->merge && !a->file) return usage_error("study needs a study file");
  if (a->nlgeom && !a->verify_fe) return usage_error("--nlgeom is an option of --verify-fe");
  if (a->submit && !a->slurm) return usage_error("--submit is an option of --slurm");
  if (a->slurm && a->shard) return usage_error("--slurm makes the shards itself; --shard is for one of them");
  return 0;
}

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* ---- the designs of this shard ---- */

typedef struct {
  const Study *st;
  StudyDir *sd;
  DesignResult *res;
  const int *ids;
  int done, failed, total;
  double t0, last;
  int tty;
} Progress;

static void show_progress(Progress *p, int final) {
  const double t = now();
  if (!final && !(p->tty || t - p->last >= 10.0)) return;
  p->last = t;
  fprintf(stderr, "%sctbarig study %s: %d of %d designs, %d with a failed test, %.1f s%s", p->tty ? "\r" : "", p->st->name,
          p->done, p->total, p->failed, t - p->t0, p->tty && !final ? "   " : "\n");
}

static int design_done(void *user, int d, const TestResult *r, char *err, size_t errlen) {
  Progress *p = user;
  DesignResult *dr = &p->res[p->ids[d] - 1];
  memcpy(dr->test, r, (size_t)p->st->ntest * sizeof *r);
  dr->done = 1;
  p->done++;
  for (int t = 0; t < p->st->ntest; t++)
    if (r[t].status != TEST_OK) {
      p->failed++;
      break;
    }
  show_progress(p, 0);
  return study_dir_append(p->sd, p->st, dr, err, errlen);
}

static DesignResult *new_results(const Study *st) {
  const int n = st->ndesign > 0 ? st->ndesign : 1;
  DesignResult *res = calloc((size_t)n, sizeof *res);
  TestResult *tests = res ? calloc((size_t)n * (size_t)st->ntest, sizeof *tests) : NULL;
  if (!tests) {
    free(res);
    return NULL;
  }
  for (int d = 0; d < n; d++) res[d].id = d + 1, res[d].test = tests + (size_t)d * st->ntest;
  return res;
}

static void free_results(DesignResult *res) {
  if (res) free(res[0].test);
  free(res);
}

/* The designs of shard I/N (all for 0/0), as ids and their rows of x. */
static int shard_designs(const Study *st, int shard, int nshard, int **ids, double **x) {
  int n = 0;
  *ids = calloc((size_t)st->ndesign + 1, sizeof **ids);
  *x = calloc(((size_t)st->ndesign + 1) * (size_t)(st->nparam ? st->nparam : 1), sizeof **x);
  if (!*ids || !*x) return -1;
  for (int d = 0; d < st->ndesign; d++) {
    if (nshard && d % nshard != shard - 1) continue;
    (*ids)[n] = d + 1;
    memcpy(*x + (size_t)n * st->nparam, st->x + (size_t)d * st->nparam, (size_t)st->nparam * sizeof **x);
    n++;
  }
  return n;
}

/* "wall=5.5, depth=80" for a message. */
static void describe(const Study *st, const double *x, char *buf, size_t size) {
  buf[0] = '\0';
  for (int j = 0; j < st->nparam; j++)
    snprintf(buf + strlen(buf), size - strlen(buf), "%s%s=%.10g", j ? ", " : "", st->param[j].name, x[j]);
}

/* Every design compiles in every test, or exit 2 with the first few that do not. */
static int check_designs(Engine *e, const Study *st, int n, const int *ids, const double *x) {
  TestResult *r = calloc((size_t)(n > 0 ? n : 1) * (size_t)st->ntest, sizeof *r);
  char err[1024];
  if (!r || engine_run(e, n, ids, x, 0, r, NULL, NULL, err, sizeof err)) {
    fprintf(stderr, "ctbarig study: %s\n", r ? err : "out of memory");
    free(r);
    return EXIT_RUN;
  }
  int bad = 0;
  for (int d = 0; d < n; d++)
    for (int t = 0; t < st->ntest; t++) {
      if (r[(size_t)d * st->ntest + t].status == TEST_OK) continue;
      if (bad++ < 5) {
        char what[1024];
        describe(st, x + (size_t)d * st->nparam, what, sizeof what);
        fprintf(stderr, "%s: design %d (%s), test %s: %s\n", st->file, ids[d], what, st->test[t].name,
                r[(size_t)d * st->ntest + t].message);
      }
    }
  if (bad) fprintf(stderr, "ctbarig study: %d of %d design tests do not compile; nothing was run\n", bad, n * st->ntest);
  free(r);
  return bad ? EXIT_INPUT : 0;
}

/* ---- after the runs: the tables and plots ---- */

static int write_outputs(const char *dir, const Study *st, const DesignResult *res, const StudyRunInfo *info, int plots,
                         char *err, size_t errlen) {
  KpiColumns *cols = malloc(sizeof *cols);
  char *csv = output_join(dir, "results.csv"), *json = output_join(dir, "study.json");
  int rc = cols && csv && json ? 0 : -1;
  if (rc) snprintf(err, errlen, "out of memory");
  if (rc == 0) study_kpi_columns(st, res, st->ndesign, cols);
  for (int i = 0; rc == 0 && i < st->ntarget; i++) { /* a target names a KPI no test gives */
    int t = 0, found = 0;
    while (strcmp(st->test[t].name, st->target[i].test)) t++;
    for (int k = 0; k < cols->nkpi[t]; k++) found |= !strcmp(cols->kpi[t][k].name, st->target[i].kpi);
    if (!found && cols->nkpi[t] > 0) {
      char names[1024] = "";
      for (int k = 0; k < cols->nkpi[t]; k++)
        snprintf(names + strlen(names), sizeof names - strlen(names), "%s%s", k ? ", " : "", cols->kpi[t][k].name);
      snprintf(err, errlen, "%stest %s has no KPI %s (it has %s)", st->target[i].at, st->target[i].test, st->target[i].kpi, names);
      rc = EXIT_INPUT;
    }
  }
  if (rc == 0) rc = study_write_results(csv, st, res, st->ndesign, cols, err, errlen);
  if (rc == 0 && plots && st->ndesign > 0) rc = study_sensitivity(dir, st, res, st->ndesign, cols, err, errlen);
  if (rc == 0) rc = study_write_json(json, st, res, st->ndesign, info, err, errlen);
  if (rc == 0) rc = report_study(dir, err, errlen); /* DIR/report.html, from the files above */
  free(cols);
  free(csv);
  free(json);
  return rc;
}

static void print_summary(const Study *st, const DesignResult *res, const char *dir, int plots, int fe) {
  int complete = 0, ok = 0, met = 0;
  for (int d = 0; d < st->ndesign; d++) {
    if (!res[d].done) continue;
    complete++;
    int all = 1;
    for (int t = 0; t < st->ntest; t++) all &= res[d].test[t].status == TEST_OK;
    ok += all;
    met += study_targets_met(st, res[d].test) == 1;
  }
  if (st->ndesign) {
    printf("%s: %d of %d designs complete, %d with every test ok", st->name, complete, st->ndesign, ok);
    if (st->ntarget) printf(", %d meet the targets", met);
    printf("\n");
  }
  printf("results in %s/ (results.csv, study.json%s%s%s)\n", dir, st->ndesign && plots ? ", sensitivity.csv, plots/" : "",
         st->opt.enabled && plots ? ", optimise.csv, best/" : "", fe ? ", fe.csv, plots/fe_*.png" : "");
}

/* ---- the FE check ---- */

/* export-ccx --run of one design's rig for test t into DIR/fe/LABEL/TEST; KPIs beside. */
static int fe_one(const Study *st, const StudyArgs *a, const char *dir, const char *label, int t, const double *x,
                  json_t *rows, FILE *csv, char names[][STUDY_KPI_NAME], double *beam_kpi, double *shell_kpi, int *n, char *err,
                  size_t errlen) {
  char base[4200], rig[4400], out[4400], log[4400], mesh[32], ccx_json[4600];
  snprintf(base, sizeof base, "%s/fe/%s", dir, label);
  snprintf(rig, sizeof rig, "%s/%s.yaml", base, st->test[t].name);
  snprintf(out, sizeof out, "%s/%s", base, st->test[t].name);
  snprintf(log, sizeof log, "%s/%s.out", base, st->test[t].name);
  snprintf(mesh, sizeof mesh, "%.10g", a->mesh_size);
  char fe_dir[4200];
  snprintf(fe_dir, sizeof fe_dir, "%s/fe", dir);
  if ((mkdir(fe_dir, 0777) && errno != EEXIST) || (mkdir(base, 0777) && errno != EEXIST)) {
    snprintf(err, errlen, "%.900s: cannot create: %s", base, strerror(errno));
    return -1;
  }
  if (study_write_rig(st, t, x, rig, err, errlen)) return -1;
  char *ccx[] = {(char *)st->exe, "export-ccx", rig, out, "--run", "--mesh-size", mesh, a->nlgeom ? "--nlgeom" : NULL, NULL};
  const int rc = study_spawn(ccx, log, err, errlen);
  if (rc) {
    if (rc > 0) snprintf(err, errlen, "export-ccx %.400s failed (exit %d): see %.400s", rig, rc, log);
    return -1;
  }
  SpecError se;
  Spec *s = spec_load(rig, &se);
  const SpecNode *name = s ? spec_get(spec_root(s), "rig") : NULL;
  snprintf(ccx_json, sizeof ccx_json, "%s/%s_ccx.json", out, name && name->kind == SPEC_SCALAR ? name->text : "rig");
  spec_free(s);
  TestResult *beam = malloc(sizeof *beam);
  if (!beam) return -1;
  study_evaluate(st, t, x, 1, beam);
  json_error_t je;
  json_t *fe = json_load_file(ccx_json, 0, &je), *kpi = json_object_get(fe, "kpi");
  const char *key;
  json_t *v;
  json_object_foreach(kpi, key, v) {
    const double shell = json_number_value(v), b = study_kpi_value(beam, key);
    if (*n < STUDY_KPI_MAX) {
      snprintf(names[*n], STUDY_KPI_NAME, "%s", key);
      beam_kpi[*n] = b, shell_kpi[(*n)++] = shell;
    }
    fprintf(csv, "%s,%s,%s,%.10g,%.10g,%.6g\n", label, st->test[t].name, key, b, shell, 100.0 * (b / shell - 1.0));
    json_array_append_new(rows, json_pack("{s:s, s:s, s:s, s:o, s:f, s:o}", "design", label, "test", st->test[t].name, "kpi", key,
                                          "beam", isfinite(b) ? json_real(b) : json_null(), "shell", shell, "diff_percent",
                                          isfinite(b) ? json_real(100.0 * (b / shell - 1.0)) : json_null()));
  }
  const int ok = kpi != NULL;
  if (!ok) snprintf(err, errlen, "%.900s: no KPIs from CalculiX", ccx_json);
  json_decref(fe);
  free(beam);
  return ok ? 0 : -1;
}

/* Is test t a CTBA on the wheel-travel rig (what export-ccx makes a whole-axle deck of)? */
static int fe_applies(const Study *st, int t) {
  SpecError e;
  Spec *s = spec_load_in(st->test[t].rig, st->include_root, &e);
  const SpecNode *root = spec_root(s), *model = spec_get(root, "model"), *test = spec_get(root, "test");
  const SpecNode *type = spec_get(test, "type");
  const int yes = s && spec_get(model, "ctba") && type && type->kind == SPEC_SCALAR && !strcmp(type->text, "wheel_travel");
  spec_free(s);
  return yes;
}

static int verify_fe(const Study *st, const StudyArgs *a, const char *dir, const double *best, char **json, char *err,
                     size_t errlen) {
  char *path = output_join(dir, "fe.csv");
  FILE *csv = path ? fopen(path, "w") : NULL;
  json_t *rows = json_array();
  double *base = calloc((size_t)st->nparam + 1, sizeof *base);
  int rc = csv && rows && base ? 0 : -1, n = 0;
  if (rc) snprintf(err, errlen, "%s: cannot write", path ? path : "fe.csv");
  for (int j = 0; j < st->nparam && base; j++) base[j] = st->param[j].base;
  if (csv) fprintf(csv, "design,test,kpi,beam,shell,diff [%%]\n");
  for (int t = 0; rc == 0 && t < st->ntest; t++) {
    if (!fe_applies(st, t)) continue;
    n++;
    fprintf(stderr, "ctbarig study: CalculiX, whole axle, test %s: base%s\n", st->test[t].name, best ? " and best" : "");
    static char names[2][STUDY_KPI_MAX][STUDY_KPI_NAME];
    double beam[2][STUDY_KPI_MAX], shell[2][STUDY_KPI_MAX];
    int nk[2] = {0, 0};
    rc = fe_one(st, a, dir, "base", t, base, rows, csv, names[0], beam[0], shell[0], &nk[0], err, errlen);
    if (rc == 0 && best) rc = fe_one(st, a, dir, "best", t, best, rows, csv, names[1], beam[1], shell[1], &nk[1], err, errlen);
    char file[STUDY_NAME + 32], title[256], *plots = output_join(dir, "plots"), *path = NULL;
    snprintf(file, sizeof file, "plots/fe_%s.png", st->test[t].name);
    snprintf(title, sizeof title, "%s: test %s, the whole axle in CalculiX (%s deck, %.3g mm shells)", st->name, st->test[t].name,
             a->nlgeom ? "NLGEOM" : "linear", a->mesh_size);
    if (rc == 0 && (!plots || (mkdir(plots, 0777) && errno != EEXIST) || !(path = output_join(dir, file))))
      rc = -1, snprintf(err, errlen, "%s: cannot create", plots ? plots : "plots");
    const int two = best && nk[1] == nk[0];
    const double *const pb[2] = {beam[0], two ? beam[1] : NULL}, *const ps[2] = {shell[0], two ? shell[1] : NULL};
    if (rc == 0) rc = study_plot_fe(path, title, nk[0], names[0], pb, ps, err, errlen);
    free(plots), free(path);
  }
  if (rc == 0 && n == 0) rc = -1, snprintf(err, errlen, "--verify-fe: no test is a CTBA on the wheel-travel rig");
  if (csv) {
    char werr[512];
    if (output_fclose(csv, path, werr, sizeof werr) && rc == 0) rc = -1, snprintf(err, errlen, "%s", werr);
  }
  json_t *j = json_pack("{s:s, s:f, s:o}", "deck", a->nlgeom ? "nlgeom" : "linear", "mesh_size_mm", a->mesh_size, "kpis", rows);
  *json = j ? json_dumps(j, JSON_COMPACT) : NULL;
  json_decref(j);
  free(base);
  free(path);
  return rc;
}

/* ---- the commands ---- */

static int slurm_command(const Study *st, const StudyArgs *a, const char *dir) {
  char err[1024];
  if (study_write_slurm(st, st->exe, dir, a->shards, a->jobs, err, sizeof err)) {
    fprintf(stderr, "ctbarig study: %s\n", err);
    return EXIT_RUN;
  }
  printf("%s/slurm/: array.sbatch (%d shards), merge.sbatch, submit.sh\n", dir, a->shards);
  if (!a->submit) return 0;
  char script[4200];
  snprintf(script, sizeof script, "%s/slurm/submit.sh", dir);
  char *argv[] = {"/bin/sh", script, NULL};
  const int rc = study_spawn(argv, NULL, err, sizeof err);
  if (rc) fprintf(stderr, "ctbarig study: %s\n", rc < 0 ? err : "sbatch failed (see above)");
  return rc ? EXIT_RUN : 0;
}

static int optimise_start(const Study *st, const DesignResult *res, double *x0) {
  double best = HUGE_VAL;
  int from = 0;
  for (int j = 0; j < st->nparam; j++) x0[j] = fmin(fmax(st->param[j].base, st->param[j].lo), st->param[j].hi);
  for (int d = 0; d < st->ndesign; d++) { /* a study with designs starts from its best one */
    if (!res[d].done) continue;
    const double f = study_objective(st, res[d].test);
    if (f < best) best = f, from = d + 1;
  }
  if (from) memcpy(x0, st->x + (size_t)(from - 1) * st->nparam, (size_t)st->nparam * sizeof *x0);
  return from;
}

static int run_study(Study *st, const StudyArgs *a, const char *dir) {
  char err[1024] = "";
  int *ids = NULL, rc = 0;
  double *x = NULL, t0 = now();
  const int n = shard_designs(st, a->shard, a->nshard, &ids, &x);
  DesignResult *res = n >= 0 ? new_results(st) : NULL;
  Engine *e = res ? engine_start(st, a->jobs, err, sizeof err) : NULL;
  if (!e) {
    fprintf(stderr, "ctbarig study: %s\n", err[0] ? err : "out of memory");
    free(ids), free(x), free_results(res);
    return EXIT_RUN;
  }
  rc = check_designs(e, st, n, ids, x);
  StudyDir sd;
  memset(&sd, 0, sizeof sd);
  sd.lock_fd = -1;
  if (rc == 0 && study_dir_open(&sd, dir, st, res, err, sizeof err)) rc = EXIT_RUN;
  if (rc == 0 && a->keep_runs) snprintf(st->keep_dir, sizeof st->keep_dir, "%s/runs", sd.dir);
  int pending = 0, resumed = 0;
  for (int i = 0; rc == 0 && i < n; i++) { /* what the journal has is done */
    if (res[ids[i] - 1].done) {
      resumed++;
      continue;
    }
    ids[pending] = ids[i];
    memmove(x + (size_t)pending * st->nparam, x + (size_t)i * st->nparam, (size_t)st->nparam * sizeof *x);
    pending++;
  }
  if (rc == 0 && a->keep_runs) { /* the workers were forked before: they need the directory too */
    engine_stop(e);
    e = engine_start(st, a->jobs, err, sizeof err);
    if (!e) rc = EXIT_RUN;
  }
  TestResult *r = rc == 0 ? calloc((size_t)(pending ? pending : 1) * (size_t)st->ntest, sizeof *r) : NULL;
  Progress p = {st, &sd, res, ids, 0, 0, pending, now(), now(), isatty(STDERR_FILENO)};
  if (rc == 0 && resumed) fprintf(stderr, "ctbarig study %s: %d designs complete in %s, skipped\n", st->name, resumed, dir);
  if (rc == 0 && (!r || engine_run(e, pending, ids, x, 1, r, design_done, &p, err, sizeof err))) rc = EXIT_RUN;
  if (rc == 0 && pending) show_progress(&p, 1);
  char *opt_json = NULL, *fe_json = NULL;
  double *best = calloc((size_t)st->nparam + 1, sizeof *best);
  if (!best && rc == 0) rc = EXIT_RUN, snprintf(err, sizeof err, "out of memory");
  int optimised = 0;
  if (rc == 0 && st->opt.enabled && !a->nshard) {
    double *x0 = calloc((size_t)st->nparam + 1, sizeof *x0);
    const int from = x0 ? optimise_start(st, res, x0) : 0;
    if (from) fprintf(stderr, "ctbarig study %s: optimising from design %d, the closest to the targets\n", st->name, from);
    if (!x0 || study_optimise(e, st, sd.dir, x0, best, &opt_json, err, sizeof err)) rc = EXIT_RUN;
    optimised = rc == 0;
    free(x0);
  }
  if (rc == 0 && a->verify_fe && verify_fe(st, a, sd.dir, optimised ? best : NULL, &fe_json, err, sizeof err)) rc = EXIT_RUN;
  StudyRunInfo info = {"local", a->jobs, a->shard, a->nshard, now() - t0, p.done, resumed, opt_json, fe_json, engine_stats(e)};
  if (rc == 0) {
    const int w = write_outputs(sd.dir, st, res, &info, !a->nshard, err, sizeof err);
    if (w) rc = w == EXIT_INPUT ? EXIT_INPUT : EXIT_RUN;
  }
  if (rc == 0) print_summary(st, res, sd.dir, !a->nshard, a->verify_fe);
  else if (err[0]) fprintf(stderr, "ctbarig study: %s\n", err);
  engine_stop(e);
  study_dir_close(&sd);
  free(opt_json), free(fe_json), free(best), free(r), free(ids), free(x);
  free_results(res);
  return rc;
}

/* The study file a shard directory was made from (its study.json). */
static char merge_set_text[16][512];
static const char *merge_sets[16];
static int merge_nset;

static int shard_study_file(const char *dir, char *file, size_t size, char *err, size_t errlen) {
  char *path = output_join(dir, "study.json");
  json_error_t je;
  json_t *j = path ? json_load_file(path, 0, &je) : NULL, *sets = json_object_get(j, "command_line_sets");
  const char *f = json_string_value(json_object_get(j, "file"));
  for (size_t i = 0; i < json_array_size(sets) && i < 16; i++) {
    snprintf(merge_set_text[i], sizeof merge_set_text[i], "%s", json_string_value(json_array_get(sets, i)) ? json_string_value(json_array_get(sets, i)) : "");
    merge_sets[merge_nset++] = merge_set_text[i];
  }
  if (f) snprintf(file, size, "%s", f);
  else snprintf(err, errlen, "%s: not a study directory (%s)", dir, path ? je.text : "out of memory");
  json_decref(j);
  free(path);
  return f ? 0 : -1;
}

static int merge_command(Study *st, const StudyArgs *a) {
  char err[1024] = "";
  const double t0 = now();
  DesignResult *res = new_results(st);
  StudyDir sd;
  int rc = res ? 0 : EXIT_RUN, before = 0, found_total = 0;
  memset(&sd, 0, sizeof sd);
  sd.lock_fd = -1;
  if (rc == 0 && study_dir_open(&sd, a->out, st, res, err, sizeof err)) rc = EXIT_RUN;
  for (int d = 0; rc == 0 && d < st->ndesign; d++) before += res[d].done;
  int *had = rc == 0 ? calloc((size_t)st->ndesign + 1, sizeof *had) : NULL;
  for (int d = 0; had && d < st->ndesign; d++) had[d] = res[d].done;
  for (int i = 0; rc == 0 && i < a->ndir; i++) {
    int found = 0;
    if (study_read_journal(a->dirs[i], st, res, &found, err, sizeof err)) rc = EXIT_RUN;
    found_total += found;
  }
  int added = 0, missing = 0;
  for (int d = 0; rc == 0 && d < st->ndesign; d++) {
    if (res[d].done && !had[d]) {
      if (study_dir_append(&sd, st, &res[d], err, sizeof err)) rc = EXIT_RUN;
      added++;
    }
    missing += !res[d].done;
  }
  StudyRunInfo info = {"merge", 0, 0, 0, now() - t0, added, before, NULL, NULL, {0, 0}};
  if (rc == 0) {
    const int w = write_outputs(sd.dir, st, res, &info, 1, err, sizeof err);
    if (w) rc = w == EXIT_INPUT ? EXIT_INPUT : EXIT_RUN;
  }
  if (rc == 0) {
    fprintf(stderr, "ctbarig study merge: %d designs from %d directories (%d lines), %d new\n", st->ndesign - missing, a->ndir,
            found_total, added);
    print_summary(st, res, sd.dir, 1, 0);
    if (missing) {
      fprintf(stderr, "ctbarig study merge: %d of %d designs are in no shard; run the missing shards and merge again\n", missing,
              st->ndesign);
      rc = EXIT_RUN;
    }
  } else {
    fprintf(stderr, "ctbarig study merge: %s\n", err);
  }
  study_dir_close(&sd);
  free(had);
  free_results(res);
  return rc;
}

int study_main(int argc, char **argv) {
  StudyArgs a;
  int rc = parse(argc, argv, &a);
  if (rc) {
    free(a.dirs), free(a.sets);
    return rc;
  }
  char file[4096], err[1024];
  if (a.merge && shard_study_file(a.dirs[0], file, sizeof file, err, sizeof err)) {
    fprintf(stderr, "ctbarig study merge: %s\n", err);
    free(a.dirs), free(a.sets);
    return EXIT_INPUT;
  }
  Study *st = calloc(1, sizeof *st);
  SpecError se;
  if (!st || study_compile(a.merge ? file : a.file, a.include_root, a.merge ? merge_sets : a.sets,
                           a.merge ? merge_nset : a.nset, st, &se)) {
    fprintf(stderr, "%s\n", st ? se.msg : "ctbarig study: out of memory");
    free(st);
    free(a.dirs), free(a.sets);
    return st ? EXIT_INPUT : EXIT_RUN;
  }
  if (a.timeout >= 0) st->timeout = a.timeout;
  const ssize_t len = readlink("/proc/self/exe", st->exe, sizeof st->exe - 1);
  st->exe[len > 0 ? len : 0] = '\0';
  char *default_out = NULL;
  if (!a.out) {
    default_out = malloc(strlen(st->name) + 64);
    if (default_out && a.nshard) sprintf(default_out, "out/%s/shards/%d", st->name, a.shard);
    else if (default_out) sprintf(default_out, "out/%s", st->name);
  }
  const char *dir = a.out ? a.out : default_out;
  if (!dir) rc = EXIT_RUN;
  else if (a.merge) rc = merge_command(st, &a);
  else if (a.slurm) rc = slurm_command(st, &a, dir);
  else rc = run_study(st, &a, dir);
  free(default_out);
  study_free(st);
  free(st);
  free(a.dirs), free(a.sets);
  return rc;
}
