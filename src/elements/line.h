/* line.h: what springs, dampers and bump stops share: a straight line between a point on
 * body a and a point on body b, its length and rate, and the one row along it. */
#ifndef CTBARIG_ELEMENTS_LINE_H
#define CTBARIG_ELEMENTS_LINE_H

#include "physics/physics.h"
#include "util/vec.h"

typedef struct {
  int body_a, body_b;
  double pa[3], pb[3];   /* m, attachment points in body coordinates */
} LineEnds;

typedef struct {
  double length;         /* m */
  double rate;           /* m/s, d(length)/dt: positive when extending */
  double dir[3];         /* unit, from a's point to b's point */
  double a[3], b[3];     /* m, the attachment points, world */
} LineState;

/* Geometry and rate from the two bodies' poses and velocities (linear, angular; world). */
void line_state(const LineEnds *e, const Pose *Ta, const Pose *Tb, const double va[6],
                const double vb[6], LineState *s);

/* The row along the line for a tension force f = bias - k (h rate) - c rate on b (and the
 * opposite on a), acting at b's point (on the line of action, so a gets no extra moment). */
void line_row(const LineEnds *e, const LineState *s, double bias, double k, double c, PhysRow *row);

#endif
