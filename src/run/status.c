/* status.c (run): what a run that did not settle says in summary.json and on stderr: which
 * point (and its input) failed and by which criterion (or that it is an unstable equilibrium,
 * a beam past torsional buckling), not only that one did; and the KPI a run could not compute. */
#include <math.h>
#include <stdio.h>

#include "run/run.h"

/* The first point that did not pass its equilibrium test, or -1. */
static int first_unsettled(const ScenarioResult *r) {
  for (int k = 0; r->point && k < r->npoint; k++)
    if (!r->point[k].settled) return k;
  return -1;
}

void run_unsettled_message(const Model *m, const ScenarioResult *r, char *msg, size_t len) {
  const ModelTest *t = &m->test;
  const int wheel = t->type == TEST_WHEEL_TRAVEL;
  const char *limit = wheel ? "test.settle.max_time" : "test.max_time";
  const int k = first_unsettled(r);
  char where[160], why[200];
  double residual = r->force_residual;
  if (k < 0) snprintf(where, sizeof where, "the run");
  else if (wheel && k == 0) snprintf(where, sizeof where, "the design position (travel 0 mm)");
  else if (wheel) snprintf(where, sizeof where, "point %d of %d (travel %+.4g mm)", k, t->points, 1e3 * r->point[k].input);
  else snprintf(where, sizeof where, "the static load (load factor %.4g)", r->point[k].input);
  if (k >= 0) residual = r->point[k].force_residual;
  if (k >= 0 && r->point[k].twist_buckled > 0) {
    snprintf(msg, len, "%s is an unstable equilibrium: %d beam element%s past torsional buckling (the first: element "
             "%d), equilibrium residual %.3g", where, r->point[k].twist_buckled, r->point[k].twist_buckled == 1 ? "" : "s",
             r->point[k].buckled_element, residual);
    return;
  }
  if (residual >= t->settle_force)
    snprintf(why, sizeof why, "equilibrium residual %.3g (settle.force %.3g)", residual, t->settle_force);
  else if (r->velocity_residual >= t->settle_velocity)
    snprintf(why, sizeof why, "still moving at %.3g mm/s (settle.velocity %.3g mm/s)", 1e3 * r->velocity_residual,
             1e3 * t->settle_velocity);
  else if (r->angular_residual >= t->settle_angular)
    snprintf(why, sizeof why, "still turning at %.3g deg/s (settle.angular_velocity %.3g deg/s)",
             r->angular_residual * 180 / M_PI, t->settle_angular * 180 / M_PI);
  else
    snprintf(why, sizeof why, "equilibrium residual %.3g (settle.force %.3g), not calm for test.settle.steps in a row",
             residual, t->settle_force);
  snprintf(msg, len, "%s did not settle within %s: %s", where, limit, why);
}

const char *run_nonfinite_kpi(const KpiSet *kpi) {
  for (int i = 0; i < kpi->n; i++)
    if (!isfinite(kpi->kpi[i].value)) return kpi->kpi[i].name;
  return NULL;
}
