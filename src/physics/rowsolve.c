/* rowsolve.c: the implicit row forces of one step (see rowsolve.h).
 *
 * A step, top to bottom (rs_solve):
 *   kinematics   S_i: body i's angular and origin velocity from its tree's coordinates (6 x n)
 *   mass         M = sum S_i^T diag(I_i, m_i) S_i per tree
 *   assemble     r = M u + h Q + h J^T (bias - k C), the trees' coordinates in the solve
 *                order; K = M + h J^T diag(h k + c) J in LAPACK's lower band storage when it
 *                is factorised
 *   solve        u+ = K^-1 r: with the band Cholesky factor of a past step, by iterative
 *                refinement (r - K x matrix-free: M x and the rows' wrenches) to a backward
 *                error of 1e-14 (see refine), or, when that contracts too slowly, K assembled
 *                in the band and factorised anew (dpbsv; the factor kept for the next steps)
 *   forces       f = bias - k C - (h k + c) J u+, and the rows' loads onto the bodies
 * The structure (which trees each row couples, the order, the band) is fixed when the solver
 * is made; only the numbers change from step to step.
 *
 * A rigid body (on a free base, welds only in between) moves with its base: S_i = T(p_i -
 * p_root)^T on the base's six coordinates, zero on the joints'. A whole group (each end rigid
 * or still, on two trees: on the CTBA every beam element, bush, spring, damper and actuator) is
 * assembled without Jacobians: its rows' wrenches w at b (arm x lin + ang; lin) give C = sum
 * h (h k + c) w w^T once, and K's blocks are sgn_k sgn_l T(d_k) C T(d_l)^T (d_k = p_b -
 * p_root of end k's tree); its forces come from the ends' relative twist at b and its loads
 * are one wrench per end. The same equations as row by row through J, to round-off. LAPACK's
 * reference dpbsv (lower band) measured faster here than OpenBLAS's or BLIS's (serial) at
 * n = 74, kd = 12: 4.1, 6.4 and 7.1 us. */
#include "physics/rowsolve.h"
#include "physics/rowsolve_internal.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>




/* --- structure (rs_create) ----------------------------------------------------------------------- */

/* The order of the trees' coordinates in the solve: reverse Cuthill-McKee on the graph of moving
 * trees that a row group couples, so that K is banded whatever order the model made them in
 * (along a beam: node after node). */
static int order_trees(RowSolve *s, int ngroup, const int (*gb)[2]) {
  const int n = s->ntree;
  int *deg = calloc((size_t)n + 1, sizeof *deg), *seen = calloc((size_t)n + 1, sizeof *seen);
  int *order = calloc((size_t)n + 1, sizeof *order);
  unsigned char *adj = calloc((size_t)n * (size_t)n + 1, 1);
  if (!deg || !seen || !order || !adj) {
    free(deg), free(seen), free(order), free(adj);
    return -1;
  }
  for (int g = 0; g < ngroup; g++) {
    const int a = gb[g][0], b = gb[g][1];
    const int ta = s->body[a].tree, tb = s->body[b].tree;
    if (rs_moves(s, a) && rs_moves(s, b) && ta != tb) adj[(size_t)ta * n + tb] = adj[(size_t)tb * n + ta] = 1;
  }
  for (int a = 0; a < n; a++)
    for (int b = 0; b < n; b++) deg[a] += adj[(size_t)a * n + b];
  int len = 0;
  while (len < n) {
    int start = -1; /* an unvisited tree of least degree starts the next component */
    for (int t = 0; t < n; t++)
      if (!seen[t] && (start < 0 || deg[t] < deg[start])) start = t;
    seen[start] = 1;
    order[len++] = start;
    for (int head = len - 1; head < len; head++) {
      const int first = len;
      for (int b = 0; b < n; b++)
        if (adj[(size_t)order[head] * n + b] && !seen[b]) seen[b] = 1, order[len++] = b;
      for (int i = first + 1; i < len; i++) /* stable insertion sort by degree */
        for (int j = i; j > first && deg[order[j - 1]] > deg[order[j]]; j--) {
          const int t = order[j];
          order[j] = order[j - 1], order[j - 1] = t;
        }
    }
  }
  for (int k = n - 1, x = 0; k >= 0; k--) s->x0[order[k]] = x, x += s->tree[order[k]].ndof;
  free(deg), free(seen), free(order), free(adj);
  return 0;
}

/* The rows' Jacobian slots and the half bandwidth of K. */
static void layout_rows(RowSolve *s, int ngroup, const int *row0, const int (*gb)[2]) {
  s->kd = 0;
  for (int t = 0; t < s->ntree; t++)
    if (s->tree[t].ndof - 1 > s->kd) s->kd = s->tree[t].ndof - 1;
  for (int g = 0; g < ngroup; g++) {
    const int a = gb[g][0], b = gb[g][1];
    const int ta = rs_moves(s, a) ? s->body[a].tree : -1, tb = rs_moves(s, b) ? s->body[b].tree : -1;
    /* slot 0 and 1: the trees of the two ends, when they move and are two */
    int t0 = ta >= 0 ? ta : tb, t1 = (ta >= 0 && tb >= 0 && tb != ta) ? tb : -1;
    if (t1 >= 0 && s->x0[t1] < s->x0[t0]) { /* the lower coordinates first: K's blocks stay upper */
      const int t = t0;
      t0 = t1, t1 = t;
    }
    for (int r = row0[g]; r < row0[g + 1]; r++) {
      s->slot_tree[2 * r] = t0, s->slot_tree[2 * r + 1] = t1;
      s->row_body[2 * r] = a, s->row_body[2 * r + 1] = b;
    }
    if (t1 >= 0) { /* t0's coordinates come first: the block spans t0's first to t1's last */
      const int span = s->x0[t1] + s->tree[t1].ndof - 1 - s->x0[t0];
      if (span > s->kd) s->kd = span;
    }
  }
}

/* Bodies in an order with every parent before its children; -1 on a loop or a parent of
 * another tree. */
static int topo_order(RowSolve *s) {
  int n = 0;
  unsigned char *done = calloc((size_t)s->nbody + 1, 1);
  if (!done) return -1;
  for (int i = 0; i < s->nbody; i++)
    if (s->body[i].parent < 0) s->topo[n++] = i, done[i] = 1;
  for (int head = 0; head < n; head++)
    for (int i = 0; i < s->nbody; i++)
      if (!done[i] && s->body[i].parent == s->topo[head] && s->body[i].tree == s->body[s->topo[head]].tree)
        s->topo[n++] = i, done[i] = 1;
  free(done);
  return n == s->nbody ? 0 : -1;
}

/* Which bodies are rigid (on a free base, welds only in between: their S is the base's twist
 * carried to their origin) and which groups are whole (each end rigid or still, the ends on
 * two trees): such a group is assembled from its rows' wrenches at b, without Jacobians. */
static void classify(RowSolve *s, int ngroup, const int (*gb)[2]) {
  for (int k = 0; k < s->nbody; k++) {
    const int i = s->topo[k];
    const RsBody *b = &s->body[i];
    if (b->parent < 0) {
      s->root[b->tree] = i;
      s->rigid[i] = s->tree[b->tree].free_base && s->tree[b->tree].ndof > 0;
    } else {
      s->rigid[i] = b->dof < 0 && s->rigid[b->parent];
    }
  }
  for (int g = 0; g < ngroup; g++) {
    const int a = gb[g][0], b = gb[g][1], ma = rs_moves(s, a), mb = rs_moves(s, b);
    s->whole[g] = s->row0[g] < s->row0[g + 1] && (ma || mb) && (!ma || s->rigid[a]) && (!mb || s->rigid[b]) &&
                  !(ma && mb && s->body[a].tree == s->body[b].tree);
    if (!s->whole[g]) s->need_s[a] = s->need_s[b] = 1; /* their Jacobians */
  }
  for (int i = 0; i < s->nbody; i++) /* the mass of a body that is not rigid */
    if (rs_moves(s, i) && !s->rigid[i]) s->need_s[i] = 1;
  for (int k = s->nbody - 1; k >= 0; k--) { /* children before parents: S_i is made from its parent's */
    const int i = s->topo[k];
    if (s->need_s[i] && s->body[i].parent >= 0) s->need_s[s->body[i].parent] = 1;
  }
}

RowSolve *rs_create(int nbody, const RsBody *body, int ntree, const RsTree *tree, int ngroup, const int *row0,
                    const int (*group_body)[2]) {
  RowSolve *s = calloc(1, sizeof *s);
  if (!s) return NULL;
  s->nbody = nbody, s->ntree = ntree, s->nrow = row0[ngroup], s->ngroup = ngroup;
  s->body = calloc((size_t)nbody + 1, sizeof *s->body);
  s->tree = calloc((size_t)ntree + 1, sizeof *s->tree);
  s->topo = calloc((size_t)nbody + 1, sizeof *s->topo);
  s->u0 = calloc((size_t)ntree + 1, sizeof *s->u0);
  s->x0 = calloc((size_t)ntree + 1, sizeof *s->x0);
  s->s0 = calloc((size_t)nbody + 1, sizeof *s->s0);
  s->m0 = calloc((size_t)ntree + 1, sizeof *s->m0);
  s->unit = calloc((size_t)nbody + 1, 1);
  s->row0 = calloc((size_t)ngroup + 1, sizeof *s->row0);
  if (!s->row0) goto fail;
  memcpy(s->row0, row0, ((size_t)ngroup + 1) * sizeof *row0);
  if (!s->body || !s->tree || !s->topo || !s->u0 || !s->x0 || !s->s0 || !s->m0 || !s->unit) goto fail;
  if (nbody > 0) memcpy(s->body, body, (size_t)nbody * sizeof *body);
  if (ntree > 0) memcpy(s->tree, tree, (size_t)ntree * sizeof *tree);
  if (topo_order(s)) goto fail;
  int ns = 0, nm = 0;
  for (int t = 0; t < ntree; t++) {
    s->u0[t + 1] = s->u0[t] + tree[t].ndof;
    s->m0[t] = nm;
    nm += tree[t].ndof * tree[t].ndof;
    if (tree[t].ndof > s->maxdof) s->maxdof = tree[t].ndof;
  }
  s->ncoord = s->u0[ntree];
  for (int i = 0; i < nbody; i++) {
    s->s0[i] = ns, ns += 6 * tree[body[i].tree].ndof;
    s->unit[i] = body[i].parent < 0 && tree[body[i].tree].free_base;
  }
  const size_t nr = (size_t)s->nrow + 1;
  s->S = calloc((size_t)ns + 1, sizeof *s->S);
  s->M = calloc((size_t)nm + 1, sizeof *s->M);
  s->slot_tree = calloc(2 * nr, sizeof *s->slot_tree);
  s->row_body = calloc(2 * nr, sizeof *s->row_body);
  s->jac = calloc(2 * nr * (size_t)(s->maxdof + 1), sizeof *s->jac);
  s->rhs = calloc((size_t)s->ncoord + 1, sizeof *s->rhs);
  s->local = calloc(4 * (size_t)(s->maxdof * s->maxdof) + 1, sizeof *s->local);
  s->jc = calloc(2 * (size_t)s->maxdof + 1, sizeof *s->jc);
  s->idx = calloc(2 * (size_t)s->maxdof + 1, sizeof *s->idx);
  s->wrench = calloc((size_t)nbody + 1, sizeof *s->wrench);
  s->held = calloc((size_t)s->ncoord + 1, 1);
  s->root = calloc((size_t)ntree + 1, sizeof *s->root);
  s->rigid = calloc((size_t)nbody + 1, 1);
  s->whole = calloc((size_t)ngroup + 1, 1);
  s->need_s = calloc((size_t)nbody + 1, 1);
  if (!s->root || !s->rigid || !s->whole || !s->need_s || !s->local || !s->jc || !s->idx || !s->wrench || !s->held || !s->row_body || !s->S || !s->M || !s->slot_tree || !s->jac || !s->rhs || order_trees(s, ngroup, group_body)) goto fail;
  layout_rows(s, ngroup, row0, group_body);
  classify(s, ngroup, group_body);
  s->band = calloc((size_t)(s->kd + 1) * ((size_t)s->ncoord + 1), sizeof *s->band);
  s->step_band = calloc((size_t)(s->kd + 1) * ((size_t)s->ncoord + 1), sizeof *s->step_band);
  s->stiff = calloc(nr, sizeof *s->stiff);
  s->rate = calloc(nr, sizeof *s->rate);
  s->r0 = calloc((size_t)s->ncoord + 1, sizeof *s->r0);
  s->res = calloc((size_t)s->ncoord + 1, sizeof *s->res);
  s->ends = calloc((size_t)ngroup + 1, sizeof *s->ends);
  s->reuse = 1;
  if (!s->band || !s->step_band || !s->stiff || !s->rate || !s->r0 || !s->res || !s->ends) goto fail;
  return s;
fail:
  rs_free(s);
  return NULL;
}

void rs_free(RowSolve *s) {
  if (!s) return;
  free(s->body), free(s->tree), free(s->topo), free(s->u0), free(s->x0), free(s->s0), free(s->unit), free(s->m0);
  free(s->S), free(s->M), free(s->slot_tree), free(s->jac), free(s->band), free(s->rhs), free(s->row0), free(s->local), free(s->jc), free(s->idx), free(s->row_body), free(s->wrench), free(s->held);
  free(s->root), free(s->rigid), free(s->whole), free(s->need_s);
  free(s->step_band), free(s->stiff), free(s->rate), free(s->r0), free(s->res), free(s->ends);
  free(s);
}

int rs_rows(const RowSolve *s) { return s->last_rows; }
void rs_step_counts(const RowSolve *s, long *steps, long *factorisations, long *corrections) {
  *steps = s->nstep, *factorisations = s->nfactor, *corrections = s->nrefine;
}
void rs_set_factor_reuse(RowSolve *s, int reuse) {
  s->reuse = reuse != 0;
  s->step_factor = 0;
}
int rs_bandwidth(const RowSolve *s) { return s->kd; }
int rs_coordinates(const RowSolve *s) { return s->ncoord; }

/* --- one step ------------------------------------------------------------------------------------ */

/* S_i for every body (or the bodies `only` marks), parents first: a welded body moves with its
 * parent's frame, a revolute one adds its own column (axis, axis x (origin - pivot)). */
static void kinematics(RowSolve *s, const Pose *pose, const unsigned char *only) {
  for (int k = 0; k < s->nbody; k++) {
    const int i = s->topo[k];
    const RsBody *b = &s->body[i];
    const int n = s->tree[b->tree].ndof;
    double *S = s->S + s->s0[i];
    if (n == 0 || (only && !only[i])) continue;
    if (b->parent < 0) {
      memset(S, 0, (size_t)(6 * n) * sizeof *S);
      if (s->tree[b->tree].free_base)
        for (int r = 0; r < 6; r++) S[r * n + r] = 1.0;
      continue;
    }
    const double *P = s->S + s->s0[b->parent];
    double d[3];
    v3_sub(d, pose[i].p, pose[b->parent].p);
    for (int j = 0; j < n; j++) { /* omega the parent's; v = v_p + omega_p x d */
      const double w[3] = {P[0 * n + j], P[1 * n + j], P[2 * n + j]};
      double wxd[3];
      v3_cross(wxd, w, d);
      for (int r = 0; r < 3; r++) S[r * n + j] = w[r], S[(r + 3) * n + j] = P[(r + 3) * n + j] + wxd[r];
    }
    if (b->dof >= 0) {
      double a[3], piv[3], arm[3], axa[3];
      q_rotate(a, pose[i].q, b->axis);
      pose_apply(piv, &pose[i], b->pivot);
      v3_sub(arm, pose[i].p, piv);
      v3_cross(axa, a, arm);
      for (int r = 0; r < 3; r++) S[r * n + b->dof] += a[r], S[(r + 3) * n + b->dof] += axa[r];
    }
  }
}

void rs_kinematics(RowSolve *s, const Pose *pose) { kinematics(s, pose, NULL); }

/* T(d) x: the wrench x = (torque; force) about a point, taken about the point -d from it
 * (x_t + d x x_f; x_f). A rigid body's S^T is T(p - p_root), and a row's wrench at a is T(p_b -
 * p_a) times its wrench at b; T(d)^T u = (omega; v + omega x d) carries a twist the other way. */
static void shift(double out[6], const double d[3], const double x[6]) {
  out[0] = x[0] + d[1] * x[5] - d[2] * x[4];
  out[1] = x[1] + d[2] * x[3] - d[0] * x[5];
  out[2] = x[2] + d[0] * x[4] - d[1] * x[3];
  out[3] = x[3], out[4] = x[4], out[5] = x[5];
}

/* M per moving tree: the sum of every body's S^T diag(I_world, m) S (lower triangle). */
static void mass(RowSolve *s, const Pose *pose) {
  for (int t = 0; t < s->ntree; t++) {
    const int n = s->tree[t].ndof;
    if (n) memset(s->M + s->m0[t], 0, (size_t)(n * n) * sizeof *s->M);
  }
  for (int i = 0; i < s->nbody; i++) {
    const RsBody *b = &s->body[i];
    const int n = s->tree[b->tree].ndof;
    if (n == 0) continue;
    const double *S = s->S + s->s0[i];
    double *M = s->M + s->m0[b->tree];
    double R[3][3]; /* body axes in world: columns */
    for (int c = 0; c < 3; c++) {
      double e[3];
      q_axis(e, pose[i].q, c);
      for (int r = 0; r < 3; r++) R[r][c] = e[r];
    }
    double Iw[3][3];
    for (int r = 0; r < 3; r++)
      for (int c = 0; c < 3; c++)
        Iw[r][c] = R[r][0] * b->inertia[0] * R[c][0] + R[r][1] * b->inertia[1] * R[c][1] + R[r][2] * b->inertia[2] * R[c][2];
    if (s->unit[i]) { /* S = 1: M = diag(I, m) */
      for (int r = 0; r < 3; r++) {
        for (int c = 0; c <= r; c++) M[r * n + c] += Iw[r][c];
        M[(r + 3) * n + r + 3] += b->mass;
      }
      continue;
    }
    if (s->rigid[i]) { /* S = T(e)^T on the base's coordinates (e = p - p_root): M += T(e) diag(I, m) T(e)^T */
      /* with E x = e x x: (Iw + m E E^T, m E; m E^T, m), E E^T = |e|^2 - e e^T (lower triangle) */
      double e[3];
      v3_sub(e, pose[i].p, pose[s->root[b->tree]].p);
      const double m = b->mass, ee = v3_dot(e, e);
      for (int r = 0; r < 3; r++)
        for (int c = 0; c <= r; c++) M[r * n + c] += Iw[r][c] + m * ((r == c ? ee : 0.0) - e[r] * e[c]);
      /* rows 3..5, columns 0..2: m E^T, E^T(c, k) = E(k, c) */
      M[3 * n + 1] += m * e[2], M[3 * n + 2] -= m * e[1];
      M[4 * n + 0] -= m * e[2], M[4 * n + 2] += m * e[0];
      M[5 * n + 0] += m * e[1], M[5 * n + 1] -= m * e[0];
      for (int r = 3; r < 6; r++) M[r * n + r] += m;
      continue;
    }
    for (int j = 0; j < n; j++) {
      double Ij[6]; /* diag(I, m) times column j of S */
      for (int r = 0; r < 3; r++) {
        Ij[r] = Iw[r][0] * S[0 * n + j] + Iw[r][1] * S[1 * n + j] + Iw[r][2] * S[2 * n + j];
        Ij[r + 3] = b->mass * S[(r + 3) * n + j];
      }
      for (int l = j; l < n; l++) {
        double v = 0.0;
        for (int r = 0; r < 6; r++) v += S[r * n + l] * Ij[r];
        M[l * n + j] += v;
      }
    }
  }
}

/* Adds a row force f (along lin at point, plus f ang) to body b with sign sgn. */
static void add_row_load(const Pose *pose, int b, double sgn, const PhysRow *r, double f, double (*load)[6]) {
  double F[3], arm[3], m[3];
  v3_scale(F, r->lin, sgn * f);
  v3_sub(arm, r->point, pose[b].p);
  v3_cross(m, arm, F);
  v3_add(load[b], load[b], F);
  v3_add(load[b] + 3, load[b] + 3, m);
  v3_axpy(load[b] + 3, sgn * f, r->ang);
}

/* q += S^T w for w = (torque; force) on a body, or a row's (arm x lin + ang; lin). */
void rs_add_transposed(const double *S, int n, int unit, const double w[6], double *q) {
  if (unit) {
    for (int j = 0; j < 6; j++) q[j] += w[j];
    return;
  }
  for (int j = 0; j < n; j++) {
    double v = 0.0;
    for (int r = 0; r < 6; r++) v += S[r * n + j] * w[r];
    q[j] += v;
  }
}

/* Row r's Jacobian into its slots (zeroed first): +w_b S_b - w_a S_a, w = (arm x lin + ang; lin). */
void rs_row_jacobian(RowSolve *s, const Pose *pose, const PhysRow *r, int row) {
  const int ends[2] = {s->row_body[2 * row], s->row_body[2 * row + 1]};
  for (int k = 0; k < 2; k++) {
    const int t = s->slot_tree[2 * row + k];
    if (t >= 0) memset(s->jac + (size_t)(2 * row + k) * s->maxdof, 0, (size_t)s->tree[t].ndof * sizeof *s->jac);
  }
  for (int e = 0; e < 2; e++) {
    const int b = ends[e];
    const int t = s->body[b].tree, n = s->tree[t].ndof;
    if (n == 0) continue;
    const int k = s->slot_tree[2 * row] == t ? 0 : 1;
    double w[6], arm[3];
    v3_sub(arm, r->point, pose[b].p);
    v3_cross(w, arm, r->lin);
    v3_add(w, w, r->ang);
    v3_copy(w + 3, r->lin);
    if (e == 0)
      for (int j = 0; j < 6; j++) w[j] = -w[j];
    rs_add_transposed(s->S + s->s0[b], n, s->unit[b], w, s->jac + (size_t)(2 * row + k) * s->maxdof);
  }
}

/* J x for row r; tree t's coordinates are at x + at[t] (at: u0 for the caller's u, x0 for the
 * solve's). */
static double row_rate(const RowSolve *s, int row, const double *x, const int *at) {
  double v = 0.0;
  for (int k = 0; k < 2; k++) {
    const int t = s->slot_tree[2 * row + k];
    if (t < 0) continue;
    const double *J = s->jac + (size_t)(2 * row + k) * s->maxdof;
    for (int j = 0; j < s->tree[t].ndof; j++) v += J[j] * x[at[t] + j];
  }
  return v;
}

/* Where K(i, j), i <= j (solve-order coordinates), is in the upper band, column major. */
size_t rs_band_index(const RowSolve *s, int i, int j) {
  return (size_t)(s->kd + i - j) + (size_t)j * (size_t)(s->kd + 1);
}

/* The step's matrix is in LAPACK's lower band storage (the static tangent, statics.c, in the
 * upper): K(i, j), i <= j, at step_band[j - i + i (kd + 1)] = step_band[j + i kd], so that K's
 * row i right of the diagonal (column i of the lower triangle) is contiguous. */
static double *step_row(const RowSolve *s, int i) { return s->step_band + (size_t)i * (size_t)s->kd; }

/* The larger of m and |x| (fmax is a call to libm without -ffinite-math-only). */
static inline double max_abs(double m, double x) {
  x = fabs(x);
  return x > m ? x : m;
}

/* r = M u + h Q (Q: the generalised external loads). */
static void rhs_mass(RowSolve *s, double h, const Pose *pose, const double *u, const double (*ext)[6]) {
  double top = 0.0; /* the largest contribution */
  memset(s->rhs, 0, (size_t)s->ncoord * sizeof *s->rhs);
  for (int i = 0; i < s->nbody; i++) {
    const int t = s->body[i].tree, n = s->tree[t].ndof;
    const double w[6] = {h * ext[i][3], h * ext[i][4], h * ext[i][5], h * ext[i][0], h * ext[i][1], h * ext[i][2]};
    if (!n) continue;
    if (s->rigid[i] && !s->unit[i]) { /* S^T = T(p - p_root) on the base's coordinates */
      double e[3], tw[6];
      v3_sub(e, pose[i].p, pose[s->root[t]].p);
      shift(tw, e, w);
      for (int j = 0; j < 6; j++) s->rhs[s->x0[t] + j] += tw[j], top = max_abs(top, tw[j]);
    } else {
      rs_add_transposed(s->S + s->s0[i], n, s->unit[i], w, s->rhs + s->x0[t]);
      for (int j = 0; j < 6; j++) top = max_abs(top, w[j]);
    }
  }
  for (int t = 0; t < s->ntree; t++) {
    const int n = s->tree[t].ndof;
    const double *restrict M = s->M + s->m0[t], *restrict ut = u + s->u0[t];
    double *restrict y = s->rhs + s->x0[t];
    for (int i = 0; i < n; i++) {
      double v = y[i];
      for (int j = 0; j < i; j++) {
        const double a = M[i * n + j] * ut[j], b = M[i * n + j] * ut[i];
        v += a, y[j] += b;
        top = max_abs(max_abs(top, a), b);
      }
      const double a = M[i * n + i] * ut[i];
      y[i] = v + a;
      top = max_abs(top, a);
    }
  }
  s->rscale = top;
}

/* K = M. */
static void matrix_mass(RowSolve *s) {
  memset(s->step_band, 0, (size_t)(s->kd + 1) * (size_t)s->ncoord * sizeof *s->step_band);
  for (int t = 0; t < s->ntree; t++) {
    const int n = s->tree[t].ndof, x = s->x0[t];
    const double *M = s->M + s->m0[t];
    for (int i = 0; i < n; i++)
      for (int j = 0; j <= i; j++) step_row(s, x + j)[x + i] += M[i * n + j];
  }
}

/* y = M x, tree by tree (solve order). */
static void mass_times(const RowSolve *s, const double *x, double *y) {
  memset(y, 0, (size_t)s->ncoord * sizeof *y);
  for (int t = 0; t < s->ntree; t++) {
    const int n = s->tree[t].ndof, o = s->x0[t];
    const double *restrict M = s->M + s->m0[t], *restrict xt = x + o;
    double *restrict yt = y + o;
    for (int i = 0; i < n; i++) {
      double v = 0.0;
      for (int j = 0; j < i; j++) v += M[i * n + j] * xt[j], yt[j] += M[i * n + j] * xt[i];
      yt[i] += v + M[i * n + i] * xt[i];
    }
  }
}

/* h k + c of a row in the implicit solve; 0 for a row without either (or with a tangent the
 * solve cannot take implicitly: negative or not finite), which acts as bias - k C at its
 * current state. */
static double implicit_gain(double h, const PhysRow *row) {
  const double g = h * row->k + row->c;
  return g > 0.0 && isfinite(g) ? g : 0.0;
}

/* Group g's rows into r, r += h J^T (bias - k C), their Jacobians and their h (h k + c) kept
 * for K; the rows with a stiffness or damping. */
static int rhs_group(RowSolve *s, double h, const Pose *pose, const PhysRow *rows, int g) {
  const int r0 = s->row0[g], r1 = s->row0[g + 1];
  if (r0 == r1) return 0;
  const int t0 = s->slot_tree[2 * r0], t1 = s->slot_tree[2 * r0 + 1];
  for (int r = r0; r < r1; r++) s->stiff[r] = 0.0;
  if (t0 < 0) return 0; /* neither end moves */
  const int n0 = s->tree[t0].ndof, n1 = t1 >= 0 ? s->tree[t1].ndof : 0, x0 = s->x0[t0], x1 = t1 >= 0 ? s->x0[t1] : 0;
  int stiff_rows = 0;
  double top = s->rscale;
  for (int r = r0; r < r1; r++) {
    const PhysRow *row = &rows[r];
    rs_row_jacobian(s, pose, row, r);
    const double drive = h * (row->bias - row->k * row->C), stiff = h * implicit_gain(h, row);
    const double *restrict J0 = s->jac + (size_t)(2 * r) * s->maxdof, *restrict J1 = J0 + s->maxdof;
    double *restrict b0 = s->rhs + x0, *restrict b1 = s->rhs + x1;
    for (int i = 0; i < n0; i++) b0[i] += drive * J0[i], top = max_abs(top, drive * J0[i]);
    for (int j = 0; j < n1; j++) b1[j] += drive * J1[j], top = max_abs(top, drive * J1[j]);
    s->stiff[r] = stiff > 0.0 ? stiff : 0.0;
    stiff_rows += stiff > 0.0;
  }
  s->rscale = top;
  return stiff_rows;
}

/* Group g into K: K += h (h k + c) J^T J for each of its rows. All rows of a group couple the
 * same trees (slot 0's coordinates, then slot 1's: ascending, each slot's contiguous), so K's
 * row of a coordinate right of the diagonal is two contiguous runs: each non-zero entry of a
 * row's Jacobian adds that multiple of the rest of the Jacobian to it. */
static void matrix_group(RowSolve *s, int g) {
  const int r0 = s->row0[g], r1 = s->row0[g + 1];
  if (r0 == r1) return;
  const int t0 = s->slot_tree[2 * r0], t1 = s->slot_tree[2 * r0 + 1];
  if (t0 < 0) return;
  const int n0 = s->tree[t0].ndof, n1 = t1 >= 0 ? s->tree[t1].ndof : 0, x0 = s->x0[t0], x1 = t1 >= 0 ? s->x0[t1] : 0;
  for (int r = r0; r < r1; r++) {
    const double stiff = s->stiff[r];
    const double *restrict J0 = s->jac + (size_t)(2 * r) * s->maxdof, *restrict J1 = J0 + s->maxdof;
    if (!(stiff > 0.0)) continue;
    for (int i = 0; i < n0; i++) {
      if (J0[i] == 0.0) continue;
      const double v = stiff * J0[i];
      double *restrict K = step_row(s, x0 + i); /* K(x0 + i, c) at K[c] */
      for (int j = i; j < n0; j++) K[x0 + j] += v * J0[j];
      for (int j = 0; j < n1; j++) K[x1 + j] += v * J1[j];
    }
    for (int i = 0; i < n1; i++) {
      if (J1[i] == 0.0) continue;
      const double v = stiff * J1[i];
      double *restrict K = step_row(s, x1 + i);
      for (int j = i; j < n1; j++) K[x1 + j] += v * J1[j];
    }
  }
}

/* y += h J^T diag(h k + c) J x for group g's rows, their rates J x into s->rate. */
static void group_times(RowSolve *s, int g, const double *x, double *y) {
  const int r0 = s->row0[g], r1 = s->row0[g + 1];
  for (int r = r0; r < r1; r++) {
    s->rate[r] = row_rate(s, r, x, s->x0);
    const double v = s->stiff[r] * s->rate[r];
    if (v == 0.0) continue;
    for (int k = 0; k < 2; k++) {
      const int t = s->slot_tree[2 * r + k];
      if (t < 0) continue;
      const double *J = s->jac + (size_t)(2 * r + k) * s->maxdof;
      for (int j = 0; j < s->tree[t].ndof; j++) y[s->x0[t] + j] += v * J[j];
    }
  }
}

/* --- whole groups: the rows' wrenches at b, carried to each end's base --------------------------- */

static void whole_ends(const RowSolve *s, const Pose *pose, int g, RsEnds *e) {
  const int r0 = s->row0[g], b = s->row_body[2 * r0 + 1];
  e->n = 0;
  for (int k = 0; k < 2; k++) {
    const int t = s->slot_tree[2 * r0 + k];
    if (t < 0) continue;
    e->x[e->n] = s->x0[t];
    e->sgn[e->n] = s->body[b].tree == t ? 1.0 : -1.0;
    e->at_root[e->n] = s->root[t] == b;
    v3_sub(e->d[e->n], pose[b].p, pose[s->root[t]].p);
    e->n++;
  }
}

/* out = T(d) x, or x itself when d is zero. */
static void shift_or_copy(double out[6], int identity, const double d[3], const double x[6]) {
  if (identity) memcpy(out, x, 6 * sizeof *out);
  else shift(out, d, x);
}

/* Whole group g into r, as rhs_group does from the Jacobians: w, the rows' wrenches at b (kept
 * in the rows' first Jacobian slot for K, the forces and the loads), end k's rows of J are
 * sgn_k T(d_k) w^T, so r's part is sgn_k T(d_k) sum h (bias - k C) w. */
static int rhs_whole(RowSolve *s, double h, const Pose *pose, const PhysRow *rows, int g) {
  const int r0 = s->row0[g], r1 = s->row0[g + 1], b = s->row_body[2 * r0 + 1];
  RsEnds *e = &s->ends[g];
  whole_ends(s, pose, g, e);
  double F[6] = {0}, t[6], arm[3];
  int stiff_rows = 0;
  for (int r = r0; r < r1; r++) {
    const PhysRow *row = &rows[r];
    double *w = s->jac + (size_t)(2 * r) * s->maxdof;
    v3_sub(arm, row->point, pose[b].p);
    v3_cross(w, arm, row->lin);
    v3_add(w, w, row->ang);
    v3_copy(w + 3, row->lin);
    const double drive = h * (row->bias - row->k * row->C), stiff = h * implicit_gain(h, row);
    for (int i = 0; i < 6; i++) F[i] += drive * w[i];
    s->stiff[r] = stiff > 0.0 ? stiff : 0.0;
    stiff_rows += stiff > 0.0;
  }
  double top = s->rscale;
  for (int k = 0; k < e->n; k++) {
    shift_or_copy(t, e->at_root[k], e->d[k], F);
    for (int i = 0; i < 6; i++) s->rhs[e->x[k] + i] += e->sgn[k] * t[i], top = max_abs(top, t[i]);
  }
  s->rscale = top;
  return stiff_rows;
}

/* Whole group g into K: with C = sum h (h k + c) w w^T, K's block (k, l) is sgn_k sgn_l T(d_k)
 * C T(d_l)^T. */
static void matrix_whole(RowSolve *s, int g) {
  const int r0 = s->row0[g], r1 = s->row0[g + 1];
  const RsEnds *e = &s->ends[g];
  double C[6][6] = {{0}}, X[2][6][6], t[6];
  int stiff_rows = 0;
  for (int r = r0; r < r1; r++) {
    const double *w = s->jac + (size_t)(2 * r) * s->maxdof, stiff = s->stiff[r];
    if (!(stiff > 0.0)) continue;
    stiff_rows++;
    for (int i = 0; i < 6; i++) {
      const double v = stiff * w[i];
      for (int j = i; j < 6; j++) C[i][j] += v * w[j];
    }
  }
  if (!stiff_rows) return;
  for (int i = 0; i < 6; i++)
    for (int j = 0; j < i; j++) C[i][j] = C[j][i];
  for (int k = 0; k < e->n; k++)
    for (int c = 0; c < 6; c++) { /* X_k = T(d_k) C, column by column (C is symmetric: its rows) */
      shift_or_copy(t, e->at_root[k], e->d[k], C[c]);
      for (int i = 0; i < 6; i++) X[k][i][c] = t[i];
    }
  for (int k = 0; k < e->n; k++)
    for (int l = k; l < e->n; l++)
      for (int i = 0; i < 6; i++) { /* row i of X_k T(d_l)^T is T(d_l) applied to row i of X_k */
        double *K = step_row(s, e->x[k] + i) + e->x[l];
        shift_or_copy(t, e->at_root[l], e->d[l], X[k][i]);
        if (e->sgn[k] == e->sgn[l])
          for (int j = k == l ? i : 0; j < 6; j++) K[j] += t[j];
        else
          for (int j = k == l ? i : 0; j < 6; j++) K[j] -= t[j];
      }
}

/* The rates of whole group g's rows from x (solve order) into s->rate: a row's wrench at b
 * dotted with the ends' relative twist at b, sum sgn_k T(d_k)^T x_k; with y, y += h J^T diag(h
 * k + c) J x: the rows' wrench sum h (h k + c) rate w, carried to each end. */
static void whole_times(RowSolve *s, int g, const double *x, double *y) {
  const RsEnds *e = &s->ends[g];
  double V[6] = {0}, W[6] = {0}, t[6];
  for (int k = 0; k < e->n; k++) {
    const double *u = x + e->x[k];
    double wxd[3];
    v3_cross(wxd, u, e->d[k]);
    for (int i = 0; i < 3; i++) V[i] += e->sgn[k] * u[i], V[3 + i] += e->sgn[k] * (u[3 + i] + wxd[i]);
  }
  for (int r = s->row0[g]; r < s->row0[g + 1]; r++) {
    const double *w = s->jac + (size_t)(2 * r) * s->maxdof;
    double rate = 0.0;
    for (int i = 0; i < 6; i++) rate += w[i] * V[i];
    s->rate[r] = rate;
    const double v = s->stiff[r] * rate;
    for (int i = 0; i < 6; i++) W[i] += v * w[i];
  }
  if (!y) return;
  for (int k = 0; k < e->n; k++) {
    shift_or_copy(t, e->at_root[k], e->d[k], W);
    for (int i = 0; i < 6; i++) y[e->x[k] + i] += e->sgn[k] * t[i];
  }
}

/* The loads of whole group g's rows: their wrench at b, sum f w (the wrenches kept by
 * rhs_whole), on b, and the opposite of it carried to a's origin, T(p_b - p_a), on a. */
static void whole_loads(const RowSolve *s, const Pose *pose, int g, const double *f, double (*load)[6]) {
  const int a = s->row_body[2 * s->row0[g]], b = s->row_body[2 * s->row0[g] + 1];
  double W[6] = {0}, Wa[6], d[3];
  for (int r = s->row0[g]; r < s->row0[g + 1]; r++) {
    const double *w = s->jac + (size_t)(2 * r) * s->maxdof;
    for (int i = 0; i < 6; i++) W[i] += f[r] * w[i];
  }
  v3_sub(d, pose[b].p, pose[a].p);
  shift(Wa, d, W);
  for (int i = 0; i < 3; i++) {
    load[b][i] += W[3 + i], load[b][3 + i] += W[i];
    load[a][i] -= Wa[3 + i], load[a][3 + i] -= Wa[i];
  }
}

/* --- the solve: a past factor refined, or K assembled and factorised ----------------------------- */

/* The refinement's bounds. It stops at a normwise backward error of TOL: ||r - K x|| <= TOL
 * (max K_ii ||x|| + the largest single contribution to r) in the infinity norm (r is known to
 * round-off of its largest term, and |K| |x| <= (2 kd + 1) max K_ii ||x||). It gives up for a
 * fresh factor when a correction shrinks the residual by less than QMAX, or MAXC corrections
 * would not reach TOL at the rate of the last: a correction (a band solve and a product) costs
 * about a sixth of assembling and factorising K (tools/bench --steps). A step that needed MAXC
 * drops the factor: the next, with K moved further, would not make it. */
#define REFINE_TOL 1e-14
#define REFINE_QMAX 0.5
#define REFINE_MAXC 2

static double norm_inf(const double *x, int n) {
  double m = 0.0;
  for (int i = 0; i < n; i++) m = max_abs(m, x[i]);
  return m;
}

/* The largest diagonal entry of the assembled K, before it is factorised: K is positive
 * definite, so no entry is larger, and |K| |x| <= (2 kd + 1) this ||x||_inf. */
static double largest_diagonal(const RowSolve *s) {
  double m = 0.0;
  for (int i = 0; i < s->ncoord; i++) m = max_abs(m, step_row(s, i)[i]);
  return m;
}

/* y = K x without K: M x plus every group's rows; the rows' rates J x into s->rate. */
static void k_times(RowSolve *s, const double *x, double *y) {
  mass_times(s, x, y);
  for (int g = 0; g < s->ngroup; g++) {
    if (s->row0[g] == s->row0[g + 1] || s->slot_tree[2 * s->row0[g]] < 0) continue;
    if (s->whole[g]) whole_times(s, g, x, y);
    else group_times(s, g, x, y);
  }
}

/* s->rhs (r) into u+ with the factor of a past step: x = L^-T L^-1 r, corrected by the
 * residual r - K x (K this step's, matrix-free: k_times) until the backward error is TOL;
 * s->rate then holds J u+. 0, or -1 (s->rhs unchanged) when it contracts too slowly for the
 * factor to pay. */
static int refine(RowSolve *s) {
  const int n = s->ncoord, kd = s->kd;
  memcpy(s->r0, s->rhs, (size_t)n * sizeof *s->r0);
  if (LAPACKE_dpbtrs_work(LAPACK_COL_MAJOR, 'L', n, kd, 1, s->step_band, kd + 1, s->rhs, n)) goto fail;
  double last = norm_inf(s->r0, n); /* the residual of x = 0 */
  for (int c = 0;; c++) {
    k_times(s, s->rhs, s->res);
    for (int i = 0; i < n; i++) s->res[i] = s->r0[i] - s->res[i];
    const double e = norm_inf(s->res, n), goal = REFINE_TOL * (s->knorm * norm_inf(s->rhs, n) + s->rscale);
    if (!isfinite(e)) goto fail;
    if (e <= goal) {
      if (c == REFINE_MAXC) s->step_factor = 0; /* the next step would not make it */
      return 0;
    }
    /* each correction shrinks the residual about as much as this one did */
    const double q = e / last;
    if (c == REFINE_MAXC || !(q <= REFINE_QMAX) || e * pow(q, REFINE_MAXC - c) > goal) goto fail;
    last = e;
    if (LAPACKE_dpbtrs_work(LAPACK_COL_MAJOR, 'L', n, kd, 1, s->step_band, kd + 1, s->res, n)) goto fail;
    for (int i = 0; i < n; i++) s->rhs[i] += s->res[i];
    s->nrefine++;
  }
fail:
  memcpy(s->rhs, s->r0, (size_t)n * sizeof *s->rhs);
  return -1;
}

/* K assembled (M, then the groups in order) and u+ = K^-1 r by LAPACK's band Cholesky, its
 * factor kept for the next steps; s->rate then holds J u+. 0, or -1 when K is not positive
 * definite. */
static int factorise(RowSolve *s, double h) {
  const int n = s->ncoord, kd = s->kd;
  matrix_mass(s);
  for (int g = 0; g < s->ngroup; g++) {
    if (s->whole[g]) matrix_whole(s, g);
    else matrix_group(s, g);
  }
  s->knorm = largest_diagonal(s);
  s->step_factor = 0;
  if (LAPACKE_dpbsv_work(LAPACK_COL_MAJOR, 'L', n, kd, 1, s->step_band, kd + 1, s->rhs, n)) return -1;
  s->step_factor = s->reuse, s->step_h = h;
  s->nfactor++;
  for (int g = 0; g < s->ngroup; g++) {
    if (s->row0[g] == s->row0[g + 1] || s->slot_tree[2 * s->row0[g]] < 0) continue;
    if (s->whole[g]) {
      whole_times(s, g, s->rhs, NULL);
      continue;
    }
    for (int r = s->row0[g]; r < s->row0[g + 1]; r++) s->rate[r] = row_rate(s, r, s->rhs, s->x0);
  }
  return 0;
}

int rs_solve(RowSolve *s, double h, int explicit_forces, const Pose *pose, const double *u, const double (*ext)[6],
             const PhysRow *rows, double *f, double (*load)[6]) {
  memcpy(load, ext, (size_t)s->nbody * sizeof *load);
  s->factored = 0; /* the static tangent's factor is gone with the step (statics.c) */
  s->last_rows = 0;
  if (s->nrow == 0) return 0;
  kinematics(s, pose, explicit_forces ? NULL : s->need_s); /* the implicit step: only the S it reads */
  if (explicit_forces) {
    for (int r = 0; r < s->nrow; r++) rs_row_jacobian(s, pose, &rows[r], r);
    for (int r = 0; r < s->nrow; r++) f[r] = rows[r].bias - rows[r].k * rows[r].C - rows[r].c * row_rate(s, r, u, s->u0);
  } else {
    mass(s, pose);
    rhs_mass(s, h, pose, u, ext);
    for (int g = 0; g < s->ngroup; g++)
      s->last_rows += s->whole[g] ? rhs_whole(s, h, pose, rows, g) : rhs_group(s, h, pose, rows, g);
    for (int r = 0; r < s->nrow; r++) s->rate[r] = 0.0; /* a row on no moving tree has none */
    s->nstep++;
    if (s->ncoord > 0 && !(s->step_factor && s->step_h == h && refine(s) == 0) && factorise(s, h)) return -1;
    for (int r = 0; r < s->nrow; r++) {
      f[r] = rows[r].bias - rows[r].k * rows[r].C - implicit_gain(h, &rows[r]) * s->rate[r];
      if (!isfinite(f[r])) return -1;
    }
  }
  for (int g = 0; g < s->ngroup; g++) {
    if (s->whole[g] && !explicit_forces) {
      whole_loads(s, pose, g, f, load);
      continue;
    }
    for (int r = s->row0[g]; r < s->row0[g + 1]; r++) {
      add_row_load(pose, s->row_body[2 * r], -1.0, &rows[r], f[r], load);
      add_row_load(pose, s->row_body[2 * r + 1], 1.0, &rows[r], f[r], load);
    }
  }
  return 0;
}
