/* step.c: SimData and the staged step (see sim.h). */
#include "sim/sim.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int group_rows(const Model *m, int g) {
  if (g < m->nelem) return 6;
  if (g < m->nelem + m->nforce) return model_force_rows(&m->force[g - m->nelem]);
  return 1;
}

static void group_bodies(const Model *m, int g, int *a, int *b) {
  if (g < m->nelem) {
    *a = m->elem[g].body_a, *b = m->elem[g].body_b;
  } else if (g < m->nelem + m->nforce) {
    *a = m->force[g - m->nelem].body_a, *b = m->force[g - m->nelem].body_b;
  } else { /* an actuator: the ground (any fixed body) against its point's body */
    const ModelActuator *act = &m->actuator[g - m->nelem - m->nforce];
    *b = m->point[act->point].body;
    *a = -1; /* none: sim_create refuses the model */
    for (int i = 0; i < m->nbody; i++)
      if (m->body[i].fixed && m->body[i].weld < 0) {
        *a = i;
        break;
      }
  }
}

int sim_layout(const Model *m, int *row0) {
  const int n = m->nelem + m->nforce + m->nactuator;
  row0[0] = 0;
  for (int g = 0; g < n; g++) row0[g + 1] = row0[g] + group_rows(m, g);
  return n;
}

int sim_add_bodies(const Model *m, PhysWorld *w, char *err, size_t errlen) {
  for (int i = 0; i < m->nbody; i++) {
    const ModelBody *b = &m->body[i];
    if (phys_add_body(w, b->mass, b->inertia, &b->pose0, b->fixed) != i) {
      snprintf(err, errlen, "out of memory building the physics world");
      return -1;
    }
  }
  for (int i = 0; i < m->nbody; i++) {
    const ModelBody *b = &m->body[i];
    if (b->weld >= 0 &&
        (b->hinge ? phys_hinge(w, i, b->weld, b->hinge_pivot, b->hinge_axis) : phys_weld(w, i, b->weld))) {
      snprintf(err, errlen, "cannot weld %s to %s", b->name, m->body[b->weld].name);
      return -1;
    }
  }
  return 0;
}

SimData *sim_create(const Model *m, char *err, size_t errlen) {
  SimData *d = calloc(1, sizeof *d);
  if (!d) goto oom;
  PhysSettings ps;
  memset(&ps, 0, sizeof ps);
  ps.step = m->test.step;
  /* no world gravity: the scenarios apply the weights as external loads (SimData.ext), so
   * that equilibrium checks and reactions see them once */
  ps.explicit_forces = m->test.solver == SOLVER_EXPLICIT;
  d->world = phys_create(&ps);
  d->ngroup = m->nelem + m->nforce + m->nactuator;
  d->pose = calloc((size_t)m->nbody, sizeof *d->pose);
  d->vel = calloc((size_t)m->nbody, sizeof *d->vel);
  d->ext = calloc((size_t)m->nbody, sizeof *d->ext);
  d->group = calloc((size_t)d->ngroup + 1, sizeof *d->group);
  d->row0 = calloc((size_t)d->ngroup + 1, sizeof *d->row0);
  d->fout = calloc((size_t)m->nforce + 1, sizeof *d->fout);
  d->extrapolated = calloc((size_t)m->nforce + 1, sizeof *d->extrapolated);
  if (!d->world || !d->pose || !d->vel || !d->ext || !d->group || !d->row0 || !d->fout || !d->extrapolated) goto oom;
  sim_layout(m, d->row0);
  d->rows = calloc((size_t)d->row0[d->ngroup] + 1, sizeof *d->rows);
  d->row_force = calloc((size_t)d->row0[d->ngroup] + 1, sizeof *d->row_force);
  if (!d->rows || !d->row_force) goto oom;
  for (int i = 0; i < m->nbody; i++) d->pose[i] = m->body[i].pose0;
  if (sim_add_bodies(m, d->world, err, errlen)) {
    sim_free(d);
    return NULL;
  }
  for (int g = 0; g < d->ngroup; g++) {
    int a, b;
    group_bodies(m, g, &a, &b);
    if (a < 0) {
      snprintf(err, errlen, "the actuators need a fixed body to push from, and the model has none");
      sim_free(d);
      return NULL;
    }
    d->group[g] = phys_add_row_group(d->world, a, b, group_rows(m, g));
  }
  /* the world reads d->rows in place (sim_actuate): its groups are ours, in our order */
  for (int g = 0; g < d->ngroup; g++)
    if (d->group[g] != g) {
      snprintf(err, errlen, "the physics world numbered row group %d as %d", g, d->group[g]);
      sim_free(d);
      return NULL;
    }
  if (phys_use_rows(d->world, d->rows, d->row0[d->ngroup])) {
    snprintf(err, errlen, "the physics world has other rows than the model's %d", d->row0[d->ngroup]);
    sim_free(d);
    return NULL;
  }
  for (int a = 0; a < m->nactuator; a++) d->target[a] = m->point[m->actuator[a].point].world0[2];
  double extent = 0.1;
  for (int i = 0; i < m->nbody; i++)
    for (int j = 0; j < i; j++) extent = fmax(extent, v3_dist(m->body[i].pose0.p, m->body[j].pose0.p));
  d->diverged_at = 100.0 * extent;
  d->length = extent;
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
  free(d->row0);
  free(d->rows);
  free(d->row_force);
  free(d->fout);
  free(d->extrapolated);
  free(d->rest_rows);
  free(d->rest_vel);
  free(d->res_r);
  free(d->res_ref);
  free(d->res_rot);
  free(d->res_k);
  free(d->point);
  free(d->loads);
  free(d->load_ext);
  free(d->dq);
  free(d->state);
  free(d);
}

static void actuator_row(const Model *m, int a, const Pose *pose, double target, PhysRow *r) {
  const ModelActuator *act = &m->actuator[a];
  const ModelPoint *p = &m->point[act->point];
  int ga, gb;
  group_bodies(m, sim_group_actuator(m, a), &ga, &gb);
  memset(r, 0, sizeof *r);
  r->body_a = ga;
  r->body_b = gb;
  pose_apply(r->point, &pose[p->body], p->p);
  r->lin[2] = 1.0;
  r->C = r->point[2] - target;
  r->k = act->k;
}

void sim_rows(const Model *m, const Pose *pose, const double (*vel)[6], const double *target,
              const int *row0, PhysRow *rows, ForceOut *fout) {
  for (int e = 0; e < m->nelem; e++) {
    const BeamElement *el = &m->elem[e];
    beam_rows(el, &pose[el->body_a], &pose[el->body_b], &rows[row0[sim_group_elem(m, e)]]);
  }
  for (int f = 0; f < m->nforce; f++) {
    const ModelForce *mf = &m->force[f];
    const int a = mf->body_a, b = mf->body_b;
    PhysRow *r = &rows[row0[sim_group_force(m, f)]];
    ForceOut tmp, *o = fout ? &fout[f] : &tmp;
    switch (mf->type) {
      case FORCE_BUSH:
        bush_rows(&mf->bush, &pose[a], &pose[b], r, &o->bush);
        break;
      case FORCE_SPRING:
        spring_row(&mf->spring, &pose[a], &pose[b], vel[a], vel[b], r, &o->spring);
        break;
      case FORCE_DAMPER:
        damper_row(&mf->damper, &pose[a], &pose[b], vel[a], vel[b], r, &o->damper);
        break;
      case FORCE_BUMPSTOP:
        bumpstop_row(&mf->bumpstop, &pose[a], &pose[b], vel[a], vel[b], r, &o->bumpstop);
        break;
    }
  }
  if (target)
    for (int a = 0; a < m->nactuator; a++)
      actuator_row(m, a, pose, target[a], &rows[row0[sim_group_actuator(m, a)]]);
}

static int extrapolated(const ModelForce *f, const ForceOut *o) {
  switch (f->type) {
    case FORCE_BUSH: return o->bush.extrapolated;
    case FORCE_SPRING: return o->spring.extrapolated;
    case FORCE_DAMPER: return o->damper.extrapolated;
    case FORCE_BUMPSTOP: return o->bumpstop.extrapolated;
  }
  return 0;
}

/* Stage 1: every element's rows from the current poses (and which tables ran out). */
static void sim_elements(const Model *m, SimData *d) {
  sim_rows(m, d->pose, (const double(*)[6])d->vel, d->target, d->row0, d->rows, d->fout);
  for (int f = 0; f < m->nforce; f++) d->extrapolated[f] += extrapolated(&m->force[f], &d->fout[f]);
}

/* Stage 2: the external loads into the world; it reads the rows from d->rows in place
 * (phys_use_rows, sim_create). */
static void sim_actuate(const Model *m, SimData *d) {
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
  for (int g = 0; g < d->ngroup; g++) phys_row_forces(d->world, d->group[g], &d->row_force[d->row0[g]]);
  return 0;
}

int sim_step(const Model *m, SimData *d, char *err, size_t errlen) {
  sim_elements(m, d);
  sim_actuate(m, d);
  if (sim_integrate(m, d, err, errlen)) return -1;
  return sim_sense(m, d, err, errlen);
}

void sim_group_load_on_b(const SimData *d, int g, const double about[3], double force[3], double moment[3]) {
  v3_set(force, 0, 0, 0);
  v3_set(moment, 0, 0, 0);
  for (int i = d->row0[g]; i < d->row0[g + 1]; i++) {
    const PhysRow *r = &d->rows[i];
    double f[3], arm[3], rf[3];
    v3_scale(f, r->lin, d->row_force[i]);
    v3_add(force, force, f);
    v3_sub(arm, r->point, about);
    v3_cross(rf, arm, f);
    v3_add(moment, moment, rf);
    v3_axpy(moment, d->row_force[i], r->ang);
  }
}

void sim_point(const Model *m, const SimData *d, int p, double out[3]) {
  pose_apply(out, &d->pose[m->point[p].body], m->point[p].p);
}

double sim_max_speed(const Model *m, const SimData *d, double *angular) {
  double v = 0.0;
  *angular = 0.0;
  for (int i = 0; i < m->nbody; i++)
    if (!m->body[model_root(m, i)].fixed) {
      v = fmax(v, v3_norm(d->vel[i]));
      *angular = fmax(*angular, v3_norm(d->vel[i] + 3));
    }
  return v;
}
