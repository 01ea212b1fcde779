/* kc_metrics.c: the metrics a K&C report carries that follow from a wheel-travel run's
 * channels (see kc_metrics.h for each formula). Least-squares slopes over the recorded points,
 * like the other KPIs; a metric whose inputs the rig lacks (no tyre, no vehicle block) is not
 * reported. */
#include "scenario/kc_metrics.h"

#include "util/fit.h"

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
  if (tyre) kpi_set(kpi, "ride_rate_N_per_mm", "N/mm", 1e-3 * slope_lr(ch, u, u, fl, fr));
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
