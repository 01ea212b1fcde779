/* static_load.c: the quasi-static load rig. Loads are ramped with a smoothstep over
 * test.ramp, then held until, for settle.steps steps in a row, every node is slower than
 * settle.velocity and settle.angular_velocity, and both the equilibrium residual (every
 * coordinate's loads and elastic forces at rest in balance, sim/equilibrium.c) and the balance
 * of the loads and the support reactions are below settle.force (relative).
 * Channels: the probe node's displacement and rotation, the load factor, the reactions and
 * the residuals. KPI: the probe's displacement along its load (or rotation about it); on a K&C
 * rig's pads under lateral forces in phase at the contact patches, also the force-based roll
 * centre height (force_roll_centre below). */
#include <math.h>
#include <string.h>
#include <time.h>

#include "channels/wheel_channels.h"
#include "scenario/scenario.h"
#include "util/fit.h"

#define RAD2DEG (180.0 / M_PI)

enum { C_TIME, C_LOAD, C_DX, C_DY, C_DZ, C_DISP, C_RX, C_RY, C_RZ, C_ROT, C_FX, C_FY, C_FZ,
       C_SPEED, C_RESIDUAL, C_FORCE_RESIDUAL, C_COUNT };

static void add_channels(Channels *ch) {
  static const struct { const char *name, *unit; double scale; } defs[C_COUNT] = {
      {"time", "s", 1.0},          {"load_factor", "-", 1.0},   {"tip_dx", "mm", 1e3},
      {"tip_dy", "mm", 1e3},       {"tip_dz", "mm", 1e3},       {"tip_displacement", "mm", 1e3},
      {"tip_rx", "deg", RAD2DEG},  {"tip_ry", "deg", RAD2DEG},  {"tip_rz", "deg", RAD2DEG},
      {"tip_rotation", "deg", RAD2DEG}, {"reaction_fx", "N", 1.0}, {"reaction_fy", "N", 1.0},
      {"reaction_fz", "N", 1.0},   {"max_speed", "mm/s", 1e3},  {"residual", "-", 1.0},
      {"force_residual", "-", 1.0}};
  for (int i = 0; i < C_COUNT; i++) channels_add(ch, defs[i].name, defs[i].unit, defs[i].scale);
}

static double smoothstep(double x) {
  if (x >= 1.0) return 1.0;
  if (x <= 0.0) return 0.0;
  return x * x * (3.0 - 2.0 * x);
}

static double load_factor(const ModelTest *t, double time) {
  return t->ramp > 0.0 ? smoothstep(time / t->ramp) : 1.0;
}

/* External loads (scaled) and weights for the coming step. */
static void apply_loads(const Model *m, SimData *d, double s) {
  for (int i = 0; i < m->nbody; i++) {
    for (int k = 0; k < 3; k++) {
      d->ext[i][k] = m->body[model_root(m, i)].fixed ? 0.0 : m->body[i].mass * m->test.gravity[k];
      d->ext[i][3 + k] = 0.0;
    }
  }
  for (int l = 0; l < m->nload; l++) { /* at its point: a moment about the body origin */
    const ModelLoad *ld = &m->load[l];
    double r[3], rf[3];
    q_rotate(r, d->pose[ld->body].q, ld->at);
    v3_cross(rf, r, ld->force);
    for (int k = 0; k < 3; k++) {
      d->ext[ld->body][k] += s * ld->force[k];
      d->ext[ld->body][3 + k] += s * (ld->moment[k] + rf[k]);
    }
  }
}

/* Equilibrium of the whole structure: external loads plus support reactions, force and
 * moment about the origin, each relative to the size of the loads. */
static double residual(const Model *m, const SimData *d, double reaction[3]) {
  double F[3] = {0, 0, 0}, M[3] = {0, 0, 0}, scale_f = 0.0, scale_m = 0.0;
  for (int i = 0; i < m->nbody; i++) {
    double rf[3];
    v3_cross(rf, d->pose[i].p, d->ext[i]);
    v3_add(F, F, d->ext[i]);
    v3_add(M, M, rf);
    v3_add(M, M, d->ext[i] + 3);
    scale_f += v3_norm(d->ext[i]);
    scale_m += v3_norm(rf) + v3_norm(d->ext[i] + 3);
  }
  v3_set(reaction, 0, 0, 0);
  const double origin[3] = {0, 0, 0};
  for (int g = 0; g < d->ngroup; g++) { /* every row group between a support and the structure */
    const PhysRow *r = &d->rows[d->row0[g]];
    const int a_fixed = m->body[model_root(m, r->body_a)].fixed, b_fixed = m->body[model_root(m, r->body_b)].fixed;
    if (a_fixed == b_fixed) continue;
    double f[3], mo[3];
    sim_group_load_on_b(d, g, origin, f, mo);
    if (b_fixed) { /* the group pulls on the support; the support pushes back on the structure */
      v3_scale(f, f, -1.0);
      v3_scale(mo, mo, -1.0);
    }
    v3_add(F, F, f);
    v3_add(M, M, mo);
    v3_add(reaction, reaction, f);
  }
  double res = 0.0;
  if (scale_f > 0.0) res = fmax(res, v3_norm(F) / scale_f);
  if (scale_m > 0.0) res = fmax(res, v3_norm(M) / scale_m);
  return res;
}

static void record(const Model *m, const SimData *d, const WheelChannels *wc, Channels *ch, double s,
                   double speed, double res, double equilibrium, const double reaction[3]) {
  double *row = channels_append(ch);
  if (!row) return;
  if (m->nwheel == 2) wheel_channels_fill(m, d, wc, row);
  const int p = m->test.probe_body;
  double dp[3], qinv[4], qrel[4], rot[3], now[3], then[3];
  pose_apply(now, &d->pose[p], m->test.probe_at); /* the probe is the first load's point */
  pose_apply(then, &m->body[p].pose0, m->test.probe_at);
  v3_sub(dp, now, then);
  q_conj(qinv, m->body[p].pose0.q);
  q_mul(qrel, d->pose[p].q, qinv); /* rotation from the initial pose, world axes */
  q_to_rotvec(rot, qrel);
  row[C_TIME] = d->t;
  row[C_LOAD] = s;
  for (int k = 0; k < 3; k++) {
    row[C_DX + k] = dp[k];
    row[C_RX + k] = rot[k];
    row[C_FX + k] = reaction[k];
  }
  row[C_DISP] = v3_dot(dp, m->test.probe_dir);
  row[C_ROT] = v3_dot(rot, m->test.probe_dir);
  row[C_SPEED] = speed;
  row[C_RESIDUAL] = res;
  row[C_FORCE_RESIDUAL] = equilibrium;
}

static double wall_clock(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* The dead loads at load factor *user for the static solver: the weights and the loads at
 * their points (as apply_loads). */
static int static_loads(const Model *m, const SimData *d, void *user, PhysLoad *out) {
  const double s = *(const double *)user;
  int n = 0;
  for (int i = 0; i < m->nbody; i++) {
    if (m->body[model_root(m, i)].fixed) continue;
    PhysLoad *l = &out[n++];
    memset(l, 0, sizeof *l);
    l->body = i;
    v3_copy(l->point, d->pose[i].p);
    v3_scale(l->force, m->test.gravity, m->body[i].mass);
  }
  for (int k = 0; k < m->nload; k++) {
    const ModelLoad *ld = &m->load[k];
    PhysLoad *l = &out[n++];
    l->body = ld->body;
    pose_apply(l->point, &d->pose[ld->body], ld->at);
    v3_scale(l->force, ld->force, s);
    v3_scale(l->torque, ld->moment, s);
  }
  return n;
}

typedef struct {
  const Model *m;
  SimData *d;
  const ScenarioHooks *hooks;
  const WheelChannels *wc;
  Channels *ch;
  double start, last_report;
  double speed, turning, res, reaction[3];
  SimResidual eq;
} Rig;

/* Dynamic: steps from d->t with the loads on their ramp until settled: for settle.steps steps in
 * a row slower than the settle tolerances, the equilibrium residual and the balance of loads
 * and reactions both below settle.force. 1 settled, 0 not by test.max_time, -1 error. */
static int settle_dynamic(Rig *g, ScenarioResult *result, char *err, size_t errlen) {
  const Model *m = g->m;
  SimData *d = g->d;
  const ModelTest *t = &m->test;
  int calm = 0;
  const long max_steps = (long)ceil(t->max_time / t->step - 1e-9);
  while (d->steps < max_steps) {
    const double s = load_factor(t, d->t + t->step);
    apply_loads(m, d, s);
    if (sim_step(m, d, err, errlen)) return -1;
    g->speed = sim_max_speed(m, d, &g->turning);
    g->res = residual(m, d, g->reaction);
    apply_loads(m, d, s); /* the same loads at the poses now: the equilibrium of the state reached */
    if (sim_residual(m, d, (const double(*)[6])d->ext, &g->eq, err, errlen)) return -1;
    const int loaded = d->t >= t->ramp;
    calm = (loaded && g->speed < t->settle_velocity && g->turning < t->settle_angular && g->res < t->settle_force &&
            g->eq.force < t->settle_force) ? calm + 1 : 0;
    const int done = calm >= t->settle_steps || d->steps == max_steps;
    if (done || d->steps % t->record_every == 0) {
      record(m, d, g->wc, g->ch, s, g->speed, g->res, g->eq.force, g->reaction);
      if (scenario_frame(g->hooks, d, g->ch, err, errlen)) return -1;
    }
    if (calm >= t->settle_steps) {
      result->settle_time = d->t;
      return 1;
    }
    const double now = wall_clock();
    if (g->hooks && g->hooks->progress && now - g->last_report > 0.5) {
      const ScenarioProgressInfo info = {"settling", 0, 0, "load factor", s, "", d->t, t->max_time, g->eq.force,
                                         t->settle_force};
      g->hooks->progress(g->hooks->user, &info);
      g->last_report = now;
    }
  }
  return 0;
}

/* Static: the equilibrium at every recorded time of the ramp (every output_step, until the
 * full load), each from the one before by the static solver. A load step that does not
 * converge falls back to settle_dynamic from the last equilibrium. 1 settled, 0 not, -1 error. */
static int solve_static(Rig *g, ScenarioResult *result, char *err, size_t errlen) {
  const Model *m = g->m;
  SimData *d = g->d;
  const ModelTest *t = &m->test;
  const double dt = t->record_every * t->step;
  const long n = t->ramp > 0.0 ? (long)fmax(1.0, ceil(t->ramp / dt - 1e-9)) : 1;
  for (long k = 1; k <= n; k++) {
    double s = load_factor(t, (double)k * dt);
    const SimLoads loads = {static_loads, &s};
    SimPoint *p = sim_add_point(d);
    if (!p) {
      snprintf(err, errlen, "out of memory for the points");
      return -1;
    }
    p->input = s;
    const int rc = sim_static_solve(m, d, &loads, p, err, errlen);
    if (rc < 0) return -1;
    if (rc == 0) { /* from the last equilibrium, in time */
      p->fallback = 1;
      d->steps = (k - 1) * t->record_every;
      d->t = (double)d->steps * t->step;
      const int ok = settle_dynamic(g, result, err, errlen);
      if (ok < 0) return -1;
      p->method = SIM_POINT_DYNAMIC;
      p->settled = sim_point_stable(m, d->pose, p) && ok; /* at rest on an unstable equilibrium: not settled */
      p->steps = d->steps;
      p->force_residual = g->eq.force;
      return p->settled;
    }
    g->speed = g->turning = 0.0;
    g->res = residual(m, d, g->reaction);
    g->eq.force = p->force_residual;
    record(m, d, g->wc, g->ch, s, 0.0, g->res, p->force_residual, g->reaction);
    g->ch->data[(g->ch->rows - 1) * (size_t)g->ch->nchan + C_TIME] = (double)k * dt; /* on the ramp: no time passes */
    if (scenario_frame(g->hooks, d, g->ch, err, errlen)) return -1;
    if (!p->settled) return 0; /* an unstable equilibrium (a beam past torsional buckling) */
  }
  return 1;
}

/* The loads are lateral forces at the two contact patches, in phase (the lateral test): 1. */
static int lateral_at_patches(const Model *m) {
  if (m->nwheel != 2 || m->nload < 2 || m->wheel[0].patch_point < 0 || m->wheel[1].patch_point < 0) return 0;
  int side_seen[2] = {0, 0};
  for (int l = 0; l < m->nload; l++) {
    const ModelLoad *ld = &m->load[l];
    if (ld->force[0] != 0.0 || ld->force[2] != 0.0 || v3_norm(ld->moment) != 0.0 || ld->force[1] <= 0.0) return 0;
    int side = -1;
    for (int w = 0; w < 2; w++) {
      const ModelPoint *p = &m->point[m->wheel[w].patch_point];
      if (p->body == ld->body && v3_dist(p->p, ld->at) < 1e-9) side = w;
    }
    if (side < 0) return 0;
    side_seen[side] = 1;
  }
  return side_seen[0] && side_seen[1];
}

/* The force-based roll centre height (m, above the contact patches) of the lateral test: the
 * pads hold the axle, so the roll moment of the lateral forces about the roll centre comes out
 * as the pads' vertical load transfer: h = -T d((F_L - F_R) / 2) / d(sum F_y), T the pads'
 * track (the wheel centres'), a least-squares slope over the load steps (the static solver's
 * equilibria; the dynamic solver's rows are not, so NAN). */
static double force_roll_centre(const Model *m, const Channels *ch, const WheelChannels *wc) {
  if (!m->test.static_solver || ch->rows < 2) return NAN;
  double total = 0.0;
  for (int l = 0; l < m->nload; l++) total += m->load[l].force[1];
  Fit f = {0, 0, 0, 0, 0};
  for (size_t r = 0; r < ch->rows; r++) {
    const double *row = ch->data + r * (size_t)ch->nchan;
    fit_add(&f, row[C_LOAD] * total, 0.5 * (row[wc->first + WC_FL] - row[wc->first + WC_FR]));
  }
  return -wc->track * fit_slope(&f);
}

int scenario_static_load(const Model *m, SimData *d, const ScenarioHooks *hooks, Channels *ch,
                         KpiSet *kpi, ScenarioResult *result, char *err, size_t errlen) {
  const ModelTest *t = &m->test;
  memset(result, 0, sizeof *result);
  add_channels(ch);
  WheelChannels wc = {0}; /* a model with wheels (a CTBA on its pads): what the K&C rig measures */
  if (m->nwheel == 2 && wheel_channels_add(m, ch, &wc)) {
    snprintf(err, errlen, "static_load: more than %d channels", CHANNELS_MAX);
    return -1;
  }
  Rig g = {m, d, hooks, &wc, ch, wall_clock(), 0.0, 0.0, 0.0, 1.0, {0, 0, 0}, {1.0, 0.0, 0.0, -1}};
  g.last_report = g.start;
  const int ok = t->static_solver ? solve_static(&g, result, err, errlen) : settle_dynamic(&g, result, err, errlen);
  if (ok < 0) return -1;
  result->settled = ok;
  if (!t->static_solver) {
    SimPoint *p = sim_add_point(d);
    if (!p) {
      snprintf(err, errlen, "out of memory for the points");
      return -1;
    }
    p->input = load_factor(t, d->t);
    p->method = SIM_POINT_DYNAMIC;
    p->settled = sim_point_stable(m, d->pose, p) && ok;
    result->settled = p->settled;
    p->steps = d->steps;
    p->force_residual = g.eq.force;
  }
  for (int k = 0; k < d->npoint; k++) result->force_residual = fmax(result->force_residual, d->point[k].force_residual);
  result->npoint = d->npoint;
  result->point = d->point;
  result->velocity_residual = g.speed;
  result->angular_residual = g.turning;
  result->wall_time = wall_clock() - g.start;

  if (ch->rows == 0) {
    snprintf(err, errlen, "static_load: no step was recorded");
    return -1;
  }
  const double *last = ch->data + (ch->rows - 1) * (size_t)ch->nchan;
  if (t->probe_is_rotation)
    kpi_set(kpi, "twist_angle_deg", "deg", last[C_ROT] * RAD2DEG);
  else
    kpi_set(kpi, "tip_displacement_mm", "mm", last[C_DISP] * 1e3);
  if (result->settled && result->settle_time > 0.0) kpi_set(kpi, "settle_time_s", "s", result->settle_time);
  if (lateral_at_patches(m)) {
    const double h = force_roll_centre(m, ch, &wc);
    if (isfinite(h)) kpi_set(kpi, "roll_centre_height_force_mm", "mm", 1e3 * h);
  }
  if (hooks && hooks->log) {
    for (int k = 0; k < d->npoint; k++) scenario_log_point(hooks->log, k, "load factor", "", 1.0, &d->point[k]);
    fprintf(hooks->log, "static_load: %s, %s solver, %ld steps (%.6g s), max speed %.3g mm/s, largest equilibrium "
            "residual %.3g, loads against reactions %.3g (settle.force %.3g)\n",
            result->settled ? "settled" : "NOT settled", t->static_solver ? "static" : "dynamic", d->steps, d->t,
            g.speed * 1e3, result->force_residual, g.res, t->settle_force);
  }
  return 0;
}
