/* test_cantilever.c: Table 1 of the paper through the whole chain (rig file, --set
 * overrides, model, Bullet, static load rig), against the closed form
 *   delta = P L^3 / (3 EI) + P L / (kappa G A)   (shear term dropped for Euler-Bernoulli)
 * and against the paper's six numbers; with 1, 4 and 16 elements; and with half the step. */
#include <stdio.h>

#include "check.h"
#include "model/model.h"
#include "scenario/scenario.h"
#include "sim/sim.h"
#include "spec/spec.h"

#define RIG CTBARIG_SOURCE_DIR "/rigs/cantilever_table1.yaml"

/* Runs the Table 1 rig with overrides; returns the tip displacement in mm (NAN on failure). */
static double run(const char *const *sets, int nset, ScenarioResult *res) {
  SpecError err;
  Spec *spec = spec_load(RIG, &err);
  if (!spec) {
    fprintf(stderr, "%s\n", err.msg);
    return NAN;
  }
  for (int i = 0; i < nset; i++)
    if (spec_set(spec, sets[i], &err)) fprintf(stderr, "%s\n", err.msg);
  Model *m = model_compile(spec, &err);
  spec_free(spec);
  if (!m) {
    fprintf(stderr, "%s\n", err.msg);
    return NAN;
  }
  char e[256];
  SimData *d = sim_create(m, e, sizeof e);
  Channels ch;
  KpiSet kpi = {0};
  channels_init(&ch);
  double tip = NAN;
  if (d && scenario_run(m, d, NULL, &ch, &kpi, res, e, sizeof e) == 0 && res->settled)
    tip = kpi_find(&kpi, "tip_displacement_mm")->value;
  sim_free(d);
  channels_free(&ch);
  model_free(m);
  return tip;
}

static void test_table1(void) {
  /* Paper, Table 1: displacement [mm] at 1200 N. */
  static const double paper[2][3] = {{0.3575, 2.8599, 9.6521}, {0.3710, 2.8869, 9.6926}};
  static const double lengths[3] = {500, 1000, 1500};
  static const int elements[3] = {1, 4, 16};
  const double E = 210e9, G = E / 2.6, A = 0.006 * 0.11, I = 0.006 * 0.11 * 0.11 * 0.11 / 12.0;
  const double kGA = 5.0 / 6.0 * G * A, P = 1200.0;
  for (int timo = 0; timo <= 1; timo++)
    for (int l = 0; l < 3; l++)
      for (int n = 0; n < 3; n++) {
        char to[64], theory[64], elems[64];
        snprintf(to, sizeof to, "model.beams.beam.to=[%g, 0, 0]", lengths[l]);
        snprintf(theory, sizeof theory, "model.beams.beam.theory=%s", timo ? "timoshenko" : "euler_bernoulli");
        snprintf(elems, sizeof elems, "model.beams.beam.elements=%d", elements[n]);
        const char *sets[] = {to, theory, elems};
        ScenarioResult res;
        const double tip = run(sets, 3, &res);
        const double L = lengths[l] * 1e-3;
        const double closed = 1e3 * (P * L * L * L / (3 * E * I) + (timo ? P * L / kGA : 0.0));
        printf("%-16s L = %4.0f mm, %2d elements: %.5f mm (closed form %.5f, paper %.4f)\n",
               timo ? "Timoshenko" : "Euler-Bernoulli", lengths[l], elements[n], tip, closed, paper[timo][l]);
        CHECK_REL(tip, closed, 1e-3);
        CHECK_REL(tip, paper[timo][l], 2e-3);
      }
}

static void test_step_halving(void) { /* settled in time: the static solver has no step */
  const char *base[] = {"model.beams.beam.elements=16", "test.solver=dynamic"};
  const char *half[] = {"model.beams.beam.elements=16", "test.solver=dynamic", "test.step=0.0005"};
  ScenarioResult r1, r2;
  const double a = run(base, 2, &r1), b = run(half, 3, &r2);
  printf("16 elements: h = 1 ms %.7f mm, h = 0.5 ms %.7f mm\n", a, b);
  CHECK(r1.settled && r2.settled);
  CHECK_REL(b, a, 5e-4);
}

/* A pure end torque, settled in time: the settle test must wait for the nodes to stop turning
 * (their origins hardly move), so the force residual is switched off here. Closed form
 * T L / (G J), J from Roark's series for the 6 x 110 rectangle. */
static void test_torque_settles(void) {
  const char *sets[] = {"test.loads=[{node: beam.end, moment: [20000, 0, 0]}]", "test.settle.force=1e9",
                        "model.beams.beam.elements=4", "test.solver=dynamic"};
  SpecError err;
  Spec *spec = spec_load(RIG, &err);
  for (int i = 0; spec && i < 4; i++) spec_set(spec, sets[i], &err);
  Model *m = spec ? model_compile(spec, &err) : NULL;
  spec_free(spec);
  CHECK(m != NULL);
  if (!m) return;
  char e[256];
  SimData *d = sim_create(m, e, sizeof e);
  Channels ch;
  KpiSet kpi = {0};
  ScenarioResult res;
  channels_init(&ch);
  CHECK(d && scenario_run(m, d, NULL, &ch, &kpi, &res, e, sizeof e) == 0 && res.settled);
  const double a = 0.055, b = 0.003, G = 210e9 / 2.6;
  const double J = a * b * b * b * (16.0 / 3 - 3.36 * b / a * (1 - pow(b / a, 4) / 12));
  const double want = 20.0 * 1.0 / (G * J) * 180.0 / M_PI;
  const Kpi *k = kpi_find(&kpi, "twist_angle_deg");
  printf("end torque 20 N m: %.6f deg (T L / GJ = %.6f deg), settled at %.3f s\n", k ? k->value : NAN, want,
         res.settle_time);
  CHECK(k && fabs(k->value / want - 1) < 1e-3);
  sim_free(d);
  channels_free(&ch);
  model_free(m);
}

int main(void) {
  test_torque_settles();
  test_table1();
  test_step_halving();
  return check_report("test_cantilever");
}
