/* test_agreement.c: the static solver against dynamic settling on every shipped rig (issue 12,
 * "agreement"): the same model's equilibria, found by Newton and by settling in time.
 *
 * Each rig of rigs/ (but the modes rig, which has no equilibria) runs twice: test.solver:
 * static, and test.solver: dynamic settled to an equilibrium residual of 1e-8 (1e-7 for the
 * linear ±2 mm rig, whose unloaded points rest on the residual's floor there; the rigs' own
 * 1e-6 leaves the dampers' creep in the trailing-arm force's peak to peak, 1.9e-5 of it). Both
 * must settle, every KPI of the static run must be within 1e-5 of the dynamic run's (settle_time_s
 * is the dynamic run's own and not a property of the equilibrium), and every channel at the
 * equilibria within 1e-4 of its scale: at every quasi-static point of a wheel travel, at the end
 * of a static load (the dynamic run's ramp is not an equilibrium). A channel's scale is its range
 * over the dynamic run, at least 1e-3 of the largest range of a channel of its unit (a moment in
 * N m also against the forces in N at 1 m): channels that are zero by the rig's symmetry, such as
 * the roll torque of parallel travel, are compared on the scale of what the rig measures in that
 * unit. Left out, because they measure the dynamics, not the equilibrium: time, max_speed,
 * residual, force_residual and the dampers' force and velocity (zero at rest). */
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "files.h"
#include "rig_run.h"

#define RIGS CTBARIG_SOURCE_DIR "/rigs/"

typedef struct {
  Channels ch;
  KpiSet kpi;
  ScenarioResult res;
  long steps, iterations;
} Run;

static int run(const char *rig, const char *const *sets, int nset, Run *r) {
  memset(r, 0, sizeof *r);
  channels_init(&r->ch);
  Model *m = rig_compile(rig, sets, nset);
  if (!m) return 0;
  char err[512] = "";
  SimData *d = sim_create(m, err, sizeof err);
  const int ok = d && scenario_run(m, d, NULL, &r->ch, &r->kpi, &r->res, err, sizeof err) == 0 && r->res.settled;
  if (!ok) fprintf(stderr, "%s: %s\n", rig, err[0] ? err : "not settled");
  for (int k = 0; d && k < d->npoint; k++) r->iterations += d->point[k].iterations;
  r->steps = d ? d->steps : 0;
  sim_free(d);
  model_free(m);
  return ok;
}

static int dynamics_only(const char *name) {
  static const char *const skip[] = {"time", "max_speed", "residual", "force_residual", NULL};
  for (int i = 0; skip[i]; i++)
    if (strcmp(name, skip[i]) == 0) return 1;
  return strncmp(name, "damper_", 7) == 0 && (strstr(name, "_force") || strstr(name, "_velocity"));
}

static double range(const Channels *ch, int c) {
  double lo = INFINITY, hi = -INFINITY;
  for (size_t r = 0; r < ch->rows; r++) {
    const double v = ch->data[r * (size_t)ch->nchan + (size_t)c];
    lo = fmin(lo, v), hi = fmax(hi, v);
  }
  return ch->rows ? hi - lo : 0.0;
}

/* The largest range over the run of a channel in `unit` (N m: also the N channels at 1 m). */
static double unit_range(const Channels *ch, const char *unit) {
  double top = 0.0;
  for (int c = 0; c < ch->nchan; c++) {
    if (dynamics_only(ch->def[c].name)) continue;
    const int same = strcmp(ch->def[c].unit, unit) == 0, force = strcmp(unit, "N m") == 0 && !strcmp(ch->def[c].unit, "N");
    if (same || force) top = fmax(top, range(ch, c));
  }
  return top;
}

static void agree(const char *file) {
  char rig[600];
  snprintf(rig, sizeof rig, "%s%s", RIGS, file);
  Model *probe = rig_compile(rig, NULL, 0);
  if (!probe) {
    CHECK(0);
    return;
  }
  const TestType type = probe->test.type;
  model_free(probe);
  if (type == TEST_MODES) {
    printf("agreement, %s: a modes rig, no equilibria to solve\n", file);
    return;
  }
  const int travel = type == TEST_WHEEL_TRAVEL, linear = strstr(file, "_linear") != NULL;
  const char *stat[] = {"test.solver=static"};
  const char *dyn[] = {"test.solver=dynamic", linear ? "test.settle.force=1e-7" : "test.settle.force=1e-8",
                       travel ? "test.settle.max_time=20" : "test.max_time=30"};
  Run s, d;
  const int ok_s = run(rig, stat, 1, &s), ok_d = run(rig, dyn, 3, &d);
  CHECK(ok_s && ok_d);
  double worst_kpi = 0.0, worst_ch = 0.0;
  const char *kpi_at = "", *ch_at = "";
  for (int i = 0; i < s.kpi.n; i++) {
    const Kpi *k = &s.kpi.kpi[i], *o = kpi_find(&d.kpi, k->name);
    if (!o && strcmp(k->name, "roll_centre_height_force_mm") == 0) continue; /* a slope over the static load steps */
    CHECK(o != NULL);
    if (!o) continue;
    const double rel = fabs(k->value - o->value) / fabs(o->value);
    CHECK(rel <= 1e-5);
    if (rel > 1e-5) fprintf(stderr, "%s: KPI %s static %.10g dynamic %.10g\n", file, k->name, k->value, o->value);
    if (rel >= worst_kpi) worst_kpi = rel, kpi_at = k->name;
  }
  const size_t rows = travel ? s.ch.rows : 1;
  CHECK(!travel || s.ch.rows == d.ch.rows);
  CHECK(s.ch.nchan == d.ch.nchan);
  for (int c = 0; c < s.ch.nchan && c < d.ch.nchan && (!travel || s.ch.rows == d.ch.rows); c++) {
    if (dynamics_only(s.ch.def[c].name)) continue;
    const double scale = fmax(range(&d.ch, c), 1e-3 * unit_range(&d.ch, s.ch.def[c].unit));
    for (size_t k = 0; k < rows; k++) {
      const size_t rs = travel ? k : s.ch.rows - 1, rd = travel ? k : d.ch.rows - 1;
      const double a = s.ch.data[rs * (size_t)s.ch.nchan + (size_t)c], b = d.ch.data[rd * (size_t)d.ch.nchan + (size_t)c];
      const double rel = scale > 0.0 ? fabs(a - b) / scale : fabs(a - b);
      CHECK(rel <= 1e-4);
      if (rel > 1e-4) fprintf(stderr, "%s: %s row %zu static %.10g dynamic %.10g\n", file, s.ch.def[c].name, k, a, b);
      if (rel >= worst_ch) worst_ch = rel, ch_at = s.ch.def[c].name;
    }
  }
  printf("agreement, %s: static %ld Newton iterations, dynamic %ld steps; KPIs within %.2g (%s), channels within "
         "%.2g of their scale (%s)\n", file, s.iterations, d.steps, worst_kpi, kpi_at, worst_ch, ch_at);
  channels_free(&s.ch), channels_free(&d.ch);
}

static int by_name(const void *a, const void *b) { return strcmp(*(const char *const *)a, *(const char *const *)b); }

int main(void) {
  DIR *dir = opendir(RIGS);
  CHECK(dir != NULL);
  char *names[64];
  int n = 0;
  for (struct dirent *e; dir && (e = readdir(dir)) && n < 64;) {
    const size_t len = strlen(e->d_name);
    if (len < 6 || strcmp(e->d_name + len - 5, ".yaml")) continue;
    char path[600];
    snprintf(path, sizeof path, "%s%s", RIGS, e->d_name);
    char *text = read_file(path);
    const int is_rig = text && (strncmp(text, "rig:", 4) == 0 || strstr(text, "\nrig:"));
    free(text);
    if (is_rig) names[n++] = strdup(e->d_name);
  }
  if (dir) closedir(dir);
  qsort(names, (size_t)n, sizeof *names, by_name);
  CHECK(n >= 8); /* the shipped rigs */
  for (int i = 0; i < n; i++) {
    agree(names[i]);
    free(names[i]);
  }
  return check_report("test_agreement");
}
