/* physics.h: the C interface to the Bullet Featherstone world (implemented in bullet.cc).
 *
 * No Bullet type crosses this header. Bodies are integer ids; a body is a Featherstone
 * multibody base (a free 6-DOF body, or a fixed one welded to the ground) or, when welded
 * to another body (phys_weld), a fixed link of that body's multibody, or, when hinged to it
 * (phys_hinge), a link on a revolute joint. Elements do not
 * live here: each step the caller hands over force *rows* (PhysRow), one scalar constraint
 * each, which rowsolve.c solves all at once, implicitly, by a band Cholesky in the
 * multibodies' coordinates; their forces go to Bullet as link loads. A compliant row with
 * stiffness k and damping c is an implicit spring-damper on its constraint value C:
 *     f = -k (C + h dC/dt) - c dC/dt     (dC/dt at the end of the step),
 * so any stiffness is stable. At rest the row force is exactly -k C. */
#ifndef CTBARIG_PHYSICS_H
#define CTBARIG_PHYSICS_H

#include <stddef.h>

#include "util/vec.h"

typedef struct PhysWorld PhysWorld;

/* One scalar constraint row between two bodies. Its rate is
 *   dC/dt = lin . (v_b(point) - v_a(point)) + ang . (w_b - w_a)
 * where v_x(point) is the velocity of the material point of body x at `point` (world). The
 * row's force f (N or N m, see phys_row_forces) acts on body b as f*lin at `point` plus the
 * torque f*ang, and on body a as the opposite. */
typedef struct {
  int body_a, body_b; /* body ids, those of the row's group (phys_add_row_group, which is what
                       * the solve uses); body_a may be fixed */
  double point[3];    /* m, world */
  double lin[3];      /* world direction of the linear part (zero for a pure angular row) */
  double ang[3];      /* world direction of the angular part */
  double C;           /* constraint value now: m or rad */
  double k;           /* stiffness: N/m or N m/rad, >= 0 (a row whose h k + c is not > 0 acts as
                       * the plain force bias - k C) */
  double c;           /* damping: N s/m or N m s/rad, >= 0 */
  double bias;        /* N or N m: a force the row adds, so that
                       *   f = bias - k (C + h dC/dt) - c dC/dt.
                       * A nonlinear element linearised about its current state sets C = 0,
                       * bias = its force now, k and c its tangents. A row with k = c = 0 is
                       * a plain force (bias), applied outside the implicit solve. */
  /* How the row's directions move with its bodies, for the static solve's geometric stiffness
   * (statics.c); `point` always moves with body b. */
  int follows;        /* PHYS_ROW_FIXED (0): lin and ang fixed in the world;
                       * PHYS_ROW_FRAME_A: lin turns with body a, and
                       *   ang = R_A Jinv(theta)^T mix (R_A = frame_q; Jinv the inverse left Jacobian
                       *   of SO(3), util/so3.h: the rows of a relative rotation vector theta);
                       * PHYS_ROW_LINE: lin the unit vector from `from` (a point of body a) to point */
  double from[3];     /* PHYS_ROW_LINE: m, world */
  double frame_q[4];  /* PHYS_ROW_FRAME_A: the rotation of the frame theta is measured in (world) */
  double theta[3];    /* PHYS_ROW_FRAME_A: rad, that frame's axes */
  double mix[3];      /* PHYS_ROW_FRAME_A: ang's combination of Jinv's rows (zero: no angular part) */
} PhysRow;

enum { PHYS_ROW_FIXED = 0, PHYS_ROW_FRAME_A = 1, PHYS_ROW_LINE = 2 };

/* A dead load for the static solve: a force fixed in the world at a point that moves with its
 * body, and a torque fixed in the world (weights, the static load rig's loads). */
typedef struct {
  int body;
  double point[3];  /* m, world, now */
  double force[3];  /* N, world */
  double torque[3]; /* N m, world */
} PhysLoad;

typedef struct {
  double step;      /* s */
  double gravity[3]; /* m/s^2 */
  int explicit_forces; /* 1: rows are applied as explicit forces (addBaseForce), for the bench */
} PhysSettings;

/* Creates an empty world. NULL only if out of memory. */
PhysWorld *phys_create(const PhysSettings *settings);
void phys_destroy(PhysWorld *w);

/* Adds a body with its frame at `pose` (world) and principal inertia in body axes. A fixed
 * body ignores mass and inertia. Returns the body id (0, 1, ...). */
int phys_add_body(PhysWorld *w, double mass, const double inertia[3], const Pose *pose, int fixed);

/* Welds `body` to `to`: it becomes a fixed link of the multibody `to` belongs to, keeping
 * its pose relative to `to` (a welded part). Only before the first row group or step; -1 on
 * a bad id, a second weld of the same body or a loop. A body welded to a fixed one is fixed. */
int phys_weld(PhysWorld *w, int body, int to);

/* Hinges `body` to `to`: a revolute Featherstone joint (a real joint, free about `axis`, world,
 * through `pivot`, world m, as the two bodies stand when built). The same rules as phys_weld;
 * -1 also for a zero axis. */
int phys_hinge(PhysWorld *w, int body, int to, const double pivot[3], const double axis[3]);

/* Declares a group of `nrows` rows between two bodies (a beam element has 6). Returns the
 * group id. All groups must be declared before the first step; a group declared after
 * phys_use_rows ends it (the caller's rows no longer count every group's). */
int phys_add_row_group(PhysWorld *w, int body_a, int body_b, int nrows);

/* Sets the rows of a group for the coming step (copies them; ends phys_use_rows, the other
 * groups keeping the rows the caller's array held). */
void phys_set_rows(PhysWorld *w, int group, const PhysRow *rows);

/* The steps from now on read every group's rows from the caller's `rows` in place, without a
 * copy: nrows of them, group after group in the order the groups were declared (each its
 * nrows), which the caller keeps alive and sets before each step; NULL: the world's own rows
 * again (phys_set_rows). -1 (nothing changed) when nrows is not the groups' total. */
int phys_use_rows(PhysWorld *w, const PhysRow *rows, int nrows);

/* External force and torque (world, N and N m) at the body frame origin for the coming step. */
void phys_set_external(PhysWorld *w, int body, const double force[3], const double torque[3]);

/* Advances one step. Returns 0, or -1 with a message in err (the row system not positive
 * definite, a non-finite force or state). */
int phys_step(PhysWorld *w, char *err, size_t errlen);

void phys_get_pose(PhysWorld *w, int body, Pose *pose);
/* Linear velocity of the body frame origin and angular velocity, world. */
void phys_get_velocity(PhysWorld *w, int body, double v[3], double omega[3]);

/* Forces of a group's rows in the last step (N or N m), nrows of them. */
void phys_row_forces(const PhysWorld *w, int group, double *force);

/* --- statics: the same world at rest ------------------------------------------------------------- */

/* The number of the world's coordinates (its multibodies' degrees of freedom: a free base's
 * rotation and translation, then its joints' angles, multibody after multibody), after every
 * row group has been declared; -1 if the row solver cannot be made. rotation[j] (may be NULL)
 * is 1 for a rotational coordinate (rad, its load N m), 0 for a translation (m, N). */
int phys_coordinates(PhysWorld *w, unsigned char *rotation);

/* The static residual at the current poses (rowsolve.h, rs_static_forces): the generalised
 * forces r of `rows` (all rows, group after group, at rest: bias - k C) and of the external
 * loads ext (force N and torque N m at each body's origin, world; the world's gravity is
 * added), per coordinate the largest single contribution ref and the rows' stiffness on it alone
 * kdiag. phys_coordinates first. */
void phys_static_forces(PhysWorld *w, const PhysRow *rows, const double (*ext)[6], double *r, double *ref,
                        double *kdiag);

/* The Newton correction of the static solve (statics.c): dq (one per coordinate, in their
 * order) with K dq = r, K the static tangent at the current poses of `rows` (at rest) and of
 * `loads`: the rows' sum k J^T J and, with `geometric`, the geometric stiffness of the rows'
 * turning directions, of the dead loads and of the multibodies' own kinematics; r the static
 * forces there (phys_static_forces, called last with the same rows: its kinematics and Jacobians
 * are used again). Coordinates without stiffness (a wheel's spin) are held:
 * their dq is 0 (*held says how many). `length` (m) weighs rotations against translations
 * there. 0, or -1 when K is not positive definite. */
int phys_static_correction(PhysWorld *w, const PhysRow *rows, const PhysLoad *loads, int nload, int geometric,
                           double length, const double *r, double *dq, int *held);

/* That tangent itself (its symmetric part, nothing held), dense: n x n, row major, in the
 * coordinates' order; for checks and linearisations. Returns n, or -1. */
int phys_static_tangent(PhysWorld *w, const PhysRow *rows, const PhysLoad *loads, int nload, int geometric, double *K);

/* dq = K^-1 r with the tangent of the last phys_static_correction (at the poses it was made at)
 * for another r, e.g. the residual after a trial step: Newton's simplified correction. 0, or -1
 * when there is none (a step was taken since). */
int phys_static_resolve(PhysWorld *w, const double *r, double *dq);

/* Moves every multibody by dq (its coordinates, in their order: a free base turned by the
 * rotation vector dq[0..2] (world, about its origin) and moved by dq[3..5], then each joint's
 * angle), through Bullet's own kinematics; the velocities become zero. */
void phys_displace(PhysWorld *w, const double *dq);

/* The multibodies' positions and velocities: the number of doubles, and a copy out and back. */
int phys_state_size(PhysWorld *w);
void phys_save_state(PhysWorld *w, double *state);
void phys_restore_state(PhysWorld *w, const double *state);

/* Rows with a stiffness or damping in the last step's solve, for logs and benchmarks. */
int phys_last_row_count(const PhysWorld *w);
/* The implicit steps so far, the band factorisations among them, and the corrections of the
 * steps that refined a past factor instead (rs_step_counts), for logs and benchmarks. */
void phys_step_counts(const PhysWorld *w, long *steps, long *factorisations, long *corrections);
/* The size of the step's linear system: coordinates and half bandwidth (0 before a step). */
void phys_solve_shape(const PhysWorld *w, int *coordinates, int *bandwidth);

#endif
