/* ctba.c: the twist-beam axle template (paper Table 3): hardpoints -> generic bodies, welds,
 * force elements, points and wheels. Nothing after the compiler knows it was a CTBA.
 *
 * Per side (L: y > 0 as written; R: mirrored in y unless `right_hardpoints` says otherwise):
 *   trailing_arm   a free body, the base of its multibody
 *   knuckle        welded to the arm (the spindle: wheel centre, spin axis)
 *   spring_seat    welded to the arm
 *   wheel          optional: on a revolute joint (the wheel bearing) to the knuckle, about the
 *                  spin axis through the wheel centre
 *   pivot_bush     ground -> arm at trailing_arm_mount, six directions in the bush axes
 *   spring         ground (spring_upper) -> spring seat (spring_lower)
 *   damper         ground (damper_upper) -> arm (damper_lower)
 *   bump_stop      along the damper's line, with a clearance from its design length
 * and the torsion beam from torsion_beam_mount L to R, its end nodes welded to the arms. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "model/compile.h"
#include "propfile/adams.h"

/* The sanity limits of a passenger car's rear axle, m: below them a geometry was most likely
 * typed in metres (README, "Your own axle"). */
#define CTBA_MIN_TRACK 0.8
#define CTBA_MIN_ARM 0.1

#define NHP 7
static const char *const hp_names[NHP + 1] = {"wheel_centre", "trailing_arm_mount", "torsion_beam_mount",
                                              "spring_lower", "spring_upper", "damper_lower", "damper_upper",
                                              NULL}; /* NULL-terminated for spec_check_keys */
enum { WC, TAM, TBM, SPL, SPU, DPL, DPU };
static const char *const side_tag[2] = {"L", "R"};

typedef struct {
  double hp[2][NHP][3];          /* m, world */
  const SpecNode *hp_node[2][NHP];
  const char *name;
  double toe[2], camber[2];      /* rad, static alignment, ISO 8855 (toe-in, top outward positive) */
  const SpecNode *tyre;          /* the tyre block, or NULL (the pads hold the wheel centres) */
  int ground;
  int arm[2], knuckle[2], seat[2];
} Ctba;

static void mirror(double r[3], const double p[3]) { v3_set(r, p[0], -p[1], p[2]); }

static int read_hardpoints(Compiler *c, const SpecNode *item, Ctba *t) {
  const SpecNode *left = spec_get(item, "hardpoints");
  if (!left) return spec_fail(c->err, c->spec, item, "missing required key 'hardpoints'");
  const SpecNode *right = spec_get(item, "right_hardpoints");
  if (spec_check_keys(c->spec, left, "ctba.hardpoints", hp_names, c->err) ||
      (right && spec_check_keys(c->spec, right, "ctba.right_hardpoints", hp_names, c->err)))
    return -1;
  for (int k = 0; k < NHP; k++) {
    double p[3];
    if (spec_vector(c->spec, left, hp_names[k], 1, 3, p, c->err)) return -1;
    v3_scale(t->hp[0][k], p, MM);
    t->hp_node[0][k] = spec_get(left, hp_names[k]);
    const int given = right ? spec_vector(c->spec, right, hp_names[k], 0, 3, p, c->err) : 1;
    if (given < 0) return -1;
    if (given == 0) {
      v3_scale(t->hp[1][k], p, MM);
      t->hp_node[1][k] = spec_get(right, hp_names[k]);
    } else {
      mirror(t->hp[1][k], t->hp[0][k]);
      t->hp_node[1][k] = t->hp_node[0][k];
    }
  }
  /* A geometry no passenger car has is most likely typed in metres: say so first. */
  const double track = t->hp[0][WC][1] - t->hp[1][WC][1];
  if (track < CTBA_MIN_TRACK)
    return spec_fail(c->err, c->spec, t->hp_node[0][WC],
                     "a track of %.4g mm: no passenger car is narrower than %.0f mm (rig files are in mm)", track / MM,
                     CTBA_MIN_TRACK / MM);
  for (int s = 0; s < 2; s++) {
    const double arm = v3_dist(t->hp[s][TAM], t->hp[s][WC]);
    if (arm >= 1e-3 && arm < CTBA_MIN_ARM)
      return spec_fail(c->err, c->spec, t->hp_node[s][TAM],
                       "a trailing arm of %.4g mm from pivot to wheel centre: no CTBA has one under %.0f mm (rig files "
                       "are in mm)", arm / MM, CTBA_MIN_ARM / MM);
    if (fabs(t->hp[s][WC][1]) < fabs(t->hp[s][TBM][1]))
      return spec_fail(c->err, c->spec, t->hp_node[s][WC],
                       "the wheel centre (%s side) lies inboard of the torsion beam's mount: inside the beam (rig files "
                       "are in mm)", s ? "right" : "left");
  }
  /* what makes a geometry impossible, at the point that makes it so */
  for (int s = 0; s < 2; s++) {
    for (int k = 0; k < NHP; k++) {
      const double y = t->hp[s][k][1];
      if (s == 0 ? !(y > 0.0) : !(y < 0.0))
        return spec_fail(c->err, c->spec, t->hp_node[s][k], "%s (%s side) must lie at y %s 0: left is +y (ISO 8855)",
                         hp_names[k], s ? "right" : "left", s ? "<" : ">");
      for (int j = 0; j < k; j++)
        if (v3_dist(t->hp[s][k], t->hp[s][j]) < 1e-3) {
          if (k == TAM && j == WC)
            return spec_fail(c->err, c->spec, t->hp_node[s][k],
                             "a trailing arm of zero length: trailing_arm_mount coincides with wheel_centre");
          return spec_fail(c->err, c->spec, t->hp_node[s][k], "%s coincides with %s (less than 1 mm apart; rig "
                           "files are in mm)", hp_names[k], hp_names[j]);
        }
    }
    if (!(t->hp[s][SPU][2] > t->hp[s][SPL][2]))
      return spec_fail(c->err, c->spec, t->hp_node[s][SPU],
                       "spring_upper (on the body) must lie above spring_lower (on the arm's spring seat)");
    if (!(t->hp[s][DPU][2] > t->hp[s][DPL][2]))
      return spec_fail(c->err, c->spec, t->hp_node[s][DPU],
                       "damper_upper (on the body) must lie above damper_lower (on the arm)");
  }
  return 0;
}

/* A rigid part: mass (kg), inertia (kg mm^2, principal, world axes at the centre of mass) and
 * an optional centre of mass (mm, left side; default `com_default`). Returns the body id. */
static int make_part(Compiler *c, const Ctba *t, const SpecNode *parts, const char *part, int side,
                     const double com_default[3], int *body) {
  const SpecNode *p = spec_get(parts, part);
  if (!p) return spec_fail(c->err, c->spec, parts, "missing required key '%s'", part);
  static const char *const keys[] = {"mass", "inertia", "com", NULL};
  double mass, I[3], com[3];
  if (spec_check_keys(c->spec, p, part, keys, c->err) || compile_positive(c, p, "mass", 1, 0, &mass) ||
      spec_vector(c->spec, p, "inertia", 1, 3, I, c->err))
    return -1;
  for (int k = 0; k < 3; k++)
    if (!(I[k] > 0.0)) return compile_fail_at(c, p, "inertia", "inertia must be three values > 0 (kg mm^2)");
  if (!(I[0] + I[1] >= I[2] && I[1] + I[2] >= I[0] && I[0] + I[2] >= I[1]))
    return compile_fail_at(c, p, "inertia", "these principal inertias violate the triangle inequality");
  const int rc = spec_vector(c->spec, p, "com", 0, 3, com, c->err);
  if (rc < 0) return -1;
  if (rc == 0) {
    v3_scale(com, com, MM);
    if (side) mirror(com, com);
  } else {
    v3_copy(com, com_default);
  }
  ModelBody *b = compile_push_body(c);
  c->src[c->m->nbody - 1] = (BodySource){p, "mass", "inertia"};
  snprintf(b->name, sizeof b->name, "%s.%s_%s", t->name, part, side_tag[side]);
  b->mass = mass;
  for (int k = 0; k < 3; k++) b->inertia[k] = I[k] * MM * MM;
  v3_copy(b->pose0.p, com);
  *body = c->m->nbody - 1;
  return 0;
}

static int point(Compiler *c, const Ctba *t, int side, int hp, int body) {
  char name[MODEL_NAME + 32];
  snprintf(name, sizeof name, "%s.%s_%s", t->name, hp_names[hp], side_tag[side]);
  return compile_push_point(c, name, body, t->hp[side][hp]);
}

static ModelForce *push_force(Compiler *c, const Ctba *t, const char *what, int side, ForceType type, int a, int b) {
  ModelForce *f = compile_push_force(c);
  snprintf(f->name, sizeof f->name, "%s.%s_%s", t->name, what, side_tag[side]);
  f->type = type;
  f->body_a = a;
  f->body_b = b;
  return f;
}

/* A body-frame point of `body` for the world point p. */
static void local(const Compiler *c, int body, const double p[3], double out[3]) {
  const Pose *T = &c->m->body[body].pose0;
  double d[3], qi[4];
  v3_sub(d, p, T->p);
  q_conj(qi, T->q);
  q_rotate(out, qi, d);
}

static void line_ends(const Compiler *c, LineEnds *e, int a, const double pa[3], int b, const double pb[3]) {
  e->body_a = a;
  e->body_b = b;
  local(c, a, pa, e->pa);
  local(c, b, pb, e->pb);
}

/* y(x) -> -y(-x): a law seen in the mirror (odd directions of a mirrored bush). */
static void law_mirror(Law *l) {
  if (!l->tabular) return;
  Table m = l->table;
  for (int i = 0; i < m.n; i++) {
    l->table.x[i] = -m.x[m.n - 1 - i];
    l->table.y[i] = -m.y[m.n - 1 - i];
  }
}

/* `property_file: PATH` of an element (relative to the rig file) into path; 1 if the element
 * has one, 0 if not, -1 (err set) if it is not a file name. An element with a property file
 * takes its laws from it and none of `inline_keys`. */
static int property_file(Compiler *c, const SpecNode *n, const char *const *inline_keys, char *path, size_t len) {
  const SpecNode *f = spec_get(n, "property_file");
  if (!f) return 0;
  if (f->kind != SPEC_SCALAR || !f->text[0])
    return spec_fail(c->err, c->spec, f, "property_file is the path of an Adams/Car property file");
  for (int k = 0; inline_keys[k]; k++)
    if (spec_get(n, inline_keys[k]))
      return compile_fail_at(c, n, inline_keys[k], "give either a property_file or the values inline, not both");
  compile_rig_path(c, f, path, len);
  return 1;
}

/* A property file's error as the rig's: "RIG:LINE:COL: in PROPFILE:LINE:COL: ..." would be two
 * positions; the property file's own position is the one to fix, so it is kept as it is. */
static int property_fail(Compiler *c, const char *msg) {
  snprintf(c->err->msg, sizeof c->err->msg, "%s", msg);
  return -1;
}

static int make_bush(Compiler *c, const Ctba *t, const SpecNode *item, int side) {
  const SpecNode *n = spec_get(item, "pivot_bush");
  if (!n) return spec_fail(c->err, c->spec, item, "missing required key 'pivot_bush'");
  static const char *const keys[] = {"x_axis", "z_axis", "property_file", "stiffness", "rotational_stiffness",
                                     "damping", "rotational_damping", NULL};
  if (spec_check_keys(c->spec, n, "pivot_bush", keys, c->err)) return -1;
  ModelForce *f = push_force(c, t, "pivot_bush", side, FORCE_BUSH, t->ground, t->arm[side]);
  Bush *b = &f->bush;
  b->body_a = t->ground;
  b->body_b = t->arm[side];
  double ex[3] = {1, 0, 0}, ez[3] = {0, 0, 1}, ey[3], c3[3] = {0, 0, 0}, r3[3] = {0, 0, 0};
  char path[1024];
  const int from_file = property_file(c, n, keys + 3, path, sizeof path);
  if (from_file < 0 || spec_vector(c->spec, n, "x_axis", 0, 3, ex, c->err) < 0 ||
      spec_vector(c->spec, n, "z_axis", 0, 3, ez, c->err) < 0)
    return -1;
  if (from_file) { /* an Adams .bus: its six curves and dampings, already SI */
    AdamsBushing bus;
    char msg[sizeof c->err->msg];
    if (adams_read_bushing(path, &bus, msg, sizeof msg)) return property_fail(c, msg);
    for (int k = 0; k < 6; k++) b->law[k] = bus.stiffness[k], b->c[k] = bus.damping[k];
  } else {
    if (compile_law3(c, n, "stiffness", MM, 1.0, b->law) ||
        compile_law3(c, n, "rotational_stiffness", DEG, MM, b->law + 3) ||
        spec_vector(c->spec, n, "damping", 0, 3, c3, c->err) < 0 ||
        spec_vector(c->spec, n, "rotational_damping", 0, 3, r3, c->err) < 0)
      return -1;
    for (int k = 0; k < 3; k++) {
      if (c3[k] < 0.0 || r3[k] < 0.0)
        return compile_fail_at(c, n, c3[k] < 0.0 ? "damping" : "rotational_damping", "damping must be >= 0");
      b->c[k] = c3[k] / MM;           /* N s/mm -> N s/m */
      b->c[3 + k] = r3[k] * MM / DEG; /* N mm s/deg -> N m s/rad */
    }
  }
  if (v3_norm(ex) == 0.0) return compile_fail_at(c, n, "x_axis", "x_axis must be non-zero");
  v3_scale(ex, ex, 1.0 / v3_norm(ex));
  v3_axpy(ez, -v3_dot(ez, ex), ex);
  if (v3_norm(ez) < 1e-6) return compile_fail_at(c, n, "z_axis", "z_axis must be non-zero and not parallel to x_axis");
  v3_scale(ez, ez, 1.0 / v3_norm(ez));
  if (side) { /* the mirror image, made right-handed again by reversing y */
    mirror(ex, ex);
    mirror(ez, ez);
    law_mirror(&b->law[1]);
    law_mirror(&b->law[3]);
    law_mirror(&b->law[5]);
  }
  v3_cross(ey, ez, ex);
  Pose frame;
  q_from_axes(frame.q, ex, ey, ez);
  v3_copy(frame.p, t->hp[side][TAM]);
  /* frame_a in ground coordinates (the ground sits at the origin, unrotated), frame_b in the arm's */
  b->frame_a = frame;
  const Pose *arm = &c->m->body[t->arm[side]].pose0;
  Pose arm_inv;
  q_conj(arm_inv.q, arm->q);
  double d[3];
  v3_scale(d, arm->p, -1.0);
  q_rotate(arm_inv.p, arm_inv.q, d);
  pose_mul(&b->frame_b, &arm_inv, &frame);
  return 0;
}

static int make_spring(Compiler *c, const Ctba *t, const SpecNode *item, int side) {
  const SpecNode *n = spec_get(item, "spring");
  if (!n) return spec_fail(c->err, c->spec, item, "missing required key 'spring'");
  static const char *const keys[] = {"property_file", "stiffness", "free_length", "preload", NULL};
  if (spec_check_keys(c->spec, n, "spring", keys, c->err)) return -1;
  ModelForce *f = push_force(c, t, "spring", side, FORCE_SPRING, t->ground, t->seat[side]);
  Spring *s = &f->spring;
  line_ends(c, &s->ends, t->ground, t->hp[side][SPU], t->seat[side], t->hp[side][SPL]);
  static const char *const in_file[] = {"stiffness", "free_length", NULL}; /* a preload may stay: see below */
  char path[1024];
  const int from_file = property_file(c, n, in_file, path, sizeof path);
  if (from_file < 0) return -1;
  AdamsSpring spr;
  if (from_file) { /* an Adams .spr: its curve and free length (a `preload` replaces the free length) */
    char msg[sizeof c->err->msg];
    if (adams_read_spring(path, &spr, msg, sizeof msg)) return property_fail(c, msg);
    s->law = spr.force;
  } else if (compile_law(c, n, "stiffness", MM, 1.0, &s->law)) {
    return -1;
  }
  const double L = v3_dist(t->hp[side][SPU], t->hp[side][SPL]);
  double preload, free_length;
  const int has_p = spec_number(c->spec, n, "preload", 0, &preload, c->err);
  const int has_f = compile_positive(c, n, "free_length", 0, 0, &free_length);
  if (has_p < 0 || has_f < 0) return -1;
  if (from_file && has_p != 0) {
    s->free_length = spr.free_length;
    return 0;
  }
  if (!from_file && (has_p == 0) == (has_f == 0))
    return spec_fail(c->err, c->spec, n, "give the spring either 'preload' (N at the design length) or 'free_length' (mm)");
  if (has_f == 0) {
    s->free_length = free_length * MM;
    return 0;
  }
  if (preload < 0.0) return compile_fail_at(c, n, "preload", "preload must be >= 0 (N, compression)");
  double x;
  if (!s->law.tabular) {
    if (s->law.k <= 0.0) return compile_fail_at(c, n, "stiffness", "a preloaded spring needs a stiffness > 0");
    x = preload / s->law.k;
  } else if (table_invert(&s->law.table, preload, &x)) {
    return compile_fail_at(c, n, "stiffness", "to turn a preload into a free length, the spring's force must increase along its table");
  }
  s->free_length = L + x;
  return 0;
}

static int make_damper_and_stop(Compiler *c, const Ctba *t, const SpecNode *item, int side) {
  const SpecNode *n = spec_get(item, "damper");
  if (!n) return spec_fail(c->err, c->spec, item, "missing required key 'damper'");
  static const char *const dkeys[] = {"property_file", "force_velocity", NULL};
  if (spec_check_keys(c->spec, n, "damper", dkeys, c->err)) return -1;
  char path[1024], msg[sizeof c->err->msg];
  const int damper_file = property_file(c, n, dkeys + 1, path, sizeof path);
  if (damper_file < 0) return -1;
  const SpecNode *tab = spec_get(n, "force_velocity");
  if (!tab && !damper_file) return spec_fail(c->err, c->spec, n, "missing required key 'force_velocity' (or a property_file)");
  ModelForce *f = push_force(c, t, "damper", side, FORCE_DAMPER, t->ground, t->arm[side]);
  line_ends(c, &f->damper.ends, t->ground, t->hp[side][DPU], t->arm[side], t->hp[side][DPL]);
  if (damper_file) { /* an Adams .dpr */
    AdamsDamper dpr;
    if (adams_read_damper(path, &dpr, msg, sizeof msg)) return property_fail(c, msg);
    f->damper.force_velocity = dpr.force.table;
  } else if (compile_table_node(c, tab, MM, 1.0, &f->damper.force_velocity)) {
    return -1;
  }

  const SpecNode *b = spec_get(item, "bump_stop");
  if (!b) return spec_fail(c->err, c->spec, item, "missing required key 'bump_stop'");
  static const char *const bkeys[] = {"clearance", "property_file", "force_displacement", NULL};
  if (spec_check_keys(c->spec, b, "bump_stop", bkeys, c->err)) return -1;
  const int stop_file = property_file(c, b, bkeys + 2, path, sizeof path);
  if (stop_file < 0) return -1;
  ModelForce *s = push_force(c, t, "bump_stop", side, FORCE_BUMPSTOP, t->ground, t->arm[side]);
  BumpStop *bs = &s->bumpstop;
  line_ends(c, &bs->ends, t->ground, t->hp[side][DPU], t->arm[side], t->hp[side][DPL]);
  bs->design_length = v3_dist(t->hp[side][DPU], t->hp[side][DPL]);
  const SpecNode *fd = spec_get(b, "force_displacement");
  if (!fd && !stop_file)
    return spec_fail(c->err, c->spec, b, "missing required key 'force_displacement' (or a property_file)");
  if (compile_positive(c, b, "clearance", 1, 1, &bs->clearance)) return -1;
  if (stop_file) { /* an Adams .bum; the clearance is the rig's, as in an Adams subsystem */
    AdamsBumpStop bum;
    if (adams_read_bumpstop(path, &bum, msg, sizeof msg)) return property_fail(c, msg);
    bs->force_displacement = bum.force.table;
  } else if (compile_table_node(c, fd, MM, 1.0, &bs->force_displacement)) {
    return -1;
  }
  bs->clearance *= MM;
  if (bs->clearance >= bs->design_length)
    return compile_fail_at(c, b, "clearance", "the clearance is longer than the damper line it sits on");
  return 0;
}

/* The torsion beam between the mounts; its end nodes are welded to the arms. */
static int make_beam(Compiler *c, const Ctba *t, const SpecNode *item) {
  const SpecNode *n = spec_get(item, "torsion_beam");
  if (!n) return spec_fail(c->err, c->spec, item, "missing required key 'torsion_beam'");
  if (c->m->nprofile == 0) return spec_fail(c->err, c->spec, n, "the torsion beam needs 'profiles'");
  ModelBeam *b = compile_push_beam(c);
  snprintf(b->name, sizeof b->name, "%s.beam", t->name);
  double ends[6];
  v3_copy(ends, t->hp[0][TBM]);
  v3_copy(ends + 3, t->hp[1][TBM]);
  if (compile_torsion_beam(c, n, ends, b)) return -1;
  c->m->body[b->first_body].weld = t->arm[0];
  c->m->body[b->first_body + b->elements].weld = t->arm[1];
  return 0;
}

/* The spin axis (outward) of a wheel with the side's static toe and camber: the unit vector
 * whose toe atan2(x, out) and camber atan2(-z, out) are exactly the given angles (out = +y
 * on the left, -y on the right), the same measure the toe and camber channels take. */
static void spin_axis(const Ctba *t, int side, double a[3]) {
  v3_set(a, tan(t->toe[side]), side ? -1.0 : 1.0, -tan(t->camber[side]));
  v3_scale(a, a, 1.0 / v3_norm(a));
}

/* `alignment: {toe: DEG or [L, R], camber: DEG or [L, R]}`, optional (0). */
static int read_alignment(Compiler *c, const SpecNode *item, Ctba *t) {
  const SpecNode *n = spec_get(item, "alignment");
  if (!n) return 0;
  static const char *const keys[] = {"toe", "camber", NULL};
  if (spec_check_keys(c->spec, n, "ctba.alignment", keys, c->err)) return -1;
  double *out[2] = {t->toe, t->camber};
  static const double limit[2] = {5.0, 10.0}; /* deg: beyond, no road car's static alignment */
  for (int k = 0; k < 2; k++) {
    const SpecNode *v = spec_get(n, keys[k]);
    double lr[2] = {0.0, 0.0};
    if (!v) continue;
    if (v->kind == SPEC_SEQ) {
      if (spec_vector(c->spec, n, keys[k], 1, 2, lr, c->err)) return -1;
    } else {
      if (spec_number(c->spec, n, keys[k], 1, &lr[0], c->err)) return -1;
      lr[1] = lr[0];
    }
    for (int s = 0; s < 2; s++) {
      if (!(fabs(lr[s]) <= limit[k]))
        return spec_fail(c->err, c->spec, v, "static %s of %g deg: give degrees within +-%g (ISO 8855: toe-in and "
                         "camber with the wheel top outward positive)", keys[k], lr[s], limit[k]);
      out[k][s] = lr[s] * DEG;
    }
  }
  return 0;
}

/* The pad body under a tyre: light, so that it carries the loads and not a weight of its own
 * (its period on the tyre stays far above the step: README, "Tyres"). */
#define PAD_MASS 0.5        /* kg */
#define PAD_INERTIA 5e-4    /* kg m^2, about each axis */
/* A direction a tyre does not give a stiffness for is held by this (as good as rigid next to
 * the bushes and the tyre's own rates). */
#define TYRE_RIGID 1e9      /* N/m */
#define TYRE_RIGID_ROT 1e7  /* N m/rad */
#define TYRE_MIN_RADIUS 0.15 /* m: a smaller tyre radius was most likely typed in metres */

/* `tyre: {radius, vertical_stiffness, lateral_stiffness, longitudinal_stiffness}`: the contact
 * patch is the point `radius` below the wheel centre in the wheel's plane (a point on the
 * knuckle, where patch loads act); the rig's pad holds a pad body tied to the knuckle by a bush
 * with the tyre's rates (vertical along world z, lateral along y, longitudinal along x;
 * rotations and unrated directions as good as rigid). Generic bodies, points and a bush:
 * nothing after the compiler knows it is a tyre. */
static int make_tyre(Compiler *c, const Ctba *t, int side) {
  const SpecNode *n = t->tyre;
  if (!n) return 0;
  double radius, kz, ky = -1.0, kx = -1.0;
  if (compile_positive(c, n, "radius", 1, 0, &radius) || compile_positive(c, n, "vertical_stiffness", 1, 0, &kz) ||
      compile_positive(c, n, "lateral_stiffness", 0, 0, &ky) < 0 ||
      compile_positive(c, n, "longitudinal_stiffness", 0, 0, &kx) < 0)
    return -1;
  ModelWheel *w = &c->m->wheel[side];
  const double *wc = t->hp[side][WC];
  if (radius < TYRE_MIN_RADIUS / MM)
    return compile_fail_at(c, n, "radius", "a tyre radius under 150 mm: no passenger car has one (rig files are in mm)");
  /* down in the wheel's plane: -z without its part along the spin axis */
  double down[3] = {0, 0, -1}, patch[3];
  v3_axpy(down, -v3_dot(down, w->spin_axis), w->spin_axis);
  v3_scale(down, down, 1.0 / v3_norm(down));
  v3_copy(patch, wc);
  v3_axpy(patch, radius * MM, down);
  char name[MODEL_NAME + 32];
  snprintf(name, sizeof name, "%s.contact_patch_%s", t->name, side_tag[side]);
  w->patch_point = compile_push_point(c, name, t->knuckle[side], patch);
  /* The pad body and the tyre's bush sit at the wheel centre's height: the contact force of a
   * rolling wheel passes under its centre whatever the arm's pitch, where a point fixed to the
   * knuckle at the patch would swing with the arm (a braked wheel: 12 % softer in roll on the
   * compact axle). The pad's travel is the patch's. */
  ModelBody *pad = compile_push_body(c); /* a free body, world axes */
  snprintf(pad->name, sizeof pad->name, "%s.pad_%s", t->name, side_tag[side]);
  pad->mass = PAD_MASS;
  for (int k = 0; k < 3; k++) pad->inertia[k] = PAD_INERTIA;
  v3_copy(pad->pose0.p, wc);
  const int pad_id = c->m->nbody - 1;
  snprintf(name, sizeof name, "%s.pad_%s", t->name, side_tag[side]);
  w->pad_point = compile_push_point(c, name, pad_id, wc);
  ModelForce *f = push_force(c, t, "tyre", side, FORCE_BUSH, t->knuckle[side], pad_id);
  Bush *b = &f->bush;
  b->body_a = t->knuckle[side];
  b->body_b = pad_id;
  const double rates[6] = {kx > 0 ? kx / MM : TYRE_RIGID, ky > 0 ? ky / MM : TYRE_RIGID, kz / MM,
                           TYRE_RIGID_ROT, TYRE_RIGID_ROT, TYRE_RIGID_ROT};
  for (int k = 0; k < 6; k++) b->law[k] = (Law){.tabular = 0, .k = rates[k]};
  w->pad_compliance = 1.0 / rates[2];
  /* bush axes: world axes at the wheel centre (the knuckle and the pad are unrotated) */
  pose_identity(&b->frame_a);
  pose_identity(&b->frame_b);
  local(c, t->knuckle[side], wc, b->frame_a.p);
  return 0;
}

static int make_side(Compiler *c, Ctba *t, const SpecNode *item, int side) {
  const SpecNode *parts = spec_get(item, "parts");
  if (!parts) return spec_fail(c->err, c->spec, item, "missing required key 'parts'");
  static const char *const part_keys[] = {"trailing_arm", "knuckle", "spring_seat", "wheel", NULL};
  if (spec_check_keys(c->spec, parts, "ctba.parts", part_keys, c->err)) return -1;
  const double (*hp)[3] = t->hp[side];
  double mid[3];
  v3_add(mid, hp[TAM], hp[WC]);
  v3_scale(mid, mid, 0.5);
  if (make_part(c, t, parts, "trailing_arm", side, mid, &t->arm[side]) ||
      make_part(c, t, parts, "knuckle", side, hp[WC], &t->knuckle[side]) ||
      make_part(c, t, parts, "spring_seat", side, hp[SPL], &t->seat[side]))
    return -1;
  c->m->body[t->knuckle[side]].weld = t->arm[side];
  c->m->body[t->seat[side]].weld = t->arm[side];
  int wheel_body = -1;
  if (spec_get(parts, "wheel")) { /* the wheel on its bearing: a real joint, free to spin */
    int wheel;
    if (make_part(c, t, parts, "wheel", side, hp[WC], &wheel)) return -1;
    wheel_body = wheel;
    ModelBody *b = &c->m->body[wheel];
    if (v3_dist(b->pose0.p, hp[WC]) > 1e-6)
      return compile_fail_at(c, spec_get(parts, "wheel"), "com", "the wheel spins about its centre: no 'com' offset");
    b->weld = t->knuckle[side];
    b->hinge = 1;
    v3_copy(b->hinge_pivot, hp[WC]);
    v3_set(b->hinge_axis, 0, side ? -1.0 : 1.0, 0);
  }
  const int pc = point(c, t, side, WC, t->knuckle[side]);
  const int pp = point(c, t, side, TAM, t->arm[side]);
  point(c, t, side, TBM, t->arm[side]);
  point(c, t, side, SPL, t->seat[side]);
  point(c, t, side, SPU, t->ground);
  point(c, t, side, DPL, t->arm[side]);
  point(c, t, side, DPU, t->ground);
  ModelWheel *w = &c->m->wheel[side];
  w->centre = pc;
  w->pivot_point = pp;
  w->pad_point = pc;
  w->patch_point = -1;
  spin_axis(t, side, w->spin_axis); /* the knuckle is unrotated: world axes */
  if (wheel_body >= 0) v3_copy(c->m->body[wheel_body].hinge_axis, w->spin_axis);
  w->pivot = c->m->nforce;
  return make_bush(c, t, item, side) || make_spring(c, t, item, side) || make_damper_and_stop(c, t, item, side) ||
         make_tyre(c, t, side);
}

int compile_ctba(Compiler *c, const SpecNode *model) {
  const SpecNode *item = spec_get(model, "ctba");
  if (!item) return 0;
  static const char *const keys[] = {"name", "hardpoints", "right_hardpoints", "alignment", "tyre", "parts",
                                     "torsion_beam", "pivot_bush", "spring", "damper", "bump_stop", NULL};
  Ctba t;
  memset(&t, 0, sizeof t);
  if (spec_check_keys(c->spec, item, "ctba", keys, c->err) || spec_string(c->spec, item, "name", 1, &t.name, c->err))
    return -1;
  if (strlen(t.name) >= 24 || strchr(t.name, '.') || !t.name[0])
    return compile_fail_at(c, item, "name", "the axle's name must be 1 to 23 characters, without '.'");
  if (read_hardpoints(c, item, &t) || read_alignment(c, item, &t)) return -1;
  static const char *const tyre_keys[] = {"radius", "vertical_stiffness", "lateral_stiffness", "longitudinal_stiffness",
                                          NULL};
  t.tyre = spec_get(item, "tyre");
  if (t.tyre && spec_check_keys(c->spec, t.tyre, "ctba.tyre", tyre_keys, c->err)) return -1;
  ModelBody *g = compile_push_body(c);
  snprintf(g->name, sizeof g->name, "ground");
  g->fixed = 1;
  t.ground = c->m->nbody - 1;
  for (int s = 0; s < 2; s++)
    if (make_side(c, &t, item, s)) return -1;
  c->m->nwheel = 2;
  return make_beam(c, &t, item);
}
