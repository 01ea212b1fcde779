/* compile_outputs.c: the rig file's `outputs:` (plots) and `compare:` (a reference the run
 * checks itself against) blocks -> Model.plot and Model.compare; defaults per test type. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/compile.h"
#include "util/number.h"

static void default_plot(Model *m, const char *name, const char *x, const char *y0, const char *y1) {
  if (m->nplot >= MODEL_MAX_PLOTS) return;
  ModelPlot *p = &m->plot[m->nplot++];
  memset(p, 0, sizeof *p);
  snprintf(p->name, sizeof p->name, "%s", name);
  snprintf(p->x, sizeof p->x, "%s", x);
  snprintf(p->y[p->ny++], sizeof p->y[0], "%s", y0);
  if (y1) snprintf(p->y[p->ny++], sizeof p->y[0], "%s", y1);
}

/* What a user of each rig type looks at first. */
static void default_plots(Model *m) {
  switch (m->test.type) {
    case TEST_WHEEL_TRAVEL:
      if (m->test.travel == TRAVEL_OPPOSITE) {
        default_plot(m, "roll_torque", "roll_angle", "roll_torque", NULL);
        default_plot(m, "trailing_arm_axial_force", "roll_angle", "trailing_arm_axial_force_L", "trailing_arm_axial_force_R");
        default_plot(m, "toe", "roll_angle", "toe_L", "toe_R");
        default_plot(m, "camber", "roll_angle", "camber_L", "camber_R");
      } else {
        default_plot(m, "wheel_load", "travel_input", "actuator_force_L", "actuator_force_R");
        default_plot(m, "toe", "travel_input", "toe_L", "toe_R");
        default_plot(m, "camber", "travel_input", "camber_L", "camber_R");
      }
      break;
    case TEST_STATIC_LOAD:
      default_plot(m, m->test.probe_is_rotation ? "rotation" : "displacement", "load_factor",
                   m->test.probe_is_rotation ? "tip_rotation" : "tip_displacement", NULL);
      break;
    case TEST_MODES:
      default_plot(m, "frequencies", "mode", "frequency", NULL);
      break;
  }
}

static int copy_name(Compiler *c, const SpecNode *node, char *out, size_t len) {
  if (node->kind != SPEC_SCALAR || !node->text[0] || strlen(node->text) >= len)
    return spec_fail(c->err, c->spec, node, "expected a channel name (shorter than %zu characters)", len);
  snprintf(out, len, "%s", node->text);
  return 0;
}

static int compile_plots(Compiler *c, const SpecNode *outputs) {
  static const char *const keys[] = {"plots", "width", "height", NULL};
  static const char *const plot_keys[] = {"name", "x", "y", NULL};
  Model *m = c->m;
  m->plot_width = 1280, m->plot_height = 720;
  if (!outputs) {
    default_plots(m);
    return 0;
  }
  if (spec_check_keys(c->spec, outputs, "outputs", keys, c->err)) return -1;
  int w = 1280, h = 720;
  if (spec_int(c->spec, outputs, "width", 0, &w, c->err) < 0 || spec_int(c->spec, outputs, "height", 0, &h, c->err) < 0)
    return -1;
  if (w < 200 || w > 8000 || h < 150 || h > 8000)
    return compile_fail_at(c, outputs, w < 200 || w > 8000 ? "width" : "height", "plots are 200..8000 x 150..8000 px");
  m->plot_width = w, m->plot_height = h;
  const SpecNode *list = compile_seq(c, outputs, "plots", 0);
  if (!list) {
    if (spec_get(outputs, "plots")) return -1;
    default_plots(m);
    return 0;
  }
  if (list->n > MODEL_MAX_PLOTS) return spec_fail(c->err, c->spec, list, "at most %d plots", MODEL_MAX_PLOTS);
  for (int i = 0; i < list->n; i++) {
    const SpecNode *item = list->items[i];
    ModelPlot *p = &m->plot[m->nplot++];
    memset(p, 0, sizeof *p);
    const char *name;
    if (spec_check_keys(c->spec, item, "plot", plot_keys, c->err) || compile_name(c, item, list, i, &name)) return -1;
    snprintf(p->name, sizeof p->name, "%s", name);
    const SpecNode *x = spec_get(item, "x"), *y = spec_get(item, "y");
    if (!x || !y) return spec_fail(c->err, c->spec, item, "a plot needs 'x' (a channel) and 'y' (a channel or a list)");
    if (copy_name(c, x, p->x, sizeof p->x)) return -1;
    if (y->kind == SPEC_SCALAR) {
      if (copy_name(c, y, p->y[0], sizeof p->y[0])) return -1;
      p->ny = 1;
      continue;
    }
    if (y->kind != SPEC_SEQ || y->n < 1 || y->n > MODEL_MAX_PLOT_Y)
      return spec_fail(c->err, c->spec, y, "'y' is a channel or a list of 1 to %d channels", MODEL_MAX_PLOT_Y);
    for (int k = 0; k < y->n; k++)
      if (copy_name(c, y->items[k], p->y[p->ny++], sizeof p->y[0])) return -1;
  }
  return 0;
}

/* A path in the rig file (compile_rig_path). Whether it can be read is
 * checked when a run compares (so that export-ccx can make a missing reference): *where gets
 * the "FILE:LINE:COL: " prefix for that message. */
static int rig_path(Compiler *c, const SpecNode *node, char *out, size_t len, char *where, size_t wlen) {
  if (node->kind != SPEC_SCALAR || !node->text[0]) return spec_fail(c->err, c->spec, node, "expected a file path");
  compile_rig_path(c, node, out, len);
  SpecError e;
  spec_fail(&e, c->spec, node, "x");
  snprintf(where, wlen, "%.*s", (int)(strlen(e.msg) - 1), e.msg); /* "FILE:LINE:COL: " */
  return 0;
}

static int compile_compare(Compiler *c, const SpecNode *cmp) {
  static const char *const keys[] = {"reference", "summary", "x", "map", "tolerances", NULL};
  ModelCompare *k = &c->m->compare;
  if (!cmp) return 0;
  if (spec_check_keys(c->spec, cmp, "compare", keys, c->err)) return -1;
  const SpecNode *ref = spec_get(cmp, "reference"), *sum = spec_get(cmp, "summary"), *x = spec_get(cmp, "x");
  const SpecNode *map = spec_get(cmp, "map"), *tol = spec_get(cmp, "tolerances");
  if (!ref || !x || !tol)
    return spec_fail(c->err, c->spec, cmp, "compare needs 'reference' (a CSV), 'x' (a channel) and 'tolerances'");
  if (rig_path(c, ref, k->reference, sizeof k->reference, k->reference_at, sizeof k->reference_at) ||
      (sum && rig_path(c, sum, k->summary, sizeof k->summary, k->summary_at, sizeof k->summary_at)) ||
      copy_name(c, x, k->x, sizeof k->x))
    return -1;
  if (map) {
    if (map->kind != SPEC_MAP || map->n > MODEL_MAX_CHECKS)
      return spec_fail(c->err, c->spec, map, "'map' is a map {REFERENCE_NAME: OUR_NAME, ...}");
    for (int i = 0; i < map->n; i++) {
      if (copy_name(c, map->keys[i], k->map_ref[i], sizeof k->map_ref[0]) ||
          copy_name(c, map->items[i], k->map_res[i], sizeof k->map_res[0]))
        return -1;
      k->nmap++;
    }
  }
  if (tol->kind != SPEC_MAP || tol->n < 1 || tol->n > MODEL_MAX_CHECKS)
    return spec_fail(c->err, c->spec, tol, "'tolerances' is a map {CHANNEL_OR_KPI: 3%% or 0.02, ...}");
  for (int i = 0; i < tol->n; i++) {
    const SpecNode *v = tol->items[i];
    if (copy_name(c, tol->keys[i], k->tol_name[i], sizeof k->tol_name[0])) return -1;
    if (v->kind != SPEC_SCALAR || number_parse_tolerance(v->text, &k->tol_value[i], &k->tol_relative[i]))
      return spec_fail(c->err, c->spec, v,
                       "a tolerance is a finite number > 0 (absolute, the channel's unit) or a percentage (3%%)");
    k->ntol++;
  }
  k->enabled = 1;
  return 0;
}

int compile_outputs(Compiler *c, const SpecNode *root) {
  return compile_plots(c, spec_get(root, "outputs")) || compile_compare(c, spec_get(root, "compare"));
}
