/* study.h: design studies (`ctbarig study`): many designs of one axle, each run through the
 * same rig tests, their KPIs in one table.
 *
 * A study file (YAML, read with src/spec/, so its errors are FILE:LINE:COL) names the rig
 * files every design runs (tests:), the parameters as the dotted paths --set takes, each
 * with a range or levels, a design of experiments (design:), optional targets (targets:)
 * and an optimisation (optimise:). study_compile() turns it into a Study; doe.c makes its
 * designs (a matrix of parameter values); engine.c evaluates them in forked workers;
 * results.c writes the study directory; sensitivity.c the tornado and scatter plots;
 * optimise.c runs NLopt; slurm.c writes the Slurm scripts; command.c is the command line.
 *
 * Everything a design gives is a function of the study file and the rig files alone: the
 * same study gives the same results.csv bytes whatever the number of jobs, shards or engine. */
#ifndef CTBARIG_STUDY_H
#define CTBARIG_STUDY_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "model/model.h"
#include "spec/spec.h"

#define STUDY_NAME 64
#define STUDY_PARAM_MAX 32
#define STUDY_TEST_MAX 8
#define STUDY_PATH_MAX 8       /* paths one parameter sets to its value */
#define STUDY_SET_MAX 32       /* a test's own overrides */
#define STUDY_TARGET_MAX 32
#define STUDY_DESIGN_MAX 100000
#define STUDY_KPI_NAME 48
#define STUDY_KPI_MAX 64       /* KPIs of one test (KPI_MAX) */
#define STUDY_MSG 512          /* the message of a failed test */
#define STUDY_TIMEOUT_DEFAULT 600.0 /* s per test: a design that hangs fails, the study goes on */
#define STUDY_CACHE_BYTES (1024.0 * 1024 * 1024) /* compiled models the workers keep from the check
                                * for the run, all workers together */

typedef struct {
  char name[STUDY_NAME];       /* the results.csv column */
  char unit[16];               /* "" or e.g. "mm" (the column header's [unit]) */
  int npath;
  char path[STUDY_PATH_MAX][256]; /* dotted --set paths, all set to the parameter's value */
  double base;                 /* its value in the rigs as they are */
  double lo, hi;               /* range (lo < hi) */
  int nlevel;                  /* explicit levels (full factorial), or 0 */
  double *levels;
  char at[800];                /* "FILE:LINE:COL: " of its item, for messages */
} StudyParam;

typedef struct {
  char name[STUDY_NAME];       /* results.csv prefix: "opposite.roll_stiffness_Nm_per_deg" */
  char rig[1024];              /* the rig file, as a path from the current directory */
  int nset;
  char set[STUDY_SET_MAX][512];/* the test's own overrides (before the parameters') */
} StudyTest;

typedef enum { DOE_NONE, DOE_FULL_FACTORIAL, DOE_LATIN_HYPERCUBE, DOE_ONE_AT_A_TIME, DOE_CSV } DoeType;

typedef enum { TARGET_VALUE, TARGET_RANGE } TargetKind;

typedef struct {
  char test[STUDY_NAME];       /* the test's name ... */
  char kpi[STUDY_KPI_NAME];    /* ... and the KPI's */
  TargetKind kind;
  double value, tol;           /* TARGET_VALUE: |kpi - value| <= tol (absolute) */
  double min, max;             /* TARGET_RANGE: min <= kpi <= max (-/+HUGE_VAL when not given) */
  double scale;                /* the optimiser's unit of a miss: tol, or the tolerance given
                                * for a range, or 1 % of the bound */
  char at[800];
} StudyTarget;

typedef enum { OPT_BOBYQA, OPT_COBYLA, OPT_NELDERMEAD, OPT_SBPLX } OptAlgorithm;

typedef struct {
  int enabled;
  int nparam;
  int param[STUDY_PARAM_MAX];  /* indexes into Study.param */
  OptAlgorithm algorithm;
  int max_evaluations;
  double xtol;                 /* relative, on every parameter */
  char at[800];
} StudyOptimise;

typedef struct {
  char name[STUDY_NAME];
  char file[1024];             /* the study file as given */
  char abs_file[4096];         /* and as an absolute path (for merge and Slurm) */
  const char *include_root;    /* --include-root, or NULL */
  int nparam;
  StudyParam param[STUDY_PARAM_MAX];
  int ntest;
  StudyTest test[STUDY_TEST_MAX];
  DoeType doe;
  int levels;                  /* full factorial: levels of a parameter without its own */
  int samples;                 /* latin hypercube */
  uint64_t seed;
  char csv[1024];              /* csv: the designs file */
  int ndesign;                 /* the designs: ndesign rows of nparam values, id = row + 1 */
  double *x;
  int ntarget;
  StudyTarget target[STUDY_TARGET_MAX];
  StudyOptimise opt;
  int nplot;                   /* plots: KPIs to plot ("test.kpi"); 0: every KPI */
  char plot[64][STUDY_NAME + STUDY_KPI_NAME];
  uint64_t fingerprint;        /* of the designs and the files: shards and resumes must agree */
  int ncli_set;                /* the command line's --set, as given (for merge and Slurm) */
  char cli_set[16][512];
  char exe[4096];              /* the ctbarig executable, for runs kept on disk (--keep-runs) */
  char keep_dir[4096];         /* --keep-runs: DIR/runs; "" otherwise */
  double timeout;              /* s, the most one test of a design may take (timeout:, --timeout);
                                * 0: no limit. A test past it is stopped and fails with why. */
} Study;

/* ---- compile.c: the study file -------------------------------------------------------------- */
/* Reads and checks the study file (and loads every rig once, for the parameters' base values),
 * then makes its designs. 0, or -1 with err "FILE:LINE:COL: what is wrong". */
/* sets: nset overrides from the command line for every test ("PATH=VALUE") or for one
 * ("TEST:PATH=VALUE"), applied after the test's own (e.g. a smaller study: fewer points). */
int study_compile(const char *path, const char *include_root, const char *const *sets, int nset, Study *st, SpecError *err);
void study_free(Study *st);
/* The node at a dotted path (map keys, list indexes from 0, or the `name` of a list item), as
 * spec_set resolves it; NULL if there is none. */
const SpecNode *study_lookup(const SpecNode *root, const char *path);

/* ---- doe.c: designs ------------------------------------------------------------------------- */
/* splitmix64 / xoshiro256**: the study's own PRNG (results never depend on libc). */
typedef struct { uint64_t s[4]; } StudyRng;
void study_rng_seed(StudyRng *r, uint64_t seed);
uint64_t study_rng_next(StudyRng *r);
double study_rng_uniform(StudyRng *r);            /* [0, 1), 53 bits */
/* The designs of st->doe into st->x / st->ndesign. 0, or -1 with err. */
int study_make_designs(Study *st, SpecError *err);
/* n samples of p parameters in [0, 1): each parameter's n values fall one in each of the n
 * equal strata, in an order that is a seeded random permutation. u is n x p. */
void study_latin_hypercube(int n, int p, uint64_t seed, double *u);

/* ---- evaluate.c: one test of one design, in memory --------------------------------------- */
typedef struct {
  char name[STUDY_KPI_NAME];
  char unit[16];
  double value;
} StudyKpi;

typedef enum { TEST_OK, TEST_NOT_SETTLED, TEST_FAILED, TEST_INVALID } TestStatus;

typedef struct {
  TestStatus status;
  char message[STUDY_MSG];     /* "" or why */
  int nkpi;
  StudyKpi kpi[STUDY_KPI_MAX];
} TestResult;

const char *study_status_name(TestStatus s);
/* A test's result as JSON ({"status", "message", "kpi": [[name, unit, value], ...]}, values
 * exact: %.17g; a non-finite one null) and back. */
struct json_t;
struct json_t *study_test_json(const TestResult *r);
int study_test_from_json(const struct json_t *j, TestResult *r);
/* The --set texts of design x (nparam values) for test t, in order: the test's own, then
 * every path of every parameter ("path=%.17g"). *n of them, malloc'd (study_sets_free). */
char **study_design_sets(const Study *st, int t, const double *x, int *n);
void study_sets_free(char **sets, int n);
/* Loads test t's rig with design x applied and compiles it (check only: run = 0) or also runs
 * it (run = 1). Fills r; a design that does not compile is TEST_INVALID with the message. */
void study_evaluate(const Study *st, int t, const double *x, int run, TestResult *r);
/* The two halves of study_evaluate: the compiled model of test t with design x (NULL with r
 * TEST_INVALID and the message), and one run of it into r (the model is not changed: a run
 * leaves it as it was, so a worker compiles a design once for its check and its run). */
Model *study_compile_design(const Study *st, int t, const double *x, TestResult *r);
void study_run_model(const Model *m, TestResult *r);
/* The same run kept on disk (--keep-runs): the design's rig file KEEP/ID/TEST.yaml
 * (study_write_rig) run by `ctbarig run ... --out KEEP/ID/TEST --no-compare --quiet` in a
 * process of its own, the result read back from its summary.json (exact values). */
void study_evaluate_kept(const Study *st, int t, int id, const double *x, TestResult *r);
/* Runs argv (argv[0] a path) in a child process with stdout and stderr to `log` (or as they
 * are: NULL); its exit status, or -1 with err. */
int study_spawn(char *const argv[], const char *log, char *err, size_t errlen);
/* The rig of test t with design x as one self-contained rig file: the rig's tree with its
 * !includes inlined (file paths in it made absolute), without its compare: block, and a
 * set: list with the rig's own overrides, the test's and the design's. 0, or -1 with err. */
int study_write_rig(const Study *st, int t, const double *x, const char *path, char *err, size_t errlen);

/* ---- engine.c: a pool of forked workers ------------------------------------------------------ */
typedef struct Engine Engine;
/* Starts `jobs` workers (fork()ed from this process after the study is compiled). NULL with err. */
Engine *engine_start(const Study *st, int jobs, char *err, size_t errlen);
/* Evaluates n designs (rows of x, nparam values each; ids[i] the design's id, which only
 * --keep-runs uses for its directory: > 0 a design, < 0 an optimiser evaluation) through every test (run = 1) or only
 * checks them (run = 0): r[d * ntest + t]. `done` (may be NULL) is called in the main process
 * as each design completes, in completion order. A worker that dies leaves its test TEST_FAILED
 * with the signal, and is replaced. 0, or -1 with err (the pool itself failed). */
typedef int (*EngineDone)(void *user, int d, const TestResult *r, char *err, size_t errlen);
int engine_run(Engine *e, int n, const int *ids, const double *x, int run, TestResult *r, EngineDone done, void *user,
               char *err, size_t errlen);
void engine_stop(Engine *e);
/* How the runs so far were made: of a model kept from the check, or compiled for the run (a
 * job taken from another worker's list, a replaced worker, the optimiser's evaluations). */
typedef struct {
  long runs_of_kept, runs_compiled;
} EngineStats;
EngineStats engine_stats(const Engine *e);

/* ---- results.c: the study directory ---------------------------------------------------------- */
/* One design's complete result (what the journal keeps). */
typedef struct {
  int id;                      /* 1..ndesign */
  int done;
  TestResult *test;            /* ntest */
} DesignResult;

typedef struct {
  char *dir;
  char *lock;
  int lock_fd;
  FILE *journal;               /* DIR/designs.jsonl, appended */
  char *journal_path;
} StudyDir;

/* Before anything runs: DIR must be absent, empty or a study directory; takes DIR.lock. A
 * journal whose fingerprint differs from the study's is refused (the study changed). Reads the
 * designs already complete into res (ndesign entries, done = 1 for those). 0, or -1 with err. */
int study_dir_open(StudyDir *sd, const char *dir, const Study *st, DesignResult *res, char *err, size_t errlen);
/* Appends a complete design to the journal (flushed, checked). 0, or -1 with err. */
int study_dir_append(StudyDir *sd, const Study *st, const DesignResult *r, char *err, size_t errlen);
void study_dir_close(StudyDir *sd);
/* Reads the journal of another directory (a shard) into res. 0, or -1 with err. */
int study_read_journal(const char *dir, const Study *st, DesignResult *res, int *found, char *err, size_t errlen);

/* The KPI columns: for each test, the KPI names (and units) in the order of their first
 * appearance, lowest design id first. */
typedef struct {
  int nkpi[STUDY_TEST_MAX];
  StudyKpi kpi[STUDY_TEST_MAX][STUDY_KPI_MAX];
} KpiColumns;
void study_kpi_columns(const Study *st, const DesignResult *res, int n, KpiColumns *cols);
/* A KPI of a result: its value, or NAN if the test failed or has no such KPI. */
double study_kpi_value(const TestResult *r, const char *name);
/* All targets met (1), some missed (0); -1 when the study has none. */
int study_targets_met(const Study *st, const TestResult *tests);
/* results.csv (rows sorted by id; %.10g), written to PATH.tmp and renamed. 0, or -1 with err. */
int study_write_results(const char *path, const Study *st, const DesignResult *res, int n, const KpiColumns *cols,
                        char *err, size_t errlen);

typedef struct {
  const char *engine;          /* "local", "merge" */
  int jobs;
  int shard, nshard;           /* 0/0: the whole study */
  double wall_time;
  int evaluated, resumed;      /* designs run now, designs skipped (complete before) */
  const char *optimise_json;   /* NULL or the "optimise" member, as JSON text */
  const char *fe_json;         /* NULL or the "verify_fe" member, as JSON text */
  EngineStats stats;           /* the local engine's runs */
} StudyRunInfo;
int study_write_json(const char *path, const Study *st, const DesignResult *res, int n, const StudyRunInfo *info,
                     char *err, size_t errlen);
/* Writes text to PATH.tmp, checked, and renames it to PATH. */
int study_write_file(const char *path, const char *text, char *err, size_t errlen);

/* ---- sensitivity.c: OAT swings, standardised regression coefficients, plots ------------------ */
/* DIR/sensitivity.csv and, from the main process only (PLplot is not thread-safe), the plots
 * DIR/plots/tornado_TEST.KPI.png and scatter_TEST.KPI.png. 0, or -1 with err. */
int study_sensitivity(const char *dir, const Study *st, const DesignResult *res, int n, const KpiColumns *cols,
                      char *err, size_t errlen);
/* Standardised regression coefficients of y on the columns of x (n rows, p columns, row-major):
 * src[j] = b_j sd(x_j) / sd(y), and R^2. 0, or -1 (too few rows, a constant column). */
int study_src(int n, int p, const double *x, const double *y, double *src, double *r2);
/* DIR/plots/fe_TEST.png: per KPI the beam model's difference from the shells in %, and both
 * values beside it, for the base (beam[0], shell[0]) and the best design (beam[1], shell[1];
 * NULL when there is none). 0, or -1 with err. */
int study_plot_fe(const char *path, const char *title, int n, char names[][STUDY_KPI_NAME], const double *const beam[2],
                  const double *const shell[2], char *err, size_t errlen);

/* ---- optimise.c --------------------------------------------------------------------------------- */
/* The optimiser's objective for one design: the sum of the squared misses of the targets, in
 * units of their scale (0 when every target is met exactly, a value target at its value). */
double study_objective(const Study *st, const TestResult *tests);
/* Minimises study_objective over st->opt's parameters within their ranges, from x0 (nparam
 * values; the other parameters stay at x0's), evaluating through the engine; every evaluation
 * goes to DIR/optimise.csv; the best design's rigs and full runs to DIR/best/; *json gets the
 * study.json member (malloc'd). 0, or -1 with err. */
int study_optimise(Engine *e, const Study *st, const char *dir, const double *x0, double *best, char **json, char *err,
                   size_t errlen);

/* ---- slurm.c ------------------------------------------------------------------------------------ */
/* DIR/slurm/array.sbatch (one array task per shard: ctbarig study STUDY --shard I/N --out
 * DIR/shards/I), DIR/slurm/merge.sbatch and DIR/slurm/submit.sh (sbatch the array, then the
 * merge with --dependency=afterok). 0, or -1 with err. */
int study_write_slurm(const Study *st, const char *exe, const char *dir, int nshard, int jobs, char *err, size_t errlen);

/* ---- command.c ---------------------------------------------------------------------------------- */
int study_main(int argc, char **argv);

#endif
