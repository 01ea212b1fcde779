/* scene.c: model + body poses -> the primitives of one frame (GL-free), and the camera.
 *
 * What is drawn, from the model alone (no meshes yet):
 *   wheel          a tyre-like torus at the wheel centre around its spin axis, and a rim disc
 *   trailing arm   a tube from the pivot to the wheel centre, and a web to each beam end
 *                  welded to it
 *   pivot bush     a short cylinder along the bush's x axis, moving with the arm
 *   spring         a helix between its two attachment points (it compresses with the run),
 *                  with a seat at each end
 *   damper         two telescoping cylinders: the body from the lower point, the rod from the
 *                  upper one
 *   beam           a thin-walled beam as its real profile (model_profile_at) with its
 *                  thickness, swept along the node frames (cubic Hermite positions along the
 *                  nodes' axes, normalised-lerp rotations), coloured by the section's twist
 *                  from the design pose (relative to the beam's mean); a uniform beam as a
 *                  tube of its section's area
 * Sizes of the parts that the model does not give (tyre, coil, tube radii) are fixed below. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "render/scene.h"
#include "render/shapes.h"

#define TYRE_R 0.235      /* m: torus major radius ... */
#define TYRE_TUBE 0.08    /* ... and tube radius: 630 mm outer diameter, 160 mm wide */
#define RIM_R 0.165
#define RIM_HALF 0.04     /* m: half the rim disc's width */
#define ARM_R 0.03
#define WEB_R 0.024
#define BUSH_R 0.036
#define BUSH_HALF 0.04
#define COIL_R 0.055
#define WIRE_R 0.0075
#define COILS 6.0
#define SEAT_R 0.075
#define DAMPER_R 0.026
#define ROD_R 0.011
#define BEAM_STATION 0.02 /* m between the drawn stations of a beam */

static const float part_rgb[PART_COUNT][3] = {
    [PART_ARM] = {0.20f, 0.42f, 0.78f},        [PART_TYRE] = {0.16f, 0.16f, 0.18f},
    [PART_RIM] = {0.90f, 0.62f, 0.12f},        [PART_SPRING] = {0.80f, 0.16f, 0.14f},
    [PART_SEAT] = {0.45f, 0.45f, 0.48f},       [PART_DAMPER_BODY] = {0.25f, 0.62f, 0.32f},
    [PART_DAMPER_ROD] = {0.78f, 0.78f, 0.80f}, [PART_BUSH] = {0.30f, 0.30f, 0.30f},
    [PART_BEAM] = {0.80f, 0.80f, 0.82f},       [PART_GRID] = {0.72f, 0.74f, 0.78f},
    [PART_AXIS_X] = {0.85f, 0.10f, 0.10f},     [PART_AXIS_Y] = {0.10f, 0.65f, 0.15f},
    [PART_AXIS_Z] = {0.12f, 0.25f, 0.90f},
};

void scene_part_colour(ScenePart part, float rgb[3]) {
  for (int k = 0; k < 3; k++) rgb[k] = part_rgb[part][k];
}

void scene_twist_colour(double v, float rgb[3]) {
  static const float lo[3] = {0.23f, 0.30f, 0.75f}, mid[3] = {0.86f, 0.86f, 0.86f}, hi[3] = {0.71f, 0.02f, 0.15f};
  v = fmax(-1.0, fmin(1.0, v));
  const float *end = v < 0 ? lo : hi;
  const float f = (float)fabs(v);
  for (int k = 0; k < 3; k++) rgb[k] = mid[k] + f * (end[k] - mid[k]);
}

void scene_init(Scene *s) {
  memset(s, 0, sizeof *s);
  scene_clear(s);
}

void scene_clear(Scene *s) {
  s->ntri = s->nline = 0;
  s->mesh_lo = s->mesh_hi = 0;
  s->has_twist = 0, s->twist_range = 0.0, s->oom = 0; /* twist_fixed stays */
  for (int k = 0; k < 3; k++) s->lo[k] = INFINITY, s->hi[k] = -INFINITY;
}

void scene_free(Scene *s) {
  free(s->tri);
  free(s->line);
  memset(s, 0, sizeof *s);
}

void scene_scaled_poses(const Model *m, const Pose *pose, double scale, Pose *out) {
  for (int i = 0; i < m->nbody; i++) {
    const Pose *T0 = &m->body[i].pose0;
    double qi[4], dq[4], rv[3];
    for (int k = 0; k < 3; k++) out[i].p[k] = T0->p[k] + scale * (pose[i].p[k] - T0->p[k]);
    q_conj(qi, T0->q);
    q_mul(dq, pose[i].q, qi);
    q_to_rotvec(rv, dq);
    v3_scale(rv, rv, scale);
    q_from_rotvec(dq, rv);
    q_mul(out[i].q, dq, T0->q);
    q_normalize(out[i].q);
  }
}

static void point_world(const Model *m, const Pose *pose, int p, double out[3]) {
  pose_apply(out, &pose[m->point[p].body], m->point[p].p);
}

/* --- wheels, arms, force elements ------------------------------------------------------- */

static void spin_axis(const Model *m, const Pose *pose, int w, double out[3]) {
  q_rotate(out, pose[m->point[m->wheel[w].centre].body].q, m->wheel[w].spin_axis);
}

void scene_wheel_face(const Model *m, const Pose *pose, double scale, int w, double out[3]) {
  Pose *drawn = malloc((size_t)m->nbody * sizeof *drawn);
  double c[3], a[3];
  if (!drawn) return;
  scene_scaled_poses(m, pose, scale, drawn);
  point_world(m, drawn, m->wheel[w].centre, c);
  spin_axis(m, drawn, w, a);
  for (int k = 0; k < 3; k++) out[k] = c[k] + RIM_HALF * a[k];
  free(drawn);
}

static void wheel(const Model *m, const Pose *pose, int w, Scene *s) {
  double c[3], a[3], in[3], out[3];
  point_world(m, pose, m->wheel[w].centre, c);
  spin_axis(m, pose, w, a);
  shapes_torus(s, c, a, TYRE_R, TYRE_TUBE, part_rgb[PART_TYRE]);
  for (int k = 0; k < 3; k++) in[k] = c[k] - RIM_HALF * a[k], out[k] = c[k] + RIM_HALF * a[k];
  shapes_cylinder(s, in, out, RIM_R, part_rgb[PART_RIM]);
}

/* The closest point to p on the segment a..b. */
static void closest_on_segment(const double a[3], const double b[3], const double p[3], double out[3]) {
  double ab[3], ap[3];
  v3_sub(ab, b, a);
  v3_sub(ap, p, a);
  const double L2 = v3_dot(ab, ab), t = L2 > 0 ? fmax(0.0, fmin(1.0, v3_dot(ap, ab) / L2)) : 0.0;
  for (int k = 0; k < 3; k++) out[k] = a[k] + t * ab[k];
}

static void arm(const Model *m, const Pose *pose, int w, Scene *s) {
  const ModelWheel *wh = &m->wheel[w];
  if (wh->pivot_point < 0) return;
  double a[3], b[3];
  point_world(m, pose, wh->pivot_point, a);
  point_world(m, pose, wh->centre, b);
  shapes_cylinder(s, a, b, ARM_R, part_rgb[PART_ARM]);
  const int arm_body = model_root(m, m->point[wh->pivot_point].body);
  for (int i = 0; i < m->nbeam; i++) { /* a web to every beam end welded to this arm */
    const ModelBeam *beam = &m->beam[i];
    const int ends[2] = {beam->first_body, beam->first_body + beam->elements};
    for (int e = 0; e < 2; e++) {
      if (m->body[ends[e]].weld < 0 || model_root(m, ends[e]) != arm_body) continue;
      double p[3], q[3];
      pose_apply(p, &pose[ends[e]], m->body[ends[e]].anchor);
      closest_on_segment(a, b, p, q);
      shapes_cylinder(s, p, q, WEB_R, part_rgb[PART_ARM]);
    }
  }
}

static void line_points(const LineEnds *e, const Pose *pose, double a[3], double b[3]) {
  pose_apply(a, &pose[e->body_a], e->pa);
  pose_apply(b, &pose[e->body_b], e->pb);
}

/* p + f (q - p) */
static void along(const double p[3], const double q[3], double f, double out[3]) {
  for (int k = 0; k < 3; k++) out[k] = p[k] + f * (q[k] - p[k]);
}

static void spring(const Spring *sp, const Pose *pose, Scene *s) {
  double a[3], b[3], d[3], a2[3], b2[3];
  line_points(&sp->ends, pose, a, b);
  v3_sub(d, b, a);
  const double L = v3_norm(d);
  if (!(L > 1e-6)) return;
  v3_scale(d, d, 0.006 / L); /* the seats' thickness */
  v3_add(a2, a, d);
  v3_sub(b2, b, d);
  shapes_cylinder(s, a, a2, SEAT_R, part_rgb[PART_SEAT]);
  shapes_cylinder(s, b2, b, SEAT_R, part_rgb[PART_SEAT]);
  shapes_helix(s, a2, b2, COIL_R, COILS, WIRE_R, part_rgb[PART_SPRING]);
}

static void damper(const Model *m, const Damper *dm, const Pose *pose, Scene *s) {
  double a[3], b[3], a0[3], b0[3], end[3];
  line_points(&dm->ends, pose, a, b);
  const Pose *design[2] = {&m->body[dm->ends.body_a].pose0, &m->body[dm->ends.body_b].pose0};
  pose_apply(a0, design[0], dm->ends.pa);
  pose_apply(b0, design[1], dm->ends.pb);
  const double L0 = v3_dist(a0, b0), L = v3_dist(a, b);
  if (!(L > 1e-6)) return;
  along(b, a, fmin(1.0, 0.55 * L0 / L), end); /* the body from the lower point (on the arm) */
  shapes_cylinder(s, b, end, DAMPER_R, part_rgb[PART_DAMPER_BODY]);
  along(a, b, fmin(1.0, 0.6 * L0 / L), end);  /* the rod from the upper point, into the body */
  shapes_cylinder(s, a, end, ROD_R, part_rgb[PART_DAMPER_ROD]);
}

static void bush(const Bush *bu, const Pose *pose, Scene *s) {
  Pose T;
  double x[3], a[3], b[3];
  pose_mul(&T, &pose[bu->body_b], &bu->frame_b);
  q_axis(x, T.q, 0);
  for (int k = 0; k < 3; k++) a[k] = T.p[k] - BUSH_HALF * x[k], b[k] = T.p[k] + BUSH_HALF * x[k];
  shapes_cylinder(s, a, b, BUSH_R, part_rgb[PART_BUSH]);
}

/* --- beams ------------------------------------------------------------------------------ */

/* A drawn section of a beam: the profile's outer and inner offset lines in world, the
 * segments' normals, the beam's axis direction and the section's colour. */
typedef struct {
  int n, closed;
  double out[PROFILE_MAX_POINTS][3], in[PROFILE_MAX_POINTS][3];
  double segn[PROFILE_MAX_POINTS][3];   /* outward normal of the wall of segment k */
  double edge[2][3];                    /* open profile: normals of the free edges */
  double axis[3];
  float colour[3];
} Station;

/* Unit normal (in the section plane) of segment k of profile p: the direction turned +90 deg. */
static void seg_normal(const Profile *p, int k, double n[2]) {
  const int k1 = (k + 1) % p->n;
  const double dy = p->y[k1] - p->y[k], dz = p->z[k1] - p->z[k], L = hypot(dy, dz);
  n[0] = L > 0 ? -dz / L : 0.0, n[1] = L > 0 ? dy / L : 0.0;
}

/* The offset of point j of p to its wall's outer face: half the thickness along the
 * (mitred) normal. */
static void offset(const Profile *p, int j, double o[2]) {
  const int nseg = p->closed ? p->n : p->n - 1;
  const int prev = j > 0 ? j - 1 : (p->closed ? p->n - 1 : -1), next = j < nseg ? j : -1;
  double np[2] = {0, 0}, nn[2] = {0, 0};
  if (prev >= 0) seg_normal(p, prev, np);
  if (next >= 0) seg_normal(p, next, nn);
  if (prev < 0 || next < 0) {
    const double *n = prev < 0 ? nn : np, h = 0.5 * p->t[prev < 0 ? next : prev];
    o[0] = h * n[0], o[1] = h * n[1];
    return;
  }
  double mv[2] = {np[0] + nn[0], np[1] + nn[1]};
  const double L = hypot(mv[0], mv[1]);
  if (L < 1e-9) mv[0] = np[0], mv[1] = np[1];
  else mv[0] /= L, mv[1] /= L;
  const double h = 0.25 * (p->t[prev] + p->t[next]), c = fmax(mv[0] * np[0] + mv[1] * np[1], 0.3);
  o[0] = mv[0] * h / c, o[1] = mv[1] * h / c;
}

/* Section-plane (y, z) at the frame T (origin on the axis) -> world. */
static void section_point(const Pose *T, double y, double z, double out[3]) {
  const double l[3] = {0, y, z};
  pose_apply(out, T, l);
}

static void section_dir(const Pose *T, double y, double z, double out[3]) {
  const double l[3] = {0, y, z};
  q_rotate(out, T->q, l);
}

static void make_station(const Profile *p, const Pose *T, const float colour[3], Station *st) {
  st->n = p->n, st->closed = p->closed;
  const int nseg = p->closed ? p->n : p->n - 1;
  for (int j = 0; j < p->n; j++) {
    double o[2];
    offset(p, j, o);
    section_point(T, p->y[j] + o[0], p->z[j] + o[1], st->out[j]);
    section_point(T, p->y[j] - o[0], p->z[j] - o[1], st->in[j]);
  }
  for (int k = 0; k < nseg; k++) {
    double n[2];
    seg_normal(p, k, n);
    section_dir(T, n[0], n[1], st->segn[k]);
  }
  if (!p->closed) {
    const int L = p->n - 1;
    double d0[2] = {p->y[0] - p->y[1], p->z[0] - p->z[1]}, d1[2] = {p->y[L] - p->y[L - 1], p->z[L] - p->z[L - 1]};
    const double l0 = hypot(d0[0], d0[1]), l1 = hypot(d1[0], d1[1]);
    section_dir(T, d0[0] / l0, d0[1] / l0, st->edge[0]);
    section_dir(T, d1[0] / l1, d1[1] / l1, st->edge[1]);
  }
  q_axis(st->axis, T->q, 0);
  for (int k = 0; k < 3; k++) st->colour[k] = colour[k];
}

/* A quad between stations a and b with the given corner points and normals (same normal
 * family at both stations). */
static void band(Scene *s, const double *pa0, const double *pa1, const double *pb1, const double *pb0, const double *na,
                 const double *nb, const float *ca, const float *cb) {
  const double p1[3][3] = {{pa0[0], pa0[1], pa0[2]}, {pa1[0], pa1[1], pa1[2]}, {pb1[0], pb1[1], pb1[2]}};
  const double p2[3][3] = {{pa0[0], pa0[1], pa0[2]}, {pb1[0], pb1[1], pb1[2]}, {pb0[0], pb0[1], pb0[2]}};
  const double n1[3][3] = {{na[0], na[1], na[2]}, {na[0], na[1], na[2]}, {nb[0], nb[1], nb[2]}};
  const double n2[3][3] = {{na[0], na[1], na[2]}, {nb[0], nb[1], nb[2]}, {nb[0], nb[1], nb[2]}};
  const float c1[3][3] = {{ca[0], ca[1], ca[2]}, {ca[0], ca[1], ca[2]}, {cb[0], cb[1], cb[2]}};
  const float c2[3][3] = {{ca[0], ca[1], ca[2]}, {cb[0], cb[1], cb[2]}, {cb[0], cb[1], cb[2]}};
  shapes_tri3(s, p1, n1, c1);
  shapes_tri3(s, p2, n2, c2);
}

static void connect(Scene *s, const Station *a, const Station *b) {
  if (a->n != b->n || a->closed != b->closed) return;
  const int nseg = a->closed ? a->n : a->n - 1;
  for (int k = 0; k < nseg; k++) {
    const int k1 = (k + 1) % a->n;
    double na[3], nb[3];
    band(s, a->out[k], a->out[k1], b->out[k1], b->out[k], a->segn[k], b->segn[k], a->colour, b->colour);
    v3_scale(na, a->segn[k], -1.0);
    v3_scale(nb, b->segn[k], -1.0);
    band(s, a->in[k1], a->in[k], b->in[k], b->in[k1], na, nb, a->colour, b->colour);
  }
  if (!a->closed) {
    const int L = a->n - 1;
    band(s, a->in[0], a->out[0], b->out[0], b->in[0], a->edge[0], b->edge[0], a->colour, b->colour);
    band(s, a->out[L], a->in[L], b->in[L], b->out[L], a->edge[1], b->edge[1], a->colour, b->colour);
  }
}

/* The flat end of the beam at station st, facing along `sign` times its axis. */
static void cap(Scene *s, const Station *st, double sign) {
  const int nseg = st->closed ? st->n : st->n - 1;
  double n[3];
  v3_scale(n, st->axis, sign);
  for (int k = 0; k < nseg; k++) {
    const int k1 = (k + 1) % st->n;
    band(s, st->out[k], st->out[k1], st->in[k1], st->in[k], n, n, st->colour, st->colour);
  }
}

/* Rotation about the beam's design axis of node body i from its design pose (rad). */
static double node_twist(const Model *m, const ModelBeam *b, const Pose *pose, int i) {
  double qi[4], dq[4], rv[3], ex[3];
  q_conj(qi, m->body[i].pose0.q);
  q_mul(dq, pose[i].q, qi);
  q_to_rotvec(rv, dq);
  q_axis(ex, b->frame.q, 0);
  return v3_dot(rv, ex);
}

/* 1, 2 or 5 times a power of ten, >= x. */
static double nice_ceil(double x) {
  const double p = pow(10.0, floor(log10(x)));
  return x <= p ? p : x <= 2 * p ? 2 * p : x <= 5 * p ? 5 * p : 10 * p;
}

double scene_twist_scale(double extent) {
  return nice_ceil(fmax(extent, 0.1 * M_PI / 180) * 180 / M_PI) * M_PI / 180;
}

double scene_twist_extent(const Model *m, const Pose *pose) {
  double extent = 0.0;
  for (int j = 0; j < m->nbeam; j++) {
    const ModelBeam *b = &m->beam[j];
    const int nn = b->elements + 1;
    double mean = 0.0, lo = INFINITY, hi = -INFINITY;
    for (int i = 0; i < nn; i++) {
      const double t = node_twist(m, b, pose, b->first_body + i);
      mean += t / nn, lo = fmin(lo, t), hi = fmax(hi, t);
    }
    if (nn > 0) extent = fmax(extent, fmax(hi - mean, mean - lo));
  }
  return extent;
}

/* The frame of a beam at fraction u of element e: Hermite positions along the nodes'
 * axes, normalised-lerp rotations. */
static void beam_frame(const Model *m, const Pose *pose, int na, int nb, double L, double u, Pose *T) {
  const Pose *A = &pose[na], *B = &pose[nb];
  double xa[3], xb[3], ta[3], tb[3], qb[4];
  pose_apply(xa, A, m->body[na].anchor);
  pose_apply(xb, B, m->body[nb].anchor);
  q_axis(ta, A->q, 0);
  q_axis(tb, B->q, 0);
  const double u2 = u * u, u3 = u2 * u;
  const double h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u, h01 = -2 * u3 + 3 * u2, h11 = u3 - u2;
  for (int k = 0; k < 3; k++) T->p[k] = h00 * xa[k] + h10 * L * ta[k] + h01 * xb[k] + h11 * L * tb[k];
  const double dot = A->q[0] * B->q[0] + A->q[1] * B->q[1] + A->q[2] * B->q[2] + A->q[3] * B->q[3];
  for (int k = 0; k < 4; k++) qb[k] = dot < 0 ? -B->q[k] : B->q[k];
  for (int k = 0; k < 4; k++) T->q[k] = (1 - u) * A->q[k] + u * qb[k];
  q_normalize(T->q);
}

/* A uniform beam's stand-in profile: a circle of its section's area. */
static void round_profile(const ModelBeam *b, Profile *p) {
  const double r = fmax(0.004, fmin(0.06, sqrt(b->section.A / M_PI)));
  memset(p, 0, sizeof *p);
  p->n = 16, p->closed = 1;
  for (int k = 0; k < p->n; k++) {
    p->y[k] = 0.5 * r * cos(2 * M_PI * k / p->n);
    p->z[k] = 0.5 * r * sin(2 * M_PI * k / p->n);
    p->t[k] = r;
  }
}

static int beam(const Model *m, const ModelBeam *b, const Pose *real, const Pose *drawn, Scene *s) {
  const int nn = b->elements + 1;
  double *twist = malloc((size_t)nn * sizeof *twist);
  Station *st = malloc(2 * sizeof *st);
  if (!twist || !st) {
    free(twist);
    free(st);
    return -1;
  }
  double mean = 0.0, range = 0.0;
  for (int i = 0; i < nn; i++) mean += (twist[i] = node_twist(m, b, real, b->first_body + i)) / nn;
  for (int i = 0; i < nn; i++) range = fmax(range, fabs(twist[i] - mean));
  range = s->twist_fixed > 0 ? s->twist_fixed : scene_twist_scale(range);
  if (!s->has_twist || range > s->twist_range) s->twist_range = range;
  s->has_twist = 1;
  double s0 = 0.0;
  int have = 0;
  for (int e = 0; e < b->elements; e++) {
    const int na = b->first_body + e, nb = na + 1;
    const double L = m->elem[b->first_elem + e].L;
    const int sub = (int)fmax(2.0, ceil(L / BEAM_STATION));
    for (int j = have ? 1 : 0; j <= sub; j++) {
      const double u = (double)j / sub;
      Pose T;
      Profile p;
      float col[3];
      beam_frame(m, drawn, na, nb, L, u, &T);
      if (b->thin_walled) model_profile_at(b, s0 + u * L, &p);
      else round_profile(b, &p);
      scene_twist_colour(((1 - u) * twist[e] + u * twist[e + 1] - mean) / s->twist_range, col);
      Station *cur = &st[have & 1], *prev = &st[(have + 1) & 1];
      make_station(&p, &T, col, cur);
      if (have) connect(s, prev, cur);
      else cap(s, cur, -1.0);
      have++;
    }
    s0 += L;
  }
  if (have) cap(s, &st[(have - 1) & 1], 1.0);
  free(twist);
  free(st);
  return 0;
}

/* A mesh from assets/ with its body's drawn pose. */
static void mesh(const ModelMesh *me, const Pose *T, Scene *s) {
  for (int t = 0; t < me->ntri; t++) {
    double p[3][3], n[3][3];
    for (int v = 0; v < 3; v++) {
      const float *pp = me->p + 9 * t + 3 * v, *nn = me->n + 9 * t + 3 * v;
      const double x[3] = {pp[0], pp[1], pp[2]}, d[3] = {nn[0], nn[1], nn[2]};
      pose_apply(p[v], T, x);
      q_rotate(n[v], T->q, d);
    }
    shapes_tri(s, p, n, me->colour);
  }
}

int scene_build(const Model *m, const Pose *pose, double scale, Scene *s) {
  Pose *drawn = malloc((size_t)m->nbody * sizeof *drawn);
  if (!drawn) return -1;
  scene_scaled_poses(m, pose, scale, drawn);
  for (int w = 0; w < m->nwheel; w++) {
    wheel(m, drawn, w, s);
    arm(m, drawn, w, s);
  }
  for (int f = 0; f < m->nforce; f++) {
    const ModelForce *fe = &m->force[f];
    if (fe->type == FORCE_SPRING) spring(&fe->spring, drawn, s);
    else if (fe->type == FORCE_DAMPER) damper(m, &fe->damper, drawn, s);
    else if (fe->type == FORCE_BUSH) bush(&fe->bush, drawn, s);
  }
  s->mesh_lo = s->ntri;
  for (int i = 0; i < m->render.nmesh; i++) mesh(&m->render.mesh[i], &drawn[m->render.mesh[i].body], s);
  s->mesh_hi = s->ntri;
  int rc = 0;
  for (int b = 0; b < m->nbeam && rc == 0; b++) rc = beam(m, &m->beam[b], pose, drawn, s);
  free(drawn);
  return rc || s->oom ? -1 : 0;
}

/* --- ground, grid, triad ---------------------------------------------------------------- */

void scene_ground_for(const Model *m, const Scene *design, SceneGround *g) {
  double size = 0.0;
  for (int k = 0; k < 3; k++) size = fmax(size, design->hi[k] - design->lo[k]);
  if (!(size > 0)) size = 1.0;
  g->z = design->lo[2] - 0.05 * size;
  if (m->nwheel > 0) {
    g->z = INFINITY;
    for (int w = 0; w < m->nwheel; w++) g->z = fmin(g->z, m->point[m->wheel[w].centre].world0[2] - TYRE_R - TYRE_TUBE);
  }
  g->step = nice_ceil(size / 12.0);
  for (int k = 0; k < 2; k++) {
    g->lo[k] = floor((design->lo[k] - 0.25 * size) / g->step) * g->step;
    g->hi[k] = ceil((design->hi[k] + 0.25 * size) / g->step) * g->step;
  }
  g->triad = 2.0 * g->step;
  v3_set(g->origin, design->lo[0], design->lo[1], g->z); /* below the rear right corner */
}

void scene_add_ground(Scene *s, const SceneGround *g) {
  const float *c = part_rgb[PART_GRID];
  const double zz = g->z;
  for (double x = g->lo[0]; x <= g->hi[0] + 1e-9; x += g->step) {
    const double a[3] = {x, g->lo[1], zz}, b[3] = {x, g->hi[1], zz};
    shapes_line(s, a, b, c);
  }
  for (double y = g->lo[1]; y <= g->hi[1] + 1e-9; y += g->step) {
    const double a[3] = {g->lo[0], y, zz}, b[3] = {g->hi[0], y, zz};
    shapes_line(s, a, b, c);
  }
  const double lo[3] = {s->lo[0], s->lo[1], s->lo[2]}, hi[3] = {s->hi[0], s->hi[1], s->hi[2]};
  for (int k = 0; k < 3; k++) {
    double tip[3];
    v3_copy(tip, g->origin);
    tip[k] += g->triad;
    shapes_cylinder(s, g->origin, tip, g->triad / 30.0, part_rgb[PART_AXIS_X + k]);
  }
  v3_copy(s->lo, lo), v3_copy(s->hi, hi); /* the bounding box stays the parts' */
}

/* --- camera ----------------------------------------------------------------------------- */

static void look_at(const double eye[3], const double target[3], const double up[3], double M[16]) {
  double f[3], r[3], u[3];
  v3_sub(f, target, eye);
  v3_scale(f, f, 1.0 / v3_norm(f));
  v3_cross(r, f, up);
  v3_scale(r, r, 1.0 / v3_norm(r));
  v3_cross(u, r, f);
  memset(M, 0, 16 * sizeof *M);
  for (int k = 0; k < 3; k++) {
    M[k * 4 + 0] = r[k];
    M[k * 4 + 1] = u[k];
    M[k * 4 + 2] = -f[k];
  }
  M[12] = -v3_dot(r, eye), M[13] = -v3_dot(u, eye), M[14] = v3_dot(f, eye), M[15] = 1.0;
}

static void perspective(double fovy, double aspect, double near, double far, double M[16]) {
  const double f = 1.0 / tan(0.5 * fovy);
  memset(M, 0, 16 * sizeof *M);
  M[0] = f / aspect, M[5] = f;
  M[10] = (far + near) / (near - far), M[11] = -1.0;
  M[14] = 2.0 * far * near / (near - far);
}

void scene_camera(const ModelRender *r, const double lo[3], const double hi[3], SceneCamera *cam) {
  /* The presets in CameraPreset's order. front_three_quarter, the default, looks from the front,
   * above and to the left: the trailing arms lead forward of the wheels, so both are in view
   * (from rear_three_quarter the left one hides behind its wheel). */
  static const double dirs[5][3] = {
      {-1.0, 0.85, 0.6}, {-1.0, 0.0, 0.12}, {0.0, 1.0, 0.08}, {0.0, 0.0, 1.0}, {1.0, 0.75, 0.75}};
  const double aspect = (double)r->width / r->height;
  double target[3], up[3] = {0, 0, 1}, dist, radius = 0.5 * v3_dist(lo, hi);
  if (!(radius > 0)) radius = 1.0;
  cam->width = r->width, cam->height = r->height;
  if (r->camera == CAMERA_FREE) {
    v3_copy(cam->eye, r->eye);
    v3_copy(target, r->target);
    dist = v3_dist(cam->eye, target);
  } else {
    double d[3];
    v3_copy(d, dirs[r->camera]);
    v3_scale(d, d, 1.0 / v3_norm(d));
    for (int k = 0; k < 3; k++) target[k] = 0.5 * (lo[k] + hi[k]);
    const double half = 0.5 * fmin(r->fov, 2.0 * atan(tan(0.5 * r->fov) * aspect));
    dist = 0.9 * radius / sin(half);
    for (int k = 0; k < 3; k++) cam->eye[k] = target[k] + dist * d[k];
  }
  double f[3];
  v3_sub(f, target, cam->eye);
  v3_cross(up, f, (double[3]){0, 0, 1});
  if (v3_norm(up) < 1e-6 * v3_norm(f)) v3_set(up, 1, 0, 0); /* looking straight down: forward is up */
  else v3_set(up, 0, 0, 1);
  look_at(cam->eye, target, up, cam->view);
  const double near = fmax(0.05 * dist, dist - 3.0 * radius), far = dist + 4.0 * radius;
  perspective(r->fov, aspect, r->camera == CAMERA_FREE ? fmax(1e-3, 0.02 * dist) : near,
              r->camera == CAMERA_FREE ? 50.0 * dist : far, cam->proj);
}

static void mat_vec(const double M[16], const double v[4], double out[4]) {
  for (int i = 0; i < 4; i++) out[i] = M[i] * v[0] + M[4 + i] * v[1] + M[8 + i] * v[2] + M[12 + i] * v[3];
}

int scene_project(const SceneCamera *cam, const double p[3], double px[2]) {
  const double w[4] = {p[0], p[1], p[2], 1.0};
  double v[4], c[4];
  mat_vec(cam->view, w, v);
  mat_vec(cam->proj, v, c);
  if (!(c[3] > 0)) return -1;
  px[0] = 0.5 * (c[0] / c[3] + 1.0) * cam->width;
  px[1] = 0.5 * (1.0 - c[1] / c[3]) * cam->height;
  return 0;
}
