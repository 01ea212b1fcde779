/* ccx_ctba.h: the whole twist-beam axle as a CalculiX (ccx 2.20) deck, for the K&C wheel
 * travel cross-check. Plain geometry in, plain numbers out: no dependency on the model layer
 * (export_ccx_ctba.c maps a Model onto it).
 *
 * What the deck holds (SI units; the recipes and their pitfalls: ccx_ctba.c):
 *   - the torsion beam as the S8R shell model of ccx.h (ccx_write_shell_beam), both ends made
 *     rigid by spiders of stiff B32 spokes to hub nodes on the beam axis;
 *   - per side one *RIGID BODY (trailing arm, knuckle and spring seat are one rigid part):
 *     plain member nodes (the pivot, the spring seat) plus the beam hub, tied in through a "hub cross" of three stiff B31 beams to member nodes; its
 *     REF NODE at the wheel centre, its ROT NODE carrying the rotation vector;
 *   - the pivot bush: six SPRING2 in the bush frame (*ORIENTATION), three from the pivot node
 *     and three from the ROT NODE (rotations) to fixed ground nodes;
 *   - the coil spring: one SPRING2 along its design axis (an *ORIENTATION whose x is the
 *     axis), its stiffness at the design length;
 *   - the actuator: a stiff T3D2 truss from a driver node 1 m below the wheel centre to the
 *     REF NODE; the driver's x, y are fixed and its z is the travel, so the wheel centre is
 *     held in z only; with a tyre (side.support_k) the truss is the tyre's vertical spring in
 *     series with the rig's actuator instead (the rig's tyre: a bush at the wheel centre to a
 *     pad body the pad holds in z only, so only its vertical rate carries a load);
 *   - one linear *STEP per travel value (values are totals; step k ends at time k);
 *   - a static-load case (a K&C rig's loads, the pads at the design height): the loads at
 *     their points, each a member node of its arm's rigid body carrying a dead *CLOAD force,
 *     a moment on the ROT NODE; they act from step load_step on.
 * That deck is LINEAR (small displacements): preloads and gravity change nothing in it but
 * constant offsets, so it has neither; compare it with a rig run without them, at a small
 * travel amplitude. (NLGEOM with these recipes does not converge in ccx 2.20: ccx_ctba.c.)
 * With job.nlgeom the deck is geometrically nonlinear instead, with preload and gravity and
 * other recipes that converge (no beams, no rigid bodies: ccx_ctba.c, "the NLGEOM deck"); a
 * static-load case's points are tied into the arms' truss lattices there, its moments couples
 * of dead forces on the bush's lever nodes. */
#ifndef CTBARIG_OUTPUT_CCX_CTBA_H
#define CTBARIG_OUTPUT_CCX_CTBA_H

#include <stddef.h>
#include <stdio.h>

#include "ccx/ccx.h"

#define CCX_CTBA_MAX_STEPS 128
#define CCX_CTBA_ACTUATOR_LENGTH 1.0 /* m, driver below the wheel centre */
#define CCX_CTBA_ACTUATOR_K 1e12     /* N/m, axial stiffness of the actuator truss */
#define CCX_CTBA_MAX_MASSES 8        /* point masses per arm (NLGEOM deck, gravity) */
#define CCX_CTBA_LEVER 0.5           /* m, NLGEOM deck: the bush's lever arms (see ccx_ctba.c) */
#define CCX_CTBA_MAX_LOADS 8         /* loads of a static-load case */

typedef struct {
  double pivot[3];               /* m, world: the pivot bush's centre (on the arm) */
  double wheel_centre[3];        /* m: the REF NODE, where the actuator holds the height */
  double seat[3], spring_top[3]; /* m: the coil spring's ends on the arm and on the ground */
  double bush_axes[3][3];        /* rows: the bush frame's x, y, z in world axes (orthonormal) */
  double bush_k[6];              /* N/m along x, y, z; N m/rad about x, y, z of the bush frame; >= 0 */
  double spring_k;               /* N/m, the coil spring's stiffness at the design length, > 0 */
  double support_k;              /* N/m, the actuator truss's axial stiffness: 0 for a rigid one
                                    (CCX_CTBA_ACTUATOR_K), a tyre's vertical rate in series with
                                    the rig's actuator otherwise (linear deck only) */
  /* NLGEOM deck only: */
  double spring_free_length;     /* m, the coil spring's length at zero force (> 0); its
                                    preload is k (free length - design length) */
  int nmass;                     /* point masses carried by this arm (gravity), 0 .. CCX_CTBA_MAX_MASSES */
  double mass_at[CCX_CTBA_MAX_MASSES][3]; /* m, world, design */
  double mass[CCX_CTBA_MAX_MASSES];       /* kg */
} CcxCtbaSide;

/* A load of a static-load case on one arm's rigid part (world axes, dead: its direction fixed). */
typedef struct {
  int side;                      /* the arm (0 left, 1 right) whose rigid part carries it */
  double at[3];                  /* m, world, design: its point */
  double force[3];               /* N */
  double moment[3];              /* N m */
} CcxCtbaLoad;

typedef struct {
  CcxBeamJob beam;               /* the torsion beam (stations, frame, material, mesh size);
                                    beam.hub is the axis point of its s = L end; force,
                                    moment and nmodes are not used */
  double beam_start[3];          /* m: the axis point of its s = 0 end */
  int start_side;                /* the side (0 or 1) whose arm the s = 0 end is welded to */
  CcxCtbaSide side[2];           /* 0 left, 1 right */
  int nstep;                     /* 1 .. CCX_CTBA_MAX_STEPS */
  double travel[CCX_CTBA_MAX_STEPS][2]; /* m: the heights of the drivers (the wheel centres'
                                           change of z) in each step, left and right */
  int nlgeom;                    /* 1: the geometrically nonlinear deck (ccx_ctba.c): arms as
                                    lattices of stiff trusses instead of rigid bodies, the bush's
                                    rotations on lever arms, the coil spring a line spring from
                                    its free length (its preload), gravity on the arms' point
                                    masses and the shell, wheel centres held in z by stiff z
                                    springs from driven nodes; 0: the linear deck described above */
  double gravity[3];             /* m/s^2, world (NLGEOM deck only) */
  int nload;                     /* 0 .. CCX_CTBA_MAX_LOADS: the loads of a static-load case ... */
  CcxCtbaLoad load[CCX_CTBA_MAX_LOADS];
  int load_step;                 /* ... which act from this step (0-based) on, totals */
} CcxCtbaJob;

typedef struct {
  CcxShellParts shell;
  int nodes, elements;           /* totals of the deck */
  int ref[2], rot[2], pivot[2];  /* node ids per side */
  int driver[2], bush_ground[2], bush_rot_ground[2], spring_ground[2];
  int nlgeom;                    /* the deck is the NLGEOM one: then rot[], bush_rot_ground[] are 0,
                                    and the arm's rotation comes from ... */
  int lever[2][6];               /* ... the lever nodes at pivot + a e_i, pivot - a e_i (i = 0, 1, 2) */
  double lever_axis[2][3][3];    /* the e_i: the bush axes (world) */
  double lever_arm;              /* m, a */
  int nload;                     /* the job's loads, ... */
  int load_node[CCX_CTBA_MAX_LOADS]; /* ... the node at each one's point (printed as set NLOAD) */
} CcxCtbaInfo;

/* Writes the deck; the same job always gives the same bytes. info may be NULL. 0, or -1 with
 * a message. */
int ccx_write_ctba(FILE *f, const CcxCtbaJob *job, CcxCtbaInfo *info, char *err, size_t errlen);

/* ccx_write_ctba into dir/job.inp. */
int ccx_write_ctba_file(const char *dir, const char *name, const CcxCtbaJob *job, CcxCtbaInfo *info, char *err,
                        size_t errlen);

/* What one step gives (world axes, SI). */
typedef struct {
  double actuator_force[2];      /* N, upward on the wheel centre (the driver's reaction, z) */
  double wheel_centre_u[2][3];   /* m, displacement of the wheel centre */
  double rotation[2][3];         /* rad, rotation vector of the rigid arm */
  double pivot_u[2][3];          /* m, displacement of the pivot point on the arm */
  double bush_force[2][3];       /* N, the pivot bush's force on the arm */
  double bush_moment[2][3];      /* N m, ... and its moment (about the rotation-vector dofs) */
  double spring_force[2][3];     /* N, the coil spring's force on the seat */
  double load_u[CCX_CTBA_MAX_LOADS][3]; /* m, displacement of each load's point (job.nload) */
} CcxCtbaStep;

/* Step `step` (0-based) from a finished run's .dat. 0, or -1 with a message. */
int ccx_read_ctba_step(const char *dat_path, const CcxCtbaInfo *info, int step, CcxCtbaStep *out, char *err,
                       size_t errlen);

#endif
