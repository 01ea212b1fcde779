/* compile_table.c: characteristics in rig files -> Law and Table (SI).
 *
 * A law is a number (a constant coefficient, e.g. N/mm) or a table [[x, y], ...] (e.g.
 * [[deflection mm, force N], ...]): at least two rows, x strictly increasing, every value a
 * finite number. Beyond its rows a table is extrapolated linearly (README, "Tables"). */
#include <math.h>
#include <stdio.h>

#include "model/compile.h"

int compile_table_node(Compiler *c, const SpecNode *node, double x_scale, double y_scale, Table *t) {
  if (node->kind != SPEC_SEQ)
    return spec_fail(c->err, c->spec, node, "expected a table: a list of [x, y] rows");
  if (node->n < 2) return spec_fail(c->err, c->spec, node, "a table needs at least two rows, got %d", node->n);
  if (node->n > TABLE_MAX) return spec_fail(c->err, c->spec, node, "a table has at most %d rows, got %d", TABLE_MAX, node->n);
  t->n = node->n;
  for (int i = 0; i < node->n; i++) {
    const SpecNode *row = node->items[i];
    if (row->kind != SPEC_SEQ || row->n != 2)
      return spec_fail(c->err, c->spec, row, "table row %d must be a pair [x, y]", i + 1);
    double xy[2];
    for (int k = 0; k < 2; k++)
      if (spec_node_number(c->spec, row->items[k], &xy[k], c->err)) return -1;
    t->x[i] = xy[0] * x_scale;
    t->y[i] = xy[1] * y_scale;
    if (i > 0 && !(t->x[i] > t->x[i - 1]))
      return spec_fail(c->err, c->spec, row->items[0], "table x values must increase: row %d has %g after %g", i + 1,
                       xy[0], t->x[i - 1] / x_scale);
  }
  return 0;
}

static int law_node(Compiler *c, const SpecNode *node, double x_scale, double y_scale, Law *law) {
  law->tabular = node->kind == SPEC_SEQ;
  if (law->tabular) return compile_table_node(c, node, x_scale, y_scale, &law->table);
  double k;
  if (spec_node_number(c->spec, node, &k, c->err)) return -1;
  if (k < 0.0) return spec_fail(c->err, c->spec, node, "a stiffness must be >= 0, got %g", k);
  law->k = k * y_scale / x_scale;
  return 0;
}

int compile_law(Compiler *c, const SpecNode *map, const char *key, double x_scale, double y_scale, Law *law) {
  const SpecNode *node = spec_get(map, key);
  if (!node) return spec_fail(c->err, c->spec, map, "missing required key '%s'", key);
  return law_node(c, node, x_scale, y_scale, law);
}

/* Three laws at map[key]: [a, b, c], each a number or a table. */
int compile_law3(Compiler *c, const SpecNode *map, const char *key, double x_scale, double y_scale, Law law[3]) {
  const SpecNode *node = spec_get(map, key);
  if (!node) return spec_fail(c->err, c->spec, map, "missing required key '%s'", key);
  if (node->kind != SPEC_SEQ || node->n != 3)
    return spec_fail(c->err, c->spec, node, "'%s' needs three entries (x, y, z), each a number or a table", key);
  for (int i = 0; i < 3; i++)
    if (law_node(c, node->items[i], x_scale, y_scale, &law[i])) return -1;
  return 0;
}
