/* compile_mass.c: masses and inertias against the step (the last stage of the compiler).
 *
 * The implicit step solves (M + h (h k + c) J^T J) u+ = ... (physics/rowsolve.h): a part's
 * inertia is one term of that diagonal beside h^2 k J^2 from the rows on it. When the inertia is
 * a tiny share of it, it is lost to rounding: the part moves as if massless (or, below
 * Bullet's own floor, 2.2e-16 kg or kg m^2, not at all), and its velocities say nothing about
 * how near it is to rest. The measure is the part's period on its rows against the step,
 *   tau / h,   tau = sqrt(m / k),   k = sum_rows k_r J_r^2,
 * per direction: the three translations and three rotations (world axes, about the centre of
 * mass) of every free multibody as a whole (a body with the parts welded or hinged to it), and
 * the angle of every revolute joint (the parts beyond it, about its axis), with every element's
 * and actuator's rows at the design position. tau / h below TAU_MIN (1e-5: the inertia is then
 * 1e-10 of the diagonal, too few of a double's digits left for the motion; the dynamic settle
 * of the Table 1 cantilever fails from about 3e-7), or a mass or inertia below MASS_MIN, is
 * refused at the key the mass comes from (a material's density for beam nodes, a part's mass
 * or inertia) when the test steps in time (test.solver: dynamic, or a dynamic wheel travel);
 * with the static solver, whose equilibria the masses do not enter, it is a warning in the
 * model instead (run.log, summary.json, `ctbarig check`). (A strongly damped part is not
 * refused: the settle test's equilibrium residual tells when it has not arrived.) Modes use the
 * masses as they are and are not checked. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/compile.h"

#define TAU_MIN 1e-5   /* tau / h */
#define MASS_MIN 1e-15 /* kg, kg m^2: Bullet leaves directions below 2.2e-16 unaccelerated */

/* Bodies that move as one in some directions: a multibody (all six), or the parts beyond a
 * revolute joint (its angle only). */
typedef struct {
  int root, joint;     /* the multibody's root body, or the joint's body (root -1) */
  double mass, com[3]; /* kg, m */
  double I[3][3];      /* kg m^2, world axes, about com (joint: about the axis, I[0][0]) */
  double k[6];         /* the rows' stiffness: translations x y z (N/m), rotations x y z (N m/rad); joint: k[3] */
} Group;

/* 1 when body b belongs to g. */
static int member(const Model *m, const Group *g, int b) {
  if (g->joint < 0) return model_root(m, b) == g->root;
  for (int x = b; x >= 0; x = m->body[x].weld)
    if (x == g->joint) return 1;
  return 0;
}

/* Mass, centre of mass and inertia of g's bodies (world axes, about the centre of mass; a
 * joint's about its axis). */
static void composite(const Model *m, Group *g) {
  for (int i = 0; i < m->nbody; i++)
    if (member(m, g, i)) {
      g->mass += m->body[i].mass;
      v3_axpy(g->com, m->body[i].mass, m->body[i].pose0.p);
    }
  if (g->mass > 0.0) v3_scale(g->com, g->com, 1.0 / g->mass);
  const double *about = g->joint >= 0 ? m->body[g->joint].hinge_pivot : g->com;
  for (int i = 0; i < m->nbody; i++) {
    if (!member(m, g, i)) continue;
    const ModelBody *b = &m->body[i];
    double e[3][3], d[3];
    for (int a = 0; a < 3; a++) q_axis(e[a], b->pose0.q, a);
    v3_sub(d, b->pose0.p, about);
    for (int r = 0; r < 3; r++)
      for (int c = 0; c < 3; c++) {
        double v = b->mass * ((r == c ? v3_dot(d, d) : 0.0) - d[r] * d[c]);
        for (int a = 0; a < 3; a++) v += b->inertia[a] * e[a][r] * e[a][c];
        g->I[r][c] += v;
      }
  }
  if (g->joint >= 0) { /* about the axis */
    const double *a = m->body[g->joint].hinge_axis;
    double Ia[3] = {0, 0, 0};
    for (int r = 0; r < 3; r++)
      for (int c = 0; c < 3; c++) Ia[r] += g->I[r][c] * a[c] / v3_dot(a, a);
    g->I[0][0] = v3_dot(a, Ia);
  }
}

/* The Jacobian of one row on g's directions, summed over the row's ends in g (b: +, a: -). */
static void row_jacobian(const Model *m, const Group *g, const PhysRow *r, int a, int b, double w[6]) {
  memset(w, 0, 6 * sizeof *w);
  const int ends[2] = {a, b};
  for (int e = 0; e < 2; e++) {
    if (ends[e] < 0 || !member(m, g, ends[e])) continue;
    const double s = e ? 1.0 : -1.0;
    const double *about = g->joint >= 0 ? m->body[g->joint].hinge_pivot : g->com;
    double arm[3], mo[3];
    v3_sub(arm, r->point, about);
    v3_cross(mo, arm, r->lin);
    v3_add(mo, mo, r->ang);
    for (int k = 0; k < 3; k++) w[k] += s * r->lin[k], w[3 + k] += s * mo[k];
  }
  if (g->joint >= 0) { /* the joint's angle: the moment about its axis */
    const double *ax = m->body[g->joint].hinge_axis;
    w[3] = v3_dot(w + 3, ax) / v3_norm(ax);
  }
}

/* Every row of the model at the design position into `rows` (row0: sim's layout: elements,
 * force elements, actuators), with each row's bodies in ra, rb. Returns the count. */
static int design_rows(const Model *m, PhysRow *rows, int *ra, int *rb) {
  int n = 0;
  const double rest[6] = {0, 0, 0, 0, 0, 0};
  for (int e = 0; e < m->nelem; e++) {
    const BeamElement *el = &m->elem[e];
    beam_rows(el, &m->body[el->body_a].pose0, &m->body[el->body_b].pose0, rows + n);
    for (int k = 0; k < 6; k++) ra[n + k] = el->body_a, rb[n + k] = el->body_b;
    n += 6;
  }
  for (int f = 0; f < m->nforce; f++) {
    const ModelForce *mf = &m->force[f];
    const Pose *A = &m->body[mf->body_a].pose0, *B = &m->body[mf->body_b].pose0;
    BushOut bo;
    SpringOut so;
    DamperOut dout;
    BumpStopOut bso;
    switch (mf->type) {
      case FORCE_BUSH: bush_rows(&mf->bush, A, B, rows + n, &bo); break;
      case FORCE_SPRING: spring_row(&mf->spring, A, B, rest, rest, rows + n, &so); break;
      case FORCE_DAMPER: damper_row(&mf->damper, A, B, rest, rest, rows + n, &dout); break;
      case FORCE_BUMPSTOP: bumpstop_row(&mf->bumpstop, A, B, rest, rest, rows + n, &bso); break;
    }
    for (int k = 0; k < model_force_rows(mf); k++) ra[n + k] = mf->body_a, rb[n + k] = mf->body_b;
    n += model_force_rows(mf);
  }
  for (int a = 0; a < m->nactuator; a++) {
    const ModelPoint *p = &m->point[m->actuator[a].point];
    PhysRow *r = &rows[n];
    memset(r, 0, sizeof *r);
    pose_apply(r->point, &m->body[p->body].pose0, p->p);
    r->lin[2] = 1.0;
    r->k = m->actuator[a].k;
    ra[n] = -1, rb[n] = p->body;
    n++;
  }
  return n;
}

/* At the key group g's mass (direction j < 3) or inertia comes from: fails when the test steps
 * in time; with the static solver (which the masses do not enter) a warning in the model, once
 * per group. */
static int refuse(Compiler *c, const Group *g, int j, const char *msg) {
  const int b = g->joint >= 0 ? g->joint : g->root;
  const BodySource *src = &c->src[b];
  const SpecNode *at = src->node ? spec_get(src->node, j < 3 ? src->mass_key : src->inertia_key) : NULL;
  if (!at) at = src->node ? src->node : spec_root(c->spec);
  Model *m = c->m;
  if (!m->test.static_solver || (m->test.type == TEST_WHEEL_TRAVEL && m->test.dynamic))
    return spec_fail(c->err, c->spec, at, "%s", msg);
  if (m->nwarning == MODEL_MAX_WARNINGS) return 1;
  SpecError w;
  spec_fail(&w, c->spec, at, "warning: %s (the static solver does not use the masses; test.solver: dynamic would "
            "refuse it)", msg);
  snprintf(m->warning[m->nwarning++], MODEL_WARNING, "%s", w.msg);
  return 1;
}

/* g's directions against the step: 0, or -1 refused. */
static int check_group(Compiler *c, Group *g, const PhysRow *rows, const int *ra, const int *rb, int nrow) {
  const Model *m = c->m;
  const double h = m->test.step;
  composite(m, g);
  for (int r = 0; r < nrow; r++) {
    double w[6];
    row_jacobian(m, g, &rows[r], ra[r], rb[r], w);
    for (int j = 0; j < 6; j++) g->k[j] += rows[r].k * w[j] * w[j];
  }
  static const char *const dir[6] = {"x", "y", "z", "about x", "about y", "about z"};
  const int b = g->joint >= 0 ? g->joint : g->root;
  char where[160];
  if (g->joint >= 0) snprintf(where, sizeof where, "%s, about its revolute joint", m->body[b].name);
  else snprintf(where, sizeof where, "%s%s", m->body[b].name, g->mass > m->body[b].mass ? " with the parts joined to it" : "");
  for (int j = g->joint >= 0 ? 3 : 0; j < (g->joint >= 0 ? 4 : 6); j++) {
    const double M = j < 3 ? g->mass : g->joint >= 0 ? g->I[0][0] : g->I[j - 3][j - 3];
    const char *what = j < 3 ? "mass" : "inertia", *unit = j < 3 ? "kg" : "kg mm^2";
    const double file = j < 3 ? 1.0 : 1e6; /* SI -> the rig file's units */
    char msg[480];
    if (!(M >= MASS_MIN)) {
      snprintf(msg, sizeof msg, "%s: %s %.3g %s (%s) is below %.0e %s: Bullet cannot accelerate it", where, what,
               M * file, unit, g->joint >= 0 ? "about the axis" : dir[j], MASS_MIN * file, unit);
      return refuse(c, g, j, msg) < 0 ? -1 : 0;
    }
    if (!(g->k[j] > 0.0)) continue;
    const double tau = sqrt(M / g->k[j]);
    if (tau / h < TAU_MIN) {
      snprintf(msg, sizeof msg, "%s: %s %.3g %s (%s) is too small for the step: its period on its rows, sqrt(m/k) "
               "= %.3g s, is %.3g of test.step %.3g s (at least %.0e, or the implicit solve loses the %s to rounding)",
               where, what, M * file, unit, g->joint >= 0 ? "about the axis" : dir[j], tau, tau / h, h, TAU_MIN, what);
      return refuse(c, g, j, msg) < 0 ? -1 : 0;
    }
  }
  return 0;
}

int compile_mass_check(Compiler *c) {
  const Model *m = c->m;
  if (m->test.type == TEST_MODES) return 0;
  int nrow = 0;
  for (int f = 0; f < m->nforce; f++) nrow += model_force_rows(&m->force[f]);
  nrow += 6 * m->nelem + m->nactuator;
  PhysRow *rows = calloc((size_t)nrow + 1, sizeof *rows);
  int *ra = calloc((size_t)nrow + 1, sizeof *ra), *rb = calloc((size_t)nrow + 1, sizeof *rb);
  if (!rows || !ra || !rb) {
    free(rows), free(ra), free(rb);
    return spec_fail(c->err, c->spec, spec_root(c->spec), "out of memory checking the masses");
  }
  nrow = design_rows(m, rows, ra, rb);
  int rc = 0;
  for (int i = 0; i < m->nbody && rc == 0; i++) {
    const ModelBody *b = &m->body[i];
    Group g;
    memset(&g, 0, sizeof g);
    g.root = i, g.joint = -1;
    if (b->weld < 0 && !b->fixed) rc = check_group(c, &g, rows, ra, rb, nrow);
    memset(&g, 0, sizeof g);
    g.root = -1, g.joint = i;
    if (rc == 0 && b->hinge) rc = check_group(c, &g, rows, ra, rb, nrow);
  }
  free(rows), free(ra), free(rb);
  return rc;
}
