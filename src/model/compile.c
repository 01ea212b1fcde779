/* compile.c: rig file (Spec) -> immutable Model.
 *
 * Reads every section of the rig file with the typed getters of spec.h, checks each value
 * for physical sense, converts file units (mm, N, kg, s, MPa, deg) to SI, and expands each
 * beam into node bodies and Timoshenko elements. Every rejection names the file, line and
 * column of the offending value. The order of the stages is the order of the file:
 * materials, sections, beams, supports, test. */
#include "model/compile.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_DENSITY 1e-4    /* kg/mm^3: ten times osmium; beyond that the unit is wrong */
#define MAX_ELEMENTS 400 /* the dense direct solve of 6 rows per element */

/* --- materials and sections --------------------------------------------------------- */

static int compile_material(Compiler *c, const SpecNode *item, Material *mat) {
  static const char *const keys[] = {"name", "E", "nu", "density", NULL};
  if (spec_check_keys(c->spec, item, "material", keys, c->err)) return -1;
  double E, nu, rho;
  if (compile_positive(c, item, "E", 1, 0, &E)) return -1;
  if (spec_number(c->spec, item, "nu", 1, &nu, c->err)) return -1;
  if (!(nu > -1.0 && nu < 0.5)) {
    char msg[128];
    snprintf(msg, sizeof msg, "nu must lie in (-1, 0.5), got %g", nu);
    return compile_fail_at(c, item, "nu", msg);
  }
  if (spec_number(c->spec, item, "density", 1, &rho, c->err)) return -1;
  if (rho < 0.0) return compile_fail_at(c, item, "density", "density must be >= 0 (kg/mm^3)");
  if (rho > MAX_DENSITY) {
    char msg[160];
    snprintf(msg, sizeof msg, "density %g is not physical in kg/mm^3 (steel is 7.85e-6)", rho);
    return compile_fail_at(c, item, "density", msg);
  }
  mat->node = item;
  mat->E = E * MPA;
  mat->nu = nu;
  mat->density = rho * KG_PER_MM3;
  return 0;
}

static int compile_section(Compiler *c, const SpecNode *item, Section *sec) {
  static const char *const keys[] = {"name", "shape", "width", "height", "diameter", "wall",
                                     "area", "Iyy", "Izz", "J", "shear_factor", NULL};
  static const char *const shapes[] = {"rectangle", "circle", "tube", "general", NULL};
  if (spec_check_keys(c->spec, item, "section", keys, c->err)) return -1;
  int shape;
  if (spec_enum(c->spec, item, "shape", 1, shapes, &shape, c->err)) return -1;
  SectionProps *s = &sec->props;
  memset(s, 0, sizeof *s);
  double a, b;
  switch ((SectionShape)shape) {
    case SECTION_RECTANGLE:
      if (compile_positive(c, item, "width", 1, 0, &a) || compile_positive(c, item, "height", 1, 0, &b))
        return -1;
      section_rectangle(s, a * MM, b * MM);
      break;
    case SECTION_CIRCLE:
      if (compile_positive(c, item, "diameter", 1, 0, &a)) return -1;
      section_circle(s, a * MM);
      break;
    case SECTION_TUBE:
      if (compile_positive(c, item, "diameter", 1, 0, &a) || compile_positive(c, item, "wall", 1, 0, &b))
        return -1;
      if (2.0 * b > a) return compile_fail_at(c, item, "wall", "wall thicker than the tube's radius");
      section_tube(s, a * MM, b * MM);
      break;
    case SECTION_GENERAL:
      if (compile_positive(c, item, "area", 1, 0, &s->A) || compile_positive(c, item, "Iyy", 1, 0, &s->Iyy) ||
          compile_positive(c, item, "Izz", 1, 0, &s->Izz) || compile_positive(c, item, "J", 1, 0, &s->J))
        return -1;
      s->shape = SECTION_GENERAL;
      s->A *= MM * MM;
      s->Iyy *= MM * MM * MM * MM;
      s->Izz *= MM * MM * MM * MM;
      s->J *= MM * MM * MM * MM;
      break;
  }
  /* Keys that belong to other shapes are mistakes, not options. */
  static const char *const dims[] = {"width", "height", "diameter", "wall", "area", "Iyy", "Izz", "J"};
  static const char *const uses[][4] = {{"width", "height"}, {"diameter"}, {"diameter", "wall"},
                                        {"area", "Iyy", "Izz", "J"}};
  char kind[64];
  snprintf(kind, sizeof kind, "a %s section", shapes[shape]);
  if (compile_foreign_keys(c, item, dims, sizeof dims / sizeof dims[0], uses[shape], 4, kind)) return -1;
  double kappa = 0.0;
  int rc = spec_number(c->spec, item, "shear_factor", shape == SECTION_GENERAL, &kappa, c->err);
  if (rc < 0) return -1;
  if (rc == 0 && !(kappa > 0.0 && kappa <= 1.0))
    return compile_fail_at(c, item, "shear_factor", "shear_factor must lie in (0, 1]");
  s->kappa_y = s->kappa_z = kappa; /* 0: Cowper's value for the beam's material */
  sec->node = item;
  return 0;
}

static int compile_library(Compiler *c, const SpecNode *model) {
  const SpecNode *mats = compile_seq(c, model, "materials", 1);
  if (!mats) return -1;
  c->nmat = mats->n;
  c->mat = calloc((size_t)mats->n, sizeof *c->mat);
  for (int i = 0; i < mats->n; i++)
    if (compile_name(c, mats->items[i], mats, i, &c->mat[i].name) ||
        compile_material(c, mats->items[i], &c->mat[i]))
      return -1;
  const SpecNode *secs = compile_seq(c, model, "sections", 0);
  if (!secs) return spec_get(model, "sections") ? -1 : 0;
  c->nsec = secs->n;
  c->sec = calloc((size_t)secs->n, sizeof *c->sec);
  for (int i = 0; i < secs->n; i++)
    if (compile_name(c, secs->items[i], secs, i, &c->sec[i].name) ||
        compile_section(c, secs->items[i], &c->sec[i]))
      return -1;
  return 0;
}

/* --- beams ------------------------------------------------------------------------- */

int compile_lookup(Compiler *c, const SpecNode *item, const char *key, int is_section, int *out) {
  const char *name;
  if (spec_string(c->spec, item, key, 1, &name, c->err)) return -1;
  int n = is_section ? c->nsec : c->nmat;
  for (int i = 0; i < n; i++)
    if (strcmp(is_section ? c->sec[i].name : c->mat[i].name, name) == 0) {
      *out = i;
      return 0;
    }
  char msg[200];
  snprintf(msg, sizeof msg, "no %s named '%s'", key, name);
  return compile_fail_at(c, item, key, msg);
}

static int compile_beam(Compiler *c, const SpecNode *item, ModelBeam *b) {
  static const char *const keys[] = {"name", "from", "to", "z_axis", "section", "material",
                                     "elements", "theory", "damping", NULL};
  if (spec_check_keys(c->spec, item, "beam", keys, c->err)) return -1;
  int is;
  double beta;
  if (compile_beam_common(c, item, NULL, b, &beta) || compile_lookup(c, item, "section", 1, &is) ||
      spec_int(c->spec, item, "elements", 1, &b->elements, c->err))
    return -1;
  if (b->elements < 1 || b->elements > MAX_ELEMENTS) {
    char msg[128];
    snprintf(msg, sizeof msg, "elements must be 1 to %d, got %d", MAX_ELEMENTS, b->elements);
    return compile_fail_at(c, item, "elements", msg);
  }
  if (c->element_factor > 1) b->elements *= c->element_factor;
  b->section = c->sec[is].props;
  SectionProps *s = &b->section;
  if (s->kappa_y == 0.0) {
    double k = s->shape == SECTION_CIRCLE ? section_cowper_circle(b->nu)
             : s->shape == SECTION_TUBE   ? section_cowper_tube(b->nu, s->inner_ratio)
                                          : section_cowper_rectangle(b->nu);
    s->kappa_y = s->kappa_z = k;
  }
  b->props.EA = b->E * s->A;
  b->props.GJ = b->G * s->J;
  b->props.EIyy = b->E * s->Iyy;
  b->props.EIzz = b->E * s->Izz;
  b->props.kGAy = s->kappa_y * b->G * s->A;
  b->props.kGAz = s->kappa_z * b->G * s->A;
  b->props.euler_bernoulli = b->theory_eb;

  /* Expand: equal elements, nodes on the axis. */
  const int n = b->elements;
  const double Le = b->length / n;
  compile_beam_nodes(c, b, n, NULL);
  for (int i = 0; i < n; i++) {
    BeamElement *e = compile_push_element(c);
    beam_init(e, &b->props, Le);
    e->body_a = b->first_body + i;
    e->body_b = b->first_body + i + 1;
    pose_identity(&e->frame_a);
    pose_identity(&e->frame_b);
    e->beta = beta;
    compile_lump(c, e, b->density, s->A, s->Iyy, s->Izz, 0.0, 0.0);
  }
  return 0;
}

static int compile_beams(Compiler *c, const SpecNode *model) {
  const SpecNode *beams = compile_seq(c, model, "beams", 0);
  if (!beams) return spec_get(model, "beams") ? -1 : 0;
  for (int i = 0; i < beams->n; i++) {
    ModelBeam *b = compile_push_beam(c);
    const char *name;
    if (compile_name(c, beams->items[i], beams, i, &name)) return -1;
    snprintf(b->name, sizeof b->name, "%s", name);
    if (compile_beam(c, beams->items[i], b)) return -1;
  }
  return 0;
}

static int compile_no_beams(Compiler *c, const SpecNode *model) {
  if (c->m->nbeam == 0) return spec_fail(c->err, c->spec, model, "the model has no 'beams' and no 'torsion_beams'");
  if (c->m->nelem > MAX_ELEMENTS)
    return spec_fail(c->err, c->spec, model, "%d beam elements in all; the dense direct solver takes at most %d",
                     c->m->nelem, MAX_ELEMENTS);
  return 0;
}

static int compile_supports(Compiler *c, const SpecNode *model) {
  static const char *const keys[] = {"type", "node", NULL};
  static const char *const types[] = {"clamp", NULL};
  const SpecNode *list = compile_seq(c, model, "supports", 0);
  if (!list) return spec_get(model, "supports") ? -1 : 0;
  for (int i = 0; i < list->n; i++) {
    const SpecNode *item = list->items[i];
    int type, body;
    if (spec_check_keys(c->spec, item, "support", keys, c->err) ||
        spec_enum(c->spec, item, "type", 1, types, &type, c->err) || compile_node(c, item, "node", &body))
      return -1;
    c->m->body[body].fixed = 1;
  }
  return 0;
}

/* --- entry points ----------------------------------------------------------------------- */

static Model *compile_with(const Spec *spec, int element_factor, SpecError *err) {
  static const char *const root_keys[] = {"rig", "description", "model", "set", "test",
                                          "vehicle", "outputs", "compare", "render", NULL};
  static const char *const model_keys[] = {"materials", "sections", "profiles", "beams",
                                           "torsion_beams", "supports", "ctba", NULL};
  Compiler c = {spec, err, calloc(1, sizeof(Model)), 0, 0, NULL, NULL, 0, 0, 0, 0, 0, NULL, 0, NULL, element_factor};
  Model *m = c.m;
  const SpecNode *root = spec_root(spec);
  const char *rig, *description;
  int rc = spec_check_keys(spec, root, "the rig file", root_keys, err) ||
           spec_string(spec, root, "rig", 1, &rig, err) ||
           spec_string(spec, root, "description", 0, &description, err) < 0;
  if (rc == 0 && strlen(rig) >= MODEL_NAME) rc = compile_fail_at(&c, root, "rig", "rig name too long");
  if (rc == 0 && (rig[0] == '.' || rig[0] == '\0' || strchr(rig, '/') || strchr(rig, '\\')))
    rc = compile_fail_at(&c, root, "rig", "the rig name names the output directory: no '/', no leading '.'");
  const SpecNode *model = rc ? NULL : spec_get(root, "model");
  if (rc == 0 && !model) rc = spec_fail(err, spec, root, "missing required key 'model'");
  if (rc == 0)
    rc = spec_check_keys(spec, model, "model", model_keys, err) || compile_library(&c, model) ||
         compile_profiles(&c, model) || compile_beams(&c, model) || compile_torsion_beams(&c, model) ||
         compile_ctba(&c, model) || compile_no_beams(&c, model) || compile_supports(&c, model) ||
         compile_torsion_beam_warping(&c, model) || compile_test(&c, root) || compile_mass_check(&c) ||
         compile_vehicle(&c, root) || compile_outputs(&c, root) || compile_render(&c, root);
  free(c.mat);
  free(c.sec);
  free(c.src);
  if (rc) {
    model_free(m);
    return NULL;
  }
  snprintf(m->rig, sizeof m->rig, "%s", rig);
  snprintf(m->file, sizeof m->file, "%s", spec_file(spec));
  return m;
}

Model *model_compile(const Spec *spec, SpecError *err) {
  Model *m = compile_with(spec, 1, err);
  if (m && m->test.type == TEST_MODES) { /* the refinement check's model (scenario/modes.c) */
    SpecError e2;
    m->refined = compile_with(spec, 2, &e2);
    if (!m->refined) snprintf(m->refine_error, sizeof m->refine_error, "%.200s", e2.msg);
  }
  return m;
}

void model_free(Model *m) {
  if (!m) return;
  model_free(m->refined);
  free(m->body);
  for (int b = 0; m->beam && b < m->nbeam; b++) free(m->beam[b].region);
  free(m->beam);
  free(m->profile);
  free(m->elem);
  free(m->load);
  free(m->force);
  free(m->point);
  for (int i = 0; m->render.mesh && i < m->render.nmesh; i++) free(m->render.mesh[i].p), free(m->render.mesh[i].n);
  free(m->render.mesh);
  free(m);
}

int model_find_body(const Model *m, const char *name) {
  for (int i = 0; i < m->nbody; i++)
    if (strcmp(m->body[i].name, name) == 0) return i;
  const char *dot = strrchr(name, '.');
  if (!dot) return -1;
  for (int b = 0; b < m->nbeam; b++) {
    const ModelBeam *beam = &m->beam[b];
    if ((size_t)(dot - name) != strlen(beam->name) || strncmp(beam->name, name, (size_t)(dot - name)))
      continue;
    if (strcmp(dot + 1, "start") == 0) return beam->first_body;
    if (strcmp(dot + 1, "end") == 0) return beam->first_body + beam->elements;
  }
  return -1;
}

int model_find_point(const Model *m, const char *name) {
  for (int i = 0; i < m->npoint; i++)
    if (strcmp(m->point[i].name, name) == 0) return i;
  return -1;
}

int model_root(const Model *m, int b) {
  while (m->body[b].weld >= 0) b = m->body[b].weld;
  return b;
}

int model_force_rows(const ModelForce *f) { return f->type == FORCE_BUSH ? 6 : 1; }
