/* spring.h: a coil spring between two points: force along the line from its compression.
 *
 * The law gives the compressive force F(x) for the compression x = free_length - length
 * (constant stiffness or a force-deflection table). The rig file gives the free length or
 * the preload at the design length; the compiler turns a preload into a free length. */
#ifndef CTBARIG_ELEMENTS_SPRING_H
#define CTBARIG_ELEMENTS_SPRING_H

#include "elements/line.h"
#include "elements/table.h"

typedef struct {
  LineEnds ends;
  Law law;               /* N vs m of compression */
  double free_length;    /* m */
} Spring;

typedef struct {
  double length;         /* m */
  double force;          /* N, compressive positive */
  int extrapolated;      /* the table was extrapolated */
} SpringOut;

/* The spring's row (linearised about the current length) and what it does now. */
void spring_row(const Spring *s, const Pose *Ta, const Pose *Tb, const double va[6],
                const double vb[6], PhysRow *row, SpringOut *out);

#endif
