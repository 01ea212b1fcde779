/* scenario.c: picks the rig driver of the model's test type; what the drivers share. */
#include "scenario/scenario.h"

void scenario_log_point(FILE *log, int index, const char *input, const char *unit, double scale, const SimPoint *p) {
  char what[32];
  if (index < 0) snprintf(what, sizeof what, "design");
  else snprintf(what, sizeof what, "point %d", index);
  fprintf(log, "  %s: %s = %.6g %s, ", what, input, p->input * scale, unit);
  if (p->twist_buckled > 0)
    fprintf(log, "%s, NOT settled: an unstable equilibrium, %d beam element%s past torsional buckling (the "
            "first: element %d; the twist row's tangent, compression and Wagner's term included, not positive), "
            "equilibrium residual %.3g\n", p->method == SIM_POINT_STATIC ? "static" : "dynamic", p->twist_buckled,
            p->twist_buckled == 1 ? "" : "s", p->buckled_element, p->force_residual);
  else if (p->method == SIM_POINT_STATIC)
    fprintf(log, "static, %d Newton iterations (%d tangents), equilibrium residual %.3g, correction %.3g\n",
            p->iterations, p->tangents, p->force_residual, p->correction);
  else if (p->fallback)
    fprintf(log, "the static solver did not converge (%d Newton iterations, last correction %.3g): settled "
            "dynamically instead, held %ld steps, equilibrium residual %.3g%s\n", p->iterations, p->correction,
            p->steps, p->force_residual, p->settled ? "" : ", NOT settled");
  else
    fprintf(log, "dynamic, held %ld steps, equilibrium residual %.3g%s\n", p->steps, p->force_residual,
            p->settled ? "" : ", NOT settled");
}

int scenario_run(const Model *m, SimData *d, const ScenarioHooks *hooks, Channels *ch,
                 KpiSet *kpi, ScenarioResult *result, char *err, size_t errlen) {
  for (int i = 0; hooks && hooks->log && i < m->nwarning; i++) fprintf(hooks->log, "%s\n", m->warning[i]);
  switch (m->test.type) {
    case TEST_MODES:
      return scenario_modes(m, d, hooks, ch, kpi, result, err, errlen);
    case TEST_WHEEL_TRAVEL:
      return scenario_wheel_travel(m, d, hooks, ch, kpi, result, err, errlen);
    case TEST_STATIC_LOAD:
      break;
  }
  return scenario_static_load(m, d, hooks, ch, kpi, result, err, errlen);
}
