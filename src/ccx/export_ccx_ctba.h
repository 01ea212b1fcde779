/* export_ccx_ctba.h: a CTBA model on the wheel travel rig or on the K&C rig's pads under a
 * static load as a whole-axle CalculiX job (see ccx_ctba.h), and the rig's KPIs (wheel travel,
 * with the definitions of src/scenario/wheel_travel.c) or its state against the design
 * position (static load: toe, camber, the loaded point's displacement), computed from the
 * CalculiX results and from the rig's own channels alike, for `ctbarig export-ccx` and
 * tests/test_ctba_ccx*.c. */
#ifndef CTBARIG_OUTPUT_EXPORT_CCX_CTBA_H
#define CTBARIG_OUTPUT_EXPORT_CCX_CTBA_H

#include <stddef.h>

#include "channels/channels.h"
#include "model/model.h"
#include "ccx/ccx_ctba.h"
#include "ccx/export_ccx.h"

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
  int tyres;                 /* the wheels stand on tyres: the actuator trusses are their vertical
                                rates in series with the rig's actuators (job.side[].support_k) */
  int static_load;           /* the rig's test is static_load: one step, the pads at the design
                                height, the rig's loads at their points (job.load) */
} CcxCtbaExport;

/* The model (a CTBA, with or without tyres (linear deck only): two wheels with pivot bushes, one coil spring per arm, a
 * torsion beam welded to both arms) with a quasi-static wheel_travel test, or a static_load
 * test on the pads (loads on the arms' parts, none turning a wheel on its bearing), as a job:
 * linear, or with nlgeom the geometrically nonlinear deck. Dampers carry no force at the settled points and are left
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

/* A static_load rig's settled state against the design position (SI: m, rad, N), the same
 * quantities from CalculiX and from the rig's channels. */
typedef struct {
  double toe[2], camber[2];  /* rad: the change of toe and camber from the design, left, right */
  double centre_x[2], centre_z[2]; /* m: the wheel centres' change of x and of z (held by the pads) */
  double track_change;       /* m: the change of y_L - y_R */
  double actuator_force[2];  /* N: the pads' vertical force on the wheels, upward */
  double probe_u[3];         /* m: displacement of the first load's point (static_load.c's tip_d*) */
  double probe_rot[3];       /* rad: rotation vector of its body (the arm's, tip_r*) */
  double probe_along;        /* m along the first load's force, or rad about its moment when it is a
                                pure moment (the rig's KPI tip_displacement_mm, twist_angle_deg) */
} CcxCtbaStatic;

/* The static-load job's step from a finished run's .dat. 0, or -1 with a message. */
int export_ccx_ctba_static_result(const CcxCtbaExport *x, const CcxCtbaInfo *info, const char *dat_path,
                                  CcxCtbaStatic *out, char *err, size_t errlen);

/* The same from the rig's own run (its channels, SI): the last row, the settled state; toe and
 * camber less their design values (the channels give them absolute), the rest already from the
 * design position. 0, or -1 with a message (a channel missing). */
int export_ccx_ctba_static_of_run(const CcxCtbaExport *x, const Channels *ch, CcxCtbaStatic *out, char *err,
                                  size_t errlen);

#endif
