/* statics.c: a static equilibrium of the model by Newton's method (test.solver: static).
 *
 * The unknowns are the multibodies' own coordinates q, posed through Bullet's Featherstone
 * kinematics (phys_displace): a free base's rotation (a world rotation vector about its origin)
 * and translation, each revolute joint's angle. The equations are the equilibrium residual's
 * (equilibrium.c): the static generalised forces
 *     r(q) = sum_i S_i^T (dead loads on body i) + sum_rows J^T (bias - k C) = 0
 * of the same rows and element laws the dynamic step uses, at rest (no damping, no dampers),
 * with the actuators holding their targets. Newton's method on r:
 *     K(q) dq = r(q),   q <- q + alpha dq,
 * K = -dr/dq the analytic tangent (physics/statics.c): the rows' sum k J^T J plus the
 * geometric stiffness of the co-rotated rows, of the dead loads and of the multibodies'
 * kinematics, its symmetric part; coordinates without stiffness (a wheel's spin) are held.
 * alpha starts at 1 and is halved (at most MAX_HALVINGS times) while the step does not reduce
 * the residual, measured as the displacement it stands for: the simplified correction
 * K(q)^-1 r(q + alpha dq) with the same tangent must be shorter than (1 - alpha/2) |dq| (the
 * natural monotonicity test, Deuflhard 2004; both in the correction's norm below, 2-norm). A
 * norm of r itself would be ruled by the stiffest rows: after a step that bends a beam, the
 * chord's second-order stretch gives the axial rows a large force that a micrometre undoes.
 * If the tangent is not positive definite (a compressive preload larger than the stiffness it
 * rests on, or a structure loaded past a buckling load), the step is taken with its material
 * part alone.
 *
 * Converged when both
 *     the equilibrium residual (equilibrium.c's norm)      < test.settle.force, and
 *     the correction max_j |dq_j| / w'_j (w'_j = L for a translation, 1 for a rotation: the
 *       largest move the next Newton step would make, relative to the model's size)
 *                                                           < test.settle.correction,
 * both reported per point; at most MAX_ITERATIONS steps. After a step the simplified correction
 * at the new state (the last tangent's, which the step's test has just computed) is the
 * correction measured: when it and the residual pass, the point is converged without a tangent
 * of its own (one assembly and factorisation a point fewer); else the next step's correction,
 * with a fresh tangent, is tested as before it. A point that does not converge is put back
 * where it started, for the caller to settle dynamically.
 *
 * Tangents are kept (modified Newton; the convergence test above unchanged): assembling and
 * factorising one costs about two residuals, and between nearby states it barely changes. A
 * point's first correction uses the factor kept from the point before (the tangent there
 * times the increment of the targets or loads: a tangent predictor), and after a full step
 * whose simplified correction contracted by theta = |bar| / |dq| < 1 with
 * correction(bar) theta^KEEP_STEPS below test.settle.correction, that correction is the next
 * step's with the same factor; else the next step makes a fresh tangent, as does a step with a
 * kept tangent that fails the monotonicity test (from its base, before any halving). Halving
 * is done only with a tangent of the state it starts from. SimPoint.tangents counts the
 * tangents a point made.
 *
 * A secant predictor (continuation) starts a point where the last two points' path leads: the
 * last point's whole move times the ratio of the input increments (the travel, or the load
 * factor; at most MAX_PREDICTION), when the two points before were solved here one after the
 * other (SimData.pred_*; the secant trials of one roll point count as one move). Its first
 * correction tries the kept tangent; when that fails there the run's later predicted points
 * make a fresh one at once (SimData.pred_fresh: a beam's chord stretch makes the residual of
 * an extrapolated state one that only a tangent of its own undoes). A predicted point that
 * does not converge is solved again from the point before without it. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sim/sim.h"

#define MAX_ITERATIONS 50
#define MAX_HALVINGS 20
#define MAX_PREDICTION 2.0 /* the predictor's largest input increment against the last one's */
#ifndef KEEP_STEPS
#define KEEP_STEPS 2 /* a tangent is kept while its contraction reaches the tolerance within this many steps */
#endif

/* d->pose and d->vel from the world (after a displacement or a restore). */
static void sense(const Model *m, SimData *d) {
  for (int i = 0; i < m->nbody; i++) {
    phys_get_pose(d->world, i, &d->pose[i]);
    memset(d->vel[i], 0, sizeof d->vel[i]);
  }
}

/* The dead loads at the poses now into d->loads (returns how many) and, as forces and torques
 * at the bodies' origins, into d->load_ext. */
static int dead_loads(const Model *m, SimData *d, const SimLoads *L) {
  const int n = L->fill(m, d, L->user, d->loads);
  memset(d->load_ext, 0, (size_t)m->nbody * sizeof *d->load_ext);
  for (int l = 0; l < n; l++) {
    const PhysLoad *ld = &d->loads[l];
    double arm[3], mo[3];
    v3_sub(arm, ld->point, d->pose[ld->body].p);
    v3_cross(mo, arm, ld->force);
    for (int k = 0; k < 3; k++) {
      d->load_ext[ld->body][k] += ld->force[k];
      d->load_ext[ld->body][3 + k] += ld->torque[k] + mo[k];
    }
  }
  return n;
}

/* The residual at the state now: its rows at rest left in d->rest_rows, r in d->res_r. */
static int evaluate(const Model *m, SimData *d, const SimLoads *L, int *nload, SimResidual *res, char *err,
                    size_t errlen) {
  *nload = dead_loads(m, d, L);
  return sim_residual(m, d, (const double(*)[6])d->load_ext, res, err, errlen);
}

/* The weighted 2-norm of a correction: translations relative to the model's size, rotations in
 * rad. */
static double norm(const SimData *d, const double *dq) {
  double s = 0.0;
  for (int j = 0; j < d->ncoord; j++) {
    const double v = dq[j] / (d->res_rot[j] ? 1.0 : d->length);
    s += v * v;
  }
  return sqrt(s);
}

/* The largest move of dq: translations relative to the model's size, rotations in rad. */
static double correction(const SimData *d, const double *dq, double alpha) {
  double c = 0.0;
  for (int j = 0; j < d->ncoord; j++) c = fmax(c, fabs(alpha * dq[j]) / (d->res_rot[j] ? 1.0 : d->length));
  return c;
}

/* The converged state as the scenario reads it: rows and their forces at rest, the dampers'
 * rows empty, the loads in d->ext; a table run past its rows counts once per point. */
static void finish(const Model *m, SimData *d) {
  sim_rows(m, d->pose, (const double(*)[6])d->rest_vel, d->target, d->row0, d->rows, d->fout);
  for (int g = 0; g < d->ngroup; g++) {
    const int force = g >= m->nelem && g < m->nelem + m->nforce;
    const int damper = force && m->force[g - m->nelem].type == FORCE_DAMPER;
    for (int r = d->row0[g]; r < d->row0[g + 1]; r++) {
      PhysRow *row = &d->rows[r];
      row->c = 0.0;
      if (damper) row->bias = row->k = 0.0;
      d->row_force[r] = row->bias - row->k * row->C;
    }
  }
  for (int f = 0; f < m->nforce; f++) {
    const ForceOut *o = &d->fout[f];
    const int ex = m->force[f].type == FORCE_BUSH     ? o->bush.extrapolated
                   : m->force[f].type == FORCE_SPRING ? o->spring.extrapolated
                   : m->force[f].type == FORCE_DAMPER ? o->damper.extrapolated
                                                      : o->bumpstop.extrapolated;
    d->extrapolated[f] += ex;
  }
  memcpy(d->ext, d->load_ext, (size_t)m->nbody * sizeof *d->ext);
}

int sim_point_stable(const Model *m, const Pose *pose, SimPoint *p) {
  p->twist_buckled = 0;
  p->buckled_element = -1;
  for (int e = 0; e < m->nelem; e++) {
    const BeamElement *el = &m->elem[e];
    if (beam_twist_tangent(el, &pose[el->body_a], &pose[el->body_b]) > 0.0) continue;
    if (p->twist_buckled++ == 0) p->buckled_element = e;
  }
  return p->twist_buckled == 0;
}

/* Moves the world by alpha dq from the state `from`. */
static void step_to(const Model *m, SimData *d, const double *from, double alpha) {
  phys_restore_state(d->world, from);
  double *dq = d->dq;
  if (alpha != 1.0)
    for (int j = 0; j < d->ncoord; j++) dq[j] *= alpha;
  phys_displace(d->world, dq);
  if (alpha != 1.0)
    for (int j = 0; j < d->ncoord; j++) dq[j] /= alpha;
  sense(m, d);
}

/* A fresh tangent at the state now (its residual just evaluated): the full one, or its material
 * part where the full one is not positive definite. 0, or -1 when neither is. */
static int fresh_tangent(SimData *d, int nload, SimPoint *p) {
  int held = 0;
  p->tangents++;
  if (!phys_static_correction(d->world, d->rest_rows, d->loads, nload, 1, d->length, d->res_r, d->dq, &held)) return 0;
  return phys_static_correction(d->world, d->rest_rows, d->loads, nload, 0, d->length, d->res_r, d->dq, &held);
}

/* Newton's method from the state now, moved first by `move` (the predictor) when `predict`;
 * move becomes the whole displacement to the equilibrium. 1 converged, 0 not (back at the
 * state before the predictor), -1 error. */
static int newton(const Model *m, SimData *d, const SimLoads *L, SimPoint *p, int predict, double *move, char *err,
                  size_t errlen) {
  const double tol_f = m->test.settle_force, tol_x = m->test.settle_correction;
  double *start = d->state, *base = d->state + d->nstate; /* before the solve; before the step */
  double *bar = d->dq + d->ncoord;                         /* the simplified correction at a trial */
  const int it0 = p->iterations; /* of an attempt before this one */
  phys_save_state(d->world, start);
  if (predict) {
    phys_displace(d->world, move);
    sense(m, d);
  } else {
    memset(move, 0, (size_t)d->ncoord * sizeof *move);
  }
  SimResidual res;
  int nload;
  p->method = SIM_POINT_STATIC;
  if (evaluate(m, d, L, &nload, &res, err, errlen)) return -1;
  /* own: dq is from a tangent made at this state; next: dq is already K^-1 r here (the last
   * step's simplified correction with the kept tangent); renew: the next correction needs a
   * fresh tangent. The first correction of a point reuses the tangent kept from the point
   * before (phys_static_resolve fails when there is none, or a dynamic step has used the band). */
  int own = 0, next = 0, renew = predict && d->pred_fresh;
  for (int it = 0;; it++) {
    p->force_residual = res.force;
    if (!next) {
      own = renew || phys_static_resolve(d->world, d->res_r, d->dq);
      if (own && fresh_tangent(d, nload, p)) break; /* not even the material tangent is positive definite */
      renew = 0;
    } else {
      own = 0;
    }
    next = 0;
    p->correction = correction(d, d->dq, 1.0);
    if (res.force < tol_f && p->correction < tol_x) {
      finish(m, d);
      p->settled = sim_point_stable(m, d->pose, p);
      return 1;
    }
    if (it == MAX_ITERATIONS) break;
    phys_save_state(d->world, base);
    const double n0 = norm(d, d->dq);
    double alpha = 1.0, ratio = 1.0, taken = 0.0;
    int accepted = 0;
    for (int h = 0; h <= MAX_HALVINGS && !accepted; h++, alpha *= 0.5) {
      step_to(m, d, base, alpha);
      SimResidual trial;
      if (evaluate(m, d, L, &nload, &trial, err, errlen)) return -1;
      if (phys_static_resolve(d->world, d->res_r, bar)) break;
      const int converged = trial.force < tol_f && correction(d, bar, 1.0) < tol_x;
      ratio = norm(d, bar) / n0;
      accepted = ratio <= 1.0 - 0.5 * alpha || converged;
      if (accepted) {
        res = trial, taken = alpha;
        for (int j = 0; j < d->ncoord; j++) move[j] += alpha * d->dq[j];
      }
      if (converged) { /* measured by the simplified correction: no tangent needed here */
        p->iterations = it0 + it + 1;
        p->force_residual = res.force;
        p->correction = correction(d, bar, 1.0);
        finish(m, d);
        p->settled = sim_point_stable(m, d->pose, p);
        return 1;
      }
      if (!accepted && !own) break; /* a kept tangent: not halved, but made afresh at the base */
    }
    if (!accepted && !own) { /* back to the base for a fresh tangent there */
      phys_restore_state(d->world, base);
      sense(m, d);
      if (evaluate(m, d, L, &nload, &res, err, errlen)) return -1;
      renew = 1;
      if (predict && it == 0) d->pred_fresh = 1; /* and at the next points */
      it--;
      continue;
    }
    if (!accepted) break; /* no step along dq reduces the residual */
    p->iterations = it0 + it + 1;
    /* a full step that contracted well: the simplified correction is the next one (modified
     * Newton, the tangent kept); else a fresh tangent at the new state */
    if (taken == 1.0 && ratio < 1.0 && correction(d, bar, 1.0) * pow(ratio, KEEP_STEPS) < tol_x) {
      memcpy(d->dq, bar, (size_t)d->ncoord * sizeof *d->dq);
      next = 1;
    } else {
      renew = 1;
    }
  }
  phys_restore_state(d->world, start); /* not converged: back to the start for the caller */
  sense(m, d);
  p->settled = 0;
  return 0;
}

int sim_static_solve(const Model *m, SimData *d, const SimLoads *L, SimPoint *p, char *err, size_t errlen) {
  if (sim_statics_prepare(m, d, err, errlen)) return -1;
  const int n = d->ncoord, k = p >= d->point && p < d->point + d->npoint ? (int)(p - d->point) : -1;
  double *move = d->dq + 2 * (size_t)n, *last = d->dq + 3 * (size_t)n;
  double ratio = 0.0;
  if (k >= 0 && d->pred_count == 2 && k == d->pred_point + 1 && d->pred_input[0] != d->pred_input[1])
    ratio = (p->input - d->pred_input[0]) / (d->pred_input[0] - d->pred_input[1]);
  const int predict = isfinite(ratio) && ratio != 0.0 && fabs(ratio) <= MAX_PREDICTION;
  if (predict)
    for (int j = 0; j < n; j++) move[j] = ratio * last[j];
  int rc = newton(m, d, L, p, predict, move, err, errlen);
  if (rc == 0 && predict) rc = newton(m, d, L, p, 0, move, err, errlen); /* again from the point before */
  if (rc <= 0) {
    d->pred_count = 0; /* the caller settles it dynamically */
    return rc;
  }
  if (k < 0) {
    d->pred_count = 0;
  } else if (d->pred_count > 0 && k == d->pred_point) { /* the same point again (roll's secant): one move */
    for (int j = 0; j < n; j++) last[j] += move[j];
    d->pred_input[0] = p->input;
  } else {
    d->pred_count = d->pred_count > 0 && k == d->pred_point + 1 ? 2 : 1;
    d->pred_input[1] = d->pred_input[0];
    d->pred_input[0] = p->input;
    memcpy(last, move, (size_t)n * sizeof *last);
  }
  d->pred_point = k;
  return rc;
}
