/* statics.c: the rows at rest, in the row solve's coordinates: the static residual and its
 * analytic tangent (the static solver's, sim/statics.c; the theory is beside the tangent's code
 * below).
 *
 * A state is a static equilibrium when, on every coordinate of every moving tree (a free
 * base's rotation about its origin and translation, each revolute joint's angle), the virtual
 * work of the external loads and of the rows' forces at rest vanishes:
 *     r = sum_i S_i^T ext_i + sum_rows J^T (bias - k C) = 0.
 * At rest a row's force is bias - k C (physics.h): its damping c multiplies the rate and does
 * no work on a static state. This is the same S and J the implicit step uses (rowsolve.c), so
 * the residual is the out-of-balance load the step would have to accelerate. */
#include <lapacke.h>
#include <math.h>
#include <string.h>

#include "physics/rowsolve_internal.h"
#include "util/so3.h"

void rs_coordinate_kinds(const RowSolve *s, unsigned char *rotation) {
  for (int t = 0; t < s->ntree; t++)
    for (int j = 0; j < s->tree[t].ndof; j++)
      rotation[s->u0[t] + j] = !(s->tree[t].free_base && j >= 3 && j < 6);
}

/* r += v and ref = max(ref, |v|), coordinate by coordinate, for one contribution v. */
static void contribute(const double *v, int n, double *r, double *ref) {
  for (int j = 0; j < n; j++) {
    const double a = fabs(v[j]);
    r[j] += v[j];
    if (a > ref[j]) ref[j] = a; /* fmax without its call (a NaN leaves ref as fmax does) */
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

/* --- the static tangent ---------------------------------------------------------------------------
 *
 * Newton's correction dq solves K dq = r, K = -dr/dq the tangent of the static forces r in
 * the same coordinates (a free base turned about its origin by a world rotation vector and
 * moved, each joint turned). r = sum_i S_i^T W_i, W_i = (moment about body i's origin, force)
 * of everything on body i, so
 *   K = sum_i S_i^T (-dW_i/dz) S  -  sum_i (dS_i^T/dq) W_i,
 * z = (phi, x) the bodies' own rotations (world, about their origins) and translations, dz = S dq.
 * The first sum, body by body:
 *  - the material stiffness of each row, f = bias - k C changing by -k J dq: sum k J^T J;
 *  - the geometric stiffness of each row, its force f held: its point (carried by body b)
 *    moves, its moment arms about both bodies' origins change, and its directions turn: lin
 *    with body a (beams, bushes: PHYS_ROW_FRAME_A), or as the unit vector of a line between
 *    its two points (springs, dampers, bump stops: d lin = (I - lin lin^T)(dP - dP_a) / length),
 *    or not at all (actuators); ang = R_A Jinv(theta)^T mix turns with body a and changes with
 *    the relative rotation theta, d theta = Jinv(theta) R_A^T (dphi_b - dphi_a), through the
 *    exact derivative of Jinv(theta)^T mix = mix + 1/2 theta x mix + c2 theta x (theta x mix);
 *  - the geometric stiffness of the dead loads: a world-fixed force F at an arm r from its
 *    body's origin, -[F][r] on that body's rotation.
 * The second sum is the multibodies' own: a welded part's or a joint's screw turns and moves
 * with the coordinates inboard of it (coordinate j's axis w_j and point c_j; a free base's
 * rotations are about world axes through its origin, so only that origin moves), and
 *   -dr_j/dq_k = -(dw_j . M_i + (dw_j x (p_i - c_j) + w_j x (v_ik - dc_j)) . F_i)
 * over the bodies i the coordinate moves, v_ik the motion of body i's origin under q_k.
 * Every term is exact (no difference quotients); tests/test_statics.c checks K against central
 * differences of r. K is not symmetric away from equilibrium (the coordinates are re-centred at
 * every state); its symmetric part is assembled (the asymmetry is of the order of r, so Newton
 * stays quadratic near the solution) into the same band as the implicit step's matrix and
 * solved by LAPACK's band Cholesky. A coordinate without stiffness (a wheel's spin: no row turns
 * it, its weight acts on its axis) would make K singular: a diagonal below 1e-12 of the largest
 * (rotations weighed as forces at `length`) is held, dq = 0. */

typedef double M3[3][3];

static void skew(M3 S, const double v[3]) {
  S[0][0] = 0.0, S[0][1] = -v[2], S[0][2] = v[1];
  S[1][0] = v[2], S[1][1] = 0.0, S[1][2] = -v[0];
  S[2][0] = -v[1], S[2][1] = v[0], S[2][2] = 0.0;
}

static void m3_mul(M3 C, const M3 A, const M3 B) {
  M3 T;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) T[i][j] = A[i][0] * B[0][j] + A[i][1] * B[1][j] + A[i][2] * B[2][j];
  memcpy(C, T, sizeof T);
}

/* C += s A. */
static void m3_axpy(M3 C, double s, const M3 A) {
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) C[i][j] += s * A[i][j];
}

/* c2 of Jinv (util/so3.h) and c2'(a) / a, a = |theta|. */
static void jinv_coefficients(double a, double *c2, double *c2p_a) {
  if (a < 0.1) {
    *c2 = 1.0 / 12.0 + a * a / 720.0 + a * a * a * a / 30240.0;
    *c2p_a = 1.0 / 360.0 + a * a / 7560.0;
    return;
  }
  const double s = sin(0.5 * a), cot = cos(0.5 * a) / s;
  *c2 = 1.0 / (a * a) - (1.0 + cos(a)) / (2.0 * a * sin(a));
  *c2p_a = (-2.0 / (a * a * a) + 1.0 / (4.0 * a * s * s) + cot / (2.0 * a * a)) / a;
}

/* What the angular rows of one element share: its frame's rotation R_A, Jinv(theta) R_A^T and
 * c2 (computed once per group, whose rows all measure the same theta in the same frame). */
typedef struct {
  int set;
  double theta[3], q[4];
  M3 R, JRt;
  double c2, c2p_a;
} Turn;

/* T = R_A D Jinv(theta) R_A^T: d ang / d(phi_b - phi_a), the part from theta, with D the
 * derivative of Jinv(theta)^T mix in theta. */
static void angular_turn(const PhysRow *r, Turn *tc, M3 T) {
  const double *th = r->theta, *mix = r->mix;
  if (!tc->set || memcmp(tc->theta, th, sizeof tc->theta) || memcmp(tc->q, r->frame_q, sizeof tc->q)) {
    double J[3][3];
    jinv_coefficients(v3_norm(th), &tc->c2, &tc->c2p_a);
    so3_left_jacobian_inv(th, J);
    for (int c = 0; c < 3; c++) {
      double e[3];
      q_axis(e, r->frame_q, c);
      for (int k = 0; k < 3; k++) tc->R[k][c] = e[k];
    }
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++) tc->JRt[i][j] = J[i][0] * tc->R[j][0] + J[i][1] * tc->R[j][1] + J[i][2] * tc->R[j][2];
    memcpy(tc->theta, th, sizeof tc->theta);
    memcpy(tc->q, r->frame_q, sizeof tc->q);
    tc->set = 1;
  }
  double u[3], w[3];
  v3_cross(u, th, mix);
  v3_cross(w, th, u);
  M3 D, Sm, Su, St;
  skew(Sm, mix), skew(Su, u), skew(St, th);
  m3_mul(D, St, Sm);
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      D[i][j] = -0.5 * Sm[i][j] - tc->c2 * (Su[i][j] + D[i][j]) + tc->c2p_a * w[i] * th[j];
  m3_mul(T, D, tc->JRt);
  m3_mul(T, tc->R, T);
}

/* The geometric stiffness of one row, its force f held, added to G[e] = -dW_e/dz (6 x 12) for
 * its load W_e on body e (0: a, 1: b), z = (phi_a, x_a, phi_b, x_b). The derivatives of its
 * point P, its lin and its ang are 3 x 12, kept as four 3 x 3 blocks (one per part of z). */
static void row_geometric(const PhysRow *r, double f, const Pose *pa, const Pose *pb, Turn *tc, double G[2][6][12]) {
  /* d lin / dz and d ang / dz by blocks; ang is zeroed as a whole, because which of its blocks
   * are set (mang) depends on the row's kind in ways -O3's flow analysis cannot follow */
  M3 lin[4], ang[4] = {{{0.0}}}, Srb, Sl, S;
  unsigned mlin = 0, mang = 0; /* which blocks are not zero */
  double rb[3];
  v3_sub(rb, r->point, pb->p);
  skew(Srb, rb); /* dP / dz = (0, 0, -[rb], 1) */
  skew(Sl, r->lin);
  if (r->follows == PHYS_ROW_FRAME_A) {
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++) lin[0][i][j] = -Sl[i][j];
    mlin = 1;
    if (v3_dot(r->mix, r->mix) > 0.0) {
      M3 T;
      skew(S, r->ang);
      angular_turn(r, tc, T);
      for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) ang[0][i][j] = -S[i][j] - T[i][j], ang[2][i][j] = T[i][j];
      mang = 1 | 4;
    }
  } else if (r->follows == PHYS_ROW_LINE) {
    double d[3], raa[3];
    v3_sub(d, r->point, r->from);
    const double len = v3_norm(d);
    if (len > 0.0) { /* d lin = N (dP - dP_a) / len, dP_a / dz = (-[raa], 1, 0, 0) */
      M3 N, Sa;
      for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) N[i][j] = ((i == j) - r->lin[i] * r->lin[j]) / len;
      v3_sub(raa, r->from, pa->p);
      skew(Sa, raa);
      m3_mul(lin[0], N, Sa);
      m3_mul(lin[2], N, Srb);
      for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) lin[1][i][j] = -N[i][j], lin[2][i][j] = -lin[2][i][j], lin[3][i][j] = N[i][j];
      mlin = 15;
    }
  }
  for (int e = 0; e < 2; e++) {
    const double s = e ? f : -f;
    double re[3];
    v3_sub(re, r->point, e ? pb->p : pa->p);
    M3 M[4], Sre;
    memset(M, 0, sizeof M);
    unsigned mask = mang | mlin | 4 | (e ? 0 : 2 | 8);
    for (int b = 0; b < 4; b++)
      if (mang & (1u << b)) m3_axpy(M[b], 1.0, ang[b]);
    /* -[lin] (dP - dx_e): a: (0, [lin], [lin][rb], -[lin]); b: (0, 0, [lin][rb], 0) */
    M3 LR;
    m3_mul(LR, Sl, Srb);
    m3_axpy(M[2], 1.0, LR);
    if (!e) m3_axpy(M[1], 1.0, Sl), m3_axpy(M[3], -1.0, Sl);
    skew(Sre, re); /* + [re] d lin */
    for (int b = 0; b < 4; b++)
      if (mlin & (1u << b)) {
        M3 X;
        m3_mul(X, Sre, lin[b]);
        m3_axpy(M[b], 1.0, X);
      }
    for (int b = 0; b < 4; b++) {
      if (!(mask & (1u << b))) continue;
      const int lb = (mlin >> b) & 1u;
      for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
          G[e][i][3 * b + j] -= s * M[b][i][j];
          if (lb) G[e][3 + i][3 * b + j] -= s * lin[b][i][j];
        }
    }
  }
}

/* The rows r0..r1 of a group as few: where every row with a force has directions that stay
 * fixed or turn with body a (PHYS_ROW_FIXED or PHYS_ROW_FRAME_A, the angular ones all of one
 * theta in one frame), row_geometric and the wrench are linear in (f lin, f ang, f mix), and
 * the point enters only through f lin: the group's geometric stiffness is that of one row per
 * distinct point, force 1, with lin = the sum of f lin at that point, and the angular parts
 * (ang = sum f ang, mix = sum f mix) on the first (a beam element's six rows on its centroid
 * and shear-centre lines: two rows' work). The count (at most RESULTANTS) with sum[] set, 0
 * when no row has a force, -1 when the rows must be taken one by one. */
#define RESULTANTS 6
static int group_resultants(const PhysRow *rows, int r0, int r1, PhysRow sum[RESULTANTS]) {
  const PhysRow *turn = NULL;
  int n = 0, follows = -1;
  for (int row = r0; row < r1; row++) {
    const PhysRow *pr = &rows[row];
    const double f = pr->bias - pr->k * pr->C;
    if (f == 0.0) continue;
    if ((pr->follows != PHYS_ROW_FIXED && pr->follows != PHYS_ROW_FRAME_A) || (follows >= 0 && pr->follows != follows))
      return -1;
    follows = pr->follows;
    const int turns = pr->follows == PHYS_ROW_FRAME_A && v3_dot(pr->mix, pr->mix) > 0.0;
    if (turns && !turn) turn = pr;
    else if (turns && (memcmp(pr->theta, turn->theta, sizeof pr->theta) || memcmp(pr->frame_q, turn->frame_q, sizeof pr->frame_q)))
      return -1;
    int slot = 0;
    if (v3_dot(pr->lin, pr->lin) > 0.0 || n == 0) { /* its linear part at its point */
      while (slot < n && memcmp(sum[slot].point, pr->point, sizeof pr->point)) slot++;
      if (slot == RESULTANTS) return -1;
      if (slot == n) {
        memset(&sum[n], 0, sizeof sum[n]);
        v3_copy(sum[n].point, pr->point);
        n++;
      }
    }
    for (int k = 0; k < 3; k++) {
      sum[slot].lin[k] += f * pr->lin[k];
      sum[0].ang[k] += f * pr->ang[k];
      if (turns) sum[0].mix[k] += f * pr->mix[k];
    }
  }
  for (int i = 0; i < n; i++) sum[i].follows = follows;
  if (turn) {
    memcpy(sum[0].theta, turn->theta, sizeof sum[0].theta);
    memcpy(sum[0].frame_q, turn->frame_q, sizeof sum[0].frame_q);
  }
  return n;
}

/* Adds v at (x, y) (solve order) to the symmetric part: half to each of (x, y) and (y, x). */
static void add_sym(RowSolve *s, int x, int y, double v) {
  if (x == y) s->band[rs_band_index(s, x, x)] += v;
  else if (x < y) s->band[rs_band_index(s, x, y)] += 0.5 * v;
  else s->band[rs_band_index(s, y, x)] += 0.5 * v;
}

/* K += S_e^T B S_f for a 6 x 6 block B between the own motions of bodies e and f (row stride
 * ld, columns from c0). */
static void add_body_block(RowSolve *s, int e, int f, const double *B, int ld, int c0) {
  const int te = s->body[e].tree, tf = s->body[f].tree, ne = s->tree[te].ndof, nf = s->tree[tf].ndof;
  if (ne == 0 || nf == 0) return;
  if (s->unit[e] && s->unit[f]) { /* two free bases: S = 1 on their first six coordinates */
    for (int i = 0; i < 6; i++)
      for (int j = 0; j < 6; j++)
        if (B[i * ld + c0 + j] != 0.0) add_sym(s, s->x0[te] + i, s->x0[tf] + j, B[i * ld + c0 + j]);
    return;
  }
  const double *Se = s->S + s->s0[e], *Sf = s->S + s->s0[f];
  for (int j = 0; j < nf; j++) {
    double col[6]; /* B S_f[:, j] */
    for (int r = 0; r < 6; r++) {
      double v = 0.0;
      for (int c = 0; c < 6; c++) v += B[r * ld + c0 + c] * Sf[c * nf + j];
      col[r] = v;
    }
    for (int i = 0; i < ne; i++) {
      double v = 0.0;
      for (int r = 0; r < 6; r++) v += Se[r * ne + i] * col[r];
      if (v != 0.0) add_sym(s, s->x0[te] + i, s->x0[tf] + j, v);
    }
  }
}

/* Adds a row's (or a load's) wrench on body b, sign sgn, to W (6 per body: moment about the
 * origin, force). */
static void add_wrench(const Pose *pose, int b, double sgn, const double P[3], const double F[3], const double T[3],
                       double (*W)[6]) {
  double arm[3], m[3];
  v3_sub(arm, P, pose[b].p);
  v3_cross(m, arm, F);
  for (int k = 0; k < 3; k++) W[b][k] += sgn * (m[k] + T[k]), W[b][3 + k] += sgn * F[k];
}

/* Coordinate j of body b's tree moves b: a base coordinate of a free tree, or a joint on b's
 * way to the base. */
static int moved_by(const RowSolve *s, int b, int j, int free_base) {
  if (free_base && j < 6) return 1;
  for (int x = b; x >= 0; x = s->body[x].parent)
    if (s->body[x].dof == j) return 1;
  return 0;
}

/* The multibodies' own kinematic stiffness, -(dS_i^T/dq) W_i, for every body that is not its
 * tree's base. */
static void kinematic_stiffness(RowSolve *s, const Pose *pose, const double (*W)[6]) {
  for (int i = 0; i < s->nbody; i++) {
    const RsBody *b = &s->body[i];
    const int t = b->tree, n = s->tree[t].ndof, fb = s->tree[t].free_base;
    if (n == 0 || b->parent < 0) continue;
    const double *Si = s->S + s->s0[i], *M = W[i], *F = W[i] + 3;
    int base = i;
    while (s->body[base].parent >= 0) base = s->body[base].parent;
    for (int j = 0; j < n; j++) {
      if (!moved_by(s, i, j, fb) || (fb && j >= 3 && j < 6)) continue; /* a translation's screw is fixed */
      double w[3], c[3];
      int link = -1;
      if (fb && j < 3) {
        v3_set(w, j == 0, j == 1, j == 2);
        v3_copy(c, pose[base].p);
      } else {
        for (int x = i; x >= 0; x = s->body[x].parent)
          if (s->body[x].dof == j) link = x;
        q_rotate(w, pose[link].q, s->body[link].axis);
        pose_apply(c, &pose[link], s->body[link].pivot);
      }
      for (int k = 0; k < n; k++) {
        double dw[3] = {0, 0, 0}, dc[3] = {0, 0, 0}, vik[3];
        for (int r = 0; r < 3; r++) vik[r] = Si[(3 + r) * n + k];
        if (link < 0) { /* a base rotation: its centre, the base's origin, moves */
          const double *Sb = s->S + s->s0[base];
          for (int r = 0; r < 3; r++) dc[r] = Sb[(3 + r) * n + k];
        } else if (s->body[link].parent >= 0) { /* a joint: its axis and pivot move with its parent */
          const int p = s->body[link].parent;
          const double *Sp = s->S + s->s0[p];
          double wp[3], d[3], wxd[3];
          for (int r = 0; r < 3; r++) wp[r] = Sp[r * n + k], dc[r] = Sp[(3 + r) * n + k];
          v3_cross(dw, wp, w);
          v3_sub(d, c, pose[p].p);
          v3_cross(wxd, wp, d);
          v3_add(dc, dc, wxd);
        }
        double arm[3], a1[3], a2[3], rel[3];
        v3_sub(arm, pose[i].p, c);
        v3_cross(a1, dw, arm);
        v3_sub(rel, vik, dc);
        v3_cross(a2, w, rel);
        v3_add(a1, a1, a2);
        const double term = v3_dot(dw, M) + v3_dot(a1, F);
        if (term != 0.0) add_sym(s, s->x0[t] + j, s->x0[t] + k, -term);
      }
    }
  }
}

/* The material stiffness of group g, sum k J^T J, into the band (rowsolve.c's assemble_group
 * with the static gain). */
static void material_group(RowSolve *s, const PhysRow *rows, int g) {
  const int r0 = s->row0[g], r1 = s->row0[g + 1];
  if (r0 == r1) return;
  const int t0 = s->slot_tree[2 * r0], t1 = s->slot_tree[2 * r0 + 1];
  if (t0 < 0) return;
  const int n0 = s->tree[t0].ndof, n1 = t1 >= 0 ? s->tree[t1].ndof : 0, m = n0 + n1;
  double *K = s->local, *Jc = s->jc;
  int *idx = s->idx;
  for (int i = 0; i < n0; i++) idx[i] = s->x0[t0] + i;
  for (int j = 0; j < n1; j++) idx[n0 + j] = s->x0[t1] + j;
  memset(K, 0, (size_t)(m * m) * sizeof *K);
  for (int r = r0; r < r1; r++) {
    const double k = rows[r].k;
    if (!(k > 0.0)) continue;
    memcpy(Jc, s->jac + (size_t)(2 * r) * s->maxdof, (size_t)n0 * sizeof *Jc);
    if (n1) memcpy(Jc + n0, s->jac + (size_t)(2 * r + 1) * s->maxdof, (size_t)n1 * sizeof *Jc);
    for (int i = 0; i < m; i++)
      for (int j = i; j < m; j++) K[i * m + j] += k * Jc[i] * Jc[j];
  }
  for (int j = 0; j < m; j++)
    for (int i = 0; i <= j; i++) s->band[rs_band_index(s, idx[i], idx[j])] += K[i * m + j];
}

/* Holds the coordinates without stiffness: their rows and columns cleared, the diagonal set,
 * the right-hand side 0. Returns how many. */
static int hold_free_coordinates(RowSolve *s, double length) {
  double top = 0.0;
  int held = 0;
  memset(s->held, 0, (size_t)s->ncoord);
  for (int t = 0; t < s->ntree; t++)
    for (int j = 0; j < s->tree[t].ndof; j++) {
      const int x = s->x0[t] + j, r = !(s->tree[t].free_base && j >= 3 && j < 6);
      const double w = r ? length * length : 1.0;
      top = fmax(top, s->band[rs_band_index(s, x, x)] / w);
    }
  for (int t = 0; t < s->ntree; t++)
    for (int j = 0; j < s->tree[t].ndof; j++) {
      const int x = s->x0[t] + j, r = !(s->tree[t].free_base && j >= 3 && j < 6);
      const double w = r ? length * length : 1.0;
      if (s->band[rs_band_index(s, x, x)] / w > 1e-12 * top) continue;
      for (int y = x - s->kd; y <= x + s->kd; y++)
        if (y >= 0 && y < s->ncoord) s->band[y <= x ? rs_band_index(s, y, x) : rs_band_index(s, x, y)] = 0.0;
      s->band[rs_band_index(s, x, x)] = top > 0.0 ? top * w : 1.0;
      s->rhs[x] = 0.0;
      s->held[x] = 1;
      held++;
    }
  return held;
}

/* The static tangent's symmetric part into the band (upper, solve order). */
static void assemble_tangent(RowSolve *s, const Pose *pose, const PhysRow *rows, const PhysLoad *loads, int nload,
                             int geometric, int fresh) {
  s->factored = 0;
  memset(s->band, 0, (size_t)(s->kd + 1) * (size_t)s->ncoord * sizeof *s->band);
  if (!fresh) {
    rs_kinematics(s, pose);
    for (int row = 0; row < s->nrow; row++) rs_row_jacobian(s, pose, &rows[row], row);
  }
  for (int g = 0; g < s->ngroup; g++) material_group(s, rows, g);
  if (geometric) {
    double (*W)[6] = s->wrench;
    memset(W, 0, (size_t)s->nbody * sizeof *W);
    for (int g = 0; g < s->ngroup; g++) { /* the rows of a group act between the same two bodies */
      const int r0 = s->row0[g], r1 = s->row0[g + 1];
      if (r0 == r1) continue;
      const int a = s->row_body[2 * r0], b = s->row_body[2 * r0 + 1];
      double G[2][6][12];
      Turn tc;
      int any = 0;
      memset(G, 0, sizeof G);
      tc.set = 0;
      PhysRow sum[RESULTANTS];
      const int merged = group_resultants(rows, r0, r1, sum);
      for (int i = 0; i < merged; i++) { /* rows carrying the group's resultants, their force 1 */
        add_wrench(pose, b, 1.0, sum[i].point, sum[i].lin, sum[i].ang, W);
        add_wrench(pose, a, -1.0, sum[i].point, sum[i].lin, sum[i].ang, W);
        row_geometric(&sum[i], 1.0, &pose[a], &pose[b], &tc, G);
        any = 1;
      }
      for (int row = r0; merged < 0 && row < r1; row++) {
        const PhysRow *pr = &rows[row];
        const double f = pr->bias - pr->k * pr->C;
        if (f == 0.0) continue;
        double F[3], T[3];
        v3_scale(F, pr->lin, f);
        v3_scale(T, pr->ang, f);
        add_wrench(pose, b, 1.0, pr->point, F, T, W);
        add_wrench(pose, a, -1.0, pr->point, F, T, W);
        row_geometric(pr, f, &pose[a], &pose[b], &tc, G);
        any = 1;
      }
      const int ends[2] = {a, b};
      for (int e = 0; any && e < 2; e++)
        for (int c = 0; c < 2; c++)
          if (rs_moves(s, ends[e]) && rs_moves(s, ends[c])) add_body_block(s, ends[e], ends[c], &G[e][0][0], 12, 6 * c);
    }
    for (int l = 0; l < nload; l++) {
      const PhysLoad *ld = &loads[l];
      const int b = ld->body;
      if (!rs_moves(s, b)) continue;
      add_wrench(pose, b, 1.0, ld->point, ld->force, ld->torque, W);
      double arm[3], B[36];
      M3 SF, Sr, K;
      v3_sub(arm, ld->point, pose[b].p);
      skew(SF, ld->force), skew(Sr, arm);
      m3_mul(K, SF, Sr);
      memset(B, 0, sizeof B);
      for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) B[i * 6 + j] = -K[i][j];
      add_body_block(s, b, b, B, 6, 0);
    }
    kinematic_stiffness(s, pose, (const double(*)[6])W);
  }
}

int rs_static_tangent(RowSolve *s, const Pose *pose, const PhysRow *rows, const PhysLoad *loads, int nload,
                      int geometric, int fresh, double *K) {
  const int n = s->ncoord;
  if (n == 0) return 0;
  assemble_tangent(s, pose, rows, loads, nload, geometric, fresh);
  for (int ta = 0; ta < s->ntree; ta++)
    for (int i = 0; i < s->tree[ta].ndof; i++)
      for (int tb = 0; tb < s->ntree; tb++)
        for (int j = 0; j < s->tree[tb].ndof; j++) {
          const int x = s->x0[ta] + i, y = s->x0[tb] + j, lo = x < y ? x : y, hi = x < y ? y : x;
          K[(size_t)(s->u0[ta] + i) * n + s->u0[tb] + j] = hi - lo <= s->kd ? s->band[rs_band_index(s, lo, hi)] : 0.0;
        }
  return n;
}

int rs_static_correction(RowSolve *s, const Pose *pose, const PhysRow *rows, const PhysLoad *loads, int nload,
                         int geometric, int fresh, double length, const double *r, double *dq, int *held) {
  *held = 0;
  if (s->ncoord == 0) return 0;
  assemble_tangent(s, pose, rows, loads, nload, geometric, fresh);
  for (int t = 0; t < s->ntree; t++)
    for (int j = 0; j < s->tree[t].ndof; j++) s->rhs[s->x0[t] + j] = r[s->u0[t] + j];
  *held = hold_free_coordinates(s, length);
  if (LAPACKE_dpbsv_work(LAPACK_COL_MAJOR, 'U', s->ncoord, s->kd, 1, s->band, s->kd + 1, s->rhs, s->ncoord))
    return -1;
  s->factored = 1; /* the band holds K's Cholesky factor now */
  for (int t = 0; t < s->ntree; t++)
    for (int j = 0; j < s->tree[t].ndof; j++) dq[s->u0[t] + j] = s->rhs[s->x0[t] + j];
  return 0;
}

int rs_static_resolve(RowSolve *s, const double *r, double *dq) {
  if (!s->factored) return -1;
  if (s->ncoord == 0) return 0;
  for (int t = 0; t < s->ntree; t++)
    for (int j = 0; j < s->tree[t].ndof; j++) {
      const int x = s->x0[t] + j;
      s->rhs[x] = s->held[x] ? 0.0 : r[s->u0[t] + j];
    }
  if (LAPACKE_dpbtrs_work(LAPACK_COL_MAJOR, 'U', s->ncoord, s->kd, 1, s->band, s->kd + 1, s->rhs, s->ncoord))
    return -1;
  for (int t = 0; t < s->ntree; t++)
    for (int j = 0; j < s->tree[t].ndof; j++) dq[s->u0[t] + j] = s->rhs[s->x0[t] + j];
  return 0;
}
