/* compile.h: what the parts of the rig compiler share (private to src/model/).
 * compile.c drives the stages; compile_util.c holds the checked readers every stage uses;
 * compile_test.c compiles the `test:` block. */
#ifndef CTBARIG_MODEL_COMPILE_H
#define CTBARIG_MODEL_COMPILE_H

#include "model/model.h"

#define MM 1e-3             /* mm -> m */
#define MPA 1e6             /* MPa -> Pa */
#define KG_PER_MM3 1e9      /* kg/mm^3 -> kg/m^3 */

typedef struct {
  const char *name;
  const SpecNode *node;
  double E, nu, density; /* Pa, -, kg/m^3 */
} Material;

typedef struct {
  const char *name;
  const SpecNode *node;
  SectionProps props;   /* shear factors 0 = Cowper's for the material's nu */
} Section;

typedef struct {
  const Spec *spec;
  SpecError *err;
  Model *m;
  int nmat, nsec;
  Material *mat;
  Section *sec;
} Compiler;

/* Fails at map[key] (or at map when key is NULL or absent) with msg; returns -1. */
int compile_fail_at(Compiler *c, const SpecNode *map, const char *key, const char *msg);
/* A number > 0 (>= 0 when allow_zero); 0 read, 1 absent and optional, -1 error. */
int compile_positive(Compiler *c, const SpecNode *map, const char *key, int required, int allow_zero,
                     double *out);
/* The list at map[key]; NULL with err if absent (when required), not a list, or empty. */
const SpecNode *compile_seq(Compiler *c, const SpecNode *map, const char *key, int required);
/* The item's `name`, unique within its list. */
int compile_name(Compiler *c, const SpecNode *item, const SpecNode *list, int index, const char **out);
/* A node reference "BEAM.start", "BEAM.end" or "BEAM.nodeN" -> body id. */
int compile_node(Compiler *c, const SpecNode *item, const char *key, int *body);

int compile_test(Compiler *c, const SpecNode *root);

#endif
