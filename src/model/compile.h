/* compile.h: what the parts of the rig compiler share (private to src/model/).
 * compile.c drives the stages; compile_util.c holds the checked readers every stage uses;
 * compile_test.c compiles the `test:` block. */
#ifndef CTBARIG_MODEL_COMPILE_H
#define CTBARIG_MODEL_COMPILE_H

#include "model/model.h"

#define MM 1e-3             /* mm -> m */
#define MPA 1e6             /* MPa -> Pa */
#define KG_PER_MM3 1e9      /* kg/mm^3 -> kg/m^3 */
#define DEG (M_PI / 180.0)  /* deg -> rad */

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

/* Where a body's mass and inertia come from in the rig file (for compile_mass.c's errors). */
typedef struct {
  const SpecNode *node;  /* the map holding the keys, or NULL (a fixed body) */
  const char *mass_key, *inertia_key;
} BodySource;

typedef struct {
  const Spec *spec;
  SpecError *err;
  Model *m;
  int nmat, nsec;
  Material *mat;
  Section *sec;
  int beam_cap, body_cap, elem_cap, force_cap, point_cap; /* allocated lengths of the model's arrays */
  BodySource *src;       /* per body (src_cap allocated) */
  int src_cap;
  const SpecNode *density_at; /* the material of the beam being compiled: its nodes' mass source */
  int element_factor;    /* 0 or 1: the elements as written; 2: doubled (the modes' refinement check) */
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

/* Keys of `dims` (ndims of them) present in item but not in `used` (nused, NULL-padded) belong
 * to another shape: an error "'web' does not apply to <kind>". */
int compile_foreign_keys(Compiler *c, const SpecNode *item, const char *const *dims, size_t ndims,
                         const char *const *used, size_t nused, const char *kind);
/* item[key] names a section (is_section) or a material: its index into c->sec / c->mat. */
int compile_lookup(Compiler *c, const SpecNode *item, const char *key, int is_section, int *out);
/* Appends a zeroed beam / element to the model (the arrays grow). */
ModelBeam *compile_push_beam(Compiler *c);
BeamElement *compile_push_element(Compiler *c);
/* Appends a body (weld -1, identity pose), a force element (zeroed) or a named point (world
 * position, stored in the body's coordinates; returns its id). */
ModelBody *compile_push_body(Compiler *c);
ModelForce *compile_push_force(Compiler *c);
int compile_push_point(Compiler *c, const char *name, int body, const double world[3]);
/* from, to (or `ends`, 6 numbers in m, when a template places the beam), z_axis of a beam
 * item -> b->frame and b->length. */
int compile_axis(Compiler *c, const SpecNode *item, const double *ends, ModelBeam *b);
/* What every beam item has: from and to (unless `ends`), z_axis, material, theory
 * (optional, default timoshenko) and damping (optional, s, default 0) into b and *beta. */
int compile_beam_common(Compiler *c, const SpecNode *item, const double *ends, ModelBeam *b, double *beta);
/* Material constants into b; a beam needs density > 0. */
int compile_beam_material(Compiler *c, ModelBeam *b, const Material *mat);
/* elements + 1 node bodies along b's axis at s[i] (m; NULL: equally spaced), massless until
 * compile_lump. */
void compile_beam_nodes(Compiler *c, ModelBeam *b, int elements, const double *s);
/* Adds element e's lumped mass and rotary inertia to its two nodes (section properties in
 * the nodes' axes, SI; (yc, zc) the centroid's offset from the axis). */
void compile_lump(Compiler *c, const BeamElement *e, double rho, double A, double Iyy, double Izz,
                  double yc, double zc);

int compile_profiles(Compiler *c, const SpecNode *model);
int compile_torsion_beams(Compiler *c, const SpecNode *model);
/* One torsion beam from its item; `ends` (m) as in compile_axis. */
int compile_torsion_beam(Compiler *c, const SpecNode *item, const double *ends, ModelBeam *b);
/* The thin-walled beams' restrained torsion, once welds and supports are known (torsion_beam.c). */
int compile_torsion_beam_warping(Compiler *c, const SpecNode *model);
/* A law at map[key]: a number (a coefficient, y_scale / x_scale SI per file unit) or a table
 * [[x, y], ...] (x_scale, y_scale SI per file unit). */
int compile_law(Compiler *c, const SpecNode *map, const char *key, double x_scale, double y_scale, Law *law);
/* A table [[x, y], ...] at node: >= 2 rows, x strictly increasing, all finite. */
int compile_table_node(Compiler *c, const SpecNode *node, double x_scale, double y_scale, Table *t);
/* Three laws [x, y, z] at map[key], each a number or a table. */
int compile_law3(Compiler *c, const SpecNode *map, const char *key, double x_scale, double y_scale, Law law[3]);
int compile_ctba(Compiler *c, const SpecNode *model);
/* The path a scalar node of the rig file names, relative to the file that holds the node
 * (the rig file or an included one); absolute paths as they are. */
void compile_rig_path(const Compiler *c, const SpecNode *node, char *out, size_t len);

/* A wheel_travel test's `file:` (input: file), the load cases, into t (compile_cases.c). */
int compile_load_cases(Compiler *c, const SpecNode *test, ModelTest *t);
/* The rig file's `outputs:` and `compare:` blocks (after the test: defaults depend on it). */
int compile_outputs(Compiler *c, const SpecNode *root);
int compile_vehicle(Compiler *c, const SpecNode *root);
int compile_test(Compiler *c, const SpecNode *root);
/* The masses and inertias against the test's step (after compile_test). */
int compile_mass_check(Compiler *c);
/* The rig file's optional `render:` block (defaults when absent). */
int compile_render(Compiler *c, const SpecNode *root);

#endif
