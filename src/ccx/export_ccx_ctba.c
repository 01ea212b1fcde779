/* export_ccx_ctba.c: Model (a CTBA on the wheel travel rig, or on its pads under a static
 * load) -> CcxCtbaJob, and the rig's channels and KPIs (or its static state) from the CalculiX
 * results.
 *
 * Mapping: each arm with everything welded to it is one rigid part; the pivot bush's six laws
 * become their stiffness at zero deflection (a table law: its tangent at 0, flagged in
 * bush_tangent); the coil spring its stiffness at the design length (the linear deck has no
 * preload, flagged in preloaded, nor gravity; the NLGEOM deck has its free length and the
 * parts' masses); the rig's quasi-static points become one step per distinct input value. The channels and KPIs below repeat the
 * definitions of src/scenario/wheel_travel.c (roll angle atan((zL - zR) / T), roll torque
 * (FL - FR) T / 2, least-squares slopes over every point of the path, the trailing-arm
 * axial force as the bush's force on the arm along the current wheel centre -> pivot line,
 * toe and camber from the knuckle's spin axis). A static_load rig's loads become the job's
 * loads on the arms' rigid parts at their points, in one step at the design height (NLGEOM:
 * after the step of the preload and gravity); its state is compared from the design position,
 * CalculiX's from the step and the rig's from its channels' last row, with the same toe and
 * camber definitions (less their design values). A tyre (the rig's pad holding a pad body tied
 * to the knuckle at the wheel centre by the tyre's bush) becomes the actuator truss's stiffness:
 * the tyre's vertical rate in series with the rig's actuator (the pad body is free in x, y and
 * the rotations, so no other rate of the tyre carries a load); linear deck only. */
#include "ccx/export_ccx_ctba.h"

#include "util/fit.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define RAD2DEG (180.0 / M_PI)

static double point_input(const ModelTest *t, int k) { return model_test_input(t, (double)k / (t->points - 1)); }

#define SAME_INPUT 1e-9 /* m: inputs this close are one step */

static int step_of(const CcxCtbaExport *x, double u) {
  for (int j = 0; j < x->job.nstep; j++)
    if (fabs(x->step_input[j] - u) <= SAME_INPUT) return j;
  return -1;
}

static void world_point(const Model *m, int body, const double p[3], double out[3]) {
  pose_apply(out, &m->body[body].pose0, p);
}

static int make_side(const Model *m, int w, CcxCtbaExport *x, char *err, size_t errlen) {
  const ModelWheel *wh = &m->wheel[w];
  CcxCtbaSide *s = &x->job.side[w];
  const char *tag = w ? "right" : "left";
  if (wh->pivot < 0 || m->force[wh->pivot].type != FORCE_BUSH) {
    snprintf(err, errlen, "export-ccx: the %s wheel has no pivot bush", tag);
    return -1;
  }
  const Bush *b = &m->force[wh->pivot].bush;
  const int arm = model_root(m, b->body_b);
  if (!m->body[model_root(m, b->body_a)].fixed) {
    snprintf(err, errlen, "export-ccx: the %s pivot bush must be carried by the ground", tag);
    return -1;
  }
  if (model_root(m, m->point[wh->centre].body) != arm) {
    snprintf(err, errlen, "export-ccx: the %s wheel centre is not on the arm of its pivot bush", tag);
    return -1;
  }
  /* the bush frame: frame_a on the ground (world) */
  Pose fa;
  pose_mul(&fa, &m->body[b->body_a].pose0, &b->frame_a);
  v3_copy(s->pivot, fa.p);
  for (int i = 0; i < 3; i++) q_axis(s->bush_axes[i], fa.q, i);
  for (int i = 0; i < 6; i++) {
    double slope;
    law_eval(&b->law[i], 0.0, &slope, NULL);
    s->bush_k[i] = slope > 0.0 ? slope : 0.0;
    x->bush_tangent |= b->law[i].tabular;
  }
  v3_copy(s->wheel_centre, m->point[wh->centre].world0);
  v3_copy(x->design_centre[w], s->wheel_centre);
  v3_copy(x->design_pivot[w], s->pivot);
  q_rotate(x->spin_axis[w], m->body[m->point[wh->centre].body].pose0.q, wh->spin_axis);
  /* the coil spring: ground -> this arm */
  int found = 0;
  for (int f = 0; f < m->nforce; f++) {
    const ModelForce *fe = &m->force[f];
    if (fe->type != FORCE_SPRING) continue;
    const LineEnds *e = &fe->spring.ends;
    if (model_root(m, e->body_b) != arm) continue;
    if (!m->body[model_root(m, e->body_a)].fixed || found) {
      snprintf(err, errlen, "export-ccx: the %s arm needs exactly one spring, from the ground", tag);
      return -1;
    }
    world_point(m, e->body_a, e->pa, s->spring_top);
    world_point(m, e->body_b, e->pb, s->seat);
    double slope;
    law_eval(&fe->spring.law, fe->spring.free_length - v3_dist(s->spring_top, s->seat), &slope, NULL);
    s->spring_k = slope;
    s->spring_free_length = fe->spring.free_length;
    x->spring_tangent |= fe->spring.law.tabular;
    x->preloaded |= fe->spring.free_length != v3_dist(s->spring_top, s->seat);
    found = 1;
  }
  if (!found) {
    snprintf(err, errlen, "export-ccx: the %s arm has no coil spring", tag);
    return -1;
  }
  return 0;
}

/* The NLGEOM deck's point masses: every free body but the torsion beam's nodes (the shell
 * carries its own weight) on the arm it is welded to, at its centre of mass. */
static int add_masses(const Model *m, const ModelBeam *b, const int arm[2], CcxCtbaExport *x, char *err,
                      size_t errlen) {
  for (int i = 0; i < m->nbody; i++) {
    const ModelBody *bd = &m->body[i];
    if (bd->fixed || (i >= b->first_body && i <= b->first_body + b->elements)) continue;
    const int root = model_root(m, i), w = root == arm[0] ? 0 : root == arm[1] ? 1 : -1;
    if (w < 0) {
      snprintf(err, errlen, "export-ccx: body %s is on neither trailing arm; the whole-axle deck has no place for it",
               bd->name);
      return -1;
    }
    CcxCtbaSide *s = &x->job.side[w];
    if (s->nmass >= CCX_CTBA_MAX_MASSES) {
      snprintf(err, errlen, "export-ccx: more than %d bodies on one arm", CCX_CTBA_MAX_MASSES);
      return -1;
    }
    v3_copy(s->mass_at[s->nmass], bd->pose0.p);
    s->mass[s->nmass++] = bd->mass;
  }
  for (int i = b->first_body; i <= b->first_body + b->elements; i++) x->beam_mass += m->body[i].mass;
  return 0;
}

/* A wheel_travel test: one step per distinct input value of its quasi-static points. */
static int travel_steps(const Model *m, CcxCtbaExport *x, char *err, size_t errlen) {
  CcxCtbaJob *j = &x->job;
  if (m->test.dynamic) {
    snprintf(err, errlen, "export-ccx: the whole-axle deck is static: the wheel_travel test must be quasi-static");
    return -1;
  }
  if (m->test.travel != TRAVEL_OPPOSITE && m->test.travel != TRAVEL_PARALLEL) {
    snprintf(err, errlen, "export-ccx: the whole-axle deck has the opposite and parallel travel cases, not %s",
             model_travel_name(&m->test));
    return -1;
  }
  if (m->test.input == INPUT_FILE) {
    snprintf(err, errlen, "export-ccx: the whole-axle deck takes a sine, ramp or table input, not a load-case file");
    return -1;
  }
  const double sign = model_travel_sign(&m->test, 1);
  for (int k = 0; k < m->test.points; k++) {
    const double u = point_input(&m->test, k);
    if (step_of(x, u) >= 0) continue;
    if (j->nstep >= CCX_CTBA_MAX_STEPS) {
      snprintf(err, errlen, "export-ccx: the rig's points have more than %d distinct inputs (use fewer test.points)",
               CCX_CTBA_MAX_STEPS);
      return -1;
    }
    x->step_input[j->nstep] = u;
    j->travel[j->nstep][0] = u;
    j->travel[j->nstep][1] = sign * u;
    j->nstep++;
  }
  return 0;
}

/* Load l of the model on the arm's rigid part (side), or -1 with a message: the deck holds
 * loads on the arms and what is welded to them (the beam's end nodes too), not on a wheel's
 * spinning body (the deck has no bearing). */
static int load_side(const Model *m, const int arm[2], int l, char *err, size_t errlen) {
  const ModelLoad *ld = &m->load[l];
  const ModelBody *b = &m->body[ld->body];
  const int root = model_root(m, ld->body), side = root == arm[0] ? 0 : root == arm[1] ? 1 : -1;
  if (side < 0 || b->hinge) {
    snprintf(err, errlen, "export-ccx: load %d acts on %s, %s (the whole-axle deck takes loads on the arms and the "
             "parts welded to them)", l + 1, b->name, b->hinge ? "a wheel on its bearing" : "which is on neither trailing arm");
    return -1;
  }
  return side;
}

/* A static_load test: the pads at the design height (as the rig's actuators hold them) and the
 * rig's loads at their points (dead loads, as the rig applies them), in one step (NLGEOM: after
 * the step of the preload and gravity). */
static int load_steps(const Model *m, const int arm[2], CcxCtbaExport *x, char *err, size_t errlen) {
  CcxCtbaJob *j = &x->job;
  if (m->nload > CCX_CTBA_MAX_LOADS) {
    snprintf(err, errlen, "export-ccx: %d loads; the whole-axle deck takes at most %d", m->nload, CCX_CTBA_MAX_LOADS);
    return -1;
  }
  for (int l = 0; l < m->nload; l++) {
    const int side = load_side(m, arm, l, err, errlen);
    if (side < 0) return -1;
    CcxCtbaLoad *c = &j->load[l];
    const ModelLoad *ld = &m->load[l];
    c->side = side;
    world_point(m, ld->body, ld->at, c->at);
    v3_copy(c->force, ld->force);
    v3_copy(c->moment, ld->moment);
  }
  j->nload = m->nload;
  /* travel 0 (the design height) in every step; the NLGEOM deck's first step is the springs'
   * preload and gravity, the loads come on top of them in the second */
  j->nstep = j->nlgeom ? 2 : 1;
  j->load_step = j->nstep - 1;
  x->static_load = 1;
  return 0;
}

int export_ccx_ctba_job(const Model *m, double mesh_size, int nlgeom, CcxCtbaExport *x, char *err, size_t errlen) {
  memset(x, 0, sizeof *x);
  if (m->nwheel != 2 || (m->test.type != TEST_WHEEL_TRAVEL && m->test.type != TEST_STATIC_LOAD)) {
    snprintf(err, errlen, "export-ccx: a whole-axle deck needs a CTBA with a wheel_travel or static_load test");
    return -1;
  }
  for (int w = 0; w < 2; w++)
    if (m->wheel[w].pad_point != m->wheel[w].centre) {
      const int pad = m->point[m->wheel[w].pad_point].body;
      if (nlgeom) {
        snprintf(err, errlen, "export-ccx: the NLGEOM deck holds the wheel centres: a ctba with 'tyre' takes the linear "
                 "deck (no --nlgeom)");
        return -1;
      }
      if (!(m->wheel[w].pad_compliance > 0.0) || v3_dist(m->body[pad].pose0.p, m->point[m->wheel[w].centre].world0) > 1e-9) {
        snprintf(err, errlen, "export-ccx: the %s pad is neither at the wheel centre nor a tyre's pad body under it",
                 w ? "right" : "left");
        return -1;
      }
    }
  int beam = -1;
  for (int b = 0; b < m->nbeam && beam < 0; b++)
    if (m->beam[b].thin_walled) beam = b;
  if (beam < 0) {
    snprintf(err, errlen, "export-ccx: the model has no torsion beam");
    return -1;
  }
  for (int w = 0; w < 2; w++) {
    if (make_side(m, w, x, err, errlen)) return -1;
    if (m->wheel[w].pad_point != m->wheel[w].centre) { /* a tyre in series with the rig's actuator */
      x->job.side[w].support_k = 1.0 / (m->wheel[w].pad_compliance + 1.0 / m->actuator[w].k);
      x->tyres = 1;
    }
  }
  const ModelBeam *b = &m->beam[beam];
  const int start = b->first_body, end = b->first_body + b->elements;
  const int arm[2] = {model_root(m, m->force[m->wheel[0].pivot].bush.body_b),
                      model_root(m, m->force[m->wheel[1].pivot].bush.body_b)};
  const int rs = model_root(m, start), re = model_root(m, end);
  if (!((rs == arm[0] && re == arm[1]) || (rs == arm[1] && re == arm[0]))) {
    snprintf(err, errlen, "export-ccx: the torsion beam %s must be welded to both arms, one end each", b->name);
    return -1;
  }
  CcxCtbaJob *j = &x->job;
  j->start_side = rs == arm[0] ? 0 : 1;
  CcxBeamJob *bj = &j->beam;
  if (export_ccx_beam_shell(b, mesh_size, x->station, bj, err, errlen)) return -1;
  /* The linear deck's spiders make the beam's ends rigid. Toe is far more sensitive to what is
   * left of their compliance than the torsion beam tests are: CalculiX's roll steer at 20 mm
   * shells is 0.007453 / 0.009410 / 0.009664 / 0.009688 deg/deg with spokes at 1e3 / 1e4 / 1e5 /
   * 1e6 x E (1e7: ill-conditioned), while the roll stiffness moves by < 0.1 %. 1e5 is within
   * 0.25 % of the limit and well conditioned. */
  bj->spoke_stiffness_factor = CCX_CTBA_SPOKE_FACTOR;
  world_point(m, start, m->body[start].anchor, j->beam_start);
  world_point(m, end, m->body[end].anchor, bj->hub);
  x->gravity = v3_norm(m->test.gravity) > 0.0;
  if (nlgeom) {
    j->nlgeom = 1;
    v3_copy(j->gravity, m->test.gravity);
    if (add_masses(m, b, arm, x, err, errlen)) return -1;
  }
  x->test = m->test;
  x->track = x->design_centre[0][1] - x->design_centre[1][1];
  return m->test.type == TEST_WHEEL_TRAVEL ? travel_steps(m, x, err, errlen) : load_steps(m, arm, x, err, errlen);
}

/* Toe (positive toe-in) and camber (positive top outward) of wheel w from its spin axis a
 * (outward, world), as src/channels/wheel_channels.c measures them. */
static void toe_camber(const double a[3], int w, double *toe, double *camber) {
  const double out = w == 0 ? a[1] : -a[1];
  *toe = atan2(a[0], out);
  *camber = atan2(-a[2], out);
}

/* The channels of one point from its step. */
static void point_from_step(const CcxCtbaExport *x, const CcxCtbaStep *st, double u, CcxCtbaPoint *p) {
  memset(p, 0, sizeof *p);
  p->input = u;
  for (int w = 0; w < 2; w++) {
    p->z[w] = st->wheel_centre_u[w][2];
    p->force[w] = st->actuator_force[w];
    double c[3], pv[3], axis[3], q[4], a[3];
    v3_add(c, x->design_centre[w], st->wheel_centre_u[w]);
    v3_add(pv, x->design_pivot[w], st->pivot_u[w]);
    v3_sub(axis, pv, c);
    p->axial_force[w] = v3_dot(st->bush_force[w], axis) / v3_norm(axis);
    q_from_rotvec(q, st->rotation[w]);
    q_rotate(a, q, x->spin_axis[w]);
    toe_camber(a, w, &p->toe[w], &p->camber[w]);
  }
  p->roll = atan((p->z[0] - p->z[1]) / x->track);
  p->torque = (p->force[0] - p->force[1]) * x->track / 2.0;
}

int export_ccx_ctba_result(const CcxCtbaExport *x, const CcxCtbaInfo *info, const char *dat_path, CcxCtbaPoint *points,
                           CcxCtbaKpis *kpi, char *err, size_t errlen) {
  if (x->static_load) {
    snprintf(err, errlen, "export-ccx: a static_load job has no quasi-static points (export_ccx_ctba_static_result)");
    return -1;
  }
  CcxCtbaStep st[CCX_CTBA_MAX_STEPS];
  for (int j = 0; j < x->job.nstep; j++)
    if (ccx_read_ctba_step(dat_path, info, j, &st[j], err, errlen)) return -1;
  Fit f[3];
  memset(f, 0, sizeof f);
  double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
  const int opposite = x->test.travel == TRAVEL_OPPOSITE;
  for (int k = 0; k < x->test.points; k++) {
    const double u = point_input(&x->test, k);
    const int j = step_of(x, u);
    if (j < 0) {
      snprintf(err, errlen, "export-ccx: point %d (input %g m) has no step", k, u);
      return -1;
    }
    CcxCtbaPoint p;
    point_from_step(x, &st[j], u, &p);
    if (points) points[k] = p;
    if (opposite) {
      const double phi = p.roll * RAD2DEG;
      fit_add(&f[0], phi, p.torque);
      fit_add(&f[1], phi, 0.5 * (p.toe[0] - p.toe[1]) * RAD2DEG);
      fit_add(&f[2], phi, 0.5 * (p.camber[0] - p.camber[1]) * RAD2DEG);
    } else {
      const double z = 0.5 * (p.z[0] + p.z[1]) * 1e3;
      fit_add(&f[0], z, 0.5 * (p.force[0] + p.force[1]));
      fit_add(&f[1], z, 0.5 * (p.toe[0] + p.toe[1]) * RAD2DEG);
      fit_add(&f[2], z, 0.5 * (p.camber[0] + p.camber[1]) * RAD2DEG);
    }
    for (int w = 0; w < 2; w++) lo[w] = fmin(lo[w], p.axial_force[w]), hi[w] = fmax(hi[w], p.axial_force[w]);
  }
  memset(kpi, 0, sizeof *kpi);
  if (opposite) {
    kpi->roll_stiffness = fit_slope(&f[0]);
    kpi->roll_steer = fit_slope(&f[1]);
    kpi->roll_camber = fit_slope(&f[2]);
    kpi->wheel_rate = kpi->ride_steer = kpi->ride_camber = NAN;
  } else {
    kpi->wheel_rate = fit_slope(&f[0]);
    kpi->ride_steer = fit_slope(&f[1]);
    kpi->ride_camber = fit_slope(&f[2]);
    kpi->roll_stiffness = kpi->roll_steer = kpi->roll_camber = NAN;
  }
  for (int w = 0; w < 2; w++) kpi->axial_force_p2p[w] = hi[w] - lo[w];
  return 0;
}

/* The probe's displacement or rotation along the first load (static_load.c's tip_displacement,
 * tip_rotation). */
static void probe_along(const CcxCtbaExport *x, CcxCtbaStatic *out) {
  out->probe_along = v3_dot(x->test.probe_is_rotation ? out->probe_rot : out->probe_u, x->test.probe_dir);
}

int export_ccx_ctba_static_result(const CcxCtbaExport *x, const CcxCtbaInfo *info, const char *dat_path,
                                  CcxCtbaStatic *out, char *err, size_t errlen) {
  memset(out, 0, sizeof *out);
  if (!x->static_load || x->job.nload < 1) {
    snprintf(err, errlen, "export-ccx: not a static_load job");
    return -1;
  }
  CcxCtbaStep st;
  if (ccx_read_ctba_step(dat_path, info, x->job.nstep - 1, &st, err, errlen)) return -1;
  for (int w = 0; w < 2; w++) {
    double q[4], a[3], toe0, camber0;
    q_from_rotvec(q, st.rotation[w]);
    q_rotate(a, q, x->spin_axis[w]);
    toe_camber(a, w, &out->toe[w], &out->camber[w]);
    toe_camber(x->spin_axis[w], w, &toe0, &camber0);
    out->toe[w] -= toe0;
    out->camber[w] -= camber0;
    out->centre_x[w] = st.wheel_centre_u[w][0];
    out->centre_z[w] = st.wheel_centre_u[w][2];
    out->actuator_force[w] = st.actuator_force[w];
  }
  out->track_change = st.wheel_centre_u[0][1] - st.wheel_centre_u[1][1];
  v3_copy(out->probe_u, st.load_u[0]);
  v3_copy(out->probe_rot, st.rotation[x->job.load[0].side]);
  probe_along(x, out);
  return 0;
}

/* Channel `name` of the last row of ch (SI) into *v; -1 with a message if it is missing. */
static int last_of(const Channels *ch, const char *name, double *v, char *err, size_t errlen) {
  const int c = channels_find(ch, name);
  if (c < 0 || ch->rows == 0) {
    snprintf(err, errlen, "export-ccx: the run has no channel %s", name);
    return -1;
  }
  *v = ch->data[(ch->rows - 1) * (size_t)ch->nchan + (size_t)c];
  return 0;
}

int export_ccx_ctba_static_of_run(const CcxCtbaExport *x, const Channels *ch, CcxCtbaStatic *out, char *err,
                                  size_t errlen) {
  static const char *const side[2] = {"L", "R"}, *const tip[3] = {"x", "y", "z"};
  memset(out, 0, sizeof *out);
  char name[48];
  for (int w = 0; w < 2; w++) {
    double toe0, camber0;
    toe_camber(x->spin_axis[w], w, &toe0, &camber0);
    double *const v[5] = {&out->toe[w], &out->camber[w], &out->centre_x[w], &out->centre_z[w], &out->actuator_force[w]};
    static const char *const what[5] = {"toe_", "camber_", "wheel_centre_x_", "wheel_centre_z_", "actuator_force_"};
    for (int i = 0; i < 5; i++) {
      snprintf(name, sizeof name, "%s%s", what[i], side[w]);
      if (last_of(ch, name, v[i], err, errlen)) return -1;
    }
    out->toe[w] -= toe0;
    out->camber[w] -= camber0;
  }
  if (last_of(ch, "track_change", &out->track_change, err, errlen)) return -1;
  for (int k = 0; k < 3; k++) {
    snprintf(name, sizeof name, "tip_d%s", tip[k]);
    if (last_of(ch, name, &out->probe_u[k], err, errlen)) return -1;
    snprintf(name, sizeof name, "tip_r%s", tip[k]);
    if (last_of(ch, name, &out->probe_rot[k], err, errlen)) return -1;
  }
  probe_along(x, out);
  return 0;
}
