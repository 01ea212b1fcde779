/* bench_step.c: a rig's whole test with the static and the dynamic solver, and the per-step
 * cost against the same bodies in Bullet with no elements (built as build/bench_step; tools/bench
 * runs it; a benchmark, never a test).
 *
 *   bench_step RIG.yaml [REPEAT]
 * prints, as medians over REPEAT runs: the wall and CPU time of the rig's whole test with
 * test.solver static (its Newton iterations) and dynamic (its steps and real-time factor), the
 * cost per step of the full model (elements, actuators, direct solve) held at its start, and
 * the cost per step of a world with the same bodies, welds and joints and no rows at all. */
#include <stdio.h>
#include <stdlib.h>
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
static int run_test(const Model *m, double *wall, double *cpu_s, double *sim, long *steps, long *iterations) {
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
  *iterations = 0;
  for (int k = 0; d && k < d->npoint; k++) *iterations += d->point[k].iterations;
  if (rc) fprintf(stderr, "bench_step: %s\n", err);
  channels_free(&ch);
  sim_free(d);
  return rc;
}

/* Seconds per step of the full model held at its start (gravity on), and the shape of its
 * linear system. */
static double full_step(const Model *m, int *coordinates, int *bandwidth) {
  char err[512] = "";
  SimData *d = sim_create(m, err, sizeof err);
  if (!d) return -1.0;
  for (int i = 0; i < m->nbody; i++)
    for (int k = 0; k < 3; k++) d->ext[i][k] = m->body[i].fixed ? 0.0 : m->body[i].mass * m->test.gravity[k];
  for (int s = 0; s < 100; s++) sim_step(m, d, err, sizeof err);
  const double t0 = now();
  for (int s = 0; s < STEPS; s++)
    if (sim_step(m, d, err, sizeof err)) break;
  const double dt = (now() - t0) / STEPS;
  phys_solve_shape(d->world, coordinates, bandwidth);
  sim_free(d);
  return dt;
}

/* Seconds per step of the same bodies, welds and joints with no rows. */
static double bare_step(const Model *m) {
  PhysSettings ps = {m->test.step, {m->test.gravity[0], m->test.gravity[1], m->test.gravity[2]}, 0};
  PhysWorld *w = phys_create(&ps);
  char err[256];
  if (!w || sim_add_bodies(m, w, err, sizeof err)) {
    phys_destroy(w);
    return -1.0;
  }
  for (int s = 0; s < 100; s++) phys_step(w, err, sizeof err);
  const double t0 = now();
  for (int s = 0; s < STEPS; s++) phys_step(w, err, sizeof err);
  const double dt = (now() - t0) / STEPS;
  phys_destroy(w);
  return dt;
}

/* The rig with test.solver set (NULL: as it is). */
static Model *compile(const char *rig, const char *solver) {
  SpecError err;
  Spec *spec = spec_load(rig, &err);
  char set[64];
  snprintf(set, sizeof set, "test.solver=%s", solver ? solver : "");
  if (!spec || spec_apply_sets(spec, "set", &err) || (solver && spec_set(spec, set, &err))) {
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
  if (argc < 2) {
    fprintf(stderr, "usage: bench_step RIG.yaml [REPEAT]\n");
    return 1;
  }
  const int repeat = argc > 2 ? atoi(argv[2]) : 7;
  Model *m = compile(argv[1], NULL);
  if (!m) return 2;
  const int solvers = m->test.type != TEST_MODES;
  Model *ms = solvers ? compile(argv[1], "static") : NULL, *md = solvers ? compile(argv[1], "dynamic") : NULL;
  if (solvers && (!ms || !md)) return 2;
  double walls[64], cpus[64], swalls[64], scpus[64], fulls[64], bares[64], sim = 0.0, ssim = 0.0;
  long steps = 0, iterations = 0, ssteps = 0, siterations = 0;
  int coordinates = 0, bandwidth = 0;
  const int n = repeat < 1 ? 1 : repeat > 64 ? 64 : repeat;
  for (int i = 0; i < n; i++) {
    if (solvers && run_test(ms, &swalls[i], &scpus[i], &ssim, &ssteps, &siterations)) return 3;
    if (run_test(solvers ? md : m, &walls[i], &cpus[i], &sim, &steps, &iterations)) return 3;
    fulls[i] = full_step(m, &coordinates, &bandwidth);
    bares[i] = bare_step(m);
  }
  const double wall = median(walls, n), cpu_s = median(cpus, n), full = median(fulls, n), bare = median(bares, n);
  int rows = 0;
  for (int e = 0; e < m->nelem; e++) rows += 6;
  for (int f = 0; f < m->nforce; f++) rows += model_force_rows(&m->force[f]);
  rows += m->nactuator;
  printf("%s: %d bodies, %d rows, a %d-coordinate system of half bandwidth %d; medians over %d runs\n", m->rig,
         m->nbody, rows, coordinates, bandwidth, n);
  if (solvers)
    printf("  whole test, static:  %.4f s wall, %.4f s CPU, %ld Newton iterations over %d points\n", median(swalls, n),
           median(scpus, n), siterations, m->test.type == TEST_WHEEL_TRAVEL ? m->test.points + 1 : 0);
  printf("  whole test%s: %.4f s wall, %.4f s CPU for %ld steps (%.4g s simulated), real-time factor %.1f\n",
         solvers ? ", dynamic" : "", wall, cpu_s, steps, sim, sim / wall);
  printf("  per step:   %.1f us with the elements, %.1f us for the bare bodies, ratio %.2f\n", 1e6 * full, 1e6 * bare,
         full / bare);
  model_free(m);
  model_free(ms);
  model_free(md);
  return 0;
}
