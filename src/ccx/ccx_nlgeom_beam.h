/* ccx_nlgeom_beam.h: the geometrically nonlinear CalculiX check of a straight thin-walled
 * cantilever at large twist (Wagner's and the trapeze effect): the S8R shell beam of ccx.c,
 * clamped at s = 0, with a short rigid end piece beyond s = L (the same shells at a much higher
 * modulus: the end section at s = L cannot warp or distort, as under a spider) loaded on its
 * far row by dead nodal forces, in one *STEP, NLGEOM printed at fixed time points. ccx 2.20's
 * NLGEOM does not converge with beam elements or rigid bodies (ccx_ctba.c), hence the stiff
 * shells. Dead forces on a turning end do not keep their moment: the resultant at each time
 * point is recomputed about the deformed end (ccx_nlgeom_beam_read), for the other model to
 * be loaded with it. SI. */
#ifndef CTBARIG_CCX_NLGEOM_BEAM_H
#define CTBARIG_CCX_NLGEOM_BEAM_H

#include "ccx/ccx.h"

#define CCX_NL_MAX_TIMES 16
#define CCX_NL_MAX_ROWS 256     /* node rows of the shells' field (rows_field) */
#define CCX_NL_ROW_NODES 64     /* nodes per row */

typedef struct {
  CcxBeamJob job;     /* the beam from s = 0 to s = L + end_length (its stations span that),
                       * its force and moment at job.hub (on the far end row: the load is the
                       * free_end writer's consistent nodal forces); free_end is set here */
  double L;           /* m: the flexible length; the tip point is tip[] (at s = L) */
  double tip[3];      /* world point at s = L whose motion is reported (the other model's node) */
  double end_length;  /* m, the rigid end piece beyond L */
  double end_factor;  /* its modulus, x E (1e3 if 0) */
  int ntime;          /* time points (the load is ramped linearly over the step: time t = load t) */
  double time[CCX_NL_MAX_TIMES];
  int rows_field;     /* 1: every node row of the flexible length (0 <= s <= L) is printed too, for
                       * ccx_nlgeom_beam_read_rows (the twist and deflection along the beam) */
} CcxNlBeamJob;

typedef struct {
  CcxMeshInfo mesh;   /* the end row at s = L + end_length: mesh.nend nodes */
  double load[CCX_MAX_END_NODES][3]; /* N, the full nodal loads on the end row, world */
  int stiff_elements;
  /* rows_field: the node rows by s (m from the root, ascending), their nodes and positions */
  int nrow;
  double row_s[CCX_NL_MAX_ROWS];
  int row_n[CCX_NL_MAX_ROWS];
  int row_node[CCX_NL_MAX_ROWS][CCX_NL_ROW_NODES];
  double row_xyz[CCX_NL_MAX_ROWS][CCX_NL_ROW_NODES][3];
} CcxNlBeamInfo;

typedef struct {
  double u[3];        /* m, displacement of the tip point */
  double rotvec[3];   /* rad, the end's rotation vector, world */
  double force[3];    /* N, resultant of the end loads at this time */
  double moment[3];   /* N m, their moment about the deformed tip point, world */
} CcxNlBeamResult;

/* dir/job.inp. 0, or -1 with a message. */
int ccx_nlgeom_beam_write(const char *dir, const char *job, const CcxNlBeamJob *nj, CcxNlBeamInfo *info, char *err,
                          size_t errlen);

/* The result at time point k (0-based) from dir/job.dat. 0, or -1 with a message. */
int ccx_nlgeom_beam_read(const char *dir, const char *job, const CcxNlBeamJob *nj, const CcxNlBeamInfo *info, int k,
                         CcxNlBeamResult *r, char *err, size_t errlen);

/* The section's motion along the beam at time point k (a deck written with rows_field): for each
 * of info->nrow node rows, the least-squares rigid motion of the row (Kabsch) as the rotation
 * vector (rad, world) in rotvec[i] and the displacement (m, world) in u[i] of the point
 * tip - (L - s) ex, the tip point's station on that row (the beam's axis of the other model).
 * 0, or -1 with a message. */
int ccx_nlgeom_beam_read_rows(const char *dir, const char *job, const CcxNlBeamJob *nj, const CcxNlBeamInfo *info,
                              int k, double (*rotvec)[3], double (*u)[3], char *err, size_t errlen);

#endif
