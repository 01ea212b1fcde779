/* test_profile.c: the thin-walled section calculator against closed forms written out here.
 *  - solid rectangle as one segment: A, both I, J = b t^3/3, kappa = 5/6;
 *  - channel: centroid, I, shear centre e = 3 b^2/(h + 6 b), Cw (Timoshenko & Gere), J;
 *  - V: I, shear centre at the apex, Cw = 0; L angle: Iyz = -t a^2 b^2 / (4 (a + b)),
 *    principal axes, shear centre at the corner, Cw = 0, rotation moves alpha;
 *  - circular tube: the exact regular-polygon values and the circle within (pi/n)^2;
 *  - rectangular tube: Bredt J, Cw = t b^2 h^2 (b - h)^2 / (24 (b + h)), square kappa = 5/12;
 *    a box with unequal webs: shear centre from the closed-cell shear flow (derived below), and
 *    its limit, the channel, when one web vanishes;
 *  - hat: symmetry; interpolation; every rejection with its message and index;
 *  - every result is independent of the point order, of the start point of a closed cell, and
 *    moves with a translation. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "model/profile.h"

static ProfileProps props(const Profile *p) {
  ProfileProps pp;
  char msg[160] = "";
  const int rc = profile_props(p, &pp, msg, sizeof msg);
  CHECK(rc == 0);
  if (rc) fprintf(stderr, "profile_props: %s\n", msg);
  return pp;
}

/* ---- transformed copies --------------------------------------------------------------- */

static Profile reversed(const Profile *p) {
  Profile r = *p;
  const int n = p->n;
  for (int i = 0; i < n; i++) {
    r.y[i] = p->y[n - 1 - i];
    r.z[i] = p->z[n - 1 - i];
  }
  /* new segment i runs old points n-1-i -> n-2-i: old segment n-2-i; the closing one stays */
  for (int i = 0; i < n - 1; i++) r.t[i] = p->t[n - 2 - i];
  if (p->closed) r.t[n - 1] = p->t[n - 1];
  return r;
}

/* Closed cell started at old point k. */
static Profile cycled(const Profile *p, int k) {
  Profile r = *p;
  for (int i = 0; i < p->n; i++) {
    const int j = (i + k) % p->n;
    r.y[i] = p->y[j];
    r.z[i] = p->z[j];
    r.t[i] = p->t[j];
  }
  return r;
}

static Profile moved(const Profile *p, double dy, double dz) {
  Profile r = *p;
  for (int i = 0; i < p->n; i++) {
    r.y[i] += dy;
    r.z[i] += dz;
  }
  return r;
}

static Profile rotated(const Profile *p, double phi) {
  Profile r = *p;
  const double c = cos(phi), s = sin(phi);
  for (int i = 0; i < p->n; i++) {
    r.y[i] = c * p->y[i] - s * p->z[i];
    r.z[i] = s * p->y[i] + c * p->z[i];
  }
  return r;
}

/* b equals a with the centroid and shear centre moved by (dy, dz). */
static void check_same(const ProfileProps *a, const ProfileProps *b, double dy, double dz) {
  const double L = a->length, I = a->Iyy + a->Izz, rel = 1e-9;
  CHECK_NEAR(b->length, a->length, rel * L);
  CHECK_NEAR(b->A, a->A, rel * a->A);
  CHECK_NEAR(b->yc, a->yc + dy, rel * L);
  CHECK_NEAR(b->zc, a->zc + dz, rel * L);
  CHECK_NEAR(b->Iyy, a->Iyy, rel * I);
  CHECK_NEAR(b->Izz, a->Izz, rel * I);
  CHECK_NEAR(b->Iyz, a->Iyz, rel * I);
  CHECK_NEAR(b->I1, a->I1, rel * I);
  CHECK_NEAR(b->I2, a->I2, rel * I);
  CHECK_NEAR(sin(b->alpha - a->alpha), 0.0, 1e-7);
  CHECK_NEAR(b->J, a->J, rel * a->J);
  CHECK_NEAR(b->ys, a->ys + dy, rel * L);
  CHECK_NEAR(b->zs, a->zs + dz, rel * L);
  CHECK_NEAR(b->Cw, a->Cw, rel * (fabs(a->Cw) + 1e-6 * I * L * L));
  CHECK_NEAR(b->kappa_y, a->kappa_y, rel);
  CHECK_NEAR(b->kappa_z, a->kappa_z, rel);
  CHECK_NEAR(b->Am, a->Am, rel * L * L);
}

/* Every segment split at its midpoint (same thicknesses): the same section, since every
 * integral is exact per segment. */
static Profile subdivided(const Profile *p) {
  Profile r = *p;
  const int ns = p->closed ? p->n : p->n - 1;
  r.n = 0;
  for (int k = 0; k < ns; k++) {
    const int j = (k + 1) % p->n;
    r.y[r.n] = p->y[k];
    r.z[r.n] = p->z[k];
    r.t[r.n++] = p->t[k];
    r.y[r.n] = 0.5 * (p->y[k] + p->y[j]);
    r.z[r.n] = 0.5 * (p->z[k] + p->z[j]);
    r.t[r.n++] = p->t[k];
  }
  if (!p->closed) {
    r.y[r.n] = p->y[p->n - 1];
    r.z[r.n] = p->z[p->n - 1];
    r.t[r.n++] = p->t[p->n - 1];
  }
  return r;
}

/* Reversed, (closed: started elsewhere), translated, subdivided: the same section. */
static void check_invariance(const Profile *p) {
  const ProfileProps a = props(p);
  Profile r = reversed(p);
  ProfileProps b = props(&r);
  check_same(&a, &b, 0.0, 0.0);
  if (p->closed) {
    r = cycled(p, p->n / 2 + 1);
    b = props(&r);
    check_same(&a, &b, 0.0, 0.0);
  }
  r = moved(p, 0.37, -0.21);
  b = props(&r);
  check_same(&a, &b, 0.37, -0.21);
  r = moved(&r, -0.37, 0.21);
  r = reversed(&r);
  b = props(&r);
  check_same(&a, &b, 0.0, 0.0);
  if (2 * p->n <= PROFILE_MAX_POINTS) {
    r = subdivided(p);
    b = props(&r);
    check_same(&a, &b, 0.0, 0.0);
  }
}

/* ---- shapes --------------------------------------------------------------------------- */

/* Table 1's solid 6 x 110 mm rectangle as one segment. */
static void test_rectangle(void) {
  const double b = 0.110, h = 0.006;
  Profile p;
  profile_rectangle(&p, b, h);
  CHECK(p.n == 2 && !p.closed);
  CHECK_NEAR(p.t[0], h, 0.0);
  ProfileProps pp = props(&p);
  CHECK_REL(pp.length, b, 1e-14);
  CHECK_REL(pp.A, b * h, 1e-14);
  CHECK_NEAR(pp.yc, 0.0, 1e-15);
  CHECK_NEAR(pp.zc, 0.0, 1e-15);
  CHECK_REL(pp.Iyy, b * h * h * h / 12.0, 1e-12);
  CHECK_REL(pp.Izz, h * b * b * b / 12.0, 1e-12);
  CHECK_NEAR(pp.Iyz, 0.0, 1e-25);
  CHECK_REL(pp.I1, h * b * b * b / 12.0, 1e-12);
  CHECK_REL(pp.I2, b * h * h * h / 12.0, 1e-12);
  CHECK_NEAR(pp.alpha, M_PI / 2, 1e-12); /* strong axis is z */
  CHECK_REL(pp.J, b * h * h * h / 3.0, 1e-12);
  CHECK_REL(pp.kappa_y, 5.0 / 6.0, 1e-12); /* parabolic flow along the strip */
  CHECK_REL(pp.kappa_z, 5.0 / 6.0, 1e-12); /* across: solid rectangle by definition */
  CHECK_NEAR(pp.ys, 0.0, 1e-15);
  CHECK_NEAR(pp.zs, 0.0, 1e-15);
  /* no sectorial warping: the strip's own thickness warping, b^3 h^3 / 144 (Vlasov; the
   * strip twists about its middle); J less 0.21 h^4 for its two free ends (Roark) */
  CHECK_REL(pp.Cw, b * b * b * h * h * h / 144.0, 1e-12);
  CHECK(pp.Cw_t_in);
  CHECK_REL(pp.J_edge, b * h * h * h / 3.0 - 0.21 * pow(h, 4), 1e-12);
  CHECK_NEAR(pp.Am, 0.0, 0.0);
  check_invariance(&p);

  /* Taller than wide: the segment runs along z. */
  profile_rectangle(&p, h, b);
  CHECK_NEAR(p.t[0], h, 0.0);
  CHECK_NEAR(p.y[1] - p.y[0], 0.0, 0.0);
  pp = props(&p);
  CHECK_REL(pp.Iyy, h * b * b * b / 12.0, 1e-12);
  CHECK_REL(pp.Izz, b * h * h * h / 12.0, 1e-12);
  CHECK_NEAR(pp.alpha, 0.0, 1e-12);
  CHECK_REL(pp.kappa_z, 5.0 / 6.0, 1e-12);
  CHECK_REL(pp.kappa_y, 5.0 / 6.0, 1e-12);

  /* A strip at 30 deg: the energy adds the along and across parts, both 5/6. */
  profile_rectangle(&p, b, h);
  Profile r = rotated(&p, M_PI / 6);
  pp = props(&r);
  CHECK_REL(pp.kappa_y, 5.0 / 6.0, 1e-9);
  CHECK_REL(pp.kappa_z, 5.0 / 6.0, 1e-9);
  CHECK_REL(pp.I1, h * b * b * b / 12.0, 1e-9);
  CHECK_NEAR(pp.alpha, M_PI / 6 + M_PI / 2 - M_PI, 1e-9);
}

/* Channel, web h along y, flanges b towards +z, uniform t (midline dimensions). The sum of three
 * rectangles for A and I; shear centre e = 3 b^2 / (h + 6 b) behind the web and
 * Cw = t b^3 h^2 (3 b + 2 h) / (12 (6 b + h)) (Timoshenko & Gere, "Theory of Elastic Stability",
 * warping constant of a channel); J = (2 b + h) t^3 / 3. */
static void test_channel(void) {
  const double h = 0.120, b = 0.060, t = 0.004;
  Profile p;
  profile_channel(&p, h, b, t);
  const ProfileProps pp = props(&p);
  const double zc = b * b / (h + 2.0 * b);
  const double Iyy = 2.0 * (t * b * b * b / 12.0 + t * b * (0.5 * b - zc) * (0.5 * b - zc)) + t * h * zc * zc +
                     h * t * t * t / 12.0;
  const double Izz = t * h * h * h / 12.0 + 2.0 * t * b * 0.25 * h * h + 2.0 * b * t * t * t / 12.0;
  CHECK_REL(pp.length, h + 2.0 * b, 1e-14);
  CHECK_REL(pp.A, t * (h + 2.0 * b), 1e-14);
  CHECK_NEAR(pp.yc, 0.0, 1e-15);
  CHECK_REL(pp.zc, zc, 1e-13);
  CHECK_REL(pp.Iyy, Iyy, 1e-12);
  CHECK_REL(pp.Izz, Izz, 1e-12);
  CHECK_NEAR(pp.Iyz, 0.0, 1e-12 * Izz);
  CHECK_REL(pp.I1, Izz, 1e-12);
  CHECK_REL(pp.I2, Iyy, 1e-12);
  CHECK_NEAR(pp.alpha, M_PI / 2, 1e-12);
  CHECK_NEAR(pp.ys, 0.0, 1e-15);
  CHECK_REL(pp.zs, -3.0 * b * b / (h + 6.0 * b), 1e-12); /* on the side away from the flanges */
  CHECK_REL(pp.Cw, t * b * b * b * h * h * (3.0 * b + 2.0 * h) / (12.0 * (6.0 * b + h)), 1e-12);
  CHECK_REL(pp.J, (2.0 * b + h) * t * t * t / 3.0, 1e-12);
  /* the thickness warping, t^3/12 int q^2 ds with q along each wall from the shear centre's
   * foot (web: -h/2..h/2; flanges: -zs..b - zs), reported but not in Cw (sectorial warping) */
  const double e = -pp.zs;
  CHECK_REL(pp.Cw_t, t * t * t / 12.0 * (h * h * h / 12.0 + 2.0 * (pow(b + e, 3) - pow(e, 3)) / 3.0), 1e-12);
  CHECK(!pp.Cw_t_in);
  CHECK_REL(pp.J_edge, (2.0 * b + h) * t * t * t / 3.0 - 0.21 * pow(t, 4), 1e-12);
  CHECK_NEAR(pp.Am, 0.0, 0.0);
  CHECK(pp.kappa_y > 0.0 && pp.kappa_y < 1.0);
  CHECK(pp.kappa_z > 0.0 && pp.kappa_z < 1.0);
  check_invariance(&p);

  /* The same channel rotated by 90 deg: Iyy and Izz swap, the shear centre turns with it. */
  Profile r = rotated(&p, M_PI / 2);
  const ProfileProps rr = props(&r);
  CHECK_REL(rr.Iyy, Izz, 1e-12);
  CHECK_REL(rr.Izz, Iyy, 1e-12);
  CHECK_REL(rr.ys, 3.0 * b * b / (h + 6.0 * b), 1e-12);
  CHECK_NEAR(rr.zs, 0.0, 1e-15);
  CHECK_REL(rr.Cw, pp.Cw, 1e-12);
  CHECK_REL(rr.kappa_y, pp.kappa_z, 1e-12);
  CHECK_REL(rr.kappa_z, pp.kappa_y, 1e-12);
}

/* V: legs L from the apex at +-beta = a/2 from +z. Each leg's centroid is at the section's
 * height L cos(beta)/2, so Iyy = 2 t L^3 cos^2(beta)/12 (+ own terms), Izz = 2 t L^3 sin^2/3. */
static void test_v(void) {
  const double L = 0.100, a = M_PI / 3.0, t = 0.004, be = 0.5 * a;
  Profile p;
  profile_v(&p, L, a, t);
  const ProfileProps pp = props(&p);
  const double sb = sin(be), cb = cos(be);
  const double Iyy = t * L * L * L * cb * cb / 6.0 + L * t * t * t * sb * sb / 6.0;
  const double Izz = 2.0 * t * L * L * L * sb * sb / 3.0 + L * t * t * t * cb * cb / 6.0;
  CHECK_REL(pp.A, 2.0 * L * t, 1e-14);
  CHECK_NEAR(pp.yc, 0.0, 1e-15);
  CHECK_REL(pp.zc, 0.5 * L * cb, 1e-13);
  CHECK_REL(pp.Iyy, Iyy, 1e-12);
  CHECK_REL(pp.Izz, Izz, 1e-12);
  CHECK_NEAR(pp.Iyz, 0.0, 1e-12 * Izz);
  CHECK_REL(pp.I1, fmax(Iyy, Izz), 1e-12);
  CHECK_REL(pp.I2, fmin(Iyy, Izz), 1e-12);
  CHECK_NEAR(pp.ys, 0.0, 1e-14);
  CHECK_NEAR(pp.zs, 0.0, 1e-14); /* the apex */
  /* no sectorial warping; the thickness warping of two legs from the shear centre, 2 L^3 t^3 / 36 */
  CHECK_REL(pp.Cw, 2.0 * pow(L * t, 3) / 36.0, 1e-12);
  CHECK_REL(pp.J, 2.0 * L * t * t * t / 3.0, 1e-12);
  CHECK_REL(pp.J_edge, 2.0 * L * t * t * t / 3.0 - 2.0 * 0.105 * pow(t, 4), 1e-12);
  check_invariance(&p);
  /* A narrow V (0.5 rad): Iyy > Izz, the strong axis is y. */
  profile_v(&p, L, 0.5, t);
  const ProfileProps wide = props(&p);
  CHECK_NEAR(wide.alpha, 0.0, 1e-12);
  CHECK_NEAR(wide.zs, 0.0, 1e-14);
  CHECK_REL(wide.Cw, 2.0 * pow(L * t, 3) / 36.0, 1e-12);
}

/* Unequal angle, legs a (along y) and b (along z) from the corner, uniform t. */
static void test_angle(void) {
  const double a = 0.080, b = 0.050, t = 0.005;
  Profile p;
  profile_angle(&p, a, b, t);
  const ProfileProps pp = props(&p);
  const double yc = a * a / (2.0 * (a + b)), zc = b * b / (2.0 * (a + b));
  const double Iyy = t * a * zc * zc + a * t * t * t / 12.0 + t * b * b * b / 12.0 + t * b * (0.5 * b - zc) * (0.5 * b - zc);
  const double Izz = t * b * yc * yc + b * t * t * t / 12.0 + t * a * a * a / 12.0 + t * a * (0.5 * a - yc) * (0.5 * a - yc);
  const double Iyz = -t * a * a * b * b / (4.0 * (a + b)); /* thin angle, the two legs' parallel-axis terms */
  const double m = 0.5 * (Iyy + Izz), R = sqrt(0.25 * (Iyy - Izz) * (Iyy - Izz) + Iyz * Iyz);
  CHECK_REL(pp.A, t * (a + b), 1e-14);
  CHECK_REL(pp.yc, yc, 1e-13);
  CHECK_REL(pp.zc, zc, 1e-13);
  CHECK_REL(pp.Iyy, Iyy, 1e-12);
  CHECK_REL(pp.Izz, Izz, 1e-12);
  CHECK_REL(pp.Iyz, Iyz, 1e-12);
  CHECK_REL(pp.I1, m + R, 1e-12);
  CHECK_REL(pp.I2, m - R, 1e-12);
  /* tan 2 alpha = -2 Iyz / (Iyy - Izz), on the branch where I(alpha) is the maximum */
  CHECK_NEAR(tan(2.0 * pp.alpha), -2.0 * Iyz / (Iyy - Izz), 1e-10);
  const double ca = cos(pp.alpha), sa = sin(pp.alpha);
  CHECK_REL(Iyy * ca * ca + Izz * sa * sa - 2.0 * Iyz * sa * ca, m + R, 1e-12);
  CHECK(pp.alpha > -M_PI / 2 && pp.alpha <= M_PI / 2);
  CHECK(pp.alpha > 0.0); /* material spread along (-a, b): the strong axis is about (b, a) */
  CHECK_NEAR(pp.ys, 0.0, 1e-14);
  CHECK_NEAR(pp.zs, 0.0, 1e-14);
  CHECK_REL(pp.Cw, (a * a * a + b * b * b) * t * t * t / 36.0, 1e-12); /* the legs' thickness warping */
  CHECK_REL(pp.J, (a + b) * t * t * t / 3.0, 1e-12);
  check_invariance(&p);

  /* Rotated by phi about the corner: the principal axes turn by phi, the corner stays. */
  const double phi = 0.3;
  Profile r = rotated(&p, phi);
  const ProfileProps rr = props(&r);
  CHECK_REL(rr.I1, pp.I1, 1e-12);
  CHECK_REL(rr.I2, pp.I2, 1e-12);
  CHECK_NEAR(sin(rr.alpha - pp.alpha - phi), 0.0, 1e-12);
  CHECK_NEAR(rr.ys, 0.0, 1e-14);
  CHECK_NEAR(rr.zs, 0.0, 1e-14);
}

/* Circular tube as a regular n-gon with vertices on the midline circle of radius r: exactly
 * side a = 2 r sin(pi/n), apothem rho = r cos(pi/n); A = n a t, I = n t a (rho^2 + a^2/12)/2
 * + n a t^3/24 (isotropic), Am = n r^2 sin(2 pi/n)/2, Bredt J = 4 Am^2 t/(n a). The circle
 * (A = 2 pi r t, I = pi r^3 t, J = 2 pi r^3 t, kappa = 1/2) within 2 (pi/n)^2. */
static void test_circle_tube(void) {
  const double r = 0.05, t = 0.002;
  const int n = PROFILE_MAX_POINTS;
  Profile p;
  profile_circle_tube(&p, 2.0 * r, t, 256); /* clamped */
  CHECK(p.n == PROFILE_MAX_POINTS && p.closed);
  const ProfileProps pp = props(&p);
  const double x = M_PI / n, a = 2.0 * r * sin(x), rho = r * cos(x);
  const double I = n * t * a * (rho * rho + a * a / 12.0) / 2.0 + n * a * t * t * t / 24.0;
  const double Am = 0.5 * n * r * r * sin(2.0 * x);
  CHECK_REL(pp.A, n * a * t, 1e-12);
  CHECK_REL(pp.Iyy, I, 1e-12);
  CHECK_REL(pp.Izz, I, 1e-12);
  CHECK_NEAR(pp.Iyz, 0.0, 1e-12 * I);
  CHECK_NEAR(pp.alpha, 0.0, 0.0);
  CHECK_REL(pp.Am, Am, 1e-12);
  CHECK_REL(pp.J, 4.0 * Am * Am * t / (n * a), 1e-12);
  const double tol = 2.0 * x * x; /* 4.8e-3 at n = 64 */
  CHECK_REL(pp.A, 2.0 * M_PI * r * t, tol);
  CHECK_REL(pp.Iyy, M_PI * r * r * r * t, tol);
  CHECK_REL(pp.J, 2.0 * M_PI * r * r * r * t, tol);
  CHECK_REL(pp.Am, M_PI * r * r, tol);
  CHECK_REL(pp.kappa_y, 0.5, tol);
  CHECK_REL(pp.kappa_z, 0.5, tol);
  CHECK_REL(pp.kappa_y, pp.kappa_z, 1e-9);
  CHECK_NEAR(pp.ys, 0.0, 1e-12 * r);
  CHECK_NEAR(pp.zs, 0.0, 1e-12 * r);
  CHECK_NEAR(pp.Cw, 0.0, 1e-12 * t * pow(r, 5)); /* h = rho = psi/t on every side */
  check_invariance(&p);
  /* A coarse 12-gon against its own closed forms. */
  profile_circle_tube(&p, 2.0 * r, t, 12);
  const ProfileProps c = props(&p);
  const double x12 = M_PI / 12, a12 = 2.0 * r * sin(x12);
  CHECK_REL(c.Am, 6.0 * r * r * sin(2.0 * x12), 1e-12);
  CHECK_REL(c.J, 4.0 * c.Am * c.Am * t / (12 * a12), 1e-12);
  CHECK_NEAR(c.Cw, 0.0, 1e-12 * t * pow(r, 5));
}

/* Rectangular box b x h, uniform t: Bredt J = 4 (b h)^2 / (2 (b + h)/t); Cw of the closed
 * section t b^2 h^2 (b - h)^2 / (24 (b + h)) (Kollbrunner & Basler, "Torsion in Structures":
 * the warping function is linear on each side, +-b h (b - h) / (4 (b + h)) at the corners,
 * zero at mid-sides); a square box has kappa = 5/12 (Cowper's thin square tube,
 * 20 (1 + nu)/(48 + 39 nu), at nu = 0, which is the energy method's value). */
static void test_rect_tube(void) {
  const double b = 0.080, h = 0.050, t = 0.003;
  Profile p;
  profile_rect_tube(&p, b, h, t);
  CHECK(p.n == 4 && p.closed);
  const ProfileProps pp = props(&p);
  const double Iyy = t * h * h * h / 6.0 + b * t * h * h / 2.0 + b * t * t * t / 6.0;
  const double Izz = t * b * b * b / 6.0 + h * t * b * b / 2.0 + h * t * t * t / 6.0;
  CHECK_REL(pp.length, 2.0 * (b + h), 1e-14);
  CHECK_REL(pp.A, 2.0 * (b + h) * t, 1e-14);
  CHECK_NEAR(pp.yc, 0.0, 1e-15);
  CHECK_NEAR(pp.zc, 0.0, 1e-15);
  CHECK_REL(pp.Iyy, Iyy, 1e-12);
  CHECK_REL(pp.Izz, Izz, 1e-12);
  CHECK_NEAR(pp.Iyz, 0.0, 1e-12 * Izz);
  CHECK_REL(pp.Am, b * h, 1e-14);
  CHECK_REL(pp.J, 4.0 * b * b * h * h / (2.0 * (b + h) / t), 1e-13);
  CHECK_NEAR(pp.ys, 0.0, 1e-14);
  CHECK_NEAR(pp.zs, 0.0, 1e-14);
  CHECK_REL(pp.Cw, t * b * b * h * h * (b - h) * (b - h) / (24.0 * (b + h)), 1e-12);
  check_invariance(&p);

  profile_rect_tube(&p, b, b, t);
  const ProfileProps sq = props(&p);
  CHECK_REL(sq.kappa_y, 5.0 / 12.0, 1e-12);
  CHECK_REL(sq.kappa_z, 5.0 / 12.0, 1e-12);
  CHECK_NEAR(sq.Cw, 0.0, 1e-12 * t * pow(b, 5));
}

/* Box b x h with webs of different thickness: right web t2 at y = b/2, left web t1, flanges tf.
 * Shear flow for Vz = 1 (Megson, closed-section beams), I = (t1 + t2) h^3/12 + tf b h^2/2, cut at the lower
 * right corner: right web q = t2 (h s - s^2)/(2 I), top flange down to q_C = -tf h b/(2 I),
 * left web back to q_C, bottom flange back to 0. Zero twist gives
 *   q0 = (h b^2/(2 I) + tf h^2 b/(2 I t1)) / (h/t1 + h/t2 + 2 b/tf),
 * and the moment about the centre
 *   ys = b h^3 (t2 - t1)/(24 I) - tf h^2 b^2/(2 I) + 2 b h q0.
 * As t1 -> 0 this tends to the channel's b/2 + 3 b^2/(h + 6 b). */
static double box_ys(double b, double h, double t1, double t2, double tf) {
  const double I = (t1 + t2) * h * h * h / 12.0 + tf * b * h * h / 2.0;
  const double q0 = (h * b * b / (2.0 * I) + tf * h * h * b / (2.0 * I * t1)) / (h / t1 + h / t2 + 2.0 * b / tf);
  return b * h * h * h * (t2 - t1) / (24.0 * I) - tf * h * h * b * b / (2.0 * I) + 2.0 * b * h * q0;
}

static void test_unequal_box(void) {
  const double b = 0.080, h = 0.050, t1 = 0.002, t2 = 0.005, tf = 0.003;
  Profile p;
  profile_rect_tube(&p, b, h, 1.0);
  /* points (b/2,-h/2) (b/2,h/2) (-b/2,h/2) (-b/2,-h/2): right web, top, left web, bottom */
  p.t[0] = t2;
  p.t[1] = tf;
  p.t[2] = t1;
  p.t[3] = tf;
  const ProfileProps pp = props(&p);
  const double ys = box_ys(b, h, t1, t2, tf);
  CHECK(ys > 0.0); /* towards the thicker web */
  CHECK_REL(pp.ys, ys, 1e-12);
  CHECK_NEAR(pp.zs, 0.0, 1e-14);
  CHECK_REL(pp.J, 4.0 * b * b * h * h / (h / t1 + h / t2 + 2.0 * b / tf), 1e-13);
  check_invariance(&p);

  /* Nearly no left web: the closed cell approaches the open channel (open-section code). */
  p.t[0] = p.t[1] = p.t[3] = tf;
  p.t[2] = 1e-9;
  const ProfileProps c = props(&p);
  CHECK_REL(c.ys, box_ys(b, h, 1e-9, tf, tf), 1e-10);
  Profile ch;
  profile_channel(&ch, h, b, tf);
  ch = rotated(&ch, M_PI / 2); /* flanges towards -y */
  ch = moved(&ch, 0.5 * b, 0.0);
  const ProfileProps o = props(&ch);
  CHECK_REL(o.ys, 0.5 * b + 3.0 * b * b / (h + 6.0 * b), 1e-12);
  CHECK_REL(c.ys, o.ys, 1e-5); /* the gap is O(t1 (h/t2 + 2 b/tf) / h) */
}

/* No symmetry at all: an irregular closed pentagon and an open zig-zag with varying t (Iyz != 0),
 * checked for the invariances only (the closed forms above cover the formulas). */
static void test_irregular(void) {
  const double yz[] = {0.0, 0.0, 0.1, 0.01, 0.12, 0.06, 0.05, 0.09, -0.02, 0.05};
  const double tt[] = {0.002, 0.004, 0.003, 0.0025, 0.005};
  Profile p;
  memset(&p, 0, sizeof p);
  p.n = 5;
  for (int i = 0; i < 5; i++) {
    p.y[i] = yz[2 * i];
    p.z[i] = yz[2 * i + 1];
    p.t[i] = tt[i];
  }
  p.closed = 1;
  ProfileProps pp = props(&p);
  CHECK(fabs(pp.Iyz) > 1e-3 * pp.I1);
  CHECK(pp.Cw > 0.0 && pp.kappa_y > 0.0 && pp.kappa_y < 1.0 && pp.kappa_z > 0.0 && pp.kappa_z < 1.0);
  check_invariance(&p);
  p.closed = 0;
  pp = props(&p);
  CHECK(fabs(pp.Iyz) > 1e-3 * pp.I1);
  CHECK(pp.Cw > 0.0 && pp.kappa_y > 0.0 && pp.kappa_y < 1.0 && pp.kappa_z > 0.0 && pp.kappa_z < 1.0);
  check_invariance(&p);
}

/* Hat: symmetric about z, so Iyz = 0, yc = ys = 0. */
static void test_hat(void) {
  const double w = 0.080, d = 0.050, f = 0.020, t = 0.003;
  Profile p;
  profile_hat(&p, w, d, f, t);
  CHECK(p.n == 6 && !p.closed);
  const ProfileProps pp = props(&p);
  CHECK_REL(pp.A, t * (w + 2.0 * d + 2.0 * f), 1e-14);
  CHECK_REL(pp.zc, (2.0 * d * d / 2.0 + 2.0 * f * d) / (w + 2.0 * d + 2.0 * f), 1e-13);
  CHECK_NEAR(pp.yc, 0.0, 1e-15);
  CHECK_NEAR(pp.Iyz, 0.0, 1e-12 * pp.Izz);
  CHECK_NEAR(pp.ys, 0.0, 1e-14);
  CHECK(pp.zs < 0.0); /* behind the crown, like a channel */
  CHECK(pp.Cw > 0.0);
  CHECK_REL(pp.J, (w + 2.0 * d + 2.0 * f) * t * t * t / 3.0, 1e-12);
  check_invariance(&p);
}

static void test_interpolate(void) {
  Profile a, b, m, want;
  profile_channel(&a, 0.10, 0.05, 0.003);
  profile_channel(&b, 0.14, 0.07, 0.005);
  profile_channel(&want, 0.12, 0.06, 0.004);
  CHECK(profile_interpolate(&a, &b, 0.5, &m) == 0);
  CHECK(m.n == 4 && !m.closed);
  for (int i = 0; i < 4; i++) {
    CHECK_NEAR(m.y[i], want.y[i], 1e-15);
    CHECK_NEAR(m.z[i], want.z[i], 1e-15);
    CHECK_NEAR(m.t[i], want.t[i], 1e-15);
  }
  const ProfileProps pm = props(&m), pw = props(&want);
  check_same(&pw, &pm, 0.0, 0.0);
  CHECK(profile_interpolate(&a, &b, 0.0, &m) == 0);
  CHECK_NEAR(m.y[0], a.y[0], 0.0);
  CHECK(profile_interpolate(&a, &b, 1.0, &a) == 0); /* in place */
  CHECK_NEAR(a.y[0], b.y[0], 1e-15);
  Profile v, tube;
  profile_v(&v, 0.1, 1.0, 0.003);
  CHECK(profile_interpolate(&a, &v, 0.5, &m) == -1); /* n differs */
  profile_rect_tube(&tube, 0.1, 0.05, 0.003);
  CHECK(profile_interpolate(&a, &tube, 0.5, &m) == -1); /* closed differs */
}

/* ---- rejections ----------------------------------------------------------------------- */

static void expect_reject(const Profile *p, int index, const char *text) {
  char msg[160] = "";
  int bad = -99;
  CHECK(profile_check(p, &bad, msg, sizeof msg) == -1);
  CHECK(bad == index);
  if (bad != index) fprintf(stderr, "  index %d, want %d (%s)\n", bad, index, msg);
  CHECK_STR_CONTAINS(msg, text);
  ProfileProps pp;
  char msg2[160] = "";
  CHECK(profile_props(p, &pp, msg2, sizeof msg2) == -1);
  CHECK(strcmp(msg, msg2) == 0);
  CHECK_NEAR(pp.A, 0.0, 0.0);
}

static void test_rejections(void) {
  Profile p;
  const double one[] = {0.0, 0.0};
  profile_polyline(&p, 1, one, 0.001, 0);
  expect_reject(&p, -1, "open profile needs 2 to 64 points, has 1");
  const double two[] = {0.0, 0.0, 0.1, 0.0};
  profile_polyline(&p, 2, two, 0.001, 1);
  expect_reject(&p, -1, "closed profile needs 3 to 64 points, has 2");
  p.n = PROFILE_MAX_POINTS + 1;
  p.closed = 0;
  expect_reject(&p, -1, "has 65");

  profile_channel(&p, 0.1, 0.05, 0.003);
  p.t[1] = 0.0;
  expect_reject(&p, 1, "segment 1: thickness 0 m must be > 0");
  p.t[1] = NAN;
  expect_reject(&p, 1, "segment 1: thickness");
  profile_rect_tube(&p, 0.1, 0.05, 0.003);
  p.t[3] = -0.001; /* the closing segment */
  expect_reject(&p, 3, "segment 3: thickness -0.001 m must be > 0");

  profile_channel(&p, 0.1, 0.05, 0.003);
  p.z[2] = INFINITY;
  expect_reject(&p, 2, "point 2: coordinate is not finite");

  profile_channel(&p, 0.1, 0.05, 0.003);
  p.y[2] = p.y[1];
  p.z[2] = p.z[1];
  expect_reject(&p, 1, "segment 1: zero length (points 1 and 2 coincide)");
  profile_rect_tube(&p, 0.1, 0.05, 0.003);
  p.y[3] = p.y[0];
  p.z[3] = p.z[0];
  expect_reject(&p, 3, "segment 3: zero length (points 3 and 0 coincide)");

  profile_channel(&p, 0.1, 0.002, 0.004);
  expect_reject(&p, 0, "segment 0: thickness 0.004 m exceeds its length 0.002 m");
  p.t[0] = 0.002; /* equal is allowed; segment 2 still too short */
  expect_reject(&p, 2, "segment 2: thickness 0.004 m exceeds its length");

  const double back[] = {0.0, 0.0, 0.2, 0.0, 0.1, 0.0};
  profile_polyline(&p, 3, back, 0.001, 0);
  expect_reject(&p, 1, "segment 1 folds back onto segment 0");
  const double flat[] = {0.0, 0.0, 0.1, 0.0, 0.2, 0.0};
  profile_polyline(&p, 3, flat, 0.001, 1);
  expect_reject(&p, 2, "segment 2 folds back onto segment 1");
  profile_polyline(&p, 3, flat, 0.001, 0);
  char msg[160];
  CHECK(profile_check(&p, NULL, msg, sizeof msg) == 0); /* open and straight is fine */
  CHECK(profile_check(&p, NULL, NULL, 0) == 0);

  const double bowtie[] = {0.0, 0.0, 0.1, 0.1, 0.1, 0.0, 0.0, 0.1};
  profile_polyline(&p, 4, bowtie, 0.001, 1);
  expect_reject(&p, 2, "segment 2 intersects segment 0");
  const double loop[] = {0.0, 0.0, 0.2, 0.0, 0.2, 0.1, 0.1, 0.1, 0.1, -0.1};
  profile_polyline(&p, 5, loop, 0.001, 0);
  expect_reject(&p, 3, "segment 3 intersects segment 0");
  const double tee[] = {0.0, 0.0, 0.2, 0.0, 0.2, 0.1, 0.1, 0.1, 0.1, 0.0};
  profile_polyline(&p, 5, tee, 0.001, 0);
  expect_reject(&p, 3, "segment 3 intersects segment 0"); /* touching counts */
  /* a closed figure 8 (two squares sharing a corner point) */
  const double eight[] = {0.0, 0.0, 0.1, 0.0, 0.1, 0.1, 0.2, 0.1, 0.2, 0.2, 0.1, 0.2, 0.1, 0.1, 0.0, 0.1};
  profile_polyline(&p, 8, eight, 0.001, 1);
  expect_reject(&p, 5, "segment 5 intersects segment 1");

  /* message truncated safely */
  profile_channel(&p, 0.1, 0.05, 0.003);
  p.t[1] = 0.0;
  char tiny[8];
  int bad = 0;
  CHECK(profile_check(&p, &bad, tiny, sizeof tiny) == -1);
  CHECK(bad == 1 && strlen(tiny) == 7);
}

static void test_print(void) {
  Profile p;
  profile_channel(&p, 0.12, 0.06, 0.004);
  const ProfileProps pp = props(&p);
  char buf[2048] = "";
  FILE *f = tmpfile();
  CHECK(f != NULL);
  if (!f) return;
  profile_print(f, "u120", &p, &pp);
  rewind(f);
  const size_t nread = fread(buf, 1, sizeof buf - 1, f);
  buf[nread] = '\0';
  fclose(f);
  CHECK_STR_CONTAINS(buf, "section u120: open, 4 points");
  CHECK_STR_CONTAINS(buf, "A       = 960 mm^2");
  CHECK_STR_CONTAINS(buf, "ys, zs  = 0, -22.5 mm (shear centre)"); /* 3 * 60^2 / (120 + 6 * 60) */
  CHECK_STR_CONTAINS(buf, " mm^6");
  CHECK_STR_CONTAINS(buf, "alpha = 90 deg");
}

int main(void) {
  test_rectangle();
  test_channel();
  test_v();
  test_angle();
  test_circle_tube();
  test_rect_tube();
  test_unequal_box();
  test_irregular();
  test_hat();
  test_interpolate();
  test_rejections();
  test_print();
  return check_report("test_profile");
}
