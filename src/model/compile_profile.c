/* compile_profile.c: the `profiles:` list of a rig file -> thin-walled Profiles (SI).
 *
 * A profile is a shape with midline dimensions in mm (channel, v, hat, angle, rect_tube,
 * circle_tube) or a free polyline, placed in the beam's section plane by `rotate` (deg, about
 * the beam axis) and then `offset` ([y, z] mm). profile_check() rejects impossible ones; its
 * message points at the polyline point or at the profile. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/compile.h"

typedef enum { P_CHANNEL, P_V, P_HAT, P_ANGLE, P_RECT_TUBE, P_CIRCLE_TUBE, P_POLYLINE } Shape;

static int read_polyline(Compiler *c, const SpecNode *item, Profile *p) {
  const SpecNode *pts = compile_seq(c, item, "points", 1);
  if (!pts) return -1;
  if (pts->n < 2 || pts->n > PROFILE_MAX_POINTS)
    return spec_fail(c->err, c->spec, pts, "a polyline needs 2 to %d points, got %d", PROFILE_MAX_POINTS, pts->n);
  p->n = pts->n;
  for (int i = 0; i < pts->n; i++) {
    const SpecNode *pt = pts->items[i];
    if (pt->kind != SPEC_SEQ || pt->n != 2)
      return spec_fail(c->err, c->spec, pt, "expected a point [y, z] in mm");
    double yz[2];
    for (int k = 0; k < 2; k++)
      if (spec_node_number(c->spec, pt->items[k], &yz[k], c->err)) return -1;
    p->y[i] = yz[0] * MM;
    p->z[i] = yz[1] * MM;
  }
  if (spec_bool(c->spec, item, "closed", 0, &p->closed, c->err) < 0) return -1;
  const SpecNode *t = spec_get(item, "thickness");
  const int nseg = p->closed ? p->n : p->n - 1;
  if (t && t->kind == SPEC_SEQ) {
    if (t->n != nseg)
      return spec_fail(c->err, c->spec, t, "expected %d thicknesses (one per segment), got %d", nseg, t->n);
    for (int i = 0; i < nseg; i++) {
      double v;
      if (spec_node_number(c->spec, t->items[i], &v, c->err)) return -1;
      if (v <= 0) return spec_fail(c->err, c->spec, t->items[i], "thickness must be > 0, got %g", v);
      p->t[i] = v * MM;
    }
  } else {
    double v;
    if (compile_positive(c, item, "thickness", 1, 0, &v)) return -1;
    for (int i = 0; i < nseg; i++) p->t[i] = v * MM;
  }
  return 0;
}

/* A shape's dimensions; `keys` lists what it needs, in the generator's order. */
static int read_dims(Compiler *c, const SpecNode *item, const char *const *keys, double *out) {
  for (int i = 0; keys[i]; i++)
    if (compile_positive(c, item, keys[i], 1, 0, &out[i])) return -1;
  return 0;
}

static int read_shape(Compiler *c, const SpecNode *item, Shape shape, Profile *p) {
  static const char *const channel[] = {"web", "flange", "thickness", NULL};
  static const char *const v[] = {"leg", "angle", "thickness", NULL};
  static const char *const hat[] = {"width", "depth", "flange", "thickness", NULL};
  static const char *const angle[] = {"leg_y", "leg_z", "thickness", NULL};
  static const char *const rect[] = {"width", "height", "thickness", NULL};
  static const char *const circle[] = {"diameter", "thickness", NULL};
  double d[4];
  switch (shape) {
    case P_CHANNEL: {
      if (read_dims(c, item, channel, d)) return -1;
      double flare = 0.0; /* legs leaning outwards from the web's normal */
      if (spec_number(c->spec, item, "flare", 0, &flare, c->err) < 0) return -1;
      if (flare <= -90.0 || flare >= 90.0) return compile_fail_at(c, item, "flare", "flare must lie in (-90, 90) deg");
      profile_channel(p, d[0] * MM, d[1] * MM, d[2] * MM);
      const double dy = d[1] * MM * sin(flare * DEG), dz = d[1] * MM * cos(flare * DEG);
      p->y[0] = p->y[1] - dy;
      p->z[0] = dz;
      p->y[3] = p->y[2] + dy;
      p->z[3] = dz;
      return 0;
    }
    case P_V:
      if (read_dims(c, item, v, d)) return -1;
      if (d[1] >= 180.0) return compile_fail_at(c, item, "angle", "a V's included angle must be < 180 deg");
      profile_v(p, d[0] * MM, d[1] * DEG, d[2] * MM);
      return 0;
    case P_HAT:
      if (read_dims(c, item, hat, d)) return -1;
      profile_hat(p, d[0] * MM, d[1] * MM, d[2] * MM, d[3] * MM);
      return 0;
    case P_ANGLE:
      if (read_dims(c, item, angle, d)) return -1;
      profile_angle(p, d[0] * MM, d[1] * MM, d[2] * MM);
      return 0;
    case P_RECT_TUBE:
      if (read_dims(c, item, rect, d)) return -1;
      profile_rect_tube(p, d[0] * MM, d[1] * MM, d[2] * MM);
      return 0;
    case P_CIRCLE_TUBE: {
      if (read_dims(c, item, circle, d)) return -1;
      int segments = 48;
      if (spec_int(c->spec, item, "segments", 0, &segments, c->err) < 0) return -1;
      if (segments < 8 || segments > PROFILE_MAX_POINTS)
        return compile_fail_at(c, item, "segments", "segments must be 8 to 64");
      profile_circle_tube(p, d[0] * MM, d[1] * MM, segments);
      return 0;
    }
    case P_POLYLINE:
      return read_polyline(c, item, p);
  }
  return -1;
}

/* rotate (deg) about the origin, then offset ([y, z] mm). */
static int place(Compiler *c, const SpecNode *item, Profile *p) {
  double rot = 0.0, off[2] = {0, 0};
  if (spec_number(c->spec, item, "rotate", 0, &rot, c->err) < 0 ||
      spec_vector(c->spec, item, "offset", 0, 2, off, c->err) < 0)
    return -1;
  const double cr = cos(rot * DEG), sr = sin(rot * DEG);
  for (int i = 0; i < p->n; i++) {
    const double y = p->y[i], z = p->z[i];
    p->y[i] = cr * y - sr * z + off[0] * MM;
    p->z[i] = sr * y + cr * z + off[1] * MM;
  }
  return 0;
}

static int compile_profile(Compiler *c, const SpecNode *item, Profile *p) {
  static const char *const keys[] = {"name", "shape", "web", "flange", "flare", "leg", "angle", "width",
                                     "depth", "height", "leg_y", "leg_z", "diameter", "segments",
                                     "thickness", "points", "closed", "rotate", "offset", NULL};
  static const char *const shapes[] = {"channel", "v", "hat", "angle", "rect_tube", "circle_tube",
                                       "polyline", NULL};
  static const char *const used[][5] = {
      {"web", "flange", "flare"}, {"leg", "angle"}, {"width", "depth", "flange"}, {"leg_y", "leg_z"},
      {"width", "height"}, {"diameter", "segments"}, {"points", "closed"}};
  static const char *const dims[] = {"web", "flange", "flare", "leg", "angle", "width", "depth", "height",
                                     "leg_y", "leg_z", "diameter", "segments", "points", "closed"};
  int shape;
  if (spec_check_keys(c->spec, item, "profile", keys, c->err) ||
      spec_enum(c->spec, item, "shape", 1, shapes, &shape, c->err))
    return -1;
  char kind[64];
  snprintf(kind, sizeof kind, "a %s profile", shapes[shape]);
  if (compile_foreign_keys(c, item, dims, sizeof dims / sizeof dims[0], used[shape], 5, kind)) return -1;
  memset(p, 0, sizeof *p);
  if (read_shape(c, item, (Shape)shape, p) || place(c, item, p)) return -1;
  char msg[256];
  int bad = -1;
  if (profile_check(p, &bad, msg, sizeof msg) == 0) return 0;
  const SpecNode *pts = spec_get(item, "points");
  if (shape == P_POLYLINE && pts && bad >= 0 && bad < pts->n)
    return spec_fail(c->err, c->spec, pts->items[bad], "bad profile: %s", msg);
  return spec_fail(c->err, c->spec, item, "bad profile: %s", msg);
}

int compile_profiles(Compiler *c, const SpecNode *model) {
  const SpecNode *list = compile_seq(c, model, "profiles", 0);
  if (!list) return spec_get(model, "profiles") ? -1 : 0;
  Model *m = c->m;
  m->profile = calloc((size_t)list->n, sizeof *m->profile);
  m->nprofile = list->n;
  for (int i = 0; i < list->n; i++) {
    const char *name;
    if (compile_name(c, list->items[i], list, i, &name) ||
        compile_profile(c, list->items[i], &m->profile[i].profile))
      return -1;
    snprintf(m->profile[i].name, sizeof m->profile[i].name, "%s", name);
  }
  return 0;
}
