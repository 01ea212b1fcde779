/* shapes.c: triangle primitives for the scene (GL-free). Every curved shape is a sweep of a
 * ring of vertices along a path of frames, with smooth normals; cylinders, tubes and the
 * spring's wire get flat caps whose rims are the end rings' own vertices, so every shape is a
 * closed surface (scene.h: gl.c skips back faces). Every triangle is wound counter-clockwise
 * seen from the side its normals point to (shapes_tri3 turns one that is not).
 * Ring sizes are kept small (llvmpipe's cost grows with the triangle count): 20 around a
 * cylinder or the tyre's section, 8 around a spring's wire. */
#include <math.h>
#include <stdlib.h>

#include "render/shapes.h"

#define RING 20
#define WIRE_RING 8

static SceneVertex *grow(SceneVertex **buf, int *n, int *cap, int add, int *oom) {
  if (*n + add > *cap) {
    int cap2 = *cap ? *cap : 4096;
    while (cap2 < *n + add) cap2 *= 2;
    SceneVertex *nb = realloc(*buf, (size_t)cap2 * sizeof *nb);
    if (!nb) {
      *oom = 1;
      return NULL;
    }
    *buf = nb, *cap = cap2;
  }
  SceneVertex *v = *buf + *n;
  *n += add;
  return v;
}

static void vertex(SceneVertex *v, const double p[3], const double n[3], const float c[3]) {
  for (int k = 0; k < 3; k++) {
    v->p[k] = (float)p[k];
    v->n[k] = (float)n[k];
    v->c[k] = c[k];
  }
}

/* 1 when p0, p1, p2 run clockwise seen from the side the normals point to. */
static int clockwise(const double p[3][3], const double n[3][3]) {
  double a[3], b[3], c[3];
  v3_sub(a, p[1], p[0]);
  v3_sub(b, p[2], p[0]);
  v3_cross(c, a, b);
  return c[0] * (n[0][0] + n[1][0] + n[2][0]) + c[1] * (n[0][1] + n[1][1] + n[2][1]) +
             c[2] * (n[0][2] + n[1][2] + n[2][2]) < 0;
}

void shapes_tri3(Scene *s, const double p[3][3], const double n[3][3], const float c[3][3]) {
  SceneVertex *v = grow(&s->tri, &s->ntri, &s->tri_cap, 3, &s->oom);
  if (!v) return;
  const int order[2][3] = {{0, 1, 2}, {0, 2, 1}}, *o = order[clockwise(p, n)];
  for (int j = 0; j < 3; j++) {
    const int i = o[j];
    vertex(&v[j], p[i], n[i], c[i]);
    for (int k = 0; k < 3; k++) {
      s->lo[k] = fmin(s->lo[k], p[i][k]);
      s->hi[k] = fmax(s->hi[k], p[i][k]);
    }
  }
}

void shapes_tri(Scene *s, const double p[3][3], const double n[3][3], const float c[3]) {
  const float cc[3][3] = {{c[0], c[1], c[2]}, {c[0], c[1], c[2]}, {c[0], c[1], c[2]}};
  shapes_tri3(s, p, n, cc);
}

void shapes_line(Scene *s, const double a[3], const double b[3], const float c[3]) {
  static const double up[3] = {0, 0, 1};
  SceneVertex *v = grow(&s->line, &s->nline, &s->line_cap, 2, &s->oom);
  if (!v) return;
  vertex(&v[0], a, up, c);
  vertex(&v[1], b, up, c);
}

void shapes_basis(const double axis[3], double u[3], double v[3]) {
  const double ref[3] = {fabs(axis[0]) < 0.9 ? 1.0 : 0.0, fabs(axis[0]) < 0.9 ? 0.0 : 1.0, 0.0};
  v3_cross(u, axis, ref);
  v3_scale(u, u, 1.0 / v3_norm(u));
  v3_cross(v, axis, u);
}

/* A quad a, b, c, d (counter-clockwise seen from outside) as two triangles. */
static void quad(Scene *s, const double *const p[4], const double *const n[4], const float c[3]) {
  const double t1[3][3] = {{p[0][0], p[0][1], p[0][2]}, {p[1][0], p[1][1], p[1][2]}, {p[2][0], p[2][1], p[2][2]}};
  const double m1[3][3] = {{n[0][0], n[0][1], n[0][2]}, {n[1][0], n[1][1], n[1][2]}, {n[2][0], n[2][1], n[2][2]}};
  const double t2[3][3] = {{p[0][0], p[0][1], p[0][2]}, {p[2][0], p[2][1], p[2][2]}, {p[3][0], p[3][1], p[3][2]}};
  const double m2[3][3] = {{n[0][0], n[0][1], n[0][2]}, {n[2][0], n[2][1], n[2][2]}, {n[3][0], n[3][1], n[3][2]}};
  shapes_tri(s, t1, m1, c);
  shapes_tri(s, t2, m2, c);
}

/* Ring point k of radius r around centre in the plane (u, v), and its outward normal. */
static void ring_point(const double centre[3], const double u[3], const double v[3], double r, int k, int ring,
                       double p[3], double n[3]) {
  const double a = 2.0 * M_PI * k / ring, ca = cos(a), sa = sin(a);
  for (int j = 0; j < 3; j++) {
    n[j] = ca * u[j] + sa * v[j];
    p[j] = centre[j] + r * n[j];
  }
}

/* The tube between two rings (centre, u, v each) of radius r, `ring` vertices around. */
static void ring_band(Scene *s, const double c0[3], const double u0[3], const double v0[3], const double c1[3],
                      const double u1[3], const double v1[3], double r, int ring, const float col[3]) {
  for (int k = 0; k < ring; k++) {
    double p[4][3], n[4][3];
    ring_point(c0, u0, v0, r, k, ring, p[0], n[0]);
    ring_point(c0, u0, v0, r, k + 1, ring, p[1], n[1]);
    ring_point(c1, u1, v1, r, k + 1, ring, p[2], n[2]);
    ring_point(c1, u1, v1, r, k, ring, p[3], n[3]);
    const double *pp[4] = {p[0], p[1], p[2], p[3]}, *nn[4] = {n[0], n[1], n[2], n[3]};
    quad(s, pp, nn, col);
  }
}

/* A flat disc of radius r at centre facing `normal`, its rim the `ring` points of ring_point
 * in the plane (u, v). */
static void disc(Scene *s, const double centre[3], const double normal[3], const double u[3], const double v[3],
                 double r, int ring, const float col[3]) {
  for (int k = 0; k < ring; k++) {
    double p[3][3], n[3][3], dummy[3];
    v3_copy(p[0], centre);
    ring_point(centre, u, v, r, k, ring, p[1], dummy);
    ring_point(centre, u, v, r, k + 1, ring, p[2], dummy);
    for (int i = 0; i < 3; i++) v3_copy(n[i], normal);
    shapes_tri(s, p, n, col);
  }
}

void shapes_cylinder(Scene *s, const double a[3], const double b[3], double r, const float c[3]) {
  double axis[3], u[3], v[3], back[3];
  v3_sub(axis, b, a);
  const double L = v3_norm(axis);
  if (!(L > 1e-9)) return;
  v3_scale(axis, axis, 1.0 / L);
  shapes_basis(axis, u, v);
  ring_band(s, a, u, v, b, u, v, r, RING, c);
  v3_scale(back, axis, -1.0);
  disc(s, b, axis, u, v, r, RING, c);
  disc(s, a, back, v, u, r, RING, c); /* u and v swapped: wound the other way round */
}

/* A tube of radius r along the closed or open path of n points with their tangents; u, v get
 * the frame of its last ring (the first one's is shapes_basis of tangent[0]). */
static void sweep(Scene *s, int n, const double (*path)[3], const double (*tangent)[3], double r, int ring,
                  const float c[3], double u_last[3], double v_last[3]) {
  double u_prev[3], v_prev[3];
  shapes_basis(tangent[0], u_prev, v_prev);
  for (int i = 1; i < n; i++) {
    /* parallel transport: the new u is the old one made normal to the new tangent */
    double u[3], v[3];
    v3_copy(u, u_prev);
    v3_axpy(u, -v3_dot(u, tangent[i]), tangent[i]);
    const double nu = v3_norm(u);
    if (nu < 1e-9) shapes_basis(tangent[i], u, v);
    else v3_scale(u, u, 1.0 / nu);
    v3_cross(v, tangent[i], u);
    ring_band(s, path[i - 1], u_prev, v_prev, path[i], u, v, r, ring, c);
    v3_copy(u_prev, u), v3_copy(v_prev, v);
  }
  v3_copy(u_last, u_prev), v3_copy(v_last, v_prev);
}

/* sweep with a flat cap on each end, on the end rings' own vertices. */
static void capped_sweep(Scene *s, int n, const double (*path)[3], const double (*tangent)[3], double r, int ring,
                         const float c[3]) {
  double u[3], v[3], back[3];
  sweep(s, n, path, tangent, r, ring, c, u, v);
  disc(s, path[n - 1], tangent[n - 1], u, v, r, ring, c);
  shapes_basis(tangent[0], u, v);
  v3_scale(back, tangent[0], -1.0);
  disc(s, path[0], back, v, u, r, ring, c); /* u and v swapped: wound the other way round */
}

void shapes_tube(Scene *s, int n, const double (*path)[3], const double (*tangent)[3], double r, const float c[3]) {
  if (n >= 2) capped_sweep(s, n, path, tangent, r, RING, c);
}

void shapes_torus(Scene *s, const double centre[3], const double axis[3], double R, double r, const float c[3]) {
  enum { N = 48 };
  double path[N + 1][3], tangent[N + 1][3], u[3], v[3];
  shapes_basis(axis, u, v);
  for (int i = 0; i <= N; i++) {
    const double a = 2.0 * M_PI * (i % N) / N, ca = cos(a), sa = sin(a);
    for (int k = 0; k < 3; k++) {
      path[i][k] = centre[k] + R * (ca * u[k] + sa * v[k]);
      tangent[i][k] = -sa * u[k] + ca * v[k];
    }
  }
  /* the frames along a circle come back to themselves: start with u = the axis */
  double u0[3], v0[3];
  v3_copy(u0, axis);
  v3_cross(v0, tangent[0], u0);
  for (int i = 1; i <= N; i++) {
    double ui[3], vi[3];
    v3_copy(ui, axis);
    v3_cross(vi, tangent[i], ui);
    ring_band(s, path[i - 1], u0, v0, path[i], ui, vi, r, RING, c);
    v3_copy(u0, ui), v3_copy(v0, vi);
  }
}

void shapes_helix(Scene *s, const double a[3], const double b[3], double R, double turns, double r, const float c[3]) {
  enum { PER_TURN = 20, MAX = 20 * 32 + 1 };
  double axis[3], u[3], v[3];
  v3_sub(axis, b, a);
  const double L = v3_norm(axis);
  if (!(L > 1e-9) || !(turns > 0)) return;
  v3_scale(axis, axis, 1.0 / L);
  shapes_basis(axis, u, v);
  int n = (int)ceil(turns * PER_TURN) + 1;
  if (n > MAX) n = MAX;
  double path[MAX][3] = {{0}}, tangent[MAX][3] = {{0}};
  for (int i = 0; i < n; i++) {
    const double f = (double)i / (n - 1), a2 = 2.0 * M_PI * turns * f, ca = cos(a2), sa = sin(a2);
    const double w = 2.0 * M_PI * turns * R; /* d(around)/df; d(along)/df = L */
    for (int k = 0; k < 3; k++) {
      path[i][k] = a[k] + f * L * axis[k] + R * (ca * u[k] + sa * v[k]);
      tangent[i][k] = L * axis[k] + w * (-sa * u[k] + ca * v[k]);
    }
    v3_scale(tangent[i], tangent[i], 1.0 / v3_norm(tangent[i]));
  }
  capped_sweep(s, n, (const double (*)[3])path, (const double (*)[3])tangent, r, WIRE_RING, c);
}
