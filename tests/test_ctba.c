/* test_ctba.c: the CTBA template on the K&C rig.
 *  - a simplified CTBA (pivots, beam ends, wheel centres and springs in one plane per side,
 *    spherical pivots, no preload) against the hand calculation of its roll stiffness,
 *    K = G J T^2 / (L_b x_p^2) + k_s d_s^2 T^2 / (2 x_p^2), and roll camber -(x_p - x_b) / x_p;
 *  - the reference CTBA, opposite travel: zero travel gives zero roll torque; left and right
 *    mirror each other; the compliance-matrix roll rate equals the fitted roll stiffness
 *    (within 0.1 % at +-2 mm, within 1 % at +-50 mm); the KPIs change less than 0.1 % when the
 *    input period doubles (quasi-static); parallel travel: wheel rate against the compliance;
 *  - the bump stop stays out of contact inside its clearance and engages beyond it;
 *  - a static-load case on the wheel pads (1000 N lateral at each wheel centre) settles with
 *    the loads, the weights and the support reactions in equilibrium;
 *  - bad hardpoints and tables are rejected with FILE:LINE:COL, in the file they are in. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "check.h"
#include "files.h"
#include "rig_run.h"

#define RIGS CTBARIG_SOURCE_DIR "/rigs/"
#define OPPOSITE RIGS "ctba_opposite_wheel_travel.yaml"
#define PARALLEL RIGS "ctba_parallel_wheel_travel.yaml"

static const double RAD = 180.0 / M_PI;

static char tmp[128];

static void test_simple_hand_calculation(void) {
  RigRun r = rig_run_with(CTBARIG_SOURCE_DIR "/tests/data/ctba/simple.yaml", NULL, 0);
  CHECK(r.ok);
  /* the beam: a 48-sided regular polygon tube of midline diameter 57 mm, 3 mm wall (Bredt) */
  const double n = 48, rad = 28.5e-3, t = 3e-3, G = 210e9 / 2.6;
  const double A = 0.5 * n * rad * rad * sin(2 * M_PI / n), s = 2 * n * rad * sin(M_PI / n);
  const double J = 4 * A * A / (s / t), Lb = 1.1, xp = 0.45, xb = 0.15, T = 1.1, ks = 25e3, ds = 0.53;
  const double K = (G * J * T * T / (Lb * xp * xp) + ks * ds * ds * T * T / (2 * xp * xp)) / RAD; /* N m/deg */
  const double fitted = rig_kpi(&r.kpi, "roll_stiffness_Nm_per_deg");
  const double compliance = rig_kpi(&r.kpi, "roll_rate_compliance_Nm_per_deg");
  printf("simplified CTBA: roll stiffness %.6g N m/deg fitted, %.6g from the compliance, %.6g by hand; "
         "roll camber %.6g deg/deg (hand %.6g)\n",
         fitted, compliance, K, rig_kpi(&r.kpi, "roll_camber_deg_per_deg"), -(xp - xb) / xp);
  CHECK_REL(fitted, K, 2e-3);
  CHECK_REL(compliance, K, 2e-3);
  CHECK_REL(rig_kpi(&r.kpi, "roll_camber_deg_per_deg"), -(xp - xb) / xp, 2e-3);
  channels_free(&r.ch);
}

/* The reference CTBA, opposite travel, its 41 points: rows k and k + 20 have the input u and -u. */
static void test_opposite(void) {
  RigRun r = rig_run_with(OPPOSITE, NULL, 0);
  CHECK(r.ok);
  CHECK(r.ch.rows == 41);
  const double K = rig_kpi(&r.kpi, "roll_stiffness_Nm_per_deg");
  const double Kc = rig_kpi(&r.kpi, "roll_rate_compliance_Nm_per_deg");
  const double p2p = rig_kpi(&r.kpi, "trailing_arm_axial_force_p2p_N");
  const double p2pR = rig_kpi(&r.kpi, "trailing_arm_axial_force_p2p_R_N");
  printf("reference CTBA +-50 mm: roll stiffness %.6g N m/deg, compliance %.6g (%+.3f %%), trailing-arm "
         "force p2p %.6g / %.6g N\n", K, Kc, 100 * (Kc / K - 1), p2p, p2pR);
  CHECK_REL(Kc, K, 1e-2);
  CHECK(K > 500 && K < 2000); /* a compact-car axle with its springs */
  /* zero travel: zero roll torque (against 3.9 kN m at 50 mm) */
  double peak = 0.0, worst_zero = 0.0;
  for (size_t k = 0; k < r.ch.rows; k++) {
    const double M = rig_channel(&r.ch, k, "roll_torque");
    peak = fmax(peak, fabs(M));
    if (fabs(rig_channel(&r.ch, k, "travel_input")) < 1e-12) worst_zero = fmax(worst_zero, fabs(M));
  }
  printf("roll torque at zero travel: %.3g N m (peak %.6g N m)\n", worst_zero, peak);
  CHECK(peak > 3000.0);
  CHECK(worst_zero < 1e-5 * peak);
  /* mirror: the left wheel at +u is the right wheel at -u (the 11-element beam's element frames
   * break the symmetry slightly: 0.1 % of the trailing-arm force's range here, 0.02 % with 26
   * elements; the toe by 0.00022 deg) */
  double d_force = 0, d_toe = 0, d_camber = 0, d_spring = 0, toe_range = 0;
  for (size_t k = 0; k < 20; k++) {
    d_force = fmax(d_force, fabs(rig_channel(&r.ch, k, "trailing_arm_axial_force_L") -
                                 rig_channel(&r.ch, k + 20, "trailing_arm_axial_force_R")));
    d_toe = fmax(d_toe, fabs(rig_channel(&r.ch, k, "toe_L") - rig_channel(&r.ch, k + 20, "toe_R")));
    d_camber = fmax(d_camber, fabs(rig_channel(&r.ch, k, "camber_L") - rig_channel(&r.ch, k + 20, "camber_R")));
    d_spring = fmax(d_spring, fabs(rig_channel(&r.ch, k, "spring_L_force") - rig_channel(&r.ch, k + 20, "spring_R_force")));
    toe_range = fmax(toe_range, fabs(rig_channel(&r.ch, k, "toe_L")));
  }
  printf("mirror: trailing-arm force %.3g N, toe %.3g deg (of %.3g), camber %.3g deg, spring %.3g N apart\n", d_force,
         d_toe * RAD, toe_range * RAD, d_camber * RAD, d_spring);
  CHECK(d_force < 2.5e-3 * p2p);
  CHECK_REL(p2pR, p2p, 2.5e-3);
  CHECK(d_toe < 3e-4 / RAD); /* 0.00022 deg, 0.4 % of the toe range, from the element frames */
  CHECK(d_camber < 1e-4 / RAD);
  CHECK(d_spring < 0.05);
  /* quasi-static when settled in time: the same with the input twice as slow (the static solver
   * has no period) */
  const char *fast[] = {"test.solver=dynamic"}, *slow[] = {"test.solver=dynamic", "test.period=2.0"};
  RigRun f = rig_run_with(OPPOSITE, fast, 1), s = rig_run_with(OPPOSITE, slow, 2);
  CHECK(f.ok && s.ok);
  const char *kpis[] = {"roll_stiffness_Nm_per_deg", "trailing_arm_axial_force_p2p_N", "roll_steer_deg_per_deg",
                        "roll_camber_deg_per_deg", "roll_rate_compliance_Nm_per_deg"};
  for (size_t i = 0; i < sizeof kpis / sizeof kpis[0]; i++) {
    printf("  period 1 s -> 2 s: %s %.7g -> %.7g\n", kpis[i], rig_kpi(&f.kpi, kpis[i]), rig_kpi(&s.kpi, kpis[i]));
    CHECK_REL(rig_kpi(&s.kpi, kpis[i]), rig_kpi(&f.kpi, kpis[i]), 1e-3);
  }
  channels_free(&r.ch);
  channels_free(&f.ch);
  channels_free(&s.ch);
}

/* Small travel: the fitted rates are the tangent the compliance matrix linearises. */
static void test_compliance_small_travel(void) {
  const char *sets[] = {"test.amplitude=2", "test.settle.velocity=0.001", "test.settle.angular_velocity=0.001"};
  RigRun o = rig_run_with(OPPOSITE, sets, 3), p = rig_run_with(PARALLEL, sets, 3);
  CHECK(o.ok && p.ok);
  const double K = rig_kpi(&o.kpi, "roll_stiffness_Nm_per_deg"), Kc = rig_kpi(&o.kpi, "roll_rate_compliance_Nm_per_deg");
  const double k = rig_kpi(&p.kpi, "wheel_rate_N_per_mm"), kc = rig_kpi(&p.kpi, "wheel_rate_compliance_N_per_mm");
  printf("+-2 mm: roll stiffness %.6g vs compliance %.6g N m/deg; wheel rate %.6g vs %.6g N/mm\n", K, Kc, k, kc);
  CHECK_REL(Kc, K, 1e-3);
  CHECK_REL(kc, k, 1e-3);
  channels_free(&o.ch);
  channels_free(&p.ch);
}

/* Parallel travel to +80 mm: the bump stop (60 mm clearance on the damper line) is silent
 * until the line has shortened by 60 mm, then pushes. */
static void test_bump_stop_clearance(void) {
  const char *sets[] = {"test.amplitude=80", "test.points=33"};
  RigRun r = rig_run_with(PARALLEL, sets, 2);
  CHECK(r.ok);
  const double design = rig_channel(&r.ch, 0, "damper_L_length");
  int silent = 0, engaged = 0, wrong = 0;
  for (size_t k = 0; k < r.ch.rows; k++) {
    const double shortening = design - rig_channel(&r.ch, k, "damper_L_length");
    const double F = rig_channel(&r.ch, k, "bump_stop_L_force");
    if (shortening < 0.060) silent++, wrong += F != 0.0;
    else engaged++, wrong += !(F > 0.0);
  }
  printf("bump stop: %d points inside the clearance (force 0), %d beyond it (force > 0), %d wrong\n", silent, engaged,
         wrong);
  CHECK(silent > 10 && engaged > 2 && wrong == 0);
  channels_free(&r.ch);
}

static void test_lateral_load(void) {
  RigRun r = rig_run_with(RIGS "ctba_lateral_load.yaml", NULL, 0);
  CHECK(r.ok);
  const size_t last = r.ch.rows - 1;
  double mass = 0.0; /* the axle's weight from its parts and the beam */
  Model *m = rig_compile(RIGS "ctba_lateral_load.yaml", NULL, 0);
  for (int i = 0; m && i < m->nbody; i++) mass += m->body[model_root(m, i)].fixed ? 0.0 : m->body[i].mass;
  model_free(m);
  const double fy = rig_channel(&r.ch, last, "reaction_fy"), fz = rig_channel(&r.ch, last, "reaction_fz");
  printf("lateral load: reactions %.6g N lateral (loads 2000 N), %.6g N vertical (weight %.6g N); "
         "left centre moved %.5g mm, toe %.4g / %.4g deg\n", fy, fz, mass * 9.81,
         rig_kpi(&r.kpi, "tip_displacement_mm"), rig_channel(&r.ch, last, "toe_L") * RAD,
         rig_channel(&r.ch, last, "toe_R") * RAD);
  CHECK_REL(fy, -2000.0, 1e-6);
  CHECK_REL(fz, mass * 9.81, 1e-6);
  CHECK(rig_kpi(&r.kpi, "tip_displacement_mm") > 0.1);
  channels_free(&r.ch);
}

/* Beyond the bump stop's last row (30 mm into it) the run says the table was extrapolated:
 * in summary.json and on stderr. */
static void test_extrapolation_reported(void) {
  char cmd[1200];
  snprintf(cmd, sizeof cmd, "%s run %s --out %s/x80 --no-compare --set test.amplitude=80 > %s/x80.out 2> %s/x80.err", CTBARIG_BINARY,
           PARALLEL, tmp, tmp, tmp);
  const int status = system(cmd);
  char path[300];
  snprintf(path, sizeof path, "%s/x80/summary.json", tmp);
  char *summary = read_file(path);
  snprintf(path, sizeof path, "%s/x80.err", tmp);
  char *err = read_file(path);
  CHECK(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  CHECK(summary && strstr(summary, "\"table_extrapolated_steps\": {\n    \"axle.bump_stop_L\""));
  CHECK(err && strstr(err, "warning: axle.bump_stop_L: table extrapolated beyond its rows"));
  free(summary);
  free(err);
}

/* The input shapes: a table that is the ramp's triangle gives the ramp's points; the
 * dynamic run at 0.5 Hz fits nearly the quasi-static roll stiffness (the dampers' force is
 * out of phase with the roll angle over a full cycle). */
static void test_inputs(void) {
  const char *ramp[] = {"test.input=ramp", "test.period=4.0"};
  char table[300], dyn[300];
  snprintf(table, sizeof table, "%s/table.yaml", tmp);
  snprintf(dyn, sizeof dyn, "%s/dynamic.yaml", tmp);
  write_file(table, "rig: t\nmodel: !include " RIGS "ctba_reference.yaml\ntest:\n  type: wheel_travel\n  travel: opposite\n"
              "  input: table\n  table: [[0, 0], [1, 50], [3, -50], [4, 0]]\n  step: 0.002\n  gravity: [0, 0, -9810]\n"
              "  settle: {velocity: 0.03, angular_velocity: 0.03, max_time: 2.0}\n");
  write_file(dyn, "rig: d\nmodel: !include " RIGS "ctba_reference.yaml\ntest:\n  type: wheel_travel\n  travel: opposite\n"
            "  amplitude: 50\n  frequency: 0.5\n  output_step: 0.01\n  step: 0.002\n  gravity: [0, 0, -9810]\n"
            "  settle: {velocity: 0.03, angular_velocity: 0.03, max_time: 2.0}\n");
  RigRun q = rig_run_with(OPPOSITE, NULL, 0), r = rig_run_with(OPPOSITE, ramp, 2), t = rig_run_with(table, NULL, 0), d = rig_run_with(dyn, NULL, 0);
  CHECK(q.ok && r.ok && t.ok && d.ok);
  const char *K = "roll_stiffness_Nm_per_deg";
  printf("inputs: roll stiffness sine %.6g, ramp %.6g, table %.6g, dynamic 0.5 Hz %.6g N m/deg (%zu rows)\n",
         rig_kpi(&q.kpi, K), rig_kpi(&r.kpi, K), rig_kpi(&t.kpi, K), rig_kpi(&d.kpi, K), d.ch.rows);
  /* the same points (to rounding), and so the same curve to what the settle test leaves: a
   * point's hold ends when the bodies are slow enough, which rounding can move by a step (the
   * spread of period doubling, 1e-7 of the roll stiffness) */
  CHECK(t.ch.rows == r.ch.rows);
  for (size_t k = 0; k < t.ch.rows && k < r.ch.rows; k++)
    CHECK_NEAR(rig_channel(&t.ch, k, "travel_input"), rig_channel(&r.ch, k, "travel_input"), 1e-9);
  CHECK_REL(rig_kpi(&t.kpi, K), rig_kpi(&r.kpi, K), 1e-6);
  CHECK_REL(rig_kpi(&r.kpi, K), rig_kpi(&q.kpi, K), 5e-3); /* other points on the same curve */
  CHECK_REL(rig_kpi(&d.kpi, K), rig_kpi(&q.kpi, K), 2e-2);
  CHECK(d.ch.rows == 200); /* 2 s at 0.01 s */
  channels_free(&q.ch), channels_free(&r.ch), channels_free(&t.ch), channels_free(&d.ch);
}

/* --- rejections ---------------------------------------------------------------------- */

/* ctba_reference.yaml with `from` replaced by `to`, checked through the opposite-travel rig:
 * exit 2, one line naming ctba_reference.yaml at the edited line, and `msg` in it. */
static const char *rig_file = "rig.yaml"; /* in tmp: the rig that includes the edited reference */

static void rejects_at(const char *from, const char *to, const char *at_line, const char *msg) {
  char *ref = read_file(RIGS "ctba_reference.yaml");
  char *at = strstr(ref, from);
  if (!at) {
    fprintf(stderr, "test bug: '%s' not in ctba_reference.yaml\n", from);
    CHECK(0);
    free(ref);
    return;
  }
  int line = 1;
  const char *mark = at_line ? strstr(ref, at_line) : at;
  for (const char *q = ref; q < mark; q++) line += *q == '\n';
  char path[400], cmd[1200], want[64];
  const size_t n = strlen(ref) + strlen(to) + 1;
  char *edited = malloc(n);
  snprintf(edited, n, "%.*s%s%s", (int)(at - ref), ref, to, at + strlen(from));
  snprintf(path, sizeof path, "%s/ctba_reference.yaml", tmp);
  write_file(path, edited);
  snprintf(cmd, sizeof cmd, "%s check %s/%s > %s/out 2> %s/err", CTBARIG_BINARY, tmp, rig_file, tmp, tmp);
  const int status = system(cmd);
  snprintf(path, sizeof path, "%s/err", tmp);
  char *err = read_file(path);
  snprintf(want, sizeof want, "ctba_reference.yaml:%d:", line);
  const int ok = WIFEXITED(status) && WEXITSTATUS(status) == 2 && err && strstr(err, want) && strstr(err, msg) &&
                 strchr(err, '\n') == err + strlen(err) - 1;
  if (!ok) fprintf(stderr, "edit '%s' -> '%s': want '%s' and '%s', got: %s", from, to, want, msg, err ? err : "");
  CHECK(ok);
  free(err);
  free(edited);
  free(ref);
}

static void rejects(const char *from, const char *to, const char *msg) { rejects_at(from, to, NULL, msg); }

static void test_rejections(void) {
  char cmd[2000];
  snprintf(cmd, sizeof cmd, "mkdir -p %s/models && cp %s %s/rig.yaml && cp %smodels/torsion_beam_profiles.yaml %s/models/",
           tmp, OPPOSITE, tmp, RIGS, tmp);
  CHECK(system(cmd) == 0);
  rejects("spring_upper:       [-80, 580, 230]", "spring_upper:       [-80, 580, -40]", "coincides with spring_lower");
  rejects("trailing_arm_mount: [450, 650, 40]", "trailing_arm_mount: [0, 750, 0]", "a trailing arm of zero length");
  rejects("spring_upper:       [-80, 580, 230]", "spring_upper:       [-80, 580, -140]", "must lie above spring_lower");
  rejects("damper_upper:       [-90, 640, 330]", "damper_upper:       [-90, -640, 330]", "must lie at y > 0");
  rejects("[300, 1000]", "[-300, 1000]", "table x values must increase");
  rejects("force_displacement: [[0, 0], [10, 300], [20, 1000], [30, 3000]]", "force_displacement: [[0, 0]]",
          "at least two rows");
  rejects("[1000, 2000]", "[1000, .nan]", "finite");
  rejects("stiffness: [600, 2500, 2500]", "stiffness: [600, [[0, 0], [1, 2], [1, 3]], 2500]", "table x values must increase");
  rejects("stiffness: 25       # N/mm", "stiffness: -25      # N/mm", "stiffness must be >= 0");
  rejects_at("preload: 3000", "free_length: 300\n    preload: 3000", "stiffness: 25", "either 'preload'");
  rejects("trailing_arm: {mass: 5.0,", "trailing_arm: {mass: 0,", "mass must be > 0");
  /* a wheel too light to spin on its bearing: Bullet would hold it still (when the rig settles in
   * time; the static solver does not use the masses: a warning) */
  char *rig = read_file(OPPOSITE), *at = rig ? strstr(rig, "  type: wheel_travel\n") : NULL;
  CHECK(at != NULL);
  if (at) {
    char path[300], *dyn = malloc(strlen(rig) + 64), *compare;
    const size_t head = (size_t)(at - rig) + strlen("  type: wheel_travel\n");
    sprintf(dyn, "%.*s  solver: dynamic\n%s", (int)head, rig, rig + head);
    compare = strstr(dyn, "\ncompare:"); /* its reference paths are relative to rigs/ */
    if (compare) compare[1] = '\0';
    snprintf(path, sizeof path, "%s/dynamic.yaml", tmp);
    write_file(path, dyn);
    rig_file = "dynamic.yaml";
    rejects("inertia: [8.0e5, 1.4e6, 8.0e5]", "inertia: [8.0e-13, 1.4e-12, 8.0e-13]",
            "axle.wheel_L, about its revolute joint: inertia 1.4e-12 kg mm^2 (about the axis) is below 1e-09 kg mm^2");
    rig_file = "rig.yaml";
    /* the same with the static solver: accepted, with the warning at the same place */
    char *ref = read_file(RIGS "ctba_reference.yaml"), *w = ref ? strstr(ref, "inertia: [8.0e5, 1.4e6, 8.0e5]") : NULL;
    CHECK(w != NULL);
    if (w) {
      int line = 1;
      for (const char *q = ref; q < w; q++) line += *q == '\n';
      memcpy(w, "inertia: [8e-13,1.4e-12,8e-13] ", strlen("inertia: [8.0e5, 1.4e6, 8.0e5]")); /* as long */
      snprintf(path, sizeof path, "%s/ctba_reference.yaml", tmp);
      write_file(path, ref);
      memcpy(dyn, rig, strlen(rig) + 1);
      compare = strstr(dyn, "\ncompare:");
      if (compare) compare[1] = '\0';
      snprintf(path, sizeof path, "%s/static.yaml", tmp);
      write_file(path, dyn);
      char cmd[1200], want[64];
      snprintf(cmd, sizeof cmd, "%s check %s/static.yaml > %s/out 2> %s/err", CTBARIG_BINARY, tmp, tmp, tmp);
      const int status = system(cmd);
      snprintf(path, sizeof path, "%s/err", tmp);
      char *err = read_file(path);
      snprintf(want, sizeof want, "ctba_reference.yaml:%d:", line);
      CHECK(WIFEXITED(status) && WEXITSTATUS(status) == 0);
      CHECK_STR_CONTAINS(err, want);
      CHECK_STR_CONTAINS(err, ": warning: axle.wheel_L, about its revolute joint: inertia 1.4e-12 kg mm^2");
      free(err);
    }
    free(ref);
    free(dyn);
  }
  free(rig);
}

int main(void) {
  snprintf(tmp, sizeof tmp, "/tmp/ctbarig_test_ctba_%d", (int)getpid());
  char cmd[300];
  snprintf(cmd, sizeof cmd, "mkdir -p %s", tmp);
  CHECK(system(cmd) == 0);
  test_simple_hand_calculation();
  test_opposite();
  test_compliance_small_travel();
  test_bump_stop_clearance();
  test_lateral_load();
  test_inputs();
  test_extrapolation_reported();
  test_rejections();
  snprintf(cmd, sizeof cmd, "rm -rf %s", tmp);
  CHECK(system(cmd) == 0);
  return check_report("test_ctba");
}
