/* fit.h: the least-squares slope the KPIs are fitted with (roll stiffness, roll steer, ...),
 * one definition for ctbarig's channels and for the CalculiX results compared with them. */
#ifndef CTBARIG_UTIL_FIT_H
#define CTBARIG_UTIL_FIT_H

#include <math.h>

typedef struct {
  double sx, sy, sxx, sxy;
  int n;
} Fit;

static inline void fit_add(Fit *f, double x, double y) {
  f->sx += x, f->sy += y, f->sxx += x * x, f->sxy += x * y, f->n++;
}

/* dy/dx; NaN for fewer than two points or no spread in x. */
static inline double fit_slope(const Fit *f) {
  const double n = f->n, den = n * f->sxx - f->sx * f->sx; /* n^2 var(x) */
  return (f->n >= 2 && den > 1e-12 * n * n * fmax(1.0, f->sxx / n)) ? (n * f->sxy - f->sx * f->sy) / den : NAN;
}

#endif
