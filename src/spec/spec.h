/* spec.h: the rig file as an editable tree that remembers where every value came from.
 *
 * A rig file is read with libyaml's document API into SpecNode trees; each node keeps the
 * line and column (1-based) where it starts, or the `--set` text that replaced it. The model
 * compiler (src/model/) reads values through the typed getters below, which fail with one line
 * "FILE:LINE:COL: what is wrong" in a SpecError, never with a crash or a silent default.
 * Nothing here knows what a rig is: key names and ranges belong to the compiler. */
#ifndef CTBARIG_SPEC_H
#define CTBARIG_SPEC_H

#include <stddef.h>

typedef enum { SPEC_SCALAR, SPEC_MAP, SPEC_SEQ } SpecKind;

typedef struct SpecNode SpecNode;
struct SpecNode {
  SpecKind kind;
  int line, col;        /* 1-based position in the rig file */
  const char *origin;   /* NULL: from the rig file; else the "--set a.b=v" text that made it */
  const char *file;     /* NULL: from the rig file itself; else the file it was included from */
  char *text;           /* SPEC_SCALAR: the scalar text as written */
  int quoted;           /* SPEC_SCALAR: written with quotes (always a string) */
  int n;                /* SPEC_MAP: number of pairs; SPEC_SEQ: number of items */
  SpecNode **keys;      /* SPEC_MAP: key scalars, n of them */
  SpecNode **items;     /* SPEC_MAP: values; SPEC_SEQ: items */
};

typedef struct Spec Spec;

/* One error: "FILE:LINE:COL: message", ready to print as one line. */
typedef struct {
  char msg[768];
} SpecError;

/* Reads and parses a rig file. NULL on error (not found, not YAML, empty, root not a map,
 * duplicate key, anchors/aliases...), with err filled. A scalar tagged `!include`, e.g.
 * `model: !include ctba_reference.model.yaml`, is replaced by the tree of that YAML file
 * (path relative to the including file); its nodes report their own file in messages. */
Spec *spec_load(const char *path, SpecError *err);
/* spec_load, with every included file required to be inside the directory `include_root`
 * (after symbolic links and ..; NULL: anywhere), for rig files one does not trust. */
Spec *spec_load_in(const char *path, const char *include_root, SpecError *err);
/* The same from a memory buffer; `name` is used as FILE in messages. */
Spec *spec_load_string(const char *name, const char *yaml, SpecError *err);
void spec_free(Spec *s);

const SpecNode *spec_root(const Spec *s);
const char *spec_file(const Spec *s);

/* Applies one override "dotted.path=value" (value parsed as a YAML flow value, so
 * "x=[1, 2, 3]" and "x={a: 1}" work). Path components are map keys, sequence indexes
 * (0-based) or, in a sequence of maps, the value of an item's `name` key. Every component but
 * the last must exist; the last may be new only in an existing map (the compiler then rejects
 * it if it is not a valid key there). Returns 0, or -1 with err like
 * "--set model.beams.0.elemnts=4: no key 'elemnts' in model.beams.0 ...". */
int spec_set(Spec *s, const char *assignment, SpecError *err);

/* Applies the overrides listed under the root key `key` (a list of "path=value" strings, like
 * --set, e.g. to refine an included model), in order, then removes nothing: the compiler
 * accepts the key. A failing override is reported at its list item. 0 or -1. */
int spec_apply_sets(Spec *s, const char *key, SpecError *err);

/* Map lookup; NULL if `map` is not a map or has no such key. */
const SpecNode *spec_get(const SpecNode *map, const char *key);

/* Fills err with "FILE:LINE:COL: <formatted message>" for `node` (or "FILE: ..." if node is
 * NULL, or "--set TEXT: ..." for an overridden node) and returns -1. */
int spec_fail(SpecError *err, const Spec *s, const SpecNode *node, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));

/* Every key of `map` must be in the NULL-terminated `allowed` list; otherwise -1 with
 * "unknown key 'stepp' in test (did you mean 'step'?)" at the key's position. `where` names
 * the map in messages (e.g. "test", "model.beams[0]"). Also -1 if `map` is not a map. */
int spec_check_keys(const Spec *s, const SpecNode *map, const char *where,
                    const char *const *allowed, SpecError *err);

/* Typed getters. `required`: a missing key is an error ("missing required key 'E' in
 * model.materials[0]"); otherwise *out is left untouched and 1 is returned. Return 0 when
 * the value was read, 1 when absent and optional, -1 on error (wrong type such as a map
 * where a number belongs, non-numeric text, or a non-finite number: .nan, .inf, 1e999). */
int spec_number(const Spec *s, const SpecNode *map, const char *key, int required,
                double *out, SpecError *err);
int spec_int(const Spec *s, const SpecNode *map, const char *key, int required, int *out,
             SpecError *err);
/* true/false/yes/no/on/off (case-insensitive). */
int spec_bool(const Spec *s, const SpecNode *map, const char *key, int required, int *out,
              SpecError *err);
/* Any scalar; *out points into the tree (valid until spec_free). */
int spec_string(const Spec *s, const SpecNode *map, const char *key, int required,
                const char **out, SpecError *err);
/* A sequence of exactly n numbers, e.g. a point [x, y, z]. */
int spec_vector(const Spec *s, const SpecNode *map, const char *key, int required, int n,
                double *out, SpecError *err);
/* A scalar that must be one of the NULL-terminated `choices`; *out is its index.
 * Error: "'timoshenkoo' is not a valid theory (expected timoshenko or euler_bernoulli)". */
int spec_enum(const Spec *s, const SpecNode *map, const char *key, int required,
              const char *const *choices, int *out, SpecError *err);

/* Number from a scalar node itself (for sequences of numbers); same errors as spec_number. */
int spec_node_number(const Spec *s, const SpecNode *node, double *out, SpecError *err);

/* Levenshtein distance, used for "did you mean" suggestions (exposed for tests). */
int spec_edit_distance(const char *a, const char *b);

#endif
