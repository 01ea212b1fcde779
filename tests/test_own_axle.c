/* test_own_axle.c: what a user's own axle brings to the CTBA template (issue 13):
 *  - static toe and camber per side: the design position's channels give them to 1e-6 deg;
 *  - a pivot bush from an Adams .bus property file gives the same channels, bit for bit, as the
 *    same bush written inline (tables of the same rows), and so do .spr/.dpr/.bum files of the
 *    spring, damper and bump stop; the bush's SI twin in m, kN, rad within 1e-6 of each
 *    channel's range (its laws differ by rounding, which moves the settled state a little);
 *  - geometry typed in metres, a wheel centre inside the beam and a property file next to inline
 *    values are refused with FILE:LINE:COL and the hint "(rig files are in mm)". */
#include <math.h>
#include <stdlib.h>
#include <unistd.h>

#include "check.h"
#include "files.h"
#include "rig_run.h"

#define OPPOSITE CTBARIG_SOURCE_DIR "/rigs/ctba_opposite_wheel_travel.yaml"

static char tmp[256];


/* Without gravity, preload and travel the design position is the written geometry: the
 * channels' toe and camber are the static alignment. */
static void test_alignment(void) {
  static const char *const sets[] = {"model.ctba.alignment={toe: [0.2, 0.35], camber: [-1.5, -1.25]}",
                                     "test.gravity=[0,0,0]", "model.ctba.spring.preload=0", "test.points=5",
                                     "test.amplitude=0.001"};
  RigRun r = rig_run_with(OPPOSITE, sets, 5);
  CHECK(r.ok);
  const double R = 180.0 / M_PI;
  const double want[4] = {0.2, 0.35, -1.5, -1.25};
  static const char *const names[4] = {"toe_L", "toe_R", "camber_L", "camber_R"};
  for (int k = 0; k < 4; k++) {
    const double got = R * rig_channel(&r.ch, 0, names[k]);
    printf("static alignment: %s = %.9f deg (written %.2f)\n", names[k], got, want[k]);
    CHECK_NEAR(got, want[k], 1e-6);
  }
  channels_free(&r.ch);
}

/* Two runs must give the same channels: exactly (`tol` 0) or within tol of each channel's range. */
static void expect_same_channels(const RigRun *a, const RigRun *b, double tol, const char *what) {
  CHECK(a->ok && b->ok && a->ch.rows == b->ch.rows && a->ch.nchan == b->ch.nchan);
  if (!a->ok || !b->ok || a->ch.rows != b->ch.rows || a->ch.nchan != b->ch.nchan) return;
  double worst = 0.0;
  for (int c = 0; c < a->ch.nchan; c++) {
    double lo = INFINITY, hi = -INFINITY, d = 0.0;
    for (size_t r = 0; r < a->ch.rows; r++) {
      const double x = a->ch.data[r * (size_t)a->ch.nchan + (size_t)c], y = b->ch.data[r * (size_t)b->ch.nchan + (size_t)c];
      lo = fmin(lo, x), hi = fmax(hi, x), d = fmax(d, fabs(x - y));
    }
    const double rel = hi > lo ? d / (hi - lo) : d;
    worst = fmax(worst, rel);
  }
  printf("%s: largest channel difference %.3g of its range\n", what, worst);
  CHECK(worst <= tol);
}

static void test_property_files(void) {
  static const char *const inline_bush[] = {
      "model.ctba.pivot_bush={x_axis: [0, 1, 0], z_axis: [0, 0, 1], "
      "stiffness: [[[-10, -6000], [0, 0], [10, 6000]], [[-10, -25000], [0, 0], [10, 25000]], "
      "[[-10, -25000], [0, 0], [10, 25000]]], "
      "rotational_stiffness: [[[-10, -100000], [0, 0], [10, 100000]], [[-10, -2000000], [0, 0], [10, 2000000]], "
      "[[-10, -2000000], [0, 0], [10, 2000000]]], damping: [1.0, 1.0, 1.0], rotational_damping: [20, 200, 200]}"};
  static const char *const file_bush[] = {
      "model.ctba.pivot_bush={x_axis: [0, 1, 0], z_axis: [0, 0, 1], "
      "property_file: ../assets/properties/reference_pivot.bus}"};
  static const char *const si_bush[] = {
      "model.ctba.pivot_bush={x_axis: [0, 1, 0], z_axis: [0, 0, 1], "
      "property_file: ../assets/properties/reference_pivot_si.bus}"};
  RigRun a = rig_run_with(OPPOSITE, inline_bush, 1), b = rig_run_with(OPPOSITE, file_bush, 1), c = rig_run_with(OPPOSITE, si_bush, 1);
  expect_same_channels(&a, &b, 0.0, "pivot bush inline vs reference_pivot.bus");
  /* the SI twin's laws equal the others to rounding (test_propfile); rounding moves where the
   * dynamic settle stops by much less than its 0.01 mm/s test, not by nothing */
  expect_same_channels(&a, &c, 1e-6, "pivot bush inline vs reference_pivot_si.bus (m, kN, rad)");
  channels_free(&a.ch), channels_free(&b.ch), channels_free(&c.ch);

  /* spring, damper and bump stop of the reference rig, inline and as property files */
  char spr[400], dpr[400], bum[400];
  snprintf(spr, sizeof spr, "%s/s.spr", tmp);
  snprintf(dpr, sizeof dpr, "%s/d.dpr", tmp);
  snprintf(bum, sizeof bum, "%s/b.bum", tmp);
  static const char *const head = "[MDI_HEADER]\n FILE_TYPE = '%s'\n FILE_VERSION = 4.0\n FILE_FORMAT = 'ASCII'\n"
                                  "[UNITS]\n LENGTH = 'mm'\n FORCE = 'newton'\n ANGLE = 'deg'\n MASS = 'kg'\n"
                                  " TIME = 'second'\n";
  char text[2000];
  snprintf(text, sizeof text, head, "spr");
  strcat(text, "[SPRING_DATA]\n FREE_LENGTH = 400.0\n[CURVE]\n{disp force}\n -100 -2500\n 0 0\n 100 2500\n 200 5000\n");
  write_file(spr, text);
  snprintf(text, sizeof text, head, "dpr");
  strcat(text, "[CURVE]\n{vel force}\n -1000 -1000\n 0 0\n 1000 2000\n");
  write_file(dpr, text);
  snprintf(text, sizeof text, head, "bum");
  strcat(text, "[CURVE]\n{disp force}\n 0 0\n 10 300\n 20 1000\n 30 3000\n");
  write_file(bum, text);
  char s1[600], s2[600], s3[600];
  snprintf(s1, sizeof s1, "model.ctba.spring={property_file: %s}", spr);
  snprintf(s2, sizeof s2, "model.ctba.damper={property_file: %s}", dpr);
  snprintf(s3, sizeof s3, "model.ctba.bump_stop={clearance: 60, property_file: %s}", bum);
  static const char *const inline_rest[] = {
      "model.ctba.spring={stiffness: [[-100, -2500], [0, 0], [100, 2500], [200, 5000]], free_length: 400}",
      "model.ctba.damper={force_velocity: [[-1000, -1000], [0, 0], [1000, 2000]]}",
      "model.ctba.bump_stop={clearance: 60, force_displacement: [[0, 0], [10, 300], [20, 1000], [30, 3000]]}"};
  const char *const file_rest[] = {s1, s2, s3};
  RigRun d = rig_run_with(OPPOSITE, inline_rest, 3), e = rig_run_with(OPPOSITE, file_rest, 3);
  expect_same_channels(&d, &e, 0.0, "spring, damper, bump stop inline vs .spr, .dpr, .bum");
  channels_free(&d.ch), channels_free(&e.ch);
}

/* `ctbarig check` with one override must fail with exit 2 and `want` in its one line. */
static void expect_check_error(const char *set, const char *want) {
  char cmd[2000], errp[400];
  snprintf(errp, sizeof errp, "%s/err", tmp);
  snprintf(cmd, sizeof cmd, "%s check %s --set '%s' >/dev/null 2>%s", CTBARIG_BINARY, OPPOSITE, set, errp);
  const int st = system(cmd);
  char *err = read_file(errp);
  const int ok = WIFEXITED(st) && WEXITSTATUS(st) == 2 && err && strstr(err, want) && strchr(err, '\n') == strrchr(err, '\n');
  if (!ok) fprintf(stderr, "--set %s: want exit 2 and '%s', got: %s\n", set, want, err ? err : "");
  CHECK(ok);
  free(err);
}

static void test_sanity_hints(void) {
  /* the reference axle typed in metres: track 1.5, arm 0.45 */
  expect_check_error("model.ctba.hardpoints={wheel_centre: [0, 0.75, 0], trailing_arm_mount: [0.45, 0.65, 0.04], "
                     "torsion_beam_mount: [0.15, 0.55, 0], spring_lower: [-0.08, 0.58, -0.04], spring_upper: [-0.08, "
                     "0.58, 0.23], damper_lower: [-0.12, 0.66, -0.08], damper_upper: [-0.09, 0.64, 0.33]}",
                     "a track of 1.5 mm: no passenger car is narrower than 800 mm (rig files are in mm)");
  expect_check_error("model.ctba.hardpoints.trailing_arm_mount=[40, 740, 10]",
                     "a trailing arm of 42.43 mm from pivot to wheel centre: no CTBA has one under 100 mm (rig files are "
                     "in mm)");
  expect_check_error("model.ctba.hardpoints.torsion_beam_mount=[150, 800, 0]",
                     "the wheel centre (left side) lies inboard of the torsion beam's mount: inside the beam (rig files "
                     "are in mm)");
  expect_check_error("model.ctba.hardpoints.damper_lower=[-90, 640, 330]",
                     "damper_upper coincides with damper_lower (less than 1 mm apart; rig files are in mm)");
  expect_check_error("model.ctba.pivot_bush.property_file=../assets/properties/reference_pivot.bus",
                     "give either a property_file or the values inline, not both");
  expect_check_error("model.ctba.alignment={toe: 12}", "static toe of 12 deg: give degrees within +-5");
  expect_check_error("model.ctba.spring={property_file: ../assets/properties/reference_pivot.bus}",
                     "reference_pivot.bus:3:19: FILE_TYPE is 'bus': a .spr property file is wanted here");
}

/* Least-squares slope of channel y over channel x (pairs: left and right averaged). */
static double slope_lr(const Channels *ch, const char *xl, const char *xr, const char *yl, const char *yr) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = (double)ch->rows;
  for (size_t r = 0; r < ch->rows; r++) {
    const double x = 0.5 * (rig_channel(ch, r, xl) + rig_channel(ch, r, xr));
    const double y = 0.5 * (rig_channel(ch, r, yl) + rig_channel(ch, r, yr));
    sx += x, sy += y, sxx += x * x, sxy += x * y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

/* A tyre: the pads hold its contact patch, so the pads' travel is the wheel centre's plus the
 * tyre's deflection: without gravity and preload (the patch right below the centre) and over
 * +-1 mm, the ride rate is the wheel rate in series with the tyre, 1/k_ride = 1/k_wheel + 1/k_t. */
static void test_tyre(void) {
  static const char *const sets[] = {"model.ctba.tyre={radius: 300, vertical_stiffness: 250}", "test.amplitude=1",
                                     "test.travel=parallel", "test.gravity=[0,0,0]", "model.ctba.spring.preload=0"};
  Model *m = rig_compile(OPPOSITE, sets, 5);
  CHECK(m != NULL);
  if (!m) return;
  const int patch = m->wheel[0].patch_point, pad = m->wheel[0].pad_point;
  CHECK(patch >= 0 && pad >= 0 && m->actuator[0].point == pad);
  CHECK_NEAR(m->point[m->wheel[0].centre].world0[2] - m->point[patch].world0[2], 0.3, 1e-12); /* 300 mm below */
  Channels ch;
  KpiSet kpi = {0};
  ScenarioResult res;
  CHECK(rig_run(m, &ch, &kpi, &res));
  const double wheel = slope_lr(&ch, "wheel_centre_z_L", "wheel_centre_z_R", "actuator_force_L", "actuator_force_R");
  const double ride = slope_lr(&ch, "travel_input", "travel_input", "actuator_force_L", "actuator_force_R");
  const double series = 1.0 / (1.0 / wheel + 1.0 / 250e3);
  printf("tyre: wheel rate %.6g N/mm (compliance matrix %.6g), ride rate %.6g N/mm, series formula %.6g N/mm (%+.2e)\n",
         wheel * 1e-3, rig_kpi(&kpi, "wheel_rate_compliance_N_per_mm"), ride * 1e-3, series * 1e-3, ride / series - 1);
  CHECK_REL(ride, series, 1e-3);
  CHECK_REL(wheel * 1e-3, rig_kpi(&kpi, "wheel_rate_compliance_N_per_mm"), 1e-3);
  printf("tyre: ride rate KPI %.6g, its series check %.6g, the matrix's %.6g N/mm\n", rig_kpi(&kpi, "ride_rate_N_per_mm"),
         rig_kpi(&kpi, "ride_rate_series_N_per_mm"), rig_kpi(&kpi, "ride_rate_compliance_N_per_mm"));
  CHECK_REL(rig_kpi(&kpi, "ride_rate_series_N_per_mm"), series * 1e-3, 1e-9);
  CHECK_REL(rig_kpi(&kpi, "ride_rate_compliance_N_per_mm"), series * 1e-3, 1e-3);
  channels_free(&ch);
  model_free(m);
}

#define SIMPLE CTBARIG_SOURCE_DIR "/tests/data/ctba/simple.yaml"

/* The K&C metrics on the simplified CTBA (pivot, beam end and wheel centre of each arm in one
 * horizontal plane, spherical pivots, no gravity), whose answers are geometry:
 *  - in roll each arm turns about its pivot and the knuckle rolls by the roll camber
 *    -(x_p - x_b)/x_p, which moves a patch R below the centre sideways by R (x_p - x_b)/x_p per
 *    radian: the kinematic roll centre is h = R (x_p - x_b) / x_p above the ground;
 *  - in parallel travel the arms turn about the pivots: the side-view swing arm of the patch is
 *    the line patch -> pivot, tan(theta) = R / x_p; anti-lift = 100 share tan(theta) L / h_cg;
 *    the wheel centre moves straight up (recession 0, anti-squat 0). */
static void test_kc_metrics_closed_form(void) {
  const double R = 0.3, xp = 0.45, xb = 0.15, L = 2.55, h = 0.54, share = 0.3;
  static const char *const roll_sets[] = {"model.ctba.tyre={radius: 300, vertical_stiffness: 250}", "test.amplitude=1"};
  RigRun r = rig_run_with(SIMPLE, roll_sets, 2);
  CHECK(r.ok);
  const double rc = rig_kpi(&r.kpi, "roll_centre_height_kinematic_mm");
  printf("roll centre, kinematic: %.6g mm, closed form R (x_p - x_b) / x_p = %.6g mm\n", rc, 1e3 * R * (xp - xb) / xp);
  CHECK_REL(rc, 1e3 * R * (xp - xb) / xp, 2e-3);
  const double rc_matrix = rig_kpi(&r.kpi, "roll_centre_height_kinematic_compliance_mm");
  printf("roll centre, kinematic from the matrix (reciprocity with the force-based one): %.6g mm\n", rc_matrix);
  CHECK_REL(rc_matrix, 1e3 * R * (xp - xb) / xp, 2e-3);
  channels_free(&r.ch);
  static const char *const ride_sets[] = {"model.ctba.tyre={radius: 300, vertical_stiffness: 250}", "test.amplitude=1",
                                          "test.travel=parallel",
                                          "vehicle={wheelbase: 2550, cg_height: 540, rear_brake_share: 0.3}"};
  r = rig_run_with(SIMPLE, ride_sets, 4);
  CHECK(r.ok);
  const KpiSet *kpi = &r.kpi;
  const double al = rig_kpi(kpi, "anti_lift_pct"), want = 100 * share * (R / xp) * L / h;
  printf("anti-lift: %.6g %%, side-view swing arm 100 share (R / x_p) L / h = %.6g %%; anti-squat %.3g %%, recession %.3g mm/mm\n",
         al, want, rig_kpi(kpi, "anti_squat_pct"), rig_kpi(kpi, "wheel_recession_mm_per_mm"));
  CHECK_REL(al, want, 2e-3);
  CHECK_NEAR(rig_kpi(kpi, "anti_squat_pct"), 0.0, 0.05);
  CHECK_NEAR(rig_kpi(kpi, "wheel_recession_mm_per_mm"), 0.0, 1e-4);
  channels_free(&r.ch);
}

/* The force-based roll centre on the simplified CTBA with tyres: lateral forces F at both
 * patches, the pads holding their height. The roll moment 2 F h_k of the forces about the
 * kinematic roll centre (h_k = R (x_p - x_b) / x_p, test_kc_metrics_closed_form) rolls the axle
 * against the suspension's K_s (test_ctba's hand formula) and the tyres' K_t = k_t T^2 / 2 in
 * parallel; the pads see the tyres' share: h_force = h_k K_t / (K_s + K_t). */
static void test_force_roll_centre(void) {
  static const char *const sets[] = {
      "model.ctba.tyre={radius: 300, vertical_stiffness: 250}",
      "test={type: static_load, step: 0.002, ramp: 0.1, max_time: 3.0, settle: {velocity: 0.01, angular_velocity: "
      "0.01, steps: 5}, loads: [{point: axle.contact_patch_L, force: [0, 100, 0]}, {point: axle.contact_patch_R, "
      "force: [0, 100, 0]}]}"};
  RigRun r = rig_run_with(SIMPLE, sets, 2);
  static const char *const roll[] = {"model.ctba.tyre={radius: 300, vertical_stiffness: 250}", "test.amplitude=1"};
  RigRun o = rig_run_with(SIMPLE, roll, 2);
  CHECK(r.ok && o.ok);
  const double n = 48, rad = 28.5e-3, t = 3e-3, G = 210e9 / 2.6;
  const double Ap = 0.5 * n * rad * rad * sin(2 * M_PI / n), s = 2 * n * rad * sin(M_PI / n), J = 4 * Ap * Ap / (s / t);
  const double Lb = 1.1, xp = 0.45, xb = 0.15, T = 1.1, ks = 25e3, ds = 0.53, R = 0.3, kt = 250e3;
  const double Ks = G * J * T * T / (Lb * xp * xp) + ks * ds * ds * T * T / (2 * xp * xp), Kt = kt * T * T / 2;
  const double hk = R * (xp - xb) / xp, want = 1e3 * hk * Kt / (Ks + Kt);
  const double got = rig_kpi(&r.kpi, "roll_centre_height_force_mm");
  const double matrix = rig_kpi(&o.kpi, "roll_centre_height_force_compliance_mm");
  printf("roll centre, force-based: lateral test %.6g mm, matrix %.6g mm, closed form h_k K_t / (K_s + K_t) = %.6g mm "
         "(%+.3f %%, %+.3f %%); kinematic %.6g mm\n", got, matrix, want, 100 * (got / want - 1),
         100 * (matrix / want - 1), rig_kpi(&o.kpi, "roll_centre_height_kinematic_mm"));
  CHECK_REL(got, want, 3e-3);
  CHECK_REL(matrix, want, 3e-3);
  channels_free(&r.ch), channels_free(&o.ch);
}

/* Single-wheel travel of a linear axle is half parallel and half opposite travel: the moving
 * wheel's rate is (k_parallel + k_opposite) / 2 and the other pad's load changes by
 * (k_parallel - k_opposite) / 2 per mm, k_opposite = 2 K_roll / T^2 per wheel; both rates from
 * the 12 x 12 compliance matrix of the same run (an independent linearisation). */
static void test_single_wheel(void) {
  static const char *const sets[] = {"test.travel=single"};
  RigRun r = rig_run_with(SIMPLE, sets, 1);
  CHECK(r.ok);
  const KpiSet *kpi = &r.kpi;
  const double T = 1.1, K_roll = rig_kpi(kpi, "roll_rate_compliance_Nm_per_deg") * 180.0 / M_PI; /* N m/rad */
  const double k_par = rig_kpi(kpi, "wheel_rate_compliance_N_per_mm"), k_opp = 2.0 * K_roll / (T * T) * 1e-3;
  const double rate = rig_kpi(kpi, "single_wheel_rate_N_per_mm"), coupling = rig_kpi(kpi, "single_wheel_coupling_N_per_mm");
  printf("single wheel: rate %.6g N/mm (superposition %.6g), coupling %.6g N/mm (superposition %.6g)\n", rate,
         0.5 * (k_par + k_opp), coupling, 0.5 * (k_par - k_opp));
  CHECK_REL(rate, 0.5 * (k_par + k_opp), 1e-3);
  CHECK_REL(coupling, 0.5 * (k_par - k_opp), 1e-3);
  /* the matrix's own single-wheel KPIs: the same superposition exactly (no tyre: P = C_zz^-1) */
  CHECK_REL(rig_kpi(kpi, "single_wheel_rate_compliance_N_per_mm"), 0.5 * (k_par + k_opp), 1e-9);
  CHECK_REL(rig_kpi(kpi, "single_wheel_coupling_compliance_N_per_mm"), 0.5 * (k_par - k_opp), 1e-9);
  channels_free(&r.ch);
}

/* Roll at constant axle load on the simplified CTBA with its right spring moved forward (d_R =
 * 300 mm from the pivot, the left's d_L = 530 mm), so that the sides' wheel rates differ and
 * opposite travel changes the axle load to first order. Per side the wheel rate is
 * k_w = k_s (d / x_p)^2, the beam couples the sides by k_b = G J / (L_b x_p^2) on z_L - z_R; with
 * F_L + F_R held the wheels' forces are (f, -f), and
 *   K_constant_load = T^2 (k_b + k_L k_R / (k_L + k_R)),  K_opposite = T^2 (k_L + k_R + 4 k_b) / 4. */
static void test_roll_constant_load(void) {
  static const char *const roll[] = {"model.ctba.right_hardpoints={spring_lower: [150, -550, -40], spring_upper: [150, -550, 230]}",
                                     "test.travel=roll", "test.amplitude=0.5"};
  static const char *const opp[] = {"model.ctba.right_hardpoints={spring_lower: [150, -550, -40], spring_upper: [150, -550, 230]}",
                                    "test.amplitude=4.799777"}; /* T/2 tan(0.5 deg), mm */
  RigRun r = rig_run_with(SIMPLE, roll, 3), o = rig_run_with(SIMPLE, opp, 2);
  CHECK(r.ok && o.ok);
  const double n = 48, rad = 28.5e-3, t = 3e-3, G = 210e9 / 2.6;
  const double Ap = 0.5 * n * rad * rad * sin(2 * M_PI / n), s = 2 * n * rad * sin(M_PI / n), J = 4 * Ap * Ap / (s / t);
  const double Lb = 1.1, xp = 0.45, T = 1.1, ks = 25e3, dl = 0.53, dr = 0.30, D = M_PI / 180.0;
  const double kb = G * J / (Lb * xp * xp), kl = ks * dl * dl / (xp * xp), kr = ks * dr * dr / (xp * xp);
  const double K_cl = T * T * (kb + kl * kr / (kl + kr)) * D, K_opp = T * T * (kl + kr + 4 * kb) / 4 * D; /* N m/deg */
  const double got = rig_kpi(&r.kpi, "roll_stiffness_constant_load_Nm_per_deg");
  const double got_opp = rig_kpi(&o.kpi, "roll_stiffness_Nm_per_deg");
  const double matrix = rig_kpi(&r.kpi, "roll_rate_compliance_Nm_per_deg");
  /* opposite travel +-u changes F_L + F_R by (k_L - k_R) u: peak to peak 2 (k_L - k_R) A */
  double lo = INFINITY, hi = -INFINITY;
  for (size_t k = 0; o.ok && k < o.ch.rows; k++) {
    const double sum = rig_channel(&o.ch, k, "actuator_force_L") + rig_channel(&o.ch, k, "actuator_force_R");
    lo = fmin(lo, sum), hi = fmax(hi, sum);
  }
  const double A = 0.5 * T * tan(0.5 * D);
  double load_lo = INFINITY, load_hi = -INFINITY; /* the roll's axle load, held */
  for (size_t k = 0; r.ok && k < r.ch.rows; k++)
    load_lo = fmin(load_lo, rig_channel(&r.ch, k, "axle_load")), load_hi = fmax(load_hi, rig_channel(&r.ch, k, "axle_load"));
  printf("roll at constant load: %.6g N m/deg (hand %.6g, %+.3f %%; matrix T^2/(C33-C39-C93+C99) %.6g, %+.3f %%), "
         "axle load p2p %.3g N, heave p2p %.4g mm; opposite travel %.6g N m/deg (hand %.6g, %+.3f %%), axle load p2p "
         "%.5g N (hand 2 (k_L - k_R) A = %.5g N)\n",
         got, K_cl, 100 * (got / K_cl - 1), matrix, 100 * (matrix / K_cl - 1), load_hi - load_lo, rig_kpi(&r.kpi, "pad_heave_p2p_mm"), got_opp, K_opp, 100 * (got_opp / K_opp - 1), hi - lo, 2 * (kl - kr) * A);
  CHECK_REL(got, K_cl, 2e-3);
  CHECK_REL(matrix, K_cl, 2e-3);
  CHECK_REL(got_opp, K_opp, 2e-3);
  CHECK_REL(hi - lo, 2 * (kl - kr) * A, 2e-3);
  CHECK(load_hi - load_lo < 0.05);
  channels_free(&r.ch), channels_free(&o.ch);
}

#define COMPACT(r) CTBARIG_SOURCE_DIR "/rigs/compact_" r ".yaml"

/* `ctbarig check RIG --set test.file=PATH` (input: file) must fail with exit 2 and `want` (with
 * the file's FILE:LINE:COL) in its one line. */
static void expect_cases_error(const char *csv, const char *want) {
  char path[300], set[700], cmd[2000], errp[300];
  snprintf(path, sizeof path, "%s/cases.csv", tmp);
  write_file(path, csv);
  snprintf(set, sizeof set, "test={type: wheel_travel, travel: opposite, input: file, file: %s, step: 0.002, "
           "settle: {velocity: 0.01, angular_velocity: 0.01, max_time: 2}}", path);
  snprintf(errp, sizeof errp, "%s/err", tmp);
  snprintf(cmd, sizeof cmd, "%s check %s --set '%s' >/dev/null 2>%s", CTBARIG_BINARY, SIMPLE, set, errp);
  const int st = system(cmd);
  char *err = read_file(errp);
  char whole[1000];
  snprintf(whole, sizeof whole, "%s:%s", path, want);
  const int ok = WIFEXITED(st) && WEXITSTATUS(st) == 2 && err && strstr(err, whole) && strchr(err, '\n') == strrchr(err, '\n');
  if (!ok) fprintf(stderr, "load cases: want exit 2 and '%s', got: %s\n", whole, err ? err : "");
  CHECK(ok);
  free(err);
}

/* Load cases from a CSV file: the same points as an inline table give the same channels bit for
 * bit; a case's patch forces give the state of the static-load rig under the same loads; and
 * every rejection class of a load-case file is FILE:LINE:COL. */
#define TRAVEL_TEST "type: wheel_travel, travel: opposite, step: 0.002, gravity: [0, 0, -9810], " \
                    "settle: {velocity: 0.01, angular_velocity: 0.01, steps: 5, max_time: 2.0}"

static void test_load_cases(void) {
  char path[300], set[700];
  snprintf(path, sizeof path, "%s/opposite.csv", tmp);
  write_file(path, "# opposite travel, 5 points\npad_z_L [mm], pad_z_R [mm]\n0,0\n10,-10\n0,0\n-10,10\n0,0\n");
  snprintf(set, sizeof set, "test={" TRAVEL_TEST ", input: file, file: %s}", path);
  static const char *const table[] = {"test={" TRAVEL_TEST ", input: table, points: 5, "
                                      "table: [[0, 0], [0.25, 10], [0.5, 0], [0.75, -10], [1, 0]]}"};
  const char *const file[] = {set};
  RigRun a = rig_run_with(COMPACT("opposite_wheel_travel"), table, 1);
  RigRun b = rig_run_with(COMPACT("opposite_wheel_travel"), file, 1);
  expect_same_channels(&a, &b, 0.0, "opposite travel: inline table vs load-case file");
  channels_free(&a.ch), channels_free(&b.ch);

  /* 1 kN lateral at each patch, pads at the design height: the static-load rig's state */
  snprintf(path, sizeof path, "%s/lateral.csv", tmp);
  write_file(path, "pad_z_L [mm],pad_z_R [mm],patch_force_y_L [kN],patch_force_y_R [N]\n0,0,0,0\n0,0,1,1000\n");
  snprintf(set, sizeof set, "test={" TRAVEL_TEST ", input: file, file: %s}", path);
  RigRun c = rig_run_with(COMPACT("opposite_wheel_travel"), file, 1), d = rig_run_with(COMPACT("lateral_load"), NULL, 0);
  CHECK(c.ok && d.ok);
  if (c.ok && d.ok) {
    static const char *const names[] = {"toe_L", "toe_R", "camber_L", "camber_R", "actuator_force_L", "contact_patch_y_L"};
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
      const double x = rig_channel(&c.ch, 1, names[i]), y = rig_channel(&d.ch, d.ch.rows - 1, names[i]);
      printf("load case 1 kN lateral vs compact_lateral_load: %-18s %.9g vs %.9g\n", names[i], x, y);
      CHECK_REL(x, y, 1e-6);
    }
  }
  channels_free(&c.ch), channels_free(&d.ch);

  expect_cases_error("pad_z_L [mm],pad_z_R\n0,0\n1,1\n", "1:14: column pad_z_R has no unit");
  expect_cases_error("# c\npad_z_L [mm], pad_z_R [s]\n0,0\n1,1\n", "2:15: column pad_z_R is in 's': want a length");
  expect_cases_error("pad_z_L [mm];pad_z_R [furlong]\n0;0\n1;1\n", "1:14: column pad_z_R is in 'furlong': want a length");
  expect_cases_error("pad_z_L [mm],pad_z_R [mm],force_y [N]\n0,0,0\n", "1:27: unknown column 'force_y'");
  expect_cases_error("pad_z_L [mm],pad_z_R [mm],patch_force_y_L [N]\n0,0,0\n1,1,1\n",
                     "1:27: a patch force needs a contact patch");
  expect_cases_error("pad_z_L [mm],pad_z_R [mm]\n0,0\n1,x\n", "3:3: expected a finite decimal number");
  expect_cases_error("pad_z_L [mm],pad_z_R [mm]\n0,0\n1\n", "3:2: row has 1 values, the header 2 columns");
  expect_cases_error("pad_z_L [mm]\n0\n1\n", "1:1: a load-case file needs the columns pad_z_L [mm] and pad_z_R [mm]");
  expect_cases_error("pad_z_L [mm],pad_z_R [mm]\n0,0\n", "2:1: a load-case file needs at least 2 rows");
  expect_cases_error("pad_z_L [mm],moment_z_L [N]\n0,0\n1,1\n", "1:14: column moment_z_L is in 'N': want a moment");
}

/* The left wheel's response at the last row of a static-load run of `rig` without gravity and
 * preload (the design position is then the unloaded equilibrium): the loaded point's x and y
 * (m) and the toe and camber changes from toe0, camber0 (rad). */
typedef struct {
  double dx, dy, toe, camber;
  double roll_centre; /* mm, the lateral test's force-based roll centre (NAN for the others) */
} Response;

static Response static_response(const char *rig, double toe0, double camber0) {
  /* the linear beam law: with the large-twist terms (Wagner's M beta) 1 kN is not in the linear
   * range of the unloaded linearisation (camber -1.3 %, opposite toe -1.7 %; at 100 N a tenth) */
  static const char *const sets[] = {"test.gravity=[0,0,0]", "model.ctba.spring.preload=0",
                                     "model.ctba.torsion_beam.large_twist=false"};
  RigRun run = rig_run_with(rig, sets, 3);
  Response r = {NAN, NAN, NAN, NAN, NAN};
  CHECK(run.ok);
  if (run.ok) {
    const size_t last = run.ch.rows - 1;
    r.dx = rig_channel(&run.ch, last, "tip_dx"), r.dy = rig_channel(&run.ch, last, "tip_dy");
    r.toe = rig_channel(&run.ch, last, "toe_L") - toe0, r.camber = rig_channel(&run.ch, last, "camber_L") - camber0;
    r.roll_centre = rig_kpi(&run.kpi, "roll_centre_height_force_mm");
  }
  channels_free(&run.ch);
  return r;
}

/* Every compliance KPI of the 12 x 12 matrix (pads held through the tyres, loads at the
 * patches) against the force test that measures it, on the compact axle (static toe and camber,
 * tyres) without gravity and preload: the same model two independent ways, a linearisation and
 * a loaded static equilibrium. */
static void test_compliance_agreement(void) {
  static const char *const sets[] = {"test.gravity=[0,0,0]", "model.ctba.spring.preload=0", "test.amplitude=1"};
  RigRun travel = rig_run_with(COMPACT("opposite_wheel_travel"), sets, 3);
  CHECK(travel.ok);
  channels_free(&travel.ch);
  const KpiSet *k = &travel.kpi;
  const double D = 180.0 / M_PI, toe0 = 0.15 / D, cam0 = -1.2 / D;
  const Response lat = static_response(COMPACT("lateral_load"), toe0, cam0);
  const Response opp = static_response(COMPACT("lateral_opposite_load"), toe0, cam0);
  const Response brk = static_response(COMPACT("braking_load"), toe0, cam0);
  const Response trc = static_response(COMPACT("traction_load"), toe0, cam0);
  const Response ali = static_response(COMPACT("aligning_torque"), toe0, cam0);
  const struct { const char *kpi; double test; } pairs[] = {
      {"lateral_force_steer_deg_per_kN", D * lat.toe},
      {"lateral_force_camber_deg_per_kN", D * lat.camber},
      {"lateral_stiffness_N_per_mm", 1.0 / lat.dy},              /* 1 kN over m -> N/mm */
      {"lateral_force_steer_opposite_deg_per_kN", D * opp.toe},
      {"braking_force_steer_deg_per_kN", D * brk.toe},
      {"longitudinal_compliance_mm_per_kN", 1e3 * trc.dx},
      {"traction_force_steer_deg_per_kN", D * trc.toe},
      {"aligning_torque_steer_deg_per_kNm", 10.0 * D * ali.toe}, /* the rig's 100 N m */
      {"roll_centre_height_force_compliance_mm", lat.roll_centre},
  };
  for (size_t i = 0; i < sizeof pairs / sizeof pairs[0]; i++) {
    const double matrix = rig_kpi(k, pairs[i].kpi);
    printf("compliance %-42s matrix %10.6g, force test %10.6g (%+.2f %%)\n", pairs[i].kpi, matrix, pairs[i].test,
           100 * (pairs[i].test / matrix - 1));
    CHECK_REL(pairs[i].test, matrix, 1e-2);
  }
}

int main(void) {
  snprintf(tmp, sizeof tmp, "/tmp/ctbarig_test_own_axle_XXXXXX");
  if (!mkdtemp(tmp)) return 1;
  test_alignment();
  test_tyre();
  test_kc_metrics_closed_form();
  test_single_wheel();
  test_force_roll_centre();
  test_roll_constant_load();
  test_load_cases();
  test_compliance_agreement();
  test_property_files();
  test_sanity_hints();
  char cmd[300];
  snprintf(cmd, sizeof cmd, "rm -rf %s", tmp);
  if (system(cmd) != 0) fprintf(stderr, "could not remove %s\n", tmp);
  return check_report("test_own_axle");
}
