/* test_study.c: design studies (src/study/), through the library and the command line.
 *  - the PRNG and the Latin hypercube: reproducible from the seed, one sample per stratum;
 *  - standardised regression coefficients of an exactly linear response;
 *  - full factorial, one-at-a-time and CSV designs; bad study files and a bad CSV are one line
 *    FILE:LINE:COL, exit 2; a design that does not compile stops the study before anything runs;
 *  - a small one-at-a-time study of the reference CTBA (opposite travel at 5 points and the
 *    lateral load): results.csv has the same bytes with --jobs 1 and 2, as 3 shards merged,
 *    with --keep-runs (every run by `ctbarig run` in a process of its own), and after a resume
 *    from a journal cut short; its one-at-a-time sensitivities equal the finite differences of
 *    single runs; a design that does not settle fails alone;
 *  - the optimiser (BOBYQA) finds the centre-profile wall thickness that gives a roll stiffness
 *    of 1000 N m/deg (5 points) within 0.1 % of the thickness a bisection of single runs gives, and its
 *    best rig file runs to the same KPI;
 *  - --slurm writes the job array and the merge with --dependency=afterok. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <dirent.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <jansson.h>

#include "check.h"
#include "files.h"
#include "study/study.h"

static char tmp[256];

static int ctbarig(const char *args, char **err) {
  char cmd[8192], errp[300];
  snprintf(errp, sizeof errp, "%s/stderr", tmp);
  snprintf(cmd, sizeof cmd, "cd %s && %s %s >%s/stdout 2>%s", tmp, CTBARIG_BINARY, args, tmp, errp);
  const int status = system(cmd);
  if (err) *err = read_file(errp);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

static char *path_in(const char *name) {
  static char buf[8][512];
  static int k;
  k = (k + 1) % 8;
  snprintf(buf[k], sizeof buf[k], "%s/%s", tmp, name);
  return buf[k];
}

static int exists(const char *p) {
  struct stat st;
  return stat(p, &st) == 0;
}

static int same_file(const char *a, const char *b) {
  char *x = read_file(a), *y = read_file(b);
  const int same = x && y && strcmp(x, y) == 0;
  if (!same) fprintf(stderr, "%s and %s differ\n", a, b);
  free(x), free(y);
  return same;
}

/* ---- the generator and the designs ---- */

static void test_lhs(void) {
  enum { N = 40, P = 5 };
  static double u[N * P], v[N * P], w[N * P];
  study_latin_hypercube(N, P, 7, u);
  study_latin_hypercube(N, P, 7, v);
  study_latin_hypercube(N, P, 8, w);
  CHECK(memcmp(u, v, sizeof u) == 0);
  CHECK(memcmp(u, w, sizeof u) != 0);
  int strata_ok = 1, in_range = 1;
  for (int j = 0; j < P; j++) {
    int count[N] = {0};
    for (int i = 0; i < N; i++) {
      const double x = u[i * P + j];
      in_range &= x >= 0.0 && x < 1.0;
      const int s = (int)floor(x * N);
      if (s >= 0 && s < N) count[s]++;
    }
    for (int s = 0; s < N; s++) strata_ok &= count[s] == 1;
  }
  CHECK(strata_ok);
  CHECK(in_range);
  /* the columns are not all the same permutation (a seeded shuffle per parameter) */
  int differ = 0;
  for (int i = 0; i < N; i++) differ |= floor(u[i * P] * N) != floor(u[i * P + 1] * N);
  CHECK(differ);
  /* uniform doubles: mean and variance of 1e5 draws */
  StudyRng r;
  study_rng_seed(&r, 42);
  double m = 0, q = 0;
  for (int i = 0; i < 100000; i++) {
    const double x = study_rng_uniform(&r);
    m += x / 1e5, q += x * x / 1e5;
  }
  CHECK_NEAR(m, 0.5, 0.005);
  CHECK_NEAR(q - m * m, 1.0 / 12, 0.002);
}

static void test_src(void) {
  enum { N = 30, P = 3 };
  double x[N * P], y[N], src[P], r2 = 0.0;
  study_latin_hypercube(N, P, 1, x);
  for (int i = 0; i < N; i++) y[i] = 2.0 + 3.0 * x[i * P] - 1.5 * x[i * P + 1] + 0.0 * x[i * P + 2];
  CHECK(study_src(N, P, x, y, src, &r2) == 0);
  double mx[P] = {0}, sx[P] = {0}, my = 0, sy = 0;
  for (int i = 0; i < N; i++) {
    my += y[i] / N;
    for (int j = 0; j < P; j++) mx[j] += x[i * P + j] / N;
  }
  for (int i = 0; i < N; i++) {
    sy += (y[i] - my) * (y[i] - my);
    for (int j = 0; j < P; j++) sx[j] += (x[i * P + j] - mx[j]) * (x[i * P + j] - mx[j]);
  }
  CHECK_NEAR(src[0], 3.0 * sqrt(sx[0] / sy), 1e-9);
  CHECK_NEAR(src[1], -1.5 * sqrt(sx[1] / sy), 1e-9);
  CHECK_NEAR(src[2], 0.0, 1e-9);
  CHECK_NEAR(r2, 1.0, 1e-9);
  CHECK(study_src(P + 1, P, x, y, src, &r2) != 0); /* too few designs for the fit */
}

static const char *OPP = CTBARIG_SOURCE_DIR "/rigs/ctba_opposite_wheel_travel.yaml";
static const char *LAT = CTBARIG_SOURCE_DIR "/rigs/ctba_lateral_load.yaml";

static void write_study(const char *name, const char *design, const char *extra) {
  char text[4096];
  snprintf(text, sizeof text,
           "study: small\n"
           "tests:\n"
           "  - {rig: %s, name: opposite, set: [test.points=5]}\n"
           "  - {rig: %s, name: lateral}\n"
           "parameters:\n"
           "  - {name: wall, path: [model.profiles.centre.thickness, model.profiles.end.thickness], unit: mm, delta: 0.5}\n"
           "  - {name: pivot_z, path: model.ctba.hardpoints.trailing_arm_mount.2, unit: mm, range: [35, 45]}\n"
           "design: %s\n%s",
           OPP, LAT, design, extra);
  write_file(path_in(name), text);
}

static void test_designs(void) {
  Study *st = calloc(1, sizeof *st);
  SpecError err;
  write_study("ff.yaml", "{type: full_factorial, levels: 3}", "");
  CHECK(study_compile(path_in("ff.yaml"), NULL, NULL, 0, st, &err) == 0);
  CHECK(st->ndesign == 9);
  CHECK_NEAR(st->param[0].base, 6.0, 0);
  CHECK_NEAR(st->param[1].base, 40.0, 0);
  CHECK_NEAR(st->x[0], 5.5, 0); /* the first parameter varies slowest */
  CHECK_NEAR(st->x[1], 35.0, 0);
  CHECK_NEAR(st->x[2 * 2 + 1], 45.0, 0);
  CHECK_NEAR(st->x[8 * 2], 6.5, 0);
  study_free(st);

  write_study("oat.yaml", "{type: one_at_a_time}", "");
  CHECK(study_compile(path_in("oat.yaml"), NULL, NULL, 0, st, &err) == 0);
  CHECK(st->ndesign == 5);
  const double want[5][2] = {{6, 40}, {5.5, 40}, {6.5, 40}, {6, 35}, {6, 45}};
  for (int d = 0; d < 5; d++) CHECK(st->x[d * 2] == want[d][0] && st->x[d * 2 + 1] == want[d][1]);
  const uint64_t fp = st->fingerprint;
  study_free(st);
  const char *sets[] = {"opposite:test.points=11"};
  CHECK(study_compile(path_in("oat.yaml"), NULL, sets, 1, st, &err) == 0);
  CHECK(st->fingerprint != fp); /* the tests changed: a journal of the other is not resumed */
  CHECK(st->test[0].nset == 2 && st->test[1].nset == 0);
  study_free(st);

  write_file(path_in("designs.csv"), "# two designs\npivot_z, wall\n38, 5.8\n\n42,6.25\n");
  write_study("csv.yaml", "{type: csv, file: designs.csv}", "");
  CHECK(study_compile(path_in("csv.yaml"), NULL, NULL, 0, st, &err) == 0);
  CHECK(st->ndesign == 2 && st->x[0] == 5.8 && st->x[1] == 38 && st->x[2] == 6.25 && st->x[3] == 42);
  study_free(st);
  write_file(path_in("designs.csv"), "pivot_z,wall\n38,5.8\n42,six\n");
  CHECK(study_compile(path_in("csv.yaml"), NULL, NULL, 0, st, &err) != 0);
  CHECK_STR_CONTAINS(err.msg, "designs.csv:3:4: 'six' is not a number (wall)");
  write_file(path_in("designs.csv"), "pivot_z,wal\n");
  CHECK(study_compile(path_in("csv.yaml"), NULL, NULL, 0, st, &err) != 0);
  CHECK_STR_CONTAINS(err.msg, "designs.csv:1:9: 'wal' is not a parameter of the study");
  free(st);
}

/* A study file with `from` replaced by `to` must fail at the line of `at`, column col. */
static void check_bad(const char *from, const char *to, const char *at, int col, const char *message) {
  write_study("bad.yaml", "{type: one_at_a_time}",
              "targets:\n  - {kpi: opposite.roll_stiffness_Nm_per_deg, value: 1000, tolerance: 1%}\n");
  char *text = read_file(path_in("bad.yaml")), *p = strstr(text, from), fixed[8192];
  if (!p) {
    fprintf(stderr, "test bug: '%s' not in the study\n", from);
    free(text);
    return;
  }
  snprintf(fixed, sizeof fixed, "%.*s%s%s", (int)(p - text), text, to, p + strlen(from));
  write_file(path_in("bad.yaml"), fixed);
  int line = 1;
  for (const char *q = fixed; q < strstr(fixed, at); q++) line += *q == '\n';
  char args[1024], want[512], *err = NULL;
  snprintf(args, sizeof args, "study bad.yaml --out bad_out");
  const int rc = ctbarig(args, &err);
  snprintf(want, sizeof want, "bad.yaml:%d:%d: %s", line, col, message);
  CHECK(rc == 2);
  CHECK_STR_CONTAINS(err, want);
  CHECK(!exists(path_in("bad_out")));
  free(err);
  free(text);
}

static void test_bad_files(void) {
  check_bad("study: small", "study: small\ndesing: 3", "desing", 1, "unknown key 'desing' in the study file (did you mean 'design'?)");
  check_bad("thickness, model.profiles.end.thickness]", "thicknes]", "name: wall", 24, "model.profiles.centre.thicknes: no such value in test opposite");
  check_bad("delta: 0.5}", "delta: -1}", "name: wall", 106, "delta must be > 0, got -1");
  check_bad("range: [35, 45]", "range: [45, 35]", "name: pivot_z", 88, "range [45, 35]: the first must be below the second");
  check_bad("{type: one_at_a_time}", "{type: one_at_a_tim}", "design:", 16, "'one_at_a_tim' is not a valid type");
  check_bad("opposite.roll_stiffness", "oposite.roll_stiffness", "oposite", 11, "no test named 'oposite' (the tests: opposite, lateral)");
  check_bad("tolerance: 1%", "tolerance: 0", "tolerance", 71, "tolerance: expected a number > 0");
  check_bad("name: lateral}", "name: opposite}", "lateral_load", 5, "two tests are named opposite");
}

static void test_invalid_design(void) {
  write_study("inv.yaml", "{type: one_at_a_time}", "");
  char *text = read_file(path_in("inv.yaml"));
  char *p = strstr(text, "delta: 0.5"), fixed[8192];
  snprintf(fixed, sizeof fixed, "%.*sdelta: 7%s", (int)(p - text), text, p + strlen("delta: 0.5"));
  write_file(path_in("inv.yaml"), fixed);
  char *err = NULL;
  const int rc = ctbarig("study inv.yaml --out inv_out --jobs 2", &err);
  CHECK(rc == 2);
  CHECK_STR_CONTAINS(err, "inv.yaml: design 2 (wall=-1, pivot_z=40), test opposite: --set model.profiles.centre.thickness=-1");
  CHECK_STR_CONTAINS(err, "nothing was run");
  CHECK(!exists(path_in("inv_out")));
  free(err);
  free(text);
}

/* ---- a small study end to end ---- */

/* A KPI of summary.json. */
static double summary_kpi(const char *dir, const char *name) {
  char path[600];
  snprintf(path, sizeof path, "%s/summary.json", dir);
  json_error_t je;
  json_t *j = json_load_file(path, 0, &je);
  const double v = json_number_value(json_object_get(json_object_get(j, "kpi"), name));
  json_decref(j);
  return j ? v : NAN;
}

static double single_run(const char *rig, const char *sets, const char *kpi) {
  char args[2048];
  snprintf(args, sizeof args, "run %s --no-compare --quiet --out single %s", rig, sets);
  if (ctbarig(args, NULL) != 0) return NAN;
  return summary_kpi(path_in("single"), kpi);
}

/* sensitivity.csv's effect_low and effect_high of kpi and parameter. */
static int oat_effects(const char *dir, const char *kpi, const char *param, double *lo, double *hi) {
  char path[600], key[256];
  snprintf(path, sizeof path, "%s/sensitivity.csv", dir);
  snprintf(key, sizeof key, "\n%s,", kpi);
  char *text = read_file(path);
  int found = 0;
  for (char *p = text ? strstr(text, key) : NULL; p && !found; p = strstr(p + 1, key)) {
    char name[64];
    double v[7];
    const char *q = strchr(p + 1, ',');
    q = q ? strchr(q + 1, ',') : NULL;
    if (q && sscanf(q + 1, "%63[^,],%lf,%lf,%lf,%lf,%lf,%lf,%lf", name, &v[0], &v[1], &v[2], &v[3], &v[4], &v[5], &v[6]) == 8 &&
        !strcmp(name, param))
      *lo = v[5], *hi = v[6], found = 1;
  }
  free(text);
  return found ? 0 : -1;
}

static void test_small_study(void) {
  write_study("s.yaml", "{type: one_at_a_time}",
              "targets:\n  - {kpi: opposite.roll_stiffness_Nm_per_deg, min: 960}\n"
              "plots: [opposite.roll_stiffness_Nm_per_deg]\n");
  char *err = NULL;
  CHECK(ctbarig("study s.yaml --out j1 --jobs 1", &err) == 0);
  free(err);
  CHECK(ctbarig("study s.yaml --out j2 --jobs 2", NULL) == 0);
  CHECK(same_file(path_in("j1/results.csv"), path_in("j2/results.csv")));
  CHECK(exists(path_in("j2/plots/tornado_opposite.roll_stiffness_Nm_per_deg.png")));
  CHECK(exists(path_in("j2/plots/scatter_opposite.roll_stiffness_Nm_per_deg.png")));
  CHECK(!exists(path_in("j2/plots/tornado_lateral.tip_displacement_mm.png"))); /* plots: chose one */
  /* every test of every design compiled once: one job runs the models its checks kept; with
   * two, a worker may take one of the other's and compile it again (its result is the same) */
  json_error_t je;
  for (int jobs = 1; jobs <= 2; jobs++) {
    json_t *j = json_load_file(path_in(jobs == 1 ? "j1/study.json" : "j2/study.json"), 0, &je), *e = json_object_get(j, "engine");
    const json_int_t kept = json_integer_value(json_object_get(e, "runs_of_checked_models"));
    const json_int_t again = json_integer_value(json_object_get(e, "runs_compiled_again"));
    CHECK(kept + again == 10); /* 5 designs x 2 tests */
    CHECK(jobs == 2 ? kept > 0 : kept == 10);
    json_decref(j);
  }
  char *csv = read_file(path_in("j1/results.csv"));
  CHECK_STR_CONTAINS(csv, "id,wall [mm],pivot_z [mm],targets,opposite.status,opposite.roll_stiffness_Nm_per_deg [N m/deg],");
  CHECK_STR_CONTAINS(csv, "\n1,6,40,met,ok,");
  CHECK_STR_CONTAINS(csv, "\n2,5.5,40,missed,ok,");
  int rows = 0;
  for (const char *c = csv; c && *c; c++) rows += *c == '\n';
  CHECK(rows == 6);

  /* three shards, merged */
  for (int i = 1; i <= 3; i++) {
    char args[256];
    snprintf(args, sizeof args, "study s.yaml --shard %d/3 --out sh%d --jobs 1", i, i);
    CHECK(ctbarig(args, NULL) == 0);
  }
  CHECK(ctbarig("study merge sh1 sh2 --out merged", &err) == 3); /* shard 3 missing */
  CHECK_STR_CONTAINS(err, "1 of 5 designs are in no shard");
  free(err);
  CHECK(ctbarig("study merge sh3 --out merged", NULL) == 0); /* the merge resumes too */
  CHECK(same_file(path_in("j1/results.csv"), path_in("merged/results.csv")));

  /* every run kept on disk, each by `ctbarig run` */
  CHECK(ctbarig("study s.yaml --out keep --keep-runs --jobs 2", NULL) == 0);
  CHECK(same_file(path_in("j1/results.csv"), path_in("keep/results.csv")));
  CHECK(exists(path_in("keep/runs/3/opposite/channels.csv")) && exists(path_in("keep/runs/3/lateral.yaml")));

  /* resume: the journal cut in the middle of its last line */
  char *journal = read_file(path_in("j2/designs.jsonl"));
  const size_t n = journal ? strlen(journal) : 0;
  char *third = journal;
  for (int k = 0; third && k < 3; k++) third = strchr(third, '\n') ? strchr(third, '\n') + 1 : NULL;
  if (third) {
    third[20] = '\0'; /* header and two designs whole, the third cut */
    write_file(path_in("j2/designs.jsonl"), journal);
  }
  remove(path_in("j2/results.csv"));
  CHECK(ctbarig("study s.yaml --out j2 --jobs 2", &err) == 0);
  CHECK_STR_CONTAINS(err, "2 designs complete in j2, skipped");
  CHECK_STR_CONTAINS(err, "3 of 3 designs");
  free(err);
  CHECK(same_file(path_in("j1/results.csv"), path_in("j2/results.csv")));
  char *again = read_file(path_in("j2/designs.jsonl"));
  int lines = 0;
  for (const char *c = again; c && *c; c++) lines += *c == '\n';
  CHECK(lines == 6 && n > 0);
  free(again), free(journal);

  /* a journal of another study is refused */
  write_study("s2.yaml", "{type: full_factorial, levels: 2}", "");
  CHECK(ctbarig("study s2.yaml --out j2", &err) == 3);
  CHECK_STR_CONTAINS(err, "is the journal of another study");
  free(err);

  /* one at a time against single runs: the same numbers */
  char set_lo[512], set_hi[512], set_z[512];
  snprintf(set_lo, sizeof set_lo, "--set test.points=5 --set model.profiles.centre.thickness=5.5 --set model.profiles.end.thickness=5.5");
  snprintf(set_hi, sizeof set_hi, "--set test.points=5 --set model.profiles.centre.thickness=6.5 --set model.profiles.end.thickness=6.5");
  snprintf(set_z, sizeof set_z, "--set test.points=5 --set model.ctba.hardpoints.trailing_arm_mount.2=45");
  const char *k = "roll_stiffness_Nm_per_deg";
  const double base = single_run(OPP, "--set test.points=5", k), lo = single_run(OPP, set_lo, k), hi = single_run(OPP, set_hi, k);
  const double zhi = single_run(OPP, set_z, k);
  double elo = NAN, ehi = NAN, zlo = NAN, zh = NAN;
  CHECK(oat_effects(path_in("j1"), "opposite.roll_stiffness_Nm_per_deg", "wall", &elo, &ehi) == 0);
  CHECK(oat_effects(path_in("j1"), "opposite.roll_stiffness_Nm_per_deg", "pivot_z", &zlo, &zh) == 0);
  CHECK_NEAR(elo, lo - base, 1e-6 * fabs(base));
  CHECK_NEAR(ehi, hi - base, 1e-6 * fabs(base));
  CHECK_NEAR(zh, zhi - base, 1e-6 * fabs(base));
  CHECK(ehi > 0 && elo < 0); /* a thicker beam is stiffer in roll */
  printf("one at a time: roll stiffness %.6g N m/deg at the base; wall 5.5 / 6.5 mm: %+.6g / %+.6g (single runs %+.6g / %+.6g); "
         "pivot z 45 mm: %+.6g (single run %+.6g)\n", base, elo, ehi, lo - base, hi - base, zh, zhi - base);
  free(csv);
}

/* A design that does not settle fails alone; the study completes. */
static void test_failing_design(void) {
  char text[2048];
  snprintf(text, sizeof text,
           "study: unsettled\n"
           "tests:\n  - {rig: %s, name: lateral}\n"
           "parameters:\n  - {name: max_time, path: test.max_time, unit: s, levels: [3.0, 0.15]}\n"
           "design: {type: full_factorial}\n", LAT);
  write_file(path_in("u.yaml"), text);
  CHECK(ctbarig("study u.yaml --out u --jobs 2", NULL) == 0);
  char *csv = read_file(path_in("u/results.csv"));
  CHECK_STR_CONTAINS(csv, "\n1,3,ok,");
  CHECK_STR_CONTAINS(csv, "\n2,0.15,not_settled,,,the run did not settle within test.max_time\n");
  free(csv);
}

/* A design that runs away (a dynamic run of 1e5 s that cannot settle: hours) is stopped at
 * the timeout and fails with why; the other designs (the same rig, settling in well under a
 * second) complete; a bad timeout: is FILE:LINE:COL. */
static void test_timeout(void) {
  char text[2048];
  snprintf(text, sizeof text,
           "study: runaway\n"
           "tests:\n  - {rig: %s/rigs/cantilever_table1.yaml, name: tip, set: [test.solver=dynamic]}\n"
           "parameters:\n"
           "  - {name: max_time, path: test.max_time, unit: s, levels: [2, 100000]}\n"
           "  - {name: velocity, path: test.settle.velocity, unit: mm/s, levels: [0.1, 1e-300]}\n"
           "design: {type: full_factorial}\n"
           "timeout: 1e6\n", CTBARIG_SOURCE_DIR);
  write_file(path_in("run.yaml"), text);
  char *err = NULL;
  CHECK(ctbarig("study run.yaml --out run --jobs 2 --timeout 4", &err) == 0); /* --timeout overrides the file's */
  char *csv = read_file(path_in("run/results.csv"));
  CHECK_STR_CONTAINS(csv, "\n1,2,0.1,ok,");
  CHECK_STR_CONTAINS(csv, "\n2,2,1e-300,not_settled,"); /* 1e-300 mm/s is never reached: 2 s of simulated time */
  CHECK_STR_CONTAINS(csv, "\n3,100000,0.1,ok,");        /* settles long before its max_time */
  CHECK_STR_CONTAINS(csv, "\n4,100000,1e-300,failed,,,timed out after 4 s (the study's timeout; its worker was stopped)\n");
  free(csv), free(err);
  char *p = strstr(text, "timeout: 1e6");
  snprintf(p, sizeof text - (size_t)(p - text), "timeout: -2\n");
  write_file(path_in("run.yaml"), text);
  CHECK(ctbarig("study run.yaml --out run_bad", &err) == 2);
  CHECK_STR_CONTAINS(err, "run.yaml:8:10: timeout must be 0 (none) to 1e6 s, got -2");
  CHECK(!exists(path_in("run_bad")));
  free(err);
}

/* A child process of pid (from /proc/N/stat), or 0. */
static int child_of(pid_t pid) {
  DIR *d = opendir("/proc");
  struct dirent *e;
  int found = 0;
  while (d && !found && (e = readdir(d))) {
    char path[300], comm[256];
    int ppid = 0;
    if (e->d_name[0] < '0' || e->d_name[0] > '9') continue;
    snprintf(path, sizeof path, "/proc/%s/stat", e->d_name);
    FILE *f = fopen(path, "r");
    if (f && fscanf(f, "%*d (%255[^)]) %*c %d", comm, &ppid) == 2 && ppid == (int)pid) found = atoi(e->d_name);
    if (f) fclose(f);
  }
  if (d) closedir(d);
  return found;
}

/* A worker killed in the middle of the study fails the test it was running, alone. */
static void test_worker_dies(void) {
  char text[2048], journal[600];
  snprintf(text, sizeof text,
           "study: crash\n"
           "tests:\n  - {rig: %s, name: opposite, set: [test.points=5]}\n"
           "parameters:\n  - {name: wall, path: model.profiles.centre.thickness, unit: mm, range: [5, 7]}\n"
           "design: {type: latin_hypercube, samples: 24, seed: 5}\n", OPP);
  write_file(path_in("crash.yaml"), text);
  snprintf(journal, sizeof journal, "%s/crash/designs.jsonl", tmp);
  fflush(NULL); /* the child must not write this process's buffered output again */
  const pid_t pid = fork();
  if (pid == 0) {
    if (chdir(tmp) == 0 && freopen("crash.out", "w", stdout) && freopen("crash.err", "w", stderr))
      execl(CTBARIG_BINARY, CTBARIG_BINARY, "study", "crash.yaml", "--out", "crash", "--jobs", "1", (char *)NULL);
    _exit(127);
  }
  int killed = 0, status = 0, ended = 0;
  for (int tries = 0; tries < 6000 && !killed && !ended; tries++) { /* once two designs are in, kill the worker */
    usleep(20000);                                                    /* (at most 2 min: ASan, a loaded machine) */
    ended = waitpid(pid, &status, WNOHANG) == pid;
    char *j = read_file(journal);
    int lines = 0;
    for (const char *c = j; c && *c; c++) lines += *c == '\n';
    free(j);
    if (lines < 3) continue;
    const int worker = child_of(pid);
    if (worker > 0 && kill(worker, SIGKILL) == 0) killed = 1;
  }
  if (!ended) waitpid(pid, &status, 0);
  CHECK(killed);
  CHECK(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  char *csv = read_file(path_in("crash/results.csv"));
  int ok = 0, failed = 0;
  for (char *line = csv ? strchr(csv, '\n') : NULL; line && line[1]; line = strchr(line + 1, '\n')) {
    char status[32] = ""; /* id,wall,STATUS,... */
    if (sscanf(line + 1, "%*[^,],%*[^,],%31[^,]", status) == 1) ok += !strcmp(status, "ok"), failed += !strcmp(status, "failed");
  }
  CHECK(failed == 1 && ok == 23);
  CHECK_STR_CONTAINS(csv, "the worker running it died of signal 9 (Killed)");
  free(csv);
}

/* ---- the optimiser against a bisection of single runs ---- */

static double roll_stiffness(const Study *st, double wall) {
  TestResult *r = malloc(sizeof *r);
  study_evaluate(st, 0, &wall, 1, r);
  const double v = study_kpi_value(r, "roll_stiffness_Nm_per_deg");
  free(r);
  return v;
}

static void test_optimise(void) {
  char text[2048];
  snprintf(text, sizeof text,
           "study: seek\n"
           "tests:\n  - {rig: %s, name: opposite, set: [test.points=5]}\n"
           "parameters:\n  - {name: wall, path: model.profiles.centre.thickness, unit: mm, range: [4, 8]}\n"
           "targets:\n  - {kpi: opposite.roll_stiffness_Nm_per_deg, value: 1000, tolerance: 0.1%%}\n"
           "optimise: {parameters: [wall], algorithm: bobyqa, xtol: 1e-6}\n", OPP);
  write_file(path_in("seek.yaml"), text);
  Study *st = calloc(1, sizeof *st);
  SpecError err;
  CHECK(study_compile(path_in("seek.yaml"), NULL, NULL, 0, st, &err) == 0);
  double a = 4.0, b = 8.0, fa = roll_stiffness(st, a) - 1000, fb = roll_stiffness(st, b) - 1000;
  CHECK(fa < 0 && fb > 0);
  int runs = 2;
  while (b - a > 1e-6 * b && runs < 60) { /* bisection of single runs */
    const double m = 0.5 * (a + b), fm = roll_stiffness(st, m) - 1000;
    runs++;
    if (fm < 0) a = m;
    else b = m;
  }
  const double bisected = 0.5 * (a + b);
  study_free(st);
  free(st);
  CHECK(ctbarig("study seek.yaml --out seek --jobs 2", NULL) == 0);
  json_error_t je;
  json_t *j = json_load_file(path_in("seek/study.json"), 0, &je), *o = json_object_get(j, "optimise");
  const double found = json_number_value(json_object_get(json_object_get(o, "best"), "wall"));
  const double kpi = json_number_value(json_object_get(json_object_get(o, "best_kpis"), "opposite.roll_stiffness_Nm_per_deg"));
  const int evaluations = (int)json_integer_value(json_object_get(o, "evaluations"));
  CHECK_REL(found, bisected, 1e-3);
  CHECK(json_is_true(json_object_get(o, "targets_met")));
  /* the best design's rig file, run by itself, gives the same roll stiffness */
  const double rerun = summary_kpi(path_in("seek/best/opposite"), "roll_stiffness_Nm_per_deg");
  char a10[32], b10[32]; /* summary.json has 10 significant digits */
  snprintf(a10, sizeof a10, "%.10g", rerun);
  snprintf(b10, sizeof b10, "%.10g", kpi);
  CHECK(strcmp(a10, b10) == 0);
  CHECK_REL(kpi, 1000.0, 1e-3);
  char *rig = read_file(path_in("seek/best/opposite.yaml"));
  CHECK_STR_CONTAINS(rig, "set:\n  - \"test.points=5\"\n  - \"model.profiles.centre.thickness=");
  CHECK(rig && !strstr(rig, "\ncompare:") && !strstr(rig, "!include"));
  free(rig);
  printf("optimiser (bobyqa): wall %.9g mm after %d evaluations (roll stiffness %.9g N m/deg); bisection of %d single runs: "
         "%.9g mm; difference %.3g %%\n", found, evaluations, kpi, runs, bisected, 100 * (found / bisected - 1));
  json_decref(j);
}

/* Lines in a file (0 if there is none). */
static int count_lines(const char *path) {
  char *text = read_file(path);
  int lines = 0;
  for (const char *c = text; c && *c; c++) lines += *c == '\n';
  free(text);
  return lines;
}

/* The optimisation of seek.yaml killed (SIGKILL, the whole study) after its third journalled
 * evaluation, then run again into the same directory: it takes those from the journal, runs the
 * rest, and writes the same optimise.csv bytes as the run that was never stopped (seek/). */
static void test_optimise_resume(void) {
  char journal[600];
  snprintf(journal, sizeof journal, "%s/seek_killed/optimise.jsonl", tmp);
  fflush(NULL); /* the child must not write this process's buffered output again */
  const pid_t pid = fork();
  if (pid == 0) {
    if (chdir(tmp) == 0 && freopen("seek_killed.out", "w", stdout) && freopen("seek_killed.err", "w", stderr))
      execl(CTBARIG_BINARY, CTBARIG_BINARY, "study", "seek.yaml", "--out", "seek_killed", "--jobs", "1", (char *)NULL);
    _exit(127);
  }
  int killed = 0, status = 0, ended = 0, lines = 0;
  for (int tries = 0; tries < 6000 && !killed && !ended; tries++) { /* at most 2 min (ASan, a loaded machine) */
    usleep(20000);
    ended = waitpid(pid, &status, WNOHANG) == pid;
    if (!ended && (lines = count_lines(journal)) >= 4) killed = kill(pid, SIGKILL) == 0; /* the header and 3 evaluations */
  }
  if (!ended) waitpid(pid, &status, 0);
  CHECK(killed && WIFSIGNALED(status));
  CHECK(!exists(path_in("seek_killed/optimise.csv"))); /* it was stopped before its end */
  CHECK(ctbarig("study seek.yaml --out seek_killed --jobs 2", NULL) == 0);
  CHECK(same_file(path_in("seek/optimise.csv"), path_in("seek_killed/optimise.csv")));
  json_error_t je;
  json_t *a = json_load_file(path_in("seek/study.json"), 0, &je), *b = json_load_file(path_in("seek_killed/study.json"), 0, &je);
  json_t *oa = json_object_get(a, "optimise"), *ob = json_object_get(b, "optimise");
  const int total = (int)json_integer_value(json_object_get(oa, "evaluations"));
  const int kept = (int)json_integer_value(json_object_get(ob, "from_journal"));
  CHECK(total > 5 && (int)json_integer_value(json_object_get(ob, "evaluations")) == total);
  CHECK(kept >= 3 && kept < total); /* those journalled before the kill (one more may have been written) */
  CHECK(json_equal(json_object_get(oa, "best"), json_object_get(ob, "best")));
  CHECK(json_equal(json_object_get(oa, "best_kpis"), json_object_get(ob, "best_kpis")));
  CHECK(count_lines(journal) == total + 1);
  /* and again: every evaluation from the journal, nothing run */
  CHECK(ctbarig("study seek.yaml --out seek_killed --jobs 2", NULL) == 0);
  json_decref(b);
  b = json_load_file(path_in("seek_killed/study.json"), 0, &je);
  CHECK((int)json_integer_value(json_object_get(json_object_get(b, "optimise"), "from_journal")) == total);
  CHECK(same_file(path_in("seek/optimise.csv"), path_in("seek_killed/optimise.csv")));
  printf("resumed optimisation: killed after %d of %d evaluations, %d taken from the journal, optimise.csv identical\n", lines - 1,
         total, kept);
  json_decref(a), json_decref(b);
}

/* --verify-fe: the whole-axle CalculiX deck of the base and of the best design, beside the beam
 * model (the linear +-2 mm rig, 40 mm shells: a few seconds of ccx). */
static void test_verify_fe(void) {
  char text[2048];
  snprintf(text, sizeof text,
           "study: fe\n"
           "tests:\n  - {rig: %s/rigs/ctba_opposite_wheel_travel_linear.yaml, name: linear}\n"
           "parameters:\n  - {name: wall, path: [model.profiles.centre.thickness, model.profiles.end.thickness], unit: mm, "
           "range: [5, 7]}\n"
           "targets:\n  - {kpi: linear.roll_stiffness_Nm_per_deg, value: 1000, tolerance: 0.2%%}\n"
           "optimise: {xtol: 1e-3}\n", CTBARIG_SOURCE_DIR);
  write_file(path_in("fe.yaml"), text);
  CHECK(ctbarig("study fe.yaml --out fe --verify-fe --mesh-size 40 --jobs 2", NULL) == 0);
  char *csv = read_file(path_in("fe/fe.csv"));
  int rows = 0;
  for (const char *c = csv; c && *c; c++) rows += *c == '\n';
  CHECK(rows == 11); /* the header, 5 KPIs of the base and of the best */
  double beam[2] = {NAN, NAN}, shell[2] = {NAN, NAN};
  for (int k = 0; k < 2; k++) {
    char key[64];
    snprintf(key, sizeof key, "%s,linear,roll_stiffness_Nm_per_deg,", k ? "best" : "base");
    const char *p = csv ? strstr(csv, key) : NULL;
    if (p) sscanf(p + strlen(key), "%lf,%lf", &beam[k], &shell[k]);
  }
  const double single = single_run(CTBARIG_SOURCE_DIR "/rigs/ctba_opposite_wheel_travel_linear.yaml", "", "roll_stiffness_Nm_per_deg");
  CHECK_REL(beam[0], single, 1e-9); /* the base row's beam KPI is the rig's own */
  CHECK_REL(beam[1], 1000.0, 2e-3); /* the best design's: the target */
  CHECK_REL(shell[0], beam[0], 0.02); /* the shells within 2 % (README: +0.5 % at 40 mm) */
  CHECK_REL(shell[1], beam[1], 0.02);
  CHECK(shell[1] > shell[0]); /* the thicker best design is stiffer in the shells too */
  CHECK(exists(path_in("fe/plots/fe_linear.png")));
  printf("verify-fe (40 mm shells): roll stiffness base %.6g / %.6g, best %.6g / %.6g N m/deg (beam / shells)\n", beam[0],
         shell[0], beam[1], shell[1]);
  free(csv);
}

/* The beam and shell roll stiffness of fe.csv's row of design `label` (base, best). */
static int fe_row(const char *csv, const char *label, const char *test, double *beam, double *shell) {
  char key[128];
  snprintf(key, sizeof key, "\n%s,%s,roll_stiffness_Nm_per_deg,", label, test);
  const char *p = csv ? strstr(csv, key) : NULL;
  return p && sscanf(p + strlen(key), "%lf,%lf", beam, shell) == 2 ? 0 : -1;
}

/* --verify-fe --nlgeom: the geometrically nonlinear whole-axle deck of the base and of the best
 * design (the same study as test_verify_fe, 5 points, 40 mm shells: two ccx runs of some 6 s).
 * At +-2 mm the axle is linear, so the NLGEOM shells must give the linear deck's roll stiffness
 * (test_verify_fe's fe.csv) within 0.2 %; the beam model's KPIs stand beside them in fe.csv,
 * study.json and the plot, and the decks are NLGEOM ones. */
static void test_verify_fe_nlgeom(void) {
  CHECK(ctbarig("study fe.yaml --out fe_nl --verify-fe --nlgeom --mesh-size 40 --jobs 2 --set linear:test.points=5", NULL) == 0);
  char *nl = read_file(path_in("fe_nl/fe.csv")), *lin = read_file(path_in("fe/fe.csv"));
  double beam[2], shell[2], beam_lin[2], shell_lin[2];
  CHECK(fe_row(nl, "base", "linear", &beam[0], &shell[0]) == 0 && fe_row(nl, "best", "linear", &beam[1], &shell[1]) == 0);
  CHECK(fe_row(lin, "base", "linear", &beam_lin[0], &shell_lin[0]) == 0 && fe_row(lin, "best", "linear", &beam_lin[1], &shell_lin[1]) == 0);
  const double single = single_run(CTBARIG_SOURCE_DIR "/rigs/ctba_opposite_wheel_travel_linear.yaml", "--set test.points=5",
                                   "roll_stiffness_Nm_per_deg");
  CHECK_REL(beam[0], single, 1e-9);      /* the base row's beam KPI is the rig's own (5 points) */
  CHECK_REL(beam[1], 1000.0, 2e-3);      /* the best design's: the target */
  CHECK_REL(shell[0], shell_lin[0], 2e-3); /* NLGEOM = linear at +-2 mm */
  CHECK_REL(shell[1], shell_lin[1], 2e-3);
  CHECK_REL(shell[0], beam[0], 0.02);    /* and the beam model within 2 % of the shells */
  CHECK(shell[1] > shell[0]);
  char *inp = read_file(path_in("fe_nl/fe/best/linear/ctba_opposite_wheel_travel_linear.inp"));
  CHECK_STR_CONTAINS(inp, "NLGEOM");
  free(inp);
  json_error_t je;
  json_t *j = json_load_file(path_in("fe_nl/study.json"), 0, &je), *fe = json_object_get(j, "verify_fe");
  CHECK(!strcmp(json_string_value(json_object_get(fe, "deck")) ? json_string_value(json_object_get(fe, "deck")) : "", "nlgeom"));
  CHECK(json_array_size(json_object_get(fe, "kpis")) == 10); /* 5 KPIs of the base and of the best, beam beside shells */
  json_decref(j);
  CHECK(exists(path_in("fe_nl/plots/fe_linear.png")));
  printf("verify-fe --nlgeom (40 mm shells, 5 points): roll stiffness base %.6g / %.6g, best %.6g / %.6g N m/deg (beam / shells); "
         "the linear deck's shells %.6g / %.6g (NLGEOM - linear %+.3f %% / %+.3f %%)\n", beam[0], shell[0], beam[1], shell[1],
         shell_lin[0], shell_lin[1], 100 * (shell[0] / shell_lin[0] - 1), 100 * (shell[1] / shell_lin[1] - 1));
  free(nl), free(lin);
}

static void test_slurm(void) {
  write_study("sl.yaml", "{type: one_at_a_time}", "");
  CHECK(ctbarig("study sl.yaml --slurm --shards 4 --jobs 2 --out slurm_out --set opposite:test.points=11 --timeout 90", NULL) == 0);
  char *array = read_file(path_in("slurm_out/slurm/array.sbatch")), *merge = read_file(path_in("slurm_out/slurm/merge.sbatch"));
  char *submit = read_file(path_in("slurm_out/slurm/submit.sh"));
  CHECK_STR_CONTAINS(array, "#SBATCH --array=1-4\n");
  CHECK_STR_CONTAINS(array, "#SBATCH --cpus-per-task=2\n");
  CHECK_STR_CONTAINS(array, " --set 'opposite:test.points=11' --shard \"${SLURM_ARRAY_TASK_ID}/4\" --out '");
  CHECK_STR_CONTAINS(array, "--jobs \"${SLURM_CPUS_PER_TASK:-2}\" --timeout 90\n"); /* each shard stops a runaway test as the local run does */
  CHECK_STR_CONTAINS(merge, "for ((i = 1; i <= 4; i++)); do shards+=(");
  CHECK_STR_CONTAINS(merge, " study merge \"${shards[@]}\" --out '");
  CHECK_STR_CONTAINS(submit, "sbatch --parsable --dependency=afterok:\"$array\" ");
  free(array), free(merge), free(submit);
}

int main(void) {
  snprintf(tmp, sizeof tmp, "/tmp/ctbarig_test_study_XXXXXX");
  if (!mkdtemp(tmp)) return 1;
  test_lhs();
  test_src();
  test_designs();
  test_bad_files();
  test_invalid_design();
  test_small_study();
  test_failing_design();
  test_worker_dies();
  test_timeout();
  test_optimise();
  test_optimise_resume();
  test_verify_fe();
  test_verify_fe_nlgeom();
  test_slurm();
  char cmd[400];
  snprintf(cmd, sizeof cmd, "rm -rf %s", tmp);
  if (check_failures == 0 && system(cmd) != 0) return 1;
  return check_report("test_study");
}
