/* section_wagner.c: the section constants of large twist of a thin-walled profile (Wagner's
 * and the trapeze effect, BeamElement wagner_* in src/elements/beam.h).
 *
 * Twisted at the rate theta', a fibre at distance r from the twist axis turns into a helix and
 * lengthens by the strain 1/2 r^2 theta'^2. Its parts along 1, y and z (element axes, about the
 * centroid) are an extension 1/2 r0^2 theta'^2 and curvatures 1/2 beta_z theta'^2 (about y) and
 * -1/2 beta_y theta'^2 (about z); the rest, orthogonal to all three, strains the section in
 * itself and stiffens the torsion by 1/2 E I_n theta'^3. All four are integrals over the midline
 * (dA = t ds), each segment by 3-point Gauss-Legendre (r^4 is a quartic along a straight wall:
 * exact). */
#include "model/section_wagner.h"

#include <math.h>
#include <string.h>

typedef struct {
  double A, r2, r2y, r2z, yy, zz; /* running sums */
} Sums;

/* f(s) for every Gauss point of every segment: the point (y, z) in profile coordinates and
 * its weight t ds. Returns the number of points written. */
static int gauss_points(const Profile *p, double (*pt)[3]) {
  static const double x[3] = {-0.7745966692414834, 0.0, 0.7745966692414834};
  static const double g[3] = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
  const int nseg = p->closed ? p->n : p->n - 1;
  int k = 0;
  for (int i = 0; i < nseg; i++) {
    const int j = (i + 1) % p->n;
    const double dy = p->y[j] - p->y[i], dz = p->z[j] - p->z[i], len = sqrt(dy * dy + dz * dz);
    for (int q = 0; q < 3; q++, k++) {
      const double u = 0.5 * (1.0 + x[q]);
      pt[k][0] = p->y[i] + u * dy;
      pt[k][1] = p->z[i] + u * dz;
      pt[k][2] = 0.5 * g[q] * len * p->t[i];
    }
  }
  return k;
}

void section_wagner(const Profile *p, const ProfileProps *pp, double ay, double az, double turn, WagnerProps *w) {
  double pt[3 * PROFILE_MAX_POINTS][3];
  const int n = gauss_points(p, pt);
  const double ct = cos(turn), st = sin(turn);
  Sums s;
  memset(&s, 0, sizeof s);
  for (int k = 0; k < n; k++) {
    const double y = pt[k][0], z = pt[k][1], dA = pt[k][2];
    const double yc = ct * (y - pp->yc) + st * (z - pp->zc), zc = -st * (y - pp->yc) + ct * (z - pp->zc);
    const double r2 = (y - ay) * (y - ay) + (z - az) * (z - az);
    s.A += dA, s.r2 += r2 * dA, s.r2y += r2 * yc * dA, s.r2z += r2 * zc * dA;
    s.yy += yc * yc * dA, s.zz += zc * zc * dA;
  }
  memset(w, 0, sizeof *w);
  if (!(s.A > 0.0)) return;
  w->r0sq = s.r2 / s.A;
  /* a straight section has no second moment one way: no curvature there */
  const double tiny = 1e-12 * (s.yy + s.zz);
  w->beta_y = s.yy > tiny ? s.r2y / s.yy : 0.0;
  w->beta_z = s.zz > tiny ? s.r2z / s.zz : 0.0;
  for (int k = 0; k < n; k++) {
    const double y = pt[k][0], z = pt[k][1], dA = pt[k][2];
    const double yc = ct * (y - pp->yc) + st * (z - pp->zc), zc = -st * (y - pp->yc) + ct * (z - pp->zc);
    const double d0 = (y - ay) * (y - ay) + (z - az) * (z - az) - w->r0sq;
    const double d = d0 - w->beta_y * yc - w->beta_z * zc;
    w->In += d * d * dA;
    w->In0 += d0 * d0 * dA;
  }
}

void section_wagner_element(BeamElement *el, const ModelBeam *b, double s, const ProfileProps *pp, double ay, double az,
                            double turn) {
  Profile p;
  WagnerProps w;
  model_profile_at(b, s, &p);
  section_wagner(&p, pp, ay, az, turn, &w);
  el->wagner_r0sq = w.r0sq;
  el->wagner_beta[0] = w.beta_y;
  el->wagner_beta[1] = w.beta_z;
  el->wagner_EIn = b->E * w.In;
}
