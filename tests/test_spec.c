/* test_spec.c: the rig-file spec tree: positions, every error class with its exact one-line
 * message, typed getters and --set overrides. Inline YAML for most cases, plus the files in
 * tests/data/spec/ for spec_load (run from the source root). */
#include "spec/spec.h"

#include <limits.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include "check.h"

#ifndef CTBARIG_SOURCE_DIR /* set by tests/CMakeLists.txt; "." for a standalone build */
#define CTBARIG_SOURCE_DIR "."
#endif

/* Exact string equality, printing both strings on failure. */
#define CHECK_STR_EQ(got, want)                                                          \
  do {                                                                                   \
    const char *g_ = (got), *w_ = (want);                                                \
    check_count++;                                                                       \
    if (!g_ || strcmp(g_, w_) != 0) {                                                    \
      check_failures++;                                                                  \
      fprintf(stderr, "%s:%d:\n   got \"%s\"\n  want \"%s\"\n", __FILE__, __LINE__,       \
              g_ ? g_ : "(null)", w_);                                                   \
    }                                                                                    \
  } while (0)

/* Loading `yaml` must fail with exactly `want`. */
static void expect_load_error(const char *yaml, const char *want) {
  SpecError err = {{0}};
  Spec *s = spec_load_string("x.yaml", yaml, &err);
  CHECK(s == NULL);
  CHECK_STR_EQ(err.msg, want);
  CHECK(strchr(err.msg, '\n') == NULL);
  spec_free(s);
}

static Spec *load(const char *yaml) {
  SpecError err = {{0}};
  Spec *s = spec_load_string("x.yaml", yaml, &err);
  if (!s)
    fprintf(stderr, "unexpected load error: %s\n", err.msg);
  CHECK(s != NULL);
  return s;
}

/* The value of `key` in a one-key document "v: TEXT" must fail spec_number with `want`. */
static void expect_number_error(const char *yaml, const char *want) {
  Spec *s = load(yaml);
  SpecError err = {{0}};
  double v = 42.0;
  if (!s)
    return;
  CHECK(spec_number(s, spec_root(s), "v", 1, &v, &err) == -1);
  CHECK_STR_EQ(err.msg, want);
  CHECK(v == 42.0);
  spec_free(s);
}

static void expect_number(const char *yaml, double want) {
  Spec *s = load(yaml);
  SpecError err = {{0}};
  double v = -1.0;
  if (!s)
    return;
  CHECK(spec_number(s, spec_root(s), "v", 1, &v, &err) == 0);
  CHECK_REL(v, want, 1e-15);
  spec_free(s);
}

static void test_file_positions(void) {
  SpecError err = {{0}};
  Spec *s = spec_load("tests/data/spec/rig.yaml", &err);
  CHECK(s != NULL);
  if (!s) {
    fprintf(stderr, "%s\n", err.msg);
    return;
  }
  CHECK_STR_EQ(spec_file(s), "tests/data/spec/rig.yaml");
  const SpecNode *root = spec_root(s);
  CHECK(root->kind == SPEC_MAP && root->n == 2);
  CHECK(root->line == 2 && root->col == 1);
  CHECK(root->origin == NULL);
  CHECK_STR_EQ(root->keys[0]->text, "model");
  CHECK(root->keys[1]->line == 14 && root->keys[1]->col == 1);

  const SpecNode *model = spec_get(root, "model");
  CHECK(model && model->kind == SPEC_MAP && model->line == 3 && model->col == 3);
  const SpecNode *mats = spec_get(model, "materials");
  CHECK(mats && mats->kind == SPEC_SEQ && mats->n == 1 && mats->line == 4 && mats->col == 5);
  const SpecNode *steel = mats->items[0];
  CHECK(steel->kind == SPEC_MAP && steel->n == 3 && steel->line == 4 && steel->col == 7);
  const SpecNode *e = spec_get(steel, "E");
  CHECK(e && e->kind == SPEC_SCALAR && e->line == 5 && e->col == 10 && !e->quoted);
  CHECK_STR_EQ(e->text, "210000");
  CHECK(steel->keys[1]->line == 5 && steel->keys[1]->col == 7);

  const SpecNode *beams = spec_get(model, "beams");
  CHECK(beams && beams->n == 2);
  const SpecNode *a = spec_get(beams->items[0], "a");
  CHECK(a && a->kind == SPEC_SEQ && a->n == 3 && a->line == 11 && a->col == 10);
  CHECK(a->items[1]->line == 11 && a->items[1]->col == 14);
  CHECK(a->items[2]->line == 11 && a->items[2]->col == 20);
  CHECK(spec_get(beams->items[1], "theory") == NULL);
  CHECK(spec_get(e, "x") == NULL);

  double v = 0.0, p[3] = {0, 0, 0};
  int i = 0, b = 0;
  const char *str = NULL;
  CHECK(spec_number(s, steel, "E", 1, &v, &err) == 0);
  CHECK_NEAR(v, 210000.0, 0.0);
  CHECK(spec_number(s, steel, "nu", 1, &v, &err) == 0);
  CHECK_NEAR(v, 0.3, 1e-15);
  CHECK(spec_int(s, beams->items[0], "elements", 1, &i, &err) == 0 && i == 11);
  CHECK(spec_vector(s, beams->items[0], "a", 1, 3, p, &err) == 0);
  CHECK_NEAR(p[0], 0.0, 0.0);
  CHECK_NEAR(p[1], -0.7, 1e-15);
  CHECK_NEAR(p[2], 0.1, 1e-15);
  CHECK(spec_string(s, steel, "name", 1, &str, &err) == 0);
  CHECK_STR_EQ(str, "steel");
  const SpecNode *test = spec_get(root, "test");
  CHECK(spec_number(s, test, "step", 1, &v, &err) == 0);
  CHECK_NEAR(v, 1e-3, 1e-18);
  CHECK(spec_bool(s, test, "settle", 1, &b, &err) == 0 && b == 1);

  /* Errors in a loaded file carry its path, line and column. */
  CHECK(spec_number(s, steel, "G", 1, &v, &err) == -1);
  CHECK_STR_EQ(err.msg, "tests/data/spec/rig.yaml:4:7: missing required key 'G' in "
                        "model.materials[0]");
  CHECK(spec_number(s, beams->items[1], "mass", 1, &v, &err) == -1);
  CHECK_STR_EQ(err.msg, "tests/data/spec/rig.yaml:12:7: missing required key 'mass' in "
                        "model.beams[1]");
  CHECK(spec_int(s, root, "seed", 1, &i, &err) == -1);
  CHECK_STR_EQ(err.msg, "tests/data/spec/rig.yaml:2:1: missing required key 'seed' at the "
                        "top level");
  spec_free(s);
}

static void test_file_errors(void) {
  SpecError err = {{0}};
  CHECK(spec_load("tests/data/spec/missing.yaml", &err) == NULL);
  CHECK_STR_EQ(err.msg, "tests/data/spec/missing.yaml: cannot read: No such file or directory");
  CHECK(spec_load("tests/data/spec", &err) == NULL);
  CHECK_STR_EQ(err.msg, "tests/data/spec: cannot read: not a regular file (a directory)");
  CHECK(spec_load("tests/data/spec/empty.yaml", &err) == NULL);
  CHECK_STR_EQ(err.msg, "tests/data/spec/empty.yaml:1:1: empty rig file");
  CHECK(spec_load("tests/data/spec/broken.yaml", &err) == NULL);
  CHECK_STR_EQ(err.msg, "tests/data/spec/broken.yaml:3:1: YAML syntax error: did not find "
                        "expected ',' or ']' (while parsing a flow sequence at line 2)");
  /* The absolute path works too (what the CLI will see from another directory). */
  char path[1024];
  snprintf(path, sizeof path, "%s/tests/data/spec/rig.yaml", CTBARIG_SOURCE_DIR);
  Spec *s = spec_load(path, &err);
  CHECK(s != NULL);
  spec_free(s);
}

static void test_load_errors(void) {
  expect_load_error("a: b: c\n",
                    "x.yaml:1:5: YAML syntax error: mapping values are not allowed in this "
                    "context");
  expect_load_error("a: 1\n  b: 2\n",
                    "x.yaml:2:4: YAML syntax error: mapping values are not allowed in this "
                    "context");
  expect_load_error("a:\n\tb: 1\n",
                    "x.yaml:2:1: YAML syntax error: found character that cannot start any "
                    "token (a tab: YAML indents with spaces only)");
  expect_load_error("a: \xff\n",
                    "x.yaml:1:4: not readable as YAML text: invalid leading UTF-8 octet");
  expect_load_error("", "x.yaml:1:1: empty rig file");
  expect_load_error("# nothing\n\n   # here\n", "x.yaml:1:1: empty rig file");
  expect_load_error("---\n", "x.yaml:1:1: empty rig file");
  expect_load_error("- 1\n- 2\n",
                    "x.yaml:1:1: expected a map of keys at the top of the rig file, got a "
                    "sequence");
  expect_load_error("\n  5\n",
                    "x.yaml:2:3: expected a map of keys at the top of the rig file, got a single value ('5')");
  expect_load_error("a: 1\nb:\n  c: 2\n  d: 3\n  c: 4\n",
                    "x.yaml:5:3: duplicate key 'c' (first at line 3)");
  expect_load_error("{a: 1, a: 2}\n", "x.yaml:1:8: duplicate key 'a' (first at line 1)");
  expect_load_error("a: 1\n---\nb: 2\n",
                    "x.yaml:2:1: more than one YAML document (a rig file holds one)");
  expect_load_error("a: &p [1, 2]\nb: *p\n",
                    "x.yaml:1:4: anchors and aliases are not supported (found '&p'); write "
                    "the values out in full");
  expect_load_error("a: [1, *q]\n",
                    "x.yaml:1:8: anchors and aliases are not supported (found '*q'); write "
                    "the values out in full");
  expect_load_error("? [1, 2]\n: 3\n",
                    "x.yaml:1:3: map keys must be single values, got a sequence");
  expect_load_error("a: \"x\\0y\"\n", "x.yaml:1:4: a NUL character in a value is not supported");

  /* Explicit tags are ignored, quoting is remembered, block scalars count as strings. */
  Spec *s = load("a: !!str 5\nb: '5'\nc: |\n  text\nd: \"\"\ne:\n");
  if (s) {
    const SpecNode *r = spec_root(s);
    CHECK_STR_EQ(spec_get(r, "a")->text, "5");
    CHECK(spec_get(r, "b")->quoted == 1 && spec_get(r, "a")->quoted == 0);
    CHECK(spec_get(r, "c")->quoted == 1);
    CHECK_STR_EQ(spec_get(r, "c")->text, "text\n");
    CHECK(spec_get(r, "d")->quoted == 1 && spec_get(r, "d")->text[0] == '\0');
    CHECK(spec_get(r, "e")->kind == SPEC_SCALAR && spec_get(r, "e")->text[0] == '\0');
    CHECK(spec_get(r, "e")->line == 6 && spec_get(r, "e")->col == 3);
    spec_free(s);
  }
}

static void test_check_keys(void) {
  static const char *const allowed[] = {"step", "duration", "rig", NULL};
  static const char *const none[] = {NULL};
  SpecError err = {{0}};
  Spec *s = load("test:\n  rig: static\n  stepp: 0.001\nother: [1]\nbad:\n  zzzzzz: 1\n");
  if (!s)
    return;
  const SpecNode *r = spec_root(s);
  CHECK(spec_check_keys(s, spec_get(r, "test"), "test", allowed, &err) == -1);
  CHECK_STR_EQ(err.msg, "x.yaml:3:3: unknown key 'stepp' in test (did you mean 'step'?)");
  CHECK(spec_check_keys(s, spec_get(r, "bad"), "bad", allowed, &err) == -1);
  CHECK_STR_EQ(err.msg, "x.yaml:6:3: unknown key 'zzzzzz' in bad (valid keys: step, duration, "
                        "rig)");
  CHECK(spec_check_keys(s, spec_get(r, "bad"), "bad", none, &err) == -1);
  CHECK_STR_EQ(err.msg, "x.yaml:6:3: unknown key 'zzzzzz' in bad (no keys are allowed)");
  CHECK(spec_check_keys(s, spec_get(r, "other"), "other", allowed, &err) == -1);
  CHECK_STR_EQ(err.msg, "x.yaml:4:8: expected a map for other, got a sequence");
  static const char *const top[] = {"test", "other", "bad", NULL};
  CHECK(spec_check_keys(s, r, "the rig file", top, &err) == 0);
  CHECK(spec_check_keys(s, NULL, "absent", allowed, &err) == 0);
  spec_free(s);
}

static void test_numbers(void) {
  expect_number("v: 5\n", 5.0);
  expect_number("v: +5\n", 5.0);
  expect_number("v: -2.5E-2\n", -0.025);
  expect_number("v: 1e3\n", 1000.0);
  expect_number("v: .5\n", 0.5);
  expect_number("v: 210e9\n", 210e9);

  expect_number_error("v: 1.0abc\n", "x.yaml:1:4: expected a number, got '1.0abc'");
  expect_number_error("v: steel\n", "x.yaml:1:4: expected a number, got 'steel'");
  expect_number_error("v: '5'\n", "x.yaml:1:4: expected a number, got string '5'");
  expect_number_error("v: \"5\"\n", "x.yaml:1:4: expected a number, got string '5'");
  expect_number_error("v:\n", "x.yaml:1:3: expected a number, got an empty value");
  expect_number_error("v: {a: 1}\n", "x.yaml:1:4: expected a number, got a map");
  expect_number_error("v:\n  a: 1\n", "x.yaml:2:3: expected a number, got a map");
  expect_number_error("v: [1]\n", "x.yaml:1:4: expected a number, got a sequence");
  expect_number_error("v: 1 2\n", "x.yaml:1:4: expected a number, got '1 2'");

  /* Decimal only: what strtod takes beyond that is refused (issue 11). */
  expect_number_error("v: 0x5\n",
                      "x.yaml:1:4: '0x5' is not a decimal number (numbers are written like 12, -0.5 or 2.1e5)");
  expect_number_error("v: 0x1p3\n",
                      "x.yaml:1:4: '0x1p3' is not a decimal number (numbers are written like 12, -0.5 or 2.1e5)");
  expect_number_error("v: -0X1A\n",
                      "x.yaml:1:4: '-0X1A' is not a decimal number (numbers are written like 12, -0.5 or 2.1e5)");
  expect_number_error("v: 5e\n", "x.yaml:1:4: expected a number, got '5e'");
  expect_number_error("v: .\n", "x.yaml:1:4: expected a number, got '.'");
  expect_number_error("v: 1_000\n", "x.yaml:1:4: expected a number, got '1_000'");
  expect_number("v: 5.\n", 5.0);
  expect_number("v: -0\n", 0.0);

  static const char *const nonfinite[] = {".nan", ".NaN", ".NAN", ".inf", ".Inf", ".INF",
                                          "-.inf", "+.inf", "-.Inf", "nan", "NaN", "inf",
                                          "-inf", "Infinity", "1e999", "-1e999", "nan(1)",
                                          NULL};
  for (int i = 0; nonfinite[i]; i++) {
    char yaml[64], want[128];
    snprintf(yaml, sizeof yaml, "v: %s\n", nonfinite[i]);
    snprintf(want, sizeof want, "x.yaml:1:4: '%s' is not a finite number", nonfinite[i]);
    expect_number_error(yaml, want);
  }

  /* Optional and absent: 1, and the value is left alone. */
  Spec *s = load("a: 1\n");
  SpecError err = {{0}};
  double v = 7.0;
  if (s) {
    CHECK(spec_number(s, spec_root(s), "b", 0, &v, &err) == 1 && v == 7.0);
    CHECK(spec_number(s, NULL, "b", 0, &v, &err) == 1 && v == 7.0);
    CHECK(spec_number(s, NULL, "b", 1, &v, &err) == -1);
    CHECK_STR_EQ(err.msg, "x.yaml: missing required key 'b'");
    CHECK(spec_number(s, spec_get(spec_root(s), "a"), "b", 0, &v, &err) == -1);
    CHECK_STR_EQ(err.msg, "x.yaml:1:4: expected a map holding 'b', got '1'");
    CHECK(spec_node_number(s, spec_get(spec_root(s), "a"), &v, &err) == 0 && v == 1.0);
    spec_free(s);
  }
}

static void test_int_bool_string(void) {
  Spec *s = load("n: 11\nf: 2.5\nbig: 3e10\nneg: -4\nwhole: 4.0\n"
                 "t1: true\nt2: Yes\nt3: ON\nf1: False\nf2: no\nf3: off\nbb: maybe\nbq: 'true'\n"
                 "name: torsion\nq: 'a b'\nm: {x: 1}\nnull:\n");
  SpecError err = {{0}};
  int i = 99, b = 99;
  const char *str = NULL;
  if (!s)
    return;
  const SpecNode *r = spec_root(s);
  CHECK(spec_int(s, r, "n", 1, &i, &err) == 0 && i == 11);
  CHECK(spec_int(s, r, "neg", 1, &i, &err) == 0 && i == -4);
  CHECK(spec_int(s, r, "whole", 1, &i, &err) == 0 && i == 4);
  i = 99;
  CHECK(spec_int(s, r, "f", 1, &i, &err) == -1 && i == 99);
  CHECK_STR_EQ(err.msg, "x.yaml:2:4: expected a whole number, got '2.5'");
  CHECK(spec_int(s, r, "big", 1, &i, &err) == -1);
  CHECK_STR_EQ(err.msg, "x.yaml:3:6: '3e10' is out of range for a whole number "
                        "(-2147483648 to 2147483647)");
  CHECK(spec_int(s, r, "name", 1, &i, &err) == -1);
  CHECK_STR_EQ(err.msg, "x.yaml:14:7: expected a number, got 'torsion'");
  CHECK(spec_int(s, r, "absent", 0, &i, &err) == 1 && i == 99);

  const char *yes[] = {"t1", "t2", "t3"}, *no[] = {"f1", "f2", "f3"};
  for (int k = 0; k < 3; k++) {
    b = 99;
    CHECK(spec_bool(s, r, yes[k], 1, &b, &err) == 0 && b == 1);
    b = 99;
    CHECK(spec_bool(s, r, no[k], 1, &b, &err) == 0 && b == 0);
  }
  CHECK(spec_bool(s, r, "bb", 1, &b, &err) == -1);
  CHECK_STR_EQ(err.msg, "x.yaml:12:5: expected true or false (or yes/no, on/off) for bb, got "
                        "'maybe'");
  CHECK(spec_bool(s, r, "bq", 1, &b, &err) == -1);
  CHECK_STR_EQ(err.msg, "x.yaml:13:5: expected true or false (or yes/no, on/off) for bq, got "
                        "string 'true'");
  CHECK(spec_bool(s, r, "n", 1, &b, &err) == -1);
  CHECK_STR_EQ(err.msg, "x.yaml:1:4: expected true or false (or yes/no, on/off) for n, got '11'");

  CHECK(spec_string(s, r, "name", 1, &str, &err) == 0);
  CHECK_STR_EQ(str, "torsion");
  CHECK(spec_string(s, r, "q", 1, &str, &err) == 0);
  CHECK_STR_EQ(str, "a b");
  CHECK(spec_string(s, r, "n", 1, &str, &err) == 0);
  CHECK_STR_EQ(str, "11");
  CHECK(spec_string(s, r, "m", 1, &str, &err) == -1);
  CHECK_STR_EQ(err.msg, "x.yaml:16:4: expected a text value for m, got a map");
  CHECK(spec_string(s, r, "null", 1, &str, &err) == -1);
  CHECK_STR_EQ(err.msg, "x.yaml:17:6: expected a text value for null, got an empty value");
  spec_free(s);
}

static void test_vector(void) {
  Spec *s = load("p: [1, 2]\nq: [1, x, 3]\nr: 5\ns:\n  - 1.5\n  - -2\n  - 3e-3\nt: [1, .inf, 2]\n");
  SpecError err = {{0}};
  double v[3] = {9, 9, 9};
  if (!s)
    return;
  const SpecNode *r = spec_root(s);
  CHECK(spec_vector(s, r, "p", 1, 3, v, &err) == -1);
  CHECK_STR_EQ(err.msg, "x.yaml:1:4: expected 3 numbers [x, y, z], got 2");
  CHECK(spec_vector(s, r, "q", 1, 3, v, &err) == -1);
  CHECK_STR_EQ(err.msg, "x.yaml:2:8: expected a number, got 'x'");
  CHECK(v[0] == 9 && v[1] == 9 && v[2] == 9); /* nothing written on error */
  CHECK(spec_vector(s, r, "t", 1, 3, v, &err) == -1);
  CHECK_STR_EQ(err.msg, "x.yaml:8:8: '.inf' is not a finite number");
  CHECK(spec_vector(s, r, "r", 1, 3, v, &err) == -1);
  CHECK_STR_EQ(err.msg, "x.yaml:3:4: expected a sequence of 3 numbers [x, y, z], got '5'");
  CHECK(spec_vector(s, r, "q", 1, 2, v, &err) == -1);
  CHECK_STR_EQ(err.msg, "x.yaml:2:4: expected 2 numbers, got 3");
  CHECK(spec_vector(s, r, "s", 1, 3, v, &err) == 0);
  CHECK_NEAR(v[0], 1.5, 0.0);
  CHECK_NEAR(v[1], -2.0, 0.0);
  CHECK_NEAR(v[2], 3e-3, 1e-18);
  CHECK(spec_vector(s, r, "p", 1, 2, v, &err) == 0);
  CHECK_NEAR(v[0], 1.0, 0.0);
  CHECK_NEAR(v[1], 2.0, 0.0);
  CHECK(spec_vector(s, r, "absent", 0, 3, v, &err) == 1);
  CHECK(spec_vector(s, r, "absent", 1, 3, v, &err) == -1);
  CHECK_STR_EQ(err.msg, "x.yaml:1:1: missing required key 'absent' at the top level");
  spec_free(s);
}

static void test_enum(void) {
  static const char *const theories[] = {"timoshenko", "euler_bernoulli", NULL};
  static const char *const rigs[] = {"static", "opposite", "parallel", NULL};
  Spec *s = load("theory: timoshenkoo\nt2: euler_bernoulli\nrig: paralel\nr2: xyz\n"
                 "r3: [static]\nr4: 'static'\n");
  SpecError err = {{0}};
  int i = 99;
  if (!s)
    return;
  const SpecNode *r = spec_root(s);
  CHECK(spec_enum(s, r, "theory", 1, theories, &i, &err) == -1 && i == 99);
  CHECK_STR_EQ(err.msg, "x.yaml:1:9: 'timoshenkoo' is not a valid theory (expected timoshenko "
                        "or euler_bernoulli), did you mean 'timoshenko'?");
  CHECK(spec_enum(s, r, "t2", 1, theories, &i, &err) == 0 && i == 1);
  CHECK(spec_enum(s, r, "rig", 1, rigs, &i, &err) == -1);
  CHECK_STR_EQ(err.msg, "x.yaml:3:6: 'paralel' is not a valid rig (expected static, opposite or "
                        "parallel), did you mean 'parallel'?");
  CHECK(spec_enum(s, r, "r2", 1, rigs, &i, &err) == -1);
  CHECK_STR_EQ(err.msg, "x.yaml:4:5: 'xyz' is not a valid r2 (expected static, opposite or "
                        "parallel)");
  CHECK(spec_enum(s, r, "r3", 1, rigs, &i, &err) == -1);
  CHECK_STR_EQ(err.msg, "x.yaml:5:5: expected one of static, opposite or parallel for r3, got a "
                        "sequence");
  CHECK(spec_enum(s, r, "r4", 1, rigs, &i, &err) == 0 && i == 0);
  i = 99;
  CHECK(spec_enum(s, r, "r5", 0, rigs, &i, &err) == 1 && i == 99);
  spec_free(s);
}

static const char *const SET_RIG =
    "model:\n"
    "  beams:\n"
    "    - name: torsion\n"
    "      elements: 11\n"
    "      theory: timoshenko\n"
    "    - name: arm\n"
    "      elements: 1\n"
    "  mass: 3.5\n"
    "test:\n"
    "  step: 0.001\n";

static void test_set(void) {
  Spec *s = load(SET_RIG);
  SpecError err = {{0}};
  double v = 0;
  int i = 0;
  if (!s)
    return;
  const SpecNode *r = spec_root(s);
  const SpecNode *model = spec_get(r, "model");

  /* Existing scalar: new value, same position, origin set. */
  CHECK(spec_set(s, "test.step=2e-4", &err) == 0);
  const SpecNode *step = spec_get(spec_get(r, "test"), "step");
  CHECK(spec_number(s, spec_get(r, "test"), "step", 1, &v, &err) == 0);
  CHECK_NEAR(v, 2e-4, 1e-19);
  CHECK(step->line == 10 && step->col == 9);
  CHECK_STR_EQ(step->origin, "test.step=2e-4");

  /* Nested via index, and via name. */
  CHECK(spec_set(s, "model.beams.1.elements=4", &err) == 0);
  const SpecNode *beams = spec_get(model, "beams");
  CHECK(spec_int(s, beams->items[1], "elements", 1, &i, &err) == 0 && i == 4);
  CHECK(spec_get(beams->items[1], "elements")->line == 7);
  CHECK(spec_set(s, "model.beams.torsion.elements=22", &err) == 0);
  CHECK(spec_int(s, beams->items[0], "elements", 1, &i, &err) == 0 && i == 22);
  CHECK(spec_get(beams->items[0], "elements")->line == 4 &&
        spec_get(beams->items[0], "elements")->col == 17);

  /* A new key in an existing map: at the map's position, origin on key and value. */
  CHECK(spec_set(s, "model.beams.arm.theory=euler_bernoulli", &err) == 0);
  const SpecNode *arm = beams->items[1];
  CHECK(arm->n == 3);
  CHECK_STR_EQ(arm->keys[2]->text, "theory");
  CHECK_STR_EQ(arm->keys[2]->origin, "model.beams.arm.theory=euler_bernoulli");
  CHECK(arm->keys[2]->line == 6 && arm->keys[2]->col == 7);
  CHECK(arm->items[2]->line == 6 && arm->items[2]->col == 7);
  CHECK_STR_EQ(spec_get(arm, "theory")->text, "euler_bernoulli");

  /* A flow sequence and a flow map as values; the whole subtree carries the origin. */
  CHECK(spec_set(s, "model.mass=[1, 2, 3]", &err) == 0);
  double p[3];
  CHECK(spec_vector(s, model, "mass", 1, 3, p, &err) == 0);
  CHECK_NEAR(p[0], 1, 0);
  CHECK_NEAR(p[1], 2, 0);
  CHECK_NEAR(p[2], 3, 0);
  const SpecNode *mass = spec_get(model, "mass");
  CHECK(mass->kind == SPEC_SEQ && mass->line == 8 && mass->col == 9);
  CHECK_STR_EQ(mass->items[2]->origin, "model.mass=[1, 2, 3]");
  CHECK(mass->items[2]->line == 8 && mass->items[2]->col == 9);
  CHECK(spec_set(s, "test.extra={a: 1, b: [x, y]}", &err) == 0);
  const SpecNode *extra = spec_get(spec_get(r, "test"), "extra");
  CHECK(extra && extra->kind == SPEC_MAP && extra->n == 2);
  CHECK(spec_get(extra, "b")->kind == SPEC_SEQ && spec_get(extra, "b")->n == 2);
  /* Split at the first '=' only; an empty value is an empty scalar. */
  CHECK(spec_set(s, "test.note='a=b'", &err) == 0);
  CHECK_STR_EQ(spec_get(spec_get(r, "test"), "note")->text, "a=b");
  CHECK(spec_set(s, "test.blank=", &err) == 0);
  CHECK(spec_get(spec_get(r, "test"), "blank")->text[0] == '\0');
  /* Setting the same key twice replaces it (the first origin stays owned by the spec). */
  CHECK(spec_set(s, "test.step=3e-4", &err) == 0);
  CHECK(spec_number(s, spec_get(r, "test"), "step", 1, &v, &err) == 0);
  CHECK_NEAR(v, 3e-4, 1e-19);

  /* Messages for overridden nodes name the --set instead of a file position. */
  CHECK(spec_set(s, "test.step=fast", &err) == 0);
  CHECK(spec_number(s, spec_get(r, "test"), "step", 1, &v, &err) == -1);
  CHECK_STR_EQ(err.msg, "--set test.step=fast: expected a number, got 'fast'");
  CHECK(spec_set(s, "model.mass=[1, .nan]", &err) == 0);
  CHECK(spec_vector(s, model, "mass", 1, 3, p, &err) == -1);
  CHECK_STR_EQ(err.msg, "--set model.mass=[1, .nan]: expected 3 numbers [x, y, z], got 2");
  static const char *const beam_keys[] = {"name", "elements", "theory", NULL};
  CHECK(spec_set(s, "model.beams.0.elemnts=4", &err) == 0);
  CHECK(spec_check_keys(s, beams->items[0], "model.beams[0]", beam_keys, &err) == -1);
  CHECK_STR_EQ(err.msg, "--set model.beams.0.elemnts=4: unknown key 'elemnts' in "
                        "model.beams[0] (did you mean 'elements'?)");
  CHECK(spec_fail(&err, s, spec_get(spec_get(r, "test"), "note"), "bad %s %d", "note", 3) == -1);
  CHECK_STR_EQ(err.msg, "--set test.note='a=b': bad note 3");
  spec_free(s);
}

static void test_set_errors(void) {
  Spec *s = load(SET_RIG);
  SpecError err = {{0}};
  if (!s)
    return;
  CHECK(spec_set(s, "model.bems.0.elements=4", &err) == -1);
  CHECK_STR_EQ(err.msg, "--set model.bems.0.elements=4: no key 'bems' in model (did you mean "
                        "'beams'?)");
  CHECK(spec_set(s, "modl.mass=4", &err) == -1);
  CHECK_STR_EQ(err.msg, "--set modl.mass=4: no key 'modl' at the top level (did you mean "
                        "'model'?)");
  CHECK(spec_set(s, "model.springs.left.k=4", &err) == -1);
  CHECK_STR_EQ(err.msg, "--set model.springs.left.k=4: no key 'springs' in model");
  CHECK(spec_set(s, "model.beams.2.elements=4", &err) == -1);
  CHECK_STR_EQ(err.msg, "--set model.beams.2.elements=4: index 2 is out of range in model.beams "
                        "(it has 2 items)");
  CHECK(spec_set(s, "model.beams.99999999999=4", &err) == -1);
  CHECK_STR_EQ(err.msg, "--set model.beams.99999999999=4: index 99999999999 is out of range in "
                        "model.beams (it has 2 items)");
  CHECK(spec_set(s, "model.beams.2=4", &err) == -1);
  CHECK_STR_EQ(err.msg, "--set model.beams.2=4: index 2 is out of range in model.beams (it has "
                        "2 items)");
  CHECK(spec_set(s, "model.beams.torsoin.elements=4", &err) == -1);
  CHECK_STR_EQ(err.msg, "--set model.beams.torsoin.elements=4: no item named 'torsoin' in "
                        "model.beams (did you mean 'torsion'?)");
  CHECK(spec_set(s, "model.beams.front=4", &err) == -1);
  CHECK_STR_EQ(err.msg, "--set model.beams.front=4: no item named 'front' in model.beams");
  CHECK(spec_set(s, "model.mass.x=4", &err) == -1);
  CHECK_STR_EQ(err.msg, "--set model.mass.x=4: cannot go into 'x': model.mass is a single value");
  CHECK(spec_set(s, "model.mass", &err) == -1);
  CHECK_STR_EQ(err.msg, "--set model.mass: expected PATH=VALUE (no '=' found)");
  CHECK(spec_set(s, "=4", &err) == -1);
  CHECK_STR_EQ(err.msg, "--set =4: empty path before '='");
  CHECK(spec_set(s, "model..mass=4", &err) == -1);
  CHECK_STR_EQ(err.msg, "--set model..mass=4: empty component in path 'model..mass'");
  CHECK(spec_set(s, "model.mass.=4", &err) == -1);
  CHECK_STR_EQ(err.msg, "--set model.mass.=4: empty component in path 'model.mass.'");
  CHECK(spec_set(s, "model.mass=[1, 2", &err) == -1);
  CHECK_STR_EQ(err.msg, "--set model.mass=[1, 2: YAML syntax error in the value: did not find "
                        "expected ',' or ']' (while parsing a flow sequence)");
  CHECK(spec_set(s, "model.mass={a: 1, a: 2}", &err) == -1);
  CHECK_STR_EQ(err.msg, "--set model.mass={a: 1, a: 2}: duplicate key 'a'");
  CHECK(spec_set(s, "model.mass=&a 5", &err) == -1);
  CHECK_STR_EQ(err.msg, "--set model.mass=&a 5: anchors and aliases are not supported (found "
                        "'&a'); write the values out in full");

  /* Failed overrides leave the tree as it was. */
  double v = 0;
  int i = 0;
  const SpecNode *model = spec_get(spec_root(s), "model");
  CHECK(spec_number(s, model, "mass", 1, &v, &err) == 0);
  CHECK_NEAR(v, 3.5, 0);
  CHECK(spec_int(s, spec_get(model, "beams")->items[1], "elements", 1, &i, &err) == 0 && i == 1);
  CHECK(model->n == 2);
  spec_free(s);
}

static void test_fail_and_distance(void) {
  Spec *s = load("a:\n  b: 1\n");
  SpecError err = {{0}};
  if (!s)
    return;
  CHECK(spec_fail(&err, s, NULL, "roll stiffness needs %d wheels", 2) == -1);
  CHECK_STR_EQ(err.msg, "x.yaml: roll stiffness needs 2 wheels");
  CHECK(spec_fail(&err, s, spec_get(spec_get(spec_root(s), "a"), "b"), "b must be < %g", 0.5) ==
        -1);
  CHECK_STR_EQ(err.msg, "x.yaml:2:6: b must be < 0.5");
  CHECK(spec_fail(&err, s, NULL, "two\nlines") == -1);
  CHECK_STR_EQ(err.msg, "x.yaml: two lines");
  spec_free(s);

  CHECK(spec_edit_distance("", "") == 0);
  CHECK(spec_edit_distance("step", "step") == 0);
  CHECK(spec_edit_distance("stepp", "step") == 1);
  CHECK(spec_edit_distance("kitten", "sitting") == 3);
  CHECK(spec_edit_distance("", "abc") == 3);
  CHECK(spec_edit_distance("abc", "") == 3);
  CHECK(spec_edit_distance("flaw", "lawn") == 2);
}

/* !include: the included tree replaces the node, keeps its own file and lines, and --set
 * reaches into it. */
static void test_include(void) {
  SpecError err;
  Spec *s = spec_load("tests/data/spec/include_main.yaml", &err);
  CHECK(s != NULL);
  if (!s) return;
  const SpecNode *model = spec_get(spec_root(s), "model");
  CHECK(model && model->kind == SPEC_MAP);
  const SpecNode *mats = spec_get(model, "materials");
  CHECK(mats && mats->kind == SPEC_SEQ && mats->n == 1);
  double E = 0;
  const SpecNode *m0 = mats->items[0];
  CHECK(spec_number(s, m0, "E", 1, &E, &err) == 0 && E == -5);
  const SpecNode *e = spec_get(m0, "E");
  spec_fail(&err, s, e, "E must be > 0");
  CHECK_STR_CONTAINS(err.msg, "tests/data/spec/include_part.yaml:4:8: E must be > 0");
  CHECK(spec_set(s, "model.materials.steel.E=210000", &err) == 0);
  CHECK(spec_number(s, spec_get(spec_get(spec_root(s), "model"), "materials")->items[0], "E", 1, &E, &err) == 0);
  CHECK(E == 210000);
  spec_free(s);
  CHECK(spec_load("tests/data/spec/include_missing.yaml", &err) == NULL);
  CHECK_STR_CONTAINS(err.msg, "tests/data/spec/include_missing.yaml:2:8: cannot read the included file "
                              "tests/data/spec/no_such_file.yaml");
  CHECK(spec_load_string("inline", "a: !include x.yaml\n", &err) == NULL);
  CHECK_STR_CONTAINS(err.msg, "inline:1:4: cannot read the included file x.yaml");
}

/* Every file read is a regular file under the cap, opened without blocking (issue 11). */
static void test_bounded_input(void) {
  SpecError err;
  char dir[] = "/tmp/ctbarig_spec_XXXXXX", path[256], yaml[512];
  CHECK(mkdtemp(dir) != NULL);
  CHECK(spec_load("/dev/zero", &err) == NULL);
  CHECK_STR_EQ(err.msg, "/dev/zero: cannot read: not a regular file (a character device)");
  CHECK(spec_load_string("inline", "a: !include /dev/zero\n", &err) == NULL);
  CHECK_STR_EQ(err.msg, "inline:1:4: cannot read the included file /dev/zero: not a regular file (a character device)");
  snprintf(path, sizeof path, "%s/fifo", dir);
  CHECK(mkfifo(path, 0600) == 0); /* nobody writes to it: a blocking open would wait for ever */
  snprintf(yaml, sizeof yaml, "a: !include %s\n", path);
  CHECK(spec_load_string("inline", yaml, &err) == NULL);
  CHECK_STR_CONTAINS(err.msg, "/fifo: not a regular file (a FIFO)");
  remove(path);
  snprintf(path, sizeof path, "%s/big.yaml", dir); /* a sparse file one byte over the 4 MiB cap */
  FILE *f = fopen(path, "w");
  CHECK(f && ftruncate(fileno(f), (4 << 20) + 1) == 0 && fclose(f) == 0);
  CHECK(spec_load(path, &err) == NULL);
  CHECK_STR_CONTAINS(err.msg, "big.yaml: cannot read: 4194305 bytes, more than the 4 MiB this file may have");
  remove(path);
  /* A text file that is not YAML is not echoed beyond a short excerpt, escaped. */
  snprintf(path, sizeof path, "%s/passwd", dir);
  f = fopen(path, "w");
  CHECK(f && fputs("root:x:0:0:root:/root:/bin/bash\ndaemon:x:1:1:daemon:/usr/sbin\n", f) >= 0 && fclose(f) == 0);
  snprintf(yaml, sizeof yaml, "a: !include %s\n", path);
  CHECK(spec_load_string("inline", yaml, &err) == NULL);
  CHECK(strstr(err.msg, "root:x") == NULL);
  CHECK_STR_CONTAINS(err.msg, "holds a single value, not a map or a list");
  CHECK(spec_load(path, &err) == NULL);
  CHECK_STR_CONTAINS(err.msg, "passwd:1:1: expected a map of keys at the top of the rig file, got a single value "
                              "('root:x:0:0:r...')");
  remove(path);
  expect_load_error("\"\\x01\\x1b[2J\"\n", "x.yaml:1:1: expected a map of keys at the top of the rig file, got a single value ('\\x01\\x1B[2J')");
  rmdir(dir);
}

/* Nesting beyond the limit is refused before libyaml's scanner, whose time grows with the
 * square of the flow depth (100,000 '[' took a minute). */
static void test_deep_nesting(void) {
  const size_t n = 100000;
  char *yaml = malloc(3 * n + 16);
  CHECK(yaml != NULL);
  if (!yaml) return;
  strcpy(yaml, "a: ");
  for (size_t i = 0; i < n; i++) yaml[3 + i] = i % 2 ? '{' : '[';
  yaml[3 + n] = '\0';
  expect_load_error(yaml, "x.yaml:1:104: nested more than 100 levels deep");
  /* brackets inside quotes and comments do not count */
  char *p = yaml + sprintf(yaml, "a: '");
  for (size_t i = 0; i < 200; i++) *p++ = '[';
  p += sprintf(p, "'\n# ");
  for (size_t i = 0; i < 200; i++) *p++ = '{';
  strcpy(p, "\nb: 1\n");
  Spec *s = load(yaml);
  spec_free(s);
  /* block nesting: refused by the event pass as soon as the parser reaches it */
  p = yaml + sprintf(yaml, "a:\n");
  for (size_t i = 0; i < n; i++) p += sprintf(p, "- ");
  strcpy(p, "x\n");
  expect_load_error(yaml, "x.yaml:2:199: nested more than 100 levels deep");
  free(yaml);
}

/* A long --set text or path is cut in a message so the reason still fits in it. */
static void test_long_origin(void) {
  Spec *s = load("a: 1\n");
  if (!s) return;
  char set[4000] = "a=[";
  for (int i = 0; i < 1200; i++) strcat(set, "1,");
  strcat(set, "2]");
  SpecError err;
  CHECK(spec_set(s, set, &err) == 0);
  spec_fail(&err, s, spec_get(spec_root(s), "a"), "the reason, at the end");
  const size_t n = strlen(err.msg);
  CHECK(n > 30 && strcmp(err.msg + n - 22, "the reason, at the end") == 0);
  CHECK(strncmp(err.msg, "--set a=[1,1,", 13) == 0 && strstr(err.msg, "...: the reason"));
  spec_free(s);
}

int main(void) {
  test_long_origin();
  test_bounded_input();
  test_deep_nesting();
  test_include();
  test_file_positions();
  test_file_errors();
  test_load_errors();
  test_check_keys();
  test_numbers();
  test_int_bool_string();
  test_vector();
  test_enum();
  test_set();
  test_set_errors();
  test_fail_and_distance();
  return check_report("test_spec");
}
