/* kc_metrics.c: the metrics a K&C report carries that follow from a wheel-travel run's
 * channels (see kc_metrics.h for each formula). Least-squares slopes over the recorded points,
 * like the other KPIs; a metric whose inputs the rig lacks (no tyre, no vehicle block) is not
 * reported. */
#include "scenario/kc_metrics.h"

#include <math.h>
#include <string.h>

#include "util/fit.h"
#include "util/vec.h"

/* The mean of the left and right channel (SI) in row r. */
static double mean_lr(const Channels *ch, size_t r, int left, int right) {
  const double *row = ch->data + r * (size_t)ch->nchan;
  return 0.5 * (row[left] + row[right]);
}

/* Slope of the mean of (yl, yr) over the mean of (xl, xr), every recorded row. */
static double slope_lr(const Channels *ch, int xl, int xr, int yl, int yr) {
  Fit f = {0};
  for (size_t r = 0; r < ch->rows; r++) fit_add(&f, mean_lr(ch, r, xl, xr), mean_lr(ch, r, yl, yr));
  return fit_slope(&f);
}

static int col(const Channels *ch, const char *name) { return channels_find(ch, name); }

/* Opposite travel: the roll centre from the contact patches' common lateral motion. */
static void roll_metrics(const Model *m, const Channels *ch, KpiSet *kpi) {
  const int roll = col(ch, "roll_angle"), yl = col(ch, "contact_patch_y_L"), yr = col(ch, "contact_patch_y_R");
  if (m->wheel[0].patch_point < 0 || roll < 0 || yl < 0 || yr < 0) return;
  kpi_set(kpi, "roll_centre_height_kinematic_mm", "mm", 1e3 * slope_lr(ch, roll, roll, yl, yr));
}

/* Parallel travel: ride rate, wheel recession, anti-lift and anti-squat. */
static void ride_metrics(const Model *m, const Channels *ch, KpiSet *kpi) {
  const int u = col(ch, "travel_input"), fl = col(ch, "actuator_force_L"), fr = col(ch, "actuator_force_R");
  const int zl = col(ch, "wheel_centre_z_L"), zr = col(ch, "wheel_centre_z_R");
  const int xl = col(ch, "wheel_centre_x_L"), xr = col(ch, "wheel_centre_x_R");
  if (u < 0 || fl < 0 || fr < 0 || zl < 0 || zr < 0 || xl < 0 || xr < 0) return;
  const int tyre = m->wheel[0].patch_point >= 0;
  if (tyre) {
    kpi_set(kpi, "ride_rate_N_per_mm", "N/mm", 1e-3 * slope_lr(ch, u, u, fl, fr));
    /* the series formula on the fitted wheel rate (pad force over wheel-centre travel) */
    const double k_wheel = slope_lr(ch, zl, zr, fl, fr), s = 0.5 * (m->wheel[0].pad_compliance + m->wheel[1].pad_compliance);
    kpi_set(kpi, "ride_rate_series_N_per_mm", "N/mm", 1e-3 / (1.0 / k_wheel + s));
  }
  const double tan_centre = -slope_lr(ch, zl, zr, xl, xr); /* the centre's side-view swing arm */
  kpi_set(kpi, "wheel_recession_mm_per_mm", "mm/mm", tan_centre);
  const ModelVehicle *v = &m->vehicle;
  if (!v->present) return;
  const double lever = v->wheelbase / v->cg_height;
  kpi_set(kpi, "anti_squat_pct", "%", 100.0 * tan_centre * lever);
  const int pxl = col(ch, "contact_patch_x_L"), pxr = col(ch, "contact_patch_x_R");
  const int pzl = col(ch, "contact_patch_z_L"), pzr = col(ch, "contact_patch_z_R");
  if (!tyre || pxl < 0 || pxr < 0 || pzl < 0 || pzr < 0) return;
  const double tan_patch = -slope_lr(ch, pzl, pzr, pxl, pxr); /* the braked wheel's patch */
  kpi_set(kpi, "anti_lift_pct", "%", 100.0 * v->rear_brake_share * tan_patch * lever);
}

void kc_metrics(const Model *m, const Channels *ch, KpiSet *kpi) {
  if (m->nwheel != 2 || ch->rows < 2) return;
  if (m->test.travel == TRAVEL_OPPOSITE) roll_metrics(m, ch, kpi);
  else if (m->test.travel == TRAVEL_PARALLEL) ride_metrics(m, ch, kpi);
}

/* C with the pads holding their height: the wheel centres' z reacted by the pads through the
 * compliance s between pad and centre (a tyre's), u_z + s R = 0:
 * H = C - C[:, z] (C[z, z] + s I)^-1 C[z, :], z = {2, 8}. */
static void hold_pads(const double C[12][12], const double s[2], double H[12][12]) {
  const double a = C[2][2] + s[0], b = C[2][8], c = C[8][2], d = C[8][8] + s[1], det = a * d - b * c;
  const double inv[2][2] = {{d / det, -b / det}, {-c / det, a / det}};
  static const int z[2] = {2, 8};
  for (int i = 0; i < 12; i++)
    for (int j = 0; j < 12; j++) {
      double sum = 0.0;
      for (int p = 0; p < 2; p++)
        for (int q = 0; q < 2; q++) sum += C[i][z[p]] * inv[p][q] * C[z[q]][j];
      H[i][j] = C[i][j] - sum;
    }
}

/* The pads' vertical forces on the wheel centres (N, upward) under the load f with the pads
 * holding their height through the compliance s: R = -(C_zz + s I)^-1 C[z, :] f. */
static void pad_reactions(const double C[12][12], const double s[2], const double f[12], double R[2]) {
  const double a = C[2][2] + s[0], b = C[2][8], c = C[8][2], d = C[8][8] + s[1], det = a * d - b * c;
  double u[2] = {0, 0};
  for (int j = 0; j < 12; j++) u[0] += C[2][j] * f[j], u[1] += C[8][j] * f[j];
  R[0] = -(d * u[0] - b * u[1]) / det;
  R[1] = -(-c * u[0] + a * u[1]) / det;
}

/* The pads' stiffness P = (C_zz + s I)^-1 (N/m, pad travel -> pad forces on the wheel centres)
 * and the wheel centres' z per pad travel, Z = C_zz P. */
static void pad_stiffness(const double C[12][12], const double s[2], double P[2][2], double Z[2][2]) {
  const double a = C[2][2] + s[0], b = C[2][8], c = C[8][2], d = C[8][8] + s[1], det = a * d - b * c;
  P[0][0] = d / det, P[0][1] = -b / det, P[1][0] = -c / det, P[1][1] = a / det;
  const double Czz[2][2] = {{C[2][2], C[2][8]}, {C[8][2], C[8][8]}};
  for (int i = 0; i < 2; i++)
    for (int j = 0; j < 2; j++) Z[i][j] = Czz[i][0] * P[0][j] + Czz[i][1] * P[1][j];
}

/* The matrix's twins of the travel tests' fitted rates: single-wheel travel (the left pad
 * moves, the right holds: the left pad's force and the right's per mm of the left centre) and,
 * with tyres, the ride rate (both pads alike: force per pad travel) and the kinematic roll
 * centre by reciprocity (Maxwell-Betti: the patches' lateral motion per pad roll is the pads'
 * load transfer per lateral force, so h_kinematic = h_force x pad roll / centre roll). */
static void rate_metrics(const Model *m, const double C[12][12], const double s[2], double h_force, KpiSet *kpi) {
  double P[2][2], Z[2][2];
  pad_stiffness(C, s, P, Z);
  kpi_set(kpi, "single_wheel_rate_compliance_N_per_mm", "N/mm", 1e-3 * P[0][0] / Z[0][0]);
  kpi_set(kpi, "single_wheel_coupling_compliance_N_per_mm", "N/mm", 1e-3 * P[1][0] / Z[0][0]);
  if (m->wheel[0].patch_point < 0 || m->wheel[1].patch_point < 0) return;
  kpi_set(kpi, "ride_rate_compliance_N_per_mm", "N/mm", 1e-3 * 0.5 * (P[0][0] + P[0][1] + P[1][0] + P[1][1]));
  /* opposite pad travel +-1: the centres' roll over the pads' */
  const double centre = 0.5 * ((Z[0][0] - Z[0][1]) - (Z[1][0] - Z[1][1]));
  if (isfinite(h_force) && centre != 0.0)
    kpi_set(kpi, "roll_centre_height_kinematic_compliance_mm", "mm", 1e3 * h_force / centre);
}

/* Displacement row `row` of H under the load vector f (12, SI). */
static double respond(const double H[12][12], int row, const double f[12]) {
  double s = 0.0;
  for (int j = 0; j < 12; j++) s += H[row][j] * f[j];
  return s;
}

/* A force F (world) on wheel w at the point r from its centre: the force and its moment r x F
 * about the centre, added to f. */
static void load_at(double f[12], int w, const double F[3], const double r[3]) {
  double M[3];
  v3_cross(M, r, F);
  for (int k = 0; k < 3; k++) f[6 * w + k] += F[k], f[6 * w + 3 + k] += M[k];
}

enum { RX_L = 3, X_L = 0, Y_L = 1 };

/* The left wheel's toe and camber change (rad) under the load f: its rotation vector from H,
 * turning the design spin axis a by theta x a, and the channels' toe atan2(a_x, a_y) and
 * camber atan2(-a_z, a_y) linearised there (with static toe and camber, a pitch of the knuckle
 * changes toe too). */
static void toe_camber_change(const Model *m, const double H[12][12], const double f[12], double *toe,
                              double *camber) {
  const double *a = m->wheel[0].spin_axis; /* the knuckle is unrotated at the design position */
  const double th[3] = {respond(H, 3, f), respond(H, 4, f), respond(H, 5, f)};
  double da[3];
  v3_cross(da, th, a);
  *toe = (a[1] * da[0] - a[0] * da[1]) / (a[0] * a[0] + a[1] * a[1]);
  *camber = (a[2] * da[1] - a[1] * da[2]) / (a[2] * a[2] + a[1] * a[1]);
}

void kc_compliance_metrics(const Model *m, const double C[12][12], KpiSet *kpi) {
  if (m->nwheel != 2) return;
  double H[12][12];
  const double series[2] = {m->wheel[0].pad_compliance, m->wheel[1].pad_compliance};
  hold_pads(C, series, H);
  /* the contact patches from the wheel centres (with camber a little outboard); without a tyre
   * the loads act at the wheel centres */
  double r[2][3] = {{0, 0, 0}, {0, 0, 0}};
  for (int w = 0; w < 2; w++)
    if (m->wheel[w].patch_point >= 0)
      v3_sub(r[w], m->point[m->wheel[w].patch_point].world0, m->point[m->wheel[w].centre].world0);
  static const double none[3] = {0, 0, 0};
  const double kN = 1e3, D = 180.0 / M_PI;
  double f[12] = {0}, toe, camber;
  const double lat[3] = {0, kN, 0}, lat_r[3] = {0, -kN, 0};
  load_at(f, 0, lat, r[0]), load_at(f, 1, lat, r[1]);
  toe_camber_change(m, H, f, &toe, &camber);
  kpi_set(kpi, "lateral_force_steer_deg_per_kN", "deg/kN", D * toe);
  kpi_set(kpi, "lateral_force_camber_deg_per_kN", "deg/kN", D * camber);
  /* the left patch's lateral motion: the centre's plus (theta x r)_y */
  const double th_patch = respond(H, 5, f) * r[0][0] - respond(H, RX_L, f) * r[0][2];
  kpi_set(kpi, "lateral_stiffness_N_per_mm", "N/mm", 1e-3 * kN / (respond(H, Y_L, f) + th_patch));
  double h_force = NAN;
  if (m->wheel[0].patch_point >= 0 && m->wheel[1].patch_point >= 0) { /* the lateral test's load transfer */
    double R[2];
    pad_reactions(C, series, f, R);
    const double T = m->point[m->wheel[0].centre].world0[1] - m->point[m->wheel[1].centre].world0[1];
    h_force = -(R[0] - R[1]) * T / (2.0 * 2.0 * kN);
    kpi_set(kpi, "roll_centre_height_force_compliance_mm", "mm", 1e3 * h_force);
  }
  rate_metrics(m, C, series, h_force, kpi);
  memset(f, 0, sizeof f);
  load_at(f, 0, lat, r[0]), load_at(f, 1, lat_r, r[1]);
  toe_camber_change(m, H, f, &toe, &camber);
  kpi_set(kpi, "lateral_force_steer_opposite_deg_per_kN", "deg/kN", D * toe);
  memset(f, 0, sizeof f);
  const double fwd[3] = {kN, 0, 0}, back[3] = {-kN, 0, 0};
  load_at(f, 0, fwd, none), load_at(f, 1, fwd, none);
  kpi_set(kpi, "longitudinal_compliance_mm_per_kN", "mm/kN", 1e3 * respond(H, X_L, f));
  kpi_set(kpi, "longitudinal_compliance_free_z_mm_per_kN", "mm/kN", 1e3 * respond((const double (*)[12])C, X_L, f));
  toe_camber_change(m, H, f, &toe, &camber);
  kpi_set(kpi, "traction_force_steer_deg_per_kN", "deg/kN", D * toe);
  memset(f, 0, sizeof f);
  load_at(f, 0, back, r[0]), load_at(f, 1, back, r[1]);
  toe_camber_change(m, H, f, &toe, &camber);
  kpi_set(kpi, "braking_force_steer_deg_per_kN", "deg/kN", D * toe);
  memset(f, 0, sizeof f);
  f[5] = f[11] = kN; /* 1 kN m about z at each wheel */
  toe_camber_change(m, H, f, &toe, &camber);
  kpi_set(kpi, "aligning_torque_steer_deg_per_kNm", "deg/(kN m)", D * toe);
}
