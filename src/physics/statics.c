/* statics.c: the rows at rest, in the row solve's coordinates: the static residual.
 *
 * A state is a static equilibrium when, on every coordinate of every moving tree (a free
 * base's rotation about its origin and translation, each revolute joint's angle), the virtual
 * work of the external loads and of the rows' forces at rest vanishes:
 *     r = sum_i S_i^T ext_i + sum_rows J^T (bias - k C) = 0.
 * At rest a row's force is bias - k C (physics.h): its damping c multiplies the rate and does
 * no work on a static state. This is the same S and J the implicit step uses (rowsolve.c), so
 * the residual is the out-of-balance load the step would have to accelerate. */
#include <math.h>
#include <string.h>

#include "physics/rowsolve_internal.h"

void rs_coordinate_kinds(const RowSolve *s, unsigned char *rotation) {
  for (int t = 0; t < s->ntree; t++)
    for (int j = 0; j < s->tree[t].ndof; j++)
      rotation[s->u0[t] + j] = !(s->tree[t].free_base && j >= 3 && j < 6);
}

/* r += v and ref = max(ref, |v|), coordinate by coordinate, for one contribution v. */
static void contribute(const double *v, int n, double *r, double *ref) {
  for (int j = 0; j < n; j++) {
    r[j] += v[j];
    ref[j] = fmax(ref[j], fabs(v[j]));
  }
}

void rs_static_forces(RowSolve *s, const Pose *pose, const double (*ext)[6], const PhysRow *rows, double *r,
                      double *ref, double *kdiag) {
  memset(r, 0, (size_t)s->ncoord * sizeof *r);
  memset(ref, 0, (size_t)s->ncoord * sizeof *ref);
  memset(kdiag, 0, (size_t)s->ncoord * sizeof *kdiag);
  if (s->ncoord == 0) return;
  rs_kinematics(s, pose);
  double *v = s->jc; /* 2 maxdof: one contribution on one tree's coordinates */
  for (int i = 0; i < s->nbody; i++) {
    const int t = s->body[i].tree, n = s->tree[t].ndof;
    if (n == 0) continue;
    const double w[6] = {ext[i][3], ext[i][4], ext[i][5], ext[i][0], ext[i][1], ext[i][2]};
    memset(v, 0, (size_t)n * sizeof *v);
    rs_add_transposed(s->S + s->s0[i], n, s->unit[i], w, v);
    contribute(v, n, r + s->u0[t], ref + s->u0[t]);
  }
  for (int row = 0; row < s->nrow; row++) {
    const double f = rows[row].bias - rows[row].k * rows[row].C, k = rows[row].k;
    if (f == 0.0 && k == 0.0) continue;
    rs_row_jacobian(s, pose, &rows[row], row);
    for (int slot = 0; slot < 2; slot++) {
      const int t = s->slot_tree[2 * row + slot];
      if (t < 0) continue;
      const int n = s->tree[t].ndof;
      const double *J = s->jac + (size_t)(2 * row + slot) * s->maxdof;
      for (int j = 0; j < n; j++) v[j] = J[j] * f, kdiag[s->u0[t] + j] += k * J[j] * J[j];
      contribute(v, n, r + s->u0[t], ref + s->u0[t]);
    }
  }
}
