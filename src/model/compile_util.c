/* compile_util.c: checked readers shared by the stages of the rig compiler. */
#include <stdio.h>
#include <stdlib.h>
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


int compile_foreign_keys(Compiler *c, const SpecNode *item, const char *const *dims, size_t ndims,
                         const char *const *used, size_t nused, const char *kind) {
  for (size_t k = 0; k < ndims; k++) {
    int ok = 0;
    for (size_t u = 0; u < nused && used[u]; u++) ok |= strcmp(used[u], dims[k]) == 0;
    if (!ok && spec_get(item, dims[k])) {
      char msg[160];
      snprintf(msg, sizeof msg, "'%s' does not apply to %s", dims[k], kind);
      return compile_fail_at(c, item, dims[k], msg);
    }
  }
  return 0;
}

/* --- growing the model ------------------------------------------------------------------ */

static void *grow(void *array, int count, int *cap, size_t size) {
  if (count < *cap) return array;
  int n = *cap ? 2 * *cap : 16;
  void *p = realloc(array, (size_t)n * size);
  if (!p) {
    fprintf(stderr, "ctbarig: out of memory\n");
    exit(1);
  }
  memset((char *)p + (size_t)*cap * size, 0, (size_t)(n - *cap) * size);
  *cap = n;
  return p;
}

ModelBeam *compile_push_beam(Compiler *c) {
  c->m->beam = grow(c->m->beam, c->m->nbeam, &c->beam_cap, sizeof *c->m->beam);
  return &c->m->beam[c->m->nbeam++];
}

BeamElement *compile_push_element(Compiler *c) {
  c->m->elem = grow(c->m->elem, c->m->nelem, &c->elem_cap, sizeof *c->m->elem);
  return &c->m->elem[c->m->nelem++];
}

ModelBody *compile_push_body(Compiler *c) {
  c->src = grow(c->src, c->m->nbody, &c->src_cap, sizeof *c->src);
  c->m->body = grow(c->m->body, c->m->nbody, &c->body_cap, sizeof *c->m->body);
  ModelBody *b = &c->m->body[c->m->nbody++];
  b->weld = -1;
  pose_identity(&b->pose0);
  return b;
}

ModelForce *compile_push_force(Compiler *c) {
  c->m->force = grow(c->m->force, c->m->nforce, &c->force_cap, sizeof *c->m->force);
  return &c->m->force[c->m->nforce++];
}

int compile_push_point(Compiler *c, const char *name, int body, const double world[3]) {
  c->m->point = grow(c->m->point, c->m->npoint, &c->point_cap, sizeof *c->m->point);
  ModelPoint *p = &c->m->point[c->m->npoint];
  snprintf(p->name, sizeof p->name, "%s", name);
  p->body = body;
  v3_copy(p->world0, world);
  double q_inv[4], d[3];
  const Pose *T = &c->m->body[body].pose0;
  v3_sub(d, world, T->p);
  q_conj(q_inv, T->q);
  q_rotate(p->p, q_inv, d);
  return c->m->npoint++;
}

/* --- beams ------------------------------------------------------------------------------- */

int compile_axis(Compiler *c, const SpecNode *item, const double *ends, ModelBeam *b) {
  double p0[3], p1[3], z[3], ex[3], ey[3], ez[3], cross[3];
  if (ends) {
    v3_copy(p0, ends);
    v3_copy(p1, ends + 3);
  } else {
    if (spec_vector(c->spec, item, "from", 1, 3, p0, c->err) || spec_vector(c->spec, item, "to", 1, 3, p1, c->err))
      return -1;
    v3_scale(p0, p0, MM);
    v3_scale(p1, p1, MM);
  }
  if (spec_vector(c->spec, item, "z_axis", 1, 3, z, c->err)) return -1;
  v3_sub(ex, p1, p0);
  b->length = v3_norm(ex);
  if (b->length < 1e-9)
    return compile_fail_at(c, item, ends ? NULL : "to", "zero-length beam: its two ends coincide");
  v3_cross(cross, ex, z);
  if (v3_norm(z) == 0.0 || v3_norm(cross) < 1e-6 * b->length * v3_norm(z))
    return compile_fail_at(c, item, "z_axis", "z_axis must be non-zero and not parallel to the beam");
  v3_scale(ex, ex, 1.0 / b->length);
  v3_copy(ez, z);
  v3_axpy(ez, -v3_dot(ez, ex), ex);
  v3_scale(ez, ez, 1.0 / v3_norm(ez));
  v3_cross(ey, ez, ex);
  q_from_axes(b->frame.q, ex, ey, ez);
  v3_copy(b->frame.p, p0);
  return 0;
}

int compile_beam_common(Compiler *c, const SpecNode *item, const double *ends, ModelBeam *b, double *beta) {
  static const char *const theories[] = {"timoshenko", "euler_bernoulli", NULL};
  int im, theory = 0;
  *beta = 0.0;
  if (compile_axis(c, item, ends, b) || compile_lookup(c, item, "material", 0, &im) ||
      spec_enum(c->spec, item, "theory", 0, theories, &theory, c->err) < 0 ||
      compile_positive(c, item, "damping", 0, 1, beta) < 0 || compile_beam_material(c, b, &c->mat[im]))
    return -1;
  b->theory_eb = theory == 1;
  return 0;
}

int compile_beam_material(Compiler *c, ModelBeam *b, const Material *mat) {
  if (mat->density <= 0.0)
    return compile_fail_at(c, mat->node, "density", "density must be > 0: beam nodes need mass");
  b->E = mat->E;
  b->nu = mat->nu;
  b->G = mat->E / (2.0 * (1.0 + mat->nu));
  b->density = mat->density;
  c->density_at = mat->node;
  return 0;
}

void compile_beam_nodes(Compiler *c, ModelBeam *b, int elements, const double *s) {
  b->elements = elements;
  b->first_body = c->m->nbody;
  b->first_elem = c->m->nelem;
  for (int i = 0; i <= elements; i++) {
    ModelBody *body = compile_push_body(c);
    c->src[c->m->nbody - 1] = (BodySource){c->density_at, "density", "density"};
    snprintf(body->name, sizeof body->name, "%s.node%d", b->name, i);
    body->pose0 = b->frame;
    const double x[3] = {s ? s[i] : b->length * i / elements, 0, 0};
    pose_apply(body->pose0.p, &b->frame, x);
  }
}

void compile_lump(Compiler *c, const BeamElement *e, double rho, double A, double Iyy, double Izz,
                  double yc, double zc) {
  /* Per element end: half the mass; rotary inertia of the section about the node (its own,
   * rho I L/2, with the centroid's offset) plus the HRZ lumped share of the element's bending
   * inertia, rho A L^3 / 78 (Hinton, Rock and Zienkiewicz 1976: the consistent diagonal scaled
   * to the lumped translational mass). Products of inertia are left out. */
  const double L = e->L, half = 0.5 * rho * L, hrz = rho * A * L * L * L / 78.0;
  const double add[4] = {half * A, half * (Iyy + Izz + A * (yc * yc + zc * zc)),
                         half * (Iyy + A * zc * zc) + hrz, half * (Izz + A * yc * yc) + hrz};
  const int ends[2] = {e->body_a, e->body_b};
  for (int s = 0; s < 2; s++) {
    ModelBody *b = &c->m->body[ends[s]];
    /* the mass-weighted centroid, in the node's axes */
    const double c_old[3] = {b->com[0], b->com[1], b->com[2]}, total = b->mass + add[0];
    b->com[0] = (c_old[0] * b->mass) / total;
    b->com[1] = (c_old[1] * b->mass + yc * add[0]) / total;
    b->com[2] = (c_old[2] * b->mass + zc * add[0]) / total;
    b->mass += add[0];
    for (int k = 0; k < 3; k++) b->inertia[k] += add[1 + k];
  }
}

void compile_rig_path(const Compiler *c, const SpecNode *node, char *out, size_t len) {
  const char *file = node->file ? node->file : spec_file(c->spec);
  const char *slash = strrchr(file, '/');
  if (node->text[0] == '/' || !slash) snprintf(out, len, "%s", node->text);
  else snprintf(out, len, "%.*s/%s", (int)(slash - file), file, node->text);
}
