/* test_equilibrium.c: the settle tests measure equilibrium, not only slowness (issue 11,
 * "honest status"), with test.solver: dynamic (settling in time).
 *  - A hugely damped cantilever creeps slower than the velocity tolerance: it must end not
 *    settled, with the equilibrium residual it really has, 1 - delta / delta_static (the
 *    stiffness-proportional damping creeps along the static shape), against the closed form.
 *  - The same on the CTBA's torsion beam: the K&C rig's point is not settled (exit 3,
 *    status not_settled, the point's residual in summary.json).
 *  - Masses too small for the step are refused at the key they come from, FILE:LINE:COL:
 *    below Bullet's floor, and with a period on their rows below 1e-5 of the step; a density
 *    a hundred times above that bound is accepted and settles to the closed form.
 * And the static solver (the default), which neither damping nor mass enters: the same damped
 * and massless cantilevers give the closed form, the massless one with a warning. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "check.h"
#include "files.h"
#include "rig_run.h"

#define RIGS CTBARIG_SOURCE_DIR "/rigs/"
#define CANTILEVER RIGS "cantilever_table1.yaml"

static char tmp[128];

/* Table 1's closed form at L = 1000 mm, Timoshenko, 1200 N: the tip displacement in mm. */
static double closed_form_mm(void) {
  const double E = 210e9, G = E / 2.6, A = 0.006 * 0.11, I = 0.006 * 0.11 * 0.11 * 0.11 / 12.0, P = 1200.0, L = 1.0;
  return 1e3 * (P * L * L * L / (3 * E * I) + P * L / (5.0 / 6.0 * G * A));
}

static void run_cantilever(const char *const *sets, int nset, ScenarioResult *res, double *tip) {
  Model *m = rig_compile(CANTILEVER, sets, nset);
  CHECK(m != NULL);
  *tip = NAN;
  if (!m) return;
  char err[256] = "";
  Channels ch;
  KpiSet kpi = {0};
  channels_init(&ch);
  SimData *d = sim_create(m, err, sizeof err);
  CHECK(d && scenario_run(m, d, NULL, &ch, &kpi, res, err, sizeof err) == 0);
  *tip = rig_kpi(&kpi, "tip_displacement_mm");
  CHECK(res->npoint >= 1);
  sim_free(d);
  channels_free(&ch);
  model_free(m);
}

static void test_settled_cantilever(void) {
  const char *sets[] = {"test.solver=dynamic"};
  ScenarioResult res;
  double tip;
  run_cantilever(sets, 1, &res, &tip);
  printf("cantilever: tip %.6f mm (closed form %.6f), equilibrium residual %.3g\n", tip, closed_form_mm(),
         res.force_residual);
  CHECK(res.settled);
  CHECK(res.force_residual < 1e-6);
  CHECK_REL(tip, closed_form_mm(), 1e-4);
}

static void test_damped_cantilever(void) {
  const char *sets[] = {"model.beams.beam.damping=1e5", "test.solver=dynamic"};
  ScenarioResult res;
  double tip;
  run_cantilever(sets, 2, &res, &tip);
  const double want = 1.0 - tip / closed_form_mm();
  printf("damping 1e5 s: tip %.4g mm after %.3g s, equilibrium residual %.9f (1 - tip / static = %.9f)\n", tip,
         2.0, res.force_residual, want);
  CHECK(!res.settled);
  CHECK(tip > 0.0 && tip < 1e-3 * closed_form_mm());
  CHECK_NEAR(res.force_residual, want, 1e-6);
  /* the static solver: damping does no work at rest */
  run_cantilever(sets, 1, &res, &tip);
  printf("damping 1e5 s, static solver: tip %.6f mm, equilibrium residual %.3g\n", tip, res.force_residual);
  CHECK(res.settled);
  CHECK_REL(tip, closed_form_mm(), 1e-4);
}

/* `ctbarig ARGS` with stdout and stderr into tmp/out, tmp/err: the exit status. */
static int cli(const char *args, char **err) {
  char cmd[2000], path[300];
  snprintf(cmd, sizeof cmd, "%s %s > %s/out 2> %s/err", CTBARIG_BINARY, args, tmp, tmp);
  const int status = system(cmd);
  snprintf(path, sizeof path, "%s/err", tmp);
  *err = read_file(path);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

static void test_damped_ctba_not_settled(void) {
  char args[600], path[300], *err;
  snprintf(args, sizeof args, "run %sctba_opposite_wheel_travel.yaml --quiet --out %s/damped "
           "--set model.ctba.torsion_beam.damping=1e7 --set test.solver=dynamic", RIGS, tmp);
  const int rc = cli(args, &err);
  snprintf(path, sizeof path, "%s/damped/summary.json", tmp);
  char *summary = read_file(path);
  CHECK(rc == 3);
  CHECK_STR_CONTAINS(summary, "\"status\": \"not_settled\"");
  CHECK_STR_CONTAINS(summary, "\"settled\": false");
  CHECK_STR_CONTAINS(err, "did not settle");
  const char *pts = summary ? strstr(summary, "\"points\": [") : NULL;
  const char *res = pts ? strstr(pts, "\"force_residual\": ") : NULL;
  const double r = res ? atof(res + strlen("\"force_residual\": ")) : NAN;
  printf("CTBA, torsion beam damping 1e7 s: exit %d, the design point's equilibrium residual %.3g\n", rc, r);
  CHECK(r > 1e-3);
  free(summary);
  free(err);
}

/* The cantilever rig with its density replaced, settling in time (and no compare block):
 * `ctbarig check` exit status and stderr; with `solver` the static solver instead. */
static int check_density(const char *density, int solver, char **err) {
  char *rig = read_file(CANTILEVER), path[300], args[400];
  const char *at = rig ? strstr(rig, "density: 7.85e-6") : NULL;
  CHECK(at != NULL);
  if (!at) {
    free(rig);
    *err = NULL;
    return -1;
  }
  const size_t n = strlen(rig) + 64;
  char *edited = malloc(n), *edited2 = malloc(n + 32);
  snprintf(edited, n, "%.*sdensity: %s%s", (int)(at - rig), rig, density, at + strlen("density: 7.85e-6"));
  char *compare = strstr(edited, "\ncompare:"); /* its reference paths are relative to rigs/ */
  if (compare) compare[1] = '\0';
  const char *type = strstr(edited, "  type: static_load\n"); /* the lines after it keep their numbers */
  const size_t head = type ? (size_t)(type - edited) + strlen("  type: static_load\n") : strlen(edited);
  snprintf(edited2, n + 32, "%.*s%s%s", (int)head, edited, solver ? "" : "  solver: dynamic\n", edited + head);
  free(edited);
  edited = edited2;
  snprintf(path, sizeof path, "%s/light.yaml", tmp);
  write_file(path, edited);
  snprintf(args, sizeof args, "check %s", path);
  free(rig);
  free(edited);
  return cli(args, err);
}

static void test_light_refused(void) {
  char *err;
  char want[400];
  snprintf(want, sizeof want, "%s/light.yaml:13:16: beam.node1: mass 3.3e-17 kg (x) is below 1e-15 kg", tmp);
  CHECK(check_density("1e-22", 0, &err) == 2);
  CHECK_STR_CONTAINS(err, want);
  CHECK(err && strchr(err, '\n') == err + strlen(err) - 1);
  free(err);
  snprintf(want, sizeof want, "%s/light.yaml:13:16: beam.node1: mass 3.3e-09 kg (x) is too small for the step", tmp);
  CHECK(check_density("1e-14", 0, &err) == 2);
  CHECK_STR_CONTAINS(err, want);
  CHECK_STR_CONTAINS(err, "sqrt(m/k) = 4.88e-09 s, is 4.88e-06 of test.step 0.001 s");
  free(err);
  CHECK(check_density("1e-12", 0, &err) == 0); /* tau / h = 4.9e-5 */
  free(err);
  /* the static solver does not use the masses: a warning at the same place */
  snprintf(want, sizeof want, "%s/light.yaml:13:16: warning: beam.node1: mass 3.3e-17 kg (x) is below 1e-15 kg", tmp);
  CHECK(check_density("1e-22", 1, &err) == 0);
  CHECK_STR_CONTAINS(err, want);
  free(err);
  const char *massless[] = {"model.materials.steel.density=1e-22"};
  ScenarioResult res;
  double tip;
  run_cantilever(massless, 1, &res, &tip);
  printf("density 1e-22 kg/mm^3, static solver: tip %.6f mm\n", tip);
  CHECK(res.settled);
  CHECK_REL(tip, closed_form_mm(), 1e-4);
  /* and a light but admissible structure settles in time where it should */
  const char *sets[] = {"model.materials.steel.density=1e-12", "test.solver=dynamic"};
  run_cantilever(sets, 2, &res, &tip);
  printf("density 1e-12 kg/mm^3: tip %.6f mm, equilibrium residual %.3g\n", tip, res.force_residual);
  CHECK(res.settled);
  CHECK_REL(tip, closed_form_mm(), 1e-4);
}

int main(void) {
  snprintf(tmp, sizeof tmp, "/tmp/ctbarig_test_equilibrium_%d", (int)getpid());
  char cmd[300];
  snprintf(cmd, sizeof cmd, "mkdir -p %s", tmp);
  CHECK(system(cmd) == 0);
  test_settled_cantilever();
  test_damped_cantilever();
  test_damped_ctba_not_settled();
  test_light_refused();
  snprintf(cmd, sizeof cmd, "rm -rf %s", tmp);
  CHECK(system(cmd) == 0);
  return check_report("test_equilibrium");
}
