/* section.h: cross-section properties of beam sections (SI). */
#ifndef CTBARIG_MODEL_SECTION_H
#define CTBARIG_MODEL_SECTION_H

typedef enum { SECTION_RECTANGLE, SECTION_CIRCLE, SECTION_TUBE, SECTION_GENERAL } SectionShape;

typedef struct {
  SectionShape shape;
  double A;      /* m^2 */
  double Iyy;    /* m^4, about local y */
  double Izz;    /* m^4, about local z */
  double J;      /* m^4, St-Venant torsion constant */
  double kappa_y, kappa_z; /* shear correction factors for shear along y and z */
  double inner_ratio;      /* tube: inner / outer radius */
} SectionProps;

/* Solid rectangle: width along local y, height along local z (m). */
void section_rectangle(SectionProps *s, double width, double height);
/* Solid circle of diameter d (m). */
void section_circle(SectionProps *s, double d);
/* Circular tube, outer diameter d and wall t (m). */
void section_tube(SectionProps *s, double d, double t);

/* Cowper's shear correction factors for Poisson's ratio nu. */
double section_cowper_rectangle(double nu);
double section_cowper_circle(double nu);
double section_cowper_thin_tube(double nu);
/* Hollow circle, m = inner / outer radius (m = 0: solid, m -> 1: thin tube). */
double section_cowper_tube(double nu, double m);

#endif
