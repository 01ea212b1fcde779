/* bench_step.c: a rig's whole test with the static and the dynamic solver, the cost of making
 * its world, and the per-step cost against the same bodies in Bullet with no elements (built as
 * build/bench_step; tools/bench runs it; a benchmark, never a test).
 *
 *   bench_step RIG.yaml [REPEAT] [--steps] [--set KEY=VALUE ...]
 * prints, as medians over REPEAT runs: the wall and CPU time of the rig's whole test with
 * test.solver static (its Newton iterations) and dynamic (its steps and real-time factor);
 * sim_create (the world, its bodies and row groups) and the first step (which makes the row
 * solver); the cost per step of the full model (elements, actuators, direct solve) held at its
 * start, and the cost per step of a world with the same bodies, welds and joints and no rows at
 * all, measured in turn in each run (CPU time of this thread: what a shared machine changes
 * least; the ratio is the median of the runs' ratios). --steps prints the per-step line only;
 * --set changes the rig as ctbarig's --set does (tools/bench: the beam's element count). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "model/model.h"
#include "physics/physics.h"
#include "scenario/scenario.h"
#include "sim/sim.h"
#include "spec/spec.h"

#define STEPS 2000

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double cpu(void) { /* this thread's CPU time: what a busy shared machine changes least */
  struct timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int cmp(const void *a, const void *b) {
  const double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

static double median(double *v, int n) {
  qsort(v, (size_t)n, sizeof *v, cmp);
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* The whole test: wall and CPU time (s), simulated time (s), steps, Newton iterations. */
static int run_test(const Model *m, double *wall, double *cpu_s, double *sim, long *steps, long *iterations,
                    long *tangents, int *npoints, long *factorisations, long *corrections) {
  char err[512] = "";
  Channels ch;
  KpiSet kpi = {0};
  ScenarioResult res;
  channels_init(&ch);
  SimData *d = sim_create(m, err, sizeof err);
  const double t0 = now(), c0 = cpu();
  const int rc = d ? scenario_run(m, d, NULL, &ch, &kpi, &res, err, sizeof err) : -1;
  *wall = now() - t0;
  *cpu_s = cpu() - c0;
  *sim = d ? d->t : 0.0;
  *steps = d ? d->steps : 0;
  *iterations = *tangents = 0;
  for (int k = 0; d && k < d->npoint; k++) *iterations += d->point[k].iterations, *tangents += d->point[k].tangents;
  *npoints = d ? d->npoint : 0;
  long implicit = 0;
  *factorisations = *corrections = 0;
  if (d) phys_step_counts(d->world, &implicit, factorisations, corrections);
  if (rc) fprintf(stderr, "bench_step: %s\n", err);
  channels_free(&ch);
  sim_free(d);
  return rc;
}

/* Seconds per step (wall and CPU) of the full model held at its start (gravity on), and the
 * shape of its linear system. */
static int full_step(const Model *m, double *wall, double *cpu_s, int *coordinates, int *bandwidth, double *fact,
                     double *corr) {
  char err[512] = "";
  SimData *d = sim_create(m, err, sizeof err);
  if (!d) return -1;
  for (int i = 0; i < m->nbody; i++)
    for (int k = 0; k < 3; k++) d->ext[i][k] = m->body[i].fixed ? 0.0 : m->body[i].mass * m->test.gravity[k];
  for (int s = 0; s < 100; s++) sim_step(m, d, err, sizeof err);
  long n0, f0, c0n, n1, f1, c1n;
  phys_step_counts(d->world, &n0, &f0, &c0n);
  const double t0 = now(), c0 = cpu();
  int rc = 0;
  for (int s = 0; s < STEPS && !rc; s++) rc = sim_step(m, d, err, sizeof err);
  *wall = (now() - t0) / STEPS;
  *cpu_s = (cpu() - c0) / STEPS;
  phys_step_counts(d->world, &n1, &f1, &c1n);
  *fact = n1 > n0 ? (double)(f1 - f0) / (double)(n1 - n0) : 0.0;
  *corr = n1 > n0 ? (double)(c1n - c0n) / (double)(n1 - n0) : 0.0;
  phys_solve_shape(d->world, coordinates, bandwidth);
  if (rc) fprintf(stderr, "bench_step: %s\n", err);
  sim_free(d);
  return rc;
}

/* Seconds per step (wall and CPU) of the same bodies, welds and joints with no rows. */
static int bare_step(const Model *m, double *wall, double *cpu_s) {
  PhysSettings ps = {m->test.step, {m->test.gravity[0], m->test.gravity[1], m->test.gravity[2]}, 0};
  PhysWorld *w = phys_create(&ps);
  char err[256];
  if (!w || sim_add_bodies(m, w, err, sizeof err)) {
    phys_destroy(w);
    return -1;
  }
  for (int s = 0; s < 100; s++) phys_step(w, err, sizeof err);
  const double t0 = now(), c0 = cpu();
  for (int s = 0; s < STEPS; s++) phys_step(w, err, sizeof err);
  *wall = (now() - t0) / STEPS;
  *cpu_s = (cpu() - c0) / STEPS;
  phys_destroy(w);
  return 0;
}

/* Seconds (wall and CPU) of one sim_create, and of the first step after it (the row solver is
 * made there), each the median of `n` worlds; once_* the first world of the process (called
 * before any other: fresh memory, as a `ctbarig run` makes its one world). */
static int create_cost(const Model *m, int n, double *wall, double *cpu_s, double *first_wall, double *first_cpu,
                       double *once_wall, double *once_cpu) {
  double w[64], c[64], fw[64], fc[64];
  char err[512] = "";
  for (int i = 0; i < n; i++) {
    const double t0 = now(), c0 = cpu();
    SimData *d = sim_create(m, err, sizeof err);
    w[i] = now() - t0, c[i] = cpu() - c0;
    if (!d) {
      fprintf(stderr, "bench_step: %s\n", err);
      return -1;
    }
    const double t1 = now(), c1 = cpu();
    const int rc = sim_step(m, d, err, sizeof err);
    fw[i] = now() - t1, fc[i] = cpu() - c1;
    sim_free(d);
    if (rc) {
      fprintf(stderr, "bench_step: %s\n", err);
      return -1;
    }
  }
  *once_wall = w[0], *once_cpu = c[0];
  *wall = median(w, n), *cpu_s = median(c, n), *first_wall = median(fw, n), *first_cpu = median(fc, n);
  return 0;
}

/* The rig with the --set assignments and test.solver set (NULL: as it is). */
static Model *compile(const char *rig, char **sets, int nset, const char *solver) {
  SpecError err;
  Spec *spec = spec_load(rig, &err);
  char set[64];
  snprintf(set, sizeof set, "test.solver=%s", solver ? solver : "");
  int bad = !spec || spec_apply_sets(spec, "set", &err);
  for (int i = 0; !bad && i < nset; i++) bad = spec_set(spec, sets[i], &err) != 0;
  if (bad || (solver && spec_set(spec, set, &err))) {
    fprintf(stderr, "%s\n", err.msg);
    spec_free(spec);
    return NULL;
  }
  Model *m = model_compile(spec, &err);
  spec_free(spec);
  if (!m) fprintf(stderr, "%s\n", err.msg);
  return m;
}

int main(int argc, char **argv) {
  const char *rig = NULL;
  char *sets[32];
  int nset = 0, repeat = 7, steps_only = 0;
  for (int i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "--steps")) steps_only = 1;
    else if (!strcmp(argv[i], "--set") && i + 1 < argc && nset < 32) sets[nset++] = argv[++i];
    else if (!rig) rig = argv[i];
    else repeat = atoi(argv[i]);
  }
  if (!rig) {
    fprintf(stderr, "usage: bench_step RIG.yaml [REPEAT] [--steps] [--set KEY=VALUE ...]\n");
    return 1;
  }
  Model *m = compile(rig, sets, nset, NULL);
  if (!m) return 2;
  const int solvers = !steps_only && m->test.type != TEST_MODES;
  Model *ms = solvers ? compile(rig, sets, nset, "static") : NULL, *md = solvers ? compile(rig, sets, nset, "dynamic") : NULL;
  if (solvers && (!ms || !md)) return 2;
  double walls[64], cpus[64], swalls[64], scpus[64], fw[64], fc[64], bw[64], bc[64], ratio[64], sim = 0.0, ssim = 0.0;
  long steps = 0, iterations = 0, ssteps = 0, siterations = 0, tangents = 0, stangents = 0;
  long factorisations = 0, corrections = 0, sfactorisations = 0, scorrections = 0;
  int npoints = 0, snpoints = 0;
  int coordinates = 0, bandwidth = 0;
  double hfact = 0.0, hcorr = 0.0; /* the held steps' factorisations and corrections per step (the last run's) */
  const int n = repeat < 1 ? 1 : repeat > 64 ? 64 : repeat;
  double cw = 0, cc = 0, sw = 0, sc = 0, ow = 0, oc = 0;
  if (!steps_only && create_cost(m, n < 15 ? 15 : n, &cw, &cc, &sw, &sc, &ow, &oc)) return 3;
  for (int i = 0; i < n; i++) {
    if (solvers && run_test(ms, &swalls[i], &scpus[i], &ssim, &ssteps, &siterations, &stangents, &snpoints,
                              &sfactorisations, &scorrections)) return 3;
    if (!steps_only && run_test(solvers ? md : m, &walls[i], &cpus[i], &sim, &steps, &iterations, &tangents, &npoints,
                                   &factorisations, &corrections))
      return 3;
    if (full_step(m, &fw[i], &fc[i], &coordinates, &bandwidth, &hfact, &hcorr) || bare_step(m, &bw[i], &bc[i])) return 3;
    ratio[i] = fc[i] / bc[i];
  }
  int rows = 0;
  for (int e = 0; e < m->nelem; e++) rows += 6;
  for (int f = 0; f < m->nforce; f++) rows += model_force_rows(&m->force[f]);
  rows += m->nactuator;
  if (!steps_only) {
    printf("%s: %d bodies, %d rows, a %d-coordinate system of half bandwidth %d; medians over %d runs\n", m->rig,
           m->nbody, rows, coordinates, bandwidth, n);
    if (solvers)
      printf("  whole test, static:  %.4f s wall, %.4f s CPU, %ld Newton iterations (%ld tangents) over %d points, "
             "%.2f (%.2f) per point\n", median(swalls, n), median(scpus, n), siterations, stangents, snpoints,
             snpoints ? (double)siterations / snpoints : 0.0, snpoints ? (double)stangents / snpoints : 0.0);
    printf("  whole test%s: %.4f s wall, %.4f s CPU for %ld steps (%.4g s simulated), real-time factor %.1f\n",
           solvers ? ", dynamic" : "", median(walls, n), median(cpus, n), steps, sim, sim / median(walls, n));
    printf("    its row solve: %ld factorisations (%.3f per step), %ld corrections (%.3f per step)\n", factorisations,
           steps ? (double)factorisations / steps : 0.0, corrections, steps ? (double)corrections / steps : 0.0);
    if (solvers)
      printf("  static / dynamic whole test: %.4f (CPU), %.4f (wall)\n", median(scpus, n) / median(cpus, n),
             median(swalls, n) / median(walls, n));
    printf("  sim_create: %.3f ms wall, %.3f ms CPU (the process's first: %.3f / %.3f ms); its first step (makes the "
           "row solver): %.3f ms wall, %.3f ms CPU\n", 1e3 * cw, 1e3 * cc, 1e3 * ow, 1e3 * oc, 1e3 * sw, 1e3 * sc);
  } else {
    printf("%s: %d bodies, %d elements, %d rows, %d coordinates, half bandwidth %d; medians over %d runs\n", m->rig,
           m->nbody, m->nelem, rows, coordinates, bandwidth, n);
  }
  printf("  per step:   %.2f us with the elements, %.2f us for the bare bodies (CPU), ratio %.3f; wall %.2f / %.2f us\n",
         1e6 * median(fc, n), 1e6 * median(bc, n), median(ratio, n), 1e6 * median(fw, n), 1e6 * median(bw, n));
  printf("  per held step: %.4f factorisations, %.4f corrections\n", hfact, hcorr);
  model_free(m);
  model_free(ms);
  model_free(md);
  return 0;
}
