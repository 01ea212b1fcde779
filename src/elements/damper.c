/* damper.c: the damper (see damper.h). */
#include "elements/damper.h"

void damper_row(const Damper *d, const Pose *Ta, const Pose *Tb, const double va[6],
                const double vb[6], PhysRow *row, DamperOut *out) {
  LineState ls;
  line_state(&d->ends, Ta, Tb, va, vb, &ls);
  double slope;
  int extrapolated;
  const double F = table_eval(&d->force_velocity, ls.rate, &slope, &extrapolated);
  const double c = slope > 0.0 ? slope : 0.0;
  line_row(&d->ends, &ls, -F + c * ls.rate, 0.0, c, row);
  out->length = ls.length;
  out->velocity = ls.rate;
  out->force = F;
  out->extrapolated = extrapolated;
}
