/* compare.h: a run (or any CSV) against a reference curve set, channel by channel.
 *
 * Columns are matched by name (a map renames the reference's columns to ours). When both
 * tables have the same x values in the same order (the same rig's points) the rows are
 * compared one to one; otherwise both are sorted by the x channel (a quasi-static loop's
 * branches coincide; compare a dynamic run with hysteresis over time) and the result is
 * interpolated linearly at every reference point inside the overlap of the two x ranges. A channel's error is result - reference;
 * its limit is absolute (in the channel's unit) or relative: a fraction of the reference's
 * peak |y| over the overlap. KPIs are compared against a reference summary.json the same
 * way. A reference column whose unit differs from ours but measures the same (kN and N, m and
 * mm, rad and deg, N-mm and N m: util/units.h) is converted to ours. A channel or KPI is
 * checked only if it has a tolerance ("*" sets one for every
 * matched channel); naming one that is not in both is an error, not a pass. */
#ifndef CTBARIG_COMPARE_COMPARE_H
#define CTBARIG_COMPARE_COMPARE_H

#include <stddef.h>

#include "compare/table.h"

#define CMP_MAX 128

typedef struct {
  char name[CMP_NAME];   /* a channel, a KPI, or "*" */
  int relative;          /* value is a fraction of the reference's peak |y| */
  double value;
} CmpTol;

typedef struct {
  const char *x;                   /* the x channel (our name) */
  int nmap;
  char map_ref[CMP_MAX][CMP_NAME]; /* the reference's name ... */
  char map_res[CMP_MAX][CMP_NAME]; /* ... is our name */
  int ntol;
  CmpTol tol[CMP_MAX];
  const char *result_summary;      /* our summary.json (KPIs), or NULL */
  const char *reference_summary;   /* the reference's summary.json, or NULL */
  const char *out_dir;             /* plots and reports; NULL: none written */
  const char *title;               /* plot titles, report name */
  const char *result_name;         /* the result as compare.json names it (NULL: its path) */
} CmpOptions;

typedef struct {
  char name[CMP_NAME];
  char unit[24];
  char reference_unit[24]; /* the reference's unit before it was converted to `unit` ("" none) */
  int is_kpi;
  double limit;          /* absolute, in the unit */
  double max_err;        /* max |result - reference| */
  double rms_err;
  double x_at_max;       /* where the largest error is (channels) */
  double reference, result; /* KPIs */
  size_t points;         /* reference points compared */
  double overlap;        /* fraction of the reference's x range the result covers */
  int pass;
} CmpCheck;

typedef struct {
  int n, failed;
  CmpCheck check[CMP_MAX];
  char x_name[CMP_NAME], x_unit[24];
} CmpReport;

/* "NAME=3%" (relative) or "NAME=0.02" (absolute, the channel's unit). 0 or -1. */
int cmp_parse_tol(const char *text, CmpTol *t, char *err, size_t errlen);
/* "REFERENCE_NAME=OUR_NAME" into the options. 0 or -1. */
int cmp_parse_map(const char *text, CmpOptions *o, char *err, size_t errlen);

/* The reference's column that maps to our channel `name`, or -1. */
int cmp_reference_column(const CmpOptions *o, const CmpTable *ref, const char *name);

/* Compares; fills the report. 0 when it compared (pass or fail, see report->failed), -1 with
 * err when it could not (unreadable files, no x channel, x ranges that do not overlap, a
 * tolerance for a name not in both, a unit mismatch, nothing to compare). */
int cmp_run(const char *result_csv, const char *reference_csv, const CmpOptions *o, CmpReport *r, char *err,
            size_t errlen);

/* What cmp_check returns when the comparison was made but its reports or overlays could not
 * be written (a full disk, an unwritable directory). */
#define CMP_WRITE_FAILED (-2)

/* compare.json and junit.xml into out_dir (report.c). 0 or -1. */
int cmp_write_reports(const char *result_csv, const char *reference_csv, const CmpOptions *o, const CmpReport *r,
                      char *err, size_t errlen);

/* An overlay plot per checked channel, out_dir/overlay_NAME.png: result and reference over x,
 * the tolerance band around the reference, the error curve below with its limits (overlay.c). */
int cmp_write_overlays(const char *result_csv, const char *reference_csv, const CmpOptions *o, const CmpReport *r,
                       char *err, size_t errlen);

#endif
