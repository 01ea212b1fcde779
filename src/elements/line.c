/* line.c: two-point line geometry and its row (see line.h). */
#include "elements/line.h"

#include <string.h>

static void point_velocity(const Pose *T, const double v[6], const double p[3], double out[3]) {
  double r[3], wr[3];
  v3_sub(r, p, T->p);
  v3_cross(wr, v + 3, r);
  v3_add(out, v, wr);
}

void line_state(const LineEnds *e, const Pose *Ta, const Pose *Tb, const double va[6],
                const double vb[6], LineState *s) {
  pose_apply(s->a, Ta, e->pa);
  pose_apply(s->b, Tb, e->pb);
  double d[3], wa[3], wb[3], dv[3];
  v3_sub(d, s->b, s->a);
  s->length = v3_norm(d);
  if (s->length > 0.0) v3_scale(s->dir, d, 1.0 / s->length);
  else v3_set(s->dir, 0, 0, 1);
  point_velocity(Ta, va, s->a, wa);
  point_velocity(Tb, vb, s->b, wb);
  v3_sub(dv, wb, wa);
  s->rate = v3_dot(dv, s->dir);
}

void line_row(const LineEnds *e, const LineState *s, double bias, double k, double c, PhysRow *row) {
  memset(row, 0, sizeof *row);
  row->body_a = e->body_a;
  row->body_b = e->body_b;
  v3_copy(row->point, s->b);
  v3_copy(row->lin, s->dir);
  row->follows = PHYS_ROW_LINE;
  v3_copy(row->from, s->a);
  row->bias = bias;
  row->k = k;
  row->c = c;
}
