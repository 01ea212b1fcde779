/* rig_run.h: compiling and running a rig in memory, for the rig-level tests. */
#ifndef CTBARIG_TESTS_RIG_RUN_H
#define CTBARIG_TESTS_RIG_RUN_H

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "model/model.h"
#include "scenario/scenario.h"
#include "sim/sim.h"
#include "spec/spec.h"

/* The rig file with its own `set:` list and then `sets` applied; NULL (message printed) on error. */
static inline Model *rig_compile(const char *rig, const char *const *sets, int nset) {
  SpecError err;
  Spec *spec = spec_load(rig, &err);
  if (!spec) {
    fprintf(stderr, "%s\n", err.msg);
    return NULL;
  }
  if (spec_apply_sets(spec, "set", &err)) fprintf(stderr, "%s\n", err.msg);
  for (int i = 0; i < nset; i++)
    if (spec_set(spec, sets[i], &err)) fprintf(stderr, "%s\n", err.msg);
  Model *m = model_compile(spec, &err);
  if (!m) fprintf(stderr, "%s\n", err.msg);
  spec_free(spec);
  return m;
}

/* The rig's test into ch (initialised here) and kpi; 1 when it ran and settled. */
static inline int rig_run(const Model *m, Channels *ch, KpiSet *kpi, ScenarioResult *res) {
  char err[512] = "";
  channels_init(ch);
  SimData *d = sim_create(m, err, sizeof err);
  const int ok = d && scenario_run(m, d, NULL, ch, kpi, res, err, sizeof err) == 0 && res->settled;
  if (!ok) fprintf(stderr, "run failed: %s\n", err);
  sim_free(d);
  return ok;
}

/* A rig's test run in memory: compiled with `sets`, run, the model freed; ok is 1 when it ran
 * and settled. The caller frees ch. */
typedef struct {
  Channels ch;
  KpiSet kpi;
  ScenarioResult res;
  int ok;
} RigRun;

static inline RigRun rig_run_with(const char *rig, const char *const *sets, int nset) {
  RigRun r;
  memset(&r, 0, sizeof r);
  Model *m = rig_compile(rig, sets, nset);
  r.ok = m && rig_run(m, &r.ch, &r.kpi, &r.res);
  if (!m) channels_init(&r.ch);
  model_free(m);
  return r;
}

/* Value of channel `name` in row r of ch (SI), NAN if absent. */
static inline double rig_channel(const Channels *ch, size_t r, const char *name) {
  const int c = channels_find(ch, name);
  return c < 0 || r >= ch->rows ? NAN : ch->data[r * (size_t)ch->nchan + (size_t)c];
}

static inline double rig_kpi(const KpiSet *k, const char *name) {
  const Kpi *p = kpi_find(k, name);
  return p ? p->value : NAN;
}

#endif
