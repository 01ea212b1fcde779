/* bush.c: the six-direction bush (see bush.h). */
#include "elements/bush.h"

#include <string.h>

#include "util/so3.h"

void bush_rows(const Bush *b, const Pose *Ta, const Pose *Tb, PhysRow rows[6], BushOut *out) {
  Pose A, B;
  pose_mul(&A, Ta, &b->frame_a);
  pose_mul(&B, Tb, &b->frame_b);
  double d[3], th[3], Jinv[3][3];
  v3_sub(d, B.p, A.p);
  so3_relative_rotvec(A.q, B.q, th);
  so3_left_jacobian_inv(th, Jinv);
  out->extrapolated = 0;
  for (int i = 0; i < 6; i++) {
    PhysRow *r = &rows[i];
    memset(r, 0, sizeof *r);
    r->body_a = b->body_a;
    r->body_b = b->body_b;
    v3_copy(r->point, B.p);
    r->follows = PHYS_ROW_FRAME_A;
    memcpy(r->frame_q, A.q, sizeof r->frame_q);
    v3_copy(r->theta, th);
    double x;
    if (i < 3) {
      q_axis(r->lin, A.q, i);
      x = v3_dot(r->lin, d);
    } else {
      q_rotate(r->ang, A.q, Jinv[i - 3]);
      r->mix[i - 3] = 1.0;
      x = th[i - 3];
    }
    double slope;
    int ex;
    const double F = law_eval(&b->law[i], x, &slope, &ex);
    r->bias = -F;
    r->k = slope > 0.0 ? slope : 0.0;
    r->c = b->c[i];
    out->deflection[i] = x;
    out->force[i] = -F;
    out->extrapolated |= ex;
  }
}
