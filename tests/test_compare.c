/* test_compare.c: `ctbarig compare` and the rig's compare block, through the binary.
 *  - a reference identical to the result passes; the same shifted by 5 % fails at 3 %;
 *  - a reference from another tool (other names via --map, units in parentheses) compares;
 *    files as other tools write them (';' and decimal commas, tabs, quoted headers, CRLF, kN,
 *    m, N-mm, rad) are converted: the same curves pass, 5 % off fails; the unit factors
 *    against hand values; a missing column names the closest;
 *  - bad tolerances and maps, a tolerance for a missing channel, a unit mismatch and x
 *    ranges that do not overlap are clear errors (exit 2), never a silent pass;
 *  - the reports (compare.json, junit.xml) and overlay plots are written; every plot is a PNG
 *    of the requested size (its IHDR) or an SVG with the size in its header;
 *  - a rig with a compare block says pass or fail in its status. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include <math.h>

#include "check.h"
#include "files.h"
#include "compare/table.h"
#include "util/units.h"

static char tmp[128];

/* ctbarig ARGS; exit status, stdout+stderr in *out. */
static int ctbarig(const char *args, char **out) {
  char cmd[4096], path[300];
  snprintf(path, sizeof path, "%s/out.txt", tmp);
  snprintf(cmd, sizeof cmd, "%s %s > %s 2>&1", CTBARIG_BINARY, args, path);
  const int status = system(cmd);
  if (out) *out = read_file(path);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

static int png_size(const char *path, unsigned *w, unsigned *h) {
  FILE *f = fopen(path, "rb");
  unsigned char b[24];
  const int ok = f && fread(b, 1, 24, f) == 24 && memcmp(b, "\x89PNG\r\n\x1a\n", 8) == 0 && memcmp(b + 12, "IHDR", 4) == 0;
  if (f) fclose(f);
  if (!ok) return -1;
  *w = (unsigned)b[16] << 24 | (unsigned)b[17] << 16 | (unsigned)b[18] << 8 | b[19];
  *h = (unsigned)b[20] << 24 | (unsigned)b[21] << 16 | (unsigned)b[22] << 8 | b[23];
  return 0;
}

/* A result: y = 2 x + 1 and z = x^2 over x = 0..10. */
static void write_result(const char *path, double scale_y, double x0) {
  FILE *f = fopen(path, "w");
  fprintf(f, "x [mm],y [N],z [deg]\n");
  for (int i = 0; i <= 20; i++) {
    const double x = x0 + 0.5 * i;
    fprintf(f, "%.10g,%.10g,%.10g\n", x, scale_y * (2 * x + 1), x * x);
  }
  fclose(f);
}

static void test_identical_and_shifted(void) {
  char res[300], ref[300], shifted[300], args[1200], *out = NULL;
  snprintf(res, sizeof res, "%s/res.csv", tmp);
  snprintf(ref, sizeof ref, "%s/ref.csv", tmp);
  snprintf(shifted, sizeof shifted, "%s/shifted.csv", tmp);
  write_result(res, 1.0, 0.0);
  write_result(ref, 1.0, 0.0);
  write_result(shifted, 1.05, 0.0);
  snprintf(args, sizeof args, "compare %s %s --x x --tol y=3%% --tol z=0.01 --out %s/same", res, ref, tmp);
  CHECK(ctbarig(args, &out) == 0);
  CHECK(out && strstr(out, "pass: 0 of 2 checks"));
  free(out);
  snprintf(args, sizeof args, "compare %s %s --x x --tol y=3%% --out %s/shift", res, shifted, tmp);
  CHECK(ctbarig(args, &out) == 4); /* outside the tolerance: its own exit code */
  CHECK(out && strstr(out, "y ") && strstr(out, "FAIL"));
  free(out);
  char path[400];
  snprintf(path, sizeof path, "%s/shift/junit.xml", tmp);
  char *junit = read_file(path);
  CHECK(junit && strstr(junit, "failures=\"1\"") && strstr(junit, "<failure message=\"y: max error 1.05 N"));
  free(junit);
  snprintf(path, sizeof path, "%s/shift/compare.json", tmp);
  char *json = read_file(path);
  CHECK(json && strstr(json, "\"status\": \"fail\""));
  free(json);
  snprintf(path, sizeof path, "%s/shift/overlay_y.png", tmp);
  unsigned w = 0, h = 0;
  CHECK(png_size(path, &w, &h) == 0 && w == 1280 && h == 720);
}

/* Another tool's names and units in parentheses, mapped onto ours. */
static void test_other_tool(void) {
  char res[300], ref[300], args[1200], *out = NULL;
  snprintf(res, sizeof res, "%s/res.csv", tmp);
  snprintf(ref, sizeof ref, "%s/adams.csv", tmp);
  write_file(ref, "# exported by another tool\nTRAVEL (mm),FORCE (N)\n0,1\n5,11\n10,21\n");
  snprintf(args, sizeof args, "compare %s %s --x x --map TRAVEL=x --map FORCE=y --tol y=0.001 --out %s/other", res, ref,
           tmp);
  CHECK(ctbarig(args, &out) == 0);
  free(out);
}

/* The unit conversions against factors by hand. */
static void test_units(void) {
  static const struct {
    const char *from, *to;
    double scale; /* 0: must not convert */
  } cases[] = {
      {"kN", "N", 1e3},           {"N-mm", "N m", 1e-3},      {"N\xc2\xb7mm", "N m", 1e-3}, {"N*mm", "Nm", 1e-3},
      {"Nmm", "N.m", 1e-3},       {"N mm", "kN m", 1e-6},     {"m", "mm", 1e3},             {"rad", "deg", 180 / M_PI},
      {"\xc2\xb0", "rad", M_PI / 180}, {"N/mm", "N/m", 1e3}, {"kN/m", "N/mm", 1.0},       {"N m/deg", "N mm/rad", 1e3 * 180 / M_PI},
      {"mm^2", "m2", 1e-6},       {"kg/mm^3", "kg/m\xc2\xb3", 1e9}, {"MPa", "N/mm^2", 1.0}, {"mm/kN", "m/N", 1e-6},
      {"deg/kN", "deg/N", 1e-3},  {"-", "", 1.0},             {"N", "mm", 0},               {"deg", "-", 0},
      {"N m", "N", 0},            {"furlong", "m", 0},        {"N/", "N", 0},
      {"kN6666666666666666", "N", 0}, {"m^99", "m", 0},   {"s^-2", "s-2", 1.0}, /* fuzz: a power that overflowed */
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    double k = -1;
    const int rc = unit_conversion(cases[i].from, cases[i].to, &k);
    const int ok = cases[i].scale == 0 ? rc != 0 : rc == 0 && fabs(k / cases[i].scale - 1) < 1e-12;
    if (!ok) fprintf(stderr, "unit %s -> %s: rc %d, %.17g (want %.17g)\n", cases[i].from, cases[i].to, rc, k, cases[i].scale);
    CHECK(ok);
  }
}

/* Files as other tools write them: ';' with decimal commas and quoted headers in other units
 * (m, kN, N-mm), tab-delimited in rad, CRLF; the same curves pass, the same 5 % off fail (so
 * the values were converted, not the names only). */
static void test_foreign_files(void) {
  char res[300], args[1400], path[400], *out = NULL;
  snprintf(res, sizeof res, "%s/res3.csv", tmp);
  write_file(res, "travel [mm],force [N],torque [N m],toe [deg]\n-20,-400,-30,-0.5\n0,0,0,0\n20,410,31,0.52\n40,800,60,1.1\n");
  for (int off = 0; off <= 1; off++) {
    const double f = off ? 1.05 : 1.0;
    char text[1200];
    snprintf(path, sizeof path, "%s/semicolon%d.csv", tmp, off);
    snprintf(text, sizeof text,
             "# exported by a K&C machine\r\n\"Travel [m]\";\"Pad \"\"force\"\" (kN)\";\"Torque [N-mm]\"\r\n"
             "-0,02;%.6g;%.6g\r\n0;0;0\r\n0,02;%s;%.6g\r\n0,04;%.6g;%.6g\r\n",
             -0.4 * f, -30000 * f, off ? "0,4305" : "0,41", 31000 * f, 0.8 * f, 60000 * f);
    for (char *p = text; *p; p++) /* decimal commas in the numbers */
      if (*p == '.' && p[-1] >= '0' && p[-1] <= '9') *p = ',';
    write_file(path, text);
    snprintf(args, sizeof args,
             "compare %s %s --x travel --map Travel=travel --map 'Pad \"force\"'=force --map Torque=torque "
             "--tol force=1%% --tol torque=1%% --out %s/semi%d", res, path, tmp, off);
    const int rc = ctbarig(args, &out);
    if (rc != (off ? 4 : 0)) fprintf(stderr, "semicolon file %d: exit %d: %s\n", off, rc, out ? out : "");
    CHECK(rc == (off ? 4 : 0));
    CHECK(out && strstr(out, "the reference in kN, converted") && strstr(out, "the reference in N-mm, converted"));
    free(out);
  }
  snprintf(path, sizeof path, "%s/semi0/compare.json", tmp);
  char *json = read_file(path);
  CHECK(json && strstr(json, "\"reference_unit\": \"kN\"") && strstr(json, "\"status\": \"pass\""));
  free(json);
  /* tabs, the toe in rad: 0.52 deg = 0.00907571 rad; a reference in deg mislabelled rad fails */
  snprintf(path, sizeof path, "%s/tabs.txt", tmp);
  write_file(path, "travel (mm)\ttoe (rad)\n-20\t-0.00872665\n0\t0\n20\t0.00907571\n40\t0.01919862\n");
  snprintf(args, sizeof args, "compare %s %s --x travel --tol toe=0.001 --out %s/tabs", res, path, tmp);
  CHECK(ctbarig(args, &out) == 0);
  free(out);
  write_file(path, "travel (mm)\ttoe (rad)\n-20\t-0.5\n0\t0\n20\t0.52\n40\t1.1\n");
  CHECK(ctbarig(args, &out) == 4);
  free(out);
  /* a missing column names the closest one */
  snprintf(args, sizeof args, "compare %s %s --x travel --tol tow=0.001 --out %s/tabs", res, path, tmp);
  CHECK(ctbarig(args, &out) == 2);
  CHECK(out && strstr(out, "no channel 'tow' in the result (did you mean 'toe'?)"));
  free(out);
  snprintf(path, sizeof path, "%s/semicolon0.csv", tmp);
  snprintf(args, sizeof args, "compare %s %s --x travel --tol force=1%%", res, path);
  CHECK(ctbarig(args, &out) == 2);
  CHECK(out && strstr(out, "the x channel 'travel' is not in the reference (did you mean 'Travel'?"));
  CHECK(out && !strstr(out, "compare: compare:"));
  free(out);
  /* usage errors are 1: no --x, a misspelt option (with the closest) */
  snprintf(args, sizeof args, "compare %s %s --tol force=1%%", res, path);
  CHECK(ctbarig(args, &out) == 1);
  CHECK(out && strstr(out, "ctbarig compare: needs the x channel") && !strstr(out, "compare: compare:"));
  free(out);
  snprintf(args, sizeof args, "compare %s %s --x travel --tl force=1%%", res, path);
  CHECK(ctbarig(args, &out) == 1);
  CHECK(out && strstr(out, "unknown option '--tl' (did you mean '--tol'?)"));
  free(out);
}

/* The shipped reference of the K&C rig as another tool would write it (m, rad, N-mm, kN; ';',
 * decimal commas, quoted headers, CRLF) against itself as ctbarig writes it: every column
 * within 1e-9 of its unit; the same file with the roll torque's unit left at "N m" (its values
 * in N mm) fails on that column alone. */
static void test_shipped_reference(void) {
  const char *orig = CTBARIG_SOURCE_DIR "/tests/reference/ctba_opposite_wheel_travel.csv";
  CmpTable t;
  char err[512], path[300], args[1200], *out = NULL;
  CHECK(cmp_table_read(orig, &t, err, sizeof err) == 0);
  if (t.ncol == 0) return;
  for (int mislabel = 0; mislabel <= 1; mislabel++) {
    snprintf(path, sizeof path, "%s/foreign%d.csv", tmp, mislabel);
    FILE *f = fopen(path, "w");
    double scale[64];
    for (int c = 0; c < t.ncol && c < 64; c++) {
      const char *u = t.col[c].unit, *to = u;
      scale[c] = 1.0;
      if (!strcmp(u, "mm")) to = "m", scale[c] = 1e-3;
      else if (!strcmp(u, "deg")) to = "rad", scale[c] = M_PI / 180;
      else if (!strcmp(u, "N m")) to = mislabel ? "N m" : "N-mm", scale[c] = 1e3;
      else if (!strcmp(u, "N")) to = "kN", scale[c] = 1e-3;
      fprintf(f, "%s\"%s [%s]\"", c ? ";" : "", t.col[c].name, to);
    }
    fputs("\r\n", f);
    for (size_t i = 0; i < t.nrow; i++) {
      for (int c = 0; c < t.ncol && c < 64; c++) {
        char num[64];
        snprintf(num, sizeof num, "%.17g", t.col[c].v[i] * scale[c]);
        char *dot = strchr(num, '.');
        if (dot) *dot = ',';
        fprintf(f, "%s%s", c ? ";" : "", num);
      }
      fputs("\r\n", f);
    }
    fclose(f);
    snprintf(args, sizeof args, "compare %s %s --x travel_input --tol '*=1e-9' --out %s/shipped%d", orig, path, tmp,
             mislabel);
    const int rc = ctbarig(args, &out);
    char want[64];
    snprintf(want, sizeof want, "%s: %d of %d checks outside", mislabel ? "FAIL" : "pass", mislabel, t.ncol - 1);
    if (rc != (mislabel ? 4 : 0) || !out || !strstr(out, want)) fprintf(stderr, "shipped reference %d: %d %s\n", mislabel, rc, out ? out : "");
    CHECK(rc == (mislabel ? 4 : 0));
    CHECK(out && strstr(out, want));
    CHECK(!mislabel || (out && strstr(out, "roll_torque") && strstr(strstr(out, "roll_torque"), "FAIL")));
    free(out);
  }
  cmp_table_free(&t);
}

static void expect_error(const char *args, const char *msg) {
  char *out = NULL;
  const int rc = ctbarig(args, &out);
  const int ok = rc == 2 || rc == 1;
  if (!ok || !out || !strstr(out, msg)) fprintf(stderr, "'%s': want exit 1/2 and '%s', got %d: %s\n", args, msg, rc, out ? out : "");
  CHECK(ok && out && strstr(out, msg));
  free(out);
}

static void test_errors(void) {
  char res[300], far[300], unit[300], a[1200];
  snprintf(res, sizeof res, "%s/res.csv", tmp);
  snprintf(far, sizeof far, "%s/far.csv", tmp);
  snprintf(unit, sizeof unit, "%s/unit.csv", tmp);
  write_result(far, 1.0, 100.0);
  write_file(unit, "x [mm],y [kN]\n0,0.001\n10,0.021\n");
  snprintf(a, sizeof a, "compare %s %s --x x --tol y=3%%", res, far);
  expect_error(a, "the x ranges do not overlap");
  snprintf(a, sizeof a, "compare %s %s --x x --tol y=abc", res, res);
  expect_error(a, "the tolerance must be a finite number > 0");
  snprintf(a, sizeof a, "compare %s %s --x x --tol nosuch=3%%", res, res);
  expect_error(a, "no channel 'nosuch'");
  snprintf(a, sizeof a, "compare %s %s --x x --map FORCE", res, res);
  expect_error(a, "want REFERENCE_NAME=OUR_NAME");
  write_file(unit, "x [mm],y [mm]\n0,0.001\n10,0.021\n");
  snprintf(a, sizeof a, "compare %s %s --x x --tol y=1%%", res, unit);
  expect_error(a, "'y' is in N in the result but in mm in the reference, which do not convert");
  snprintf(a, sizeof a, "compare %s %s --x x", res, res);
  CHECK(ctbarig(a, NULL) == 2); /* nothing to compare is bad input */
  snprintf(a, sizeof a, "compare %s %s --x x", res, res);
  expect_error(a, "nothing to compare");
  snprintf(a, sizeof a, "compare %s %s --x nox --tol y=1%%", res, res);
  expect_error(a, "the x channel 'nox' is not in the result");
  char bad[300];
  snprintf(bad, sizeof bad, "%s/bad.csv", tmp);
  write_file(bad, "x,y\n0,1\n1,oops\n");
  snprintf(a, sizeof a, "compare %s %s --x x --tol y=1%%", res, bad);
  expect_error(a, "bad.csv:3:3: expected a finite decimal number");
}

/* The shipped Table 1 rig with a compare block against its closed form along the load ramp
 * (the ramp's dynamics lag it by 0.65 % of the peak at s = 0.1): pass within 1 %, and fail
 * when the reference is 5 % off; its plots are PNG and SVG of the rig's size. */
static void test_rig_block(void) {
  char rig[300], ref[300], a[1500], *out = NULL;
  snprintf(rig, sizeof rig, "%s/rig.yaml", tmp);
  snprintf(ref, sizeof ref, "%s/tip.csv", tmp);
  for (int pass = 1; pass >= 0; pass--) {
    /* the closed form along the ramp: s (P L^3 / (3 E I) + P L / (kappa G A)) */
    const double EI = 210e9 * 0.006 * 0.11 * 0.11 * 0.11 / 12.0, kGA = 5.0 / 6.0 * 210e9 / 2.6 * 0.006 * 0.11;
    const double tip = 1e3 * (1200.0 / (3.0 * EI) + 1200.0 / kGA) * (pass ? 1.0 : 1.05);
    FILE *f = fopen(ref, "w");
    fprintf(f, "load_factor [-],tip_displacement [mm]\n");
    for (int i = 0; i <= 10; i++) fprintf(f, "%g,%.6f\n", 0.1 * i, 0.1 * i * tip);
    fclose(f);
    char *base = read_file(CTBARIG_SOURCE_DIR "/rigs/cantilever_table1.yaml");
    char *own = strstr(base, "\ncompare:"); /* the shipped rig's own block: replaced here */
    if (own) *own = '\0';
    const size_t n = strlen(base) + 600;
    char *text = malloc(n);
    snprintf(text, n, "%s\noutputs: {width: 800, height: 600}\ncompare:\n  reference: tip.csv\n  x: load_factor\n"
             "  tolerances: {tip_displacement: 1%%}\n", base);
    write_file(rig, text);
    free(base), free(text);
    snprintf(a, sizeof a, "run %s --out %s/run%d --set model.beams.beam.elements=16", rig, tmp, pass);
    const int rc = ctbarig(a, &out);
    if (pass && !(rc == 0 && out && strstr(out, ": pass "))) fprintf(stderr, "rig with compare: %d %s\n", rc, out ? out : "");
    if (pass) CHECK(rc == 0 && out && strstr(out, ": pass "));
    else CHECK(rc == 4 && out && strstr(out, ": fail "));
    free(out);
  }
  char path[400];
  unsigned w = 0, h = 0;
  snprintf(path, sizeof path, "%s/run1/plots/displacement.png", tmp);
  CHECK(png_size(path, &w, &h) == 0 && w == 800 && h == 600);
  snprintf(path, sizeof path, "%s/run1/plots/displacement.svg", tmp);
  char *svg = read_file(path);
  CHECK(svg && strstr(svg, "<svg") && strstr(svg, "viewBox=\"0 0 800 600\""));
  free(svg);
  snprintf(path, sizeof path, "%s/run1/compare/compare.json", tmp);
  char *cj = read_file(path), want[400];
  snprintf(want, sizeof want, "\"result\": \"%s/run1/channels.csv\"", tmp); /* where it is, not DIR.partial */
  CHECK(cj && strstr(cj, want) && !strstr(cj, ".partial"));
  free(cj);
  snprintf(path, sizeof path, "%s/run0/summary.json", tmp);
  char *sum = read_file(path);
  CHECK(sum && strstr(sum, "\"status\": \"fail\"") && strstr(sum, "\"compare\""));
  free(sum);
}

int main(void) {
  snprintf(tmp, sizeof tmp, "/tmp/ctbarig_test_compare_%d", (int)getpid());
  char cmd[300];
  snprintf(cmd, sizeof cmd, "mkdir -p %s", tmp);
  CHECK(system(cmd) == 0);
  test_identical_and_shifted();
  test_other_tool();
  test_errors();
  test_units();
  test_foreign_files();
  test_shipped_reference();
  test_rig_block();
  snprintf(cmd, sizeof cmd, "rm -rf %s", tmp);
  CHECK(system(cmd) == 0);
  return check_report("test_compare");
}
