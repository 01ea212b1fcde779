/* compliance.c: the 12 x 12 wheel-centre compliance matrix of the linearised model.
 *
 * Generalised coordinates: per free multibody (a body that is not welded, and not fixed),
 * a translation and a rotation in its body axes; welded bodies move with their root. The
 * static force of every element row is f = bias - k C (velocities zero), so the generalised
 * forces Q(q) follow from the same sim_rows() the simulation steps with, and K = -dQ/dq by
 * central differences includes the geometric stiffness of preloaded springs and of the
 * deformed beam. The actuators are left out: the wheel centres are free, held only by the
 * axle's own elements, but the loads they carried stay on as dead loads (vertical, at the
 * wheel centres), like gravity (at each body's centre of mass): a constant force at a point
 * that turns with its body adds second-order work, and without it K would not be the
 * tangent of the state the rig held (with a 3 kN spring preload the roll rate came out 1.4 %
 * stiffer than the rig's small-amplitude fit). Unit loads at the wheel centres give the columns of G, and
 * C = G^T K^-1 G. Roll rate from it (src/README.md): K_roll = T^2 / (C33 - C39 - C93 + C99).
 *
 * The rig reports scenario_wheel_compliance_tangent: the same model, the same dead loads, with K
 * the static solver's analytic tangent (physics/statics.c) in the multibodies' own coordinates,
 * one band factorisation for the twelve columns instead of 2 n evaluations of the rows. The
 * differences' version stays as its independent check (tests/test_statics.c: 1e-9 apart). */
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "scenario/scenario.h"

#define FD_STEP 1e-7 /* m and rad */

typedef struct {
  const Model *m;
  const Pose *pose0;
  const double *wheel_load; /* N, upward, at the wheel centres */
  int n;          /* coordinates */
  int *dof;       /* nbody: first coordinate of the body's root, -1 when fixed */
  int *row0, ngroup, nrows;
  PhysRow *rows;
  Pose *pose;     /* scratch */
  double (*vel)[6];
} Lin;

/* Poses with the coordinates q applied: roots perturbed, welded bodies carried along. */
static void apply(Lin *L, const double *q) {
  const Model *m = L->m;
  for (int i = 0; i < m->nbody; i++) {
    const int r = model_root(m, i);
    if (L->dof[i] < 0 || !q) {
      L->pose[i] = L->pose0[i];
      continue;
    }
    const Pose moved = pose_perturbed(&L->pose0[r], q + L->dof[i]);
    if (r == i) {
      L->pose[i] = moved;
      continue;
    }
    Pose rinv, rel; /* the body in its root's frame, then in the moved root */
    q_conj(rinv.q, L->pose0[r].q);
    double d[3];
    v3_scale(d, L->pose0[r].p, -1.0);
    q_rotate(rinv.p, rinv.q, d);
    pose_mul(&rel, &rinv, &L->pose0[i]);
    pose_mul(&L->pose[i], &moved, &rel);
  }
}

/* Adds a world force at `point` and a torque on body b to the generalised forces. */
static void add_load(const Lin *L, double *Q, int b, const double point[3], const double F[3], const double T[3]) {
  const int k = L->dof[b];
  if (k < 0) return;
  const Pose *R = &L->pose[model_root(L->m, b)];
  double arm[3], tau[3], local[3];
  v3_sub(arm, point, R->p);
  v3_cross(tau, arm, F);
  v3_add(tau, tau, T);
  q_rotate_inv(local, R->q, F);
  for (int j = 0; j < 3; j++) Q[k + j] += local[j];
  q_rotate_inv(local, R->q, tau);
  for (int j = 0; j < 3; j++) Q[k + 3 + j] += local[j];
}

/* Generalised static forces of all element rows (no actuators) and the dead loads at q. */
static void forces(Lin *L, const double *q, double *Q) {
  apply(L, q);
  sim_rows(L->m, L->pose, (const double(*)[6])L->vel, NULL, L->row0, L->rows, NULL);
  memset(Q, 0, (size_t)L->n * sizeof *Q);
  const double zero[3] = {0, 0, 0};
  for (int i = 0; i < L->m->nbody; i++) {
    double W[3];
    v3_scale(W, L->m->test.gravity, L->m->body[i].mass);
    add_load(L, Q, i, L->pose[i].p, W, zero);
  }
  for (int w = 0; w < 2; w++) {
    const ModelPoint *p = &L->m->point[L->m->wheel[w].centre];
    double at[3];
    const double F[3] = {0, 0, L->wheel_load[w]};
    pose_apply(at, &L->pose[p->body], p->p);
    add_load(L, Q, p->body, at, F, zero);
  }
  const int last = L->row0[L->m->nelem + L->m->nforce];
  for (int i = 0; i < last; i++) {
    const PhysRow *r = &L->rows[i];
    const double f = r->bias - r->k * r->C;
    double F[3], T[3], mF[3], mT[3];
    v3_scale(F, r->lin, f);
    v3_scale(T, r->ang, f);
    v3_scale(mF, F, -1.0);
    v3_scale(mT, T, -1.0);
    add_load(L, Q, r->body_b, r->point, F, T);
    add_load(L, Q, r->body_a, r->point, mF, mT);
  }
}

int scenario_wheel_compliance(const Model *m, const Pose *pose, const double wheel_load[2], double C[12][12],
                              char *err, size_t errlen) {
  if (m->nwheel != 2) {
    snprintf(err, errlen, "the compliance matrix needs two wheels");
    return -1;
  }
  err[0] = '\0';
  Lin L;
  memset(&L, 0, sizeof L);
  L.m = m;
  L.pose0 = pose;
  L.wheel_load = wheel_load;
  L.dof = malloc((size_t)m->nbody * sizeof *L.dof);
  L.row0 = malloc(((size_t)m->nelem + m->nforce + m->nactuator + 1) * sizeof *L.row0);
  L.pose = malloc((size_t)m->nbody * sizeof *L.pose);
  L.vel = calloc((size_t)m->nbody, sizeof *L.vel);
  int rc = -1;
  double *K = NULL, *Qp = NULL, *Qm = NULL, *q = NULL, *G = NULL;
  if (!L.dof || !L.row0 || !L.pose || !L.vel) goto done;
  for (int i = 0; i < m->nbody; i++) L.dof[i] = -1;
  for (int i = 0; i < m->nbody; i++)
    if (m->body[i].weld < 0 && !m->body[i].fixed) {
      L.dof[i] = L.n;
      L.n += 6;
    }
  for (int i = 0; i < m->nbody; i++) L.dof[i] = L.dof[model_root(m, i)];
  L.ngroup = sim_layout(m, L.row0);
  L.nrows = L.row0[L.ngroup];
  L.rows = calloc((size_t)L.nrows + 1, sizeof *L.rows);
  const size_t n = (size_t)L.n;
  K = calloc(n * n, sizeof *K);
  Qp = malloc(n * sizeof *Qp);
  Qm = malloc(n * sizeof *Qm);
  q = calloc(n, sizeof *q);
  G = calloc(n * 12, sizeof *G);
  if (!L.rows || !K || !Qp || !Qm || !q || !G || n == 0) goto done;
  for (size_t j = 0; j < n; j++) { /* column j of K = -(Q(+h e_j) - Q(-h e_j)) / 2h */
    q[j] = FD_STEP;
    forces(&L, q, Qp);
    q[j] = -FD_STEP;
    forces(&L, q, Qm);
    q[j] = 0.0;
    for (size_t i = 0; i < n; i++) K[i + j * n] = -(Qp[i] - Qm[i]) / (2.0 * FD_STEP);
  }
  apply(&L, NULL);
  for (int w = 0; w < 2; w++) { /* unit loads at the wheel centres: columns of G */
    const ModelPoint *p = &m->point[m->wheel[w].centre];
    double at[3];
    pose_apply(at, &pose[p->body], p->p);
    for (int k = 0; k < 6; k++) {
      double F[3] = {0, 0, 0}, T[3] = {0, 0, 0};
      if (k < 3) F[k] = 1.0;
      else T[k - 3] = 1.0;
      add_load(&L, G + (size_t)(6 * w + k) * n, p->body, at, F, T);
    }
  }
  double *X = malloc(n * 12 * sizeof *X);
  lapack_int *piv = malloc(n * sizeof *piv);
  if (!X || !piv) {
    free(X), free(piv);
    goto done;
  }
  memcpy(X, G, n * 12 * sizeof *X);
  double norm1 = 0.0, rcond = 0.0;
  for (size_t j = 0; j < n; j++) {
    double col = 0.0;
    for (size_t i = 0; i < n; i++) col += fabs(K[i + j * n]);
    norm1 = fmax(norm1, col);
  }
  lapack_int info = LAPACKE_dgesv(LAPACK_COL_MAJOR, (lapack_int)n, 12, K, (lapack_int)n, piv, X, (lapack_int)n);
  if (info == 0) info = LAPACKE_dgecon(LAPACK_COL_MAJOR, '1', (lapack_int)n, K, (lapack_int)n, norm1, &rcond);
  if (info == 0 && rcond < 1e-14) info = -1000; /* a mechanism: some motion costs no energy */
  if (info != 0) {
    snprintf(err, errlen, "the model without its actuators is not held: its stiffness matrix is singular "
             "(LAPACK info %d, reciprocal condition %.3g); is every part supported by a bush or a spring?", (int)info, rcond);
    free(X), free(piv);
    goto done;
  }
  for (int a = 0; a < 12; a++)
    for (int b = 0; b < 12; b++) {
      double s = 0.0;
      for (size_t i = 0; i < n; i++) s += G[i + (size_t)a * n] * X[i + (size_t)b * n];
      C[a][b] = s;
    }
  free(X), free(piv);
  rc = 0;
done:
  if (rc && !err[0]) snprintf(err, errlen, "out of memory for the compliance matrix");
  free(L.dof), free(L.row0), free(L.pose), free(L.vel), free(L.rows);
  free(K), free(Qp), free(Qm), free(q), free(G);
  return rc;
}

/* --- the same from the static solver's analytic tangent ---------------------------------------- */

/* The world's static forces of ext alone (no rows): the generalised force of one load. */
static void unit_column(const Model *m, SimData *d, const PhysRow *none, double (*ext)[6], int body, const double P[3],
                        int k, double *col) {
  memset(ext, 0, (size_t)m->nbody * sizeof *ext);
  double F[3] = {0, 0, 0}, T[3] = {0, 0, 0}, arm[3], mo[3];
  if (k < 3) F[k] = 1.0;
  else T[k - 3] = 1.0;
  v3_sub(arm, P, d->pose[body].p);
  v3_cross(mo, arm, F);
  for (int c = 0; c < 3; c++) ext[body][c] = F[c], ext[body][3 + c] = T[c] + mo[c];
  phys_static_forces(d->world, none, (const double(*)[6])ext, col, d->res_ref, d->res_k);
}

int scenario_wheel_compliance_tangent(const Model *m, SimData *d, const double wheel_load[2], double C[12][12],
                                      char *err, size_t errlen) {
  if (m->nwheel != 2) {
    snprintf(err, errlen, "the compliance matrix needs two wheels");
    return -1;
  }
  if (sim_statics_prepare(m, d, err, errlen)) return -1;
  const int n = d->ncoord, nrow = d->row0[d->ngroup];
  PhysRow *rows = d->rest_rows, *none = calloc((size_t)nrow + 1, sizeof *none);
  PhysLoad *loads = calloc((size_t)m->nbody + 3, sizeof *loads);
  double (*ext)[6] = calloc((size_t)m->nbody + 1, sizeof *ext), *G = calloc(12 * (size_t)n + 1, sizeof *G);
  double *X = calloc(12 * (size_t)n + 1, sizeof *X), *r = calloc((size_t)n + 1, sizeof *r);
  int rc = -1;
  if (!none || !loads || !ext || !G || !X || !r) {
    snprintf(err, errlen, "out of memory for the compliance matrix");
    goto done;
  }
  double centre[2][3];
  for (int w = 0; w < 2; w++) sim_point(m, d, m->wheel[w].centre, centre[w]);
  for (int w = 0; w < 2; w++) /* the columns of G: unit loads at the wheel centres */
    for (int k = 0; k < 6; k++)
      unit_column(m, d, none, ext, m->point[m->wheel[w].centre].body, centre[w], k, G + (size_t)(6 * w + k) * n);
  /* the model without its actuators, their loads kept as dead loads, and the weights */
  sim_rest_rows(m, d, d->pose, d->target, rows);
  for (int a = 0; a < m->nactuator; a++) {
    PhysRow *row = &rows[d->row0[sim_group_actuator(m, a)]];
    row->bias = row->k = 0.0;
  }
  int nl = 0;
  for (int i = 0; i < m->nbody; i++)
    if (!m->body[i].fixed) {
      PhysLoad *l = &loads[nl++];
      l->body = i;
      v3_copy(l->point, d->pose[i].p);
      v3_scale(l->force, m->test.gravity, m->body[i].mass);
    }
  for (int w = 0; w < 2; w++) {
    PhysLoad *l = &loads[nl++];
    l->body = m->point[m->wheel[w].centre].body;
    v3_copy(l->point, centre[w]);
    l->force[2] = wheel_load[w];
  }
  memset(ext, 0, (size_t)m->nbody * sizeof *ext);
  for (int l = 0; l < nl; l++) {
    double arm[3], mo[3];
    v3_sub(arm, loads[l].point, d->pose[loads[l].body].p);
    v3_cross(mo, arm, loads[l].force);
    for (int c = 0; c < 3; c++) ext[loads[l].body][c] += loads[l].force[c], ext[loads[l].body][3 + c] += mo[c];
  }
  phys_static_forces(d->world, rows, (const double(*)[6])ext, r, d->res_ref, d->res_k); /* its Jacobians */
  int held;
  if (phys_static_correction(d->world, rows, loads, nl, 1, d->length, G, X, &held)) {
    snprintf(err, errlen, "the model without its actuators is not held: its stiffness matrix is not positive "
             "definite; is every part supported by a bush or a spring?");
    goto done;
  }
  for (int c = 1; c < 12; c++)
    if (phys_static_resolve(d->world, G + (size_t)c * n, X + (size_t)c * n)) {
      snprintf(err, errlen, "the compliance matrix: no tangent to solve with");
      goto done;
    }
  for (int a = 0; a < 12; a++)
    for (int b = 0; b < 12; b++) {
      double v = 0.0;
      for (int j = 0; j < n; j++) v += G[(size_t)a * n + j] * X[(size_t)b * n + j];
      C[a][b] = v;
    }
  rc = 0;
done:
  free(none), free(loads), free(ext), free(G), free(X), free(r);
  return rc;
}
