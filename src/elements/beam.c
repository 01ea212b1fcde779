/* beam.c: the Timoshenko beam element: closed-form matrices and the six compliant rows.
 * See beam.h for the formulation. */
#include "elements/beam.h"

#include "util/so3.h"

#include <string.h>

static double shear_factor(double EI, double kGA, double L, int euler_bernoulli) {
  if (euler_bernoulli) return 0.0;
  return 12.0 * EI / (kGA * L * L);
}

void beam_shear_factors(const BeamProps *p, double L, double *Py, double *Pz) {
  *Py = shear_factor(p->EIzz, p->kGAy, L, p->euler_bernoulli);
  *Pz = shear_factor(p->EIyy, p->kGAz, L, p->euler_bernoulli);
}

void beam_tip_stiffness(const BeamProps *p, double L, double K[6][6]) {
  double Py, Pz;
  beam_shear_factors(p, L, &Py, &Pz);
  memset(K, 0, sizeof(double) * 36);
  K[0][0] = p->EA / L;
  K[1][1] = 12.0 * p->EIzz / (L * L * L * (1.0 + Py));
  K[1][5] = K[5][1] = -6.0 * p->EIzz / (L * L * (1.0 + Py));
  K[2][2] = 12.0 * p->EIyy / (L * L * L * (1.0 + Pz));
  K[2][4] = K[4][2] = 6.0 * p->EIyy / (L * L * (1.0 + Pz));
  K[3][3] = p->GJ / L;
  K[4][4] = (4.0 + Pz) * p->EIyy / (L * (1.0 + Pz));
  K[5][5] = (4.0 + Py) * p->EIzz / (L * (1.0 + Py));
}

void beam_stiffness12(const BeamProps *p, double L, double K[12][12]) {
  double Py, Pz;
  beam_shear_factors(p, L, &Py, &Pz);
  const double L2 = L * L, L3 = L2 * L;
  const double ay = 12.0 * p->EIzz / (L3 * (1 + Py)), by = 6.0 * p->EIzz / (L2 * (1 + Py));
  const double cy = (4.0 + Py) * p->EIzz / (L * (1 + Py)), dy = (2.0 - Py) * p->EIzz / (L * (1 + Py));
  const double az = 12.0 * p->EIyy / (L3 * (1 + Pz)), bz = 6.0 * p->EIyy / (L2 * (1 + Pz));
  const double cz = (4.0 + Pz) * p->EIyy / (L * (1 + Pz)), dz = (2.0 - Pz) * p->EIyy / (L * (1 + Pz));
  const double ea = p->EA / L, gj = p->GJ / L;
  memset(K, 0, sizeof(double) * 144);
  /* axial and torsion */
  K[0][0] = K[6][6] = ea;   K[0][6] = K[6][0] = -ea;
  K[3][3] = K[9][9] = gj;   K[3][9] = K[9][3] = -gj;
  /* bending in x-y: v (1, 7), theta_z (5, 11) */
  K[1][1] = K[7][7] = ay;   K[1][7] = K[7][1] = -ay;
  K[1][5] = K[5][1] = by;   K[1][11] = K[11][1] = by;
  K[7][5] = K[5][7] = -by;  K[7][11] = K[11][7] = -by;
  K[5][5] = K[11][11] = cy; K[5][11] = K[11][5] = dy;
  /* bending in x-z: w (2, 8), theta_y (4, 10) */
  K[2][2] = K[8][8] = az;   K[2][8] = K[8][2] = -az;
  K[2][4] = K[4][2] = -bz;  K[2][10] = K[10][2] = -bz;
  K[8][4] = K[4][8] = bz;   K[8][10] = K[10][8] = bz;
  K[4][4] = K[10][10] = cz; K[4][10] = K[10][4] = dz;
}

void beam_init(BeamElement *e, const BeamProps *p, double L) {
  const double shear_y = p->euler_bernoulli ? 0.0 : L / p->kGAy;
  const double shear_z = p->euler_bernoulli ? 0.0 : L / p->kGAz;
  e->L = L;
  e->k[0] = p->EA / L;
  e->k[1] = 1.0 / (L * L * L / (12.0 * p->EIzz) + shear_y);
  e->k[2] = 1.0 / (L * L * L / (12.0 * p->EIyy) + shear_z);
  e->k[3] = p->GJ / L;
  e->k[4] = p->EIyy / L;
  e->k[5] = p->EIzz / L;
  e->centroid[0] = e->centroid[1] = 0.0;
  e->shear_centre[0] = e->shear_centre[1] = 0.0;
  e->twist_coupling[0] = e->twist_coupling[1] = e->twist_coupling[2] = 0.0;
  memset(e->shear_coupling, 0, sizeof e->shear_coupling);
  memset(e->coupled_k, 0, sizeof e->coupled_k);
  e->wagner_r0sq = e->wagner_beta[0] = e->wagner_beta[1] = e->wagner_EIn = 0.0;
}

/* Mid-points of the line at section offset (y, z), carried by a (at +L/2) and by b (at -L/2).
 * By quaternion rotation, not by the ends' matrices: the positions keep their bits, which the
 * modal analysis's finite differences of the rows (scenario/modes.c, steps of 1e-7) magnify. */
static void mid_points(const BeamElement *e, const Pose *A, const Pose *B, const double off[2],
                       double Pa[3], double Pb[3]) {
  const double ha[3] = {0.5 * e->L, off[0], off[1]}, hb[3] = {-0.5 * e->L, off[0], off[1]};
  pose_apply(Pa, A, ha);
  pose_apply(Pb, B, hb);
}

/* The large-twist terms (beam.h): the lengthening of the twisted fibres on the axial and the
 * bending rows (row 0, 4 and 5: C + 1/2 w theta_x^2 / L, Jacobian + w theta_x / L J_twist), the
 * remainder's quartic energy on the twist row (row 3), and the offsets' curvature in theta_x on
 * the twist row as stiffness with its bias raised alike (its force at rest is unchanged). The
 * damping stays the linear row's. Returns the twist row's exact tangent (beam_twist_tangent). */
static double wagner_rows(const BeamElement *e, double tx, const double jtw[3], PhysRow rows[6]) {
  if (e->wagner_r0sq == 0.0 && e->wagner_beta[0] == 0.0 && e->wagner_beta[1] == 0.0 && e->wagner_EIn == 0.0)
    return rows[3].k;
  const double L = e->L;
  const int row[3] = {0, 4, 5};
  const double w[3] = {e->wagner_r0sq, e->wagner_beta[1], -e->wagner_beta[0]};
  double kg = 0.0; /* d^2 U / d theta_x^2 from the offsets, the rows' forces held */
  for (int j = 0; j < 3; j++) {
    if (w[j] == 0.0) continue;
    PhysRow *r = &rows[row[j]];
    r->C += 0.5 * w[j] * tx * tx / L;
    const double g = w[j] * tx / L;
    for (int c = 0; c < 3; c++) r->ang[c] += g * jtw[c];
    r->mix[0] += g;
    const double f = r->bias - r->k * r->C; /* the row's force at rest: - dU / dC */
    kg -= f * w[j] / L;
  }
  PhysRow *t = &rows[3];
  const double c3 = e->wagner_EIn / (L * L * L);
  /* f = -k3 tx - 1/2 c3 tx^3 with tangent k3 + 3/2 c3 tx^2 + kg: bias = f + k tx */
  const double exact = t->k + 1.5 * c3 * tx * tx + kg;
  const double f = -t->k * tx - 0.5 * c3 * tx * tx * tx;
  /* past torsional buckling the row is kept positive for the solvers; beam_twist_tangent
   * tells the callers (an equilibrium there is unstable) */
  const double k = exact < 0.01 * t->k ? 0.01 * t->k : exact;
  t->bias = f + k * t->C;
  t->k = k;
  return exact;
}

/* A = Ta * frame_a, B = Tb * frame_b, by pose_mul's arithmetic (so the same bits), written
 * straight into place and side by side, so that the two normalisations' square roots and
 * divisions overlap. */
static void end_frames(const BeamElement *e, const Pose *Ta, const Pose *Tb, Pose *A, Pose *B) {
  q_rotate(A->p, Ta->q, e->frame_a.p);
  q_rotate(B->p, Tb->q, e->frame_b.p);
  v3_add(A->p, A->p, Ta->p);
  v3_add(B->p, B->p, Tb->p);
  q_mul(A->q, Ta->q, e->frame_a.q);
  q_mul(B->q, Tb->q, e->frame_b.q);
  const double na = sqrt(A->q[0] * A->q[0] + A->q[1] * A->q[1] + A->q[2] * A->q[2] + A->q[3] * A->q[3]);
  const double nb = sqrt(B->q[0] * B->q[0] + B->q[1] * B->q[1] + B->q[2] * B->q[2] + B->q[3] * B->q[3]);
  for (int i = 0; i < 4; i++) {
    A->q[i] /= na;
    B->q[i] /= nb;
  }
}

/* Row i's fields common to all six: bodies, stiffness, damping and the frame theta is measured
 * in; the rest zero (set by the caller). Every field is written once, without a memset. */
static void row_init(PhysRow *r, const BeamElement *e, int i, const double q[4], const double th[3]) {
  r->body_a = e->body_a;
  r->body_b = e->body_b;
  r->k = e->k[i];
  r->c = e->beta * e->k[i];
  r->bias = 0.0;
  r->follows = PHYS_ROW_FRAME_A;
  r->from[0] = r->from[1] = r->from[2] = 0.0;
  memcpy(r->frame_q, q, sizeof r->frame_q);
  v3_copy(r->theta, th);
  r->mix[0] = r->mix[1] = r->mix[2] = 0.0;
}

/* The rows without the large-twist terms; their twist and its Jacobian row (world) in tx, jtw.
 * End a's rotation is built once as a matrix: the axes are its columns and the Jacobian rows in
 * world axes (R_A Jinv^T's columns) its products with Jinv's rows. */
static void linear_rows(const BeamElement *e, const Pose *Ta, const Pose *Tb, PhysRow rows[6], double *tx,
                        double jtw[3]) {
  Pose A, B;
  end_frames(e, Ta, Tb, &A, &B);
  double Ra[3][3];
  q_to_matrix(Ra, A.q);
  double Pca[3], Pcb[3], Psa[3], Psb[3], dc[3], ds[3];
  mid_points(e, &A, &B, e->centroid, Pca, Pcb);
  mid_points(e, &A, &B, e->shear_centre, Psa, Psb);
  v3_sub(dc, Pcb, Pca);
  v3_sub(ds, Psb, Psa);

  double th[3], Jinv[3][3], jw[3][3]; /* jw[i]: R_A Jinv[i], the rows of theta in world axes */
  so3_relative_rotvec_jinv(A.q, B.q, th, Jinv);
  for (int i = 0; i < 3; i++) m3_apply(jw[i], Ra, Jinv[i]);

  /* the twist's Jacobian row, in world axes, for the coupled rows */
  v3_copy(jtw, jw[0]);
  *tx = th[0];
  for (int i = 0; i < 3; i++) {
    /* axial on the centroid line, shear on the shear-centre line */
    PhysRow *r = &rows[i];
    row_init(r, e, i, A.q, th);
    v3_set(r->lin, Ra[0][i], Ra[1][i], Ra[2][i]);
    v3_copy(r->point, i == 0 ? Pcb : Psb);
    r->ang[0] = r->ang[1] = r->ang[2] = 0.0;
    r->C = v3_dot(r->lin, i == 0 ? dc : ds);
  }
  for (int i = 3; i < 6; i++) {
    PhysRow *r = &rows[i];
    row_init(r, e, i, A.q, th);
    r->lin[0] = r->lin[1] = r->lin[2] = 0.0;
    v3_copy(r->point, Psb);
    v3_copy(r->ang, jw[i - 3]);
    r->mix[i - 3] = 1.0;
    r->C = th[i - 3];
  }
  /* twist-extension and twist-bend coupling of a tapered element (beam.h) */
  static const int coupled[3] = {0, 4, 5};
  for (int j = 0; j < 3; j++) {
    const double a = e->twist_coupling[j];
    if (a == 0.0) continue;
    PhysRow *r = &rows[coupled[j]];
    r->C += a * th[0];
    for (int c = 0; c < 3; c++) r->ang[c] += a * jtw[c];
    r->mix[0] += a;
  }
  /* the shear rows' coupling to the bending of their plane and to the twist (beam.h) */
  for (int p = 0; p < 2; p++) {
    const double *sc = e->shear_coupling[p];
    if (sc[0] == 0.0 && sc[1] == 0.0) continue;
    const int bend = p == 0 ? 2 : 1; /* theta_z for the shear along y, theta_y along z */
    const double *jb = jw[bend];
    PhysRow *r = &rows[1 + p];
    r->C += sc[0] * th[bend] + sc[1] * th[0];
    for (int c = 0; c < 3; c++) r->ang[c] += sc[0] * jb[c] + sc[1] * jtw[c];
    r->mix[bend] += sc[0];
    r->mix[0] += sc[1];
  }
  for (int i = 0; i < 6; i++)
    if (e->coupled_k[i] > 0.0) {
      rows[i].k = e->coupled_k[i];
      rows[i].c = e->beta * rows[i].k;
    }
}

void beam_rows(const BeamElement *e, const Pose *Ta, const Pose *Tb, PhysRow rows[6]) {
  double tx, jtw[3];
  linear_rows(e, Ta, Tb, rows, &tx, jtw);
  wagner_rows(e, tx, jtw, rows);
}

double beam_twist_tangent(const BeamElement *e, const Pose *Ta, const Pose *Tb) {
  PhysRow rows[6];
  double tx, jtw[3];
  linear_rows(e, Ta, Tb, rows, &tx, jtw);
  return wagner_rows(e, tx, jtw, rows);
}
