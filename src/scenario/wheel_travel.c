/* wheel_travel.c: the K&C rig: opposite and parallel wheel travel.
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
 * every output_step, no holds.
 *
 * Sign conventions (DESIGN.md, ISO 8855): roll angle phi = atan((zL - zR) / T), positive
 * with the left wheel up; roll torque M = (FL - FR) T / 2 from the upward actuator forces on
 * the wheels; trailing-arm axial force positive in tension (the pivot bush pulls the arm
 * towards the pivot); toe positive toe-in, camber positive top outward. */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "scenario/scenario.h"

#define RAD2DEG (180.0 / M_PI)

enum { C_TIME, C_INPUT, C_ZL, C_ZR, C_ROLL, C_FL, C_FR, C_TORQUE, C_TAL, C_TAR, C_TOEL, C_TOER,
       C_CAMBERL, C_CAMBERR, C_TRACK, C_XL, C_XR, C_FIXED };

typedef struct {
  int force0;          /* first force-element channel */
  int twist0;          /* first beam-twist channel */
  double track;        /* m, design */
} Layout;

static void fixed_channels(Channels *ch) {
  static const struct { const char *name, *unit; double scale; } defs[C_FIXED] = {
      {"time", "s", 1.0},
      {"travel_input", "mm", 1e3},
      {"wheel_centre_z_L", "mm", 1e3},
      {"wheel_centre_z_R", "mm", 1e3},
      {"roll_angle", "deg", RAD2DEG},
      {"actuator_force_L", "N", 1.0},
      {"actuator_force_R", "N", 1.0},
      {"roll_torque", "N m", 1.0},
      {"trailing_arm_axial_force_L", "N", 1.0},
      {"trailing_arm_axial_force_R", "N", 1.0},
      {"toe_L", "deg", RAD2DEG},
      {"toe_R", "deg", RAD2DEG},
      {"camber_L", "deg", RAD2DEG},
      {"camber_R", "deg", RAD2DEG},
      {"track_change", "mm", 1e3},
      {"wheel_centre_x_L", "mm", 1e3},
      {"wheel_centre_x_R", "mm", 1e3}};
  for (int i = 0; i < C_FIXED; i++) channels_add(ch, defs[i].name, defs[i].unit, defs[i].scale);
}

static const char *short_name(const char *name) {
  const char *dot = strchr(name, '.');
  return dot ? dot + 1 : name;
}

/* Per force element: bush force on the arm (3, bush axes); spring force and length; damper
 * force, length and velocity; bump stop force. Then the twist of every welded beam. */
static int add_channels(const Model *m, Channels *ch, Layout *lay) {
  fixed_channels(ch);
  lay->force0 = ch->nchan;
  for (int f = 0; f < m->nforce; f++) {
    const char *n = short_name(m->force[f].name);
    char buf[160];
    switch (m->force[f].type) {
      case FORCE_BUSH:
        for (int k = 0; k < 3; k++) {
          snprintf(buf, sizeof buf, "%s_f%c", n, "xyz"[k]);
          channels_add(ch, buf, "N", 1.0);
        }
        break;
      case FORCE_SPRING:
        snprintf(buf, sizeof buf, "%s_force", n), channels_add(ch, buf, "N", 1.0);
        snprintf(buf, sizeof buf, "%s_length", n), channels_add(ch, buf, "mm", 1e3);
        break;
      case FORCE_DAMPER:
        snprintf(buf, sizeof buf, "%s_force", n), channels_add(ch, buf, "N", 1.0);
        snprintf(buf, sizeof buf, "%s_length", n), channels_add(ch, buf, "mm", 1e3);
        snprintf(buf, sizeof buf, "%s_velocity", n), channels_add(ch, buf, "mm/s", 1e3);
        break;
      case FORCE_BUMPSTOP:
        snprintf(buf, sizeof buf, "%s_force", n), channels_add(ch, buf, "N", 1.0);
        break;
    }
  }
  lay->twist0 = ch->nchan;
  for (int b = 0; b < m->nbeam; b++) {
    char buf[160];
    snprintf(buf, sizeof buf, "%s_twist", short_name(m->beam[b].name));
    channels_add(ch, buf, "deg", RAD2DEG);
  }
  if (ch->nchan > CHANNELS_MAX - 1) return -1;
  const double *l = m->point[m->wheel[0].centre].world0, *r = m->point[m->wheel[1].centre].world0;
  lay->track = l[1] - r[1];
  return 0;
}

static double smoothstep(double x) {
  if (x >= 1.0) return 1.0;
  if (x <= 0.0) return 0.0;
  return x * x * (3.0 - 2.0 * x);
}

/* The input u at fraction s of the period. */
static double input_at(const ModelTest *t, double s) {
  const double A = t->amplitude;
  switch (t->input) {
    case INPUT_SINE:
      return A * sin(2.0 * M_PI * s);
    case INPUT_RAMP: { /* 0 -> A at 1/4 -> -A at 3/4 -> 0 */
      const double x = s - floor(s);
      if (x < 0.25) return 4.0 * A * x;
      if (x < 0.75) return A * (2.0 - 4.0 * x);
      return A * (4.0 * x - 4.0);
    }
    case INPUT_TABLE:
      return table_eval(&t->input_table, s * t->period, NULL, NULL);
  }
  return 0.0;
}

static void set_targets(const Model *m, SimData *d, double u) {
  const double sign = m->test.travel == TRAVEL_OPPOSITE ? -1.0 : 1.0;
  d->target[0] = m->point[m->wheel[0].centre].world0[2] + u;
  d->target[1] = m->point[m->wheel[1].centre].world0[2] + sign * u;
}

static void apply_gravity(const Model *m, SimData *d) {
  for (int i = 0; i < m->nbody; i++)
    for (int k = 0; k < 3; k++) {
      d->ext[i][k] = m->body[i].fixed ? 0.0 : m->body[i].mass * m->test.gravity[k];
      d->ext[i][3 + k] = 0.0;
    }
}

static double max_speed(const Model *m, const SimData *d, double *angular) {
  double v = 0.0;
  *angular = 0.0;
  for (int i = 0; i < m->nbody; i++)
    if (!m->body[model_root(m, i)].fixed) {
      v = fmax(v, v3_norm(d->vel[i]));
      *angular = fmax(*angular, v3_norm(d->vel[i] + 3));
    }
  return v;
}

/* Toe and camber (rad) of wheel w from its spin axis now. */
static void toe_camber(const Model *m, const SimData *d, int w, double *toe, double *camber) {
  const ModelWheel *wh = &m->wheel[w];
  double a[3];
  q_rotate(a, d->pose[m->point[wh->centre].body].q, wh->spin_axis);
  const double out = w == 0 ? a[1] : -a[1];
  *toe = atan2(a[0], out);
  *camber = atan2(-a[2], out);
}

static void record(const Model *m, const SimData *d, const Layout *lay, Channels *ch, double u) {
  double *row = channels_append(ch);
  if (!row) return;
  double c[2][3], c0[2][3];
  for (int w = 0; w < 2; w++) {
    sim_point(m, d, m->wheel[w].centre, c[w]);
    v3_copy(c0[w], m->point[m->wheel[w].centre].world0);
  }
  row[C_TIME] = d->t;
  row[C_INPUT] = u;
  row[C_ZL] = c[0][2] - c0[0][2];
  row[C_ZR] = c[1][2] - c0[1][2];
  row[C_XL] = c[0][0] - c0[0][0];
  row[C_XR] = c[1][0] - c0[1][0];
  row[C_ROLL] = atan((row[C_ZL] - row[C_ZR]) / lay->track);
  for (int a = 0; a < m->nactuator; a++) row[C_FL + a] = d->row_force[d->row0[sim_group_actuator(m, a)]];
  row[C_TORQUE] = (row[C_FL] - row[C_FR]) * lay->track / 2.0;
  for (int w = 0; w < 2; w++) {
    const ModelWheel *wh = &m->wheel[w];
    if (wh->pivot >= 0) { /* the bush's force on the arm, along pivot -> centre: tension positive */
      double F[3], M[3], pivot[3], axis[3];
      sim_point(m, d, wh->pivot_point, pivot);
      sim_group_load_on_b(d, sim_group_force(m, wh->pivot), pivot, F, M);
      v3_sub(axis, pivot, c[w]);
      row[C_TAL + w] = v3_dot(F, axis) / v3_norm(axis);
    }
    toe_camber(m, d, w, &row[C_TOEL + w], &row[C_CAMBERL + w]);
  }
  row[C_TRACK] = (c[0][1] - c[1][1]) - lay->track;
  int k = lay->force0;
  for (int f = 0; f < m->nforce; f++) {
    const ForceOut *o = &d->fout[f];
    switch (m->force[f].type) {
      case FORCE_BUSH: { /* on the arm (body b), in the bush axes */
        double F[3], M[3], local[3];
        const Bush *b = &m->force[f].bush;
        Pose frame;
        pose_mul(&frame, &d->pose[b->body_a], &b->frame_a);
        sim_group_load_on_b(d, sim_group_force(m, f), frame.p, F, M);
        q_rotate_inv(local, frame.q, F);
        for (int j = 0; j < 3; j++) row[k++] = local[j];
        break;
      }
      case FORCE_SPRING:
        row[k++] = o->spring.force;
        row[k++] = o->spring.length;
        break;
      case FORCE_DAMPER:
        row[k++] = o->damper.force;
        row[k++] = o->damper.length;
        row[k++] = o->damper.velocity;
        break;
      case FORCE_BUMPSTOP:
        row[k++] = o->bumpstop.force;
        break;
    }
  }
  for (int b = 0; b < m->nbeam; b++) { /* the end relative to the start, about the beam axis */
    const ModelBeam *beam = &m->beam[b];
    const Pose *s = &d->pose[beam->first_body], *e = &d->pose[beam->first_body + beam->elements];
    const Pose *s0 = &m->body[beam->first_body].pose0, *e0 = &m->body[beam->first_body + beam->elements].pose0;
    double qi[4], rel[4], rel0[4], rel0i[4], dq[4], rv[3];
    q_conj(qi, s->q);
    q_mul(rel, qi, e->q);
    q_conj(qi, s0->q);
    q_mul(rel0, qi, e0->q);
    q_conj(rel0i, rel0);
    q_mul(dq, rel, rel0i); /* the change of the end's rotation, in the start's axes */
    q_to_rotvec(rv, dq);
    row[lay->twist0 + b] = rv[0];
  }
}

/* Least-squares slope of y over x (columns of the channel table). */
static double slope(const Channels *ch, int (*pick)(const double *row, double *x, double *y)) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (size_t r = 0; r < ch->rows; r++) {
    double x, y;
    if (!pick(ch->data + r * (size_t)ch->nchan, &x, &y)) continue;
    sx += x, sy += y, sxx += x * x, sxy += x * y, n++;
  }
  const double den = n * sxx - sx * sx;
  return (n >= 2 && den > 0.0) ? (n * sxy - sx * sy) / den : NAN;
}

static int pick_roll_torque(const double *r, double *x, double *y) {
  *x = r[C_ROLL] * RAD2DEG, *y = r[C_TORQUE];
  return 1;
}
static int pick_roll_steer(const double *r, double *x, double *y) {
  *x = r[C_ROLL] * RAD2DEG, *y = 0.5 * (r[C_TOEL] - r[C_TOER]) * RAD2DEG;
  return 1;
}
static int pick_roll_camber(const double *r, double *x, double *y) {
  *x = r[C_ROLL] * RAD2DEG, *y = 0.5 * (r[C_CAMBERL] - r[C_CAMBERR]) * RAD2DEG;
  return 1;
}
static int pick_wheel_rate(const double *r, double *x, double *y) {
  *x = 0.5 * (r[C_ZL] + r[C_ZR]) * 1e3, *y = 0.5 * (r[C_FL] + r[C_FR]);
  return 1;
}
static int pick_ride_steer(const double *r, double *x, double *y) {
  *x = 0.5 * (r[C_ZL] + r[C_ZR]) * 1e3, *y = 0.5 * (r[C_TOEL] + r[C_TOER]) * RAD2DEG;
  return 1;
}
static int pick_ride_camber(const double *r, double *x, double *y) {
  *x = 0.5 * (r[C_ZL] + r[C_ZR]) * 1e3, *y = 0.5 * (r[C_CAMBERL] + r[C_CAMBERR]) * RAD2DEG;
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

static void kpis(const Model *m, const Channels *ch, const Layout *lay, const ScenarioResult *res, KpiSet *kpi) {
  if (m->test.travel == TRAVEL_OPPOSITE) {
    kpi_set(kpi, "roll_stiffness_Nm_per_deg", "N m/deg", slope(ch, pick_roll_torque));
    kpi_set(kpi, "roll_steer_deg_per_deg", "deg/deg", slope(ch, pick_roll_steer));
    kpi_set(kpi, "roll_camber_deg_per_deg", "deg/deg", slope(ch, pick_roll_camber));
  } else {
    kpi_set(kpi, "wheel_rate_N_per_mm", "N/mm", slope(ch, pick_wheel_rate));
    kpi_set(kpi, "ride_steer_deg_per_mm", "deg/mm", slope(ch, pick_ride_steer));
    kpi_set(kpi, "ride_camber_deg_per_mm", "deg/mm", slope(ch, pick_ride_camber));
  }
  kpi_set(kpi, "trailing_arm_axial_force_p2p_N", "N", peak_to_peak(ch, C_TAL));
  kpi_set(kpi, "trailing_arm_axial_force_p2p_R_N", "N", peak_to_peak(ch, C_TAR));
  if (res->has_compliance) {
    const double (*C)[12] = res->compliance, T = lay->track;
    const double den = C[2][2] - C[2][8] - C[8][2] + C[8][8]; /* m/N */
    kpi_set(kpi, "roll_rate_compliance_Nm_per_deg", "N m/deg", T * T / den / RAD2DEG);
    /* parallel: equal forces F at both centres lift each by (C33 + C39) F */
    kpi_set(kpi, "wheel_rate_compliance_N_per_mm", "N/mm", 1e-3 / (C[2][2] + C[2][8]));
  }
}

static double wall_clock(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

typedef struct {
  const Model *m;
  SimData *d;
  const ScenarioHooks *hooks;
  double start, last_report, t_end;
  double speed, turning;
} Run;

static int step(Run *r, double u, const char *what, char *err, size_t errlen) {
  set_targets(r->m, r->d, u);
  apply_gravity(r->m, r->d);
  if (sim_step(r->m, r->d, err, errlen)) return -1;
  r->speed = max_speed(r->m, r->d, &r->turning);
  const double now = wall_clock();
  if (r->hooks && r->hooks->progress && now - r->last_report > 0.5) {
    r->hooks->progress(r->hooks->user, r->d->t, r->t_end, what);
    r->last_report = now;
  }
  return 0;
}

/* Holds u until settled; 1 settled, 0 not within settle.max_time, -1 error. */
static int hold(Run *r, double u, double *held, char *err, size_t errlen) {
  const ModelTest *t = &r->m->test;
  const long max_steps = (long)ceil(t->settle_time / t->step);
  int calm = 0;
  for (long k = 0; k < max_steps; k++) {
    if (step(r, u, "settling", err, errlen)) return -1;
    calm = (r->speed < t->settle_velocity && r->turning < t->settle_angular) ? calm + 1 : 0;
    if (calm >= t->settle_steps) {
      *held = (double)(k + 1) * t->step;
      return 1;
    }
  }
  *held = t->settle_time;
  return 0;
}

/* The compliance at the state the actuators hold now, their forces kept as dead loads. */
static int compliance(Run *r, ScenarioResult *res, char *err, size_t errlen) {
  double load[2];
  for (int a = 0; a < 2; a++) load[a] = r->d->row_force[r->d->row0[sim_group_actuator(r->m, a)]];
  return scenario_wheel_compliance(r->m, r->d->pose, load, res->compliance, err, errlen);
}

static int quasi_static(Run *r, const Layout *lay, Channels *ch, ScenarioResult *res, char *err, size_t errlen) {
  const ModelTest *t = &r->m->test;
  const long move_steps = (long)fmax(1.0, floor(t->period / (t->points - 1) / t->step + 0.5));
  double u_prev = 0.0, held, longest = 0.0;
  int ok = hold(r, 0.0, &held, err, errlen); /* the design position */
  if (ok < 0) return -1;
  res->settled = ok;
  if (ok && compliance(r, res, err, errlen) == 0)
    res->has_compliance = 1;
  else if (ok)
    return -1;
  for (int k = 0; k < t->points && res->settled; k++) {
    const double u = input_at(t, (double)k / (t->points - 1));
    if (u != u_prev)
      for (long j = 1; j <= move_steps; j++)
        if (step(r, u_prev + (u - u_prev) * smoothstep((double)j / move_steps), "moving", err, errlen)) return -1;
    ok = hold(r, u, &held, err, errlen);
    if (ok < 0) return -1;
    res->settled = ok;
    longest = fmax(longest, held);
    record(r->m, r->d, lay, ch, u);
    res->points++;
    u_prev = u;
  }
  res->settle_time = longest;
  return 0;
}

static int dynamic(Run *r, const Layout *lay, Channels *ch, ScenarioResult *res, char *err, size_t errlen) {
  const ModelTest *t = &r->m->test;
  double held;
  int ok = hold(r, 0.0, &held, err, errlen);
  if (ok < 0) return -1;
  res->settled = ok;
  if (!ok) return 0;
  if (compliance(r, res, err, errlen)) return -1;
  res->has_compliance = 1;
  const double t0 = r->d->t;
  const long steps = (long)floor(t->period / t->step + 0.5);
  for (long j = 1; j <= steps; j++) {
    const double u = input_at(t, (double)j / steps);
    if (step(r, u, "running", err, errlen)) return -1;
    if (j % t->record_every == 0 || j == steps) {
      record(r->m, r->d, lay, ch, u);
      ch->data[(ch->rows - 1) * (size_t)ch->nchan + C_TIME] = r->d->t - t0;
    }
  }
  return 0;
}

int scenario_wheel_travel(const Model *m, SimData *d, const ScenarioHooks *hooks, Channels *ch,
                          KpiSet *kpi, ScenarioResult *result, char *err, size_t errlen) {
  const ModelTest *t = &m->test;
  memset(result, 0, sizeof *result);
  Layout lay;
  if (add_channels(m, ch, &lay)) {
    snprintf(err, errlen, "wheel_travel: more than %d channels", CHANNELS_MAX);
    return -1;
  }
  Run r = {m, d, hooks, wall_clock(), 0.0, 0.0, 0.0, 0.0};
  r.last_report = r.start;
  r.t_end = t->dynamic ? t->period + t->settle_time : t->period + t->points * t->settle_time;
  const int rc = t->dynamic ? dynamic(&r, &lay, ch, result, err, errlen) : quasi_static(&r, &lay, ch, result, err, errlen);
  result->wall_time = wall_clock() - r.start;
  result->velocity_residual = r.speed;
  result->angular_residual = r.turning;
  if (rc) return -1;
  if (ch->rows >= 2) kpis(m, ch, &lay, result, kpi);
  if (hooks && hooks->log)
    fprintf(hooks->log, "wheel_travel: %s, %d points, %ld steps (%.6g s simulated), longest hold %.4g s, %.3f s wall\n",
            result->settled ? "settled" : "NOT settled", result->points, d->steps, d->t, result->settle_time,
            result->wall_time);
  return 0;
}
