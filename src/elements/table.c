/* table.c: piecewise-linear tables with linear extrapolation, and constant-or-table laws. */
#include "elements/table.h"

/* Index i of the segment [x_i, x_i+1] used at x (the end segments beyond the range). */
static int segment(const Table *t, double x) {
  int lo = 0, hi = t->n - 2;
  while (lo < hi) { /* the last segment whose start is <= x */
    const int mid = (lo + hi + 1) / 2;
    if (t->x[mid] <= x) lo = mid;
    else hi = mid - 1;
  }
  return lo;
}

double table_eval(const Table *t, double x, double *slope, int *extrapolated) {
  const int i = segment(t, x);
  const double s = (t->y[i + 1] - t->y[i]) / (t->x[i + 1] - t->x[i]);
  if (slope) *slope = s;
  if (extrapolated) *extrapolated = x < t->x[0] || x > t->x[t->n - 1];
  return t->y[i] + s * (x - t->x[i]);
}

int table_invert(const Table *t, double y, double *x) {
  for (int i = 0; i + 1 < t->n; i++)
    if (!(t->y[i + 1] > t->y[i])) return -1;
  Table inv;
  inv.n = t->n;
  for (int i = 0; i < t->n; i++) {
    inv.x[i] = t->y[i];
    inv.y[i] = t->x[i];
  }
  *x = table_eval(&inv, y, 0, 0);
  return 0;
}

double law_eval(const Law *l, double x, double *slope, int *extrapolated) {
  if (l->tabular) return table_eval(&l->table, x, slope, extrapolated);
  if (slope) *slope = l->k;
  if (extrapolated) *extrapolated = 0;
  return l->k * x;
}
