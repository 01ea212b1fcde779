/* step.c: SimData and the staged step (see sim.h). */
#include "sim/sim.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

SimData *sim_create(const Model *m, char *err, size_t errlen) {
  SimData *d = calloc(1, sizeof *d);
  if (!d) goto oom;
  PhysSettings ps;
  memset(&ps, 0, sizeof ps);
  ps.step = m->test.step;
  v3_copy(ps.gravity, m->test.gravity);
  ps.explicit_forces = m->test.solver == SOLVER_EXPLICIT;
  d->world = phys_create(&ps);
  d->pose = calloc((size_t)m->nbody, sizeof *d->pose);
  d->vel = calloc((size_t)m->nbody, sizeof *d->vel);
  d->ext = calloc((size_t)m->nbody, sizeof *d->ext);
  d->group = calloc((size_t)m->nelem + 1, sizeof *d->group);
  d->rows = calloc(6 * (size_t)m->nelem + 1, sizeof *d->rows);
  d->row_force = calloc(6 * (size_t)m->nelem + 1, sizeof *d->row_force);
  if (!d->world || !d->pose || !d->vel || !d->ext || !d->group || !d->rows || !d->row_force) goto oom;
  for (int i = 0; i < m->nbody; i++) {
    const ModelBody *b = &m->body[i];
    int id = phys_add_body(d->world, b->mass, b->inertia, &b->pose0, b->fixed);
    if (id != i) goto oom;
    d->pose[i] = b->pose0;
  }
  for (int e = 0; e < m->nelem; e++)
    d->group[e] = phys_add_row_group(d->world, m->elem[e].body_a, m->elem[e].body_b, 6);
  double extent = 0.1;
  for (int i = 0; i < m->nbody; i++)
    for (int j = 0; j < i; j++) extent = fmax(extent, v3_dist(m->body[i].pose0.p, m->body[j].pose0.p));
  d->diverged_at = 100.0 * extent;
  return d;
oom:
  snprintf(err, errlen, "out of memory building the physics world");
  sim_free(d);
  return NULL;
}

void sim_free(SimData *d) {
  if (!d) return;
  phys_destroy(d->world);
  free(d->pose);
  free(d->vel);
  free(d->ext);
  free(d->group);
  free(d->rows);
  free(d->row_force);
  free(d);
}

/* Stage 1: every element's rows from the current poses. */
static void sim_elements(const Model *m, SimData *d) {
  for (int e = 0; e < m->nelem; e++) {
    const BeamElement *el = &m->elem[e];
    beam_rows(el, &d->pose[el->body_a], &d->pose[el->body_b], &d->rows[6 * e]);
  }
}

/* Stage 2: rows and external loads into the world. */
static void sim_actuate(const Model *m, SimData *d) {
  for (int e = 0; e < m->nelem; e++) phys_set_rows(d->world, d->group[e], &d->rows[6 * e]);
  for (int i = 0; i < m->nbody; i++) phys_set_external(d->world, i, d->ext[i], d->ext[i] + 3);
}

/* Stage 3: one Bullet step. */
static int sim_integrate(const Model *m, SimData *d, char *err, size_t errlen) {
  if (phys_step(d->world, err, errlen)) return -1;
  d->t = (double)(++d->steps) * m->test.step; /* no drift from summing h */
  return 0;
}

/* Stage 4: state and row forces back from the world; a body far from the model has
 * diverged (Bullet keeps such states finite, so the finiteness test alone misses it). */
static int sim_sense(const Model *m, SimData *d, char *err, size_t errlen) {
  for (int i = 0; i < m->nbody; i++) {
    phys_get_pose(d->world, i, &d->pose[i]);
    phys_get_velocity(d->world, i, d->vel[i], d->vel[i] + 3);
    const double moved = v3_dist(d->pose[i].p, m->body[i].pose0.p);
    if (!(moved < d->diverged_at)) {
      snprintf(err, errlen, "the simulation diverged at t = %.6g s: %s moved %.3g m (step too large?)",
               d->t, m->body[i].name, moved);
      return -1;
    }
  }
  for (int e = 0; e < m->nelem; e++) phys_row_forces(d->world, d->group[e], &d->row_force[6 * e]);
  return 0;
}

int sim_step(const Model *m, SimData *d, char *err, size_t errlen) {
  sim_elements(m, d);
  sim_actuate(m, d);
  if (sim_integrate(m, d, err, errlen)) return -1;
  return sim_sense(m, d, err, errlen);
}

void sim_element_load_on(const Model *m, const SimData *d, int e, int body, double force[3],
                         double moment[3]) {
  beam_end_load(&d->rows[6 * e], &d->row_force[6 * e], d->pose[body].p, force, moment);
  if (body != m->elem[e].body_b) {
    v3_scale(force, force, -1.0);
    v3_scale(moment, moment, -1.0);
  }
}
