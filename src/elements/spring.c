/* spring.c: the coil spring (see spring.h). */
#include "elements/spring.h"

void spring_row(const Spring *s, const Pose *Ta, const Pose *Tb, const double va[6],
                const double vb[6], PhysRow *row, SpringOut *out) {
  LineState ls;
  line_state(&s->ends, Ta, Tb, va, vb, &ls);
  double slope;
  int extrapolated;
  const double F = law_eval(&s->law, s->free_length - ls.length, &slope, &extrapolated);
  /* compression pushes b away from a: tension f = +F; df/dlength = -F' */
  line_row(&s->ends, &ls, F, slope > 0.0 ? slope : 0.0, 0.0, row);
  out->length = ls.length;
  out->force = F;
  out->extrapolated = extrapolated;
}
