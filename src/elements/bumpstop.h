/* bumpstop.h: a bump stop between two points: no force until the line has shortened by the
 * clearance from its design length, then a force-displacement table of the penetration. */
#ifndef CTBARIG_ELEMENTS_BUMPSTOP_H
#define CTBARIG_ELEMENTS_BUMPSTOP_H

#include "elements/line.h"
#include "elements/table.h"

typedef struct {
  LineEnds ends;
  double design_length;  /* m, the line's length at the design position */
  double clearance;      /* m, shortening before contact, >= 0 */
  Table force_displacement; /* N vs m of penetration beyond contact */
} BumpStop;

typedef struct {
  double length;         /* m */
  double penetration;    /* m, 0 when not in contact */
  double force;          /* N, compressive positive */
  int extrapolated;
} BumpStopOut;

void bumpstop_row(const BumpStop *b, const Pose *Ta, const Pose *Tb, const double va[6],
                  const double vb[6], PhysRow *row, BumpStopOut *out);

#endif
