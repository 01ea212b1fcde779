/* wheel_travel.c: the K&C rig: opposite, parallel and single wheel travel, roll at constant
 * axle load, and load cases from a file.
 *
 * Two actuators hold the heights of the wheel centres (only z: the centres are free in the
 * other five directions, like a K&C rig's pads). The input u(s), s = 0..1 over the period,
 * is a sine (0, +A, 0, -A, 0), a ramp (the same path at constant speed) or a table; opposite
 * travel lifts the left centre by u and the right by -u, parallel travel both by u.
 *
 * Quasi-static (the default): the axle first settles at the design position (preloads,
 * gravity); the compliance matrix is taken there; then for each of `points` equally spaced
 * s the input moves there in period / (points - 1) with a smoothstep and is held until
 * every free body is slower than the settle tolerances for settle.steps steps; then one row
 * of channels is recorded. Dynamic (`frequency`): the input runs in real time, recorded
 * every output_step, no holds. Channels and their sign conventions: channels/wheel_channels.h.
 * KPIs are least-squares slopes over the recorded points (roll torque over roll angle, the
 * half-differences left - right of toe and camber over roll angle; parallel: the mean wheel
 * force, toe and camber over the mean wheel travel) and peak-to-peak ranges.
 *
 * Roll at constant axle load (travel: roll): the input is the pads' roll angle phi_in, the left
 * pad at +T/2 tan(phi_in), the right at -T/2 tan(phi_in) (T the wheel centres' design track,
 * where the pads act), both plus a common heave h found at each point by the secant method so
 * that the pads' total vertical load F_L + F_R stays at its value at the design position (to
 * CONSTANT_LOAD_TOL; the channel axle_load shows it). KPIs as opposite travel's, over the wheel
 * centres' roll angle, and the heave's range.
 *
 * Load cases (input: file): point k holds the pads at the heights of row k and applies its
 * forces and moments (dead loads, world axes) at the contact patches, the wheel centres and on
 * the knuckles; the KPIs are those of the travel mode named. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "channels/wheel_channels.h"
#include "scenario/scenario.h"
#include "scenario/kc_metrics.h"
#include "util/fit.h"

#define RAD2DEG (180.0 / M_PI)

enum { C_TIME, C_INPUT, C_WHEELS }; /* then the wheel channels (channels/wheel_channels.h) */
#define W(k) (C_WHEELS + WC_##k)
/* travel: roll, after the wheel channels: the roll input, the heave, the pads' total load */
enum { R_ROLL_INPUT, R_HEAVE, R_AXLE_LOAD, R_COUNT };

/* |F_L + F_R - F_design| of a roll point: this much of the pads' forces, at least an absolute
 * floor (the force the actuator's 1e6 N/mm gives for the static solver's last correction). */
#define CONSTANT_LOAD_TOL 1e-7
#define CONSTANT_LOAD_FLOOR 1e-2 /* N */
#define CONSTANT_LOAD_ITERATIONS 30

static int add_channels(const Model *m, Channels *ch, WheelChannels *wc, int *roll0) {
  channels_add(ch, "time", "s", 1.0);
  channels_add(ch, "travel_input", "mm", 1e3);
  if (wheel_channels_add(m, ch, wc)) return -1;
  *roll0 = -1;
  if (m->test.travel != TRAVEL_ROLL) return 0;
  *roll0 = ch->nchan;
  channels_add(ch, "roll_input", "deg", RAD2DEG);
  channels_add(ch, "pad_heave", "mm", 1e3);
  channels_add(ch, "axle_load", "N", 1.0);
  return ch->nchan > CHANNELS_MAX - 1 ? -1 : 0;
}

static double smoothstep(double x) {
  if (x >= 1.0) return 1.0;
  if (x <= 0.0) return 0.0;
  return x * x * (3.0 - 2.0 * x);
}

typedef struct {
  const Model *m;
  SimData *d;
  const ScenarioHooks *hooks;
  double start, last_report, t_end;
  int point;           /* the quasi-static point being solved (1-based), 0: the design position */
  double t0;           /* s: the start of the dynamic cycle (-1 before it) */
  double speed, turning;
  SimResidual res;     /* the equilibrium residual at the end of the last hold */
  double half_track;   /* m, T/2 (roll) */
  double heave;        /* m: the common pad travel on top of the input (roll) */
  double load0;        /* N: F_L + F_R at the design position (roll) */
  int icase;           /* the load case now (input: file), -1 before the first */
} Run;

/* The pad travel of the input u: u itself, or (roll) T/2 tan(u). */
static double pad_travel(const Run *r, double u) {
  return r->m->test.travel == TRAVEL_ROLL ? r->half_track * tan(u) : u;
}

static void set_targets(const Run *r, double u) {
  const Model *m = r->m;
  for (int a = 0; a < 2; a++) { /* each pad's point: a wheel centre or a tyre's pad */
    const double z0 = m->point[m->actuator[a].point].world0[2];
    if (m->test.input == INPUT_FILE) /* before the first case: the design height */
      r->d->target[a] = z0 + (r->icase < 0 ? 0.0 : m->test.cases[r->icase][CASE_PAD_L + a]);
    else
      r->d->target[a] = z0 + model_travel_sign(&m->test, a) * pad_travel(r, u) + r->heave;
  }
}

/* The loads of load case k (input: file) as forces at world points and moments: calls put
 * for each non-zero one. */
static void case_loads(const Model *m, const SimData *d, int k,
                       void (*put)(void *user, int body, const double at[3], const double f[3], const double mo[3]),
                       void *user) {
  if (m->test.input != INPUT_FILE || k < 0) return;
  const ModelTest *t = &m->test;
  const double *row = t->cases[k];
  static const double zero[3] = {0, 0, 0};
  for (int j = 0; j < 4; j++) { /* patch L, patch R, centre L, centre R */
    const int col = j < 2 ? CASE_PATCH_FX_L + 2 * j : CASE_CENTRE_FX_L + 2 * (j - 2);
    const double f[3] = {row[col], row[col + 1], 0.0};
    if ((f[0] == 0.0 && f[1] == 0.0) || t->case_body[j] < 0) continue;
    double at[3];
    pose_apply(at, &d->pose[t->case_body[j]], t->case_at[j]);
    put(user, t->case_body[j], at, f, zero);
  }
  for (int w = 0; w < 2; w++)
    if (row[CASE_MZ_L + w] != 0.0) {
      const double mo[3] = {0, 0, row[CASE_MZ_L + w]};
      put(user, t->case_body[2 + w], d->pose[t->case_body[2 + w]].p, zero, mo);
    }
}

typedef struct {
  SimData *d;
} ExtSink;

static void put_ext(void *user, int body, const double at[3], const double f[3], const double mo[3]) {
  SimData *d = ((ExtSink *)user)->d;
  double r[3], rf[3];
  v3_sub(r, at, d->pose[body].p);
  v3_cross(rf, r, f);
  for (int k = 0; k < 3; k++) d->ext[body][k] += f[k], d->ext[body][3 + k] += mo[k] + rf[k];
}

static void apply_gravity(const Run *r) {
  const Model *m = r->m;
  SimData *d = r->d;
  for (int i = 0; i < m->nbody; i++)
    for (int k = 0; k < 3; k++) {
      d->ext[i][k] = m->body[i].fixed ? 0.0 : m->body[i].mass * m->test.gravity[k];
      d->ext[i][3 + k] = 0.0;
    }
  ExtSink sink = {d};
  case_loads(m, d, r->icase, put_ext, &sink);
}

/* The left pad's travel at input u: what travel_input records and the points' input. */
static double input_travel(const Run *r, double u) {
  return r->m->test.input == INPUT_FILE ? (r->icase < 0 ? 0.0 : r->m->test.cases[r->icase][CASE_PAD_L]) : pad_travel(r, u);
}

static double axle_load(const Model *m, const SimData *d) {
  return d->row_force[d->row0[sim_group_actuator(m, 0)]] + d->row_force[d->row0[sim_group_actuator(m, 1)]];
}

static void record(const Run *r, const WheelChannels *wc, int roll0, Channels *ch, double u) {
  double *row = channels_append(ch);
  if (!row) return;
  const Model *m = r->m;
  row[C_TIME] = r->d->t;
  row[C_INPUT] = input_travel(r, u);
  wheel_channels_fill(m, r->d, wc, row);
  if (roll0 < 0) return;
  row[roll0 + R_ROLL_INPUT] = u;
  row[roll0 + R_HEAVE] = r->heave;
  row[roll0 + R_AXLE_LOAD] = axle_load(m, r->d);
}

/* Least-squares slope of y over x (columns of the channel table). */
static double slope(const Channels *ch, int (*pick)(const double *row, double *x, double *y)) {
  Fit f = {0, 0, 0, 0, 0};
  for (size_t r = 0; r < ch->rows; r++) {
    double x, y;
    if (pick(ch->data + r * (size_t)ch->nchan, &x, &y)) fit_add(&f, x, y);
  }
  return fit_slope(&f);
}

static int pick_roll_torque(const double *r, double *x, double *y) {
  *x = r[W(ROLL)] * RAD2DEG, *y = r[W(TORQUE)];
  return 1;
}
static int pick_roll_steer(const double *r, double *x, double *y) {
  *x = r[W(ROLL)] * RAD2DEG, *y = 0.5 * (r[W(TOEL)] - r[W(TOER)]) * RAD2DEG;
  return 1;
}
static int pick_roll_camber(const double *r, double *x, double *y) {
  *x = r[W(ROLL)] * RAD2DEG, *y = 0.5 * (r[W(CAMBERL)] - r[W(CAMBERR)]) * RAD2DEG;
  return 1;
}
static int pick_wheel_rate(const double *r, double *x, double *y) {
  *x = 0.5 * (r[W(ZL)] + r[W(ZR)]) * 1e3, *y = 0.5 * (r[W(FL)] + r[W(FR)]);
  return 1;
}
static int pick_ride_steer(const double *r, double *x, double *y) {
  *x = 0.5 * (r[W(ZL)] + r[W(ZR)]) * 1e3, *y = 0.5 * (r[W(TOEL)] + r[W(TOER)]) * RAD2DEG;
  return 1;
}
static int pick_ride_camber(const double *r, double *x, double *y) {
  *x = 0.5 * (r[W(ZL)] + r[W(ZR)]) * 1e3, *y = 0.5 * (r[W(CAMBERL)] + r[W(CAMBERR)]) * RAD2DEG;
  return 1;
}

/* Single-wheel travel: over the left wheel centre's travel, its own load, the right pad's load
 * (the beam's coupling), the left toe and camber. */
static int pick_single_rate(const double *r, double *x, double *y) {
  *x = r[W(ZL)] * 1e3, *y = r[W(FL)];
  return 1;
}
static int pick_single_coupling(const double *r, double *x, double *y) {
  *x = r[W(ZL)] * 1e3, *y = r[W(FR)];
  return 1;
}
static int pick_single_steer(const double *r, double *x, double *y) {
  *x = r[W(ZL)] * 1e3, *y = r[W(TOEL)] * RAD2DEG;
  return 1;
}
static int pick_single_camber(const double *r, double *x, double *y) {
  *x = r[W(ZL)] * 1e3, *y = r[W(CAMBERL)] * RAD2DEG;
  return 1;
}

static double peak_to_peak(const Channels *ch, int col) {
  double lo = INFINITY, hi = -INFINITY;
  for (size_t r = 0; r < ch->rows; r++) {
    const double v = ch->data[r * (size_t)ch->nchan + col];
    lo = fmin(lo, v), hi = fmax(hi, v);
  }
  return hi - lo;
}

static void kpis(const Model *m, const Channels *ch, const WheelChannels *lay, const ScenarioResult *res, KpiSet *kpi) {
  if (m->test.travel == TRAVEL_ROLL) { /* the same slopes at constant axle load */
    kpi_set(kpi, "roll_stiffness_constant_load_Nm_per_deg", "N m/deg", slope(ch, pick_roll_torque));
    kpi_set(kpi, "roll_steer_constant_load_deg_per_deg", "deg/deg", slope(ch, pick_roll_steer));
    kpi_set(kpi, "roll_camber_constant_load_deg_per_deg", "deg/deg", slope(ch, pick_roll_camber));
    kpi_set(kpi, "pad_heave_p2p_mm", "mm", 1e3 * peak_to_peak(ch, channels_find(ch, "pad_heave")));
  } else if (m->test.travel == TRAVEL_OPPOSITE) {
    kpi_set(kpi, "roll_stiffness_Nm_per_deg", "N m/deg", slope(ch, pick_roll_torque));
    kpi_set(kpi, "roll_steer_deg_per_deg", "deg/deg", slope(ch, pick_roll_steer));
    kpi_set(kpi, "roll_camber_deg_per_deg", "deg/deg", slope(ch, pick_roll_camber));
  } else if (m->test.travel == TRAVEL_SINGLE) { /* the left wheel moves, the right pad holds */
    kpi_set(kpi, "single_wheel_rate_N_per_mm", "N/mm", slope(ch, pick_single_rate));
    kpi_set(kpi, "single_wheel_coupling_N_per_mm", "N/mm", slope(ch, pick_single_coupling));
    kpi_set(kpi, "single_wheel_steer_deg_per_mm", "deg/mm", slope(ch, pick_single_steer));
    kpi_set(kpi, "single_wheel_camber_deg_per_mm", "deg/mm", slope(ch, pick_single_camber));
  } else {
    kpi_set(kpi, "wheel_rate_N_per_mm", "N/mm", slope(ch, pick_wheel_rate));
    kpi_set(kpi, "ride_steer_deg_per_mm", "deg/mm", slope(ch, pick_ride_steer));
    kpi_set(kpi, "ride_camber_deg_per_mm", "deg/mm", slope(ch, pick_ride_camber));
  }
  kc_metrics(m, ch, kpi);
  kpi_set(kpi, "trailing_arm_axial_force_p2p_N", "N", peak_to_peak(ch, W(TAL)));
  kpi_set(kpi, "trailing_arm_axial_force_p2p_R_N", "N", peak_to_peak(ch, W(TAR)));
  if (res->has_compliance) {
    const double (*C)[12] = res->compliance, T = lay->track;
    const double den = C[2][2] - C[2][8] - C[8][2] + C[8][8]; /* m/N */
    kpi_set(kpi, "roll_rate_compliance_Nm_per_deg", "N m/deg", T * T / den / RAD2DEG);
    /* parallel: equal forces F at both centres lift each by (C33 + C39) F */
    kpi_set(kpi, "wheel_rate_compliance_N_per_mm", "N/mm", 1e-3 / (C[2][2] + C[2][8]));
    kc_compliance_metrics(m, C, kpi);
  }
}

static double wall_clock(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int step(Run *r, double u, const char *what, char *err, size_t errlen) {
  set_targets(r, u);
  apply_gravity(r);
  if (sim_step(r->m, r->d, err, errlen)) return -1;
  r->speed = sim_max_speed(r->m, r->d, &r->turning);
  const double now = wall_clock();
  if (r->hooks && r->hooks->progress && now - r->last_report > 0.5) {
    const int cycle = r->t0 >= 0.0;
    const ScenarioProgressInfo info = {what, r->point, r->m->test.dynamic ? 0 : r->m->test.points, "travel",
                                       1e3 * input_travel(r, u), "mm",
                                       cycle ? r->d->t - r->t0 : r->d->t, cycle ? r->m->test.period : r->t_end,
                                       r->res.force, 0.0};
    r->hooks->progress(r->hooks->user, &info);
    r->last_report = now;
  }
  return 0;
}

/* Holds u until settled: every free body slower than the settle tolerances for settle.steps
 * steps in a row and then in equilibrium (the residual below settle.force, sim/equilibrium.c),
 * which is tested on every calm step until it holds. 1 settled, 0 not within settle.max_time
 * (*held is the time held), -1 error; the outcome goes to point p. */
static int hold(Run *r, double u, SimPoint *p, double *held, char *err, size_t errlen) {
  const ModelTest *t = &r->m->test;
  const long max_steps = (long)ceil(t->settle_time / t->step);
  p->method = SIM_POINT_DYNAMIC;
  int calm = 0, settled = 0;
  long k = 0;
  for (; k < max_steps && !settled; k++) {
    if (step(r, u, "settling", err, errlen)) return -1;
    calm = (r->speed < t->settle_velocity && r->turning < t->settle_angular) ? calm + 1 : 0;
    if (calm < t->settle_steps) continue;
    if (sim_residual(r->m, r->d, (const double(*)[6])r->d->ext, &r->res, err, errlen)) return -1;
    settled = r->res.force < t->settle_force;
  }
  if (!settled && sim_residual(r->m, r->d, (const double(*)[6])r->d->ext, &r->res, err, errlen)) return -1;
  *held = (double)k * t->step;
  settled = sim_point_stable(r->m, r->d->pose, p) && settled; /* at rest on an unstable equilibrium: not settled */
  p->settled = settled;
  p->steps = k;
  p->force_residual = r->res.force;
  return settled;
}

typedef struct {
  PhysLoad *out;
  int n;
} LoadSink;

static void put_load(void *user, int body, const double at[3], const double f[3], const double mo[3]) {
  LoadSink *s = user;
  PhysLoad *l = &s->out[s->n++];
  memset(l, 0, sizeof *l);
  l->body = body;
  v3_copy(l->point, at);
  v3_copy(l->force, f);
  v3_copy(l->torque, mo);
}

/* The rig's dead loads for the static solver: the weights (the actuators are rows) and the
 * load case's loads (user: the Run). */
static int weights(const Model *m, const SimData *d, void *user, PhysLoad *out) {
  const Run *r = user;
  int n = 0;
  for (int i = 0; i < m->nbody; i++) {
    if (m->body[i].fixed) continue; /* as apply_gravity */
    PhysLoad *l = &out[n++];
    memset(l, 0, sizeof *l);
    l->body = i;
    v3_copy(l->point, d->pose[i].p);
    v3_scale(l->force, m->test.gravity, m->body[i].mass);
  }
  LoadSink sink = {out, n};
  case_loads(m, d, r->icase, put_load, &sink);
  return sink.n;
}

/* The equilibrium at input u, reached from the one at u_prev (the state now): by the static
 * solver, or by moving the input there over move_steps (when move_steps > 0) and holding it;
 * a static solve that does not converge falls back to the second. 1 settled, 0 not, -1 error. */
static int solve_at(Run *r, SimPoint *p, double u_prev, double u, long move_steps, double *held, char *err,
                    size_t errlen) {
  p->input = input_travel(r, u);
  *held = 0.0;
  if (r->m->test.static_solver) {
    const SimLoads loads = {weights, r};
    set_targets(r, u);
    const int rc = sim_static_solve(r->m, r->d, &loads, p, err, errlen);
    if (rc) return rc < 0 ? -1 : p->settled; /* not settled: past torsional buckling */
    p->fallback = 1; /* not converged: the state is back at u_prev */
  }
  if (u != u_prev)
    for (long j = 1; j <= move_steps; j++)
      if (step(r, u_prev + (u - u_prev) * smoothstep((double)j / move_steps), "moving", err, errlen)) return -1;
  return hold(r, u, p, held, err, errlen);
}

/* Roll at constant axle load: the heave that brings F_L + F_R back to the design's, by the
 * secant method from the last point's heave (its first slope `rate`, N/m, the pads' heave
 * stiffness estimated from the compliance at the design, then the last secant's). Each trial
 * is an equilibrium (solve_at). 1 settled and held, 0 not, -1 error. */
static int constant_load(Run *r, SimPoint *p, double u_prev, double u, long move_steps, double *rate, double *held,
                         char *err, size_t errlen) {
  double h0 = r->heave, g0 = 0.0;
  int ok = 0;
  for (int it = 0; it < CONSTANT_LOAD_ITERATIONS; it++) {
    double h_now;
    ok = solve_at(r, p, u_prev, u, move_steps, &h_now, err, errlen);
    if (ok <= 0) return ok;
    *held += h_now;
    const double FL = r->d->row_force[r->d->row0[sim_group_actuator(r->m, 0)]];
    const double FR = r->d->row_force[r->d->row0[sim_group_actuator(r->m, 1)]];
    const double g = FL + FR - r->load0;
    if (fabs(g) <= fmax(CONSTANT_LOAD_FLOOR, CONSTANT_LOAD_TOL * (fabs(FL) + fabs(FR)))) return 1;
    if (it > 0 && r->heave != h0 && g != g0) *rate = (g - g0) / (r->heave - h0);
    h0 = r->heave, g0 = g;
    u_prev = u; /* the next trial starts from this one's state */
    if (!(*rate > 0.0)) *rate = 1e5; /* N/m: a start when the compliance gave none */
    r->heave -= g / *rate;
  }
  p->settled = 0;
  return 0;
}

/* The equilibrium at input u, in a new point (see solve_at; roll: at constant axle load). */
static int equilibrium(Run *r, double u_prev, double u, long move_steps, double *rate, double *held, char *err,
                       size_t errlen) {
  SimPoint *p = sim_add_point(r->d);
  if (!p) {
    snprintf(err, errlen, "out of memory for the points");
    return -1;
  }
  if (r->m->test.travel == TRAVEL_ROLL && rate) {
    *held = 0.0;
    return constant_load(r, p, u_prev, u, move_steps, rate, held, err, errlen);
  }
  return solve_at(r, p, u_prev, u, move_steps, held, err, errlen);
}

/* The compliance at the state the actuators hold now, their forces kept as dead loads. */
static int compliance(Run *r, ScenarioResult *res, char *err, size_t errlen) {
  double load[2];
  for (int a = 0; a < 2; a++) load[a] = r->d->row_force[r->d->row0[sim_group_actuator(r->m, a)]];
  return scenario_wheel_compliance_tangent(r->m, r->d, load, res->compliance, err, errlen);
}

/* The pads' heave stiffness (N/m, both together) from the compliance at the design: equal
 * forces F on both wheel centres lift them by (C33 + C39) F, the pads by that plus the tyre's. */
static double heave_rate(const Model *m, const ScenarioResult *res) {
  const double (*C)[12] = res->compliance;
  return 2.0 / (0.5 * (C[2][2] + C[2][8] + C[8][8] + C[8][2]) + 0.5 * (m->wheel[0].pad_compliance + m->wheel[1].pad_compliance));
}

static int quasi_static(Run *r, const WheelChannels *lay, int roll0, Channels *ch, ScenarioResult *res, char *err,
                        size_t errlen) {
  const ModelTest *t = &r->m->test;
  const long move_steps = (long)fmax(1.0, floor(t->period / (t->points - 1) / t->step + 0.5));
  double u_prev = 0.0, held, longest = 0.0, rate = 0.0;
  int ok = equilibrium(r, 0.0, 0.0, 0, NULL, &held, err, errlen); /* the design position */
  if (ok < 0) return -1;
  res->settled = ok;
  res->force_residual = r->d->point[r->d->npoint - 1].force_residual;
  if (ok && compliance(r, res, err, errlen) == 0)
    res->has_compliance = 1;
  else if (ok)
    return -1;
  r->load0 = axle_load(r->m, r->d);
  if (res->has_compliance) rate = heave_rate(r->m, res);
  for (int k = 0; k < t->points && res->settled; k++) {
    const double s = (double)k / (t->points - 1), u = model_test_input(t, s);
    r->icase = t->input == INPUT_FILE ? k : -1;
    r->point = k + 1;
    ok = equilibrium(r, u_prev, u, move_steps, &rate, &held, err, errlen);
    if (ok < 0) return -1;
    const SimPoint *p = &r->d->point[r->d->npoint - 1];
    res->settled = ok;
    res->force_residual = fmax(res->force_residual, p->force_residual);
    longest = fmax(longest, held);
    record(r, lay, roll0, ch, u);
    if (p->method == SIM_POINT_STATIC) /* no time passes: the point's time on the input's path */
      ch->data[(ch->rows - 1) * (size_t)ch->nchan + C_TIME] = s * t->period;
    if (scenario_frame(r->hooks, r->d, ch, err, errlen)) return -1;
    res->points++;
    u_prev = u;
  }
  res->settle_time = longest;
  return 0;
}

static int dynamic(Run *r, const WheelChannels *lay, int roll0, Channels *ch, ScenarioResult *res, char *err,
                   size_t errlen) {
  const ModelTest *t = &r->m->test;
  double held;
  int ok = equilibrium(r, 0.0, 0.0, 0, NULL, &held, err, errlen);
  if (ok < 0) return -1;
  res->settled = ok;
  res->force_residual = r->d->point[r->d->npoint - 1].force_residual;
  if (!ok) return 0;
  if (compliance(r, res, err, errlen)) return -1;
  res->has_compliance = 1;
  const double t0 = r->d->t;
  r->t0 = t0;
  const long steps = (long)floor(t->period / t->step + 0.5);
  for (long j = 1; j <= steps; j++) {
    const double u = model_test_input(t, (double)j / steps);
    if (step(r, u, "running", err, errlen)) return -1;
    if (j % t->record_every == 0 || j == steps) {
      record(r, lay, roll0, ch, u);
      ch->data[(ch->rows - 1) * (size_t)ch->nchan + C_TIME] = r->d->t - t0;
      if (scenario_frame(r->hooks, r->d, ch, err, errlen)) return -1;
    }
  }
  return 0;
}

int scenario_wheel_travel(const Model *m, SimData *d, const ScenarioHooks *hooks, Channels *ch,
                          KpiSet *kpi, ScenarioResult *result, char *err, size_t errlen) {
  const ModelTest *t = &m->test;
  memset(result, 0, sizeof *result);
  WheelChannels lay;
  int roll0;
  if (add_channels(m, ch, &lay, &roll0)) {
    snprintf(err, errlen, "wheel_travel: more than %d channels", CHANNELS_MAX);
    return -1;
  }
  Run r = {m, d, hooks, wall_clock(), 0.0, 0.0, 0, -1.0, 0.0, 0.0, {1.0, 0.0, 0.0, -1}, 0.5 * lay.track, 0.0, 0.0, -1};
  r.last_report = r.start;
  r.t_end = t->dynamic ? t->period + t->settle_time : t->period + t->points * t->settle_time;
  const int rc = t->dynamic ? dynamic(&r, &lay, roll0, ch, result, err, errlen)
                            : quasi_static(&r, &lay, roll0, ch, result, err, errlen);
  result->wall_time = wall_clock() - r.start;
  result->npoint = d->npoint;
  result->point = d->point;
  result->velocity_residual = r.speed;
  result->angular_residual = r.turning;
  if (rc) return -1;
  if (ch->rows >= 2) kpis(m, ch, &lay, result, kpi);
  if (hooks && hooks->log) {
    for (int k = 0; k < d->npoint; k++) scenario_log_point(hooks->log, k == 0 ? -1 : k - 1, "u", "mm", 1e3, &d->point[k]);
    fprintf(hooks->log, "wheel_travel: %s, %d points, %s solver, %ld steps (%.6g s simulated), longest hold %.4g s, "
            "largest equilibrium residual %.3g (settle.force %.3g), %.3f s wall\n",
            result->settled ? "settled" : "NOT settled", result->points, t->static_solver ? "static" : "dynamic",
            d->steps, d->t, result->settle_time, result->force_residual, t->settle_force, result->wall_time);
  }
  return 0;
}
