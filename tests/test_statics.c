/* test_statics.c: the static solver's analytic tangent against central differences of the
 * residual it is the tangent of, and Newton's convergence.
 *
 * The analytic tangent K (physics/statics.c) is compared, entry by entry, with K by central
 * differences of r (the same coordinates: each one displaced by +-h through Bullet's kinematics,
 * the residual evaluated again), symmetrised like the analytic one: its geometric part (K less
 * the rows' k J^T J) against the differences' less the same, and, where K is positive
 * definite, Newton's correction K^-1 r against the differences' (with and without the
 * geometric part, to show what it is worth there). States: the reference CTBA on its rig displaced by 30 mm of
 * opposite travel (preloaded spring, gravity, bushes, tapered beam, welded parts, hinged
 * wheels) and not settled; a 4-element round cantilever bent and twisted by a large tip load
 * (its tip turned by 0.2 rad), moved off its static equilibrium by 1e-4 (of its length, and
 * rad); and a hand-built hinge: a free body on a bush with a revolute link pulled off its axis
 * by a preloaded spring and an offset dead load (the joints' own geometric stiffness). */
#include <lapacke.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "elements/bush.h"
#include "elements/spring.h"
#include "rig_run.h"

#define RIGS CTBARIG_SOURCE_DIR "/rigs/"
#define FD_STEP 1e-6 /* m, rad */

/* --- a residual and its correction, for a world and a way to make its rows and loads -------- */

typedef struct {
  PhysWorld *w;
  int n, nbody;
  double length;
  unsigned char *rot;
  /* rows and loads at the world's poses now */
  void (*make)(void *user, PhysRow *rows, PhysLoad *loads, int *nload);
  void *user;
  PhysRow *rows;
  PhysLoad *loads;
  int nload;
  double (*ext)[6];
  double *ref, *kdiag;
  Pose *pose;
} Problem;

static void residual(Problem *p, double *r) {
  p->make(p->user, p->rows, p->loads, &p->nload);
  memset(p->ext, 0, (size_t)p->nbody * sizeof *p->ext);
  for (int i = 0; i < p->nbody; i++) phys_get_pose(p->w, i, &p->pose[i]);
  for (int l = 0; l < p->nload; l++) {
    const PhysLoad *ld = &p->loads[l];
    double arm[3], mo[3];
    v3_sub(arm, ld->point, p->pose[ld->body].p);
    v3_cross(mo, arm, ld->force);
    for (int k = 0; k < 3; k++) p->ext[ld->body][k] += ld->force[k], p->ext[ld->body][3 + k] += ld->torque[k] + mo[k];
  }
  phys_static_forces(p->w, p->rows, (const double(*)[6])p->ext, r, p->ref, p->kdiag);
}

/* |a - b|_inf / |b|_inf, rotations weighed at the model's size. */
static double relative_gap(const Problem *p, const double *a, const double *b) {
  double gap = 0.0, top = 0.0;
  for (int j = 0; j < p->n; j++) {
    const double w = p->rot[j] ? p->length : 1.0;
    gap = fmax(gap, fabs(a[j] - b[j]) * w);
    top = fmax(top, fabs(b[j]) * w);
  }
  return gap / top;
}

/* The tangent from central differences: K_fd = -(r(+h) - r(-h)) / 2h column by column,
 * symmetrised (as the analytic one is), n x n row major. */
static void fd_tangent(Problem *p, double *K) {
  const int n = p->n, ns = phys_state_size(p->w);
  double *rp = calloc((size_t)n, sizeof *rp), *rm = calloc((size_t)n, sizeof *rm);
  double *e = calloc((size_t)n, sizeof *e), *state = calloc((size_t)ns, sizeof *state);
  phys_save_state(p->w, state);
  for (int j = 0; j < n; j++) {
    e[j] = FD_STEP;
    phys_displace(p->w, e);
    residual(p, rp);
    phys_restore_state(p->w, state);
    e[j] = -FD_STEP;
    phys_displace(p->w, e);
    residual(p, rm);
    phys_restore_state(p->w, state);
    e[j] = 0.0;
    for (int i = 0; i < n; i++) K[(size_t)i * n + j] = -(rp[i] - rm[i]) / (2.0 * FD_STEP);
  }
  for (int i = 0; i < n; i++)
    for (int j = 0; j < i; j++)
      K[(size_t)i * n + j] = K[(size_t)j * n + i] = 0.5 * (K[(size_t)i * n + j] + K[(size_t)j * n + i]);
  free(rp), free(rm), free(e), free(state);
}

/* The analytic tangent against the differences': its geometric part (the full tangent less
 * k J^T J) entry by entry against the differences' less k J^T J, relative to the largest entry
 * of that part, every entry in N/m (a rotation weighed at the model's size). */
static void compare(Problem *p, const char *what, double tol, double geometric_at_least) { /* at least: what the
                                                                                            * material part alone misses */
  const int n = p->n;
  const size_t nn = (size_t)n * n;
  double *r = calloc((size_t)n, sizeof *r), *Ka = calloc(nn, sizeof *Ka), *Km = calloc(nn, sizeof *Km);
  double *Kf = calloc(nn, sizeof *Kf);
  p->rows = calloc(4096, sizeof *p->rows);
  p->loads = calloc(4096, sizeof *p->loads);
  p->ext = calloc((size_t)p->nbody, sizeof *p->ext);
  p->ref = calloc((size_t)n, sizeof *p->ref);
  p->kdiag = calloc((size_t)n, sizeof *p->kdiag);
  p->pose = calloc((size_t)p->nbody, sizeof *p->pose);
  residual(p, r);
  CHECK(phys_static_tangent(p->w, p->rows, p->loads, p->nload, 1, Ka) == n);
  CHECK(phys_static_tangent(p->w, p->rows, p->loads, p->nload, 0, Km) == n);
  fd_tangent(p, Kf);
  double gap = 0.0, geo = 0.0, top = 0.0;
  for (int i = 0; i < n; i++)
    for (int j = 0; j < n; j++) {
      const size_t k = (size_t)i * n + j;
      const double w = (p->rot[i] ? 1.0 / p->length : 1.0) * (p->rot[j] ? 1.0 / p->length : 1.0);
      gap = fmax(gap, fabs((Ka[k] - Km[k]) - (Kf[k] - Km[k])) * w);
      geo = fmax(geo, fabs(Kf[k] - Km[k]) * w);
      top = fmax(top, fabs(Kf[k]) * w);
    }
  printf("tangent, %s: %d coordinates; geometric stiffness against central differences %.3g of its largest entry "
         "(%.3g N/m, %.3g of the tangent's)\n", what, n, gap / geo, geo, geo / top);
  CHECK(gap < 1e-4 * geo); /* the differences' own noise on entries of up to 1e10 N/m */
  CHECK(geo > 0.0);
  /* Newton's correction with it, where it is positive definite: against the differences' */
  double *dq = calloc((size_t)n, sizeof *dq), *dm = calloc((size_t)n, sizeof *dm), *df = calloc((size_t)n, sizeof *df);
  int held = 0;
  residual(p, r);
  if (phys_static_correction(p->w, p->rows, p->loads, p->nload, 1, p->length, r, dq, &held) == 0) {
    CHECK(phys_static_correction(p->w, p->rows, p->loads, p->nload, 0, p->length, r, dm, &held) == 0);
    double topd = 0.0;
    for (int j = 0; j < n; j++) topd = fmax(topd, Kf[(size_t)j * n + j] / (p->rot[j] ? p->length * p->length : 1.0));
    memcpy(df, r, (size_t)n * sizeof *df);
    for (int j = 0; j < n; j++) /* held as the analytic one holds them */
      if (Kf[(size_t)j * n + j] / (p->rot[j] ? p->length * p->length : 1.0) <= 1e-12 * topd) {
        for (int i = 0; i < n; i++) Kf[(size_t)i * n + j] = Kf[(size_t)j * n + i] = 0.0;
        Kf[(size_t)j * n + j] = 1.0;
        df[j] = 0.0;
      }
    lapack_int *piv = calloc((size_t)n, sizeof *piv);
    CHECK(LAPACKE_dgesv(LAPACK_ROW_MAJOR, n, 1, Kf, n, piv, df, 1) == 0);
    free(piv);
    const double full = relative_gap(p, dq, df), material = relative_gap(p, dm, df);
    printf("  its Newton correction against the differences' %.3g (%d coordinates held; the material part alone "
           "%.3g)\n", full, held, material);
    CHECK(full < tol);
    CHECK(material > geometric_at_least);
  } else {
    printf("  not positive definite here: Newton takes the material part alone\n");
  }
  free(dq), free(dm), free(df);
  free(r), free(Ka), free(Km), free(Kf);
  free(p->rows), free(p->loads), free(p->ext), free(p->ref), free(p->kdiag), free(p->pose);
}

/* --- the model's rows and loads (as the scenarios make them) ---------------------------------- */

typedef struct {
  const Model *m;
  SimData *d;
  double load_factor;
} ModelRows;

static void model_rows(void *user, PhysRow *rows, PhysLoad *loads, int *nload) {
  ModelRows *mr = user;
  const Model *m = mr->m;
  SimData *d = mr->d;
  for (int i = 0; i < m->nbody; i++) phys_get_pose(d->world, i, &d->pose[i]);
  sim_rest_rows(m, d, d->pose, d->target, rows);
  int n = 0;
  for (int i = 0; i < m->nbody; i++) {
    if (m->body[model_root(m, i)].fixed) continue;
    PhysLoad *l = &loads[n++];
    memset(l, 0, sizeof *l);
    l->body = i;
    v3_copy(l->point, d->pose[i].p);
    v3_scale(l->force, m->test.gravity, m->body[i].mass);
  }
  for (int k = 0; k < m->nload; k++) {
    PhysLoad *l = &loads[n++];
    const ModelLoad *ml = &m->load[k];
    l->body = ml->body;
    pose_apply(l->point, &d->pose[ml->body], ml->at);
    v3_scale(l->force, ml->force, mr->load_factor);
    v3_scale(l->torque, ml->moment, mr->load_factor);
  }
  *nload = n;
}

static int model_loads(const Model *m, const SimData *d, void *user, PhysLoad *out) {
  (void)d;
  static PhysRow scratch[4096];
  int n = 0;
  ModelRows *mr = user;
  (void)m;
  model_rows(mr, scratch, out, &n);
  return n;
}

static void model_case(const char *rig, const char *const *sets, int nset, double u, int steps, double factor,
                       const char *what, double tol, double material_at_least) {
  Model *m = rig_compile(rig, sets, nset);
  CHECK(m != NULL);
  if (!m) return;
  char err[256];
  SimData *d = sim_create(m, err, sizeof err);
  CHECK(d != NULL);
  CHECK(sim_statics_prepare(m, d, err, sizeof err) == 0);
  if (m->nactuator == 2) {
    d->target[0] += u;
    d->target[1] -= u;
  }
  if (steps < 0) { /* at its static equilibrium (the load in ten steps), then moved a little off it */
    for (int k = 1; k <= 10; k++) {
      ModelRows mr0 = {m, d, factor * k / 10.0};
      const SimLoads loads = {model_loads, &mr0};
      SimPoint pt;
      memset(&pt, 0, sizeof pt);
      CHECK(sim_static_solve(m, d, &loads, &pt, err, sizeof err) == 1);
    }
    double *off = calloc((size_t)d->ncoord, sizeof *off);
    for (int j = 0; j < d->ncoord; j++) off[j] = 1e-4 * sin(1.0 + 2.3 * j) * (d->res_rot[j] ? 1.0 : d->length);
    phys_displace(d->world, off);
    free(off);
  }
  for (int k = 0; k < steps; k++) { /* somewhere on the way, loaded and deformed */
    for (int i = 0; i < m->nbody; i++) {
      const int fixed = m->body[model_root(m, i)].fixed;
      for (int c = 0; c < 3; c++) d->ext[i][c] = fixed ? 0.0 : m->body[i].mass * m->test.gravity[c], d->ext[i][3 + c] = 0.0;
    }
    for (int l = 0; l < m->nload; l++) {
      double r[3], rf[3], F[3];
      v3_scale(F, m->load[l].force, factor);
      q_rotate(r, d->pose[m->load[l].body].q, m->load[l].at);
      v3_cross(rf, r, F);
      for (int c = 0; c < 3; c++) d->ext[m->load[l].body][c] += F[c], d->ext[m->load[l].body][3 + c] += factor * m->load[l].moment[c] + rf[c];
    }
    CHECK(sim_step(m, d, err, sizeof err) == 0);
  }
  ModelRows mr = {m, d, factor};
  Problem p = {d->world, d->ncoord, m->nbody, d->length, d->res_rot, model_rows, &mr, NULL, NULL, 0, NULL, NULL, NULL, NULL};
  compare(&p, what, tol, material_at_least);
  sim_free(d);
  model_free(m);
}

/* --- a hinge: a free body on a bush, a link on a revolute joint pulled by a spring ------------ */

typedef struct {
  PhysWorld *w;
  Bush bush;
  Spring spring;
  int ground, base, link;
} Hinge;

static void hinge_rows(void *user, PhysRow *rows, PhysLoad *loads, int *nload) {
  Hinge *h = user;
  Pose g, b, l;
  phys_get_pose(h->w, h->ground, &g);
  phys_get_pose(h->w, h->base, &b);
  phys_get_pose(h->w, h->link, &l);
  BushOut bo;
  SpringOut so;
  const double rest[6] = {0, 0, 0, 0, 0, 0};
  bush_rows(&h->bush, &g, &b, rows, &bo);
  spring_row(&h->spring, &g, &l, rest, rest, rows + 6, &so);
  memset(loads, 0, 2 * sizeof *loads);
  loads[0].body = h->link; /* a dead load off the link's origin, and its weight */
  const double at[3] = {0.05, 0.02, -0.03};
  pose_apply(loads[0].point, &l, at);
  v3_set(loads[0].force, 40.0, -25.0, -60.0);
  v3_set(loads[0].torque, 1.5, 0.0, -2.0);
  loads[1].body = h->base;
  v3_copy(loads[1].point, b.p);
  v3_set(loads[1].force, 0.0, 0.0, -19.62);
  *nload = 2;
}

static void hinge_case(void) {
  PhysSettings s;
  memset(&s, 0, sizeof s);
  s.step = 1e-3;
  PhysWorld *w = phys_create(&s);
  Hinge h;
  memset(&h, 0, sizeof h);
  h.w = w;
  const double Ib[3] = {0.02, 0.03, 0.04}, Il[3] = {0.01, 0.012, 0.008};
  Pose p0, pb, pl;
  pose_identity(&p0);
  pose_identity(&pb);
  v3_set(pb.p, 0.1, 0.0, 0.2);
  const double rv[3] = {0.2, -0.1, 0.3};
  pose_identity(&pl);
  q_from_rotvec(pl.q, rv);
  v3_set(pl.p, 0.35, 0.1, 0.15);
  h.ground = phys_add_body(w, 0, Ib, &p0, 1);
  h.base = phys_add_body(w, 2.0, Ib, &pb, 0);
  h.link = phys_add_body(w, 1.0, Il, &pl, 0);
  const double pivot[3] = {0.25, 0.05, 0.2}, axis[3] = {0.3, 1.0, 0.2};
  CHECK(phys_hinge(w, h.link, h.base, pivot, axis) == 0);
  h.bush.body_a = h.ground, h.bush.body_b = h.base;
  pose_identity(&h.bush.frame_a);
  v3_copy(h.bush.frame_a.p, pb.p);
  pose_identity(&h.bush.frame_b);
  for (int k = 0; k < 6; k++) h.bush.law[k].k = k < 3 ? 2e5 : 3e3;
  h.spring.ends.body_a = h.ground, h.spring.ends.body_b = h.link;
  v3_set(h.spring.ends.pa, 0.6, 0.3, 0.5);
  v3_set(h.spring.ends.pb, 0.1, 0.05, 0.0); /* off the hinge axis */
  h.spring.law.k = 4e3;
  h.spring.free_length = 0.2; /* stretched: a tension of a few hundred N */
  phys_add_row_group(w, h.ground, h.base, 6);
  phys_add_row_group(w, h.ground, h.link, 1);
  const double tilt[7] = {0.03, -0.02, 0.05, 0.004, -0.003, 0.002, 0.25}; /* away from the build pose */
  phys_displace(w, tilt);
  unsigned char rot[7];
  const int n = phys_coordinates(w, rot);
  CHECK(n == 7);
  Problem p = {w, n, 3, 0.5, rot, hinge_rows, &h, NULL, NULL, 0, NULL, NULL, NULL, NULL};
  compare(&p, "hinge (free body on a bush, revolute link, spring and dead load off its axis)", 1e-6, 1e-2);
  phys_destroy(w);
}

/* A static solve that cannot converge (a correction tolerance below rounding) falls back to
 * dynamic settling, says so, and still ends where the closed form says (the Table 1
 * cantilever), or settles every point of the K&C rig dynamically. */
static void fallback(void) {
  const char *sets[] = {"test.settle.correction=1e-30"};
  Channels ch;
  KpiSet kpi = {0};
  ScenarioResult res;
  Model *m = rig_compile(RIGS "cantilever_table1.yaml", sets, 1);
  CHECK(m != NULL);
  if (!m) return;
  char err[256] = "";
  channels_init(&ch);
  SimData *d = sim_create(m, err, sizeof err);
  CHECK(d && scenario_run(m, d, NULL, &ch, &kpi, &res, err, sizeof err) == 0);
  const double E = 210e9, G = E / 2.6, A = 0.006 * 0.11, Iy = 0.006 * 0.11 * 0.11 * 0.11 / 12.0;
  const double want = 1e3 * (1200.0 / (3 * E * Iy) + 1200.0 / (5.0 / 6.0 * G * A));
  CHECK(res.settled && res.npoint == 1 && d->point[0].fallback && d->point[0].method == SIM_POINT_DYNAMIC);
  CHECK(d->steps > 0);
  printf("fallback: the cantilever's first load step did not converge (%d Newton iterations, correction %.3g), "
         "settled dynamically in %ld steps: tip %.6f mm (closed form %.6f)\n", d->point[0].iterations,
         d->point[0].correction, d->steps, rig_kpi(&kpi, "tip_displacement_mm"), want);
  CHECK_REL(rig_kpi(&kpi, "tip_displacement_mm"), want, 1e-4);
  sim_free(d);
  channels_free(&ch);
  model_free(m);
  /* the K&C rig: every point settled dynamically, and the KPIs of the static run */
  const char *both[] = {"test.settle.correction=1e-30", "test.settle.force=1e-8", "test.settle.max_time=20"};
  Channels cs;
  KpiSet ks = {0};
  ScenarioResult rs;
  m = rig_compile(RIGS "ctba_opposite_wheel_travel.yaml", both, 3);
  CHECK(m != NULL);
  if (!m) return;
  channels_init(&ch);
  d = sim_create(m, err, sizeof err);
  CHECK(d && scenario_run(m, d, NULL, &ch, &kpi, &res, err, sizeof err) == 0 && res.settled);
  int fell = 0;
  for (int k = 0; d && k < d->npoint; k++) fell += d->point[k].fallback && d->point[k].method == SIM_POINT_DYNAMIC;
  CHECK(d && fell == d->npoint && d->npoint == 42);
  sim_free(d);
  model_free(m);
  const char *none[] = {NULL};
  m = rig_compile(RIGS "ctba_opposite_wheel_travel.yaml", none, 0);
  CHECK(m && rig_run(m, &cs, &ks, &rs));
  const char *K = "roll_stiffness_Nm_per_deg", *P = "trailing_arm_axial_force_p2p_N";
  printf("fallback: the K&C rig's %d points all settled dynamically: roll stiffness %.7g, trailing-arm p2p %.7g N "
         "(static %.7g, %.7g)\n", fell, rig_kpi(&kpi, K), rig_kpi(&kpi, P), rig_kpi(&ks, K), rig_kpi(&ks, P));
  CHECK_REL(rig_kpi(&kpi, K), rig_kpi(&ks, K), 1e-5);
  CHECK_REL(rig_kpi(&kpi, P), rig_kpi(&ks, P), 1e-5);
  model_free(m);
  channels_free(&ch), channels_free(&cs);
}

/* Newton on the default rig: every point in a few iterations, to the tolerances. */
static void convergence(void) {
  Model *m = rig_compile(RIGS "ctba_opposite_wheel_travel.yaml", NULL, 0);
  CHECK(m != NULL);
  if (!m) return;
  char err[256] = "";
  Channels ch;
  KpiSet kpi = {0};
  ScenarioResult res;
  channels_init(&ch);
  SimData *d = sim_create(m, err, sizeof err);
  CHECK(d && scenario_run(m, d, NULL, &ch, &kpi, &res, err, sizeof err) == 0 && res.settled);
  int most = 0, total = 0;
  double worst_r = 0.0, worst_c = 0.0;
  for (int k = 0; d && k < d->npoint; k++) {
    const SimPoint *p = &d->point[k];
    CHECK(p->method == SIM_POINT_STATIC && !p->fallback && p->settled);
    most = p->iterations > most ? p->iterations : most;
    total += p->iterations;
    worst_r = fmax(worst_r, p->force_residual);
    worst_c = fmax(worst_c, p->correction);
  }
  printf("Newton, default rig: %d points, %d iterations (at most %d per point), residual at most %.3g, correction "
         "at most %.3g, no steps in time (%ld)\n", d ? d->npoint : 0, total, most, worst_r, worst_c, d ? d->steps : -1L);
  CHECK(d && d->npoint == 42 && d->steps == 0);
  CHECK(most <= 8);
  CHECK(worst_r < m->test.settle_force && worst_c < m->test.settle_correction);
  sim_free(d);
  channels_free(&ch);
  model_free(m);
}

static int weights(const Model *m, const SimData *d, void *user, PhysLoad *out) {
  (void)user;
  int n = 0;
  for (int i = 0; i < m->nbody; i++)
    if (!m->body[i].fixed) {
      PhysLoad *l = &out[n++];
      memset(l, 0, sizeof *l);
      l->body = i;
      v3_copy(l->point, d->pose[i].p);
      v3_scale(l->force, m->test.gravity, m->body[i].mass);
    }
  return n;
}

/* The wheel-centre compliance from the analytic tangent against the one by central
 * differences (scenario_wheel_compliance), at the design equilibrium of an axle on its rig: the
 * reference CTBA, and the compact axle with its tyres (pads, tyre bushes, property files). */
static void compliance(const char *rig, const char *what) {
  Model *m = rig_compile(rig, NULL, 0);
  CHECK(m != NULL);
  if (!m) return;
  char err[256] = "";
  SimData *d = sim_create(m, err, sizeof err);
  SimPoint p;
  memset(&p, 0, sizeof p);
  const SimLoads loads = {weights, NULL};
  CHECK(d && sim_static_solve(m, d, &loads, &p, err, sizeof err) == 1);
  double load[2], Ct[12][12], Cf[12][12];
  for (int a = 0; a < 2; a++) load[a] = d->row_force[d->row0[sim_group_actuator(m, a)]];
  CHECK(scenario_wheel_compliance_tangent(m, d, load, Ct, err, sizeof err) == 0);
  CHECK(scenario_wheel_compliance(m, d->pose, load, Cf, err, sizeof err) == 0);
  double gap = 0.0, top = 0.0; /* SI: m/N, rad/N, m/(N m), rad/(N m) */
  int gi = 0, gj = 0;
  for (int i = 0; i < 12; i++)
    for (int j = 0; j < 12; j++) {
      if (fabs(Ct[i][j] - Cf[i][j]) > gap) gap = fabs(Ct[i][j] - Cf[i][j]), gi = i, gj = j;
      top = fmax(top, fabs(Cf[i][j]));
    }
  /* the roll rate T^2 / (C33 - C39 - C93 + C99), T the track (the wheel centres' distance in y) */
  double cl[3], cr[3];
  sim_point(m, d, m->wheel[0].centre, cl);
  sim_point(m, d, m->wheel[1].centre, cr);
  const double T2 = (cl[1] - cr[1]) * (cl[1] - cr[1]);
  const double roll_t = T2 / (Ct[2][2] - Ct[2][8] - Ct[8][2] + Ct[8][8]);
  const double roll_f = T2 / (Cf[2][2] - Cf[2][8] - Cf[8][2] + Cf[8][8]);
  printf("compliance: %s, from the analytic tangent against central differences %.3g of its largest entry (C%d,%d: "
         "%.9g against %.9g); roll rate %.9g against %.9g N m/rad\n", what, gap / top, gi + 1, gj + 1, Ct[gi][gj],
         Cf[gi][gj], roll_t, roll_f);
  CHECK(gap < 1e-6 * top);
  CHECK_REL(roll_t, roll_f, 1e-7);
  sim_free(d);
  model_free(m);
}

/* The rig keys: test.solver static | dynamic, test.integrator (static_load) implicit | explicit,
 * the integrator's old spelling refused with the new one. */
static void keys(void) {
  static const struct { const char *rig, *set, *msg; } cases[] = {
      {"cantilever_table1.yaml", "test.solver=explicit",
       "solver is static or dynamic (how the equilibria are found); the time integrator is 'integrator: explicit'"},
      {"cantilever_table1.yaml", "test.integrator=explicit", "integrator: explicit steps in time: it needs solver: dynamic"},
      {"cantilever_table1.yaml", "test.solver=newton", "'newton' is not a valid solver (expected static or dynamic)"},
      {"ctba_opposite_wheel_travel.yaml", "test.solver=implicit", "'integrator: implicit' (static_load only)"},
      {"ctba_opposite_wheel_travel.yaml", "test.integrator=implicit", "unknown key 'integrator' in test"},
      {"cantilever_table1.yaml", "test.settle.correction=0", "correction must be > 0, got 0"}};
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    char rig[400];
    snprintf(rig, sizeof rig, "%s%s", RIGS, cases[i].rig);
    SpecError err;
    Spec *spec = spec_load(rig, &err);
    Model *m = spec && spec_set(spec, cases[i].set, &err) == 0 ? model_compile(spec, &err) : NULL;
    CHECK(m == NULL);
    CHECK_STR_CONTAINS(err.msg, cases[i].msg);
    model_free(m);
    spec_free(spec);
  }
  const char *dyn[] = {"test.solver=dynamic", "test.integrator=explicit"};
  Model *m = rig_compile(RIGS "cantilever_table1.yaml", dyn, 2);
  CHECK(m && !m->test.static_solver && m->test.solver == SOLVER_EXPLICIT);
  model_free(m);
  m = rig_compile(RIGS "cantilever_table1.yaml", NULL, 0);
  CHECK(m && m->test.static_solver && m->test.solver == SOLVER_IMPLICIT && m->test.settle_correction == 1e-12);
  model_free(m);
}

int main(void) {
  const char *opposite[] = {NULL};
  model_case(RIGS "ctba_opposite_wheel_travel.yaml", opposite, 0, 0.03, 300, 0.0,
             "reference CTBA, 30 mm opposite travel, not settled", 1e-6, 1e-4);
  const char *bent[] = {"model.beams.beam.elements=4", "model.sections=[{name: bar_6x110, shape: circle, diameter: 30}]",
                        "test.loads=[{node: beam.end, force: [0, 1000, -3000], moment: [200000, 0, 0]}]"};
  model_case(RIGS "cantilever_table1.yaml", bent, 3, 0.0, -1, 1.0,
             "cantilever, 4 elements, a 30 mm round bar, 3 kN down, 1 kN sideways and 200 N m twist at the tip, near "
             "its equilibrium", 1e-6, 1e-3);
  const char *twisted[] = {"model.profiles=[{name: p, shape: channel, web: 30, flange: 80, flare: 25, thickness: 6}]",
                           "model.torsion_beams.tb.regions=[{type: constant, length: 1100, elements: 8, stations: [p]}]",
                           "test.loads=[{node: tb.end, force: [0, 0, 1000], moment: [0, -640000, 0]}]"};
  model_case(RIGS "torsion_beam_torsion.yaml", twisted, 3, 0.0, -1, 1.0,
             "uniform flared channel, 8 elements, 640 N m and 1 kN at the tip (about 30 deg of twist: the large-twist "
             "terms), near its equilibrium", 1e-6, 1e-3);
  model_case(RIGS "compact_opposite_wheel_travel.yaml", opposite, 0, 0.03, 300, 0.0,
             "compact axle with tyres, 30 mm opposite travel, not settled", 1e-6, 1e-4);
  hinge_case();
  keys();
  convergence();
  compliance(RIGS "ctba_opposite_wheel_travel.yaml", "reference CTBA");
  compliance(RIGS "compact_opposite_wheel_travel.yaml", "compact axle with tyres");
  fallback();
  return check_report("test_statics");
}
