/* bush.h: a rubber bush: six directions in its own frame, each a constant stiffness or a
 * force-deflection / torque-angle table, and six damping coefficients.
 *
 * The bush frame is carried by both bodies (frame_a on body a, frame_b on body b; they
 * coincide undeflected). Deflections are those of frame b relative to frame a in a's axes:
 * the translation of its origin and the rotation vector (like the beam's rows, so rigid
 * motion of the pair gives no force). Each direction is one row, linearised about the
 * current deflection: force -F(d) and tangent F'(d), with its damping. */
#ifndef CTBARIG_ELEMENTS_BUSH_H
#define CTBARIG_ELEMENTS_BUSH_H

#include "elements/table.h"
#include "physics/physics.h"
#include "util/vec.h"

typedef struct {
  int body_a, body_b;
  Pose frame_a, frame_b; /* the bush frame in each body's coordinates */
  Law law[6];            /* x, y, z: N vs m; about x, y, z: N m vs rad */
  double c[6];           /* N s/m, N m s/rad */
} Bush;

typedef struct {
  double deflection[6];  /* m, rad: b relative to a, bush axes */
  double force[6];       /* N, N m: what the bush exerts on b, bush axes (-F(d)) */
  int extrapolated;      /* some direction beyond its table */
} BushOut;

void bush_rows(const Bush *b, const Pose *Ta, const Pose *Tb, PhysRow rows[6], BushOut *out);

#endif
