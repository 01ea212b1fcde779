/* table.h (compare): a CSV table as other tools write it, for comparisons.
 *
 * The first non-comment line is the header: names, each optionally followed by its unit in
 * brackets ("roll_torque [N m]", ctbarig's own form) or parentheses, separated by ',', ';' or
 * tabs (the delimiter is the most frequent of the three in the header); a cell may be quoted
 * ("name [unit]", with "" for a quote). Lines starting with '#' are comments; every other line
 * is one row of numbers (with ';' or tabs a decimal comma is taken: 1,5). CRLF line ends are
 * taken. A bad line is an error "FILE:LINE:COL: ...". */
#ifndef CTBARIG_COMPARE_TABLE_H
#define CTBARIG_COMPARE_TABLE_H

#include <stddef.h>

#define CMP_NAME 64

typedef struct {
  char name[CMP_NAME];
  char unit[24];         /* "" when the header gave none */
  double *v;             /* nrow values */
} CmpColumn;

typedef struct {
  int ncol;
  CmpColumn *col;
  size_t nrow;
} CmpTable;

/* 0, or -1 with "FILE:LINE:COL: what is wrong". */
int cmp_table_read(const char *path, CmpTable *t, char *err, size_t errlen);
void cmp_table_free(CmpTable *t);

/* Column index by name, or -1. */
int cmp_table_find(const CmpTable *t, const char *name);

/* A curve y(x): the pairs sorted by x (x need not be monotonic in the file: a quasi-static
 * loop's branches coincide). */
typedef struct {
  double x, y;
} CmpPoint;

/* n pairs sorted by x (malloc'd; NULL if out of memory). */
CmpPoint *cmp_curve(const double *x, const double *y, size_t n);
/* y at x by linear interpolation (at an x that several pairs share: their mean); clamped to
 * the end values outside the range. */
double cmp_curve_at(const CmpPoint *p, size_t n, double x);

#endif
