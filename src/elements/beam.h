/* beam.h: the 6-DOF Timoshenko beam element (paper Eq. (1), typo corrected), as force rows.
 *
 * An element joins frame a (on body a) to frame b (on body b); both frames have x along the
 * element, and b sits at distance L along x from a when undeformed. Eq. (1) is the 6x6 tip
 * block of the element clamped at a. The same stiffness is applied here as six *uncoupled*
 * rows measured at the element's mid-point (its elastic centre): the relative position of the
 * mid-point carried by b with respect to the one carried by a (3 rows, in a's axes) and the
 * relative rotation vector of b in a (3 rows). At the elastic centre a force gives no rotation
 * and a moment no translation, so the compliance is diagonal:
 *   axial   EA/L                         torsion  GJ/L
 *   shear y 1/(L^3/(12 EIzz) + L/(kGA)y) bending  EIyy/L (about y), EIzz/L (about z)
 * which is exactly Eq. (1) for small deformation (tests/test_beam.c checks it entry by entry).
 * The relative pose is co-rotated, so rigid motion gives no force at any rotation. */
#ifndef CTBARIG_ELEMENTS_BEAM_H
#define CTBARIG_ELEMENTS_BEAM_H

#include "physics/physics.h"
#include "util/vec.h"

/* Section and material of one element, SI. */
typedef struct {
  double EA;        /* N */
  double GJ;        /* N m^2, torsion */
  double EIyy;      /* N m^2, bending about local y (deflection along z) */
  double EIzz;      /* N m^2, bending about local z (deflection along y) */
  double kGAy;      /* N, shear stiffness for shear along y (kappa_y G A) */
  double kGAz;      /* N, shear stiffness along z */
  int euler_bernoulli; /* 1: no shear deformation (P = 0) */
} BeamProps;

typedef struct {
  int body_a, body_b;   /* physics body ids */
  Pose frame_a, frame_b; /* element end frames in body coordinates (x along the element, y and z
                          * the section's principal axes) */
  double L;             /* m */
  double k[6];          /* row stiffness: N/m (x, y, z), N m/rad (about x, y, z) */
  double beta;          /* stiffness-proportional damping, s (row damping c = beta k) */
  double centroid[2];   /* m, (y, z) of the centroid in the element frame: the axial row acts
                         * on the centroid line */
  double shear_centre[2]; /* m, (y, z) of the shear centre: the shear rows act on the shear
                           * centre line, so a transverse force off it twists the element */
  /* Thin-walled elements with restrained warping (zero otherwise): the St-Venant stiffness GJ
   * (N m^2; k[3] holds the equivalent restrained-torsion stiffness instead), E Cw (N m^4),
   * G Kw (N m^2) and rho Cw (kg m), for the modal analysis with a warping degree of freedom;
   * and where the profile changes along the beam, the taper terms of the warping strain
   * (torsion_beam.c), at the mid-station: E Hg, E Hf (N m^3), E Dgg, E Dgf, E Dff (N m^2) of
   * the energy per length E (2 Hg psi psi' + Dgg psi^2 - 2 Hf psi' phi - 2 Dgf psi phi
   * + Dff phi^2) (the taper strain made orthogonal to 1, y, z), and its parts in 1, y, z as
   * offsets of the axial row and of the bending rows about y and z: per unit warping psi
   * (m^2, m, m) and per unit twist rate phi (m^2, m, m). */
  double warping_GJ, warping_ECw, warping_GKw, warping_rhoCw;
  double warping_EHg, warping_EHf, warping_EDgg, warping_EDgf, warping_EDff;
  double warping_rows_psi[3], warping_rows_phi[3];
  /* Twist-extension and twist-bend coupling of a tapered thin-walled element in the
   * time-domain rows, which have no warping coordinate (zero otherwise, and exactly zero for a
   * uniform section): the constraint values of the axial row and of the bending rows about y
   * and z become
   *   C_0 = dc . x + a[0] theta_x,  C_4 = theta_y + a[1] theta_x,  C_5 = theta_z + a[2] theta_x,
   * and of the shear rows along y and z (shear_coupling b)
   *   C_1 = ds . y + b[0][0] theta_z + b[0][1] theta_x,  C_2 = ds . z + b[1][0] theta_y + b[1][1] theta_x
   * (their Jacobians likewise: ang += a J_twist ...), with the stiffness coupled_k[i] instead of
   * k[i] where it is not zero; so each row is still the gradient of 1/2 k C^2 and rigid motion
   * gives no force. These are the L D L^T factors of the element's stiffness per plane (shear,
   * bending, twist; axial, twist), the inverse of its compliance under its own resultants in the
   * static warping model, the taper strain's parts in 1, y, z included (torsion_beam.c
   * taper_coupling): under an end torque with extension and bending free the element twists as
   * with k[3] alone and extends and bends by its share of the warping model's; under a bending
   * moment it bends by the warping model's, which relieves the moment through the warping and
   * twist along the beam (lateral bending of the reference beam: CalculiX within 2 %). m/rad,
   * rad/rad; b: m/rad. The modal analysis leaves a and b out: its warping coordinate does this
   * itself (and it uses k). */
  double twist_coupling[3];
  double shear_coupling[2][2];
  double coupled_k[6];
  /* Large twist of a thin-walled element (Wagner's and the trapeze effect; zero: the linear
   * law). Twisted by theta_x over L, the fibre at distance r from the shear centre (the twist
   * axis) lengthens by 1/2 r^2 (theta_x / L)^2 L. Split into its parts in 1, y, z (element axes,
   * about the centroid) and a remainder, that lengthening offsets the axial and bending rows,
   *   C_0 += 1/2 r0^2 theta_x^2 / L,  C_4 += 1/2 beta_z theta_x^2 / L,  C_5 -= 1/2 beta_y theta_x^2 / L
   * (their Jacobians likewise), and the remainder's energy 1/8 E I_n theta_x^4 / L^3 stiffens the
   * twist row (its force -k3 theta_x - 1/2 E I_n theta_x^3 / L^3). r0^2 = int r^2 dA / A,
   * beta_y = int r^2 y dA / Izz, beta_z = int r^2 z dA / Iyy (m), I_n = int (r^2 - r0^2 - beta_y y
   * - beta_z z)^2 dA (m^6): src/model/section_wagner.c. The offsets' curvature in theta_x (the
   * rows' forces times d^2 C / d theta_x^2: N r0^2 + M_y beta_z - M_z beta_y over L, the
   * trapeze and Wagner torsion stiffness) is carried by the twist row as added stiffness with
   * its bias raised alike, so its force is unchanged and the rows' tangent, in the time domain
   * and in the static solver, is the exact Hessian of the element's energy. */
  double wagner_r0sq;    /* m^2 */
  double wagner_beta[2]; /* m: beta_y (the rows about z), beta_z (about y) */
  double wagner_EIn;     /* N m^4 */
} BeamElement;

/* Shear factors P_y = 12 EIzz / (kGAy L^2), P_z = 12 EIyy / (kGAz L^2); zero for EB. */
void beam_shear_factors(const BeamProps *p, double L, double *Py, double *Pz);

/* Eq. (1), corrected: the 6x6 tip stiffness of the element clamped at a, in the order
 * (dx, dy, dz, theta_x, theta_y, theta_z). */
void beam_tip_stiffness(const BeamProps *p, double L, double K[6][6]);

/* The closed-form 12x12 element stiffness (Przemieniecki) in element axes, dofs ordered
 * (u_a, theta_a, u_b, theta_b), each 3 components. */
void beam_stiffness12(const BeamProps *p, double L, double K[12][12]);

/* Fills e->L and e->k from the section and zeroes the offsets; frames, bodies and beta are
 * left to the caller. */
void beam_init(BeamElement *e, const BeamProps *p, double L);

/* The six rows of the element for world poses Ta, Tb of bodies a and b. */
void beam_rows(const BeamElement *e, const Pose *Ta, const Pose *Tb, PhysRow rows[6]);

/* The exact tangent of the element's twist row at Ta, Tb (N m/rad): k[3] (or coupled_k[3]) and,
 * with the large-twist terms, + 3/2 E I_n theta_x^2 / L^3 + (N r0^2 + M_y beta_z - M_z beta_y) / L,
 * the element's twist stiffness with its extension and bending free. Not above zero the element
 * is past torsional buckling (a compression N > GJ / r0^2, or a bending moment through Wagner's
 * term) and an equilibrium with it is unstable; beam_rows then keeps the row at 1 % of k[3] for
 * the solvers, so a solver that converges there must ask (sim_static_solve does). */
double beam_twist_tangent(const BeamElement *e, const Pose *Ta, const Pose *Tb);

#endif
