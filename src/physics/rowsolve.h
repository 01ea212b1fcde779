/* rowsolve.h: the forces of the compliant rows of one step, implicit, by one direct solve.
 *
 * The bridge (bullet.cc) describes its multibodies once as trees of bodies (a base, welded
 * links, revolute links) and hands over, every step, the bodies' poses, each tree's
 * generalised velocity u, the external loads and the rows (PhysRow, physics.h). A row with
 * stiffness k and damping c is an implicit spring-damper on its constraint value C:
 *     f = bias - k (C + h dC/dt+) - c dC/dt+,   dC/dt+ = J u+,
 * where u+ is the velocity at the end of the step, M (u+ - u) = h (Q + J^T f) (semi-implicit
 * Euler, as Bullet integrates; Q: the external loads). Eliminating f gives one system in the
 * trees' coordinates,
 *     (M + h J^T diag(h k + c) J) u+ = M u + h Q + h J^T (bias - k C),
 * symmetric positive definite and banded when the trees are ordered along the structure, which
 * rs_create does (reverse Cuthill-McKee on the trees the rows couple); LAPACK's band Cholesky
 * solves it (a past step's factor refined to this step's K while that converges fast, see
 * rowsolve.c), and f follows row by row. The forces go to Bullet as loads, and Bullet integrates
 * with the same mass matrix, so u+ is what the rows assumed, up to the velocity-product terms
 * (gyroscopic, Coriolis and centripetal: quadratic in the rates), which this system leaves out
 * and Bullet keeps. At rest the row
 * force is exactly bias - k C; any stiffness is stable at any step. A row with k = c = 0 is a
 * plain force, bias. A row acts between its group's two bodies (its own body_a and body_b are
 * not read).
 *
 * Coordinates of a tree: a free base's angular velocity and the velocity of its origin
 * (world), then one rate per revolute link (the link's angular velocity about its axis
 * relative to its parent). A fixed base has no coordinates; a tree without any does not move,
 * and rows do not couple through it. Body frames are at the centre of mass. */
#ifndef CTBARIG_ROWSOLVE_H
#define CTBARIG_ROWSOLVE_H

#include "physics/physics.h"

typedef struct {
  int tree;                 /* the tree (multibody) the body belongs to */
  int parent;               /* the body it hangs from, -1 for its tree's base */
  int dof;                  /* coordinate of its revolute joint in the tree, -1: welded or base */
  double axis[3], pivot[3]; /* revolute: the axis (unit) and a point on it, in this body's frame */
  double mass;              /* kg */
  double inertia[3];        /* kg m^2, principal, body axes */
} RsBody;

typedef struct {
  int ndof;      /* coordinates; 0: the tree does not move */
  int free_base; /* 1: the first six coordinates are the base's angular and linear velocity */
} RsTree;

typedef struct RowSolve RowSolve;

/* The solver for these trees and row groups: group g has rows row0[g] .. row0[g + 1] - 1,
 * all between bodies group_body[g][0] (a) and group_body[g][1] (b). NULL if out of memory or
 * a body's parent does not come from its own tree. */
RowSolve *rs_create(int nbody, const RsBody *body, int ntree, const RsTree *tree, int ngroup, const int *row0,
                    const int (*group_body)[2]);
void rs_free(RowSolve *s);

/* One step of length h: the rows' forces f (N or N m, one per row) and every body's load
 * (force N and torque N m at its origin, world), the external load ext plus the rows'.
 * pose: the bodies now; u: the trees' coordinates, tree after tree. With explicit_forces the
 * rows are plain forces at the current velocities (f = bias - k C - c dC/dt), for the bench.
 * 0, or -1 when the system is not positive definite. */
int rs_solve(RowSolve *s, double h, int explicit_forces, const Pose *pose, const double *u, const double (*ext)[6],
             const PhysRow *rows, double *f, double (*load)[6]);

/* Rows with a stiffness or damping in the last solve, and the half bandwidth of its matrix
 * (for logs and benchmarks). */
int rs_rows(const RowSolve *s);
/* The implicit steps so far, the band factorisations among them, and the corrections of the
 * steps that refined a past factor instead (see rs_solve in rowsolve.c). */
void rs_step_counts(const RowSolve *s, long *steps, long *factorisations, long *corrections);
/* 1 (the default): a step solves with a past step's factor by iterative refinement until the
 * residual is at round-off, and factorises only when that contracts too slowly; 0: every step
 * factorises (the direct solve, for checks). */
void rs_set_factor_reuse(RowSolve *s, int reuse);
int rs_bandwidth(const RowSolve *s);
int rs_coordinates(const RowSolve *s);

/* --- statics (statics.c): the same rows at rest, in the same coordinates ------------------- */

/* rotation[j] (one per coordinate, in u's order): 1 for a rotation (rad; its load is a moment,
 * N m), 0 for a translation (m; N). */
void rs_coordinate_kinds(const RowSolve *s, unsigned char *rotation);

/* The static generalised forces at `pose`, in u's order: r = sum_i S_i^T ext_i + sum_rows
 * J^T (bias - k C), the external loads (force N and torque N m at each body's origin, world)
 * and the rows' forces at rest (their damping does no work at rest); zero on every coordinate
 * is a static equilibrium. ref[j] is the largest |contribution| of a single row or of a single
 * body's external load to coordinate j: the scale r[j] is out of balance against; kdiag[j] the
 * rows' stiffness on coordinate j alone, sum k J_j^2 (N/m or N m/rad). */
void rs_static_forces(RowSolve *s, const Pose *pose, const double (*ext)[6], const PhysRow *rows, double *r,
                      double *ref, double *kdiag);

/* The Newton correction dq (u's order) of K dq = r, K the static tangent at `pose` (see
 * statics.c and phys_static_correction); with `fresh`, the last rs_static_forces was at this
 * pose with these rows, and its kinematics and Jacobians are used again. 0, or -1 when K is not
 * positive definite. */
int rs_static_correction(RowSolve *s, const Pose *pose, const PhysRow *rows, const PhysLoad *loads, int nload,
                         int geometric, int fresh, double length, const double *r, double *dq, int *held);

/* The same tangent K (its symmetric part), dense, n x n row major in u's order (n returned):
 * for checks. */
int rs_static_tangent(RowSolve *s, const Pose *pose, const PhysRow *rows, const PhysLoad *loads, int nload,
                      int geometric, int fresh, double *K);

/* dq = K^-1 r with the tangent of the last rs_static_correction (its factor; its coordinates
 * held), for another r: Newton's simplified correction. 0, or -1 without a factor. */
int rs_static_resolve(RowSolve *s, const double *r, double *dq);

#endif
