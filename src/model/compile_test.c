/* compile_test.c: the `test:` block of a rig file -> ModelTest and loads. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/compile.h"

#define MAX_STEPS 1e9 /* a run longer than this is a mistake in step or max_time */
#define SETTLE_FORCE_DEFAULT 1e-6 /* test.settle.force: the equilibrium residual of a settled state */
#define SETTLE_CORRECTION_DEFAULT 1e-12 /* test.settle.correction: the static solver's last correction, of the model's size */

/* A load's `node` (a beam node: it acts at the node's anchor on the axis) or `point` (a
 * template's hardpoint, e.g. axle.wheel_centre_L). */
static int compile_load_at(Compiler *c, const SpecNode *item, ModelLoad *l) {
  const int has_node = spec_get(item, "node") != NULL, has_point = spec_get(item, "point") != NULL;
  if (has_node == has_point)
    return spec_fail(c->err, c->spec, item, "a load needs either 'node' (BEAM.start, BEAM.end, BEAM.nodeN) or 'point'");
  if (has_node) {
    if (compile_node(c, item, "node", &l->body)) return -1;
    v3_copy(l->at, c->m->body[l->body].anchor);
    return 0;
  }
  const char *name;
  if (spec_string(c->spec, item, "point", 1, &name, c->err)) return -1;
  const int p = model_find_point(c->m, name);
  if (p < 0) {
    char msg[200];
    snprintf(msg, sizeof msg, "no point '%s' (a template's hardpoint, e.g. axle.wheel_centre_L)", name);
    return compile_fail_at(c, item, "point", msg);
  }
  l->body = c->m->point[p].body;
  v3_copy(l->at, c->m->point[p].p);
  return 0;
}

static int compile_loads(Compiler *c, const SpecNode *test) {
  static const char *const keys[] = {"node", "point", "force", "moment", NULL};
  const SpecNode *list = compile_seq(c, test, "loads", 1);
  if (!list) return -1;
  Model *m = c->m;
  m->load = calloc((size_t)list->n, sizeof *m->load);
  m->nload = list->n;
  for (int i = 0; i < list->n; i++) {
    const SpecNode *item = list->items[i];
    ModelLoad *l = &m->load[i];
    if (spec_check_keys(c->spec, item, "load", keys, c->err) || compile_load_at(c, item, l)) return -1;
    if (spec_vector(c->spec, item, "force", 0, 3, l->force, c->err) < 0 ||
        spec_vector(c->spec, item, "moment", 0, 3, l->moment, c->err) < 0)
      return -1;
    v3_scale(l->moment, l->moment, MM); /* N mm -> N m */
    if (v3_norm(l->force) == 0.0 && v3_norm(l->moment) == 0.0)
      return spec_fail(c->err, c->spec, item, "a load needs a non-zero 'force' (N) or 'moment' (N mm)");
    if (m->body[model_root(m, l->body)].fixed)
      return compile_fail_at(c, item, spec_get(item, "node") ? "node" : "point", "the load acts on a clamped or fixed body");
  }
  ModelLoad *first = &m->load[0];
  m->test.probe_body = first->body;
  v3_copy(m->test.probe_at, first->at);
  m->test.probe_is_rotation = v3_norm(first->force) == 0.0;
  const double *dir = m->test.probe_is_rotation ? first->moment : first->force;
  v3_scale(m->test.probe_dir, dir, 1.0 / v3_norm(dir));
  return 0;
}

/* test.record_every from output_step (s), which must be a whole multiple of test.step. */
static int compile_record_every(Compiler *c, const SpecNode *test, ModelTest *t, double output_step) {
  t->record_every = (int)floor(output_step / t->step + 1e-6);
  if (t->record_every < 1 || fabs(t->record_every * t->step - output_step) > 1e-9 * output_step)
    return compile_fail_at(c, test, "output_step", "output_step must be a whole multiple of step");
  return 0;
}

/* The `settle:` block: every free body slower than velocity (mm/s) and angular_velocity
 * (deg/s) for `steps` steps in a row (default default_steps), and then in equilibrium: the
 * equilibrium residual (sim/equilibrium.c) below `force` (relative, default
 * SETTLE_FORCE_DEFAULT); `extra` (may be NULL) is the test's own required key (> 0, into
 * *extra_value). */
static int compile_settle(Compiler *c, const SpecNode *test, ModelTest *t, const char *extra, double *extra_value,
                          int default_steps) {
  const char *const keys[] = {"velocity", "angular_velocity", "force", "correction", "steps", extra, NULL};
  const SpecNode *settle = spec_get(test, "settle");
  if (!settle) return spec_fail(c->err, c->spec, test, "missing required key 'settle'");
  t->settle_force = SETTLE_FORCE_DEFAULT;
  t->settle_correction = SETTLE_CORRECTION_DEFAULT;
  if (spec_check_keys(c->spec, settle, "test.settle", keys, c->err) ||
      compile_positive(c, settle, "velocity", 1, 0, &t->settle_velocity) ||
      compile_positive(c, settle, "angular_velocity", 1, 0, &t->settle_angular) ||
      compile_positive(c, settle, "force", 0, 0, &t->settle_force) < 0 ||
      compile_positive(c, settle, "correction", 0, 0, &t->settle_correction) < 0 ||
      (extra && compile_positive(c, settle, extra, 1, 0, extra_value)))
    return -1;
  t->settle_velocity *= MM;
  t->settle_angular *= DEG;
  t->settle_steps = default_steps;
  if (spec_int(c->spec, settle, "steps", 0, &t->settle_steps, c->err) < 0) return -1;
  if (t->settle_steps < 1) return compile_fail_at(c, settle, "steps", "steps must be >= 1");
  return 0;
}

/* test.solver: how the test's equilibria are found, static (Newton, the default) or dynamic
 * (settling in time); test.integrator (static_load only, with_integrator): implicit (default)
 * or explicit (the bench's explicit forces, dynamic only). `solver: implicit|explicit` was the
 * integrator's old spelling: refused with the new one. */
static int compile_solver(Compiler *c, const SpecNode *test, ModelTest *t, int with_integrator) {
  static const char *const solvers[] = {"static", "dynamic", NULL};
  static const char *const integrators[] = {"implicit", "explicit", NULL};
  const SpecNode *sv = spec_get(test, "solver");
  if (sv && sv->kind == SPEC_SCALAR && (strcmp(sv->text, "implicit") == 0 || strcmp(sv->text, "explicit") == 0)) {
    char msg[240];
    snprintf(msg, sizeof msg, "solver is static or dynamic (how the equilibria are found); the time integrator is "
             "'integrator: %s'%s", sv->text, with_integrator ? "" : " (static_load only)");
    return compile_fail_at(c, test, "solver", msg);
  }
  int solver = 0, integrator = 0;
  if (spec_enum(c->spec, test, "solver", 0, solvers, &solver, c->err) < 0) return -1;
  if (with_integrator && spec_enum(c->spec, test, "integrator", 0, integrators, &integrator, c->err) < 0) return -1;
  t->static_solver = solver == 0;
  t->solver = (SolverMethod)integrator;
  if (t->static_solver && t->solver == SOLVER_EXPLICIT)
    return compile_fail_at(c, test, "integrator", "integrator: explicit steps in time: it needs solver: dynamic");
  return 0;
}

static int compile_static_load(Compiler *c, const SpecNode *test) {
  static const char *const keys[] = {"type", "solver", "integrator", "step", "output_step", "ramp", "max_time",
                                     "settle", "gravity", "loads", NULL};
  if (spec_check_keys(c->spec, test, "test", keys, c->err)) return -1;
  ModelTest *t = &c->m->test;
  if (compile_solver(c, test, t, 1)) return -1;
  if (compile_positive(c, test, "step", 1, 0, &t->step) || compile_positive(c, test, "ramp", 1, 1, &t->ramp) ||
      compile_positive(c, test, "max_time", 1, 0, &t->max_time))
    return -1;
  if (t->max_time <= t->ramp) return compile_fail_at(c, test, "max_time", "max_time must be longer than ramp");
  if (t->step > t->max_time) return compile_fail_at(c, test, "step", "step is longer than max_time");
  if (t->max_time / t->step > MAX_STEPS) {
    char msg[160];
    snprintf(msg, sizeof msg, "max_time / step is %.3g steps, more than %.0e", t->max_time / t->step, MAX_STEPS);
    return compile_fail_at(c, test, "max_time", msg);
  }
  double output_step = t->step;
  if (compile_positive(c, test, "output_step", 0, 0, &output_step) < 0) return -1;
  if (output_step > t->max_time) return compile_fail_at(c, test, "output_step", "output_step is longer than max_time");
  if (compile_record_every(c, test, t, output_step) || compile_settle(c, test, t, NULL, NULL, 10))
    return -1;
  if (spec_vector(c->spec, test, "gravity", 0, 3, t->gravity, c->err) < 0) return -1;
  v3_scale(t->gravity, t->gravity, MM);
  if (c->m->nwheel == 2) { /* a K&C rig's pads hold the wheels (centres or tyres) at their design height */
    c->m->nactuator = 2;
    for (int a = 0; a < 2; a++) {
      c->m->actuator[a].point = c->m->wheel[a].pad_point;
      c->m->actuator[a].k = 1e9;
    }
  }
  return compile_loads(c, test);
}

static int compile_modes(Compiler *c, const SpecNode *test) {
  static const char *const keys[] = {"type", "count", NULL};
  if (spec_check_keys(c->spec, test, "test", keys, c->err)) return -1;
  ModelTest *t = &c->m->test;
  if (spec_int(c->spec, test, "count", 1, &t->modes, c->err)) return -1;
  if (t->modes < 1 || t->modes > 50) return compile_fail_at(c, test, "count", "count must be 1 to 50");
  int supported = 0, welded = 0;
  for (int i = 0; i < c->m->nbody; i++) supported |= c->m->body[i].fixed, welded |= c->m->body[i].weld >= 0;
  if (welded || c->m->nforce > 0)
    return spec_fail(c->err, c->spec, test, "modes are computed for beams and their supports only (no welded parts or "
                     "force elements, e.g. a ctba, yet)");
  if (!supported)
    return spec_fail(c->err, c->spec, test, "modes needs at least one support (free-free modes are not supported)");
  t->step = 1e-3; /* the world is built but never stepped */
  t->record_every = 1;
  return 0;
}

/* The input of a wheel_travel test: sine or ramp of `amplitude`, a table, or (input: file) a
 * load-case file with a point per row. Travel roll takes degrees where the others take mm. */
static int compile_travel_input(Compiler *c, const SpecNode *test, ModelTest *t) {
  const int roll = t->travel == TRAVEL_ROLL;
  const double unit = roll ? DEG : MM;
  const char *what = roll ? "roll deg" : "travel mm";
  const SpecNode *table = spec_get(test, "table"), *file = spec_get(test, "file");
  if (t->input != INPUT_FILE && file) return compile_fail_at(c, test, "file", "'file' applies to input: file only");
  if (t->input == INPUT_FILE) {
    static const char *const none[] = {"amplitude", "table", "points", "frequency", NULL};
    for (int k = 0; none[k]; k++)
      if (spec_get(test, none[k])) {
        char msg[160];
        snprintf(msg, sizeof msg, "'%s' does not apply to input: file (a point per row of the file)", none[k]);
        return compile_fail_at(c, test, none[k], msg);
      }
    if (roll) return compile_fail_at(c, test, "input", "travel: roll takes input sine, ramp or table (a roll angle)");
    return compile_load_cases(c, test, t);
  }
  if (t->input == INPUT_TABLE) {
    if (!table) {
      char msg[120];
      snprintf(msg, sizeof msg, "input: table needs a 'table' of [time s, %s] rows", what);
      return spec_fail(c->err, c->spec, test, "%s", msg);
    }
    if (spec_get(test, "amplitude")) return compile_fail_at(c, test, "amplitude", "'amplitude' does not apply to input: table");
    if (compile_table_node(c, table, 1.0, unit, &t->input_table)) return -1;
    if (t->input_table.x[0] != 0.0) return spec_fail(c->err, c->spec, table, "the input table must start at time 0");
    t->period = t->input_table.x[t->input_table.n - 1];
    for (int i = 0; i < t->input_table.n; i++) t->amplitude = fmax(t->amplitude, fabs(t->input_table.y[i]));
  } else {
    if (table) return compile_fail_at(c, test, "table", "'table' applies to input: table only");
    if (compile_positive(c, test, "amplitude", 1, 0, &t->amplitude)) return -1;
    t->amplitude *= unit;
  }
  if (roll && t->amplitude >= 20.0 * DEG)
    return compile_fail_at(c, test, roll && t->input == INPUT_TABLE ? "table" : "amplitude",
                           "a roll angle of 20 deg or more: the roll input is in deg");
  return 0;
}

static int compile_wheel_travel(Compiler *c, const SpecNode *test) {
  static const char *const keys[] = {"type", "travel", "amplitude", "input", "table", "file", "points", "period",
                                     "frequency", "output_step", "step", "settle", "gravity",
                                     "actuator_stiffness", "solver", NULL};
  static const char *const travels[] = {"opposite", "parallel", "single", "roll", NULL};
  static const char *const inputs[] = {"sine", "ramp", "table", "file", NULL};
  Model *m = c->m;
  ModelTest *t = &m->test;
  if (spec_check_keys(c->spec, test, "test", keys, c->err)) return -1;
  if (m->nwheel != 2)
    return spec_fail(c->err, c->spec, test, "wheel_travel needs a model with two wheels (a 'ctba')");
  if (compile_solver(c, test, t, 0)) return -1;
  int travel, input = 0;
  if (spec_enum(c->spec, test, "travel", 1, travels, &travel, c->err) ||
      spec_enum(c->spec, test, "input", 0, inputs, &input, c->err) < 0 ||
      compile_positive(c, test, "step", 1, 0, &t->step))
    return -1;
  t->travel = (TravelMode)travel;
  t->input = (InputShape)input;
  if (compile_travel_input(c, test, t)) return -1;
  double frequency = 0.0;
  const int has_f = compile_positive(c, test, "frequency", 0, 0, &frequency);
  if (has_f < 0) return -1;
  t->dynamic = has_f == 0;
  if (t->dynamic) {
    if (spec_get(test, "period")) return compile_fail_at(c, test, "period", "give 'frequency' (dynamic) or 'period' (quasi-static), not both");
    if (spec_get(test, "points")) return compile_fail_at(c, test, "points", "'points' applies to the quasi-static test (no 'frequency')");
    if (t->input == INPUT_TABLE) return compile_fail_at(c, test, "frequency", "a table input runs at its own times: no 'frequency'");
    if (t->travel == TRAVEL_ROLL)
      return compile_fail_at(c, test, "frequency", "a roll at constant axle load is quasi-static: no 'frequency'");
    t->period = 1.0 / frequency;
  } else if (t->input == INPUT_FILE) { /* the points' times (for a dynamic fallback's moves): 1 s by default */
    t->period = 1.0;
    if (compile_positive(c, test, "period", 0, 0, &t->period) < 0) return -1;
  } else if (t->input != INPUT_TABLE) {
    if (compile_positive(c, test, "period", 1, 0, &t->period)) return -1;
  } else if (spec_get(test, "period")) {
    return compile_fail_at(c, test, "period", "a table input's period is its last time");
  }
  if (t->input != INPUT_FILE) {
    t->points = 41;
    if (!t->dynamic && spec_int(c->spec, test, "points", 0, &t->points, c->err) < 0) return -1;
    if (t->points < 3 || t->points > 10001) return compile_fail_at(c, test, "points", "points must be 3 to 10001");
  }
  if (t->step > t->period / 4) return compile_fail_at(c, test, "step", "step is longer than a quarter of the period");
  double output_step = t->step;
  if (compile_positive(c, test, "output_step", 0, 0, &output_step) < 0) return -1;
  if (!t->dynamic && spec_get(test, "output_step"))
    return compile_fail_at(c, test, "output_step", "the quasi-static test records its points; output_step applies with 'frequency'");
  /* settling of a quasi-static point: within max_time (s) each */
  if (compile_record_every(c, test, t, output_step) || compile_settle(c, test, t, "max_time", &t->settle_time, 5))
    return -1;
  if ((t->settle_time + t->period) / t->step > MAX_STEPS)
    return compile_fail_at(c, test, "step", "the run would take more than 1e9 steps");
  double k = 1e6; /* N/mm: 5 um under 5 kN; the channels use the actual heights */
  if (compile_positive(c, test, "actuator_stiffness", 0, 0, &k) < 0) return -1;
  t->actuator_k = k / MM;
  if (spec_vector(c->spec, test, "gravity", 0, 3, t->gravity, c->err) < 0) return -1;
  v3_scale(t->gravity, t->gravity, MM);
  m->nactuator = 2;
  for (int a = 0; a < 2; a++) {
    m->actuator[a].point = m->wheel[a].pad_point;
    m->actuator[a].k = t->actuator_k;
  }
  return 0;
}

int compile_test(Compiler *c, const SpecNode *root) {
  static const char *const types[] = {"static_load", "modes", "wheel_travel", NULL};
  const SpecNode *test = spec_get(root, "test");
  if (!test) return spec_fail(c->err, c->spec, root, "missing required key 'test'");
  int type;
  if (spec_enum(c->spec, test, "type", 1, types, &type, c->err)) return -1;
  c->m->test.type = (TestType)type;
  switch (c->m->test.type) {
    case TEST_MODES:
      return compile_modes(c, test);
    case TEST_WHEEL_TRAVEL:
      return compile_wheel_travel(c, test);
    case TEST_STATIC_LOAD:
      break;
  }
  return compile_static_load(c, test);
}

/* `vehicle: {wheelbase, cg_height, rear_brake_share}`: what the anti-lift and anti-squat of a
 * K&C report need of the car around the axle (optional; without it those KPIs are absent). */
int compile_vehicle(Compiler *c, const SpecNode *root) {
  const SpecNode *v = spec_get(root, "vehicle");
  if (!v) return 0;
  static const char *const keys[] = {"wheelbase", "cg_height", "rear_brake_share", NULL};
  ModelVehicle *veh = &c->m->vehicle;
  if (spec_check_keys(c->spec, v, "vehicle", keys, c->err) ||
      compile_positive(c, v, "wheelbase", 1, 0, &veh->wheelbase) ||
      compile_positive(c, v, "cg_height", 1, 0, &veh->cg_height) ||
      compile_positive(c, v, "rear_brake_share", 1, 1, &veh->rear_brake_share))
    return -1;
  if (veh->rear_brake_share > 1.0)
    return compile_fail_at(c, v, "rear_brake_share", "rear_brake_share is the rear axle's fraction of the braking force, 0..1");
  if (veh->wheelbase < 1500.0 || veh->wheelbase > 5000.0)
    return compile_fail_at(c, v, "wheelbase", "a wheelbase of 1500 to 5000 mm (rig files are in mm)");
  if (veh->cg_height < 150.0 || veh->cg_height > 2000.0)
    return compile_fail_at(c, v, "cg_height", "a centre-of-gravity height of 150 to 2000 mm (rig files are in mm)");
  veh->wheelbase *= MM;
  veh->cg_height *= MM;
  veh->present = 1;
  return 0;
}
