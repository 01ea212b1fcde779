/* torsion_beam.c: the torsion beam template. A `torsion_beams:` item (a pressed thin-walled
 * profile whose shape changes along the beam) expands into node bodies and Timoshenko
 * elements, like the paper's Section 2.2: regions of profiles (constant, or a transition
 * interpolated between stations), each region split into its own number of elements, each
 * element with the section of its mid-station:
 *  - its frame turned to the section's principal axes;
 *  - the axial row on the centroid line, the shear rows on the shear-centre line;
 *  - the torsion stiffness of restrained torsion. Along the beam, under an end torque T, the
 *    warping amplitude psi and the twist rate phi = theta' solve (Vlasov, with the shear
 *    deformation of the warping torsion, G Kw, see profile.h)
 *        GJ phi + G Kw (phi - psi) = T,   (E Cw psi')' + G Kw (phi - psi) = 0,
 *    with psi = 0 at every restrained node: an end the `warping` key restrains (`warping:
 *    restrained|free`, or per end `{start: .., end: ..}`; restrained by default, the welded
 *    ends of a CTBA), and every interior node that is welded to a part or clamped; at a free
 *    end the natural condition E Cw psi' = 0 (no bimoment). An end the key makes free stays
 *    free even where it is clamped or welded (the St-Venant comparison of a modeller). Welds
 *    and clamps are known only after the whole model is compiled, so the torsion stiffness is
 *    set by compile_torsion_beam_warping, after the supports;
 *    plus, where the profile changes along the beam, the taper terms of the warping strain
 *    (taper_terms below: the fibres of the tapered walls) and the section's distortion
 *    (distortion_samples: a mode of the profile's in-plane frame, its amplitude and warping
 *    two more unknowns), by linear finite elements on a 1 mm grid (G Kw -> infinity is
 *    Vlasov's GJ phi - (E Cw phi')' = T);
 *    element e then gets GJ_e = T L_e / (integral of phi over e), which gives the exact twist
 *    of every element for end torques. A uniform beam free at both ends has phi = T / GJ
 *    (psi = phi), St-Venant's torsion. This is an equivalent stiffness, exact for the static
 *    end-torque case; within an element the warping stiffness of a mode shape is not
 *    modelled. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/compile.h"
#include "model/section_wagner.h"
#include "model/warping_memo.h"

#define GRID_STEP 1e-3 /* m, for the warping problem */

void model_profile_at(const ModelBeam *b, double s, Profile *out) {
  int r = 0;
  while (r < b->nregion - 1 && s > b->region[r].s1) r++;
  const ModelRegion *g = &b->region[r];
  if (g->nstation == 1) {
    *out = g->station[0];
    return;
  }
  double u = (s - g->s0) / (g->s1 - g->s0) * (g->nstation - 1);
  u = fmin(fmax(u, 0.0), g->nstation - 1.0);
  int k = (int)floor(u);
  if (k >= g->nstation - 1) k = g->nstation - 2;
  profile_interpolate(&g->station[k], &g->station[k + 1], u - k, out);
}

/* --- rig file ---------------------------------------------------------------------------- */

static int find_profile(Compiler *c, const SpecNode *node, const Profile **out) {
  if (node->kind != SPEC_SCALAR) return spec_fail(c->err, c->spec, node, "expected a profile name");
  for (int i = 0; i < c->m->nprofile; i++)
    if (strcmp(c->m->profile[i].name, node->text) == 0) {
      *out = &c->m->profile[i].profile;
      return 0;
    }
  return spec_fail(c->err, c->spec, node, "no profile named '%s'", node->text);
}

static int compile_region(Compiler *c, const SpecNode *item, ModelRegion *g, double s0,
                          const Profile *first) {
  static const char *const keys[] = {"type", "length", "elements", "stations", NULL};
  static const char *const types[] = {"constant", "transition", NULL};
  int type;
  double length;
  if (spec_check_keys(c->spec, item, "region", keys, c->err) ||
      spec_enum(c->spec, item, "type", 1, types, &type, c->err) ||
      compile_positive(c, item, "length", 1, 0, &length))
    return -1;
  g->transition = type == 1;
  g->s0 = s0;
  g->s1 = s0 + length * MM;
  g->elements = g->transition ? 5 : 1; /* the paper's 5 + 1 + 5 */
  if (spec_int(c->spec, item, "elements", 0, &g->elements, c->err) < 0) return -1;
  if (g->elements < 1 || g->elements > 400) return compile_fail_at(c, item, "elements", "elements must be 1 to 400");
  if (c->element_factor > 1) g->elements *= c->element_factor;
  const SpecNode *st = spec_get(item, "stations");
  if (!st) return spec_fail(c->err, c->spec, item, "missing required key 'stations' (profile names)");
  if (st->kind != SPEC_SEQ) return spec_fail(c->err, c->spec, st, "expected a list of profile names");
  if (st->n == 0) return spec_fail(c->err, c->spec, st, "a %s region with no stations", types[type]);
  if (g->transition && st->n < 2)
    return spec_fail(c->err, c->spec, st, "a transition region needs at least 2 stations (profiles), got %d", st->n);
  if (!g->transition && st->n != 1)
    return spec_fail(c->err, c->spec, st, "a constant region has exactly 1 station, got %d", st->n);
  if (st->n > MODEL_MAX_STATIONS)
    return spec_fail(c->err, c->spec, st, "at most %d stations per region", MODEL_MAX_STATIONS);
  g->nstation = st->n;
  for (int k = 0; k < st->n; k++) {
    const Profile *p = NULL;
    if (find_profile(c, st->items[k], &p)) return -1;
    if (first && (p->n != first->n || p->closed != first->closed))
      return spec_fail(c->err, c->spec, st->items[k],
                       "profile '%s' has %d points%s, but the beam's first has %d%s: profiles along a beam "
                       "must have the same number of points to be interpolated",
                       st->items[k]->text, p->n, p->closed ? " (closed)" : "", first->n, first->closed ? " (closed)" : "");
    g->station[k] = *p;
    if (!first) first = p;
  }
  return 0;
}

static int same_profile(const Profile *a, const Profile *b) {
  if (a->n != b->n || a->closed != b->closed) return 0;
  for (int i = 0; i < a->n; i++)
    if (fabs(a->y[i] - b->y[i]) > 1e-9 || fabs(a->z[i] - b->z[i]) > 1e-9 || fabs(a->t[i] - b->t[i]) > 1e-9)
      return 0;
  return 1;
}

static int compile_regions(Compiler *c, const SpecNode *item, ModelBeam *b) {
  const SpecNode *list = compile_seq(c, item, "regions", 1);
  if (!list) return -1;
  b->nregion = list->n;
  b->region = calloc((size_t)list->n, sizeof *b->region);
  double s = 0.0;
  for (int r = 0; r < list->n; r++) {
    ModelRegion *g = &b->region[r];
    if (compile_region(c, list->items[r], g, s, r ? &b->region[0].station[0] : NULL)) return -1;
    if (r > 0 && !same_profile(&b->region[r - 1].station[b->region[r - 1].nstation - 1], &g->station[0]))
      return spec_fail(c->err, c->spec, spec_get(list->items[r], "stations"),
                       "the profile jumps at the start of this region: its first station must be the "
                       "previous region's last");
    s = g->s1;
  }
  if (fabs(s - b->length) > 1e-6)
    return spec_fail(c->err, c->spec, list,
                     "the region lengths add up to %.6g mm, but the beam from 'from' to 'to' is %.6g mm long",
                     s / MM, b->length / MM);
  b->region[list->n - 1].s1 = b->length;
  return 0;
}

/* --- expansion ------------------------------------------------------------------------------ */

/* G Kw of the warping torsion's shear deformation; without it (closed sections, or
 * warping_shear: false), a stiffness that makes it Vlasov's rigid-shear warping. */
static double warping_shear_stiffness(const ModelBeam *b, const ProfileProps *pp) {
  return pp->Kw > 0.0 && b->warping_shear ? b->G * pp->Kw : 1e6 * b->G * pp->J;
}

/* The section at s; with free_edge_correction its J is the corrected one (J_edge). */
static int props_at(const ModelBeam *b, double s, ProfileProps *pp, char *msg, size_t len) {
  Profile p;
  model_profile_at(b, s, &p);
  if (profile_props(&p, pp, msg, len)) return -1;
  if (b->free_edge_J) pp->J = pp->J_edge;
  return 0;
}

/* The taper terms of the section at s (open sections; see the top of the file). Along the
 * wall the Vlasov displacement u = -psi omega(x, P) of a tapered beam strains the fibres by
 *   e = -psi' omega - psi g + phi f   (plus terms in 1, y, z, taken by extension and bending),
 *   g = d omega/dx|xi - (P_x . t) rho,   f = (P_x . n) (P - S) . t,
 * P(x, xi) the midline point (each vertex moves linearly between the stations), t and n the
 * wall's unit tangent and normal in the section, rho = d omega/ds, S the shear centre: g is
 * the change of the warping function along the wall's fibre (d omega/dx|xi at a fixed point
 * of the interpolation, less the slide of that point along the wall), f the stretch of a
 * fibre that is inclined to the axis (P_x . n) when the section turns about S (a pretwisted
 * or fanning wall). With g, f made orthogonal to 1, y, z (weight t ds), the energy per length
 * is E int e^2 t ds: E (Cw psi'^2 + 2 Hg psi psi' + Dgg psi^2 - 2 Hf psi' phi - 2 Dgf psi phi
 * + Dff phi^2), Hg = int omega g t ds, Hf = int omega f t ds, Dgg = int g^2 t ds, ...
 * The parts of g, f in 1, y, z (mg, mf) are left to extension and bending here, which is exact
 * when those are free (end torques); the modal analysis puts them on the axial and bending rows
 * by its warping coordinate (BeamElement warping_rows_*), the time-domain rows by the element's
 * twist, with the warping an end torque brings (BeamElement twist_coupling): they couple lateral
 * bending to torsion. Every
 * integral is 3-point Gauss on the segments (exact to degree 5; the integrands are
 * quadratic), d/dx by a central difference of the interpolated profile. */
/* The energy density's variables at a point of the grid: the warping amplitude, its rate, the
 * twist rate, the distortion's amplitude and rate, its warping amplitude and rate. */
enum { Z_PSI, Z_DPSI, Z_PHI, Z_CHI, Z_DCHI, Z_ETA, Z_DETA, Z_N };

typedef struct {
  double gj, ecw, gkw;     /* N m^2, N m^4, N m^2 */
  double ehg, ehf;         /* E Hg, E Hf, N m^3 */
  double edgg, edgf, edff; /* N m^2 */
  double mg[3], mf[3];     /* int g {1, y - yc, z - zc} t ds, the same of f (the parts in 1, y, z) */
  /* those parts as offsets of the beam's strain measures per unit warping psi and per unit
   * twist rate phi, in the beam frame: (extension, curvature about y, curvature about z), the
   * strain a + b (y - yc) + c (z - zc) of the taper giving (a, c, -b); per m, 1, 1 for psi and
   * m^2, m, m for phi (bending_relief) */
  double off_psi[3], off_phi[3];
  /* the distortion (distortion_samples): 1 where the section has a distortional mode, and its
   * energy density's part in z = (psi, psi', phi, chi, chi', eta, eta') beyond the first three */
  int dist, src; /* src: the transition the mode's shape comes from (distortion_station) */
  double off_chi[3], off_eta[3], off_chi0[3]; /* the parts of f_d, g_d and h_d in 1, y, z, as off_phi: per unit chi', eta, chi */
  double dq[Z_N][Z_N];
} Warping;

#define TAPER_SAMPLES PROFILE_FRAME_SAMPLES /* 3-point Gauss on PROFILE_FRAME_SUB pieces of a segment */

/* The parts m = int e {1, y - yc, z - zc} t ds of a strain sign * e as offsets (a, c, -b) of
 * (extension, curvature about y, curvature about z): the least-squares fit a + b (y - yc)
 * + c (z - zc) of e, [Izz Iyz; Iyz Iyy] (b, c) = (m1, m2), a = m0 / A. */
static void taper_offsets(const ProfileProps *pp, const double m[3], double sign, double off[3]) {
  const double tr = pp->Izz + pp->Iyy, det = pp->Izz * pp->Iyy - pp->Iyz * pp->Iyz;
  double bb, cc;
  if (det > 1e-12 * tr * tr) {
    bb = (pp->Iyy * m[1] - pp->Iyz * m[2]) / det;
    cc = (pp->Izz * m[2] - pp->Iyz * m[1]) / det;
  } else { /* a straight section, I = tr d d^T, bends one way only: the pseudo-inverse I / tr^2 */
    bb = (pp->Izz * m[1] + pp->Iyz * m[2]) / (tr * tr);
    cc = (pp->Iyz * m[1] + pp->Iyy * m[2]) / (tr * tr);
  }
  off[0] = sign * m[0] / pp->A;
  off[1] = sign * cc;
  off[2] = -sign * bb;
}

/* Where the distortional mode's shape at s is taken from (distortion_samples): s itself in a
 * transition; in a constant region next to one, the nearer junction's transition side (the
 * profile there is the region's own, the taper's direction the transition's), so that the mode
 * runs on into the constant region with its stiffness and without coupling (f_d = 0 there), as
 * the shells' distortion runs on past the junction. *src is that transition region, -1 where
 * there is none (no mode). */
static double distortion_station(const ModelBeam *b, double s, int *src) {
  const double ds = 1e-3 * GRID_STEP; /* taper_terms' */
  int r = 0;
  while (r < b->nregion - 1 && s > b->region[r].s1) r++; /* as model_profile_at */
  const ModelRegion *g = &b->region[r];
  *src = -1;
  if (g->transition) return *src = r, s;
  const int left = r > 0 && b->region[r - 1].transition, right = r < b->nregion - 1 && b->region[r + 1].transition;
  if (left && (!right || s - g->s0 <= g->s1 - s)) return *src = r - 1, g->s0 - 2 * ds;
  if (right) return *src = r + 1, g->s1 + 2 * ds;
  return s;
}

/* The section's distortion where the beam tapers (open sections with sectorial warping; the
 * `distortion` key). The warping stress -E psi' omega of a wall inclined to the axis (P_x . n)
 * loads the section across its walls, by (E t omega P_x . n)' per length: the mode d(s) is the
 * in-plane frame's response to that load pattern, less its resultants (distortion_mode,
 * profile_frame_response: the walls bending in the section plane, rigid corners; a one-term
 * Ritz vector, unit rms). Its amplitude chi(x) and the warping eta(x) W that keeps the walls
 * unsheared (W' = -d_t along the wall) add to the strain energy per length, in the same
 * conventions as psi's g and phi's f (the fibre's stretch across the wall, the slide along it
 * taken off):
 *   e += chi' f_d + eta' W + eta g_d + chi h_d,  f_d = (P_x . n) d_n,
 *        g_d = dW/dx|xi + (P_x . t) d_t,  h_d = P_x . d_x    (the samples' v[7], v[8], v[9], v[10];
 *                                                                d_x: the mode's change along the
 *                                                                beam at a fixed point of the
 *                                                                interpolation, the vector d(x))
 *   frame   k chi^2,                                            (profile_frame_response)
 *   shear   G int t ((chi' - eta) d_t + chi c)^2 ds,            (the unsheared-wall warping's
 *        c = (P_x . n) d_n,s + t . d_x                           shear, as G Kw for psi; c the
 *                                                                tilted wall's a_x . u_s + a_s . u_x
 *                                                                beyond it, a_x = (1, P_x): in a
 *                                                                rigid turn the two cancel)
 *   the walls' own twist   G int t^3/3 (phi + chi' d_n,s + chi d_n,sx)^2 ds  (its chi parts:
 *                                                                St-Venant's GJ phi^2 is the twist's),
 *   the walls' bending along the beam   E int t^3/12 d_n^2 ds eta'^2 (chi'' as eta').
 * The taper is what couples it to the twist; in a constant region next to a transition the
 * mode runs on without coupling (distortion_station), elsewhere there is none (w->dist 0:
 * chi = eta = 0). */
static int distortion_mode(const ModelBeam *b, double s, ProfileFrame *fr, int *src, char *msg, size_t len) {
  const double ds = 1e-3 * GRID_STEP; /* taper_terms' */
  const double at = distortion_station(b, s, src);
  Profile p, pm, pq;
  ProfileProps pp;
  double om[PROFILE_MAX_POINTS + 1], qn[PROFILE_FRAME_LOADS];
  model_profile_at(b, s, &p);
  if (*src < 0 || p.closed || props_at(b, s, &pp, msg, len)) return *src < 0 || p.closed ? 1 : -1;
  if (pp.Cw_t_in) return 1;
  profile_warping_function(&p, &pp, om);
  model_profile_at(b, at - ds, &pm);
  model_profile_at(b, at + ds, &pq);
  for (int k = 0, n = 0; k < p.n - 1; k++) { /* t omega P_x . n, P_x the taper's at `at` */
    const double L = hypot(p.y[k + 1] - p.y[k], p.z[k + 1] - p.z[k]);
    const double ty = (p.y[k + 1] - p.y[k]) / L, tz = (p.z[k + 1] - p.z[k]) / L;
    for (int q = 0; q < 3; q++, n++) {
      const double u = profile_frame_gx[q];
      const double py = ((1 - u) * (pq.y[k] - pm.y[k]) + u * (pq.y[k + 1] - pm.y[k + 1])) / (2 * ds);
      const double pz = ((1 - u) * (pq.z[k] - pm.z[k]) + u * (pq.z[k + 1] - pm.z[k + 1])) / (2 * ds);
      qn[n] = p.t[k] * (om[k] + u * (om[k + 1] - om[k])) * (-py * tz + pz * ty);
    }
  }
  return profile_frame_response(&p, b->E, b->nu, qn, fr, msg, len);
}

static void wall_tangent(const Profile *p, int k, double *ty, double *tz) {
  const double L = hypot(p->y[k + 1] - p->y[k], p->z[k + 1] - p->z[k]);
  *ty = (p->y[k + 1] - p->y[k]) / L, *tz = (p->z[k + 1] - p->z[k]) / L;
}

static int distortion_samples(const ModelBeam *b, double s, const Profile *p, const ProfileProps *pp, int ns,
                              double (*v)[TAPER_SAMPLES], const double *pn, const double *pt, const double *tw,
                              Warping *w, char *msg, size_t len) {
  const double ds = 1e-3 * GRID_STEP; /* taper_terms' */
  if (!b->distortion || p->closed || pp->Cw_t_in) return 0;
  ProfileFrame fr, frm, frq;
  Profile pm, pq;
  int src, srcm, srcq;
  model_profile_at(b, s - ds, &pm);
  model_profile_at(b, s + ds, &pq);
  int rc = distortion_mode(b, s, &fr, &src, msg, len);
  if (rc == 0) rc = distortion_mode(b, s - ds, &frm, &srcm, msg, len);
  if (rc == 0) rc = distortion_mode(b, s + ds, &frq, &srcq, msg, len);
  if (rc) return rc < 0 ? -1 : 0;
  w->dist = 1;
  w->src = src;
  double twist = 0.0, twist2 = 0.0, shear = 0.0, bend = 0.0, sxx = 0.0, sxd = 0.0, txx = 0.0, txd = 0.0, txp = 0.0;
  for (int n = 0; n < ns; n++) {
    const double dsn = v[0][n] / tw[n], t3 = tw[n] * tw[n] * tw[n];
    v[7][n] = pn[n] * fr.dn[n];
    v[8][n] = fr.W[n];
    /* dW/dx at a fixed point of the interpolation, from the same transition's mode (where the
     * constant region's mode changes sides the profile does not change: 0) */
    const int same = srcm == src && srcq == src;
    const double wx = same ? (frq.W[n] - frm.W[n]) / (2 * ds) : 0.0;
    v[9][n] = wx + pt[n] * fr.dt[n];
    /* the mode's own change along the beam d_x (the in-plane vector d at a fixed point of the
     * interpolation, from the same transition's mode; 0 along a constant region): the
     * in-plane motion chi d(x, s) changes along the beam by chi' d + chi d_x */
    const int k = n / (3 * PROFILE_FRAME_SUB);
    double Dx[2] = {0.0, 0.0}, ty, tz;
    wall_tangent(p, k, &ty, &tz);
    if (same) {
      double tym, tzm, tyq, tzq;
      wall_tangent(&pm, k, &tym, &tzm);
      wall_tangent(&pq, k, &tyq, &tzq);
      Dx[0] = ((frq.dt[n] * tyq - frq.dn[n] * tzq) - (frm.dt[n] * tym - frm.dn[n] * tzm)) / (2 * ds);
      Dx[1] = ((frq.dt[n] * tzq + frq.dn[n] * tyq) - (frm.dt[n] * tzm + frm.dn[n] * tym)) / (2 * ds);
    }
    const double rotx = same ? (frq.rot[n] - frm.rot[n]) / (2 * ds) : 0.0;
    const double py = pt[n] * ty - pn[n] * tz, pz = pt[n] * tz + pn[n] * ty;
    v[10][n] = py * Dx[0] + pz * Dx[1]; /* P_x . d_x */
    /* the tilted wall's membrane shear of chi d, a_x . u_s + a_s . u_x with a_x = (1, P_x):
     * chi (P_x . d_s + t . d_x), d_s = rot n (the frame's walls are inextensional) */
    const double c = pn[n] * fr.rot[n] + ty * Dx[0] + tz * Dx[1];
    sxx += dsn * tw[n] * c * c, sxd += dsn * tw[n] * c * fr.dt[n];
    txx += dsn * t3 / 3 * rotx * rotx, txd += dsn * t3 / 3 * rotx * fr.rot[n], txp += dsn * t3 / 3 * rotx;
    twist += dsn * t3 / 3 * fr.rot[n];
    twist2 += dsn * t3 / 3 * fr.rot[n] * fr.rot[n];
    shear += dsn * tw[n] * fr.dt[n] * fr.dt[n];
    bend += dsn * t3 / 12 * fr.dn[n] * fr.dn[n];
  }
  /* f_d's parts in 1, y, z (a strain: a load term under an axial force or a bending moment, as
   * g's and f's); W's are not: they are displacements, the section's own extension and turn,
   * which the beam's rows measure already */
  double mfd[3] = {0, 0, 0}, mgd[3] = {0, 0, 0}, mhd[3] = {0, 0, 0};
  for (int n = 0; n < ns; n++)
    for (int j = 0; j < 3; j++) {
      mfd[j] += v[0][n] * v[7][n] * (j == 0 ? 1.0 : v[1 + j][n]);
      mgd[j] += v[0][n] * v[9][n] * (j == 0 ? 1.0 : v[1 + j][n]);
      mhd[j] += v[0][n] * v[10][n] * (j == 0 ? 1.0 : v[1 + j][n]);
    }
  taper_offsets(pp, mfd, 1.0, w->off_chi);
  taper_offsets(pp, mgd, 1.0, w->off_eta);
  taper_offsets(pp, mhd, 1.0, w->off_chi0);
  w->dq[Z_CHI][Z_CHI] += fr.k;
  w->dq[Z_DCHI][Z_DCHI] += b->G * (shear + twist2);
  w->dq[Z_ETA][Z_ETA] += b->G * shear;
  w->dq[Z_DCHI][Z_ETA] -= b->G * shear, w->dq[Z_ETA][Z_DCHI] -= b->G * shear;
  w->dq[Z_PHI][Z_DCHI] += b->G * twist, w->dq[Z_DCHI][Z_PHI] += b->G * twist;
  w->dq[Z_DETA][Z_DETA] += b->E * bend;
  /* the shear and the walls' twist of chi: gamma = (chi' - eta) d_t + chi c, kappa = phi
   * + chi' rot + chi rot_x */
  w->dq[Z_CHI][Z_CHI] += b->G * (sxx + txx);
  w->dq[Z_CHI][Z_DCHI] += b->G * (sxd + txd), w->dq[Z_DCHI][Z_CHI] += b->G * (sxd + txd);
  w->dq[Z_CHI][Z_ETA] -= b->G * sxd, w->dq[Z_ETA][Z_CHI] -= b->G * sxd;
  w->dq[Z_CHI][Z_PHI] += b->G * txp, w->dq[Z_PHI][Z_CHI] += b->G * txp;
  return 0;
}

static int taper_terms(const ModelBeam *b, double s, const Profile *p, const ProfileProps *pp, Warping *w,
                       char *msg, size_t len) {
  const double *gx = profile_frame_gx;
  const double *gw = profile_frame_gw;
  const double ds = 1e-3 * GRID_STEP;
  Profile pm, pq;
  ProfileProps ppm, ppq;
  double om[PROFILE_MAX_POINTS + 1], omm[PROFILE_MAX_POINTS + 1], omq[PROFILE_MAX_POINTS + 1];
  model_profile_at(b, s - ds, &pm);
  model_profile_at(b, s + ds, &pq);
  if (profile_props(&pm, &ppm, msg, len) || profile_props(&pq, &ppq, msg, len)) return -1;
  profile_warping_function(p, pp, om);
  profile_warping_function(&pm, &ppm, omm);
  profile_warping_function(&pq, &ppq, omq);
  /* samples: weight, basis 1, y, z (about the centroid), omega, g, f, and the distortion's
   * f_d, W, g_d, h_d (distortion_samples); P_x . n, P_x . t and the wall's thickness */
  double v[11][TAPER_SAMPLES], pn[TAPER_SAMPLES], pt[TAPER_SAMPLES], tw[TAPER_SAMPLES];
  int ns = 0;
  for (int k = 0; k < p->n - 1; k++) {
    const double y0 = p->y[k], z0 = p->z[k], y1 = p->y[k + 1], z1 = p->z[k + 1];
    const double L = hypot(y1 - y0, z1 - z0), ty = (y1 - y0) / L, tz = (z1 - z0) / L;
    const double rho = (om[k + 1] - om[k]) / L;
    for (int q = 0; q < 3 * PROFILE_FRAME_SUB; q++, ns++) { /* Gauss on each piece (the frame's elements) */
      const double u = (q / 3 + gx[q % 3]) / PROFILE_FRAME_SUB, y = y0 + u * (y1 - y0), z = z0 + u * (z1 - z0);
      const double py = ((1 - u) * (pq.y[k] - pm.y[k]) + u * (pq.y[k + 1] - pm.y[k + 1])) / (2 * ds);
      const double pz = ((1 - u) * (pq.z[k] - pm.z[k]) + u * (pq.z[k + 1] - pm.z[k + 1])) / (2 * ds);
      const double ox = ((1 - u) * (omq[k] - omm[k]) + u * (omq[k + 1] - omm[k + 1])) / (2 * ds);
      v[0][ns] = p->t[k] * L * gw[q % 3] / PROFILE_FRAME_SUB;
      v[1][ns] = 1.0;
      v[2][ns] = y - pp->yc;
      v[3][ns] = z - pp->zc;
      v[4][ns] = om[k] + u * (om[k + 1] - om[k]);
      v[5][ns] = ox - (py * ty + pz * tz) * rho;
      v[6][ns] = (-py * tz + pz * ty) * ((y - pp->ys) * ty + (z - pp->zs) * tz);
      pn[ns] = -py * tz + pz * ty, pt[ns] = py * ty + pz * tz, tw[ns] = p->t[k];
      v[7][ns] = v[8][ns] = v[9][ns] = v[10][ns] = 0.0;
    }
  }
  if (distortion_samples(b, s, p, pp, ns, v, pn, pt, tw, w, msg, len)) return -1;
  for (int n = 0; n < ns; n++)
    for (int j = 0; j < 3; j++) {
      const double basis = j == 0 ? 1.0 : v[1 + j][n];
      w->mg[j] += v[0][n] * v[5][n] * basis;
      w->mf[j] += v[0][n] * v[6][n] * basis;
    }
  /* A section without sectorial warping (a V, an angle: omega = 0 but for rounding; the
   * section calculator's Cw_t_in, its Cw is the thickness warping alone) has no g (every term
   * of it is omega's): its rounding would load a warping amplitude nothing holds. */
  if (pp->Cw_t_in) w->mg[0] = w->mg[1] = w->mg[2] = 0.0;
  taper_offsets(pp, w->mg, -1.0, w->off_psi); /* the strain -psi g + phi f */
  taper_offsets(pp, w->mf, 1.0, w->off_phi);
  /* Gram-Schmidt: 1, y, z orthonormal (a straight section drops one), then omega, g, f
   * made orthogonal to them */
  const int nv = w->dist ? 10 : 6;
  for (int i = 1; i <= nv; i++) {
    for (int j = 1; j < i && j <= 3; j++) {
      double d = 0.0;
      for (int n = 0; n < ns; n++) d += v[0][n] * v[i][n] * v[j][n];
      for (int n = 0; n < ns; n++) v[i][n] -= d * v[j][n];
    }
    if (i <= 3) {
      double nn = 0.0, scale = 0.0;
      for (int n = 0; n < ns; n++) nn += v[0][n] * v[i][n] * v[i][n];
      for (int n = 0; n < ns; n++) scale += v[0][n] * (i == 1 ? 1.0 : v[2][n] * v[2][n] + v[3][n] * v[3][n]);
      const double f = nn > 1e-20 * scale ? 1.0 / sqrt(nn) : 0.0;
      for (int n = 0; n < ns; n++) v[i][n] *= f;
    }
  }
  double I[7][7] = {{0}};
  for (int i = 0; i < nv - 3; i++)
    for (int j = 0; j < nv - 3; j++)
      for (int n = 0; n < ns; n++) I[i][j] += v[0][n] * v[4 + i][n] * v[4 + j][n];
  if (w->dist) { /* e = -psi' omega - psi g + phi f + chi' f_d + eta' W + eta g_d + chi h_d: the pairs with the last four */
    static const int var[7] = {Z_DPSI, Z_PSI, Z_PHI, Z_DCHI, Z_DETA, Z_ETA, Z_CHI};
    static const double sign[7] = {-1, -1, 1, 1, 1, 1, 1};
    for (int i = 0; i < 7; i++)
      for (int j = 0; j < 7; j++)
        if (i >= 3 || j >= 3) w->dq[var[i]][var[j]] += b->E * I[i][j] * sign[i] * sign[j];
  }
  w->ehg = b->E * I[0][1];
  w->ehf = b->E * I[0][2];
  w->edgg = b->E * I[1][1];
  w->edgf = b->E * I[1][2];
  w->edff = b->E * I[2][2];
  return 0;
}

/* 1 where the thickness warping (ProfileProps Cw_t: the walls' own bending along the beam under
 * a varying twist rate) stiffens a section with sectorial warping: along a constant region,
 * where the section keeps its shape. In a transition the taper couples the twist into the
 * section's distortion, which relieves it (and there it is left out: with it the beam's static
 * torsion would be 3.0 % stiffer, away from the shells). Measured on the reference beam's
 * CalculiX modes (src/scenario/modes.c, tests/test_modes.c): in mode 5 the shells' sections
 * distort by 0.2-1 % of their rigid motion along the centre region and 3-26 % in the
 * transitions, and without Cw_t the beam's strain energy of the shells' mode shape is 25-40 %
 * short of the shells' where the twist has its antinodes in the centre region. */
static int thickness_warping_holds(const ModelBeam *b, double s) {
  /* Only in a beam with transitions (a torsion beam's constant regions between them): in a
   * uniform beam the shells do not show it (a flared channel 30 x 80 x 6, both ends
   * restrained, -0.37 % against CalculiX NLGEOM without Cw_t, -3.5 % with it; the reference
   * beam's centre profile as a uniform beam +1.06 % / -2.12 %, tests/test_ccx_wagner.c,
   * tests/test_torsion_beam.c). An empirical rule from those measurements, not a theory: the
   * uniform beams' ends suggest Cw_t holds there too while J is too high (src/README.md). */
  int tapered = 0;
  for (int r = 0; r < b->nregion; r++) tapered |= b->region[r].transition;
  if (!tapered) return 0;
  for (int r = 0; r < b->nregion; r++)
    if (s > b->region[r].s0 && s < b->region[r].s1) return !b->region[r].transition; /* ends excluded alike */
  return 0;
}

static int warping_at(const ModelBeam *b, double s, Warping *w, char *msg, size_t len) {
  Profile p;
  ProfileProps pp;
  memset(w, 0, sizeof *w);
  model_profile_at(b, s, &p);
  if (props_at(b, s, &pp, msg, len)) return -1;
  w->gj = b->G * pp.J;
  w->ecw = b->E * (pp.Cw + (thickness_warping_holds(b, s) && !pp.Cw_t_in ? pp.Cw_t : 0.0));
  w->gkw = warping_shear_stiffness(b, &pp);
  return b->warping_taper && !p.closed ? taper_terms(b, s, &p, &pp, w, msg, len) : 0;
}

/* warping_at of the grid point s, or of the point before when the sections at s and at
 * s +- ds (which the taper terms read) are bit for bit the same as there: along a constant
 * region the same numbers, not computed again at every millimetre. warping_at reads nothing
 * else that changes along the beam. */
typedef struct {
  int valid, src;
  Profile p, pm, pq;
  Warping w;
} WarpingMemo;

static int identical_profile(const Profile *a, const Profile *b) { /* bit for bit: the same props */
  if (a->n != b->n || a->closed != b->closed) return 0;
  for (int i = 0; i < a->n; i++)
    if (a->y[i] != b->y[i] || a->z[i] != b->z[i] || a->t[i] != b->t[i]) return 0;
  return 1;
}

static int warping_memo(const ModelBeam *b, double s, Warping *w, WarpingMemo *m, char *msg, size_t len) {
  const double ds = 1e-3 * GRID_STEP; /* taper_terms' */
  Profile p, pm, pq;
  model_profile_at(b, s, &p);
  model_profile_at(b, s - ds, &pm);
  model_profile_at(b, s + ds, &pq);
  int src; /* and the distortional mode from the same transition */
  distortion_station(b, s, &src);
  if (m->valid && src == m->src && identical_profile(&p, &m->p) && identical_profile(&pm, &m->pm) &&
      identical_profile(&pq, &m->pq)) {
    *w = m->w;
    return 0;
  }
  if (warping_at(b, s, w, msg, len)) return -1;
  m->valid = 1, m->src = src, m->p = p, m->pm = pm, m->pq = pq, m->w = *w;
  return 0;
}

/* Banded Cholesky in place: a[i][k] = A(i, i - k), k = 0..BAND; then solves A x = r for nr
 * right-hand sides r, r + n, ... */
#define NODE_UNKNOWNS 4 /* psi, phi, chi, eta at each grid node */
#define BAND (2 * NODE_UNKNOWNS - 1)
static int band_solve(double (*a)[BAND + 1], double *r, int n, int nr) {
  for (int i = 0; i < n; i++) {
    for (int k = BAND; k >= 0; k--) {
      const int j = i - k; /* L(i, j) */
      if (j < 0) continue;
      double sum = a[i][k];
      for (int m = 1; m <= BAND - k && j - m >= 0; m++) sum -= a[i][k + m] * a[j][m];
      if (k == 0) {
        if (!(sum > 0.0)) return -1;
        a[i][0] = sqrt(sum);
      } else {
        a[i][k] = sum / a[j][0];
      }
    }
  }
  for (int q = 0; q < nr; q++, r += n) {
    for (int i = 0; i < n; i++) {
      for (int k = 1; k <= BAND && i - k >= 0; k++) r[i] -= a[i][k] * r[i - k];
      r[i] /= a[i][0];
    }
    for (int i = n - 1; i >= 0; i--) {
      for (int k = 1; k <= BAND && i + k < n; k++) r[i] -= a[i + k][k] * r[i + k];
      r[i] /= a[i][0];
    }
  }
  return 0;
}

/* Twist rate phi (and, unless psi is NULL, the warping amplitude psi) per unit end torque at
 * the grid nodes s_i = i h, i = 0..n, psi = 0 at the grid nodes with fixed[i] set (fixed NULL:
 * St-Venant only, phi = 1 / GJ): linear finite
 * elements for the warping amplitude psi and the twist rate phi (unknowns psi_0, phi_0,
 * psi_1, ...; two-point Gauss, the coefficients of each interval at its middle) minimising
 *   1/2 int [GJ phi^2 + G Kw (phi - psi)^2 + E Cw psi'^2 + taper terms] ds - int phi ds,
 * with psi = 0 where restrained.
 * With `load` instead of the torque, the resultants (N, My, Mz) in the beam frame, load[0..2]
 * + s load[3..5] at s: the warping and twist an axial force or a bending moment brings through
 * the taper strain's parts in 1, y, z (Warping off_psi, off_phi): with the extension and
 * bending eliminated (their resultants are the load), the energy's load term is
 * int load . (off_psi psi + off_phi phi) ds (element_relief). `off`, unless NULL, gets each
 * interval's off_psi, off_phi (n x 6). wg, unless NULL, holds each interval's Warping (at its
 * middle; warping_grid), which the solve computes otherwise. */
static int twist_response(const ModelBeam *b, int n, double h, const unsigned char *fixed, const Warping *wg,
                          int distort, int nr, const double *const *load, double *const *phi, double *const *psi,
                          double (*const *dv)[3], double (*off)[6], char *msg, size_t len) {
  WarpingMemo memo = {0};
  if (!fixed) {
    for (int i = 0; i <= n; i++) {
      Warping w;
      if (warping_memo(b, i * h, &w, &memo, msg, len)) return -1;
      for (int q = 0; q < nr; q++) {
        phi[q][i] = load[q] ? 0.0 : 1.0 / w.gj;
        if (psi[q]) psi[q][i] = 0.0;
      }
    }
    if (off) memset(off, 0, (size_t)n * sizeof *off);
    return 0;
  }
  const int nu = NODE_UNKNOWNS * (n + 1);
  double (*a)[BAND + 1] = calloc((size_t)nu, sizeof *a), *r = calloc((size_t)nu * nr, sizeof *r);
  unsigned char *dist = calloc((size_t)n + 2, 1); /* node i: an interval next to it has a mode */
  double (*offd)[9] = dv ? calloc((size_t)n, sizeof *offd) : NULL; /* each interval's off_chi, off_eta, off_chi0 */
  int rc = a && r && dist && (offd || !dv) ? 0 : -1, src_prev = -1;
  if (rc) snprintf(msg, len, "out of memory");
  for (int e = 0; rc == 0 && e < n; e++) {
    Warping w;
    if (wg)
      w = wg[e];
    else if ((rc = warping_memo(b, (e + 0.5) * h, &w, &memo, msg, len)))
      break;
    if (!distort) w.dist = 0;
    /* density in z (Z_PSI ..): the warping torsion's, then the distortion's (w.dq) */
    double Q[Z_N][Z_N];
    memcpy(Q, w.dq, sizeof Q);
    const double Q3[3][3] = {{w.edgg + w.gkw, w.ehg, -w.edgf - w.gkw},
                             {w.ehg, w.ecw, -w.ehf},
                             {-w.edgf - w.gkw, -w.ehf, w.gj + w.edff + w.gkw}};
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++) Q[i][j] += Q3[i][j];
    if (w.dist) { /* a node between two modes (from different transitions) holds chi and eta */
      if (e > 0 && src_prev >= 0 && src_prev != w.src) dist[e] = 2;
      else if (dist[e] != 2) dist[e] = 1;
      dist[e + 1] = 1;
    }
    src_prev = w.dist ? w.src : -1;
    static const double gp[2] = {0.2113248654051871, 0.7886751345948129};
    enum { NE = 2 * NODE_UNKNOWNS };
    double k[NE][NE] = {{0}};
    const int nz = w.dist ? Z_N : 3;
    for (int g = 0; g < 2; g++) {
      const double x = gp[g];
      /* rows: z; columns: psi_a, phi_a, chi_a, eta_a, psi_b, phi_b, chi_b, eta_b */
      const double B[Z_N][NE] = {{1 - x, 0, 0, 0, x, 0, 0, 0},  {-1 / h, 0, 0, 0, 1 / h, 0, 0, 0},
                                 {0, 1 - x, 0, 0, 0, x, 0, 0},  {0, 0, 1 - x, 0, 0, 0, x, 0},
                                 {0, 0, -1 / h, 0, 0, 0, 1 / h, 0}, {0, 0, 0, 1 - x, 0, 0, 0, x},
                                 {0, 0, 0, -1 / h, 0, 0, 0, 1 / h}};
      for (int i = 0; i < NE; i++)
        for (int j = 0; j < NE; j++)
          for (int p = 0; p < nz; p++)
            for (int q = 0; q < nz; q++) k[i][j] += 0.5 * h * B[p][i] * Q[p][q] * B[q][j];
    }
    for (int i = 0; i < NE; i++)
      for (int j = 0; j <= i; j++) a[NODE_UNKNOWNS * e + i][i - j] += k[i][j];
    if (off) {
      memcpy(off[e], w.off_psi, sizeof w.off_psi);
      memcpy(off[e] + 3, w.off_phi, sizeof w.off_phi);
    }
    for (int q = 0; q < nr; q++) {
      double at[3] = {0, 0, 0}, *rq = r + (size_t)q * nu;
      if (load[q])
        for (int k = 0; k < 3; k++) at[k] = load[q][k] + (e + 0.5) * h * load[q][3 + k];
      const double fpsi = load[q] ? -v3_dot(at, w.off_psi) : 0.0, fphi = load[q] ? -v3_dot(at, w.off_phi) : 1.0;
      rq[NODE_UNKNOWNS * e] += 0.5 * h * fpsi;
      rq[NODE_UNKNOWNS * e + 1] += 0.5 * h * fphi;
      rq[NODE_UNKNOWNS * (e + 1)] += 0.5 * h * fpsi;
      rq[NODE_UNKNOWNS * (e + 1) + 1] += 0.5 * h * fphi;
      if (load[q] && w.dist) { /* the distortion's parts in 1, y, z: on chi', eta' */
        const double fchi = -v3_dot(at, w.off_chi), feta = -v3_dot(at, w.off_eta), fc0 = -v3_dot(at, w.off_chi0);
        rq[NODE_UNKNOWNS * e + 2] -= fchi, rq[NODE_UNKNOWNS * (e + 1) + 2] += fchi;
        rq[NODE_UNKNOWNS * e + 2] += 0.5 * h * fc0, rq[NODE_UNKNOWNS * (e + 1) + 2] += 0.5 * h * fc0;
        rq[NODE_UNKNOWNS * e + 3] += 0.5 * h * feta, rq[NODE_UNKNOWNS * (e + 1) + 3] += 0.5 * h * feta;
      }
    }
    if (dv && w.dist)
      memcpy(offd[e], w.off_chi, sizeof w.off_chi), memcpy(offd[e] + 3, w.off_eta, sizeof w.off_eta),
          memcpy(offd[e] + 6, w.off_chi0, sizeof w.off_chi0);
  }
  if (rc == 0) { /* psi = 0 where restrained; chi = eta = 0 there and where no mode is */
    for (int node = 0; node <= n; node++)
      for (int u = 0; u < NODE_UNKNOWNS; u++) {
        const int held = u == 0 ? fixed[node] : u >= 2 ? fixed[node] || dist[node] != 1 : 0;
        if (!held) continue;
        const int i = NODE_UNKNOWNS * node + u;
        for (int k = 1; k <= BAND; k++) {
          if (i - k >= 0) a[i][k] = 0.0;
          if (i + k < nu) a[i + k][k] = 0.0;
        }
        a[i][0] = 1.0;
        for (int q = 0; q < nr; q++) r[(size_t)q * nu + i] = 0.0;
      }
    if (band_solve(a, r, nu, nr)) {
      snprintf(msg, len, "the restrained-warping torsion is not positive definite");
      rc = -1;
    }
  }
  for (int q = 0; q < nr; q++)
    for (int i = 0; rc == 0 && i <= n; i++) {
      phi[q][i] = r[(size_t)q * nu + NODE_UNKNOWNS * i + 1];
      if (psi[q]) psi[q][i] = r[(size_t)q * nu + NODE_UNKNOWNS * i];
      if (dv && dv[q] && i < n) { /* off_chi chi' + off_eta eta + off_chi0 chi on interval i (eta, chi at its middle) */
        const double *ra = r + (size_t)q * nu + NODE_UNKNOWNS * i, *rb = ra + NODE_UNKNOWNS;
        for (int k = 0; k < 3; k++)
          dv[q][i][k] = offd[i][k] * (rb[2] - ra[2]) / h + offd[i][3 + k] * 0.5 * (ra[3] + rb[3]) +
                        offd[i][6 + k] * 0.5 * (ra[2] + rb[2]);
      }
    }
  free(dist);
  free(offd);
  free(a);
  free(r);
  return rc;
}

static int twist_rate(const ModelBeam *b, int n, double h, const unsigned char *fixed, const Warping *wg, double *phi,
                      double *psi, char *msg, size_t len) {
  const double *load[1] = {NULL};
  return twist_response(b, n, h, fixed, wg, 1, 1, load, &phi, &psi, NULL, NULL, msg, len);
}

/* The Warping of each of the n intervals at its middle, for the solves that share them; NULL
 * (message) on error. */
static Warping *warping_grid(const ModelBeam *b, int n, double h, char *msg, size_t len) {
  Warping *wg = malloc((size_t)n * sizeof *wg);
  WarpingMemo memo = {0};
  if (!wg) return snprintf(msg, len, "out of memory"), NULL;
  for (int e = 0; e < n; e++)
    if (warping_memo(b, (e + 0.5) * h, &wg[e], &memo, msg, len)) return free(wg), NULL;
  return wg;
}

/* Integral of phi over [s0, s1] (trapezoid on the grid, linear in between). */
static double integrate(const double *phi, int n, double h, double s0, double s1) {
  const int steps = 64;
  double sum = 0.0;
  for (int k = 0; k < steps; k++) { /* fine enough: phi is smooth on the 1 mm grid */
    const double a = s0 + (s1 - s0) * (k + 0.5) / steps;
    double u = a / h;
    int i = (int)floor(u);
    if (i >= n) i = n - 1;
    if (i < 0) i = 0;
    u -= i;
    sum += (phi[i] * (1.0 - u) + phi[i + 1] * u) * (s1 - s0) / steps;
  }
  return sum;
}

/* The grid's answers to the resultants the taper strain couples (twist_response, one
 * factorisation for all): the unit end torque (phi_t, psi_t: the static model's, the caller's
 * arrays) and the unit axial force and bending moments, uniform (N, My, Mz) and growing as s
 * (My s, Mz s), beam frame; the offsets per interval. */
enum { RELIEF_LOADS = 5 };
typedef struct {
  int n;
  double h;
  double *phi_t, *psi_t;
  double *phi_d; /* the end torque's twist rate with the distortion (NULL: none; else phi_t's copy) */
  double *phi[RELIEF_LOADS], *psi[RELIEF_LOADS];
  double (*dv[RELIEF_LOADS + 1])[3]; /* per interval, off_chi chi' (the last: the torque's) */
  double (*off)[6];
} Relief;

static void relief_free(Relief *r) {
  for (int k = 0; k < RELIEF_LOADS; k++) free(r->phi[k]), free(r->psi[k]);
  for (int k = 0; k <= RELIEF_LOADS; k++) free(r->dv[k]);
  free(r->off);
}

static int relief_solve(const ModelBeam *b, Relief *r, const unsigned char *fixed, const Warping *wg, char *msg,
                        size_t len) {
  static const double loads[RELIEF_LOADS][6] = {{1, 0, 0, 0, 0, 0}, {0, 1, 0, 0, 0, 0}, {0, 0, 1, 0, 0, 0},
                                                {0, 0, 0, 0, 1, 0}, {0, 0, 0, 0, 0, 1}};
  const double *load[RELIEF_LOADS + 1] = {NULL}; /* the last: the end torque, into phi_t, psi_t */
  double *phi[RELIEF_LOADS + 1], *psi[RELIEF_LOADS + 1];
  r->off = calloc((size_t)r->n, sizeof *r->off);
  if (!r->off) return snprintf(msg, len, "out of memory"), -1;
  for (int k = 0; k < RELIEF_LOADS; k++) {
    load[k] = loads[k];
    phi[k] = r->phi[k] = calloc((size_t)r->n + 1, sizeof *r->phi[k]);
    psi[k] = r->psi[k] = calloc((size_t)r->n + 1, sizeof *r->psi[k]);
    if (!r->phi[k] || !r->psi[k]) return snprintf(msg, len, "out of memory"), -1;
  }
  phi[RELIEF_LOADS] = r->phi_t;
  psi[RELIEF_LOADS] = r->psi_t;
  /* With the distortion (phi_d requested) the mode is in every load's solve: the end torque's
   * twist (phi_d = phi_t: the elements' torsion stiffness) and the couplings of twist with
   * bending and shear come from the same energy (tests/test_ccx_taper_lateral.c prints the
   * reference beam's lateral figures with it); the mode's offsets dv only then. */
  const int distort = r->phi_d != NULL;
  for (int k = 0; distort && k <= RELIEF_LOADS; k++)
    if (!(r->dv[k] = calloc((size_t)r->n, sizeof *r->dv[k]))) return snprintf(msg, len, "out of memory"), -1;
  if (twist_response(b, r->n, r->h, fixed, wg, distort, RELIEF_LOADS + 1, load, phi, psi, distort ? r->dv : NULL,
                     r->off, msg, len))
    return -1;
  if (distort) memcpy(r->phi_d, r->phi_t, ((size_t)r->n + 1) * sizeof *r->phi_d);
  return 0;
}

/* What a load case does to element [s0, s1] through the taper strain: with the grid's warping
 * and twist (psi, phi: the combination c of the unit loads, or the end torque when c is NULL)
 * the element's bending and extension measures along its resultant dir (N, My, Mz, beam frame)
 * get the offset o = dir . (off_psi psi + off_phi phi + off_chi chi') per length; m[0] = -sgn int o (s - sm) ds
 * (the shear row's measure: the mid-points' relative displacement, sm the middle; sgn = -1 in
 * the element's x-y plane, +1 in x-z, 0 for the axial row, which has no shear row),
 * m[1] = -int o ds (the bending or axial row's), m[2] = int phi ds (the twist). */
static void element_relief(const Relief *r, const double *c, const double dir[3], double sgn, double s0, double s1,
                           double m[3]) {
  m[0] = m[1] = m[2] = 0.0;
  const double sm = 0.5 * (s0 + s1);
  for (int i = (int)floor(s0 / r->h); i < r->n && i * r->h < s1; i++) {
    const double a = fmax(s0, i * r->h), z = fmin(s1, (i + 1) * r->h);
    if (z <= a) continue;
    const double u = 0.5 * (a + z) / r->h - i; /* where in the interval, 0..1 */
    double ps = 0.0, ph = 0.0, od = 0.0;
    for (int k = 0; k < (c ? RELIEF_LOADS : 1); k++) {
      const double *p = c ? r->phi[k] : r->phi_t, *q = c ? r->psi[k] : r->psi_t, w = c ? c[k] : 1.0;
      if (w == 0.0) continue;
      ph += w * (p[i] * (1 - u) + p[i + 1] * u);
      ps += w * (q[i] * (1 - u) + q[i + 1] * u);
      if (r->dv[0]) od += w * v3_dot(dir, r->dv[c ? k : RELIEF_LOADS][i]); /* the distortion's */
    }
    const double o = v3_dot(dir, r->off[i]) * ps + v3_dot(dir, r->off[i] + 3) * ph + od, ds = z - a;
    m[0] -= sgn * o * (0.5 * (a + z) - sm) * ds;
    m[1] -= o * ds;
    m[2] += ph * ds;
  }
}

/* LDL^T of the symmetric positive definite n x n (n <= 3) K: L unit lower (below the
 * diagonal), d the pivots. -1 if a pivot is not positive. */
static int ldlt(int n, const double K[3][3], double L[3][3], double d[3]) {
  for (int j = 0; j < n; j++) {
    d[j] = K[j][j];
    for (int k = 0; k < j; k++) d[j] -= L[j][k] * L[j][k] * d[k];
    if (!(d[j] > 0.0)) return -1;
    for (int i = j + 1; i < n; i++) {
      L[i][j] = K[i][j];
      for (int k = 0; k < j; k++) L[i][j] -= L[i][k] * L[j][k] * d[k];
      L[i][j] /= d[j];
    }
  }
  return 0;
}

/* The taper coupling of element e (BeamElement twist_coupling, shear_coupling, coupled_k) from
 * the grid. Per plane of the element (x-y: shear row 1, bending row 5; x-z: 2 and 4; the axial
 * row 0 alone) the compliance S of its measures (shear, bending, twist) under its resultants
 * (shear force, bending moment at the middle, torque), each a load of the whole beam (the
 * moment uniform; the shear force with the moment growing along the beam as it does): the
 * rows' own plus what the taper strain adds (element_relief), the twist under the torque the
 * element's own k[3]. The grid's S is not quite symmetric (the warping is not local to the
 * element: the bending a torque brings is not the twist a moment brings); a row model is, so
 * its cross terms are taken from the later load's column: the torque's (the twist's coupling
 * to bending and shear, exact for end torques: roll steer) and the moment's (the shear's
 * coupling to bending). Where the bending under a moment is then smaller than the bending
 * under the coupled torque allows (S_bb < S_bt^2 / S_tt: the end elements of a transition,
 * where the warping the moment brings lies mostly beyond the element), S_bb is raised to
 * S_bt^2 / S_tt + MIN_RESIDUAL / k: the row's stiffness at most 1 / MIN_RESIDUAL times its
 * own. Then K = S^-1 = L D L^T (L unit lower), which are the rows: the shear row measures
 * C + L10 theta_bend + L20 theta_x, the bending (or axial) row C + L21 theta_x (L10), with the
 * stiffnesses D (D_tt = k[3]). A plane the taper does not couple keeps its rows. */
#define MIN_RESIDUAL 0.02
static void taper_coupling(const Relief *r, BeamElement *el, double ct, double st, double s0, double s1) {
  const double sm = 0.5 * (s0 + s1), d33 = 1.0 / el->k[3];
  for (int p = 0; p < 3; p++) {
    const int lin = p == 0 ? 1 : 2, bend = p == 0 ? 5 : p == 1 ? 4 : 0, n = p == 2 ? 2 : 3, o = 3 - n;
    const double sgn = p == 0 ? -1.0 : p == 1 ? 1.0 : 0.0;
    const double dir[3] = {p == 2, p == 1 ? ct : p == 0 ? -st : 0, p == 1 ? st : p == 0 ? ct : 0};
    /* the bending moment along dir uniform; the shear force: the moment sgn (s - sm) dir */
    const double cm[RELIEF_LOADS] = {dir[0], dir[1], dir[2], 0, 0};
    const double cv[RELIEF_LOADS] = {0, -sgn * sm * dir[1], -sgn * sm * dir[2], sgn * dir[1], sgn * dir[2]};
    double mt[3], mm[3], mv[3];
    element_relief(r, NULL, dir, sgn, s0, s1, mt);
    /* the torque's twist is the element's (d33); the shear and bending per unit of it: with
     * the distortion from the same solve (relief_solve), rescaled to d33; with rigid sections d33
     * is mt[2] but for the two integrations' rules: nothing to rescale */
    if (r->phi_d && mt[2] > 0.0) mt[0] *= d33 / mt[2], mt[1] *= d33 / mt[2];
    element_relief(r, cm, dir, sgn, s0, s1, mm);
    element_relief(r, cv, dir, sgn, s0, s1, mv);
    /* S over (shear, bending, twist); the axial plane (axial, twist) is its lower 2 x 2 */
    double S[3][3] = {{1.0 / el->k[lin] + mv[0], mm[0], mt[0]},
                      {mm[0], 1.0 / el->k[bend] + mm[1], mt[1]},
                      {mt[0], mt[1], d33}};
    if (!(fabs(S[1][2]) > 1e-9 * sqrt(S[1][1] * S[2][2]))) continue; /* no coupling in this plane */
    S[1][1] = fmax(S[1][1], S[1][2] * S[1][2] / S[2][2] + MIN_RESIDUAL / el->k[bend]);
    /* K = S^-1 (the 3 x 3 by cofactors, the 2 x 2 of the axial plane directly) */
    double K[3][3] = {{0}}, L[3][3] = {{0}}, d[3];
    if (n == 2) {
      const double det = S[1][1] * S[2][2] - S[1][2] * S[1][2];
      K[0][0] = S[2][2] / det, K[1][1] = S[1][1] / det, K[0][1] = K[1][0] = -S[1][2] / det;
    } else {
      for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
          const int i1 = (i + 1) % 3, i2 = (i + 2) % 3, j1 = (j + 1) % 3, j2 = (j + 2) % 3;
          K[j][i] = S[i1][j1] * S[i2][j2] - S[i1][j2] * S[i2][j1];
        }
      const double det = S[0][0] * K[0][0] + S[0][1] * K[1][0] + S[0][2] * K[2][0];
      for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) K[i][j] /= det;
    }
    if (ldlt(n, K, L, d)) continue; /* not positive definite: the plane keeps its rows */
    el->coupled_k[bend] = d[1 - o];
    el->twist_coupling[p == 0 ? 2 : p == 1 ? 1 : 0] = L[2 - o][1 - o];
    if (n == 3) {
      el->coupled_k[lin] = d[0];
      el->shear_coupling[p][0] = L[1][0];
      el->shear_coupling[p][1] = L[2][0];
    }
  }
}

/* Puts every node body of the beam at its centre of mass (its sections' centroids lie off the
 * axis): the body moves by com, its inertia goes to the centre of mass, and the elements'
 * frames and the node's anchor (loads, probes) stay on the axis. */
static void centre_nodes(Compiler *c, const ModelBeam *b) {
  Model *m = c->m;
  for (int i = b->first_body; i <= b->first_body + b->elements; i++) {
    ModelBody *body = &m->body[i];
    const double *cm = body->com, c2 = v3_dot(cm, cm);
    if (c2 == 0.0) continue;
    double shift[3];
    q_rotate(shift, body->pose0.q, cm);
    v3_add(body->pose0.p, body->pose0.p, shift);
    for (int k = 0; k < 3; k++) body->inertia[k] -= body->mass * (c2 - cm[k] * cm[k]);
    v3_scale(body->anchor, cm, -1.0);
    for (int e = b->first_elem; e < b->first_elem + b->elements; e++) {
      if (m->elem[e].body_a == i) v3_copy(m->elem[e].frame_a.p, body->anchor);
      if (m->elem[e].body_b == i) v3_copy(m->elem[e].frame_b.p, body->anchor);
    }
    v3_set(body->com, 0, 0, 0);
  }
}

/* The nodes' positions along the beam, s[0..n]. */
static void node_positions(const ModelBeam *b, double *s) {
  int k = 0;
  for (int r = 0; r < b->nregion; r++)
    for (int i = 0; i < b->region[r].elements; i++, k++)
      s[k] = b->region[r].s0 + (b->region[r].s1 - b->region[r].s0) * i / b->region[r].elements;
  s[k] = b->length;
}

static int expand(Compiler *c, const SpecNode *item, ModelBeam *b, double beta) {
  int n = 0;
  for (int r = 0; r < b->nregion; r++) n += b->region[r].elements;
  double *s = calloc((size_t)n + 1, sizeof *s);
  node_positions(b, s);
  compile_beam_nodes(c, b, n, s);
  char msg[256];
  int rc = 0;
  for (int e = 0; rc == 0 && e < n; e++) {
    ProfileProps pp;
    const double L = s[e + 1] - s[e];
    if ((rc = props_at(b, 0.5 * (s[e] + s[e + 1]), &pp, msg, sizeof msg))) break;
    /* Principal axes: the element frame turned by beta in (-45, 45] deg about x. */
    const double q = M_PI / 2;
    const double turn = pp.alpha - q * floor(pp.alpha / q + 0.5);
    const double ct = cos(turn), st = sin(turn);
    const double Iy = pp.Iyy * ct * ct + pp.Izz * st * st - pp.Iyz * 2 * st * ct;
    const double Iz = pp.Iyy * st * st + pp.Izz * ct * ct + pp.Iyz * 2 * st * ct;
    const double ky = pp.kappa_y * ct * ct + pp.kappa_z * st * st;
    const double kz = pp.kappa_y * st * st + pp.kappa_z * ct * ct;
    /* GJ here is St-Venant's; compile_torsion_beam_warping sets the restrained one */
    BeamProps bp = {b->E * pp.A, b->G * pp.J, b->E * Iy, b->E * Iz, ky * b->G * pp.A, kz * b->G * pp.A, b->theory_eb};
    BeamElement *el = compile_push_element(c);
    beam_init(el, &bp, L);
    el->body_a = b->first_body + e;
    el->body_b = b->first_body + e + 1;
    const double rv[3] = {turn, 0, 0};
    pose_identity(&el->frame_a);
    q_from_rotvec(el->frame_a.q, rv);
    el->frame_b = el->frame_a;
    el->beta = beta;
    const double ys = b->shear_centre_offset ? pp.ys : pp.yc, zs = b->shear_centre_offset ? pp.zs : pp.zc;
    el->centroid[0] = ct * pp.yc + st * pp.zc;
    el->centroid[1] = -st * pp.yc + ct * pp.zc;
    el->shear_centre[0] = ct * ys + st * zs;
    el->shear_centre[1] = -st * ys + ct * zs;
    compile_lump(c, el, b->density, pp.A, pp.Iyy, pp.Izz, pp.yc, pp.zc);
    if (b->large_twist) section_wagner_element(el, b, 0.5 * (s[e] + s[e + 1]), &pp, ys, zs, turn);
  }
  if (rc == 0) centre_nodes(c, b);
  free(s);
  if (rc) return spec_fail(c->err, c->spec, item, "bad section along the beam: %s", msg);
  return 0;
}

/* 1 where node i of the beam is restrained against warping (see the top of the file). */
static int node_restrained(const Model *m, const ModelBeam *b, int i) {
  if (i == 0) return b->warping_end[0];
  if (i == b->elements) return b->warping_end[1];
  const int body = b->first_body + i;
  if (m->body[body].fixed || m->body[body].weld >= 0) return 1;
  for (int k = 0; k < m->nbody; k++)
    if (m->body[k].weld == body) return 1;
  return 0;
}

/* The restrained torsion of one thin-walled beam: the twist rate on the grid with psi = 0 at
 * the restrained nodes, each element's equivalent GJ and its warping terms (the modes' and
 * the time-domain rows'). */
static int beam_warping(Compiler *c, ModelBeam *b, char *msg, size_t len) {
  Model *m = c->m;
  const int n = b->elements;
  const int ngrid = (int)ceil(b->length / GRID_STEP - 1e-9);
  const double h = b->length / ngrid;
  double *s = calloc((size_t)n + 1, sizeof *s);
  double *phi = calloc((size_t)ngrid + 1, sizeof *phi), *psi = calloc((size_t)ngrid + 1, sizeof *psi);
  double *phi_free = calloc((size_t)ngrid + 1, sizeof *phi_free), *phi_d = calloc((size_t)ngrid + 1, sizeof *phi_d);
  unsigned char *fixed = calloc((size_t)ngrid + 1, 1), *restrained = calloc((size_t)n + 1, 1);
  BeamElement *elem = &m->elem[b->first_elem], *before = malloc((size_t)n * sizeof *before + 1);
  int rc = s && phi && psi && phi_free && phi_d && fixed && restrained && before ? 0 : -1;
  if (rc) snprintf(msg, len, "out of memory");
  if (rc == 0) {
    node_positions(b, s);
    b->warping_welds = 0;
    for (int i = 0; i <= n; i++) {
      const int r = node_restrained(m, b, i);
      m->body[b->first_body + i].warping_free = !r;
      b->warping_welds += r && i > 0 && i < n;
      restrained[i] = (unsigned char)r;
      if (r) fixed[(int)floor(s[i] / h + 0.5)] = 1; /* the nearest grid node, within h/2 */
    }
  }
  /* solved before in this process for the same bytes (a study's other tests): the same result */
  const int remembered = rc == 0 && warping_memo_get(b, elem, restrained);
  if (rc == 0 && !remembered) memcpy(before, elem, (size_t)n * sizeof *before);
  if (remembered) rc = 1; /* skip the solve; 0 again below */
  /* the twist under an end torque, and with the taper the warping and twist under axial forces
   * and bending moments (taper_coupling) */
  const int coupled = b->warping_taper;
  Relief relief = {.n = ngrid, .h = h, .phi_t = phi, .psi_t = psi, .phi_d = coupled && b->distortion ? phi_d : NULL};
  Warping *wg = rc == 0 ? warping_grid(b, ngrid, h, msg, len) : NULL;
  if (rc == 0) rc = !wg ? -1 : coupled ? relief_solve(b, &relief, fixed, wg, msg, len)
                                       : twist_rate(b, ngrid, h, fixed, wg, phi, psi, msg, len);
  free(wg);
  if (rc == 0) rc = twist_rate(b, ngrid, h, NULL, NULL, phi_free, NULL, msg, len);
  if (rc == 0 && !relief.phi_d) memcpy(phi_d, phi, ((size_t)ngrid + 1) * sizeof *phi_d);
  if (rc == 0) {
    b->torsion_Nm_rad = 1.0 / integrate(phi_d, ngrid, h, 0.0, b->length);
    b->torsion_free_Nm_rad = 1.0 / integrate(phi_free, ngrid, h, 0.0, b->length);
  }
  for (int e = 0; rc == 0 && e < n; e++) {
    BeamElement *el = &m->elem[b->first_elem + e];
    const double L = s[e + 1] - s[e];
    ProfileProps pp;
    if ((rc = props_at(b, 0.5 * (s[e] + s[e + 1]), &pp, msg, len))) break;
    const double q = M_PI / 2; /* the principal axes, as expand() turned the element */
    const double turn = pp.alpha - q * floor(pp.alpha / q + 0.5);
    const double ct = cos(turn), st = sin(turn);
    const double Iy = pp.Iyy * ct * ct + pp.Izz * st * st - pp.Iyz * 2 * st * ct;
    const double Iz = pp.Iyy * st * st + pp.Izz * ct * ct + pp.Iyz * 2 * st * ct;
    const double twist = integrate(phi, ngrid, h, s[e], s[e + 1]); /* rad per N m of end torque */
    el->k[3] = 1.0 / integrate(phi_d, ngrid, h, s[e], s[e + 1]);     /* GJ_e / L = L / twist / L */
    /* at the mid-station, as the static model's grid */
    Warping w;
    if ((rc = warping_at(b, 0.5 * (s[e] + s[e + 1]), &w, msg, len))) break;
    el->warping_GJ = w.gj;
    el->warping_ECw = w.ecw;
    el->warping_GKw = w.gkw;
    el->warping_rhoCw = b->density * pp.Cw;
    el->warping_EHg = w.ehg;
    el->warping_EHf = w.ehf;
    el->warping_EDgg = w.edgg;
    el->warping_EDgf = w.edgf;
    el->warping_EDff = w.edff;
    /* the parts of the taper strain -psi g + phi f in 1, y', z' (element axes: y' = ct y
     * + st z): a + b y' + c z' adds L a to the axial row, L c to the rotation about y
     * (strain z' theta_y') and -L b to the rotation about z (strain -y' theta_z') */
    const double my = ct * w.mg[1] + st * w.mg[2], mz = -st * w.mg[1] + ct * w.mg[2];
    const double fy = ct * w.mf[1] + st * w.mf[2], fz = -st * w.mf[1] + ct * w.mf[2];
    const double tiny = 1e-12 * (Iy + Iz); /* a straight section has no bending one way */
    el->warping_rows_psi[0] = -L * w.mg[0] / pp.A;
    el->warping_rows_phi[0] = L * w.mf[0] / pp.A;
    el->warping_rows_psi[1] = Iy > tiny ? -L * mz / Iy : 0.0;
    el->warping_rows_phi[1] = Iy > tiny ? L * fz / Iy : 0.0;
    el->warping_rows_psi[2] = Iz > tiny ? L * my / Iz : 0.0;
    el->warping_rows_phi[2] = Iz > tiny ? -L * fy / Iz : 0.0;
    /* The time-domain rows have no warping coordinate: there the twist carries those parts
     * (BeamElement twist_coupling). Under an end torque the static model gives the element
     * the twist theta = int_e phi ds and the mean warping psi_m = int_e psi ds / L, which
     * offset the rows by rows_psi psi_m + rows_phi theta / L = a theta: the element
     * extends and bends by -a theta where that is free, as the modal model's element does
     * with the same psi_m and phi, and it is resisted where it is not (the trailing arms of
     * a CTBA restrain the beam's lateral bending). Zero for a uniform section (mg = mf = 0). */
    const double psi_per_twist = integrate(psi, ngrid, h, s[e], s[e + 1]) / (L * twist);
    for (int j = 0; j < 3; j++)
      el->twist_coupling[j] = el->warping_rows_psi[j] * psi_per_twist + el->warping_rows_phi[j] / L;
    if (coupled) taper_coupling(&relief, el, ct, st, s[e], s[e + 1]);
  }
  if (remembered) rc = 0;
  else if (rc == 0) warping_memo_put(b, before, elem, restrained);
  relief_free(&relief);
  free(s);
  free(phi);
  free(psi);
  free(phi_free);
  free(phi_d);
  free(fixed);
  free(restrained);
  free(before);
  return rc;
}

int compile_torsion_beam_warping(Compiler *c, const SpecNode *model) {
  for (int i = 0; i < c->m->nbeam; i++) {
    ModelBeam *b = &c->m->beam[i];
    char msg[256];
    if (b->thin_walled && beam_warping(c, b, msg, sizeof msg))
      return spec_fail(c->err, c->spec, model, "torsion beam %s: %s", b->name, msg);
  }
  return 0;
}

const char *model_warping_text(const ModelBeam *b, char *buf, size_t len) {
  static const char *const word[2] = {"free", "restrained"};
  if (b->warping_end[0] == b->warping_end[1])
    snprintf(buf, len, "%s at both ends", word[b->warping_end[0]]);
  else
    snprintf(buf, len, "%s at the start, %s at the end", word[b->warping_end[0]], word[b->warping_end[1]]);
  const size_t n = strlen(buf);
  if (b->warping_welds && n < len)
    snprintf(buf + n, len - n, ", restrained at %d welded or clamped interior node%s", b->warping_welds,
             b->warping_welds > 1 ? "s" : "");
  return buf;
}

/* `warping: restrained|free` (both ends) or `warping: {start: .., end: ..}` (each restrained
 * unless given). */
static int compile_warping(Compiler *c, const SpecNode *item, ModelBeam *b) {
  static const char *const keys[] = {"start", "end", NULL};
  static const char *const warpings[] = {"restrained", "free", NULL};
  const SpecNode *w = spec_get(item, "warping");
  b->warping_end[0] = b->warping_end[1] = 1;
  if (!w) return 0;
  if (w->kind == SPEC_SCALAR) {
    int v = 0;
    if (spec_enum(c->spec, item, "warping", 1, warpings, &v, c->err) < 0) return -1;
    b->warping_end[0] = b->warping_end[1] = v == 0;
    return 0;
  }
  if (w->kind != SPEC_MAP)
    return spec_fail(c->err, c->spec, w, "expected restrained, free or {start: restrained|free, end: restrained|free}");
  if (spec_check_keys(c->spec, w, "warping", keys, c->err)) return -1;
  for (int e = 0; e < 2; e++) {
    int v = 0;
    if (spec_enum(c->spec, w, keys[e], 0, warpings, &v, c->err) < 0) return -1;
    b->warping_end[e] = v == 0;
  }
  return 0;
}

int compile_torsion_beam(Compiler *c, const SpecNode *item, const double *ends, ModelBeam *b) {
  static const char *const keys[] = {"name", "from", "to", "z_axis", "material", "theory", "damping",
                                     "warping", "warping_shear", "warping_taper", "shear_centre_offset",
                                     "free_edge_correction", "large_twist", "distortion", "regions", NULL};
  static const char *const placed_keys[] = {"z_axis", "material", "theory", "damping", "warping",
                                            "warping_shear", "warping_taper", "shear_centre_offset",
                                            "free_edge_correction", "large_twist", "distortion", "regions", NULL};
  if (spec_check_keys(c->spec, item, "torsion beam", ends ? placed_keys : keys, c->err)) return -1;
  double beta;
  b->shear_centre_offset = 1;
  b->warping_shear = 1;
  b->warping_taper = 1;
  b->large_twist = 1;
  b->distortion = 0; /* off until the mode's size and its couplings are right: src/README.md */
  b->free_edge_J = 1; /* by measurement against the shells: src/README.md */
  if (compile_beam_common(c, item, ends, b, &beta) || compile_warping(c, item, b) ||
      spec_bool(c->spec, item, "warping_shear", 0, &b->warping_shear, c->err) < 0 ||
      spec_bool(c->spec, item, "warping_taper", 0, &b->warping_taper, c->err) < 0 ||
      spec_bool(c->spec, item, "shear_centre_offset", 0, &b->shear_centre_offset, c->err) < 0 ||
      spec_bool(c->spec, item, "free_edge_correction", 0, &b->free_edge_J, c->err) < 0 ||
      spec_bool(c->spec, item, "large_twist", 0, &b->large_twist, c->err) < 0 ||
      spec_bool(c->spec, item, "distortion", 0, &b->distortion, c->err) < 0 ||
      compile_regions(c, item, b))
    return -1;
  b->thin_walled = 1;
  b->warping_restrained = b->warping_end[0] && b->warping_end[1];
  return expand(c, item, b, beta);
}

int compile_torsion_beams(Compiler *c, const SpecNode *model) {
  const SpecNode *list = compile_seq(c, model, "torsion_beams", 0);
  if (!list) return spec_get(model, "torsion_beams") ? -1 : 0;
  if (c->m->nprofile == 0) return spec_fail(c->err, c->spec, list, "torsion beams need 'profiles'");
  for (int i = 0; i < list->n; i++) {
    ModelBeam *b = compile_push_beam(c);
    const char *name;
    if (compile_name(c, list->items[i], list, i, &name)) return -1;
    for (int j = 0; j < c->m->nbeam - 1; j++)
      if (strcmp(c->m->beam[j].name, name) == 0)
        return compile_fail_at(c, list->items[i], "name", "a beam of this name exists already");
    snprintf(b->name, sizeof b->name, "%s", name);
    if (compile_torsion_beam(c, list->items[i], NULL, b)) return -1;
  }
  return 0;
}
