/* test_beam.c: the Timoshenko element against its closed form.
 *  - Eq. (1) corrected, entry by entry, and symmetric;
 *  - the 12x12 stiffness the six rows produce (J^T diag(k) J, J by finite differences of the
 *    row values) equals Przemieniecki's closed form, so the mid-point rows are Eq. (1);
 *  - rigid translation and large rigid rotation give zero row values (no force);
 *  - the closed form has rigid modes in its null space (the paper's typo would not);
 *  - the twist coupling of a tapered element (twist_coupling): rigid motion still gives zero
 *    row values, the rows' Jacobians are the derivatives of their values (the rows stay the
 *    gradient of 1/2 k C^2), an end torque twists by T L / GJ as without it and extends and
 *    bends the element by -a theta;
 *  - the one-pass rotation vector and inverse Jacobian beam_rows uses (so3_relative_rotvec_jinv)
 *    against the two-pass functions and against the Jacobian's definition (finite differences
 *    of the rotation vector under a small rotation in a's axes), at angles from 0 to pi and
 *    across the series branch; the rotation matrix (q_to_matrix, m3_apply) against q_rotate. */
#include "check.h"
#include "elements/beam.h"
#include "util/so3.h"

static BeamProps bar(int euler_bernoulli) {
  /* Solid steel 6 x 110 mm (Table 1): E = 210 GPa, nu = 0.3, kappa = 5/6. */
  const double E = 210e9, G = E / 2.6, A = 6e-3 * 0.11, kappa = 5.0 / 6.0;
  BeamProps p = {E * A, G * 0.006 * 0.006 * 0.006 * 0.11 * 0.3, E * 0.006 * 0.11 * 0.11 * 0.11 / 12.0,
                 E * 0.11 * 0.006 * 0.006 * 0.006 / 12.0, kappa * G * A, kappa * G * A, euler_bernoulli};
  return p;
}

/* Pose perturbed by a small displacement dq = (du, dtheta) (world). */
static Pose perturb(const Pose *T, const double dq[6]) {
  Pose r = *T;
  double dr[4];
  for (int k = 0; k < 3; k++) r.p[k] += dq[k];
  q_from_rotvec(dr, dq + 3);
  q_mul(r.q, dr, T->q);
  q_normalize(r.q);
  return r;
}

/* 12x12 stiffness of the rows at poses (Ta, Tb): K = J^T diag(k) J, J = dC/dq (central). */
static void row_stiffness12(const BeamElement *e, const Pose *Ta, const Pose *Tb, double K[12][12]) {
  double J[6][12];
  const double h = 1e-7;
  for (int j = 0; j < 12; j++) {
    double dq[6] = {0};
    PhysRow plus[6], minus[6];
    dq[j % 6] = h;
    Pose a1 = j < 6 ? perturb(Ta, dq) : *Ta, b1 = j < 6 ? *Tb : perturb(Tb, dq);
    beam_rows(e, &a1, &b1, plus);
    dq[j % 6] = -h;
    Pose a2 = j < 6 ? perturb(Ta, dq) : *Ta, b2 = j < 6 ? *Tb : perturb(Tb, dq);
    beam_rows(e, &a2, &b2, minus);
    for (int i = 0; i < 6; i++) J[i][j] = (plus[i].C - minus[i].C) / (2 * h);
  }
  for (int r = 0; r < 12; r++)
    for (int c = 0; c < 12; c++) {
      double s = 0;
      for (int i = 0; i < 6; i++) s += J[i][r] * e->k[i] * J[i][c];
      K[r][c] = s;
    }
}

static void test_tip_stiffness_closed_form(void) {
  for (int eb = 0; eb <= 1; eb++) {
    const BeamProps p = bar(eb);
    const double L = 0.5;
    double K[6][6];
    beam_tip_stiffness(&p, L, K);
    const double Py = eb ? 0 : 12 * p.EIzz / (p.kGAy * L * L), Pz = eb ? 0 : 12 * p.EIyy / (p.kGAz * L * L);
    CHECK_REL(K[0][0], p.EA / L, 1e-14);
    CHECK_REL(K[1][1], 12 * p.EIzz / (L * L * L * (1 + Py)), 1e-14);
    CHECK_REL(K[2][2], 12 * p.EIyy / (L * L * L * (1 + Pz)), 1e-14);
    CHECK_REL(K[3][3], p.GJ / L, 1e-14);
    CHECK_REL(K[4][4], (4 + Pz) * p.EIyy / (L * (1 + Pz)), 1e-14);
    CHECK_REL(K[5][5], (4 + Py) * p.EIzz / (L * (1 + Py)), 1e-14);
    CHECK_REL(K[1][5], -6 * p.EIzz / (L * L * (1 + Py)), 1e-14);
    CHECK_REL(K[2][4], 6 * p.EIyy / (L * L * (1 + Pz)), 1e-14);
    int sym = 1, zeros = 1;
    for (int i = 0; i < 6; i++)
      for (int j = 0; j < 6; j++) {
        sym &= K[i][j] == K[j][i];
        const int coupled = (i == j) || (i == 1 && j == 5) || (i == 5 && j == 1) || (i == 2 && j == 4) ||
                            (i == 4 && j == 2);
        if (!coupled) zeros &= K[i][j] == 0.0;
      }
    CHECK(sym);
    CHECK(zeros);
    /* One element clamped at a: tip deflection under P is P L^3/(3 EI) + P L/(kGA), exactly. */
    const double P = 1200.0;
    const double det = K[2][2] * K[4][4] - K[2][4] * K[4][2];
    const double w = P * K[4][4] / det; /* solve [K22 K24; K42 K44] (w, ty) = (P, 0) */
    const double want = P * L * L * L / (3 * p.EIyy) + (eb ? 0.0 : P * L / p.kGAz);
    CHECK_REL(w, want, 1e-12);
  }
}

static void test_rows_equal_closed_form_12(void) {
  for (int eb = 0; eb <= 1; eb++) {
    const BeamProps p = bar(eb);
    const double L = 0.25;
    BeamElement e = {0};
    beam_init(&e, &p, L);
    pose_identity(&e.frame_a);
    pose_identity(&e.frame_b);
    Pose Ta, Tb;
    pose_identity(&Ta);
    pose_identity(&Tb);
    Tb.p[0] = L;
    double Kr[12][12], Kc[12][12];
    row_stiffness12(&e, &Ta, &Tb, Kr);
    beam_stiffness12(&p, L, Kc);
    double scale = 0;
    for (int i = 0; i < 12; i++) scale = fmax(scale, fabs(Kc[i][i]));
    int sym = 1;
    for (int i = 0; i < 12; i++)
      for (int j = 0; j < 12; j++) {
        sym &= Kc[i][j] == Kc[j][i];
        /* finite differences: agree to 1e-6 of the largest entry of each row/column pair */
        const double tol = 1e-6 * sqrt(fabs(Kc[i][i] * Kc[j][j])) + 1e-9 * scale;
        CHECK_NEAR(Kr[i][j], Kc[i][j], tol);
      }
    CHECK(sym);
  }
}

/* K times a rigid-body mode of the two nodes must vanish (fails with the paper's typo). */
static void test_closed_form_rigid_modes(void) {
  const BeamProps p = bar(0);
  const double L = 0.3;
  double K[12][12];
  beam_stiffness12(&p, L, K);
  for (int mode = 0; mode < 6; mode++) {
    double u[12] = {0};
    if (mode < 3) {
      u[mode] = u[6 + mode] = 1.0; /* translation */
    } else {
      const int ax = mode - 3;   /* rotation about axis ax through node a */
      u[3 + ax] = u[9 + ax] = 1.0;
      const double r[3] = {L, 0, 0}, w[3] = {ax == 0, ax == 1, ax == 2};
      double v[3];
      v3_cross(v, w, r);
      for (int k = 0; k < 3; k++) u[6 + k] = v[k];
    }
    double fmax_ = 0;
    for (int i = 0; i < 12; i++) {
      double f = 0;
      for (int j = 0; j < 12; j++) f += K[i][j] * u[j];
      fmax_ = fmax(fmax_, fabs(f));
    }
    CHECK_NEAR(fmax_, 0.0, 1e-9 * K[5][5]);
  }
}

static void rigid_motion_no_force(const double coupling[3]) {
  const BeamProps p = bar(0);
  const double L = 0.2;
  BeamElement e = {0};
  beam_init(&e, &p, L);
  for (int j = 0; j < 3; j++) e.twist_coupling[j] = coupling[j];
  /* Element frames rotated in their bodies, to exercise frame composition. */
  const double ra[3] = {0.3, -0.2, 0.1}, rb[3] = {-0.1, 0.4, 0.2};
  q_from_rotvec(e.frame_a.q, ra);
  q_from_rotvec(e.frame_b.q, rb);
  v3_set(e.frame_a.p, 0.01, 0.02, -0.03);
  v3_set(e.frame_b.p, -0.02, 0.01, 0.05);
  e.centroid[0] = 0.012;
  e.centroid[1] = -0.02;
  e.shear_centre[0] = -0.01;
  e.shear_centre[1] = 0.035;
  /* Undeformed: world frame A = I at origin, B = A translated by L along x. */
  Pose A, B, Ta, Tb, inv;
  pose_identity(&A);
  B = A;
  B.p[0] = L;
  /* Body poses so that Ta * frame_a = A and Tb * frame_b = B. */
  q_conj(inv.q, e.frame_a.q);
  q_rotate(inv.p, inv.q, e.frame_a.p);
  v3_scale(inv.p, inv.p, -1.0);
  pose_mul(&Ta, &A, &inv);
  q_conj(inv.q, e.frame_b.q);
  q_rotate(inv.p, inv.q, e.frame_b.p);
  v3_scale(inv.p, inv.p, -1.0);
  pose_mul(&Tb, &B, &inv);
  PhysRow rows[6];
  beam_rows(&e, &Ta, &Tb, rows);
  for (int i = 0; i < 6; i++) CHECK_NEAR(rows[i].C, 0.0, 1e-12);
  /* Rigid motion: 75 deg about an oblique axis plus a 2 m translation. */
  const double axis[3] = {0.48, -0.6, 0.64}, angle = 75.0 * M_PI / 180.0;
  double rv[3];
  v3_scale(rv, axis, angle);
  Pose R;
  q_from_rotvec(R.q, rv);
  v3_set(R.p, 2.0, -1.0, 0.5);
  Pose Ta2, Tb2;
  pose_mul(&Ta2, &R, &Ta);
  pose_mul(&Tb2, &R, &Tb);
  beam_rows(&e, &Ta2, &Tb2, rows);
  for (int i = 0; i < 6; i++) CHECK_NEAR(rows[i].C, 0.0, 1e-12);
  /* Sanity: a real deformation does give row values (a 1 mm transverse offset of b). */
  Tb2.p[2] += 1e-3;
  beam_rows(&e, &Ta2, &Tb2, rows);
  const double c[3] = {rows[0].C, rows[1].C, rows[2].C};
  CHECK_NEAR(v3_norm(c), 1e-3, 1e-12);
}

static void test_rigid_motion_no_force(void) {
  static const double none[3] = {0, 0, 0}, tapered[3] = {0.004, -0.3, 0.13};
  rigid_motion_no_force(none);
  rigid_motion_no_force(tapered);
}

/* Tip block of the rows (node a fixed) by finite differences, solved for a tip load. */
static void tip_response(const BeamElement *e, const double f[6], double u[6]) {
  Pose Ta, Tb;
  pose_identity(&Ta);
  pose_identity(&Tb);
  Tb.p[0] = e->L;
  double K[12][12], A[6][7];
  row_stiffness12(e, &Ta, &Tb, K);
  for (int i = 0; i < 6; i++) {
    for (int j = 0; j < 6; j++) A[i][j] = K[6 + i][6 + j];
    A[i][6] = f[i];
  }
  for (int c = 0; c < 6; c++) { /* Gauss-Jordan with partial pivoting */
    int p = c;
    for (int r = c + 1; r < 6; r++)
      if (fabs(A[r][c]) > fabs(A[p][c])) p = r;
    for (int k = 0; k < 7; k++) {
      double t = A[c][k];
      A[c][k] = A[p][k];
      A[p][k] = t;
    }
    for (int r = 0; r < 6; r++) {
      if (r == c) continue;
      const double m = A[r][c] / A[c][c];
      for (int k = c; k < 7; k++) A[r][k] -= m * A[c][k];
    }
  }
  for (int i = 0; i < 6; i++) u[i] = A[i][6] / A[i][i];
}

/* Offsets: a transverse force through the shear centre bends without twist; through the
 * centroid it also twists by F e L / GJ; an axial force on the centroid line does not bend. */
static void test_offsets(void) {
  const BeamProps p = bar(0);
  const double L = 0.4, F = 100.0, ys = -0.03, zs = 0.01, yc = 0.02, zc = -0.005;
  BeamElement e = {0};
  beam_init(&e, &p, L);
  pose_identity(&e.frame_a);
  pose_identity(&e.frame_b);
  e.centroid[0] = yc;
  e.centroid[1] = zc;
  e.shear_centre[0] = ys;
  e.shear_centre[1] = zs;
  double u[6];
  /* F along z at (L, ys, zs): moment about the node = r x F = (ys F, 0, 0) */
  const double at_sc[6] = {0, 0, F, ys * F, 0, 0};
  tip_response(&e, at_sc, u);
  CHECK_NEAR(u[3], 0.0, 1e-12);
  CHECK_REL(u[2], F * L * L * L / (3 * p.EIyy) + F * L / p.kGAz, 1e-6);
  /* the same force at the centroid: extra torque (yc - ys) F */
  const double at_c[6] = {0, 0, F, yc * F, 0, 0};
  tip_response(&e, at_c, u);
  CHECK_REL(u[3], (yc - ys) * F * L / p.GJ, 1e-6);
  /* axial force on the centroid line: moments (zc F, -yc F) about the node; pure stretch */
  const double axial[6] = {F, 0, 0, 0, zc * F, -yc * F};
  tip_response(&e, axial, u);
  CHECK_REL(u[0], F * L / p.EA, 1e-6);
  /* a wrong centroid line would rotate the tip by about yc F L / EIzz = 1.9e-3 rad */
  CHECK_NEAR(u[4], 0.0, 1e-9);
  CHECK_NEAR(u[5], 0.0, 1e-9);
}

/* The coupled rows: with node a fixed and the twist and bending free, an end torque T twists
 * the element by T L / GJ and offsets it by -a theta (axial on the centroid line, bending about
 * y and z); the rows' Jacobians (ang, lin at the point) match central differences of C at a
 * deformed pose; a zero coupling leaves the rows as they were. */
static void test_twist_coupling(void) {
  const BeamProps p = bar(0);
  const double L = 0.3, T = 50.0, a[3] = {0.004, -0.3, 0.13};
  BeamElement e = {0};
  beam_init(&e, &p, L);
  pose_identity(&e.frame_a);
  pose_identity(&e.frame_b);
  e.centroid[0] = 0.02;
  e.centroid[1] = -0.005;
  e.shear_centre[0] = -0.03;
  e.shear_centre[1] = 0.01;
  BeamElement plain = e;
  for (int j = 0; j < 3; j++) e.twist_coupling[j] = a[j];
  /* a pure torque: the axial and bending rows are free, so their C relax to zero */
  const double f[6] = {0, 0, 0, T, 0, 0};
  double u[6], u0[6];
  tip_response(&e, f, u);
  tip_response(&plain, f, u0);
  const double theta = T * L / p.GJ;
  CHECK_REL(u[3], theta, 1e-6);
  CHECK_REL(u0[3], theta, 1e-6);
  CHECK_REL(u[4], -a[1] * theta, 1e-5);
  CHECK_REL(u[5], -a[2] * theta, 1e-5);
  /* the axial row on the centroid line (yc, zc) = (0.02, -0.005): its elongation there,
   * u_x + zc theta_y - yc theta_z, is -a0 theta */
  CHECK_REL(u[0] + (-0.005) * u[4] - 0.02 * u[5], -a[0] * theta, 1e-4);
  /* Jacobians at a deformed pose */
  Pose Ta, Tb;
  pose_identity(&Ta);
  pose_identity(&Tb);
  const double rv[3] = {0.2, -0.1, 0.15};
  q_from_rotvec(Tb.q, rv);
  v3_set(Tb.p, L + 0.002, 0.003, -0.001);
  PhysRow rows[6];
  beam_rows(&e, &Ta, &Tb, rows);
  const double h = 1e-7;
  for (int k = 0; k < 6; k++) { /* body b: 3 translations, 3 rotations about world axes at the point */
    for (int i = 0; i < 6; i++) {
      double dq[6] = {0};
      PhysRow plus[6], minus[6];
      dq[k] = h;
      Pose b1 = perturb(&Tb, dq);
      dq[k] = -h;
      Pose b2 = perturb(&Tb, dq);
      if (k >= 3) { /* perturb() turns about the body origin: keep rows[i].point fixed */
        double r[3], d1[3], d2[3];
        v3_sub(r, rows[i].point, Tb.p);
        double w1[4], w2[4], e1[3] = {0}, e2[3] = {0};
        e1[k - 3] = h;
        e2[k - 3] = -h;
        q_from_rotvec(w1, e1);
        q_from_rotvec(w2, e2);
        q_rotate(d1, w1, r);
        q_rotate(d2, w2, r);
        for (int c = 0; c < 3; c++) {
          b1.p[c] += r[c] - d1[c];
          b2.p[c] += r[c] - d2[c];
        }
      }
      beam_rows(&e, &Ta, &b1, plus);
      beam_rows(&e, &Ta, &b2, minus);
      const double fd = (plus[i].C - minus[i].C) / (2 * h), jac = k < 3 ? rows[i].lin[k] : rows[i].ang[k - 3];
      CHECK_NEAR(fd, jac, 1e-6);
    }
  }
}

/* The large-twist terms (beam.h wagner_*): at a pose twisted by 0.5 rad and bent, the rows'
 * Jacobians are the derivatives of their values, and the rows' forces at rest are minus the
 * gradient of the element's energy U = sum 1/2 k_i C_i^2 (the offset rows) + 1/2 k3 theta_x^2 +
 * 1/8 E I_n theta_x^4 / L^3 (so the twist row's added stiffness leaves its force alone). */
static double wagner_energy(const BeamElement *e, const Pose *Ta, const Pose *Tb) {
  PhysRow r[6];
  beam_rows(e, Ta, Tb, r);
  double U = 0.0;
  for (int i = 0; i < 6; i++)
    if (i != 3) U += 0.5 * r[i].k * r[i].C * r[i].C;
  const double t = r[3].C, L = e->L;
  return U + 0.5 * e->k[3] * t * t + 0.125 * e->wagner_EIn * t * t * t * t / (L * L * L);
}

static void test_wagner(void) {
  const BeamProps p = bar(0);
  const double L = 0.3;
  BeamElement e = {0};
  beam_init(&e, &p, L);
  pose_identity(&e.frame_a);
  pose_identity(&e.frame_b);
  e.centroid[1] = -0.005;
  e.shear_centre[1] = 0.03;
  e.wagner_r0sq = 3e-3;
  e.wagner_beta[0] = 0.02;
  e.wagner_beta[1] = -0.15;
  e.wagner_EIn = 210e9 * 3e-10;
  Pose Ta, Tb;
  pose_identity(&Ta);
  pose_identity(&Tb);
  const double rv[3] = {0.5, -0.02, 0.03};
  q_from_rotvec(Tb.q, rv);
  v3_set(Tb.p, L - 0.001, 0.002, -0.001);
  PhysRow rows[6];
  beam_rows(&e, &Ta, &Tb, rows);
  CHECK(rows[3].k > e.k[3]);
  const double tx = rows[3].C, c3 = e.wagner_EIn / (L * L * L);
  CHECK_REL(rows[3].bias - rows[3].k * rows[3].C, -e.k[3] * tx - 0.5 * c3 * tx * tx * tx, 1e-12);
  const double h = 1e-7;
  for (int k = 0; k < 6; k++) {
    double dq[6] = {0};
    dq[k] = h;
    const Pose b1 = perturb(&Tb, dq);
    dq[k] = -h;
    const Pose b2 = perturb(&Tb, dq);
    PhysRow plus[6], minus[6];
    beam_rows(&e, &Ta, &b1, plus);
    beam_rows(&e, &Ta, &b2, minus);
    double work = 0.0, scale = 0.0; /* - sum f_i dC_i/dq_k */
    for (int i = 0; i < 6; i++) {
      double r[3], x[3], dC;
      v3_sub(r, rows[i].point, Tb.p);
      if (k < 3) dC = rows[i].lin[k];
      else {
        double ek[3] = {0, 0, 0};
        ek[k - 3] = 1.0;
        v3_cross(x, ek, r);
        dC = v3_dot(rows[i].lin, x) + rows[i].ang[k - 3];
      }
      CHECK_NEAR((plus[i].C - minus[i].C) / (2 * h), dC, 1e-6);
      const double f = rows[i].bias - rows[i].k * rows[i].C;
      work -= f * dC;
      scale = fmax(scale, fabs(f * dC));
    }
    const double dU = (wagner_energy(&e, &Ta, &b1) - wagner_energy(&e, &Ta, &b2)) / (2 * h);
    CHECK_NEAR(dU, work, 1e-6 * scale + 1e-9);
  }
}

/* Relative rotation qb = qa * exp(angle * axis), and both rotation vector paths. */
static void test_so3_one_pass(void) {
  const double angles[] = {0.0, 1e-7, 5e-5, 0.99e-4, 1.01e-4, 1e-3, 0.3, 1.7, 3.0, 3.14159};
  const double axes[3][3] = {{1, 0, 0}, {0.48, -0.6, 0.64}, {-0.36, 0.8, 0.48}};
  double qa[4] = {0.1, -0.3, 0.2, 0.9};
  q_normalize(qa);
  double worst_two = 0.0, worst_fd = 0.0;
  for (size_t i = 0; i < sizeof angles / sizeof angles[0]; i++)
    for (int n = 0; n < 3; n++) {
      double rv[3], dq[4], qb[4];
      v3_scale(rv, axes[n], angles[i]);
      q_from_rotvec(dq, rv);
      q_mul(qb, qa, dq);
      for (int flip = 0; flip < 2; flip++) { /* -qb is the same rotation (w < 0) */
        double q2[4];
        for (int k = 0; k < 4; k++) q2[k] = flip ? -qb[k] : qb[k];
        double th[3], J[3][3], th2[3], J2[3][3];
        so3_relative_rotvec_jinv(qa, q2, th, J);
        so3_relative_rotvec(qa, q2, th2);
        so3_left_jacobian_inv(th2, J2);
        for (int r = 0; r < 3; r++) {
          CHECK_NEAR(th[r], rv[r], 1e-12);
          CHECK_NEAR(th[r], th2[r], 1e-15);
          /* near pi the two-pass coefficient (1 + cos a) / (2 a sin a) loses digits (1 + cos a
           * ~ 4e-12 at 3.14159: 3e-5 of it); the one pass takes cot(a / 2) from the quaternion,
           * so there it is held to the finite differences only */
          for (int c = 0; c < 3 && angles[i] <= 3.0; c++) {
            CHECK_NEAR(J[r][c], J2[r][c], 1e-14);
            if (fabs(J[r][c] - J2[r][c]) > worst_two) worst_two = fabs(J[r][c] - J2[r][c]);
          }
        }
        /* d theta / dt = Jinv omega for qb turned by omega t in a's axes: qb' = qa exp(w t) qa^-1 qb
         * (steps of 1e-6 rad: no wrap past pi from 3.14159) */
        const double h = 1e-6;
        for (int c = 0; c < 3; c++) {
          double w[3] = {0, 0, 0}, tp[3], tm[3];
          for (int sgn = 0; sgn < 2; sgn++) {
            double rw[4], qw[4], qai[4], t1[4], t2[4], Jx[3][3];
            w[c] = sgn ? -h : h;
            q_from_rotvec(rw, w);
            q_mul(t1, qa, rw);
            q_conj(qai, qa);
            q_mul(qw, t1, qai);
            q_mul(t2, qw, q2);
            so3_relative_rotvec_jinv(qa, t2, sgn ? tm : tp, Jx);
          }
          for (int r = 0; r < 3; r++) {
            const double fd = (tp[r] - tm[r]) / (2.0 * h);
            CHECK_NEAR(J[r][c], fd, 1e-8);
            if (fabs(J[r][c] - fd) > worst_fd) worst_fd = fabs(J[r][c] - fd);
          }
        }
      }
    }
  printf("so3 one pass: inverse Jacobian against the two-pass functions within %.2g, against finite "
         "differences within %.2g\n", worst_two, worst_fd);
}

static void test_rotation_matrix(void) {
  double q[4] = {-0.2, 0.5, 0.7, -0.4}, R[3][3];
  q_normalize(q);
  q_to_matrix(R, q);
  const double v[3] = {0.3, -1.2, 2.5};
  double a[3], b[3];
  m3_apply(a, R, v);
  q_rotate(b, q, v);
  for (int k = 0; k < 3; k++) CHECK_NEAR(a[k], b[k], 1e-15 * 3.0);
  for (int j = 0; j < 3; j++) {
    double ax[3];
    q_axis(ax, q, j);
    for (int k = 0; k < 3; k++) CHECK_NEAR(R[k][j], ax[k], 1e-15);
    for (int i = 0; i < 3; i++) {
      const double d = R[0][i] * R[0][j] + R[1][i] * R[1][j] + R[2][i] * R[2][j];
      CHECK_NEAR(d, i == j ? 1.0 : 0.0, 1e-15);
    }
  }
}

int main(void) {
  test_tip_stiffness_closed_form();
  test_rows_equal_closed_form_12();
  test_closed_form_rigid_modes();
  test_rigid_motion_no_force();
  test_offsets();
  test_twist_coupling();
  test_wagner();
  test_so3_one_pass();
  test_rotation_matrix();
  return check_report("test_beam");
}
