/* sim.h: the run state (SimData, the mjData idea) and the staged step.
 *
 * Everything that changes during a run lives in SimData; the Model stays read-only. One
 * step is, top to bottom:
 *   sim_elements   element rows from the current poses   (elements/)
 *   sim_actuate    rows and external loads to the world   (physics/)
 *   sim_integrate  Bullet step: direct solve + integrate  (physics/)
 *   sim_sense      poses, velocities and row forces back  (physics/)
 * A scenario (src/scenario/) sets SimData.ext before each step and reads the rest after. */
#ifndef CTBARIG_SIM_H
#define CTBARIG_SIM_H

#include <stddef.h>

#include "model/model.h"
#include "physics/physics.h"

typedef struct {
  double t;            /* s, simulated time */
  long steps;
  PhysWorld *world;
  Pose *pose;          /* nbody: body poses, world */
  double (*vel)[6];    /* nbody: linear (m/s) and angular (rad/s) velocity, world */
  double (*ext)[6];    /* nbody: external force (N) and torque (N m) for the coming step */
  int *group;          /* nelem: physics row group of each element */
  PhysRow *rows;       /* 6 * nelem: element rows of the last step */
  double *row_force;   /* 6 * nelem: row forces of the last step (N, N m) */
  double diverged_at;  /* m: a body this far from its start means the run has diverged */
} SimData;

/* Builds the physics world of the model. NULL with err on failure. */
SimData *sim_create(const Model *m, char *err, size_t errlen);
void sim_free(SimData *d);

/* One step of the model's time step. 0, or -1 with err (solver failure, non-finite or
 * diverged state). */
int sim_step(const Model *m, SimData *d, char *err, size_t errlen);

/* Force and moment (about the body origin) that element e exerts on body `body`
 * (one of its two ends), world, from the last step. */
void sim_element_load_on(const Model *m, const SimData *d, int e, int body, double force[3],
                         double moment[3]);

#endif
