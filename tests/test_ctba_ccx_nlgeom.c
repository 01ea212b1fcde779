/* test_ctba_ccx_nlgeom.c: the shipped opposite wheel travel rig (rigs/ctba_opposite_wheel_
 * travel.yaml: +-50 mm, 41 points, spring preload 3000 N, gravity) against the geometrically
 * nonlinear CalculiX deck of the whole axle (export-ccx --nlgeom, ccx_ctba.c), 40 mm shells
 * (about 45 s of ccx on one core; 20 mm takes several times longer, README "The whole CTBA
 * against CalculiX"). Asserted: roll stiffness and both trailing-arm axial forces peak to
 * peak within 3 % (the requirement), roll camber within 1 %, CalculiX's left and right
 * trailing-arm p2p within 1 % of each other (the axle is symmetric), the spring force at the
 * design position within 0.5 % of the rig's (the preload out of the free-length geometry),
 * and the deck's bytes the same twice. Printed, not asserted: roll steer (outside 3 %;
 * tests/README.md, "The whole CTBA against CalculiX", says by how much and why). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "check.h"
#include "ctba_ccx_check.h"
#include "ccx/export_ccx_ctba.h"
#include "rig_run.h"

#define RIG CTBARIG_SOURCE_DIR "/rigs/ctba_opposite_wheel_travel.yaml"
#define MESH 0.04 /* m */

static CcxCtbaExport x; /* large */

int main(void) {
  Model *m = rig_compile(RIG, NULL, 0);
  CHECK(m != NULL);
  if (!m) return check_report("test_ctba_ccx_nlgeom");
  Channels ch;
  KpiSet kpi = {0};
  ScenarioResult res;
  CHECK(rig_run(m, &ch, &kpi, &res));
  ccx_ctba_check_no_bump_stop(&ch);
  const double spring0 = rig_channel(&ch, 0, "spring_L_force");
  CHECK(ccx_ctba_same_bytes(m, MESH, 1, &x));
  char tmpl[] = "/tmp/ctbarig_ctba_ccx_nl_XXXXXX";
  const char *dir = mkdtemp(tmpl);
  CHECK(dir != NULL);
  char err[1024], dat[512];
  CcxCtbaInfo info;
  CcxCtbaKpis k;
  int ok = dir && export_ccx_ctba_job(m, MESH, 1, &x, err, sizeof err) == 0 &&
           ccx_write_ctba_file(dir, "ctba", &x.job, &info, err, sizeof err) == 0 && ccx_run(dir, "ctba", err, sizeof err) == 0;
  if (ok) {
    snprintf(dat, sizeof dat, "%s/ctba.dat", dir);
    ok = export_ccx_ctba_result(&x, &info, dat, NULL, &k, err, sizeof err) == 0;
  }
  if (!ok) fprintf(stderr, "%s\n", err);
  CHECK(ok);
  CcxCtbaStep st;
  if (ok && ccx_read_ctba_step(dat, &info, 0, &st, err, sizeof err) == 0) {
    /* the reaction at the spring's top node is the spring's force on the body: along the
     * spring, its length the compressive force */
    const double *F = st.spring_force[0];
    const double fs = -F[2] < 0 ? 0.0 : sqrt(F[0] * F[0] + F[1] * F[1] + F[2] * F[2]);
    printf("spring force at the design position: ctbarig %.6g N, CalculiX %.6g N\n", spring0, fs);
    CHECK_REL(fs, spring0, 0.005);
  } else {
    CHECK(0);
  }
  if (ok) {
    const double K = rig_kpi(&kpi, "roll_stiffness_Nm_per_deg"), P = rig_kpi(&kpi, "trailing_arm_axial_force_p2p_N");
    const double PR = rig_kpi(&kpi, "trailing_arm_axial_force_p2p_R_N");
    const double C = rig_kpi(&kpi, "roll_camber_deg_per_deg"), S = rig_kpi(&kpi, "roll_steer_deg_per_deg");
    printf("whole CTBA, opposite travel +-50 mm, preload and gravity, NLGEOM CalculiX (40 mm shells):\n");
    printf("| KPI | ctbarig | CalculiX | error |\n| --- | --- | --- | --- |\n");
    printf("| roll stiffness [N m/deg] | %.6g | %.6g | %+.2f %% |\n", K, k.roll_stiffness, 100 * (K / k.roll_stiffness - 1));
    printf("| trailing-arm axial force p2p [N] | %.6g | %.6g | %+.2f %% |\n", P, k.axial_force_p2p[0],
           100 * (P / k.axial_force_p2p[0] - 1));
    printf("| trailing-arm axial force p2p, right [N] | %.6g | %.6g | %+.2f %% |\n", PR, k.axial_force_p2p[1],
           100 * (PR / k.axial_force_p2p[1] - 1));
    printf("| roll camber [deg/deg] | %.6g | %.6g | %+.2f %% |\n", C, k.roll_camber, 100 * (C / k.roll_camber - 1));
    printf("| roll steer [deg/deg] | %.6g | %.6g | %+.2f %% |\n", S, k.roll_steer, 100 * (S / k.roll_steer - 1));
    CHECK_REL(K, k.roll_stiffness, 0.03);
    CHECK_REL(P, k.axial_force_p2p[0], 0.03);
    CHECK_REL(PR, k.axial_force_p2p[1], 0.03);
    CHECK_REL(C, k.roll_camber, 0.01);
    CHECK_REL(k.axial_force_p2p[0], k.axial_force_p2p[1], 0.01);
  }
  channels_free(&ch);
  model_free(m);
  return check_report("test_ctba_ccx_nlgeom");
}
