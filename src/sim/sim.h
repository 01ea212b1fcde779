/* sim.h: the run state (SimData, the mjData idea) and the staged step.
 *
 * Everything that changes during a run lives in SimData; the Model stays read-only. One
 * step is, top to bottom:
 *   sim_elements   element rows from the current poses   (elements/)
 *   sim_actuate    external loads to the world (it reads the rows in place)   (physics/)
 *   sim_integrate  Bullet step: direct solve + integrate  (physics/)
 *   sim_sense      poses, velocities and row forces back  (physics/)
 * A scenario (src/scenario/) sets SimData.ext and the actuator targets before each step and
 * reads the rest after.
 *
 * Rows come in groups, in this order: one per beam element (6 rows), one per force element
 * (6 for a bush, 1 for a spring, damper or bump stop), one per actuator (1 row). */
#ifndef CTBARIG_SIM_H
#define CTBARIG_SIM_H

#include <stddef.h>

#include "model/model.h"
#include "physics/physics.h"

/* What a force element did in the last step (the member of its type). */
typedef struct {
  BushOut bush;
  SpringOut spring;
  DamperOut damper;
  BumpStopOut bumpstop;
} ForceOut;

/* What a scenario found at one equilibrium point (a quasi-static wheel-travel point, a static
 * load's end), for run.log and summary.json. */
typedef enum { SIM_POINT_DYNAMIC, SIM_POINT_STATIC } SimPointMethod;
typedef struct {
  double input;        /* m: the wheel travel input u (static load: the load factor, -) */
  SimPointMethod method; /* how it was found: dynamic settling, or the static solver */
  int settled;         /* 1: the point passed its equilibrium test */
  long steps;          /* dynamic: steps held at the point */
  int iterations;      /* static: Newton iterations */
  int tangents;        /* static: tangents assembled and factorised (the others reused one kept) */
  double force_residual; /* the equilibrium residual at the point (SimResidual.force) */
  double correction;   /* static: the Newton correction at the point (relative, sim/statics.c) */
  int fallback;        /* 1: the static solver did not converge here (iterations, correction: its
                        * last), and the point was settled dynamically instead */
  int twist_buckled;   /* beam elements past torsional buckling at the point (beam_twist_tangent not
                        * positive: the equilibrium is unstable); such a point is not settled */
  int buckled_element; /* the first of them, a model element index (when twist_buckled > 0) */
} SimPoint;

/* The equilibrium residual of a state (equilibrium.c): how far the bodies are from static
 * balance, whatever their speed. */
typedef struct {
  double force;        /* relative: the largest out-of-balance load against the largest load or
                        * element force (see equilibrium.c) */
  double out_of_balance; /* N: |r_j| / w_j at the worst coordinate j */
  double scale;        /* N: the largest load or element force, max_j ref_j / w_j */
  int coordinate;      /* the worst j, -1 if none */
} SimResidual;

typedef struct {
  double t;            /* s, simulated time */
  long steps;
  PhysWorld *world;
  Pose *pose;          /* nbody: body poses, world */
  double (*vel)[6];    /* nbody: linear (m/s) and angular (rad/s) velocity, world */
  double (*ext)[6];    /* nbody: external force (N) and torque (N m) for the coming step */
  double target[2];    /* m: world height each actuator holds its point at */
  int ngroup;
  int *group;          /* ngroup: physics row group ids */
  int *row0;           /* ngroup + 1: first row of each group in rows (row0[ngroup] = total) */
  PhysRow *rows;       /* rows of the last step */
  double *row_force;   /* their forces (N, N m) */
  ForceOut *fout;      /* nforce */
  long *extrapolated;  /* nforce: steps in which the element's table was extrapolated */
  double diverged_at;  /* m: a body this far from its start means the run has diverged */
  double length;       /* m: the model's size, the largest distance between two bodies at the start
                        * (at least 0.1 m): the arm at which the residual weighs moments as forces */
  /* scratch of the equilibrium residual (equilibrium.c), made at its first use */
  int ncoord;          /* the world's coordinates, 0 until then */
  PhysRow *rest_rows;  /* the rows at rest */
  double (*rest_vel)[6]; /* nbody zeros */
  double *res_r, *res_ref, *res_k; /* ncoord: generalised static forces, largest contributions, stiffness */
  unsigned char *res_rot;  /* ncoord: 1 for a rotational coordinate */
  int npoint, point_cap;
  SimPoint *point;     /* the equilibrium points found so far (sim_add_point) */
  /* scratch of the static solver (statics.c), made with the residual's */
  PhysLoad *loads;     /* nbody + nload + 1 */
  double (*load_ext)[6]; /* nbody: the loads as forces and torques at the origins */
  double *dq, *state;  /* 4 ncoord (the correction, a trial's, the move of this solve and of the
                        * last point's); 2 nstate (two saved states) */
  int nstate;          /* phys_state_size */
  int pred_count;      /* static solver's predictor: consecutive points solved (0..2; 0 none) */
  int pred_point;      /* the last of them (its index in point) */
  double pred_input[2]; /* their inputs: the last, the one before */
  int pred_fresh;      /* 1: a predicted state needs a fresh tangent (the kept one failed there) */
} SimData;

/* The dead loads of a static solve at the poses now: the scenario's weights and loads.
 * Returns how many were written to out (at most m->nbody + m->nload + 1). */
typedef struct {
  int (*fill)(const Model *m, const SimData *d, void *user, PhysLoad *out);
  void *user;
} SimLoads;

/* Group index of beam element e, force element f, actuator a. */
static inline int sim_group_elem(const Model *m, int e) { (void)m; return e; }
static inline int sim_group_force(const Model *m, int f) { return m->nelem + f; }
static inline int sim_group_actuator(const Model *m, int a) { return m->nelem + m->nforce + a; }

/* Fills row0[0 .. ngroup] (first row of each group, then the total) and returns ngroup. */
int sim_layout(const Model *m, int *row0);

/* The model's bodies (ids = body indices), welds and revolute joints into world w: all of the
 * world but its rows. 0, or -1 with err. */
int sim_add_bodies(const Model *m, PhysWorld *w, char *err, size_t errlen);

/* Builds the physics world of the model. NULL with err on failure. */
SimData *sim_create(const Model *m, char *err, size_t errlen);
void sim_free(SimData *d);

/* One step of the model's time step. 0, or -1 with err (solver failure, non-finite or
 * diverged state). */
int sim_step(const Model *m, SimData *d, char *err, size_t errlen);

/* Every row of the model for the given poses and velocities (the first stage of the step,
 * also used to linearise the model): rows[row0[g] ..] per group, fout (may be NULL) per
 * force element. Actuator rows are included when `target` is not NULL. */
void sim_rows(const Model *m, const Pose *pose, const double (*vel)[6], const double *target,
              const int *row0, PhysRow *rows, ForceOut *fout);

/* Force (N, world) and moment (N m, about `about`) that group g exerts on its body b. */
void sim_group_load_on_b(const SimData *d, int g, const double about[3], double force[3], double moment[3]);

/* The fastest free body's linear speed (m/s, returned) and angular speed (rad/s, *angular):
 * what the settle tests look at. */
double sim_max_speed(const Model *m, const SimData *d, double *angular);

/* The rows of every element at rest at `pose` (velocities zero) with the actuators at
 * `target`: the elastic rows (beams, bushes, springs, bump stops, actuators) with their damping
 * c set to zero, and the dampers' rows empty (a damper's force is not elastic). */
void sim_rest_rows(const Model *m, SimData *d, const Pose *pose, const double *target, PhysRow *rows);

/* The equilibrium residual of the state the world holds now (d->pose, after a step or a
 * static solve) under the external loads ext (force N and torque N m at each body's origin,
 * world: weights and loads, as the scenario applies them): see equilibrium.c. The generalised
 * forces themselves are left in d->res_r (d->ncoord of them). 0, or -1 with err. */
int sim_residual(const Model *m, SimData *d, const double (*ext)[6], SimResidual *res, char *err, size_t errlen);

/* The static equilibrium nearest the state the world holds now, by Newton's method
 * (statics.c), under `loads` and the actuators at d->target: 1 converged (the state is the
 * equilibrium: poses, rows and row forces at rest, velocities zero), 0 not converged (the
 * state is back where it started), -1 error. The iterations, residual and correction go to p. */
int sim_static_solve(const Model *m, SimData *d, const SimLoads *loads, SimPoint *p, char *err, size_t errlen);

/* 1 when no beam element is past torsional buckling at `pose` (beam_twist_tangent not
 * positive: an unstable equilibrium), else 0; their count and the first go to p->twist_buckled
 * and p->buckled_element (-1: none). sim_static_solve's converged points ask, and a scenario
 * that settles a point in time must too (such a point is not settled). */
int sim_point_stable(const Model *m, const Pose *pose, SimPoint *p);

/* The scratch of the residual and the static solver, once: 0, or -1 with err. */
int sim_statics_prepare(const Model *m, SimData *d, char *err, size_t errlen);

/* A new, zeroed point at the end of d->point; NULL if out of memory. */
SimPoint *sim_add_point(SimData *d);

/* World position of point id p now. */
void sim_point(const Model *m, const SimData *d, int p, double out[3]);

#endif
