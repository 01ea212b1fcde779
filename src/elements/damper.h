/* damper.h: a damper between two points: force along the line from its rate, by a
 * force-velocity table (positive velocity extends, positive force resists extension). */
#ifndef CTBARIG_ELEMENTS_DAMPER_H
#define CTBARIG_ELEMENTS_DAMPER_H

#include "elements/line.h"
#include "elements/table.h"

typedef struct {
  LineEnds ends;
  Table force_velocity;  /* N vs m/s */
} Damper;

typedef struct {
  double length;         /* m */
  double velocity;       /* m/s, extension positive */
  double force;          /* N, resisting extension positive */
  int extrapolated;
} DamperOut;

/* The damper's row, linearised about the current velocity: f = -F(v0) - F'(v0) (v - v0). */
void damper_row(const Damper *d, const Pose *Ta, const Pose *Tb, const double va[6],
                const double vb[6], PhysRow *row, DamperOut *out);

#endif
