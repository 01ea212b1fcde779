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

#endif
