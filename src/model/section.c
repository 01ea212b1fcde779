/* section.c: properties of solid and tubular sections. The torsion constant of a rectangle
 * is Roark's series; shear factors are Cowper's (1966). */
#include "model/section.h"

#include <math.h>

void section_rectangle(SectionProps *s, double width, double height) {
  const double a = 0.5 * fmax(width, height), b = 0.5 * fmin(width, height);
  s->shape = SECTION_RECTANGLE;
  s->A = width * height;
  s->Iyy = width * height * height * height / 12.0;
  s->Izz = height * width * width * width / 12.0;
  /* Roark, Table 10.7 case 4: K = a b^3 [16/3 - 3.36 (b/a)(1 - b^4 / (12 a^4))] */
  s->J = a * b * b * b * (16.0 / 3.0 - 3.36 * (b / a) * (1.0 - pow(b / a, 4) / 12.0));
  s->kappa_y = s->kappa_z = 0.0; /* set by the caller from the material (Cowper needs nu) */
}

void section_circle(SectionProps *s, double d) {
  const double r = 0.5 * d;
  s->shape = SECTION_CIRCLE;
  s->A = M_PI * r * r;
  s->Iyy = s->Izz = M_PI * pow(r, 4) / 4.0;
  s->J = 2.0 * s->Iyy;
  s->kappa_y = s->kappa_z = 0.0;
}

void section_tube(SectionProps *s, double d, double t) {
  const double ro = 0.5 * d, ri = ro - t;
  s->shape = SECTION_TUBE;
  s->A = M_PI * (ro * ro - ri * ri);
  s->Iyy = s->Izz = M_PI * (pow(ro, 4) - pow(ri, 4)) / 4.0;
  s->J = 2.0 * s->Iyy;
  s->kappa_y = s->kappa_z = 0.0;
  s->inner_ratio = ri / ro;
}

double section_cowper_rectangle(double nu) { return 10.0 * (1.0 + nu) / (12.0 + 11.0 * nu); }
double section_cowper_circle(double nu) { return 6.0 * (1.0 + nu) / (7.0 + 6.0 * nu); }
double section_cowper_thin_tube(double nu) { return 2.0 * (1.0 + nu) / (4.0 + 3.0 * nu); }
double section_cowper_tube(double nu, double m) {
  const double a = (1.0 + m * m) * (1.0 + m * m);
  return 6.0 * (1.0 + nu) * a / ((7.0 + 6.0 * nu) * a + (20.0 + 12.0 * nu) * m * m);
}
