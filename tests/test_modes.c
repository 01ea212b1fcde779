/* test_modes.c: natural frequencies of the linearised model against closed forms for the
 * Table 1 bar (steel 6 x 110 mm, L = 1 m, clamped-free), 32 Euler-Bernoulli elements:
 *   bending  f = lambda^2 / (2 pi) sqrt(EI / (rho A L^4)), lambda = 1.8751, 4.6941, 7.8548
 *   torsion  f = 1 / (4 L) sqrt(G J / (rho Ip))  (J: Roark's series for the rectangle). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "rig_run.h"

/* The modes of a rig (its own `set:` and then `set`) with its log in buf: the KPI
 * refinement_change_pct (NAN if absent), 1 when ok. */
static int modes_logged(const char *rig, const char *set, char *buf, size_t len, double *change) {
  SpecError err;
  Spec *spec = spec_load(rig, &err);
  if (!spec || spec_apply_sets(spec, "set", &err) || (set && spec_set(spec, set, &err))) {
    fprintf(stderr, "%s\n", err.msg);
    spec_free(spec);
    return 0;
  }
  Model *m = model_compile(spec, &err);
  spec_free(spec);
  if (!m) {
    fprintf(stderr, "%s\n", err.msg);
    return 0;
  }
  FILE *log = fmemopen(buf, len, "w");
  ScenarioHooks hooks = {0};
  hooks.log = log;
  Channels ch;
  channels_init(&ch);
  KpiSet kpi = {0};
  ScenarioResult res;
  char e[256];
  const int ok = log && scenario_modes(m, NULL, &hooks, &ch, &kpi, &res, e, sizeof e) == 0;
  if (log) fclose(log);
  const Kpi *k = kpi_find(&kpi, "refinement_change_pct");
  *change = k ? k->value : NAN;
  channels_free(&ch);
  model_free(m);
  return ok;
}

/* The refinement check: the reference torsion beam with the paper's 5 + 1 + 5 elements (its
 * 600 mm middle element carries no mass between its ends) moves its sixth mode by more than
 * 1 % when the elements are doubled, and says so; the shipped modes rig (10 + 24 + 10) passes.
 * The change is checked against an independent doubling: the rig compiled with twice the
 * elements written in. */
static void test_refinement(void) {
  char buf[8192];
  double coarse, fine;
  const char *paper = "model.torsion_beams.tb.regions=[{type: transition, length: 250, elements: 5, stations: [end, "
                      "centre]}, {type: constant, length: 600, elements: 1, stations: [centre]}, {type: transition, "
                      "length: 250, elements: 5, stations: [centre, end]}]";
  CHECK(modes_logged(CTBARIG_SOURCE_DIR "/rigs/torsion_beam_modes.yaml", paper, buf, sizeof buf, &coarse));
  printf("5 + 1 + 5 elements: refinement change %.3f %%\n%s", coarse, buf);
  CHECK(fabs(coarse) > 1.0);
  CHECK(strstr(buf, "warning: too few elements for 6 modes") != NULL);
  /* the same change by hand: 10 + 2 + 10 elements written in */
  SpecError err;
  Spec *spec = spec_load(CTBARIG_SOURCE_DIR "/rigs/torsion_beam_modes.yaml", &err);
  CHECK(spec && spec_set(spec, paper, &err) == 0);
  Model *m1 = spec ? model_compile(spec, &err) : NULL;
  CHECK(spec && spec_set(spec, "model.torsion_beams.tb.regions.0.elements=10", &err) == 0 &&
        spec_set(spec, "model.torsion_beams.tb.regions.1.elements=2", &err) == 0 &&
        spec_set(spec, "model.torsion_beams.tb.regions.2.elements=10", &err) == 0);
  Model *m2 = spec ? model_compile(spec, &err) : NULL;
  double h1[6], h2[6];
  char e[256];
  CHECK(m1 && m2 && scenario_linear_modes(m1, 6, h1, NULL, e, sizeof e) == 0 &&
        scenario_linear_modes(m2, 6, h2, NULL, e, sizeof e) == 0);
  if (m1 && m2) CHECK_REL(coarse, 100.0 * (h2[5] / h1[5] - 1), 1e-9);
  model_free(m1);
  model_free(m2);
  spec_free(spec);
  CHECK(modes_logged(CTBARIG_SOURCE_DIR "/rigs/torsion_beam_modes.yaml", NULL, buf, sizeof buf, &fine));
  printf("the shipped modes rig: refinement change %.3f %%\n", fine);
  CHECK(fabs(fine) < 1.0);
  CHECK(strstr(buf, "warning") == NULL);
}

/* Mode labels from the energy shares: coupled modes are named as such. */
static void test_labels(void) {
  const double bending[6] = {0, 0.97, 0, 0.02, 0, 0.01}, coupled[6] = {0, 0.49, 0, 0.51, 0, 0};
  const double vertical[6] = {0, 0, 0.25, 0.7, 0.05, 0}, torsion[6] = {0, 0.1, 0, 0.9, 0, 0};
  CHECK(strcmp(scenario_mode_kind(bending), "transverse y") == 0);
  CHECK(strcmp(scenario_mode_kind(coupled), "lateral-torsional (y)") == 0);
  CHECK(strcmp(scenario_mode_kind(vertical), "lateral-torsional (z)") == 0);
  CHECK(strcmp(scenario_mode_kind(torsion), "torsion (about x)") == 0);
}

/* The modal stiffness against the static model: the reference beam (the modes rig's 10 + 24 + 10
 * elements) under a lateral force, a moment about z and a torque at its free end, through the
 * modal K (warping coordinates, the taper's strain on the rows) and through the time-domain
 * static solver (the coupled rows of the taper's compliance, a symmetric approximation of the
 * grid's compliance). Measured: tip x -0.34 %, end rotation about z under the moment -1.39 %,
 * twist under the torque +0.10 % (before the thickness warping of the centre region: +0.06,
 * -0.68, +0.10 %). Both with rigid sections (`distortion: false`): the modal model has no
 * distortional coordinate, and the static model's distortion (src/model/torsion_beam.c)
 * softens its twist under the torque by 1.9 % (modal -1.77 %, the moment's -1.74 %). And the
 * Rayleigh quotient of the model's own mode 5 is its frequency. */
static void test_modal_static(void) {
  static const char *const loads[3] = {"test.loads=[{node: tb.end, force: [200, 0, 0]}]",
                                       "test.loads=[{node: tb.end, moment: [0, 0, 100000]}]",
                                       "test.loads=[{node: tb.end, moment: [0, 200000, 0]}]"};
  static const double load[3][6] = {{200, 0, 0, 0, 0, 0}, {0, 0, 0, 0, 0, 100}, {0, 0, 0, 0, 200, 0}};
  static const int dof[3] = {0, 5, 4}; /* tip_dx, tip_rz, tip_ry (the twist: the axis is along y) */
  static const char *const channel[3] = {"tip_dx", "tip_rz", "tip_ry"};
  for (int c = 0; c < 3; c++) {
    const char *sets[] = {"model.torsion_beams.tb.regions.0.elements=10", "model.torsion_beams.tb.regions.1.elements=24",
                          "model.torsion_beams.tb.regions.2.elements=10", loads[c],
                          "model.torsion_beams.tb.distortion=false"};
    Model *m = rig_compile(CTBARIG_SOURCE_DIR "/rigs/torsion_beam_bending.yaml", sets, 5);
    CHECK(m != NULL);
    if (!m) continue;
    Channels ch;
    KpiSet kpi = {0};
    ScenarioResult res;
    const int ok = rig_run(m, &ch, &kpi, &res);
    CHECK(ok);
    const double st = ok ? rig_channel(&ch, ch.rows - 1, channel[c]) : NAN;
    channels_free(&ch);
    double (*f)[6] = calloc((size_t)m->nbody, sizeof *f), (*u)[6] = calloc((size_t)m->nbody, sizeof *u);
    const int tip = model_find_body(m, "tb.end");
    char e[256];
    CHECK(tip >= 0 && f && u);
    if (tip >= 0 && f && u) {
      memcpy(f[tip], load[c], sizeof load[c]);
      CHECK(scenario_modal_static(m, (const double (*)[6])f, u, e, sizeof e) == 0);
      printf("reference beam, %s: modal K %.6e, static solver %.6e (%+.2f %%)\n", loads[c] + 11, u[tip][dof[c]], st,
             100.0 * (u[tip][dof[c]] / st - 1.0));
      CHECK_REL(u[tip][dof[c]], st, 0.015);
      /* the Rayleigh quotient of the model's own mode 5 is its frequency */
      double hz[5], (*shape)[6] = calloc((size_t)m->nbody, sizeof *shape), r = NAN;
      CHECK(scenario_linear_modes(m, 5, hz, NULL, e, sizeof e) == 0);
      CHECK(shape && scenario_modal_shape(m, 4, shape, e, sizeof e) == 0 &&
            scenario_modal_rayleigh(m, (const double (*)[6])shape, &r, NULL, NULL, e, sizeof e) == 0);
      if (c == 0) CHECK_REL(r, hz[4], 1e-6);
      free(shape);
    }
    free(f), free(u);
    model_free(m);
  }
}

int main(void) {
  SpecError err;
  Spec *spec = spec_load(CTBARIG_SOURCE_DIR "/rigs/cantilever_table1.yaml", &err);
  CHECK(spec != NULL);
  CHECK(spec_set(spec, "test={type: modes, count: 6}", &err) == 0);
  CHECK(spec_set(spec, "model.beams.beam.elements=32", &err) == 0);
  CHECK(spec_set(spec, "model.beams.beam.theory=euler_bernoulli", &err) == 0);
  Model *m = model_compile(spec, &err);
  if (!m) {
    fprintf(stderr, "%s\n", err.msg);
    return 1;
  }
  double hz[6], share[6][6];
  char e[256];
  CHECK(scenario_linear_modes(m, 6, hz, share, e, sizeof e) == 0);

  const double E = 210e9, G = E / 2.6, rho = 7850, A = 0.006 * 0.11, L = 1.0;
  const double Iyy = 0.006 * 0.11 * 0.11 * 0.11 / 12, Izz = 0.11 * 0.006 * 0.006 * 0.006 / 12;
  const double a = 0.055, b = 0.003;
  const double J = a * b * b * b * (16.0 / 3 - 3.36 * b / a * (1 - pow(b / a, 4) / 12));
  const double c = 1.0 / (2 * M_PI);
  const double weak1 = 1.8751 * 1.8751 * c * sqrt(E * Izz / (rho * A * pow(L, 4)));
  const double weak2 = 4.6941 * 4.6941 * c * sqrt(E * Izz / (rho * A * pow(L, 4)));
  const double weak3 = 7.8548 * 7.8548 * c * sqrt(E * Izz / (rho * A * pow(L, 4)));
  const double strong1 = 1.8751 * 1.8751 * c * sqrt(E * Iyy / (rho * A * pow(L, 4)));
  const double torsion1 = 1.0 / (4 * L) * sqrt(G * J / (rho * (Iyy + Izz)));
  printf("modes [Hz]: %.4f %.4f %.4f %.4f %.4f %.4f\n", hz[0], hz[1], hz[2], hz[3], hz[4], hz[5]);
  printf("closed form: weak %.4f %.4f %.4f, torsion %.4f, strong %.4f\n", weak1, weak2, weak3, torsion1, strong1);
  /* Order for this bar: weak 1, weak 2, torsion 1, weak 3, strong 1. */
  CHECK_REL(hz[0], weak1, 2e-3);
  CHECK_REL(hz[1], weak2, 3e-3);
  CHECK_REL(hz[2], torsion1, 2e-3);
  CHECK_REL(hz[3], weak3, 5e-3);
  CHECK_REL(hz[4], strong1, 5e-3);
  /* and the modes are what they claim: energy mostly in the expected direction */
  CHECK(share[0][1] > 0.9);
  CHECK(share[2][3] > 0.9);
  CHECK(share[4][2] > 0.9);
  model_free(m);
  spec_free(spec);
  test_refinement();
  test_labels();
  test_modal_static();
  return check_report("test_modes");
}
