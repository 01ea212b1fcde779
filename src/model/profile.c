/* profile.c: thin-walled section properties of a midline polyline (open or single-cell closed)
 * with one thickness per straight segment; used for the torsion beam's sections and printed by
 * `ctbarig section`.
 *
 * Method: classical thin-walled beam theory, every integral exact on each straight segment
 * (coordinates and sectorial coordinates are linear along a segment, the shear flow quadratic;
 * products up to degree 4 are integrated with 3-point Gauss-Legendre, exact to degree 5).
 *  - A, centroid, Iyy/Izz/Iyz: midline integrals plus each segment's own t^3 L / 12 rotated to
 *    the segment (the solid-rectangle term), so one segment is the solid rectangle exactly.
 *    The shear and warping calculations use the midline inertias only (thin-walled theory;
 *    this keeps the shear flow's resultant exactly equal to the applied force).
 *  - Principal axes: Mohr's circle, tan 2a = -2 Iyz / (Iyy - Izz).
 *  - J: open sum L t^3 / 3; closed Bredt 4 Am^2 / oint ds/t (Megson, "Aircraft Structures for
 *    Engineering Students", torsion of thin-walled beams).
 *  - Shear centre, open: principal pole of the sectorial coordinate, int omega y dA =
 *    int omega z dA = 0 (Vlasov, "Thin-walled elastic beams", ch. 1; Timoshenko & Gere,
 *    "Theory of Elastic Stability", 5.3); closed: moment equilibrium of the shear flow
 *    q(s) = q_open(s) + q0 for unit shear forces, q0 from zero twist oint q/t ds = 0 (Megson,
 *    shear of closed-section beams), the open flow from the unsymmetric formula (Megson, shear
 *    of open-section beams):
 *      q_open(s) = -(Vy Iyy - Vz Iyz)/D int t y ds - (Vz Izz - Vy Iyz)/D int t z ds,
 *      D = Iyy Izz - Iyz^2 (centroidal y, z).
 *  - Cw about the shear centre: int omega_n^2 t ds; open with the sectorial coordinate, closed
 *    with the closed-section warping function d omega = (h - psi/t) ds, psi = 2 Am / oint ds/t
 *    (Benscoter, J. Appl. Mech. 1954; Kollbrunner & Basler, "Torsion in Structures"), omega_n = omega
 *    minus its mean. For a b x h box this gives t b^2 h^2 (b - h)^2 / (24 (b + h)).
 *  - The thickness (secondary) warping of open sections, omega = -n q(s), n across the wall
 *    and q = (P - S) . t_wall the distance along the wall from the shear centre's foot, adds
 *    Cw_t = sum over the walls of t^3/12 int q^2 ds to Cw (Vlasov; for legs meeting at the
 *    shear centre, a V, an angle or a T, whose sectorial warping is zero, b^3 t^3 / 36 each).
 *    It is added only to sections without sectorial warping (every wall through the shear
 *    centre): for a wall far from the shear centre (a channel's flange) q^2 is mostly the
 *    wall's out-of-plane bending as the rigid section turns about a distant point, which a real
 *    section relieves by distorting; measured on the reference beam (tests/test_torsion_beam.c),
 *    its centre profile's 1.29e7 mm^6 (35 % of its Cw) would stiffen the beam's torsion by
 *    3.0 %, away from the CalculiX shells, which it already is stiffer than by 3.8 %.
 *  - J with the free-edge correction (J_edge, used by a torsion beam with free_edge_correction:
 *    true): each free edge of an open wall takes 0.105 t^4 off L t^3 / 3, half of the
 *    0.21 t^4 = 0.63 t/b x b t^3/3 of a thin rectangle's two ends (Roark, Table 10.7 case 4).
 *  - Shear factors by the energy method: kappa = A_s / A with A_s = V^2 / int q^2/t ds
 *    (Timoshenko & Gere / Cowper's thin-walled limit: rectangle 5/6, thin tube 1/2).
 * A straight (all segments collinear) section has a singular midline inertia: the shear flow
 * then uses its pseudo-inverse (only the force component along the strip makes a flow) and
 * the component across the strip is counted as through-thickness shear of a solid rectangle,
 * 6/5 V^2 / A; the shear centre is the centroid.
 */
#include "model/profile.h"

#include <lapacke.h>
#undef I /* complex.h's, which lapacke.h brings; I is a second moment here */
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

/* One straight segment, from point a to point b. */
typedef struct {
  double y0, z0, y1, z1; /* end points */
  double L;              /* length */
  double cy, cz;         /* unit direction a -> b */
  double t;              /* thickness */
} Seg;

/* Midline (thin-walled) centroidal inertias and the pseudo-inverse used by the shear flow. */
typedef struct {
  double yc, zc, A;
  double Iyy, Izz, Iyz; /* midline only, about the centroid */
  int straight;         /* all segments collinear: Izz Iyy - Iyz^2 vanishes */
  double uy, uz;        /* straight: unit direction of the strip */
} Mid;

static int seg_count(const Profile *p) { return p->closed ? p->n : p->n - 1; }

static Seg seg_at(const Profile *p, int k) {
  const int a = k, b = (k + 1) % p->n;
  Seg s;
  s.y0 = p->y[a];
  s.z0 = p->z[a];
  s.y1 = p->y[b];
  s.z1 = p->z[b];
  s.L = hypot(s.y1 - s.y0, s.z1 - s.z0);
  s.cy = s.L > 0.0 ? (s.y1 - s.y0) / s.L : 0.0;
  s.cz = s.L > 0.0 ? (s.z1 - s.z0) / s.L : 0.0;
  s.t = p->t[k];
  return s;
}

/* int_0^L f g ds for f, g linear with end values (f0, f1), (g0, g1). */
static double lin_lin(double L, double f0, double f1, double g0, double g1) {
  return L / 6.0 * (2.0 * f0 * g0 + f0 * g1 + f1 * g0 + 2.0 * f1 * g1);
}

/* Writes the message, sets *bad, returns -1. */
static int fail(int *bad, int index, char *msg, size_t len, const char *fmt, ...) {
  if (bad) *bad = index;
  if (msg && len) {
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, len, fmt, ap);
    va_end(ap);
  }
  return -1;
}

/* ---- validation ---------------------------------------------------------------------- */

/* Twice the signed area of triangle (a, b, c). */
static double orient(double ay, double az, double by, double bz, double cy, double cz) {
  return (by - ay) * (cz - az) - (bz - az) * (cy - ay);
}

/* Point c, known collinear with segment ab (within tol), lies within its bounding box. */
static int within(const Seg *s, double cy, double cz, double tol) {
  return cy >= fmin(s->y0, s->y1) - tol && cy <= fmax(s->y0, s->y1) + tol &&
         cz >= fmin(s->z0, s->z1) - tol && cz <= fmax(s->z0, s->z1) + tol;
}

/* Segments cross or touch (tol: length scale of the profile). */
static int segs_meet(const Seg *a, const Seg *b, double tol) {
  const double e1 = tol * a->L, e2 = tol * b->L; /* orient() scales with a length squared */
  const double d1 = orient(b->y0, b->z0, b->y1, b->z1, a->y0, a->z0);
  const double d2 = orient(b->y0, b->z0, b->y1, b->z1, a->y1, a->z1);
  const double d3 = orient(a->y0, a->z0, a->y1, a->z1, b->y0, b->z0);
  const double d4 = orient(a->y0, a->z0, a->y1, a->z1, b->y1, b->z1);
  if (((d1 > e2 && d2 < -e2) || (d1 < -e2 && d2 > e2)) &&
      ((d3 > e1 && d4 < -e1) || (d3 < -e1 && d4 > e1)))
    return 1;
  if (fabs(d1) <= e2 && within(b, a->y0, a->z0, tol)) return 1;
  if (fabs(d2) <= e2 && within(b, a->y1, a->z1, tol)) return 1;
  if (fabs(d3) <= e1 && within(a, b->y0, b->z0, tol)) return 1;
  if (fabs(d4) <= e1 && within(a, b->y1, b->z1, tol)) return 1;
  return 0;
}

static int segs_adjacent(const Profile *p, int i, int j) {
  return j == i + 1 || (p->closed && i == 0 && j == p->n - 1);
}

/* Segment b starts where a ends; b runs back along a. */
static int folds_back(const Seg *a, const Seg *b) {
  return fabs(a->cy * b->cz - a->cz * b->cy) <= 1e-12 && a->cy * b->cy + a->cz * b->cz < 0.0;
}

int profile_check(const Profile *p, int *bad, char *msg, size_t len) {
  const int nmin = p->closed ? 3 : 2;
  if (p->n < nmin || p->n > PROFILE_MAX_POINTS)
    return fail(bad, -1, msg, len, "%s profile needs %d to %d points, has %d", p->closed ? "closed" : "open",
                nmin, PROFILE_MAX_POINTS, p->n);
  double ext = 0.0;
  for (int i = 0; i < p->n; i++) {
    if (!isfinite(p->y[i]) || !isfinite(p->z[i]))
      return fail(bad, i, msg, len, "point %d: coordinate is not finite", i);
    ext = fmax(ext, fmax(fabs(p->y[i] - p->y[0]), fabs(p->z[i] - p->z[0])));
  }
  const int ns = seg_count(p);
  const double tol = 1e-12 * ext;
  for (int k = 0; k < ns; k++) {
    const Seg s = seg_at(p, k);
    if (!isfinite(s.t) || s.t <= 0.0)
      return fail(bad, k, msg, len, "segment %d: thickness %g m must be > 0", k, s.t);
    if (s.L <= tol)
      return fail(bad, k, msg, len, "segment %d: zero length (points %d and %d coincide)", k, k, (k + 1) % p->n);
    if (s.t > s.L)
      return fail(bad, k, msg, len, "segment %d: thickness %g m exceeds its length %g m", k, s.t, s.L);
  }
  for (int k = 1; k < ns + (p->closed ? 1 : 0); k++) {
    const int a = k - 1, b = k % ns;
    const Seg sa = seg_at(p, a), sb = seg_at(p, b);
    if (folds_back(&sa, &sb))
      return fail(bad, b == 0 ? a : b, msg, len, "segment %d folds back onto segment %d", b == 0 ? a : b,
                  b == 0 ? b : a);
  }
  for (int j = 2; j < ns; j++) {
    const Seg sj = seg_at(p, j);
    for (int i = 0; i < j - 1; i++) {
      if (segs_adjacent(p, i, j)) continue;
      const Seg si = seg_at(p, i);
      if (segs_meet(&si, &sj, tol)) return fail(bad, j, msg, len, "segment %d intersects segment %d", j, i);
    }
  }
  return 0;
}

/* ---- area properties ----------------------------------------------------------------- */

/* A, centroid, full second moments (with through-thickness terms) into out; midline
 * centroidal inertias into mid. */
static void area_props(const Profile *p, ProfileProps *out, Mid *mid) {
  const int ns = seg_count(p);
  double A = 0.0, Sy = 0.0, Sz = 0.0, len = 0.0;
  for (int k = 0; k < ns; k++) {
    const Seg s = seg_at(p, k);
    len += s.L;
    A += s.L * s.t;
    Sy += s.L * s.t * 0.5 * (s.y0 + s.y1);
    Sz += s.L * s.t * 0.5 * (s.z0 + s.z1);
  }
  const double yc = Sy / A, zc = Sz / A;
  double myy = 0.0, mzz = 0.0, myz = 0.0, own_yy = 0.0, own_zz = 0.0, own_yz = 0.0;
  for (int k = 0; k < ns; k++) {
    const Seg s = seg_at(p, k);
    const double y0 = s.y0 - yc, y1 = s.y1 - yc, z0 = s.z0 - zc, z1 = s.z1 - zc;
    const double own = s.t * s.t * s.t * s.L / 12.0; /* about the segment's midline, normal (-cz, cy) */
    myy += s.t * lin_lin(s.L, z0, z1, z0, z1);
    mzz += s.t * lin_lin(s.L, y0, y1, y0, y1);
    myz += s.t * lin_lin(s.L, y0, y1, z0, z1);
    own_yy += own * s.cy * s.cy;
    own_zz += own * s.cz * s.cz;
    own_yz -= own * s.cy * s.cz;
  }
  out->length = len;
  out->A = A;
  out->yc = yc;
  out->zc = zc;
  out->Iyy = myy + own_yy;
  out->Izz = mzz + own_zz;
  out->Iyz = myz + own_yz;
  mid->A = A;
  mid->yc = yc;
  mid->zc = zc;
  mid->Iyy = myy;
  mid->Izz = mzz;
  mid->Iyz = myz;
  mid->straight = myy * mzz - myz * myz <= 1e-12 * (myy + mzz) * (myy + mzz);
  const Seg s0 = seg_at(p, 0);
  mid->uy = s0.cy;
  mid->uz = s0.cz;
}

static void principal(ProfileProps *out) {
  const double m = 0.5 * (out->Iyy + out->Izz), d = 0.5 * (out->Iyy - out->Izz);
  const double R = hypot(d, out->Iyz);
  out->I1 = m + R;
  out->I2 = m - R;
  if (2.0 * R <= 1e-9 * (out->I1 + out->I2)) {
    out->alpha = 0.0;
    return;
  }
  double a = 0.5 * atan2(-out->Iyz, d);
  if (a <= -0.5 * M_PI) a += M_PI;
  out->alpha = a;
}

/* Signed area enclosed by a closed midline (> 0 counter-clockwise). */
static double signed_area(const Profile *p) {
  double s = 0.0;
  for (int i = 0; i < p->n; i++) {
    const int j = (i + 1) % p->n;
    s += p->y[i] * p->z[j] - p->y[j] * p->z[i];
  }
  return 0.5 * s;
}

static double oint_ds_over_t(const Profile *p) {
  double s = 0.0;
  for (int k = 0; k < seg_count(p); k++) {
    const Seg g = seg_at(p, k);
    s += g.L / g.t;
  }
  return s;
}

static double torsion_constant(const Profile *p, double Am) {
  if (p->closed) return 4.0 * Am * Am / oint_ds_over_t(p);
  double J = 0.0;
  for (int k = 0; k < seg_count(p); k++) {
    const Seg g = seg_at(p, k);
    J += g.L * g.t * g.t * g.t / 3.0;
  }
  return J;
}

/* ---- shear flow ---------------------------------------------------------------------- */

/* Result of a shear flow for the force (Vy, Vz). */
typedef struct {
  double energy; /* int q^2 / t ds (+ through-thickness part of a straight section) */
  double moment; /* int q h ds about the centroid, counter-clockwise positive */
} Flow;

/* Shear flow q(s) for a force (Vy, Vz): q' = -t (gy y + gz z) (centroidal y, z), g = K^+ V with
 * K = [[Izz, Iyz], [Iyz, Iyy]] the midline tensor int r r^T dA; q = 0 at point 0 (the free end,
 * or the cut of a closed cell), closed: plus the constant q0 making oint q/t ds = 0. */
static Flow shear_flow(const Profile *p, const Mid *mid, double Vy, double Vz) {
  static const double gx[3] = {-0.7745966692414834, 0.0, 0.7745966692414834};
  static const double gw[3] = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
  double gy, gz, extra = 0.0;
  if (mid->straight) {
    const double Iuu = mid->Iyy + mid->Izz, Vu = Vy * mid->uy + Vz * mid->uz;
    const double py = Vy - Vu * mid->uy, pz = Vz - Vu * mid->uz; /* across the strip */
    gy = Vu * mid->uy / Iuu;
    gz = Vu * mid->uz / Iuu;
    extra = 1.2 * (py * py + pz * pz) / mid->A;
  } else {
    const double D = mid->Iyy * mid->Izz - mid->Iyz * mid->Iyz;
    gy = (Vy * mid->Iyy - Vz * mid->Iyz) / D;
    gz = (Vz * mid->Izz - Vy * mid->Iyz) / D;
  }
  double q_start = 0.0, e_qq = 0.0, e_q = 0.0, e_1 = 0.0, m_q = 0.0, m_1 = 0.0;
  for (int k = 0; k < seg_count(p); k++) {
    const Seg s = seg_at(p, k);
    const double y0 = s.y0 - mid->yc, z0 = s.z0 - mid->zc;
    const double c0 = gy * y0 + gz * z0, c1 = gy * s.cy + gz * s.cz;
    const double h = y0 * s.cz - z0 * s.cy;
    for (int g = 0; g < 3; g++) {
      const double u = 0.5 * s.L * (1.0 + gx[g]), w = 0.5 * s.L * gw[g];
      const double q = q_start - s.t * (c0 * u + 0.5 * c1 * u * u);
      e_qq += w * q * q / s.t;
      e_q += w * q / s.t;
      m_q += w * q * h;
    }
    e_1 += s.L / s.t;
    m_1 += s.L * h;
    q_start -= s.t * (c0 * s.L + 0.5 * c1 * s.L * s.L);
  }
  Flow f;
  if (p->closed) {
    const double q0 = -e_q / e_1;
    f.energy = e_qq + 2.0 * q0 * e_q + q0 * q0 * e_1;
    f.moment = m_q + q0 * m_1;
  } else {
    f.energy = e_qq;
    f.moment = m_q;
  }
  f.energy += extra;
  return f;
}

/* ---- shear centre and warping -------------------------------------------------------- */

/* Open section: principal pole of the sectorial coordinate (pole B = centroid, start point 0):
 * ys = yc + (Izz I_wz - Iyz I_wy) / D,  zs = zc - (Iyy I_wy - Iyz I_wz) / D,
 * I_wy = int omega_B y dA, I_wz = int omega_B z dA. */
static void shear_centre_open(const Profile *p, const Mid *mid, double *ys, double *zs) {
  if (mid->straight) {
    *ys = mid->yc;
    *zs = mid->zc;
    return;
  }
  double w0 = 0.0, Iwy = 0.0, Iwz = 0.0;
  for (int k = 0; k < seg_count(p); k++) {
    const Seg s = seg_at(p, k);
    const double y0 = s.y0 - mid->yc, y1 = s.y1 - mid->yc, z0 = s.z0 - mid->zc, z1 = s.z1 - mid->zc;
    const double w1 = w0 + (y0 * s.cz - z0 * s.cy) * s.L;
    Iwy += s.t * lin_lin(s.L, w0, w1, y0, y1);
    Iwz += s.t * lin_lin(s.L, w0, w1, z0, z1);
    w0 = w1;
  }
  const double D = mid->Iyy * mid->Izz - mid->Iyz * mid->Iyz;
  *ys = mid->yc + (mid->Izz * Iwz - mid->Iyz * Iwy) / D;
  *zs = mid->zc - (mid->Iyy * Iwy - mid->Iyz * Iwz) / D;
}

/* Closed cell: moment equilibrium of the zero-twist shear flow for unit forces along z and y
 * (a force (Vy, Vz) at the shear centre has the moment (ys - yc) Vz - (zs - zc) Vy). */
static void shear_centre_closed(const Profile *p, const Mid *mid, double *ys, double *zs) {
  const Flow fz = shear_flow(p, mid, 0.0, 1.0), fy = shear_flow(p, mid, 1.0, 0.0);
  *ys = mid->yc + fz.moment;
  *zs = mid->zc - fy.moment;
}

/* The warping function at the vertices (omega[k] at the start of segment k, omega[ns] at the
 * end of the last), d omega = (h - psi/t) ds about the pole (ys, zs), normalised to
 * int omega t ds = 0. psi: 2 Am / oint ds/t for a closed cell (signed Am), 0 when open. */
static void warping_function(const Profile *p, double ys, double zs, double psi, double *omega) {
  const int ns = seg_count(p);
  double A = 0.0, Sw = 0.0;
  omega[0] = 0.0;
  for (int k = 0; k < ns; k++) {
    const Seg s = seg_at(p, k);
    omega[k + 1] = omega[k] + ((s.y0 - ys) * s.cz - (s.z0 - zs) * s.cy - psi / s.t) * s.L;
    A += s.L * s.t;
    Sw += s.L * s.t * 0.5 * (omega[k] + omega[k + 1]);
  }
  for (int k = 0; k <= ns; k++) omega[k] -= Sw / A;
}

/* int omega_n^2 t ds about the pole (ys, zs) (see warping_function). */
static double warping_constant(const Profile *p, double ys, double zs, double psi) {
  double w[PROFILE_MAX_POINTS + 1], Cw = 0.0;
  warping_function(p, ys, zs, psi, w);
  for (int k = 0; k < seg_count(p); k++) {
    const Seg s = seg_at(p, k);
    Cw += s.t * lin_lin(s.L, w[k], w[k + 1], w[k], w[k + 1]);
  }
  return Cw;
}

/* Open sections: the thickness warping about the pole (ys, zs), sum t^3/12 int q^2 ds with q
 * the wall-tangent coordinate from the pole's foot (linear along the wall: exact). */
static double thickness_warping(const Profile *p, double ys, double zs) {
  double Cw = 0.0;
  for (int k = 0; k < seg_count(p); k++) {
    const Seg s = seg_at(p, k);
    const double q0 = (s.y0 - ys) * s.cy + (s.z0 - zs) * s.cz, q1 = q0 + s.L;
    Cw += s.t * s.t * s.t / 12.0 * lin_lin(s.L, q0, q1, q0, q1);
  }
  return Cw;
}

/* Open sections: J less 0.105 t^4 at each of the two free edges (see the top). */
static double free_edge_J(const Profile *p, double J) {
  const double t0 = p->t[0], t1 = p->t[p->n - 2];
  return J - 0.105 * (t0 * t0 * t0 * t0 + t1 * t1 * t1 * t1);
}

/* Open sections: Cw^2 / int S_w^2 / t ds, with S_w the running integral of omega_n t from the
 * first free edge (it returns to zero at the other). On a segment S_w is quadratic in the
 * local coordinate, so 3-point Gauss integrates S_w^2 exactly. */
static double warping_shear_constant(const Profile *p, double ys, double zs, double Cw) {
  static const double gx[3] = {-0.7745966692414834, 0.0, 0.7745966692414834};
  static const double gw[3] = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
  double w[PROFILE_MAX_POINTS + 1], S0 = 0.0, energy = 0.0;
  warping_function(p, ys, zs, 0.0, w);
  for (int k = 0; k < seg_count(p); k++) {
    const Seg s = seg_at(p, k);
    for (int g = 0; g < 3; g++) {
      const double x = 0.5 * s.L * (1.0 + gx[g]);
      const double S = S0 + s.t * (w[k] * x + (w[k + 1] - w[k]) * x * x / (2.0 * s.L));
      energy += 0.5 * s.L * gw[g] * S * S / s.t;
    }
    S0 += s.t * 0.5 * (w[k] + w[k + 1]) * s.L;
  }
  return energy > 0.0 ? Cw * Cw / energy : 0.0;
}

/* ---- public -------------------------------------------------------------------------- */

int profile_props(const Profile *p, ProfileProps *out, char *msg, size_t len) {
  memset(out, 0, sizeof *out);
  int bad;
  if (profile_check(p, &bad, msg, len)) return -1;
  Mid mid;
  area_props(p, out, &mid);
  principal(out);
  const double Am_signed = p->closed ? signed_area(p) : 0.0;
  out->Am = fabs(Am_signed);
  out->J = torsion_constant(p, out->Am);
  if (p->closed) {
    shear_centre_closed(p, &mid, &out->ys, &out->zs);
    out->Cw = warping_constant(p, out->ys, out->zs, 2.0 * Am_signed / oint_ds_over_t(p));
    out->J_edge = out->J;
  } else {
    shear_centre_open(p, &mid, &out->ys, &out->zs);
    out->Cw = warping_constant(p, out->ys, out->zs, 0.0);
    /* the shear of the sectorial warping only: the thickness warping's is across the wall */
    out->Kw = warping_shear_constant(p, out->ys, out->zs, out->Cw);
    out->Cw_t = thickness_warping(p, out->ys, out->zs);
    out->Cw_t_in = out->Cw <= 1e-9 * out->Cw_t;
    if (out->Cw_t_in) { /* no sectorial warping (see the top); the thickness warping's shear is
                         * across the wall, not modelled: Kw 0 (rigid, Vlasov) */
      out->Cw += out->Cw_t;
      out->Kw = 0.0;
    }
    out->J_edge = free_edge_J(p, out->J);
  }
  out->kappa_y = 1.0 / (out->A * shear_flow(p, &mid, 1.0, 0.0).energy);
  out->kappa_z = 1.0 / (out->A * shear_flow(p, &mid, 0.0, 1.0).energy);
  return 0;
}

void profile_warping_function(const Profile *p, const ProfileProps *pp, double *omega) {
  const double psi = p->closed ? 2.0 * signed_area(p) / oint_ds_over_t(p) : 0.0;
  warping_function(p, pp->ys, pp->zs, psi, omega);
}

void profile_polyline(Profile *p, int n, const double *yz, double t, int closed) {
  memset(p, 0, sizeof *p);
  p->n = n;
  p->closed = closed;
  for (int i = 0; i < n; i++) {
    p->y[i] = yz[2 * i];
    p->z[i] = yz[2 * i + 1];
    p->t[i] = t;
  }
}

void profile_channel(Profile *p, double web, double flange, double t) {
  const double h = 0.5 * web;
  const double yz[] = {-h, flange, -h, 0.0, h, 0.0, h, flange};
  profile_polyline(p, 4, yz, t, 0);
}

void profile_v(Profile *p, double leg, double included_angle, double t) {
  const double sy = leg * sin(0.5 * included_angle), sz = leg * cos(0.5 * included_angle);
  const double yz[] = {-sy, sz, 0.0, 0.0, sy, sz};
  profile_polyline(p, 3, yz, t, 0);
}

void profile_hat(Profile *p, double width, double depth, double flange, double t) {
  const double h = 0.5 * width;
  const double yz[] = {-h - flange, depth, -h, depth, -h, 0.0, h, 0.0, h, depth, h + flange, depth};
  profile_polyline(p, 6, yz, t, 0);
}

void profile_angle(Profile *p, double leg_y, double leg_z, double t) {
  const double yz[] = {leg_y, 0.0, 0.0, 0.0, 0.0, leg_z};
  profile_polyline(p, 3, yz, t, 0);
}

void profile_rect_tube(Profile *p, double width, double height, double t) {
  const double w = 0.5 * width, h = 0.5 * height;
  const double yz[] = {w, -h, w, h, -w, h, -w, -h};
  profile_polyline(p, 4, yz, t, 1);
}

void profile_circle_tube(Profile *p, double diameter, double t, int segments) {
  const int n = segments < 3 ? 3 : segments > PROFILE_MAX_POINTS ? PROFILE_MAX_POINTS : segments;
  memset(p, 0, sizeof *p);
  p->n = n;
  p->closed = 1;
  for (int i = 0; i < n; i++) {
    const double a = 2.0 * M_PI * i / n;
    p->y[i] = 0.5 * diameter * cos(a);
    p->z[i] = 0.5 * diameter * sin(a);
    p->t[i] = t;
  }
}

void profile_rectangle(Profile *p, double width, double height) {
  if (width >= height) {
    const double yz[] = {-0.5 * width, 0.0, 0.5 * width, 0.0};
    profile_polyline(p, 2, yz, height, 0);
  } else {
    const double yz[] = {0.0, -0.5 * height, 0.0, 0.5 * height};
    profile_polyline(p, 2, yz, width, 0);
  }
}

int profile_interpolate(const Profile *a, const Profile *b, double s, Profile *out) {
  if (a->n != b->n || a->closed != b->closed || a->n < 0 || a->n > PROFILE_MAX_POINTS) return -1;
  const int n = a->n, closed = a->closed;
  for (int i = 0; i < n; i++) {
    const double y = a->y[i] + s * (b->y[i] - a->y[i]);
    const double z = a->z[i] + s * (b->z[i] - a->z[i]);
    const double t = a->t[i] + s * (b->t[i] - a->t[i]);
    out->y[i] = y;
    out->z[i] = z;
    out->t[i] = t;
  }
  for (int i = n; i < PROFILE_MAX_POINTS; i++) out->y[i] = out->z[i] = out->t[i] = 0.0;
  out->n = n;
  out->closed = closed;
  return 0;
}

/* Round-off (below 1e-9 of the section's size) printed as 0. */
static double clean(double v, double scale) { return fabs(v) < 1e-9 * scale ? 0.0 : v; }

void profile_print(FILE *f, const char *name, const Profile *p, const ProfileProps *pp) {
  const double mm = 1e3, mm2 = 1e6, mm4 = 1e12, mm6 = 1e18;
  const double L = pp->length, I = pp->I1;
  fprintf(f, "section %s: %s, %d points\n", name ? name : "profile", p->closed ? "closed" : "open", p->n);
  fprintf(f, "  length  = %.6g mm\n", pp->length * mm);
  fprintf(f, "  A       = %.6g mm^2\n", pp->A * mm2);
  fprintf(f, "  yc, zc  = %.6g, %.6g mm (centroid)\n", clean(pp->yc, L) * mm, clean(pp->zc, L) * mm);
  fprintf(f, "  Iyy     = %.6g mm^4\n", pp->Iyy * mm4);
  fprintf(f, "  Izz     = %.6g mm^4\n", pp->Izz * mm4);
  fprintf(f, "  Iyz     = %.6g mm^4\n", clean(pp->Iyz, I) * mm4);
  fprintf(f, "  I1, I2  = %.6g, %.6g mm^4 (principal; I1 about the axis at alpha = %.6g deg from y)\n",
          pp->I1 * mm4, pp->I2 * mm4, pp->alpha * 180.0 / M_PI);
  fprintf(f, "  J       = %.6g mm^4 (St-Venant)\n", pp->J * mm4);
  if (!p->closed) fprintf(f, "  J_edge  = %.6g mm^4 (St-Venant with the free-edge correction, 0.105 t^4 per free edge)\n", pp->J_edge * mm4);
  fprintf(f, "  ys, zs  = %.6g, %.6g mm (shear centre)\n", clean(pp->ys, L) * mm, clean(pp->zs, L) * mm);
  fprintf(f, "  Cw      = %.6g mm^6 (warping, about the shear centre)\n", clean(pp->Cw, I * L * L) * mm6);
  if (!p->closed)
    fprintf(f, "  Cw_t    = %.6g mm^6 (the thickness warping, sum t^3/12 int q^2 ds; %s)\n", pp->Cw_t * mm6,
            pp->Cw_t_in ? "in Cw: no sectorial warping" : "not in Cw: the section has sectorial warping");
  if (!p->closed) fprintf(f, "  Kw      = %.6g mm^4 (warping shear)\n", pp->Kw * mm4);
  fprintf(f, "  kappa_y = %.6g (shear factor, shear along y)\n", pp->kappa_y);
  fprintf(f, "  kappa_z = %.6g (shear factor, shear along z)\n", pp->kappa_z);
  if (p->closed) fprintf(f, "  Am      = %.6g mm^2 (enclosed by the midline)\n", pp->Am * mm2);
}

/* --- the in-plane frame (profile_frame_response) --------------------------------------------- */

#define FRAME_MAXN (PROFILE_FRAME_SUB * (PROFILE_MAX_POINTS - 1) + 1) /* frame nodes */
typedef double FrameRigid[3 * FRAME_MAXN]; /* one rigid motion over the frame's dofs */

const double profile_frame_gx[PROFILE_FRAME_GAUSS] = {0.1127016653792583, 0.5, 0.8872983346207417};
const double profile_frame_gw[PROFILE_FRAME_GAUSS] = {5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0};

/* The quadratic through the samples q[0..2] at profile_frame_gx, at u (Lagrange). */
static double frame_quadratic(const double *q, double u) {
  double v = 0.0;
  for (int i = 0; i < 3; i++) {
    double l = 1.0;
    for (int j = 0; j < 3; j++)
      if (j != i) l *= (u - profile_frame_gx[j]) / (profile_frame_gx[i] - profile_frame_gx[j]);
    v += l * q[i];
  }
  return v;
}

/* Hermite shape functions across the wall at xi of an element of length l (values, and d/ds). */
static void frame_hermite(double xi, double l, double N[4], double dN[4]) {
  N[0] = 1 - 3 * xi * xi + 2 * xi * xi * xi;
  N[1] = l * (xi - 2 * xi * xi + xi * xi * xi);
  N[2] = 3 * xi * xi - 2 * xi * xi * xi;
  N[3] = l * (-xi * xi + xi * xi * xi);
  dN[0] = (-6 * xi + 6 * xi * xi) / l;
  dN[1] = 1 - 4 * xi + 3 * xi * xi;
  dN[2] = (6 * xi - 6 * xi * xi) / l;
  dN[3] = -2 * xi + 3 * xi * xi;
}

/* The element's stiffness in the section's axes (dofs Uy, Uz, R at each end) into the band
 * matrix ab (column-major upper, kd 5), and its consistent load (qs: the segment's samples,
 * the element from u0 to u1 of the segment) into f. */
static void frame_element(const Seg *s, double E, double nu, int a, double u0, double u1, const double *qs,
                          double *ab, double *f) {
  enum { KD = 5 };
  const double l = (u1 - u0) * s->L, EA = E * s->t / (1 - nu * nu), EI = E * s->t * s->t * s->t / (12 * (1 - nu * nu));
  double k[6][6] = {{0}}, T[6][6] = {{0}}, fl[6] = {0};
  k[0][0] = k[3][3] = EA / l, k[0][3] = k[3][0] = -EA / l;
  static const int wr[4] = {1, 2, 4, 5};
  const double kb[4][4] = {{12, 6 * l, -12, 6 * l},
                           {6 * l, 4 * l * l, -6 * l, 2 * l * l},
                           {-12, -6 * l, 12, -6 * l},
                           {6 * l, 2 * l * l, -6 * l, 4 * l * l}};
  for (int i = 0; i < 4; i++)
    for (int j = 0; j < 4; j++) k[wr[i]][wr[j]] = EI / (l * l * l) * kb[i][j];
  for (int g = 0; g < 3; g++) { /* the load across the wall, Gauss on the element */
    double N[4], dN[4];
    frame_hermite(profile_frame_gx[g], l, N, dN);
    const double q = frame_quadratic(qs, u0 + profile_frame_gx[g] * (u1 - u0));
    for (int i = 0; i < 4; i++) fl[wr[i]] += profile_frame_gw[g] * l * N[i] * q;
  }
  for (int e = 0; e < 2; e++) { /* local (u, w, r) = T (Uy, Uz, R) */
    T[3 * e][3 * e] = s->cy, T[3 * e][3 * e + 1] = s->cz;
    T[3 * e + 1][3 * e] = -s->cz, T[3 * e + 1][3 * e + 1] = s->cy;
    T[3 * e + 2][3 * e + 2] = 1.0;
  }
  for (int i = 0; i < 6; i++) {
    for (int m = 0; m < 6; m++) f[3 * a + i] += T[m][i] * fl[m];
    for (int j = i; j < 6; j++) {
      double v = 0.0;
      for (int m = 0; m < 6; m++)
        for (int n = 0; n < 6; n++) v += T[m][i] * k[m][n] * T[n][j];
      ab[(KD + (3 * a + i) - (3 * a + j)) + (size_t)(3 * a + j) * (KD + 1)] += v;
    }
  }
}

/* The rigid motions over the frame's dofs: rigid[r][dof] for translation along y, along z and
 * rotation about the origin (with the translations, every rigid motion of the section). */
static void frame_rigid(const Profile *p, FrameRigid *rigid) {
  for (int k = 0; k < seg_count(p); k++) {
    const Seg s = seg_at(p, k);
    for (int j = 0; j <= PROFILE_FRAME_SUB; j++) {
      const int i = k * PROFILE_FRAME_SUB + j;
      const double u = (double)j / PROFILE_FRAME_SUB, y = s.y0 + u * (s.y1 - s.y0), z = s.z0 + u * (s.z1 - s.z0);
      for (int r = 0; r < 3; r++) rigid[r][3 * i] = rigid[r][3 * i + 1] = rigid[r][3 * i + 2] = 0.0;
      rigid[0][3 * i] = 1.0;
      rigid[1][3 * i + 1] = 1.0;
      rigid[2][3 * i] = -z, rigid[2][3 * i + 1] = y, rigid[2][3 * i + 2] = 1.0;
    }
  }
}

/* out = M v, M the frame's consistent mass of the wall t ds (linear along each element's wall,
 * Hermite across it: the fields whose integrals the shape functions give). */
static void frame_mass_times(const Profile *p, const double *v, double *out, int ndof) {
  memset(out, 0, (size_t)ndof * sizeof *out);
  for (int k = 0; k < seg_count(p); k++) {
    const Seg s = seg_at(p, k);
    const double l = s.L / PROFILE_FRAME_SUB, m = s.t * l;
    const double mw[4][4] = {{156, 22 * l, 54, -13 * l},
                             {22 * l, 4 * l * l, 13 * l, -3 * l * l},
                             {54, 13 * l, 156, -22 * l},
                             {-13 * l, -3 * l * l, -22 * l, 4 * l * l}};
    for (int j = 0; j < PROFILE_FRAME_SUB; j++) {
      const double *va = v + 3 * (k * PROFILE_FRAME_SUB + j), *vb = va + 3;
      double *oa = out + 3 * (k * PROFILE_FRAME_SUB + j), *ob = oa + 3;
      const double u[2] = {s.cy * va[0] + s.cz * va[1], s.cy * vb[0] + s.cz * vb[1]};
      const double w[4] = {-s.cz * va[0] + s.cy * va[1], va[2], -s.cz * vb[0] + s.cy * vb[1], vb[2]};
      const double fu[2] = {m * (u[0] / 3 + u[1] / 6), m * (u[0] / 6 + u[1] / 3)};
      double fw[4] = {0};
      for (int a = 0; a < 4; a++)
        for (int b = 0; b < 4; b++) fw[a] += m / 420 * mw[a][b] * w[b];
      oa[0] += s.cy * fu[0] - s.cz * fw[0], oa[1] += s.cz * fu[0] + s.cy * fw[0], oa[2] += fw[1];
      ob[0] += s.cy * fu[1] - s.cz * fw[2], ob[1] += s.cz * fu[1] + s.cy * fw[2], ob[2] += fw[3];
    }
  }
}

/* With MR[r] = M rigid[r] and G = rigid M rigid^T: a load's resultants relieved by the section's
 * inertia (load 1: v -= MR^T G^-1 rigid v) or a displacement's rigid part taken off (load 0:
 * v -= rigid^T G^-1 MR v). */
static int frame_unrigid(int ndof, const FrameRigid *rigid, const FrameRigid *MR, double *v, int load) {
  double G[9] = {0}, c[3] = {0};
  for (int a = 0; a < 3; a++) {
    for (int i = 0; i < ndof; i++) c[a] += (load ? rigid : MR)[a][i] * v[i];
    for (int b = 0; b < 3; b++)
      for (int i = 0; i < ndof; i++) G[3 * a + b] += rigid[a][i] * MR[b][i];
  }
  if (LAPACKE_dposv(LAPACK_COL_MAJOR, 'U', 3, 1, G, 3, c, 3) != 0) return -1;
  for (int i = 0; i < ndof; i++)
    for (int a = 0; a < 3; a++) v[i] -= (load ? MR : rigid)[a][i] * c[a];
  return 0;
}

int profile_frame_response(const Profile *p, double E, double nu, const double *qn, ProfileFrame *out, char *msg,
                           size_t len) {
  enum { KD = 5, MAXN = FRAME_MAXN };
  memset(out, 0, sizeof *out);
  if (p->closed || p->n < 2) return snprintf(msg, len, "the frame of a closed profile is not modelled"), -1;
  const int nseg = seg_count(p), nodes = nseg * PROFILE_FRAME_SUB + 1, ndof = 3 * nodes;
  FrameRigid rigid[3], MR[3];
  double Md[3 * MAXN];
  double *ab = calloc((size_t)ndof * (KD + 1), sizeof *ab), *f = calloc((size_t)ndof, sizeof *f);
  if (!ab || !f) return free(ab), free(f), snprintf(msg, len, "out of memory"), -1;
  for (int k = 0; k < nseg; k++) {
    const Seg s = seg_at(p, k);
    for (int j = 0; j < PROFILE_FRAME_SUB; j++)
      frame_element(&s, E, nu, k * PROFILE_FRAME_SUB + j, (double)j / PROFILE_FRAME_SUB,
                    (double)(j + 1) / PROFILE_FRAME_SUB, qn + PROFILE_FRAME_GAUSS * k, ab, f);
  }
  frame_rigid(p, rigid);
  for (int r = 0; r < 3; r++) frame_mass_times(p, rigid[r], MR[r], ndof);
  double before = 0.0, after = 0.0;
  for (int i = 0; i < ndof; i++) before += f[i] * f[i];
  int rc = frame_unrigid(ndof, rigid, MR, f, 1);
  for (int i = 0; i < ndof; i++) after += f[i] * f[i];
  if (rc == 0 && !(after > 1e-18 * before && after > 0.0)) rc = -2;
  double *pl = rc == 0 ? malloc((size_t)ndof * sizeof *pl) : NULL; /* the load in equilibrium */
  if (rc == 0 && !pl) rc = -1;
  if (rc == 0) { /* node 0 held (the load is in equilibrium: no reaction), then solved */
    memcpy(pl, f, (size_t)ndof * sizeof *pl);
    for (int i = 0; i < 3; i++) {
      for (int j = i; j < i + KD + 1 && j < ndof; j++) ab[(KD + i - j) + (size_t)j * (KD + 1)] = 0.0;
      ab[KD + (size_t)i * (KD + 1)] = 1.0;
      f[i] = 0.0;
    }
    {
      rc = LAPACKE_dpbsv(LAPACK_COL_MAJOR, 'U', ndof, KD, 1, ab, KD + 1, f, ndof) != 0 ? -1
           : frame_unrigid(ndof, rigid, MR, f, 0);
      double k = 0.0, m2 = 0.0, M = 0.0;
      frame_mass_times(p, f, Md, ndof);
      for (int i = 0; i < ndof; i++) k += f[i] * pl[i], m2 += f[i] * Md[i], M += rigid[0][i] * MR[0][i];
      if (rc == 0 && !(m2 > 0.0)) rc = -2;
      const double scale = rc == 0 ? sqrt(M / m2) : 0.0;
      out->k = k * scale * scale;
      for (int i = 0; i < ndof; i++) f[i] *= scale;
    }
  }
  free(pl);
  if (rc == 0) { /* the samples, and the unsheared warping W along the chain */
    double Wn = 0.0;
    const int nsam = PROFILE_FRAME_GAUSS * PROFILE_FRAME_SUB * nseg;
    double A[3 * PROFILE_FRAME_SAMPLES], sq[PROFILE_FRAME_SAMPLES], bW[PROFILE_FRAME_SAMPLES];
    for (int k = 0; k < nseg; k++) {
      const Seg s = seg_at(p, k);
      const double l = s.L / PROFILE_FRAME_SUB;
      double Wk[PROFILE_FRAME_SUB + 1];
      Wk[0] = Wn;
      for (int j = 0; j < PROFILE_FRAME_SUB; j++) {
        const double *ua = f + 3 * (k * PROFILE_FRAME_SUB + j), *ub = ua + 3;
        Wk[j + 1] = Wk[j] - 0.5 * l * (s.cy * (ua[0] + ub[0]) + s.cz * (ua[1] + ub[1]));
      }
      Wn = Wk[PROFILE_FRAME_SUB];
      for (int j = 0; j < PROFILE_FRAME_SUB; j++)
        for (int q = 0; q < PROFILE_FRAME_GAUSS; q++) { /* Gauss on each element */
          const double xi = profile_frame_gx[q], *ua = f + 3 * (k * PROFILE_FRAME_SUB + j), *ub = ua + 3;
          const double ta = s.cy * ua[0] + s.cz * ua[1], tb = s.cy * ub[0] + s.cz * ub[1];
          const double wa = -s.cz * ua[0] + s.cy * ua[1], wb = -s.cz * ub[0] + s.cy * ub[1];
          double N[4], dN[4];
          frame_hermite(xi, l, N, dN);
          const int i = PROFILE_FRAME_GAUSS * (k * PROFILE_FRAME_SUB + j) + q;
          out->dn[i] = N[0] * wa + N[1] * ua[2] + N[2] * wb + N[3] * ub[2];
          out->rot[i] = dN[0] * wa + dN[1] * ua[2] + dN[2] * wb + dN[3] * ub[2];
          out->dt[i] = (1 - xi) * ta + xi * tb;
          out->W[i] = Wk[j] - l * (xi * ta + 0.5 * xi * xi * (tb - ta));
          const double u = (j + xi) / PROFILE_FRAME_SUB;
          sq[i] = sqrt(profile_frame_gw[q] * s.t * l);
          A[i] = sq[i], A[nsam + i] = sq[i] * (s.y0 + u * (s.y1 - s.y0)), A[2 * nsam + i] = sq[i] * (s.z0 + u * (s.z1 - s.z0));
          bW[i] = sq[i] * out->W[i];
        }
    }
    /* W less its least-squares part in 1, y, z (t ds): that part is an extension and a turn
     * of the section, the beam's own (its rate a shear the beam's rows take) */
    double Ac[3 * PROFILE_FRAME_SAMPLES], sv[3];
    int rank;
    memcpy(Ac, A, sizeof(double) * 3 * (size_t)nsam);
    if (LAPACKE_dgelsd(LAPACK_COL_MAJOR, nsam, 3, 1, Ac, nsam, bW, nsam, sv, 1e-9, &rank) != 0) rc = -1;
    for (int i = 0; rc == 0 && i < nsam; i++) out->W[i] -= (A[i] * bW[0] + A[nsam + i] * bW[1] + A[2 * nsam + i] * bW[2]) / sq[i];
  }
  free(ab);
  free(f);
  if (rc == -2) return memset(out, 0, sizeof *out), 1;
  if (rc) snprintf(msg, len, "the in-plane frame solve failed");
  return rc ? -1 : 0;
}
