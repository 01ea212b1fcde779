/* so3.h: rotation-vector calculus shared by the elements that measure relative rotations. */
#ifndef CTBARIG_UTIL_SO3_H
#define CTBARIG_UTIL_SO3_H

#include <math.h>

#include "util/vec.h"

/* Inverse of the left Jacobian of SO(3): d(theta)/dt = Jinv(theta) omega, omega being the
 * relative angular velocity in the reference frame. */
static inline void so3_left_jacobian_inv(const double th[3], double J[3][3]) {
  const double a = v3_norm(th);
  double c2;
  if (a < 1e-4)
    c2 = 1.0 / 12.0 + a * a / 720.0;
  else
    c2 = 1.0 / (a * a) - (1.0 + cos(a)) / (2.0 * a * sin(a));
  const double S[3][3] = {{0, -th[2], th[1]}, {th[2], 0, -th[0]}, {-th[1], th[0], 0}};
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      double s2 = 0.0;
      for (int k = 0; k < 3; k++) s2 += S[i][k] * S[k][j];
      J[i][j] = (i == j ? 1.0 : 0.0) - 0.5 * S[i][j] + c2 * s2;
    }
}

/* Rotation vector of frame B relative to frame A, in A's axes. */
static inline void so3_relative_rotvec(const double qa[4], const double qb[4], double th[3]) {
  double qa_inv[4], qrel[4];
  q_conj(qa_inv, qa);
  q_mul(qrel, qa_inv, qb);
  q_to_rotvec(th, qrel);
}

/* so3_relative_rotvec and so3_left_jacobian_inv of it in one pass (the same equations, equal up
 * to round-off): the angle a is taken once, and the Jacobian's coefficient from the relative
 * quaternion's half angle, (1 + cos a) / (2 a sin a) = cot(a / 2) / (2 a), with no sine or
 * cosine. */
static inline void so3_relative_rotvec_jinv(const double qa[4], const double qb[4], double th[3], double J[3][3]) {
  double qa_inv[4], q[4];
  q_conj(qa_inv, qa);
  q_mul(q, qa_inv, qb);
  const double s = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
  double w = q[3], sign = 1.0, a = 0.0;
  if (w < 0) { w = -w; sign = -1.0; }
  if (s < 1e-300) {
    th[0] = th[1] = th[2] = 0.0;
  } else {
    a = 2.0 * atan2(s, w);
    const double f = sign * a / s;
    th[0] = q[0] * f; th[1] = q[1] * f; th[2] = q[2] * f;
  }
  const double c2 = a < 1e-4 ? 1.0 / 12.0 + a * a / 720.0 : 1.0 / (a * a) - w / (2.0 * a * s);
  const double x = th[0], y = th[1], z = th[2];
  /* I - S / 2 + c2 S^2, S = [th]x, S^2 = th th^T - |th|^2 I */
  J[0][0] = 1.0 + c2 * (-z * z - y * y); J[0][1] = 0.5 * z + c2 * (y * x);  J[0][2] = -0.5 * y + c2 * (z * x);
  J[1][0] = -0.5 * z + c2 * (x * y);     J[1][1] = 1.0 + c2 * (-z * z - x * x); J[1][2] = 0.5 * x + c2 * (z * y);
  J[2][0] = 0.5 * y + c2 * (x * z);      J[2][1] = -0.5 * x + c2 * (y * z);  J[2][2] = 1.0 + c2 * (-y * y - x * x);
}

#endif
