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

#include <math.h>
#include <stdarg.h>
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
