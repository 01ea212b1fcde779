/* export_ccx_ctba.c: Model (a CTBA on the wheel travel rig) -> CcxCtbaJob, and the rig's
 * channels and KPIs from the CalculiX results.
 *
 * Mapping: each arm with everything welded to it is one rigid part; the pivot bush's six laws
 * become their stiffness at zero deflection (a table law: its tangent at 0, flagged in
 * bush_tangent); the coil spring its stiffness at the design length (the linear deck has no
 * preload, flagged in preloaded, nor gravity; the NLGEOM deck has its free length and the
 * parts' masses); the rig's quasi-static points become one step per distinct input value. The channels and KPIs below repeat the
 * definitions of src/scenario/wheel_travel.c (roll angle atan((zL - zR) / T), roll torque
 * (FL - FR) T / 2, least-squares slopes over every point of the path, the trailing-arm
 * axial force as the bush's force on the arm along the current wheel centre -> pivot line,
 * toe and camber from the knuckle's spin axis). */
#include "output/export_ccx_ctba.h"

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

int export_ccx_ctba_job(const Model *m, double mesh_size, int nlgeom, CcxCtbaExport *x, char *err, size_t errlen) {
  memset(x, 0, sizeof *x);
  if (m->nwheel != 2 || m->test.type != TEST_WHEEL_TRAVEL) {
    snprintf(err, errlen, "export-ccx: a whole-axle deck needs a CTBA with a wheel_travel test");
    return -1;
  }
  if (m->test.dynamic) {
    snprintf(err, errlen, "export-ccx: the whole-axle deck is static: the wheel_travel test must be quasi-static");
    return -1;
  }
  int beam = -1;
  for (int b = 0; b < m->nbeam && beam < 0; b++)
    if (m->beam[b].thin_walled) beam = b;
  if (beam < 0) {
    snprintf(err, errlen, "export-ccx: the model has no torsion beam");
    return -1;
  }
  for (int w = 0; w < 2; w++)
    if (make_side(m, w, x, err, errlen)) return -1;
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
  if (m->test.travel == TRAVEL_SINGLE) {
    snprintf(err, errlen, "export-ccx: the whole-axle deck has the opposite and parallel travel cases, not single");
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
    const double out = w == 0 ? a[1] : -a[1];
    p->toe[w] = atan2(a[0], out);
    p->camber[w] = atan2(-a[2], out);
  }
  p->roll = atan((p->z[0] - p->z[1]) / x->track);
  p->torque = (p->force[0] - p->force[1]) * x->track / 2.0;
}

int export_ccx_ctba_result(const CcxCtbaExport *x, const CcxCtbaInfo *info, const char *dat_path, CcxCtbaPoint *points,
                           CcxCtbaKpis *kpi, char *err, size_t errlen) {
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
