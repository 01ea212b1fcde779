/* test_cli.c: the ctbarig command line, run as a user runs it.
 *  - every class of bad input is one line "FILE:LINE:COL: message" on stderr, exit 2, and no
 *    output directory (not even DIR.partial);
 *  - --set overrides change the result, and --set on a missing path is an error;
 *  - a good run writes channels.csv, summary.json and run.log, and the same rig gives the
 *    same bytes twice;
 *  - --help documents the commands. */
#include <math.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include "check.h"
#include "files.h"
#include "run/run.h"

#define RIG CTBARIG_SOURCE_DIR "/rigs/cantilever_table1.yaml"

static char tmpdir[256];

static int exists(const char *path) {
  struct stat st;
  return stat(path, &st) == 0;
}

/* Runs ctbarig with args; returns the exit code, stderr in *err (malloc'd). */
static int ctbarig(const char *args, char **out, char **err) {
  char cmd[4096], outp[300], errp[300];
  snprintf(outp, sizeof outp, "%s/stdout", tmpdir);
  snprintf(errp, sizeof errp, "%s/stderr", tmpdir);
  snprintf(cmd, sizeof cmd, "%s %s >%s 2>%s", CTBARIG_BINARY, args, outp, errp);
  int status = system(cmd);
  if (out) *out = read_file(outp);
  if (err) *err = read_file(errp);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/* Line number (1-based) of the first line of `text` containing `needle`. */
static int line_of(const char *text, const char *needle) {
  const char *p = strstr(text, needle);
  if (!p) return -1;
  int line = 1;
  for (const char *q = text; q < p; q++) line += *q == '\n';
  return line;
}

/* The rig with the first occurrence of `from` replaced by `to`. */
static char *edited_rig(const char *from, const char *to) {
  char *rig = read_file(RIG);
  char *p = strstr(rig, from);
  if (!p) {
    fprintf(stderr, "test bug: '%s' not in the rig\n", from);
    return rig;
  }
  size_t n = strlen(rig) - strlen(from) + strlen(to) + 1;
  char *res = malloc(n);
  snprintf(res, n, "%.*s%s%s", (int)(p - rig), rig, to, p + strlen(from));
  free(rig);
  return res;
}

typedef struct {
  const char *from, *to;  /* edit of the shipped rig */
  const char *at;         /* text on the line where the error must point ("" = line 1) */
  int col;                /* expected column, 0 = do not check */
  const char *message;    /* expected part of the message */
  int col_line;           /* expected line when `at` is NULL */
} BadCase;

static void check_rejected(const char *rigpath, const char *text, const BadCase *c) {
  char args[1024], outdir[300], partial[320], prefix[400];
  snprintf(outdir, sizeof outdir, "%s/out", tmpdir);
  snprintf(partial, sizeof partial, "%s.partial", outdir);
  snprintf(args, sizeof args, "run %s --quiet --out %s", rigpath, outdir);
  char *err = NULL;
  const int rc = ctbarig(args, NULL, &err);
  const int line = c->at ? (c->at[0] ? line_of(text, c->at) : 1) : c->col_line;
  if (c->col)
    snprintf(prefix, sizeof prefix, "%s:%d:%d: ", rigpath, line, c->col);
  else
    snprintf(prefix, sizeof prefix, "%s:%d:", rigpath, line);
  CHECK(rc == 2);
  CHECK_STR_CONTAINS(err, prefix);
  CHECK(err && strncmp(err, prefix, strlen(prefix)) == 0);
  CHECK_STR_CONTAINS(err, c->message);
  CHECK(err && strchr(err, '\n') == err + strlen(err) - 1); /* exactly one line */
  CHECK(!exists(outdir) && !exists(partial));
  if (rc != 2 || !err || !strstr(err, c->message)) fprintf(stderr, "  case '%s' -> '%s': got: %s\n", c->from, c->to, err ? err : "");
  free(err);
}

static void test_rejections(void) {
  static const BadCase cases[] = {
      {"elements: 1", "elemnts: 1", "elemnts: 1", 7, "unknown key 'elemnts' in beam (did you mean 'elements'?)", 0},
      {"      nu: 0.3\n", "", "- name: steel", 0, "missing required key 'nu'", 0},
      {"E: 210000", "E: [210000]", "E: [210000]", 10, "expected a number", 0},
      {"E: 210000", "E: .nan", "E: .nan", 10, "not a finite number", 0},
      {"E: 210000", "E: 1e999", "E: 1e999", 10, "not a finite number", 0},
      {"E: 210000", "E: 0", "E: 0", 10, "E must be > 0", 0},
      {"E: 210000", "E: -210000", "E: -210000", 10, "E must be > 0", 0},
      {"nu: 0.3", "nu: 0.5", "nu: 0.5", 11, "nu must lie in (-1, 0.5)", 0},
      {"nu: 0.3", "nu: -1.2", "nu: -1.2", 11, "nu must lie in (-1, 0.5)", 0},
      {"density: 7.85e-6", "density: -7.85e-6", "density: -7.85e-6", 16, "density must be >= 0", 0},
      {"density: 7.85e-6", "density: 7850", "density: 7850", 16, "not physical in kg/mm^3", 0},
      {"to: [1000, 0, 0]", "to: [0, 0, 0]", "to: [0, 0, 0]", 11, "zero-length beam", 0},
      {"elements: 1", "elements: 0", "elements: 0", 17, "elements must be 1 to", 0},
      {"elements: 1", "elements: 2.5", "elements: 2.5", 17, "expected a whole number", 0},
      {"step: 0.001", "step: 0", "step: 0", 9, "step must be > 0", 0},
      {"step: 0.001", "step: -0.001", "step: -0.001", 9, "step must be > 0", 0},
      {"theory: timoshenko", "theory: timoshenkoo", "theory: timoshenkoo", 15, "is not a valid theory", 0},
      {"z_axis: [0, 0, 1]", "z_axis: [1, 0, 0]", "z_axis: [1, 0, 0]", 15, "not parallel", 0},
      {"z_axis: [0, 0, 1]", "z_axis: [0, 1]", "z_axis: [0, 1]", 15, "expected 3 numbers", 0},
      {"section: bar_6x110", "section: bar", "section: bar", 16, "no section named 'bar'", 0},
      {"node: beam.end", "node: beam.tip", "node: beam.tip", 13, "no node 'beam.tip'", 0},
      {"width: 6 ", "width: 0 ", "width: 0 ", 14, "width must be > 0", 0},
  };
  char path[300];
  snprintf(path, sizeof path, "%s/bad.yaml", tmpdir);
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    char *text = edited_rig(cases[i].from, cases[i].to);
    write_file(path, text);
    check_rejected(path, text, &cases[i]);
    free(text);
  }
  /* Not YAML, and empty. */
  /* libyaml notices the unclosed flow sequence at the end of the input (line 4). */
  static const BadCase not_yaml = {"", "", NULL, 1, "YAML syntax error: did not find expected ',' or ']'", 4};
  const char *broken = "rig: x\nmodel:\n  - [unclosed\n";
  write_file(path, broken);
  check_rejected(path, broken, &not_yaml);
  static const BadCase empty = {"", "", "", 1, "empty rig file", 0};
  write_file(path, "# nothing but a comment\n");
  check_rejected(path, "", &empty);
  static const BadCase not_map = {"", "", "", 1, "map", 0};
  write_file(path, "- just\n- a list\n");
  check_rejected(path, "", &not_map);
}

static void test_set_errors(void) {
  char *err = NULL;
  int rc = ctbarig("check " RIG " --set model.nothere.x=1", NULL, &err);
  CHECK(rc == 2);
  CHECK_STR_CONTAINS(err, "--set model.nothere.x=1: ");
  CHECK_STR_CONTAINS(err, "no key 'nothere'");
  free(err);
  rc = ctbarig("check " RIG " --set test.stepp=0.002", NULL, &err);
  CHECK(rc == 2);
  CHECK_STR_CONTAINS(err, "unknown key 'stepp' in test (did you mean 'step'?)");
  free(err);
  rc = ctbarig("check " RIG " --set model.beams.7.elements=2", NULL, &err);
  CHECK(rc == 2);
  free(err);
  rc = ctbarig("check " RIG " --set model.beams.beam.elements=0", NULL, &err);
  CHECK(rc == 2);
  CHECK_STR_CONTAINS(err, "--set model.beams.beam.elements=0: elements must be 1 to");
  free(err);
  rc = ctbarig("check " RIG " --set model.beams.beam.elements=16", NULL, &err);
  CHECK(rc == 0);
  free(err);
}

static void test_run_outputs(void) {
  char args[600], path[400];
  char *out = NULL, *csv1, *csv2, *sum1, *sum2;
  snprintf(args, sizeof args, "run " RIG " --quiet --out %s/run1 --set model.beams.beam.elements=4", tmpdir);
  CHECK(ctbarig(args, &out, NULL) == 0);
  CHECK_STR_CONTAINS(out, "tip_displacement_mm = 2.889");
  free(out);
  snprintf(args, sizeof args, "run " RIG " --quiet --out %s/run2 --set model.beams.beam.elements=4", tmpdir);
  CHECK(ctbarig(args, NULL, NULL) == 0);
  snprintf(path, sizeof path, "%s/run1/channels.csv", tmpdir);
  csv1 = read_file(path);
  snprintf(path, sizeof path, "%s/run2/channels.csv", tmpdir);
  csv2 = read_file(path);
  CHECK(csv1 && csv2 && strcmp(csv1, csv2) == 0); /* deterministic to the byte */
  CHECK_STR_CONTAINS(csv1, "time [s],load_factor [-],tip_dx [mm]");
  snprintf(path, sizeof path, "%s/run1/summary.json", tmpdir);
  sum1 = read_file(path);
  snprintf(path, sizeof path, "%s/run2/summary.json", tmpdir);
  sum2 = read_file(path);
  CHECK_STR_CONTAINS(sum1, "\"status\": \"pass\""); /* the rig's compare block passed */
  CHECK_STR_CONTAINS(sum1, "\"tip_displacement_mm\": 2.889");
  CHECK_STR_CONTAINS(sum1, "\"step_s\": 0.001");
  CHECK_STR_CONTAINS(sum1, "\"wall_time_s\"");
  /* Same bytes apart from the wall time line. */
  char *w1 = strstr(sum1, "\"wall_time_s\""), *w2 = strstr(sum2, "\"wall_time_s\"");
  CHECK(w1 && w2 && (w1 - sum1) == (w2 - sum2) && strncmp(sum1, sum2, (size_t)(w1 - sum1)) == 0);
  snprintf(path, sizeof path, "%s/run1/run.log", tmpdir);
  CHECK(exists(path));
  snprintf(path, sizeof path, "%s/run1.partial", tmpdir);
  CHECK(!exists(path));
  free(csv1);
  free(csv2);
  free(sum1);
  free(sum2);
  /* A run that does not settle says so and exits 3 (settling in time, cut short). */
  snprintf(args, sizeof args, "run " RIG " --quiet --out %s/run3 --set test.solver=dynamic --set test.max_time=0.06",
           tmpdir);
  CHECK(ctbarig(args, NULL, NULL) == 3);
  snprintf(path, sizeof path, "%s/run3/summary.json", tmpdir);
  sum1 = read_file(path);
  CHECK_STR_CONTAINS(sum1, "\"status\": \"not_settled\"");
  CHECK_STR_CONTAINS(sum1, "\"message\": \"the static load (load factor 1) did not settle within test.max_time: "
                           "equilibrium residual ");
  free(sum1);
  /* Explicit forces at a step far too large diverge: the run stops with status failed. */
  char *err = NULL;
  snprintf(args, sizeof args,
           "run " RIG " --quiet --out %s/run4 --set test.solver=dynamic --set test.integrator=explicit --set test.step=1e-4 "
           "--set model.beams.beam.elements=4", tmpdir);
  CHECK(ctbarig(args, NULL, &err) == 3);
  CHECK_STR_CONTAINS(err, "run failed: the simulation diverged");
  free(err);
  snprintf(path, sizeof path, "%s/run4/summary.json", tmpdir);
  sum1 = read_file(path);
  CHECK_STR_CONTAINS(sum1, "\"status\": \"failed\"");
  CHECK_STR_CONTAINS(sum1, "diverged");
  free(sum1);
  /* the rig has a compare block it did not get to: a failing JUnit case all the same */
  snprintf(path, sizeof path, "%s/run4/compare/junit.xml", tmpdir);
  sum1 = read_file(path);
  CHECK_STR_CONTAINS(sum1, "tests=\"1\" failures=\"1\"");
  CHECK_STR_CONTAINS(sum1, "<failure message=\"failed: the simulation diverged");
  free(sum1);
}

/* A K&C run that does not settle: not_settled (not failed, whatever it could not plot), the
 * point that failed with its input (the sine's value there, by hand) and its residual (above
 * settle.force), exit 3, a failing JUnit case; its progress lines count points, not time. */
static void test_not_settled(void) {
  char args[800], path[400], *out = NULL, *err = NULL;
  snprintf(args, sizeof args,
           "run " CTBARIG_SOURCE_DIR "/rigs/ctba_opposite_wheel_travel.yaml --out %s/ns --set test.solver=dynamic "
           "--set test.settle.max_time=0.3", tmpdir);
  CHECK(ctbarig(args, &out, &err) == 3);
  snprintf(path, sizeof path, "%s/ns/summary.json", tmpdir);
  char *sum = read_file(path);
  CHECK_STR_CONTAINS(sum, "\"status\": \"not_settled\"");
  const char *msg = sum ? strstr(sum, "\"message\": \"point ") : NULL;
  int k = 0, n = 0;
  double travel = 0, residual = 0, limit = 0;
  const int got = msg ? sscanf(msg, "\"message\": \"point %d of %d (travel %lf mm) did not settle within "
                                    "test.settle.max_time: equilibrium residual %lf (settle.force %lf)",
                               &k, &n, &travel, &residual, &limit) : 0;
  if (got != 5) fprintf(stderr, "not settled: %s\n", sum ? sum : "(no summary)");
  CHECK(got == 5 && n == 41 && k >= 1);
  /* point k of 41 of the 50 mm sine over one period: u = 50 sin(2 pi (k - 1) / 40) */
  CHECK(got == 5 && fabs(travel - 50 * sin(2 * M_PI * (k - 1) / 40.0)) < 0.01);
  CHECK(got == 5 && limit == 1e-6 && residual > limit);
  CHECK_STR_CONTAINS(err, "ctbarig: not settled: point ");
  CHECK(err && !strstr(err, "of at most") && !strstr(err, "plots:"));
  /* a progress line (if the run was slow enough to get one): points done and the input */
  const char *line = err ? strstr(err, "ctbarig: point ") : NULL;
  int pk = 0, pn = 0;
  double pu = 0;
  if (line) CHECK(sscanf(line, "ctbarig: point %d/%d, travel %lf mm", &pk, &pn, &pu) == 3 && pn == 41 && pk <= k);
  free(sum);
  snprintf(path, sizeof path, "%s/ns/compare/junit.xml", tmpdir);
  sum = read_file(path);
  CHECK_STR_CONTAINS(sum, "failures=\"1\"");
  CHECK_STR_CONTAINS(sum, "<failure message=\"not_settled: point ");
  free(sum);
  free(out), free(err);
  /* the progress text by hand */
  char text[256];
  const ScenarioProgressInfo point = {"settling", 17, 41, "travel", 23.4, "mm", 3.2, 83, 0, 0};
  run_progress_text(&point, text, sizeof text);
  CHECK_STR_CONTAINS(text, "point 17/41, travel +23.4 mm, settling");
  CHECK(!strstr(text, "t ="));
  const ScenarioProgressInfo design = {"settling", 0, 41, "travel", 0, "mm", 0.2, 83, 0, 0};
  run_progress_text(&design, text, sizeof text);
  CHECK_STR_CONTAINS(text, "design position, travel +0 mm, settling");
  const ScenarioProgressInfo cycle = {"running", 0, 0, "travel", -12.5, "mm", 0.25, 1, 0, 0};
  run_progress_text(&cycle, text, sizeof text);
  CHECK_STR_CONTAINS(text, "travel -12.5 mm, running, t = 0.250 s of 1 s");
  const ScenarioProgressInfo load = {"settling", 0, 0, "load factor", 1, "", 2.3, 83, 3.1e-4, 1e-6};
  run_progress_text(&load, text, sizeof text);
  CHECK_STR_CONTAINS(text, "load factor +1, settling, t = 2.300 s of at most 83 s, residual 3.10e-04 (settle.force 1e-06)");
}

/* What the review found: each used to crash, run on, or point nowhere. */
static void test_review_fixes(void) {
  char args[1200], path[400], *out = NULL, *err = NULL;
  /* a rig name is a directory name */
  CHECK(ctbarig("check " RIG " --set rig=../../escaped", NULL, &err) == 2);
  CHECK_STR_CONTAINS(err, "the rig name names the output directory");
  free(err);
  /* absurd step counts are rejected, not cast */
  CHECK(ctbarig("check " RIG " --set test.max_time=1e30 --set test.step=1e-10", NULL, &err) == 2);
  CHECK_STR_CONTAINS(err, "more than 1e+09");
  free(err);
  /* export-ccx options belong to export-ccx */
  CHECK(ctbarig("run " RIG " --modes 3", NULL, &err) == 1);
  CHECK_STR_CONTAINS(err, "--modes is an option of export-ccx");
  free(err);
  /* --nlgeom is for the whole-axle deck only: refused for a torsion beam rig, nothing written */
  snprintf(path, sizeof path, "%s/nl", tmpdir);
  snprintf(args, sizeof args, "export-ccx " CTBARIG_SOURCE_DIR "/rigs/torsion_beam_torsion.yaml %s --nlgeom", path);
  CHECK(ctbarig(args, NULL, &err) == 2);
  CHECK_STR_CONTAINS(err, "--nlgeom applies to the whole-axle deck");
  CHECK(access(path, F_OK) != 0);
  free(err);
  /* a rig's own set: list: errors point at its entry, and it cannot override itself */
  snprintf(path, sizeof path, "%s/set.yaml", tmpdir);
  char *rig = read_file(RIG), text[8192];
  snprintf(text, sizeof text, "%sset:\n  - model.materials.steel.E=-5\n", rig);
  write_file(path, text);
  snprintf(args, sizeof args, "check %s", path);
  CHECK(ctbarig(args, NULL, &err) == 2);
  char want[500];
  snprintf(want, sizeof want, "%s:%d:5: E must be > 0", path, line_of(text, "  - model.materials.steel.E=-5") );
  CHECK_STR_CONTAINS(err, want);
  free(err);
  snprintf(text, sizeof text, "%sset:\n  - set=[]\n", rig);
  write_file(path, text);
  CHECK(ctbarig(args, NULL, &err) == 2);
  CHECK_STR_CONTAINS(err, "'set' cannot override itself");
  free(err);
  free(rig);
  /* 50 modes give 50 KPIs */
  snprintf(args, sizeof args,
           "run " RIG " --quiet --no-compare --out %s/modes --set 'test={type: modes, count: 50}' "
           "--set model.beams.beam.elements=16", tmpdir);
  CHECK(ctbarig(args, NULL, NULL) == 0);
  snprintf(path, sizeof path, "%s/modes/summary.json", tmpdir);
  out = read_file(path);
  CHECK_STR_CONTAINS(out, "\"frequency_50_Hz\"");
  CHECK_STR_CONTAINS(out, "\"settle\": null");
  free(out);
  /* export-ccx --run into a directory given relative to the working directory */
  snprintf(args, sizeof args,
           "export-ccx " CTBARIG_SOURCE_DIR "/rigs/torsion_beam_bending.yaml rel --mesh-size 40 --run");
  char cmd[1600];
  snprintf(cmd, sizeof cmd, "cd %s && %s %s > out.txt 2> err.txt", tmpdir, CTBARIG_BINARY, args);
  CHECK(system(cmd) == 0);
  snprintf(path, sizeof path, "%s/out.txt", tmpdir);
  out = read_file(path);
  CHECK_STR_CONTAINS(out, "tip_displacement_mm: ctbarig 0.5836");
  free(out);
}

/* The lines of text (a last line without its newline counts). */
static int lines(const char *text) {
  int n = 0;
  for (const char *p = text; p && *p; p++) n += *p == '\n' || !p[1];
  return n;
}

/* export-ccx that cannot write: one line "ctbarig: PATH: what: strerror" and exit 3, for the
 * output directory (its parent missing, or a plain file), and for --run's reference files
 * DIR/RIG_ccx.csv and .json (CalculiX run through a script that then puts a directory, or
 * /dev/full, where the file goes). */
static void test_export_write_errors(void) {
  char args[1400], dir[400], want[600], *err = NULL;
  static const char *const rig = CTBARIG_SOURCE_DIR "/rigs/compact_parallel_wheel_travel.yaml";
  snprintf(dir, sizeof dir, "%s/no/deck", tmpdir);
  snprintf(args, sizeof args, "export-ccx %s %s --mesh-size 40", rig, dir);
  CHECK(ctbarig(args, NULL, &err) == 3);
  snprintf(want, sizeof want, "ctbarig: %s: cannot create: No such file or directory\n", dir);
  CHECK(err && strcmp(err, want) == 0);
  free(err);
  snprintf(dir, sizeof dir, "%s/plain", tmpdir);
  write_file(dir, "a file, not a directory\n");
  snprintf(args, sizeof args, "export-ccx %s %s --mesh-size 40", rig, dir);
  CHECK(ctbarig(args, NULL, &err) == 3);
  snprintf(want, sizeof want, "%s/compact_parallel_wheel_travel.inp: cannot write: Not a directory", dir);
  CHECK_STR_CONTAINS(err, want);
  CHECK(lines(err) == 1);
  free(err);
  static const struct {
    const char *then, *file, *why;
  } cases[] = {{"mkdir compact_parallel_wheel_travel_ccx.csv", "_ccx.csv", "cannot write: Is a directory"},
               {"ln -s /dev/full compact_parallel_wheel_travel_ccx.csv", "_ccx.csv", "write failed: No space left on device"},
               {"ln -s /dev/full compact_parallel_wheel_travel_ccx.json", "_ccx.json", "write failed: No space left on device"}};
  for (int c = 0; c < 3; c++) {
    char script[400], text[600];
    snprintf(script, sizeof script, "%s/ccx%d.sh", tmpdir, c);
    snprintf(text, sizeof text, "#!/bin/sh\nccx \"$@\" && %s\n", cases[c].then);
    write_file(script, text);
    CHECK(chmod(script, 0755) == 0);
    snprintf(dir, sizeof dir, "%s/ref%d", tmpdir, c);
    snprintf(args, sizeof args, "export-ccx %s %s --mesh-size 40 --set test.points=3 --run", rig, dir);
    setenv("CTBARIG_CCX", script, 1);
    CHECK(ctbarig(args, NULL, &err) == 3);
    unsetenv("CTBARIG_CCX");
    snprintf(want, sizeof want, "ctbarig: %s/compact_parallel_wheel_travel%s: %s\n", dir, cases[c].file, cases[c].why);
    CHECK(err && strcmp(err, want) == 0);
    if (err && strcmp(err, want) != 0) fprintf(stderr, "got: %swant: %s", err, want);
    free(err);
  }
}

static void test_help(void) {
  char *out = NULL;
  CHECK(ctbarig("--help", &out, NULL) == 0);
  CHECK_STR_CONTAINS(out, "run RIG.yaml");
  CHECK_STR_CONTAINS(out, "check RIG.yaml");
  free(out);
  CHECK(ctbarig("run --help", &out, NULL) == 0);
  CHECK_STR_CONTAINS(out, "--set PATH=VALUE");
  CHECK_STR_CONTAINS(out, "--out DIR");
  free(out);
  CHECK(ctbarig("frobnicate x.yaml", NULL, NULL) == 1);
  CHECK(ctbarig("run", NULL, NULL) == 1);
  CHECK(ctbarig("run " RIG " --bogus", NULL, NULL) == 1);
  /* every command documents its own options, and only its own */
  static const struct {
    const char *command, *has, *hasnt;
  } helps[] = {
      {"export-ccx", "--mesh-size MM", "--frames"}, {"section", "usage: ctbarig section RIG.yaml", "--frames"},
      {"check", "usage: ctbarig check RIG.yaml", "--mesh-size"}, {"run", "--frames", "--mesh-size"},
      {"compare", "--tol NAME=3%", "--frames"}, {"study", "--jobs N", "--mesh-size MM     element"},
  };
  for (size_t i = 0; i < sizeof helps / sizeof helps[0]; i++) {
    char args[64];
    snprintf(args, sizeof args, "%s --help", helps[i].command);
    CHECK(ctbarig(args, &out, NULL) == 0);
    CHECK_STR_CONTAINS(out, helps[i].has);
    if (out && strstr(out, helps[i].hasnt)) fprintf(stderr, "%s --help names %s\n", helps[i].command, helps[i].hasnt);
    CHECK(out && !strstr(out, helps[i].hasnt));
    free(out);
  }
  /* did you mean, for options and commands; an option of another command says whose it is */
  char *err = NULL;
  CHECK(ctbarig("run " RIG " --ot x", NULL, &err) == 1);
  CHECK_STR_CONTAINS(err, "ctbarig run: unknown option '--ot' (did you mean '--out'?)");
  free(err);
  CHECK(ctbarig("export-ccx " RIG " d --mesh-sise 5", NULL, &err) == 1);
  CHECK_STR_CONTAINS(err, "(did you mean '--mesh-size'?)");
  free(err);
  CHECK(ctbarig("check " RIG " --frames", NULL, &err) == 1);
  CHECK_STR_CONTAINS(err, "--frames is an option of run");
  free(err);
  CHECK(ctbarig("rnu " RIG, NULL, &err) == 1);
  CHECK_STR_CONTAINS(err, "unknown command 'rnu' (did you mean 'run'?)");
  free(err);
  CHECK(ctbarig("run " RIG " --out", NULL, &err) == 1);
  CHECK_STR_CONTAINS(err, "--out needs a value");
  free(err);
  CHECK(ctbarig("study rigs/studies/ctba_target.yaml --jbos 2", NULL, &err) == 1);
  CHECK_STR_CONTAINS(err, "ctbarig study: unknown option '--jbos' (did you mean '--jobs'?)");
  free(err);
  CHECK(ctbarig("study merge d1 d2 --ot x", NULL, &err) == 1);
  CHECK_STR_CONTAINS(err, "(did you mean '--out'?)");
  free(err);
  CHECK(ctbarig("study rigs/studies/ctba_target.yaml --timeout", NULL, &err) == 1);
  CHECK_STR_CONTAINS(err, "--timeout needs a value");
  free(err);
  /* --version: ours, and the libraries' as pkg-config gives them */
  CHECK(ctbarig("--version", &out, NULL) == 0);
  CHECK_STR_CONTAINS(out, "ctbarig 0.");
  CHECK_STR_CONTAINS(out, "(git ");
  static const char *const libs[][2] = {{"bullet-float64", "Bullet "}, {"plplot", "PLplot "}, {"assimp", "assimp "},
                                        {"osmesa", "OSMesa "}};
  for (int i = 0; i < 4; i++) {
    char cmd[128], want[96] = "";
    snprintf(cmd, sizeof cmd, "pkg-config --modversion %s", libs[i][0]);
    FILE *p = popen(cmd, "r");
    char v[64] = "";
    if (p && fgets(v, sizeof v, p)) v[strcspn(v, "\n")] = '\0';
    if (p) pclose(p);
    snprintf(want, sizeof want, "%s%s", libs[i][1], v);
    CHECK(v[0] != '\0');
    CHECK_STR_CONTAINS(out, want);
  }
  free(out);
}

int main(void) {
  snprintf(tmpdir, sizeof tmpdir, "/tmp/ctbarig_test_cli_XXXXXX");
  if (!mkdtemp(tmpdir)) return 1;
  test_rejections();
  test_set_errors();
  test_run_outputs();
  test_not_settled();
  test_help();
  test_review_fixes();
  test_export_write_errors();
  char cmd[400];
  snprintf(cmd, sizeof cmd, "rm -rf %s", tmpdir);
  if (system(cmd) != 0) fprintf(stderr, "could not remove %s\n", tmpdir);
  return check_report("test_cli");
}
