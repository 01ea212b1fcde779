/* vec.h: 3-vectors, quaternions and poses as plain double arrays (header-only).
 * Quaternions are (x, y, z, w), the order Bullet uses; a Pose maps body coordinates to
 * world coordinates: x_world = p + R(q) x_body. */
#ifndef CTBARIG_UTIL_VEC_H
#define CTBARIG_UTIL_VEC_H

#include <math.h>

typedef struct {
  double p[3]; /* m */
  double q[4]; /* unit quaternion (x, y, z, w) */
} Pose;

static inline void v3_set(double r[3], double x, double y, double z) { r[0] = x; r[1] = y; r[2] = z; }
static inline void v3_copy(double r[3], const double a[3]) { r[0] = a[0]; r[1] = a[1]; r[2] = a[2]; }
static inline void v3_add(double r[3], const double a[3], const double b[3]) {
  r[0] = a[0] + b[0]; r[1] = a[1] + b[1]; r[2] = a[2] + b[2];
}
static inline void v3_sub(double r[3], const double a[3], const double b[3]) {
  r[0] = a[0] - b[0]; r[1] = a[1] - b[1]; r[2] = a[2] - b[2];
}
static inline void v3_scale(double r[3], const double a[3], double s) {
  r[0] = a[0] * s; r[1] = a[1] * s; r[2] = a[2] * s;
}
static inline void v3_axpy(double r[3], double s, const double a[3]) {
  r[0] += s * a[0]; r[1] += s * a[1]; r[2] += s * a[2];
}
static inline double v3_dot(const double a[3], const double b[3]) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
static inline void v3_cross(double r[3], const double a[3], const double b[3]) {
  double x = a[1] * b[2] - a[2] * b[1], y = a[2] * b[0] - a[0] * b[2], z = a[0] * b[1] - a[1] * b[0];
  r[0] = x; r[1] = y; r[2] = z;
}
static inline double v3_norm(const double a[3]) { return sqrt(v3_dot(a, a)); }
static inline double v3_dist(const double a[3], const double b[3]) {
  double d[3];
  v3_sub(d, a, b);
  return v3_norm(d);
}
static inline int v3_finite(const double a[3]) {
  return isfinite(a[0]) && isfinite(a[1]) && isfinite(a[2]);
}

static inline void q_identity(double q[4]) { q[0] = q[1] = q[2] = 0.0; q[3] = 1.0; }
static inline void q_mul(double r[4], const double a[4], const double b[4]) {
  double x = a[3] * b[0] + a[0] * b[3] + a[1] * b[2] - a[2] * b[1];
  double y = a[3] * b[1] - a[0] * b[2] + a[1] * b[3] + a[2] * b[0];
  double z = a[3] * b[2] + a[0] * b[1] - a[1] * b[0] + a[2] * b[3];
  double w = a[3] * b[3] - a[0] * b[0] - a[1] * b[1] - a[2] * b[2];
  r[0] = x; r[1] = y; r[2] = z; r[3] = w;
}
static inline void q_conj(double r[4], const double a[4]) {
  r[0] = -a[0]; r[1] = -a[1]; r[2] = -a[2]; r[3] = a[3];
}
static inline void q_normalize(double q[4]) {
  double n = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (int i = 0; i < 4; i++) q[i] /= n;
}
/* r = R(q) v */
static inline void q_rotate(double r[3], const double q[4], const double v[3]) {
  double t[3], u[3];
  v3_cross(t, q, v);
  v3_scale(t, t, 2.0);
  v3_cross(u, q, t);
  double x = v[0] + q[3] * t[0] + u[0], y = v[1] + q[3] * t[1] + u[1], z = v[2] + q[3] * t[2] + u[2];
  r[0] = x; r[1] = y; r[2] = z;
}
/* r = R(q)^T v */
static inline void q_rotate_inv(double r[3], const double q[4], const double v[3]) {
  double c[4];
  q_conj(c, q);
  q_rotate(r, c, v);
}
/* Column j of R(q): the body axis j in world coordinates. */
static inline void q_axis(double r[3], const double q[4], int j) {
  double e[3] = {0, 0, 0};
  e[j] = 1.0;
  q_rotate(r, q, e);
}
/* R = R(q) as a matrix, q a unit quaternion: its columns are the body axes in world
 * coordinates (q_axis), and R v is q_rotate(q, v) up to round-off, at 9 products a vector. */
static inline void q_to_matrix(double R[3][3], const double q[4]) {
  const double x = q[0], y = q[1], z = q[2], w = q[3];
  const double xx = x * x, yy = y * y, zz = z * z, xy = x * y, xz = x * z, yz = y * z;
  const double wx = w * x, wy = w * y, wz = w * z;
  R[0][0] = 1.0 - 2.0 * (yy + zz); R[0][1] = 2.0 * (xy - wz);       R[0][2] = 2.0 * (xz + wy);
  R[1][0] = 2.0 * (xy + wz);       R[1][1] = 1.0 - 2.0 * (xx + zz); R[1][2] = 2.0 * (yz - wx);
  R[2][0] = 2.0 * (xz - wy);       R[2][1] = 2.0 * (yz + wx);       R[2][2] = 1.0 - 2.0 * (xx + yy);
}
/* r = R v */
static inline void m3_apply(double r[3], const double R[3][3], const double v[3]) {
  const double x = R[0][0] * v[0] + R[0][1] * v[1] + R[0][2] * v[2];
  const double y = R[1][0] * v[0] + R[1][1] * v[1] + R[1][2] * v[2];
  const double z = R[2][0] * v[0] + R[2][1] * v[1] + R[2][2] * v[2];
  r[0] = x; r[1] = y; r[2] = z;
}
/* Rotation vector (axis * angle, |angle| <= pi) of q; 2 atan2(|v|, w), never acos. */
static inline void q_to_rotvec(double r[3], const double q[4]) {
  double s = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
  double w = q[3];
  double sign = 1.0;
  if (w < 0) { w = -w; sign = -1.0; }
  if (s < 1e-300) { r[0] = r[1] = r[2] = 0.0; return; }
  double angle = 2.0 * atan2(s, w);
  double f = sign * angle / s;
  r[0] = q[0] * f; r[1] = q[1] * f; r[2] = q[2] * f;
}
static inline void q_from_rotvec(double q[4], const double r[3]) {
  double a = v3_norm(r);
  if (a < 1e-300) { q_identity(q); return; }
  double s = sin(0.5 * a) / a;
  q[0] = r[0] * s; q[1] = r[1] * s; q[2] = r[2] * s; q[3] = cos(0.5 * a);
}
/* Quaternion of the rotation whose columns are the orthonormal axes ex, ey, ez. */
static inline void q_from_axes(double q[4], const double ex[3], const double ey[3], const double ez[3]) {
  double m00 = ex[0], m11 = ey[1], m22 = ez[2];
  double tr = m00 + m11 + m22;
  if (tr > 0) {
    double s = sqrt(tr + 1.0) * 2.0;
    q[3] = 0.25 * s; q[0] = (ey[2] - ez[1]) / s; q[1] = (ez[0] - ex[2]) / s; q[2] = (ex[1] - ey[0]) / s;
  } else if (m00 > m11 && m00 > m22) {
    double s = sqrt(1.0 + m00 - m11 - m22) * 2.0;
    q[3] = (ey[2] - ez[1]) / s; q[0] = 0.25 * s; q[1] = (ey[0] + ex[1]) / s; q[2] = (ez[0] + ex[2]) / s;
  } else if (m11 > m22) {
    double s = sqrt(1.0 + m11 - m00 - m22) * 2.0;
    q[3] = (ez[0] - ex[2]) / s; q[0] = (ey[0] + ex[1]) / s; q[1] = 0.25 * s; q[2] = (ez[1] + ey[2]) / s;
  } else {
    double s = sqrt(1.0 + m22 - m00 - m11) * 2.0;
    q[3] = (ex[1] - ey[0]) / s; q[0] = (ez[0] + ex[2]) / s; q[1] = (ez[1] + ey[2]) / s; q[2] = 0.25 * s;
  }
  q_normalize(q);
}

/* World coordinates of a point given in the pose's frame. */
static inline void pose_apply(double r[3], const Pose *T, const double x[3]) {
  q_rotate(r, T->q, x);
  v3_add(r, r, T->p);
}
/* r = A * B (B expressed in A's frame). */
static inline void pose_mul(Pose *r, const Pose *A, const Pose *B) {
  Pose t;
  pose_apply(t.p, A, B->p);
  q_mul(t.q, A->q, B->q);
  q_normalize(t.q);
  *r = t;
}
static inline void pose_identity(Pose *T) { T->p[0] = T->p[1] = T->p[2] = 0.0; q_identity(T->q); }

/* T moved by dq: a translation dq[0..2] and then a rotation vector dq[3..5], both in T's axes
 * (the generalised coordinates of the linearisations). */
static inline Pose pose_perturbed(const Pose *T, const double dq[6]) {
  Pose r = *T;
  double dp[3], dr[4];
  q_rotate(dp, T->q, dq);
  v3_add(r.p, r.p, dp);
  q_from_rotvec(dr, dq + 3);
  q_mul(r.q, T->q, dr);
  q_normalize(r.q);
  return r;
}

#endif
