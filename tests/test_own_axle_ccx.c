/* test_own_axle_ccx.c: the compact axle (rigs/models/compact_ctba.yaml: tyres, static toe and
 * camber, property-file bushes, a V-section beam) against the linear whole-axle CalculiX deck
 * (export-ccx, ccx_ctba.c), where the tyre is the actuator truss's stiffness (its vertical rate
 * in series with the rig's actuator), 20 mm shells, both without gravity and spring preload.
 *
 * Asserted with a uniform beam (the centre profile all along, no taper: the taper's lateral
 * bending is issue 15, +8.6 % in toe on the reference axle): under 1 kN lateral at each contact
 * patch in phase, the toe and camber change of each wheel, the left patch's lateral
 * displacement, the pads' forces and the force-based roll centre made of them (the tyres'
 * compliance sets its share of the roll moment: h_force = h_kinematic K_t / (K_s + K_t),
 * test_own_axle.c) within 1 %; in opposite travel (+-2 mm through the tyres) the roll stiffness and roll camber within
 * 1 %. Printed, not asserted: the same with the shipped, tapered beam. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "check.h"
#include "files.h"
#include "ccx/export_ccx_ctba.h"
#include "rig_run.h"

#define LATERAL CTBARIG_SOURCE_DIR "/rigs/compact_lateral_load.yaml"
#define OPPOSITE CTBARIG_SOURCE_DIR "/rigs/compact_opposite_wheel_travel.yaml"
#define MESH 0.02 /* m */
#define RAD2DEG (180.0 / M_PI)

static CcxCtbaExport x; /* large */

static const char *const LINEAR[] = {"test.gravity=[0,0,0]", "model.ctba.spring.preload=0", "test.amplitude=2",
                                     "test.points=9"};
static const char *const UNIFORM[] = {"model.ctba.torsion_beam.regions.0.stations=[centre,centre]",
                                      "model.ctba.torsion_beam.regions.2.stations=[centre,centre]"};

static Model *compile_case(const char *rig, int uniform, int travel) {
  const char *sets[6];
  int n = 0;
  for (int i = 0; i < (travel ? 4 : 2); i++) sets[n++] = LINEAR[i];
  for (int i = 0; uniform && i < 2; i++) sets[n++] = UNIFORM[i];
  return rig_compile(rig, sets, n);
}

static double pct(double a, double b) { return 100.0 * (a / b - 1.0); }

/* The lateral test, rig and deck: the state against the design position from both. */
static void lateral(const char *root, int uniform) {
  Model *m = compile_case(LATERAL, uniform, 0);
  CHECK(m != NULL);
  if (!m) return;
  Channels ch;
  KpiSet kpi = {0};
  ScenarioResult res;
  CcxCtbaStatic o, c;
  CcxCtbaInfo info;
  char dir[600], dat[700], err[1024] = "";
  snprintf(dir, sizeof dir, "%s/lateral%s", root, uniform ? "_uniform" : "");
  mkdir(dir, 0777);
  snprintf(dat, sizeof dat, "%s/ctba.dat", dir);
  int ok = rig_run(m, &ch, &kpi, &res);
  ok = ok && export_ccx_ctba_job(m, MESH, 0, &x, err, sizeof err) == 0 && x.tyres &&
       export_ccx_ctba_static_of_run(&x, &ch, &o, err, sizeof err) == 0 &&
       ccx_write_ctba_file(dir, "ctba", &x.job, &info, err, sizeof err) == 0 && ccx_run(dir, "ctba", err, sizeof err) == 0 &&
       export_ccx_ctba_static_result(&x, &info, dat, &c, err, sizeof err) == 0;
  if (!ok) fprintf(stderr, "%s: %s\n", dir, err);
  CHECK(ok);
  if (ok) {
    printf("compact axle, %s beam, 1 kN lateral at each contact patch in phase, linear CalculiX (20 mm shells, the tyres "
           "as the actuator trusses' stiffness):\n| quantity | ctbarig | CalculiX | error |\n| --- | --- | --- | --- |\n",
           uniform ? "uniform" : "shipped (tapered)");
    for (int w = 0; w < 2; w++)
      printf("| lateral force steer %s [deg/kN] | %.6g | %.6g | %+.2f %% |\n", w ? "R" : "L", RAD2DEG * o.toe[w],
             RAD2DEG * c.toe[w], pct(o.toe[w], c.toe[w]));
    for (int w = 0; w < 2; w++)
      printf("| lateral force camber %s [deg/kN] | %.6g | %.6g | %+.2f %% |\n", w ? "R" : "L", RAD2DEG * o.camber[w],
             RAD2DEG * c.camber[w], pct(o.camber[w], c.camber[w]));
    printf("| lateral displacement, left patch [mm] | %.6g | %.6g | %+.2f %% |\n", 1e3 * o.probe_u[1], 1e3 * c.probe_u[1],
           pct(o.probe_u[1], c.probe_u[1]));
    for (int w = 0; w < 2; w++)
      printf("| pad force change %s [N] | %.6g | %.6g | %+.2f %% |\n", w ? "R" : "L", o.actuator_force[w],
             c.actuator_force[w], pct(o.actuator_force[w], c.actuator_force[w]));
    /* the force-based roll centre of each: h = -(dF_L - dF_R) T / (2 sum F_y) */
    const double T = x.track, h_rig = rig_kpi(&kpi, "roll_centre_height_force_mm");
    const double h_ccx = -1e3 * (c.actuator_force[0] - c.actuator_force[1]) * T / (2.0 * 2000.0);
    printf("| force-based roll centre height [mm] | %.6g | %.6g | %+.2f %% |\n", h_rig, h_ccx, pct(h_rig, h_ccx));
    if (uniform) {
      for (int w = 0; w < 2; w++) {
        CHECK_REL(o.toe[w], c.toe[w], 0.01);
        CHECK_REL(o.camber[w], c.camber[w], 0.01);
        CHECK_REL(o.actuator_force[w], c.actuator_force[w], 0.01);
      }
      CHECK_REL(o.probe_u[1], c.probe_u[1], 0.01);
      CHECK_REL(h_rig, h_ccx, 0.01);
    }
  }
  channels_free(&ch);
  model_free(m);
}

/* Opposite travel through the tyres: roll stiffness, roll steer and roll camber. */
static void opposite(const char *root, int uniform) {
  Model *m = compile_case(OPPOSITE, uniform, 1);
  CHECK(m != NULL);
  if (!m) return;
  Channels ch;
  KpiSet kpi = {0};
  ScenarioResult res;
  CcxCtbaKpis fe;
  CcxCtbaInfo info;
  char dir[600], dat[700], err[1024] = "";
  snprintf(dir, sizeof dir, "%s/opposite%s", root, uniform ? "_uniform" : "");
  mkdir(dir, 0777);
  snprintf(dat, sizeof dat, "%s/ctba.dat", dir);
  int ok = rig_run(m, &ch, &kpi, &res);
  ok = ok && export_ccx_ctba_job(m, MESH, 0, &x, err, sizeof err) == 0 &&
       ccx_write_ctba_file(dir, "ctba", &x.job, &info, err, sizeof err) == 0 && ccx_run(dir, "ctba", err, sizeof err) == 0 &&
       export_ccx_ctba_result(&x, &info, dat, NULL, &fe, err, sizeof err) == 0;
  if (!ok) fprintf(stderr, "%s: %s\n", dir, err);
  CHECK(ok);
  if (ok) {
    const double K = rig_kpi(&kpi, "roll_stiffness_Nm_per_deg"), st = rig_kpi(&kpi, "roll_steer_deg_per_deg");
    const double cam = rig_kpi(&kpi, "roll_camber_deg_per_deg");
    printf("compact axle, %s beam, opposite travel +-2 mm at the pads (through the tyres), linear CalculiX:\n"
           "| roll stiffness [N m/deg] | %.6g | %.6g | %+.2f %% |\n| roll steer [deg/deg] | %.6g | %.6g | %+.2f %% |\n"
           "| roll camber [deg/deg] | %.6g | %.6g | %+.2f %% |\n", uniform ? "uniform" : "shipped (tapered)", K,
           fe.roll_stiffness, pct(K, fe.roll_stiffness), st, fe.roll_steer, pct(st, fe.roll_steer), cam, fe.roll_camber,
           pct(cam, fe.roll_camber));
    if (uniform) {
      CHECK_REL(K, fe.roll_stiffness, 0.01);
      CHECK_REL(cam, fe.roll_camber, 0.01);
    }
  }
  channels_free(&ch);
  model_free(m);
}

/* The NLGEOM deck holds the wheel centres: it refuses tyres. */
static void refusal(void) {
  Model *m = compile_case(LATERAL, 0, 0);
  char err[1024] = "";
  CHECK(m != NULL);
  if (!m) return;
  CHECK(export_ccx_ctba_job(m, MESH, 1, &x, err, sizeof err) != 0);
  CHECK_STR_CONTAINS(err, "the NLGEOM deck holds the wheel centres");
  model_free(m);
}

int main(void) {
  char tmpl[] = "/tmp/ctbarig_own_axle_ccx_XXXXXX";
  const char *root = mkdtemp(tmpl);
  CHECK(root != NULL);
  if (!root) return check_report("test_own_axle_ccx");
  refusal();
  lateral(root, 1);
  lateral(root, 0);
  opposite(root, 1);
  opposite(root, 0);
  char cmd[300];
  snprintf(cmd, sizeof cmd, "rm -rf %s", root);
  if (system(cmd) != 0) fprintf(stderr, "could not remove %s\n", root);
  return check_report("test_own_axle_ccx");
}
