/* section_wagner.h: the section constants of large twist (Wagner's and the trapeze effect) of
 * a thin-walled profile, from its midline: see section_wagner.c and BeamElement (beam.h). */
#ifndef CTBARIG_MODEL_SECTION_WAGNER_H
#define CTBARIG_MODEL_SECTION_WAGNER_H

#include "elements/beam.h"
#include "model/model.h"
#include "model/profile.h"

typedef struct {
  double r0sq;   /* m^2, int r^2 dA / A, r the distance from the twist axis */
  double beta_y; /* m, int r^2 y dA / Izz (y about the centroid, element axes) */
  double beta_z; /* m, int r^2 z dA / Iyy */
  double In;     /* m^6, int (r^2 - r0^2 - beta_y y - beta_z z)^2 dA */
  double In0;    /* m^6, int (r^2 - r0^2)^2 dA (bending held: the textbook I_n) */
} WagnerProps;

/* The constants of profile p (pp its properties) twisting about the point (ay, az) of the
 * profile plane (its shear centre, or the centroid), in the element axes turned by `turn` (rad)
 * about x from the profile's (y' = cos y + sin z, z' = -sin y + cos z), as the element frame of
 * torsion_beam.c. Thin-walled: integrals over the midline, dA = t ds. */
void section_wagner(const Profile *p, const ProfileProps *pp, double ay, double az, double turn, WagnerProps *w);

/* The element's wagner_* (beam.h) from the section of beam b at s (pp its properties, the
 * twist axis at (ay, az), the element frame turned by turn): E from the beam. */
void section_wagner_element(BeamElement *el, const ModelBeam *b, double s, const ProfileProps *pp, double ay, double az,
                            double turn);

#endif
