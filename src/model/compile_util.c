/* compile_util.c: checked readers shared by the stages of the rig compiler. */
#include <stdio.h>
#include <string.h>

#include "model/compile.h"

int compile_fail_at(Compiler *c, const SpecNode *map, const char *key, const char *msg) {
  const SpecNode *n = key ? spec_get(map, key) : map;
  return spec_fail(c->err, c->spec, n ? n : map, "%s", msg);
}

/* Reads a number that must be > 0 (or >= 0 when allow_zero). */
int compile_positive(Compiler *c, const SpecNode *map, const char *key, int required,
                         int allow_zero, double *out) {
  int rc = spec_number(c->spec, map, key, required, out, c->err);
  if (rc != 0) return rc;
  if (*out < 0.0 || (!allow_zero && *out == 0.0)) {
    char msg[160];
    snprintf(msg, sizeof msg, "%s must be %s 0, got %g", key, allow_zero ? ">=" : ">", *out);
    return compile_fail_at(c, map, key, msg);
  }
  return 0;
}

const SpecNode *compile_seq(Compiler *c, const SpecNode *map, const char *key,
                                   int required) {
  const SpecNode *n = spec_get(map, key);
  if (!n) {
    if (required) spec_fail(c->err, c->spec, map, "missing required key '%s'", key);
    return NULL;
  }
  if (n->kind != SPEC_SEQ) {
    spec_fail(c->err, c->spec, n, "expected a list for '%s'", key);
    return NULL;
  }
  if (n->n == 0 && required) {
    spec_fail(c->err, c->spec, n, "'%s' is empty", key);
    return NULL;
  }
  return n;
}

/* The item's `name`, unique within its list. */
int compile_name(Compiler *c, const SpecNode *item, const SpecNode *list, int index,
                     const char **out) {
  if (spec_string(c->spec, item, "name", 1, out, c->err)) return -1;
  if (strlen(*out) >= MODEL_NAME - 8 || strchr(*out, '.'))
    return compile_fail_at(c, item, "name", "names must be shorter than 56 characters, without '.'");
  for (int j = 0; j < index; j++) {
    const SpecNode *other = spec_get(list->items[j], "name");
    if (other && other->kind == SPEC_SCALAR && strcmp(other->text, *out) == 0) {
      char msg[160];
      snprintf(msg, sizeof msg, "duplicate name '%s' (first at line %d)", *out, other->line);
      return compile_fail_at(c, item, "name", msg);
    }
  }
  return 0;
}

/* A node reference: "beam.start", "beam.end" or "beam.node3". */
int compile_node(Compiler *c, const SpecNode *item, const char *key, int *body) {
  const char *ref;
  if (spec_string(c->spec, item, key, 1, &ref, c->err)) return -1;
  *body = model_find_body(c->m, ref);
  if (*body >= 0) return 0;
  char msg[200];
  snprintf(msg, sizeof msg, "no node '%s' (use BEAM.start, BEAM.end or BEAM.nodeN)", ref);
  return compile_fail_at(c, item, key, msg);
}

