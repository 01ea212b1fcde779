/* bumpstop.c: the bump stop (see bumpstop.h). Out of contact its row has no stiffness and
 * no force, so it stays out of the implicit solve. */
#include "elements/bumpstop.h"

void bumpstop_row(const BumpStop *b, const Pose *Ta, const Pose *Tb, const double va[6],
                  const double vb[6], PhysRow *row, BumpStopOut *out) {
  LineState ls;
  line_state(&b->ends, Ta, Tb, va, vb, &ls);
  const double p = (b->design_length - ls.length) - b->clearance;
  double F = 0.0, slope = 0.0;
  int extrapolated = 0;
  if (p > 0.0) {
    F = table_eval(&b->force_displacement, p, &slope, &extrapolated);
    if (F < 0.0) F = 0.0, slope = 0.0; /* a stop only pushes */
  }
  line_row(&b->ends, &ls, F, slope > 0.0 ? slope : 0.0, 0.0, row);
  out->length = ls.length;
  out->penetration = p > 0.0 ? p : 0.0;
  out->force = F;
  out->extrapolated = extrapolated;
}
