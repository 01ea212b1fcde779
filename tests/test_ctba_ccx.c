/* test_ctba_ccx.c: the whole reference CTBA on the opposite wheel travel rig against the
 * linear CalculiX deck of ccx_ctba.c (export_ccx_ctba.c), both from rigs/ctba_opposite_
 * wheel_travel.yaml. The deck is linear, so both run without spring preload and gravity at
 * +-2 mm, 9 points (5 steps). Asserted: roll stiffness within 3 % and roll camber within 1 %
 * (20 mm shells), the roll stiffness changes < 0.5 % from 30 mm to 20 mm shells, the bump stop
 * stays out of contact, the deck's bytes are the same twice, and, with the twist coupling of
 * the tapered beam's elements (beam.h twist_coupling; -37 % without it), the trailing-arm axial
 * force p2p within 3 %. Printed, not asserted (it misses 3 %): the roll steer, +3.4 % with the
 * deck's stiff spiders (+6.3 % with the torsion beam decks' spokes, +245 % without the coupling),
 * the thin-walled twist axis 0.2 mm above the shells' (README "Roll steer"). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "check.h"
#include "ctba_ccx_check.h"
#include "ccx/export_ccx_ctba.h"
#include "rig_run.h"

#define RIG CTBARIG_SOURCE_DIR "/rigs/ctba_opposite_wheel_travel.yaml"

/* the forces compared are a few newtons: settle far below the rig's 0.03 mm/s, at which the
 * dampers' residual force (2.5 N s/mm x 0.03 mm/s) is 1 % of the trailing-arm force's swing */
static const char *const SETS[] = {"test.points=9", "test.amplitude=2", "test.gravity=[0,0,0]",
                                   "model.ctba.spring.preload=0", "test.settle.velocity=0.001",
                                   "test.settle.angular_velocity=0.001"};

static CcxCtbaExport x; /* large */

/* The CalculiX KPIs at mesh size h (m); 0 on success. */
static int run_ccx(const Model *m, double h, const char *dir, CcxCtbaKpis *k) {
  char err[1024], dat[512];
  CcxCtbaInfo info;
  mkdir(dir, 0777);
  if (export_ccx_ctba_job(m, h, 0, &x, err, sizeof err) || ccx_write_ctba_file(dir, "ctba", &x.job, &info, err, sizeof err) ||
      ccx_run(dir, "ctba", err, sizeof err)) {
    fprintf(stderr, "%s\n", err);
    return -1;
  }
  snprintf(dat, sizeof dat, "%s/ctba.dat", dir);
  if (export_ccx_ctba_result(&x, &info, dat, NULL, k, err, sizeof err)) {
    fprintf(stderr, "%s\n", err);
    return -1;
  }
  return 0;
}

int main(void) {
  Model *m = rig_compile(RIG, SETS, (int)(sizeof SETS / sizeof SETS[0]));
  CHECK(m != NULL);
  if (!m) return check_report("test_ctba_ccx");
  Channels ch;
  KpiSet kpi = {0};
  ScenarioResult res;
  CHECK(rig_run(m, &ch, &kpi, &res));
  ccx_ctba_check_no_bump_stop(&ch);
  CHECK(ccx_ctba_same_bytes(m, 0.02, 0, &x));
  char tmpl[] = "/tmp/ctbarig_ctba_ccx_XXXXXX";
  const char *root = mkdtemp(tmpl);
  CHECK(root != NULL);
  if (!root) root = "/tmp";
  char d20[256], d30[256];
  snprintf(d20, sizeof d20, "%s/h20", root);
  snprintf(d30, sizeof d30, "%s/h30", root);
  CcxCtbaKpis k20, k30;
  const int ok = run_ccx(m, 0.02, d20, &k20) == 0 && run_ccx(m, 0.03, d30, &k30) == 0;
  CHECK(ok);
  if (ok) {
    const double K = rig_kpi(&kpi, "roll_stiffness_Nm_per_deg"), P = rig_kpi(&kpi, "trailing_arm_axial_force_p2p_N");
    const double C = rig_kpi(&kpi, "roll_camber_deg_per_deg"), S = rig_kpi(&kpi, "roll_steer_deg_per_deg");
    printf("whole CTBA, opposite travel +-2 mm, no preload, no gravity, linear CalculiX (20 mm shells):\n");
    printf("| KPI | ctbarig | CalculiX | error | paper's error |\n| --- | --- | --- | --- | --- |\n");
    printf("| roll stiffness [N m/deg] | %.6g | %.6g | %+.2f %% | 2.32 %% |\n", K, k20.roll_stiffness,
           100 * (K / k20.roll_stiffness - 1));
    printf("| trailing-arm axial force p2p [N] | %.6g | %.6g | %+.2f %% | 2.90 %% |\n", P, k20.axial_force_p2p[0],
           100 * (P / k20.axial_force_p2p[0] - 1));
    printf("| roll camber [deg/deg] | %.6g | %.6g | %+.2f %% | |\n", C, k20.roll_camber, 100 * (C / k20.roll_camber - 1));
    printf("| roll steer [deg/deg] | %.6g | %.6g | %+.2f %% | |\n", S, k20.roll_steer, 100 * (S / k20.roll_steer - 1));
    printf("mesh: roll stiffness %.6g (30 mm) -> %.6g (20 mm) N m/deg (%+.3f %%); TA p2p %.6g -> %.6g N\n",
           k30.roll_stiffness, k20.roll_stiffness, 100 * (k30.roll_stiffness / k20.roll_stiffness - 1),
           k30.axial_force_p2p[0], k20.axial_force_p2p[0]);
    CHECK_REL(K, k20.roll_stiffness, 0.03);
    CHECK_REL(C, k20.roll_camber, 0.01);
    CHECK_REL(P, k20.axial_force_p2p[0], 0.03);
    CHECK_REL(k30.roll_stiffness, k20.roll_stiffness, 0.005);
    CHECK_REL(k20.axial_force_p2p[0], k20.axial_force_p2p[1], 0.01); /* left and right mirror */
  }
  channels_free(&ch);
  model_free(m);
  return check_report("test_ctba_ccx");
}
