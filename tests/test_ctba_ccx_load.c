/* test_ctba_ccx_load.c: the reference CTBA on its wheel pads under static loads (rigs/ctba_
 * lateral_load.yaml: the pads hold the wheel centres' height, free in x, y and the rotations)
 * against the linear whole-axle CalculiX deck of the same rig (export-ccx of a static_load rig,
 * ccx_ctba.c), 20 mm shells. Both without gravity and spring preload: the deck is linear, and
 * with them off the design position is the equilibrium, so the rig's settled state from the
 * design position (its channels' last row, toe and camber less their design values) is the
 * loads' effect, which is what the deck's step gives.
 *
 * Asserted on the reference axle, 1 kN lateral at each wheel centre in phase: the lateral force
 * steer (toe change per kN) and camber (each wheel) within 3 % and the left wheel centre's
 * lateral displacement within 3 % (the whole-axle KPIs' tolerance); measured +0.96 / +0.92 %,
 * -1.19 / -0.47 %, +0.14 %. The steer is the torsion beam's in-plane bending, where the twist
 * coupling of the tapered elements decides it: +8.6 % while that coupling came from the end
 * torque alone (the tapered beam alone, a lateral end force, +8.9 % against CalculiX; now
 * -0.10 %, test_ccx_taper_lateral.c); with the beam 100 x stiffer the two toes agree within
 * 0.04 %.
 * Asserted on the same axle with a uniform beam (the centre profile all along: no taper), for
 * the four cases the K&C suite uses (lateral in phase, lateral in opposite phase, longitudinal
 * at the left wheel centre, a moment about z there): toe of each wheel and the rig's KPI (the
 * loaded point's displacement along its load, or its rotation about the moment) within 1 %,
 * camber within 3 %. The shipped rig as it is (spring preload, gravity) against the NLGEOM deck
 * (40 mm shells; step 1 the preload and gravity, step 2 the loads), both from the design
 * position: toe and camber of each wheel and the lateral displacement within 3 %, the pad forces
 * within 0.5 % (statics); toe +1.06 / +1.06 % (+8.6 % before, as above). Also: the decks'
 * bytes the same twice, the bump stops out of contact, what the deck refuses (a load on the
 * torsion beam between its ends, a CTBA with tyres in the NLGEOM deck), and the command line on
 * the shipped rig (the linear deck's note). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "check.h"
#include "ctba_ccx_check.h"
#include "files.h"
#include "ccx/export_ccx_ctba.h"
#include "rig_run.h"

#define RIG CTBARIG_SOURCE_DIR "/rigs/ctba_lateral_load.yaml"
#define MESH 0.02        /* m */
#define MESH_NLGEOM 0.04 /* m: the NLGEOM deck at 20 mm takes several times longer */
#define RAD2DEG (180.0 / M_PI)
#define MAX_SETS 8

/* The linear deck's case: no gravity, no preload, and the beam's linear law (large_twist off:
 * the deck has no geometric stiffness; with the large-twist terms ctbarig's small camber under
 * 1 kN moves by -6.7 % left and +4.9 % right against the linear deck; the NLGEOM case below
 * compares the nonlinear law with NLGEOM shells). */
static const char *const LINEAR[] = {"test.gravity=[0,0,0]", "model.ctba.spring.preload=0",
                                     "model.ctba.torsion_beam.large_twist=false"};
static const char *const UNIFORM[] = {"model.ctba.torsion_beam.regions.0.stations=[centre,centre]",
                                      "model.ctba.torsion_beam.regions.2.stations=[centre,centre]"};

static CcxCtbaExport x; /* large */

/* The rig with LINEAR, then `extra` (n of them), compiled. */
static Model *compile_case(const char *const *extra, int n) {
  const char *sets[MAX_SETS];
  int k = 0;
  for (int i = 0; i < 3; i++) sets[k++] = LINEAR[i];
  for (int i = 0; i < n && k < MAX_SETS; i++) sets[k++] = extra[i];
  return rig_compile(RIG, sets, k);
}

/* The model's rig run in memory and its CalculiX deck in dir/ctba: the same quantities from
 * both. 0 on success. */
static int run_case(const Model *m, double mesh, int nlgeom, const char *dir, CcxCtbaStatic *ours, CcxCtbaStatic *fe) {
  Channels ch;
  KpiSet kpi = {0};
  ScenarioResult res;
  char err[1024] = "", dat[600];
  int ok = rig_run(m, &ch, &kpi, &res);
  if (ok) ccx_ctba_check_no_bump_stop(&ch);
  CcxCtbaInfo info;
  mkdir(dir, 0777);
  snprintf(dat, sizeof dat, "%s/ctba.dat", dir);
  ok = ok && export_ccx_ctba_job(m, mesh, nlgeom, &x, err, sizeof err) == 0 &&
       export_ccx_ctba_static_of_run(&x, &ch, ours, err, sizeof err) == 0 &&
       ccx_write_ctba_file(dir, "ctba", &x.job, &info, err, sizeof err) == 0 && ccx_run(dir, "ctba", err, sizeof err) == 0 &&
       export_ccx_ctba_static_result(&x, &info, dat, fe, err, sizeof err) == 0;
  if (!ok) fprintf(stderr, "%s: %s\n", dir, err);
  channels_free(&ch);
  return ok ? 0 : -1;
}

static double pct(double a, double b) { return 100.0 * (a / b - 1.0); }

/* The reference axle, 1 kN lateral in phase: lateral force steer and camber per kN. */
static void reference_axle(const char *root) {
  Model *m = compile_case(NULL, 0);
  CHECK(m != NULL);
  if (!m) return;
  CHECK(ccx_ctba_same_bytes(m, MESH, 0, &x));
  CHECK(m->nload == 2 && m->load[0].force[1] == m->load[1].force[1] && m->load[0].force[1] > 0.0);
  const double kN = m->load[0].force[1] / 1000.0; /* the lateral force at each wheel centre */
  char dir[600];
  snprintf(dir, sizeof dir, "%s/reference", root);
  CcxCtbaStatic o, c;
  const int ok = run_case(m, MESH, 0, dir, &o, &c) == 0;
  CHECK(ok);
  if (ok) {
    const double st[2] = {o.toe[0] * RAD2DEG / kN, o.toe[1] * RAD2DEG / kN};
    const double sc[2] = {c.toe[0] * RAD2DEG / kN, c.toe[1] * RAD2DEG / kN};
    const double ct[2] = {o.camber[0] * RAD2DEG / kN, o.camber[1] * RAD2DEG / kN};
    const double cc[2] = {c.camber[0] * RAD2DEG / kN, c.camber[1] * RAD2DEG / kN};
    printf("whole CTBA, lateral load %g N at each wheel centre in phase, the pads at the design height, no preload, "
           "no gravity, linear CalculiX (20 mm shells):\n", 1000.0 * kN);
    printf("| quantity | ctbarig | CalculiX | error |\n| --- | --- | --- | --- |\n");
    printf("| lateral force steer, left / right [deg/kN] | %.6g / %.6g | %.6g / %.6g | %+.2f %% / %+.2f %% |\n", st[0],
           st[1], sc[0], sc[1], pct(st[0], sc[0]), pct(st[1], sc[1]));
    printf("| lateral force camber, left / right [deg/kN] | %.6g / %.6g | %.6g / %.6g | %+.2f %% / %+.2f %% |\n", ct[0],
           ct[1], cc[0], cc[1], pct(ct[0], cc[0]), pct(ct[1], cc[1]));
    printf("| lateral displacement, left wheel centre [mm] | %.6g | %.6g | %+.2f %% |\n", 1e3 * o.probe_u[1],
           1e3 * c.probe_u[1], pct(o.probe_u[1], c.probe_u[1]));
    printf("| pad force, left / right [N] | %.6g / %.6g | %.6g / %.6g | %+.2f %% / %+.2f %% |\n", o.actuator_force[0],
           o.actuator_force[1], c.actuator_force[0], c.actuator_force[1], pct(o.actuator_force[0], c.actuator_force[0]),
           pct(o.actuator_force[1], c.actuator_force[1]));
    for (int w = 0; w < 2; w++) {
      CHECK_REL(st[w], sc[w], 0.03);
      CHECK_REL(ct[w], cc[w], 0.03);
    }
    CHECK_REL(o.probe_u[1], c.probe_u[1], 0.03);
    CHECK_REL(o.probe_along, o.probe_u[1], 1e-12); /* the KPI is the lateral displacement */
    CHECK_REL(c.toe[0], -c.toe[1], 0.001);         /* CalculiX's axle is symmetric */
  }
  model_free(m);
}

/* The uniform beam under one load case (sets: the rig's loads). */
static void uniform_case(const char *root, const char *tag, const char *name, const char *loads) {
  const char *extra[3] = {UNIFORM[0], UNIFORM[1], loads};
  Model *m = compile_case(extra, loads ? 3 : 2);
  CHECK(m != NULL);
  if (!m) return;
  char dir[600];
  snprintf(dir, sizeof dir, "%s/%s", root, tag);
  CcxCtbaStatic o, c;
  const int ok = run_case(m, MESH, 0, dir, &o, &c) == 0;
  CHECK(ok);
  if (ok) {
    const int rot = m->test.probe_is_rotation;
    const double s = rot ? RAD2DEG : 1e3;
    printf("whole CTBA, uniform beam, %s: toe L %.6g / %.6g deg (%+.2f %%), toe R %.6g / %.6g (%+.2f %%), "
           "camber L %.6g / %.6g (%+.2f %%), camber R %.6g / %.6g (%+.2f %%), %s %.6g / %.6g %s (%+.2f %%) "
           "(ctbarig / CalculiX)\n",
           name, RAD2DEG * o.toe[0], RAD2DEG * c.toe[0], pct(o.toe[0], c.toe[0]), RAD2DEG * o.toe[1], RAD2DEG * c.toe[1],
           pct(o.toe[1], c.toe[1]), RAD2DEG * o.camber[0], RAD2DEG * c.camber[0], pct(o.camber[0], c.camber[0]),
           RAD2DEG * o.camber[1], RAD2DEG * c.camber[1], pct(o.camber[1], c.camber[1]),
           rot ? "rotation about the moment" : "displacement along the load", s * o.probe_along, s * c.probe_along,
           rot ? "deg" : "mm", pct(o.probe_along, c.probe_along));
    for (int w = 0; w < 2; w++) {
      CHECK_REL(o.toe[w], c.toe[w], 0.01);
      CHECK_REL(o.camber[w], c.camber[w], 0.03);
    }
    CHECK_REL(o.probe_along, c.probe_along, 0.01);
  }
  model_free(m);
}

/* The shipped rig as it is (spring preload, gravity) against the NLGEOM deck, whose first step
 * is the preload and gravity and whose second the loads: both from the design position. */
static void shipped_rig_nlgeom(const char *root) {
  Model *m = rig_compile(RIG, NULL, 0);
  CHECK(m != NULL);
  if (!m) return;
  CHECK(ccx_ctba_same_bytes(m, MESH_NLGEOM, 1, &x));
  char dir[600];
  snprintf(dir, sizeof dir, "%s/nlgeom", root);
  CcxCtbaStatic o, c;
  const int ok = run_case(m, MESH_NLGEOM, 1, dir, &o, &c) == 0;
  CHECK(ok);
  if (ok) {
    printf("whole CTBA, the shipped lateral load rig (3000 N spring preload, gravity), NLGEOM CalculiX (40 mm shells), "
           "from the design position: toe L / R %.6g / %.6g deg against %.6g / %.6g (%+.2f / %+.2f %%), camber L / R "
           "%.6g / %.6g against %.6g / %.6g (%+.2f / %+.2f %%), lateral displacement %.6g against %.6g mm (%+.2f %%), "
           "pad forces %.6g / %.6g against %.6g / %.6g N (%+.3f / %+.3f %%)\n",
           RAD2DEG * o.toe[0], RAD2DEG * o.toe[1], RAD2DEG * c.toe[0], RAD2DEG * c.toe[1], pct(o.toe[0], c.toe[0]),
           pct(o.toe[1], c.toe[1]), RAD2DEG * o.camber[0], RAD2DEG * o.camber[1], RAD2DEG * c.camber[0],
           RAD2DEG * c.camber[1], pct(o.camber[0], c.camber[0]), pct(o.camber[1], c.camber[1]), 1e3 * o.probe_u[1],
           1e3 * c.probe_u[1], pct(o.probe_u[1], c.probe_u[1]), o.actuator_force[0], o.actuator_force[1],
           c.actuator_force[0], c.actuator_force[1], pct(o.actuator_force[0], c.actuator_force[0]),
           pct(o.actuator_force[1], c.actuator_force[1]));
    for (int w = 0; w < 2; w++) {
      CHECK_REL(o.toe[w], c.toe[w], 0.03);
      CHECK_REL(o.camber[w], c.camber[w], 0.03);
      CHECK_REL(o.actuator_force[w], c.actuator_force[w], 0.005); /* statics: the preload and the weights */
    }
    CHECK_REL(o.probe_u[1], c.probe_u[1], 0.03);
  }
  model_free(m);
}

/* `ctbarig export-ccx RIG DIR --run` on the shipped rig as it is (gravity, preload): the
 * linear deck says it has neither and that its comparison is not like with like, prints the
 * rows, and writes DIR/RIG_ccx.json. */
static void command_line(const char *root) {
  char cmd[2048], path[700];
  snprintf(cmd, sizeof cmd, "%s export-ccx %s %s/cli --mesh-size 40 --run > %s/cli.txt 2>&1", CTBARIG_BINARY, RIG, root,
           root);
  CHECK(system(cmd) == 0);
  snprintf(path, sizeof path, "%s/cli.txt", root);
  char *out = read_file(path);
  CHECK_STR_CONTAINS(out, "1 linear step: the pads at the design height, the rig's 2 loads");
  CHECK_STR_CONTAINS(out, "note: the deck is linear and has no spring preload and no gravity");
  CHECK_STR_CONTAINS(out, "NOT like with like");
  CHECK_STR_CONTAINS(out, "toe_L change");
  CHECK_STR_CONTAINS(out, "tip_displacement_mm (KPI)");
  free(out);
  snprintf(path, sizeof path, "%s/cli/ctba_lateral_load_ccx.json", root);
  out = read_file(path);
  CHECK_STR_CONTAINS(out, "\"kpi\": {\"tip_displacement_mm\": 1.95");
  free(out);
}

/* What the whole-axle deck refuses, with the reason. */
static void refusals(void) {
  char err[1024] = "";
  const char *beam_load[] = {"test.loads=[{node: axle.beam.node5, force: [0, 0, 100]}]"};
  Model *m = compile_case(beam_load, 1);
  CHECK(m != NULL);
  if (m) {
    CHECK(export_ccx_ctba_job(m, MESH, 0, &x, err, sizeof err) != 0);
    CHECK_STR_CONTAINS(err, "on neither trailing arm");
    model_free(m);
  }
  m = rig_compile(CTBARIG_SOURCE_DIR "/rigs/compact_parallel_wheel_travel.yaml", NULL, 0);
  CHECK(m != NULL);
  if (m) { /* tyres: the linear deck only (tests/test_own_axle_ccx.c) */
    CHECK(export_ccx_ctba_job(m, MESH, 1, &x, err, sizeof err) != 0);
    CHECK_STR_CONTAINS(err, "a ctba with 'tyre' takes the linear deck");
    model_free(m);
  }
}

int main(void) {
  char tmpl[] = "/tmp/ctbarig_ctba_ccx_load_XXXXXX";
  const char *root = mkdtemp(tmpl);
  CHECK(root != NULL);
  if (!root) return check_report("test_ctba_ccx_load");
  refusals();
  command_line(root);
  reference_axle(root);
  uniform_case(root, "lateral", "lateral 1 kN in phase", NULL);
  uniform_case(root, "opposite", "lateral 1 kN in opposite phase", "test.loads.1.force=[0,-1000,0]");
  uniform_case(root, "longitudinal", "longitudinal 1 kN at the left wheel centre",
               "test.loads=[{point: axle.wheel_centre_L, force: [1000, 0, 0]}]");
  uniform_case(root, "moment", "moment 100 N m about z at the left wheel centre",
               "test.loads=[{point: axle.wheel_centre_L, moment: [0, 0, 100000]}]");
  shipped_rig_nlgeom(root);
  return check_report("test_ctba_ccx_load");
}
