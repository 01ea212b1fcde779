/* equilibrium.c: the equilibrium residual, the one measure of "at rest under its loads" that
 * the settle tests (src/scenario/) and the static solver use.
 *
 * A slow state is not yet an equilibrium: a very light or very strongly damped structure
 * creeps towards its equilibrium slower than any velocity tolerance, and the velocity test
 * alone would take it as settled far from it. So a point is settled only when the loads on
 * every coordinate of the model balance, counting only what acts at rest:
 *
 *   r_j = sum_i S_ij^T ext_i + sum_rows J_rj f_r,   f_r = bias_r - k_r C_r,
 *
 * for every coordinate j of every moving multibody (a free body's, or welded parts' as a
 * whole, rotation about its origin and translation; a revolute joint's angle: the torque about
 * its axis). ext are the weights and the external loads; the rows are the elastic ones at
 * rest: beams, bushes, springs, bump stops and the rig's actuators, without the damping part
 * of any row and without the dampers (physics/statics.c computes r).
 *
 * The norm. A rotational r_j (N m) is weighed as the force at the model's size L (SimData
 * .length, the largest distance between two bodies at the start), a translational one (N) as
 * it is: w_j = L or 1. The reference scale F is the largest single contribution to any
 * coordinate, weighed the same way: one row's force J_rj f_r, or one body's external load
 * (S^T ext)_j. The residual is
 *
 *   force = max_j  (|r_j| / w_j) / max(F, K_jj d_j / w_j),
 *
 * the largest out-of-balance load against the largest load or element force in the model.
 * The floor K_jj d_j is what coordinate j's own stiffness (K_jj = sum_rows k_r J_rj^2) does
 * over d_j = 1e-8 L (a translation) or 1e-8 rad: positions are known to about 1e-16 L, so
 * below that floor they cannot express a better balance, and a model with nothing on it (all
 * forces at rounding level) is in equilibrium. A structure with no stiffness or mass to speak
 * of, held by its damping (or not moving at all), keeps force near 1 until it has really
 * found its equilibrium. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sim/sim.h"

#define FLOOR_DISPLACEMENT 1e-8 /* of the model's size (m / m, rad): see the norm above */

void sim_rest_rows(const Model *m, SimData *d, const Pose *pose, const double *target, PhysRow *rows) {
  sim_rows(m, pose, (const double(*)[6])d->rest_vel, target, d->row0, rows, NULL);
  for (int g = 0; g < d->ngroup; g++) {
    const int damper = g >= m->nelem && g < m->nelem + m->nforce && m->force[g - m->nelem].type == FORCE_DAMPER;
    for (int r = d->row0[g]; r < d->row0[g + 1]; r++) {
      rows[r].c = 0.0;
      if (damper) rows[r].bias = rows[r].k = 0.0;
    }
  }
}

int sim_statics_prepare(const Model *m, SimData *d, char *err, size_t errlen) {
  if (d->rest_rows) return 0;
  const int n = phys_coordinates(d->world, NULL);
  if (n < 0) {
    snprintf(err, errlen, "cannot make the row solver (out of memory, or a body tree it cannot order)");
    return -1;
  }
  d->ncoord = n;
  d->rest_vel = calloc((size_t)m->nbody + 1, sizeof *d->rest_vel);
  d->res_r = calloc((size_t)n + 1, sizeof *d->res_r);
  d->res_ref = calloc((size_t)n + 1, sizeof *d->res_ref);
  d->res_rot = calloc((size_t)n + 1, sizeof *d->res_rot);
  d->res_k = calloc((size_t)n + 1, sizeof *d->res_k);
  d->loads = calloc((size_t)m->nbody + m->nload + 1, sizeof *d->loads);
  d->load_ext = calloc((size_t)m->nbody + 1, sizeof *d->load_ext);
  d->dq = calloc(4 * (size_t)n + 1, sizeof *d->dq);
  d->nstate = phys_state_size(d->world);
  d->state = calloc(2 * (size_t)d->nstate + 1, sizeof *d->state);
  d->rest_rows = calloc((size_t)d->row0[d->ngroup] + 1, sizeof *d->rest_rows);
  if (!d->rest_vel || !d->res_r || !d->res_ref || !d->res_rot || !d->res_k || !d->loads || !d->load_ext || !d->dq ||
      !d->state || !d->rest_rows) {
    free(d->rest_rows);
    d->rest_rows = NULL;
    snprintf(err, errlen, "out of memory for the equilibrium residual");
    return -1;
  }
  phys_coordinates(d->world, d->res_rot);
  return 0;
}

int sim_residual(const Model *m, SimData *d, const double (*ext)[6], SimResidual *res, char *err, size_t errlen) {
  if (sim_statics_prepare(m, d, err, errlen)) return -1;
  sim_rest_rows(m, d, d->pose, d->target, d->rest_rows);
  phys_static_forces(d->world, d->rest_rows, ext, d->res_r, d->res_ref, d->res_k);
  double scale = 0.0, worst = 0.0, out = 0.0;
  for (int j = 0; j < d->ncoord; j++) scale = fmax(scale, d->res_ref[j] / (d->res_rot[j] ? d->length : 1.0));
  res->coordinate = -1;
  for (int j = 0; j < d->ncoord; j++) {
    const double w = d->res_rot[j] ? d->length : 1.0, r = fabs(d->res_r[j]) / w;
    const double floor = d->res_k[j] * FLOOR_DISPLACEMENT * (d->res_rot[j] ? 1.0 : d->length) / w;
    const double rel = r > 0.0 ? r / fmax(scale, floor) : 0.0;
    if (rel > worst || res->coordinate < 0) worst = rel, out = r, res->coordinate = j;
  }
  if (!isfinite(worst) || !isfinite(scale)) {
    snprintf(err, errlen, "the equilibrium residual is not finite");
    return -1;
  }
  res->out_of_balance = out;
  res->scale = scale;
  res->force = worst;
  return 0;
}

SimPoint *sim_add_point(SimData *d) {
  if (d->npoint == d->point_cap) {
    const int cap = d->point_cap ? 2 * d->point_cap : 64;
    SimPoint *p = realloc(d->point, (size_t)cap * sizeof *p);
    if (!p) return NULL;
    d->point = p;
    d->point_cap = cap;
  }
  SimPoint *p = &d->point[d->npoint++];
  memset(p, 0, sizeof *p);
  return p;
}
