/* export_ccx_ctba.h: a CTBA model on the wheel travel rig as a whole-axle CalculiX job (see
 * ccx_ctba.h), and the rig's KPIs computed from the CalculiX results with the definitions of
 * src/scenario/wheel_travel.c, for `ctbarig export-ccx` and tests/test_ctba_ccx.c. */
#ifndef CTBARIG_OUTPUT_EXPORT_CCX_CTBA_H
#define CTBARIG_OUTPUT_EXPORT_CCX_CTBA_H

#include <stddef.h>

#include "model/model.h"
#include "output/ccx_ctba.h"
#include "output/export_ccx.h"

typedef struct {
  CcxCtbaJob job;
  CcxStation station[CCX_EXPORT_STATIONS];
  ModelTest test;            /* the rig's test: its quasi-static points */
  double step_input[CCX_CTBA_MAX_STEPS]; /* m: the input u of each step (the distinct values
                                            of the points, in the order the path meets them) */
  double design_centre[2][3], design_pivot[2][3]; /* m, world */
  double spin_axis[2][3];    /* unit, outward, world, at the design position */
  double track;              /* m, between the wheel centres */
  int bush_tangent;          /* some bush direction is a table: its tangent at 0 was used */
  int preloaded, gravity;    /* the rig has spring preloads / gravity, which the linear deck
                                leaves out: compare with a run without them (the NLGEOM
                                deck has both) */
  int spring_tangent;        /* a coil spring's law is a table: its tangent at the design length was used */
  double beam_mass;          /* kg, the torsion beam's node bodies in the model (NLGEOM deck:
                                the shell's own weight stands for them) */
} CcxCtbaExport;

/* The model (a CTBA: two wheels with pivot bushes, one coil spring per arm, a torsion beam
 * welded to both arms) with a quasi-static wheel_travel test as a job: linear, or with nlgeom
 * the geometrically nonlinear deck. Dampers carry no force at the settled points and are left
 * out; so are bump stops (the caller checks that they stay out of contact); the linear job also
 * leaves out the springs' preloads and gravity, which the NLGEOM job has (the free lengths, the
 * parts' masses). mesh_size in m. 0, or -1 with a message. */
int export_ccx_ctba_job(const Model *m, double mesh_size, int nlgeom, CcxCtbaExport *x, char *err, size_t errlen);

/* One quasi-static point, the channels of wheel_travel.c (SI: m, rad, N, N m). */
typedef struct {
  double input, z[2], roll, force[2], torque, axial_force[2], toe[2], camber[2];
} CcxCtbaPoint;

/* The KPIs of wheel_travel.c: opposite travel fills the roll ones, parallel the ride ones. */
typedef struct {
  double roll_stiffness;     /* N m/deg: least-squares slope of the roll torque over the roll angle in deg */
  double roll_steer, roll_camber; /* deg/deg */
  double wheel_rate;         /* N/mm */
  double ride_steer, ride_camber; /* deg/mm */
  double axial_force_p2p[2]; /* N, trailing-arm axial force peak to peak, left and right */
} CcxCtbaKpis;

/* Reads a finished run: every point of the rig's path (points[test.points], may be NULL) from
 * the step of its input, and the KPIs over them. 0, or -1 with a message. */
int export_ccx_ctba_result(const CcxCtbaExport *x, const CcxCtbaInfo *info, const char *dat_path, CcxCtbaPoint *points,
                           CcxCtbaKpis *kpi, char *err, size_t errlen);

#endif
