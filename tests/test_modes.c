/* test_modes.c: natural frequencies of the linearised model against closed forms for the
 * Table 1 bar (steel 6 x 110 mm, L = 1 m, clamped-free), 32 Euler-Bernoulli elements:
 *   bending  f = lambda^2 / (2 pi) sqrt(EI / (rho A L^4)), lambda = 1.8751, 4.6941, 7.8548
 *   torsion  f = 1 / (4 L) sqrt(G J / (rho Ip))  (J: Roark's series for the rectangle);
 * the refinement check, the mode labels, and the modal stiffness's static answer on the
 * reference torsion beam against CalculiX (ccx) and the static solver (test_modal_static). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "ccx/export_ccx.h"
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

/* CalculiX's displacement of the loaded end (world, m) on the rig's own S8R shell deck
 * (export_ccx_job: its stations do not depend on the beam's elements), the end rigid (a spider
 * to the hub node, whose motion is read). 1 on success. */
#define CCX_MESH 0.010 /* m: 20 mm shells move the moment case's tip by 0.10 %, the force's by 0.003 % */
static int ccx_tip(const Model *m, const char *root, const char *tag, double u[3]) {
  CcxExport x;
  CcxMeshInfo info;
  char err[1024] = "", dat[600];
  double twist;
  snprintf(dat, sizeof dat, "%s/%s.dat", root, tag);
  const int ok = export_ccx_job(m, 0, CCX_MESH, &x, err, sizeof err) == 0 &&
                 ccx_write_beam_file(root, tag, &x.job, &info, err, sizeof err) == 0 &&
                 ccx_run(root, tag, err, sizeof err) == 0 &&
                 ccx_read_beam_result(dat, &x.job, &info, u, &twist, err, sizeof err) == 0;
  if (!ok) fprintf(stderr, "%s: %s\n", tag, err);
  return ok;
}

/* The modal stiffness's static answer (scenario_modal_static) on the reference beam (the modes
 * rig's 10 + 24 + 10 elements) under a lateral force, a moment about z and a torque at its free
 * end, against independent values:
 *  - the lateral cases: the tip's x against CalculiX's shells, within 0.2 % (measured +0.07 %
 *    and +0.07 %; doubling the elements moves the force's to +0.13 %, the shells' 20 -> 10 mm
 *    moves the moment's by 0.10 %). The modal K is the static warping model's own energy (the
 *    1 mm grid of torsion_beam.c): under the moment its end rotation, 5.4627e-4 rad, is that
 *    grid's continuum answer, the sum of the elements' bending compliances from the grid, 5.4631e-4
 *    (measured once by printing them in taper_coupling), and the shells' 5.4565e-4
 *    (tests/test_ccx_taper_lateral.c's rigid fit, 10 mm): +0.11 %.
 *  - the torque against the time-domain static solver, whose rows are exact for end torques,
 *    within 0.25 %: measured +0.17 %, of which 0.07 % is the static solve's large twist
 *    (Wagner's stiffening at 7.7 deg: +0.10 % with large_twist: false) and 0.08 % the modal
 *    elements' (+0.03 % at twice as many).
 * Printed, not asserted: the time-domain static solver in the lateral cases, whose rows are
 * softer (modal -0.34 % and -1.39 % against it) by taper_coupling's MIN_RESIDUAL alone: it
 * raises the bending compliance of the two transition elements next to the centre region on
 * each side (+1.9 % and +12.3 %; there the rows' symmetric cross term, the torque's, is too
 * large to leave them positive definite). Against the shells the static solver is +0.41 % (force,
 * tip x) and +1.5 % (moment, rotation; test_ccx_taper_lateral asserts 2 %). And the Rayleigh
 * quotient of the model's own mode 5 is its frequency. */
static void test_modal_static(void) {
  static const char *const loads[3] = {"test.loads=[{node: tb.end, force: [200, 0, 0]}]",
                                       "test.loads=[{node: tb.end, moment: [0, 0, 100000]}]",
                                       "test.loads=[{node: tb.end, moment: [0, 200000, 0]}]"};
  static const char *const tag[3] = {"force", "moment", "torque"};
  static const double load[3][6] = {{200, 0, 0, 0, 0, 0}, {0, 0, 0, 0, 0, 100}, {0, 0, 0, 0, 200, 0}};
  static const int dof[3] = {0, 5, 4}; /* tip_dx, tip_rz, tip_ry (the twist: the axis is along y) */
  static const char *const channel[3] = {"tip_dx", "tip_rz", "tip_ry"};
  char root[] = "/tmp/ctbarig_test_modes_XXXXXX";
  CHECK(mkdtemp(root) != NULL);
  for (int c = 0; c < 3; c++) {
    const char *sets[] = {"model.torsion_beams.tb.regions.0.elements=10", "model.torsion_beams.tb.regions.1.elements=24",
                          "model.torsion_beams.tb.regions.2.elements=10", loads[c]};
    Model *m = rig_compile(CTBARIG_SOURCE_DIR "/rigs/torsion_beam_bending.yaml", sets, 4);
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
      const double *q = u[tip];
      printf("reference beam, %s: modal K %.6e, static solver %.6e (%+.2f %%)\n", loads[c] + 11, q[dof[c]], st,
             100.0 * (q[dof[c]] / st - 1.0));
      double fe[3] = {NAN, NAN, NAN};
      if (c == 2) {
        CHECK_REL(q[dof[c]], st, 0.0025);
      } else {
        CHECK(ccx_tip(m, root, tag[c], fe));
        printf("reference beam, %s: modal K tip x %.6e m, CalculiX (%g mm S8R) %.6e m (%+.2f %%)\n", tag[c], q[0],
               1e3 * CCX_MESH, fe[0], 100.0 * (q[0] / fe[0] - 1.0));
        CHECK_REL(q[0], fe[0], 0.002);
      }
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
  char cmd[100];
  snprintf(cmd, sizeof cmd, "rm -rf %s", root);
  if (system(cmd) != 0) fprintf(stderr, "could not remove %s\n", root);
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
