/* shapes.h: triangle primitives appended to a Scene (tubes, discs, tori, helices, swept
 * rings). All lengths in m, world coordinates. */
#ifndef CTBARIG_RENDER_SHAPES_H
#define CTBARIG_RENDER_SHAPES_H

#include "render/scene.h"

/* Appends one triangle / one line with per-vertex normals and one colour. */
void shapes_tri(Scene *s, const double p[3][3], const double n[3][3], const float c[3]);
void shapes_line(Scene *s, const double a[3], const double b[3], const float c[3]);

/* A closed cylinder of radius r from a to b (caps at both ends). */
void shapes_cylinder(Scene *s, const double a[3], const double b[3], double r, const float c[3]);

/* A torus around `axis` (unit) at centre: major radius R, tube radius r. */
void shapes_torus(Scene *s, const double centre[3], const double axis[3], double R, double r, const float c[3]);

/* A helix of `turns` coils of radius R from a to b, its wire a tube of radius r. */
void shapes_helix(Scene *s, const double a[3], const double b[3], double R, double turns, double r, const float c[3]);

/* A tube of radius r along the path of n points with their unit tangents, with flat caps. */
void shapes_tube(Scene *s, int n, const double (*path)[3], const double (*tangent)[3], double r, const float c[3]);

/* One triangle with a colour per vertex. */
void shapes_tri3(Scene *s, const double p[3][3], const double n[3][3], const float c[3][3]);

/* Two unit vectors u, v with (u, v, axis) right-handed and orthonormal. */
void shapes_basis(const double axis[3], double u[3], double v[3]);

#endif
