/* rowsolve.c: the implicit row forces of one step (see rowsolve.h).
 *
 * A step, top to bottom (rs_solve):
 *   kinematics   S_i: body i's angular and origin velocity from its tree's coordinates (6 x n)
 *   mass         M = sum S_i^T diag(I_i, m_i) S_i per tree, and its Cholesky factor L
 *   predict      u* = u + h M^-1 Q from the external loads and the plain-force rows
 *   jacobians    each row's J on the trees its ends move with, G = L^-1 J^T, the rhs
 *   assemble     A = G^T G + diag(CFM) in LAPACK's upper band storage
 *   factorise    dpbsv; f = lambda / h
 *   loads        the rows' forces onto the bodies, for the bridge to apply
 * The structure (which rows meet on which tree, the order, the band) is fixed when the solver
 * is made; only the numbers change from step to step. */
#include "physics/rowsolve.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* One end of a row on a moving tree: its Jacobian and G = L^-1 J^T are at jac + k n. */
typedef struct {
  int pos;  /* position of the row in the solve order */
  int slot; /* its Jacobian in the jacobian buffer (nrow * 2 slots of maxdof) */
} RsEnd;

struct RowSolve {
  int nbody, ntree, ngroup, nrow, maxdof, kd, last_rows;
  RsBody *body;
  RsTree *tree;
  int *topo;      /* nbody: parents before children */
  int *u0;        /* ntree + 1: first coordinate of each tree in u */
  int *s0;        /* nbody: body i's S (6 x ndof, row major) at S + s0[i] */
  unsigned char *unit; /* nbody: S = (1 0), the base of a free tree */
  int *m0;        /* ntree: tree t's M / L (ndof x ndof, row major) at M + m0[t] */
  double *S, *M, *ustar, *q;
  int *group;     /* nrow: the group of each row */
  int *pos;       /* nrow: the row's position in the solve order */
  int *slot_tree; /* nrow * 2: the tree of each Jacobian slot, -1 if unused */
  double *jac;    /* nrow * 2 * maxdof: J, then G in place */
  int *end0;      /* ntree + 1: the ends on tree t at end[end0[t] .. end0[t + 1]] */
  RsEnd *end;
  double *band, *rhs, *cfm; /* (kd + 1) x nrow, nrow, nrow: in solve order */
  unsigned char *plain;     /* nrow: a row without stiffness and damping this step */
};

static int moves(const RowSolve *s, int body) { return s->tree[s->body[body].tree].ndof > 0; }

/* --- structure (rs_create) ----------------------------------------------------------------------- */

/* The order the solve takes the groups in: reverse Cuthill-McKee on the graph of groups that
 * share a moving tree, so that A is banded whatever order the model made them in. */
static int order_groups(const RowSolve *s, const int (*gb)[2], int *rank) {
  const int n = s->ngroup;
  int *deg = calloc((size_t)n + 1, sizeof *deg), *seen = calloc((size_t)n + 1, sizeof *seen);
  int *order = calloc((size_t)n + 1, sizeof *order);
  unsigned char *adj = calloc((size_t)n * (size_t)n + 1, 1);
  if (!deg || !seen || !order || !adj) {
    free(deg), free(seen), free(order), free(adj);
    return -1;
  }
  for (int a = 0; a < n; a++)
    for (int b = 0; b < n; b++) {
      if (a == b) continue;
      int share = 0;
      for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++)
          share |= moves(s, gb[a][i]) && s->body[gb[a][i]].tree == s->body[gb[b][j]].tree;
      adj[(size_t)a * n + b] = (unsigned char)share;
      deg[a] += share;
    }
  int len = 0;
  while (len < n) {
    int start = -1; /* an unvisited group of least degree starts the next component */
    for (int g = 0; g < n; g++)
      if (!seen[g] && (start < 0 || deg[g] < deg[start])) start = g;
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
  for (int k = 0; k < n; k++) rank[order[n - 1 - k]] = k;
  free(deg), free(seen), free(order), free(adj);
  return 0;
}

/* Positions of the rows, the Jacobian slots, the ends per tree and the half bandwidth. */
static int layout_rows(RowSolve *s, const int *row0, const int (*gb)[2]) {
  int *rank = calloc((size_t)s->ngroup + 1, sizeof *rank), *first = calloc((size_t)s->ngroup + 1, sizeof *first);
  if (!rank || !first || order_groups(s, gb, rank)) {
    free(rank), free(first);
    return -1;
  }
  int *by_rank = calloc((size_t)s->ngroup + 1, sizeof *by_rank);
  if (!by_rank) {
    free(rank), free(first);
    return -1;
  }
  for (int g = 0; g < s->ngroup; g++) by_rank[rank[g]] = g;
  for (int k = 0, p = 0; k < s->ngroup; k++) {
    first[by_rank[k]] = p;
    p += row0[by_rank[k] + 1] - row0[by_rank[k]];
  }
  for (int g = 0; g < s->ngroup; g++)
    for (int r = row0[g]; r < row0[g + 1]; r++) s->group[r] = g, s->pos[r] = first[g] + r - row0[g];
  free(rank), free(first), free(by_rank);

  /* slot 0: end a's tree (or b's when a does not move); slot 1: b's tree when it is another */
  for (int r = 0; r < s->nrow; r++) {
    const int a = gb[s->group[r]][0], b = gb[s->group[r]][1];
    const int ta = moves(s, a) ? s->body[a].tree : -1, tb = moves(s, b) ? s->body[b].tree : -1;
    s->slot_tree[2 * r] = ta >= 0 ? ta : tb;
    s->slot_tree[2 * r + 1] = (ta >= 0 && tb >= 0 && tb != ta) ? tb : -1;
  }
  for (int t = 0; t <= s->ntree; t++) s->end0[t] = 0;
  for (int k = 0; k < 2 * s->nrow; k++)
    if (s->slot_tree[k] >= 0) s->end0[s->slot_tree[k] + 1]++;
  for (int t = 0; t < s->ntree; t++) s->end0[t + 1] += s->end0[t];
  s->end = calloc((size_t)s->end0[s->ntree] + 1, sizeof *s->end);
  int *fill = calloc((size_t)s->ntree + 1, sizeof *fill);
  if (!s->end || !fill) {
    free(fill);
    return -1;
  }
  s->kd = 0;
  for (int k = 0; k < 2 * s->nrow; k++) {
    const int t = s->slot_tree[k];
    if (t < 0) continue;
    s->end[s->end0[t] + fill[t]++] = (RsEnd){s->pos[k / 2], k};
  }
  for (int t = 0; t < s->ntree; t++) {
    int lo = s->nrow, hi = -1;
    for (int e = s->end0[t]; e < s->end0[t + 1]; e++) {
      lo = s->end[e].pos < lo ? s->end[e].pos : lo;
      hi = s->end[e].pos > hi ? s->end[e].pos : hi;
    }
    if (hi - lo > s->kd) s->kd = hi - lo;
  }
  free(fill);
  return 0;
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
      if (!done[i] && s->body[i].parent == s->topo[head]) {
        if (s->body[i].tree != s->body[s->topo[head]].tree) break;
        s->topo[n++] = i, done[i] = 1;
      }
  free(done);
  return n == s->nbody ? 0 : -1;
}

RowSolve *rs_create(int nbody, const RsBody *body, int ntree, const RsTree *tree, int ngroup, const int *row0,
                    const int (*group_body)[2]) {
  RowSolve *s = calloc(1, sizeof *s);
  if (!s) return NULL;
  s->nbody = nbody, s->ntree = ntree, s->ngroup = ngroup, s->nrow = row0[ngroup];
  s->body = calloc((size_t)nbody + 1, sizeof *s->body);
  s->tree = calloc((size_t)ntree + 1, sizeof *s->tree);
  s->topo = calloc((size_t)nbody + 1, sizeof *s->topo);
  s->u0 = calloc((size_t)ntree + 1, sizeof *s->u0);
  s->s0 = calloc((size_t)nbody + 1, sizeof *s->s0);
  s->m0 = calloc((size_t)ntree + 1, sizeof *s->m0);
  s->end0 = calloc((size_t)ntree + 1, sizeof *s->end0);
  s->unit = calloc((size_t)nbody + 1, 1);
  if (!s->body || !s->tree || !s->topo || !s->u0 || !s->s0 || !s->m0 || !s->end0 || !s->unit) goto fail;
  memcpy(s->body, body, (size_t)nbody * sizeof *body);
  memcpy(s->tree, tree, (size_t)ntree * sizeof *tree);
  if (topo_order(s)) goto fail;
  int ns = 0, nm = 0;
  for (int t = 0; t < ntree; t++) {
    s->u0[t + 1] = s->u0[t] + tree[t].ndof;
    s->m0[t] = nm;
    nm += tree[t].ndof * tree[t].ndof;
    if (tree[t].ndof > s->maxdof) s->maxdof = tree[t].ndof;
  }
  for (int i = 0; i < nbody; i++) {
    s->s0[i] = ns, ns += 6 * tree[body[i].tree].ndof;
    s->unit[i] = body[i].parent < 0 && tree[body[i].tree].free_base;
  }
  const size_t nr = (size_t)s->nrow + 1;
  s->S = calloc((size_t)ns + 1, sizeof *s->S);
  s->M = calloc((size_t)nm + 1, sizeof *s->M);
  s->ustar = calloc((size_t)s->u0[ntree] + 1, sizeof *s->ustar);
  s->q = calloc((size_t)s->u0[ntree] + 1, sizeof *s->q);
  s->group = calloc(nr, sizeof *s->group);
  s->pos = calloc(nr, sizeof *s->pos);
  s->slot_tree = calloc(2 * nr, sizeof *s->slot_tree);
  s->jac = calloc(2 * nr * (size_t)(s->maxdof + 1), sizeof *s->jac);
  s->rhs = calloc(nr, sizeof *s->rhs);
  s->cfm = calloc(nr, sizeof *s->cfm);
  s->plain = calloc(nr, 1);
  if (!s->S || !s->M || !s->ustar || !s->q || !s->group || !s->pos || !s->slot_tree || !s->jac || !s->rhs ||
      !s->cfm || !s->plain || layout_rows(s, row0, group_body))
    goto fail;
  s->band = calloc((size_t)(s->kd + 1) * nr, sizeof *s->band);
  if (!s->band) goto fail;
  return s;
fail:
  rs_free(s);
  return NULL;
}

void rs_free(RowSolve *s) {
  if (!s) return;
  free(s->body), free(s->tree), free(s->topo), free(s->u0), free(s->s0), free(s->m0), free(s->S), free(s->M);
  free(s->ustar), free(s->q), free(s->group), free(s->pos), free(s->slot_tree), free(s->jac), free(s->end0);
  free(s->end), free(s->band), free(s->rhs), free(s->cfm), free(s->plain), free(s->unit);
  free(s);
}

int rs_rows(const RowSolve *s) { return s->last_rows; }
int rs_bandwidth(const RowSolve *s) { return s->kd; }

/* --- one step ------------------------------------------------------------------------------------ */

/* S_i for every body, parents first: a welded body moves with its parent's frame, a revolute
 * one adds its own column (axis, axis x (origin - pivot)). */
static void kinematics(RowSolve *s, const Pose *pose) {
  for (int k = 0; k < s->nbody; k++) {
    const int i = s->topo[k];
    const RsBody *b = &s->body[i];
    const int n = s->tree[b->tree].ndof;
    double *S = s->S + s->s0[i];
    if (n == 0) continue;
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

/* In-place Cholesky M = L L^T (lower, row major, n x n; the diagonal keeps 1 / L_jj, which is
 * all the solves need); -1 if not positive definite. */
static int cholesky(double *L, int n) {
  for (int j = 0; j < n; j++) {
    double d = L[j * n + j];
    for (int k = 0; k < j; k++) d -= L[j * n + k] * L[j * n + k];
    if (!(d > 0.0)) return -1;
    const double inv = 1.0 / sqrt(d);
    L[j * n + j] = inv;
    for (int i = j + 1; i < n; i++) {
      double v = L[i * n + j];
      for (int k = 0; k < j; k++) v -= L[i * n + k] * L[j * n + k];
      L[i * n + j] = v * inv;
    }
  }
  return 0;
}

static void forward(const double *L, int n, double *x) { /* x <- L^-1 x */
  for (int i = 0; i < n; i++) {
    double v = x[i];
    for (int k = 0; k < i; k++) v -= L[i * n + k] * x[k];
    x[i] = v * L[i * n + i];
  }
}

static void backward(const double *L, int n, double *x) { /* x <- L^-T x */
  for (int i = n - 1; i >= 0; i--) {
    double v = x[i];
    for (int k = i + 1; k < n; k++) v -= L[k * n + i] * x[k];
    x[i] = v * L[i * n + i];
  }
}

/* M per moving tree: the sum of every body's S^T diag(I_world, m) S, factorised. */
static int mass(RowSolve *s, const Pose *pose) {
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
    for (int j = 0; j < n; j++) {
      double Ij[6]; /* diag(I, m) times column j of S */
      for (int r = 0; r < 3; r++) {
        Ij[r] = Iw[r][0] * S[0 * n + j] + Iw[r][1] * S[1 * n + j] + Iw[r][2] * S[2 * n + j];
        Ij[r + 3] = b->mass * S[(r + 3) * n + j];
      }
      for (int l = j; l < n; l++) {
        double v = 0.0;
        for (int r = 0; r < 6; r++) v += S[r * n + l] * Ij[r];
        M[l * n + j] += v; /* lower triangle: the factorisation reads only that */
      }
    }
  }
  for (int t = 0; t < s->ntree; t++)
    if (s->tree[t].ndof && cholesky(s->M + s->m0[t], s->tree[t].ndof)) return -1;
  return 0;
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
static void add_transposed(const double *S, int n, int unit, const double w[6], double *q) {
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

/* u* = u + h M^-1 Q, Q the generalised loads of every body's load so far. */
static void predict(RowSolve *s, double h, const double *u, const double (*load)[6]) {
  memset(s->q, 0, (size_t)s->u0[s->ntree] * sizeof *s->q);
  for (int i = 0; i < s->nbody; i++) {
    const int t = s->body[i].tree, n = s->tree[t].ndof;
    const double w[6] = {load[i][3], load[i][4], load[i][5], load[i][0], load[i][1], load[i][2]};
    if (n) add_transposed(s->S + s->s0[i], n, s->unit[i], w, s->q + s->u0[t]);
  }
  for (int t = 0; t < s->ntree; t++) {
    const int n = s->tree[t].ndof;
    double *q = s->q + s->u0[t];
    forward(s->M + s->m0[t], n, q);
    backward(s->M + s->m0[t], n, q);
    for (int j = 0; j < n; j++) s->ustar[s->u0[t] + j] = u[s->u0[t] + j] + h * q[j];
  }
}

/* Row r's Jacobian into its slots (zeroed first): +w_b S_b - w_a S_a, w = (arm x lin + ang; lin). */
static void row_jacobian(RowSolve *s, const Pose *pose, const PhysRow *r, int row) {
  const int ends[2] = {r->body_a, r->body_b};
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
    add_transposed(s->S + s->s0[b], n, s->unit[b], w, s->jac + (size_t)(2 * row + k) * s->maxdof);
  }
}

/* J u for row r with the coordinates x (u or u*). */
static double row_rate(const RowSolve *s, int row, const double *x) {
  double v = 0.0;
  for (int k = 0; k < 2; k++) {
    const int t = s->slot_tree[2 * row + k];
    if (t < 0) continue;
    const double *J = s->jac + (size_t)(2 * row + k) * s->maxdof;
    for (int j = 0; j < s->tree[t].ndof; j++) v += J[j] * x[s->u0[t] + j];
  }
  return v;
}

/* A = G^T G + diag(CFM) (upper band, column major: A(i, j), i <= j, at kd + i - j + j (kd + 1)). */
static void assemble(RowSolve *s) {
  const int kd = s->kd, ld = kd + 1, nrow = s->nrow;
  memset(s->band, 0, (size_t)ld * (size_t)nrow * sizeof *s->band);
  for (int t = 0; t < s->ntree; t++) {
    const int n = s->tree[t].ndof;
    for (int e = s->end0[t]; e < s->end0[t + 1]; e++) {
      const RsEnd *x = &s->end[e];
      if (s->plain[x->slot / 2]) continue;
      const double *gx = s->jac + (size_t)x->slot * s->maxdof;
      for (int f = s->end0[t]; f < s->end0[t + 1]; f++) {
        const RsEnd *y = &s->end[f];
        if (y->pos < x->pos || s->plain[y->slot / 2]) continue;
        const double *gy = s->jac + (size_t)y->slot * s->maxdof;
        double v = 0.0;
        for (int j = 0; j < n; j++) v += gx[j] * gy[j];
        s->band[(size_t)(kd + x->pos - y->pos) + (size_t)y->pos * ld] += v;
      }
    }
  }
  for (int p = 0; p < nrow; p++) s->band[(size_t)kd + (size_t)p * ld] += s->cfm[p];
}

int rs_solve(RowSolve *s, double h, int explicit_forces, const Pose *pose, const double *u, const double (*ext)[6],
             const PhysRow *rows, double *f, double (*load)[6]) {
  memcpy(load, ext, (size_t)s->nbody * sizeof *load);
  s->last_rows = 0;
  if (s->nrow == 0) return 0;
  kinematics(s, pose);
  if (explicit_forces) {
    for (int r = 0; r < s->nrow; r++) {
      row_jacobian(s, pose, &rows[r], r);
      f[r] = rows[r].bias - rows[r].k * rows[r].C - rows[r].c * row_rate(s, r, u);
      add_row_load(pose, rows[r].body_a, -1.0, &rows[r], f[r], load);
      add_row_load(pose, rows[r].body_b, 1.0, &rows[r], f[r], load);
    }
    s->last_rows = 0;
    return 0;
  }
  if (mass(s, pose)) return -1;
  int nsolve = 0;
  for (int r = 0; r < s->nrow; r++) { /* plain-force rows act before the prediction */
    const double hk_c = h * rows[r].k + rows[r].c;
    s->plain[r] = !(hk_c > 0.0);
    if (!s->plain[r]) {
      nsolve++;
      continue;
    }
    f[r] = rows[r].bias;
    add_row_load(pose, rows[r].body_a, -1.0, &rows[r], f[r], load);
    add_row_load(pose, rows[r].body_b, 1.0, &rows[r], f[r], load);
  }
  s->last_rows = nsolve;
  predict(s, h, u, (const double(*)[6])load);
  for (int r = 0; r < s->nrow; r++) {
    const int p = s->pos[r];
    if (s->plain[r]) {
      s->rhs[p] = 0.0, s->cfm[p] = 1.0; /* a decoupled unit row: lambda = 0 */
      continue;
    }
    const PhysRow *row = &rows[r];
    const double hk_c = h * row->k + row->c;
    row_jacobian(s, pose, row, r);
    s->rhs[p] = (row->bias - row->k * row->C) / hk_c - row_rate(s, r, s->ustar);
    s->cfm[p] = 1.0 / (h * hk_c);
    for (int k = 0; k < 2; k++) {
      const int t = s->slot_tree[2 * r + k];
      if (t >= 0) forward(s->M + s->m0[t], s->tree[t].ndof, s->jac + (size_t)(2 * r + k) * s->maxdof);
    }
  }
  assemble(s);
  if (s->nrow > 0 && LAPACKE_dpbsv_work(LAPACK_COL_MAJOR, 'U', s->nrow, s->kd, 1, s->band, s->kd + 1, s->rhs, s->nrow))
    return -1;
  for (int r = 0; r < s->nrow; r++) {
    if (s->plain[r]) continue;
    f[r] = s->rhs[s->pos[r]] / h;
    if (!isfinite(f[r])) return -1;
    add_row_load(pose, rows[r].body_a, -1.0, &rows[r], f[r], load);
    add_row_load(pose, rows[r].body_b, 1.0, &rows[r], f[r], load);
  }
  return 0;
}
