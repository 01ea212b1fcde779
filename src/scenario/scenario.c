/* scenario.c: picks the rig driver of the model's test type. */
#include "scenario/scenario.h"

int scenario_run(const Model *m, SimData *d, const ScenarioHooks *hooks, Channels *ch,
                 KpiSet *kpi, ScenarioResult *result, char *err, size_t errlen) {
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
