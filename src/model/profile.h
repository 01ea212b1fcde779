/* profile.h: thin-walled section calculator for pressed sheet-metal torsion beams.
 *
 * A section is a MIDLINE POLYLINE in the beam's section plane (local y, z) with one thickness
 * per straight segment, open or closed (single cell). SI units throughout (m).
 *
 * Conventions (all properties):
 *  - Second moments are about the centroid, axes parallel to y and z:
 *      Iyy = int z^2 dA,  Izz = int y^2 dA,  Iyz = int y z dA  (the product, sign included).
 *    They include each segment's own through-thickness term t^3 L / 12 (rotated to the segment
 *    direction), so one segment is exactly the solid rectangle L x t.
 *  - Every other property (shear centre, Cw, shear factors) is thin-walled theory on the
 *    midline: the shear flow runs along the midline and is constant through the thickness.
 *  - A profile's direction (order of its points) and, if closed, its starting point do not
 *    change any result.
 */
#ifndef CTBARIG_MODEL_PROFILE_H
#define CTBARIG_MODEL_PROFILE_H

#include <stddef.h>
#include <stdio.h>

#define PROFILE_MAX_POINTS 64

typedef struct {
  int n;                          /* number of midline points, >= 2 (>= 3 if closed) */
  double y[PROFILE_MAX_POINTS];   /* m, section plane coordinates (local y, z) */
  double z[PROFILE_MAX_POINTS];
  double t[PROFILE_MAX_POINTS];   /* m, thickness of segment i (point i -> i+1; closed: segment
                                     n-1 is n-1 -> 0); open: t[n-1] is unused */
  int closed;                     /* 0 open, 1 closed single cell */
} Profile;

typedef struct {
  double length;          /* m, midline length */
  double A;               /* m^2, sum of L t */
  double yc, zc;          /* m, centroid */
  double Iyy, Izz, Iyz;   /* m^4, about the centroid, axes parallel to y, z (see the top) */
  double I1, I2;          /* m^4, principal second moments, I1 >= I2 */
  double alpha;           /* rad, in (-pi/2, pi/2]: angle, counter-clockwise from +y towards +z,
                             of the principal axis ABOUT WHICH the second moment is I1 (the
                             strong bending axis). I(a) = Iyy cos^2 a + Izz sin^2 a - Iyz sin 2a
                             is the second moment about the axis at angle a; I(alpha) = I1.
                             0 when the section is isotropic (I1 - I2 <= 1e-9 (I1 + I2)). */
  double J;               /* m^4, St-Venant torsion constant: open sum L t^3 / 3; closed Bredt
                             4 Am^2 / oint ds/t ONLY (the open-wall sum L t^3/3 is NOT added) */
  double ys, zs;          /* m, shear centre. Open: principal pole of the sectorial coordinate
                             (Vlasov); closed: moment equilibrium of the shear flow with the
                             zero-twist constant flow q0. A straight (collinear) section: the
                             centroid. */
  double Cw;              /* m^6, warping constant about the shear centre, int omega_n^2 t ds.
                             Open: omega = sectorial coordinate about the shear centre; closed:
                             the closed-section warping function, d omega = (h - psi/t) ds with
                             psi = 2 Am / oint ds/t (Bredt flow per unit twist); both
                             normalized to int omega_n t ds = 0. Open: plus Cw_t where
                             the sectorial part is zero (Cw_t_in). */
  double Cw_t;            /* m^6, open: the thickness warping in Cw, sum t^3/12 int q^2 ds, q
                             the distance along the wall from the shear centre's foot (b^3 t^3/36
                             per leg of a V, angle or T, whose sectorial Cw is zero); closed 0 */
  int Cw_t_in;            /* 1: Cw_t is in Cw (the sectorial Cw is zero; profile.c says why only then) */
  double J_edge;          /* m^4, open: J less 0.105 t^4 per free edge (Roark's end correction of
                             a thin rectangle, 0.21 t^4 for its two ends); closed: J */
  double kappa_y, kappa_z;/* shear correction factors (shear area / A) for a shear force along y
                             and along z, energy method: A_s = V^2 / int q^2/t ds with the
                             thin-walled shear flow (closed: plus q0 from zero twist). For a
                             straight (collinear) section the force component across the strip
                             is carried by through-thickness shear and counted as a solid
                             rectangle, 5/6 (exact for one segment). */
  double Am;              /* m^2, closed: area enclosed by the midline (> 0); open: 0 */
  double Kw;              /* m^4, open sections: the warping shear constant Cw^2 / int S_w^2/t ds,
                             S_w(s) = int_0^s omega_n t ds the sectorial first moment: the shear
                             stiffness G Kw of the secondary (warping) shear flow, by the energy
                             method like a shear area. 0 for closed sections (not modelled) and
                             for open ones without sectorial warping (Cw_t_in). */
} ProfileProps;

/* Validates, in this order: n in range (2..PROFILE_MAX_POINTS, closed >= 3), finite coordinates,
 * finite t > 0, no zero-length segment, thickness not larger than the segment's length, no
 * segment folding back onto its neighbour, no intersection or touching of non-adjacent
 * segments (closed: the closing segment n-1 included). Returns 0, or -1 with a one-line
 * message in msg naming the first bad point or segment by its 0-based index ("segment 3: ..."),
 * and *bad = that index; *bad = -1 when the point count itself is wrong. For two crossing
 * segments the later one is named. msg and bad may be NULL. */
int profile_check(const Profile *p, int *bad, char *msg, size_t len);

/* Computes all properties; calls profile_check first (its message on failure, *out zeroed). */
int profile_props(const Profile *p, ProfileProps *out, char *msg, size_t len);

/* The warping function omega_n of Cw at the vertices, about the shear centre pp->ys, pp->zs
 * (pp from profile_props of the same profile), normalised to int omega_n t ds = 0:
 * omega[k] at the start of segment k, omega[nseg] at the end of the last (open; closed: the
 * closed-section function of Cw, omega[n] back at point 0). omega needs nseg + 1 entries. */
void profile_warping_function(const Profile *p, const ProfileProps *pp, double *omega);

/* Shape generators. All dimensions are MIDLINE dimensions (m), uniform thickness t; angles rad.
 * Each sets *p completely. Dimensions are not checked here: profile_check does it. */

/* A midline of n points (yz: y0, z0, y1, z1, ...), thickness t everywhere, open or closed. */
void profile_polyline(Profile *p, int n, const double *yz, double t, int closed);

/* U channel, 4 points, opening towards +z: web along y from (-web/2, 0) to (web/2, 0), flanges
 * from the web ends to z = +flange. Points (-web/2, flange), (-web/2, 0), (web/2, 0),
 * (web/2, flange). Symmetric about the z axis; the shear centre lies on -z. */
void profile_channel(Profile *p, double web, double flange, double t);

/* V, 3 points: apex at the origin, two legs of length leg symmetric about +z with the given
 * included angle between them, opening towards +z: (-leg sin(a/2), leg cos(a/2)), (0, 0),
 * (leg sin(a/2), leg cos(a/2)). Shear centre at the apex. */
void profile_v(Profile *p, double leg, double included_angle, double t);

/* Hat (top-hat / omega), 6 points, opening towards +z: crown along y from (-width/2, 0) to
 * (width/2, 0), walls up to z = depth, flanges outwards from there by flange (> 0):
 * (-width/2 - flange, depth), (-width/2, depth), (-width/2, 0), (width/2, 0), (width/2, depth),
 * (width/2 + flange, depth). Symmetric about the z axis. */
void profile_hat(Profile *p, double width, double depth, double flange, double t);

/* L angle, 3 points: corner at the origin, one leg along +y of length leg_y, the other along
 * +z of length leg_z: (leg_y, 0), (0, 0), (0, leg_z). Shear centre at the corner. */
void profile_angle(Profile *p, double leg_y, double leg_z, double t);

/* Rectangular tube (closed, 4 points), centred at the origin, width along y, height along z,
 * counter-clockwise from (width/2, -height/2). */
void profile_rect_tube(Profile *p, double width, double height, double t);

/* Circular tube (closed): regular polygon with `segments` vertices ON the midline circle of the
 * given diameter, centred at the origin, counter-clockwise from (diameter/2, 0). segments is
 * clamped to 3..PROFILE_MAX_POINTS; the polygon's errors against the circle are of order
 * (pi/segments)^2 (0.2-0.3 % in I and J at 64). */
void profile_circle_tube(Profile *p, double diameter, double t, int segments);

/* Solid rectangle (width along y, height along z) centred at the origin, as ONE segment along
 * the longer side with thickness = the shorter side (width >= height: along y). A, I are exact;
 * J = L t^3 / 3 is the thin-strip value (section.h has Roark's for squat rectangles). */
void profile_rectangle(Profile *p, double width, double height);

/* Point-wise linear interpolation out = a + s (b - a) of points and thicknesses (out may be a
 * or b). Returns 0, or -1 (out untouched) if n or closed differ or n is out of range. */
int profile_interpolate(const Profile *a, const Profile *b, double s, Profile *out);

/* Prints the properties with units (mm, mm^2, mm^4, mm^6, deg), one per line, headed by name
 * (for `ctbarig section`). */
void profile_print(FILE *f, const char *name, const Profile *p, const ProfileProps *pp);

/* The in-plane frame of an open midline (profile_frame_response). Each segment is
 * PROFILE_FRAME_SUB frame elements (cubic across the wall, linear along it). The load: 3 samples
 * per segment, at its 3-point Gauss-Legendre points (0.1127, 0.5, 0.8873 of its length), sample
 * 3 k + q on segment k. The response: at the 3-point Gauss points of every element, sample
 * 3 (k PROFILE_FRAME_SUB + j) + q on element j of segment k (exact integrals of the response's
 * products, degree 6 within an element, over t ds with the Gauss weights times t L / SUB). */
#define PROFILE_FRAME_GAUSS 3
#define PROFILE_FRAME_SUB 6
#define PROFILE_FRAME_LOADS (PROFILE_FRAME_GAUSS * (PROFILE_MAX_POINTS - 1))
#define PROFILE_FRAME_SAMPLES (PROFILE_FRAME_GAUSS * PROFILE_FRAME_SUB * (PROFILE_MAX_POINTS - 1))
/* The samples' Gauss points on [0, 1] and weights (summing to 1), which a caller sampling the
 * walls the same way (torsion_beam.c's taper terms) uses too. */
extern const double profile_frame_gx[PROFILE_FRAME_GAUSS], profile_frame_gw[PROFILE_FRAME_GAUSS];
typedef struct {
  double dn[PROFILE_FRAME_SAMPLES];  /* m, displacement across the wall (along n = (-t_z, t_y),
                                        t the segment's direction point k -> k+1) */
  double dt[PROFILE_FRAME_SAMPLES];  /* m, displacement along the wall (along t) */
  double rot[PROFILE_FRAME_SAMPLES]; /* rad, the wall's rotation in the section plane, d dn / ds */
  double W[PROFILE_FRAME_SAMPLES];   /* m^2, the warping that keeps the walls unsheared as the
                                        mode grows along the beam: dW/ds = -dt, less its
                                        least-squares part in 1, y, z (t ds) */
  double k;                          /* N, the frame's stiffness d.K.d for this mode (per unit
                                        length of beam) */
} ProfileFrame;

/* The in-plane response of an open profile's midline as a 2-D frame (each wall an
 * Euler-Bernoulli beam in the section plane, per unit length of the beam: bending
 * E t^3 / (12 (1 - nu^2)), membrane E t / (1 - nu^2); the walls rigidly joined at the corners)
 * to a line load qn across the walls (N/m per m of beam, at the load samples; quadratic along
 * each segment, which the 3 samples give exactly). The load's resultants (the
 * two forces and the moment) are taken off by inertia relief over the wall mass t ds, and the
 * response made orthogonal (t ds) to the section's rigid motions: the distortion the load
 * causes, without rigid motion. It is scaled to a unit root-mean-square displacement over
 * t ds (the consistent mass of the frame's elements), and k scaled alike. Returns 0; 1 (out zeroed) when the load has no distortional part
 * (nothing but resultants, or none); -1 (message) for a closed profile or a failed solve. */
int profile_frame_response(const Profile *p, double E, double nu, const double *qn, ProfileFrame *out, char *msg,
                           size_t len);

#endif
