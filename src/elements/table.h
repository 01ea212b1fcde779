/* table.h: piecewise-linear characteristics (force-deflection, torque-angle, force-velocity)
 * and the constant-or-table law every force element is built from.
 *
 * Between rows a table interpolates linearly; beyond its first or last row it extrapolates
 * linearly with the slope of the end segment (and says so: table_eval reports it). Values
 * are SI; the rig compiler converts from the file's units and checks the rows. */
#ifndef CTBARIG_ELEMENTS_TABLE_H
#define CTBARIG_ELEMENTS_TABLE_H

#define TABLE_MAX 64

typedef struct {
  int n;                 /* 2 .. TABLE_MAX rows, x strictly increasing, all finite */
  double x[TABLE_MAX];
  double y[TABLE_MAX];
} Table;

/* y(x) and dy/dx there; *extrapolated (may be NULL) is set to 1 beyond the table's range. */
double table_eval(const Table *t, double x, double *slope, int *extrapolated);

/* x where y(x) = y, for a table whose y strictly increases; -1 if it does not. */
int table_invert(const Table *t, double y, double *x);

/* A constant coefficient (y = k x) or a table. */
typedef struct {
  int tabular;
  double k;              /* when not tabular */
  Table table;
} Law;

/* The law's value and slope at x. */
double law_eval(const Law *l, double x, double *slope, int *extrapolated);

#endif
