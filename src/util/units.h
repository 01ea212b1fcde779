/* units.h: units as other tools write them, for converting between compatible ones: "N mm",
 * "N-mm", "N·mm", "N*mm", "Nmm", "kN", "N m", "N.m", "mm", "m", "deg", "°", "rad", "N/mm", "N/m",
 * "N m/deg", "kg/mm^3", "mm/s²", "-" ... A unit is a product of symbols, each with an optional
 * power (^2, ^-1, ², ³ or trailing digits: mm2); "/" divides by what follows it (N m/deg s is
 * N m per deg s). Angles are a dimension of their own: deg converts to rad, not to "-". */
#ifndef CTBARIG_UTIL_UNITS_H
#define CTBARIG_UTIL_UNITS_H

typedef struct {
  double factor; /* the unit in SI (kg, m, s, rad): 1 mm = 1e-3 */
  int dim[4];    /* powers of kg, m, s, rad */
} Unit;

/* Parses text into *u: 0, or -1 for a symbol it does not know. "" and "-" are dimensionless. */
int unit_parse(const char *text, Unit *u);

/* The factor that turns a value in `from` into `to` (1 kN -> N: 1000): 0 and *scale, or -1
 * when either is unknown or they measure different things. */
int unit_conversion(const char *from, const char *to, double *scale);

#endif
