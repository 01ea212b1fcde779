/* test_propfile.c: the Adams/Car property-file reader (src/propfile/) against hand-made files:
 *  - a bushing in mm, N, deg and the same bushing in m, kN, rad give the same laws, equal to
 *    the hand conversion to SI;
 *  - a spring in inches and pounds-force: its free length and curve by hand;
 *  - a damper and a bump stop;
 *  - every class of rejection, each one line "FILE:LINE:COL: what is wrong". */
#include <math.h>
#include <stdlib.h>
#include <unistd.h>

#include "check.h"
#include "files.h"
#include "propfile/adams.h"
#include "propfile/teimorbit.h"

#define PROPS CTBARIG_SOURCE_DIR "/assets/properties/"

static char tmp[256];

static const char *write_tmp(const char *name, const char *text) {
  static char path[512];
  snprintf(path, sizeof path, "%s/%s", tmp, name);
  write_file(path, text);
  return path;
}

static void test_bushing(void) {
  AdamsBushing a, b;
  char err[512] = "";
  CHECK(adams_read_bushing(PROPS "reference_pivot.bus", &a, err, sizeof err) == 0);
  if (err[0]) fprintf(stderr, "%s\n", err);
  CHECK(adams_read_bushing(PROPS "reference_pivot_si.bus", &b, err, sizeof err) == 0);
  if (err[0]) fprintf(stderr, "%s\n", err);
  /* by hand: 600 N/mm = 6e5 N/m at x, 2500 N/mm at y, z; 10 N m/deg = 572.958 N m/rad at rx */
  const double slope[6] = {6e5, 2.5e6, 2.5e6, 10.0 * 180 / M_PI, 200.0 * 180 / M_PI, 200.0 * 180 / M_PI};
  const double damping[6] = {1e3, 1e3, 1e3, 20e-3 * 180 / M_PI, 200e-3 * 180 / M_PI, 200e-3 * 180 / M_PI};
  for (int k = 0; k < 6; k++) {
    double s;
    CHECK(a.stiffness[k].tabular && a.stiffness[k].table.n == 3);
    const double x = k < 3 ? 0.004 : 0.05; /* m, rad */
    CHECK_REL(law_eval(&a.stiffness[k], x, &s, NULL), slope[k] * x, 1e-12);
    CHECK_REL(s, slope[k], 1e-12);
    CHECK_REL(law_eval(&b.stiffness[k], x, NULL, NULL), slope[k] * x, 1e-12);
    CHECK_REL(a.damping[k], damping[k], 1e-12);
    CHECK_REL(b.damping[k], damping[k], 1e-12);
  }
}

static void test_spring_damper_stop(void) {
  char err[512] = "";
  AdamsSpring s;
  const char *spr = write_tmp("imperial.spr",
                              "[MDI_HEADER]\n FILE_TYPE = 'spr'\n FILE_VERSION = 4.0\n FILE_FORMAT = 'ASCII'\n"
                              "[UNITS]\n LENGTH = 'inch'\n FORCE = 'pound_force'\n ANGLE = 'deg'\n MASS = 'pound_mass'\n"
                              " TIME = 'second'\n[SPRING_DATA]\n FREE_LENGTH = 12.0 $ inches\n"
                              "[CURVE]\n{ disp force }\n -2.0 -300.0\n 0.0 0.0\n 2.0 300.0 ! lbf\n 4.0 700.0\n");
  CHECK(adams_read_spring(spr, &s, err, sizeof err) == 0);
  if (err[0]) fprintf(stderr, "%s\n", err);
  CHECK_REL(s.free_length, 12.0 * 0.0254, 1e-12);
  CHECK(s.force.table.n == 4);
  CHECK_REL(law_eval(&s.force, 3.0 * 0.0254, NULL, NULL), 500.0 * 4.4482216152605, 1e-12);
  AdamsDamper d;
  const char *dpr = write_tmp("d.dpr",
                              "[MDI_HEADER]\n FILE_TYPE = 'dpr'\n[UNITS]\n LENGTH = 'mm'\n FORCE = 'newton'\n"
                              " ANGLE = 'deg'\n TIME = 'sec'\n[CURVE]\n{ vel force }\n -1000 -800\n 0 0\n 1000 1600\n");
  CHECK(adams_read_damper(dpr, &d, err, sizeof err) == 0);
  CHECK_REL(law_eval(&d.force, 0.5, NULL, NULL), 800.0, 1e-12); /* 500 mm/s extension */
  AdamsBumpStop b;
  const char *bum = write_tmp("b.bum",
                              "[MDI_HEADER]\n FILE_TYPE = 'bum'\n[UNITS]\n LENGTH = 'mm'\n FORCE = 'newton'\n"
                              " ANGLE = 'deg'\n TIME = 'sec'\n[CURVE]\n 0 0\n 10 300\n 20 1000\n");
  CHECK(adams_read_bumpstop(bum, &b, err, sizeof err) == 0);
  CHECK_REL(law_eval(&b.force, 0.015, NULL, NULL), 650.0, 1e-12);
}

/* A spring file with `body` after a good header; reading it must fail with `want`. */
static void expect_spring_error(const char *body, const char *want) {
  char text[4096], err[512] = "";
  snprintf(text, sizeof text, "[MDI_HEADER]\n FILE_TYPE = 'spr'\n[UNITS]\n LENGTH = 'mm'\n FORCE = 'newton'\n"
                              " ANGLE = 'deg'\n TIME = 'sec'\n%s", body);
  const char *path = write_tmp("bad.spr", text);
  AdamsSpring s;
  CHECK(adams_read_spring(path, &s, err, sizeof err) == -1);
  char full[700];
  snprintf(full, sizeof full, "%s/bad.spr:%s", tmp, want);
  if (strcmp(err, full) != 0) fprintf(stderr, "  got  %s\n  want %s\n", err, full);
  CHECK(strcmp(err, full) == 0);
  CHECK(strchr(err, '\n') == NULL);
}

static void test_rejection_classes(void) {
  static const struct { const char *body, *want; } cases[] = {
      {"[SPRING_DATA]\n FREE_LENGTH = 250\n", "1:1: no [CURVE] block"},
      {"[CURVE]\n 0 0\n 10 250\n", "1:1: no [SPRING_DATA] block (its FREE_LENGTH)"},
      {"[SPRING_DATA]\n FREE_LENGTH = 0x10\n[CURVE]\n 0 0\n 10 250\n",
       "9:17: FREE_LENGTH: unexpected text after the value"},
      {"[SPRING_DATA]\n FREE_LENGTH = 'long'\n[CURVE]\n 0 0\n 10 250\n", "9:16: FREE_LENGTH must be a finite number"},
      {"[SPRING_DATA]\n FREE_LENGTH = -5\n[CURVE]\n 0 0\n 10 250\n", "9:16: FREE_LENGTH must be > 0"},
      {"[SPRING_DATA]\n FREE_LENGTH = 250\n COILS = 5\n[CURVE]\n 0 0\n 10 250\n", "10:2: COILS is not a key of [SPRING_DATA]"},
      {"[SPRING_DATA]\n FREE_LENGTH = 250\n[CURVE]\n 0 0\n", "11:2: [CURVE] needs a table of at least 2 rows"},
      {"[SPRING_DATA]\n FREE_LENGTH = 250\n[CURVE]\n 0 0\n 10 250 3\n", "12:2: this row has 3 numbers, the table 2 columns"},
      {"[SPRING_DATA]\n FREE_LENGTH = 250\n[CURVE]\n 0 0\n 0 250\n", "12:1: the first column must increase from row to row"},
      {"[SPRING_DATA]\n FREE_LENGTH = 250\n[CURVE]\n 0 0\n 10 abc\n", "12:5: expected a decimal number"},
      {"[SPRING_DATA]\n FREE_LENGTH = 250\n[CURVE]\n 0 0\n 10 1e999\n", "12:1: a value that is not finite"},
      {"[SPRING_DATA]\n FREE_LENGTH = 250\n[CURVE]\n{disp force\n 0 0\n", "11:12: the table header has no closing '}'"},
      {"[SPRING_DATA]\n FREE_LENGTH = 250\n[DAMPING]\n", "10:1: [DAMPING] is not a block of a .spr file (known: "
                                                          "[MDI_HEADER], [UNITS], [SPRING_DATA], [CURVE])"},
      {"[SPRING_DATA]\n FREE_LENGTH = 250\n[SPRING_DATA]\n", "10:1: [SPRING_DATA] is given twice (first at line 8)"},
      {"[SPRING_DATA]\n FREE_LENGTH = 250\n FREE_LENGTH = 260\n", "10:2: FREE_LENGTH is given twice in [SPRING_DATA]"},
      {"[SPRING_DATA]\n NAME = 'unterminated\n", "9:9: the text has no closing quote"},
      {"[SPRING_DATA\n", "8:1: a block is [NAME]: letters, digits and '_'"},
      {"[SPRING_DATA]\n = 5\n", "9:2: unexpected character"},
      {"[SPRING_DATA]\n FREE LENGTH = 5\n", "9:2: expected KEY = VALUE, a [BLOCK], a (SUB_BLOCK), a {header} or a row of "
                                           "numbers"},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) expect_spring_error(cases[i].body, cases[i].want);
}

/* Header and units problems, and files that are not property files at all. */
static void test_file_errors(void) {
  char err[512];
  AdamsSpring s;
  AdamsBushing b;
  CHECK(adams_read_spring("/dev/zero", &s, err, sizeof err) == -1);
  CHECK(strcmp(err, "/dev/zero: cannot read: not a regular file (a character device)") == 0);
  CHECK(adams_read_spring(PROPS "reference_pivot.bus", &s, err, sizeof err) == -1);
  CHECK(strstr(err, "reference_pivot.bus:3:19: FILE_TYPE is 'bus': a .spr property file is wanted here") != NULL);
  const char *p = write_tmp("nohdr.bus", "[UNITS]\n LENGTH = 'mm'\n");
  CHECK(adams_read_bushing(p, &b, err, sizeof err) == -1 && strstr(err, "nohdr.bus:1:1: no [MDI_HEADER] block"));
  p = write_tmp("unit.spr", "[MDI_HEADER]\n FILE_TYPE = 'spr'\n[UNITS]\n LENGTH = 'furlong'\n");
  CHECK(adams_read_spring(p, &s, err, sizeof err) == -1 && strstr(err, "unit.spr:4:11: 'furlong' is not a LENGTH unit"));
  p = write_tmp("unit2.spr", "[MDI_HEADER]\n FILE_TYPE = 'spr'\n[UNITS]\n LENGTH = 'mm'\n FORCE = 'N'\n TIME = 's'\n");
  CHECK(adams_read_spring(p, &s, err, sizeof err) == -1 && strstr(err, "unit2.spr:3:1: [UNITS] has no ANGLE"));
  p = write_tmp("text.spr", "root:x:0:0:root:/root:/bin/bash\n");
  CHECK(adams_read_spring(p, &s, err, sizeof err) == -1 && strstr(err, "text.spr:1:1: a value before the first [BLOCK]"));
  p = write_tmp("empty.spr", "$ only a comment\n");
  CHECK(adams_read_spring(p, &s, err, sizeof err) == -1 && strstr(err, "empty.spr:1:1: no [BLOCK]"));
  TeimFile f;
  CHECK(teim_parse("nul.spr", "[A]\n X = 1\0 2\n", 12, &f, err, sizeof err) == -1);
  CHECK(strstr(err, "nul.spr:2:7: a NUL byte") != NULL);
  /* a bushing needs all six curves, and non-negative damping */
  char text[2000];
  FILE *src = fopen(PROPS "reference_pivot.bus", "rb");
  size_t n = src ? fread(text, 1, sizeof text - 1, src) : 0;
  if (src) fclose(src);
  text[n] = '\0';
  char *tz = strstr(text, "$-----------------------------------------------------------------------TZ_CURVE");
  CHECK(tz != NULL);
  if (tz) {
    *tz = '\0';
    p = write_tmp("five.bus", text);
    CHECK(adams_read_bushing(p, &b, err, sizeof err) == -1 && strstr(err, "five.bus:1:1: no [TZ_CURVE] block"));
    char *fx = strstr(text, " FX_DAMPING  =  1.0");
    CHECK(fx != NULL);
    if (fx) memcpy(fx, " FX_DAMPING  = -1.0", 19);
    p = write_tmp("neg.bus", text);
    CHECK(adams_read_bushing(p, &b, err, sizeof err) == -1 && strstr(err, "neg.bus:25:16: FX_DAMPING must be >= 0"));
  }
}

int main(void) {
  snprintf(tmp, sizeof tmp, "/tmp/ctbarig_test_propfile_XXXXXX");
  if (!mkdtemp(tmp)) return 1;
  test_bushing();
  test_spring_damper_stop();
  test_rejection_classes();
  test_file_errors();
  char cmd[300];
  snprintf(cmd, sizeof cmd, "rm -rf %s", tmp);
  if (system(cmd) != 0) fprintf(stderr, "could not remove %s\n", tmp);
  return check_report("test_propfile");
}
