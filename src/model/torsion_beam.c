/* torsion_beam.c: the torsion beam template. A `torsion_beams:` item (a pressed thin-walled
 * profile whose shape changes along the beam) expands into node bodies and Timoshenko
 * elements, like the paper's Section 2.2: regions of profiles (constant, or a transition
 * interpolated between stations), each region split into its own number of elements, each
 * element with the section of its mid-station:
 *  - its frame turned to the section's principal axes;
 *  - the axial row on the centroid line, the shear rows on the shear-centre line;
 *  - the torsion stiffness of restrained torsion: the ends are welded, so warping is
 *    restrained there. Along the beam, under an end torque T, the warping amplitude psi and
 *    the twist rate phi = theta' solve (Vlasov, with the shear deformation of the warping
 *    torsion, G Kw, see profile.h)
 *        GJ phi + G Kw (phi - psi) = T,   (E Cw psi')' + G Kw (phi - psi) = 0,
 *        psi(0) = psi(L) = 0,
 *    by finite volumes on a 1 mm grid (G Kw -> infinity is Vlasov's GJ phi - (E Cw phi')' = T);
 *    element e then gets GJ_e = T L_e / (integral of phi over e), which gives the exact twist
 *    of every element for end torques. With `warping: free` (Cw = 0) that is the harmonic
 *    mean of GJ over the element. This is an equivalent stiffness, exact for the static
 *    end-torque case; within an element the warping stiffness of a mode shape is not
 *    modelled. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/compile.h"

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

static int props_at(const ModelBeam *b, double s, ProfileProps *pp, char *msg, size_t len) {
  Profile p;
  model_profile_at(b, s, &p);
  return profile_props(&p, pp, msg, len);
}

/* Twist rate per unit end torque on the grid s_i = i h, i = 0..n (see the top of the file):
 * finite volumes for the warping amplitude psi,
 *   w_i c_i GJ_i psi_i - (F_{i+1/2} - F_{i-1/2}) = w_i c_i,   F_{i+1/2} = E Cw_{i+1/2} (psi_{i+1} - psi_i) / h,
 * c = G Kw / (GJ + G Kw), w_i the node's share of the grid, psi = 0 at welded ends; then
 * phi = (1 + G Kw psi) / (GJ + G Kw). */
static int twist_rate(const ModelBeam *b, int n, double h, double *phi, char *msg, size_t len) {
  double *gj = calloc((size_t)n + 1, sizeof *gj), *ecw = calloc((size_t)n + 1, sizeof *ecw);
  double *gkw = calloc((size_t)n + 1, sizeof *gkw), *lo = calloc((size_t)n + 1, sizeof *lo);
  double *di = calloc((size_t)n + 1, sizeof *di), *up = calloc((size_t)n + 1, sizeof *up);
  double *rhs = calloc((size_t)n + 1, sizeof *rhs);
  int rc = 0;
  for (int i = 0; i <= n && rc == 0; i++) {
    ProfileProps pp;
    rc = props_at(b, i * h, &pp, msg, len);
    gj[i] = b->G * pp.J;
    ecw[i] = b->warping_restrained ? b->E * pp.Cw : 0.0;
    gkw[i] = warping_shear_stiffness(b, &pp);
  }
  for (int i = 0; rc == 0 && i <= n; i++) {
    const double w = (i == 0 || i == n) ? 0.5 * h : h, c = gkw[i] / (gj[i] + gkw[i]);
    di[i] = w * c * gj[i];
    rhs[i] = w * c;
    if (i > 0) {
      lo[i] = -0.5 * (ecw[i - 1] + ecw[i]) / h;
      di[i] -= lo[i];
    }
    if (i < n) {
      up[i] = -0.5 * (ecw[i] + ecw[i + 1]) / h;
      di[i] -= up[i];
    }
  }
  if (rc == 0 && b->warping_restrained) { /* psi = 0 at the welded ends */
    di[0] = di[n] = 1.0;
    up[0] = lo[n] = 0.0;
    rhs[0] = rhs[n] = 0.0;
  }
  if (rc == 0) {
    for (int i = 1; i <= n; i++) { /* Thomas algorithm */
      const double m = lo[i] / di[i - 1];
      di[i] -= m * up[i - 1];
      rhs[i] -= m * rhs[i - 1];
    }
    double psi = rhs[n] / di[n];
    phi[n] = (1.0 + gkw[n] * psi) / (gj[n] + gkw[n]);
    for (int i = n - 1; i >= 0; i--) {
      const double next = psi;
      psi = (rhs[i] - up[i] * next) / di[i];
      phi[i] = (1.0 + gkw[i] * psi) / (gj[i] + gkw[i]);
    }
  }
  free(gj);
  free(ecw);
  free(gkw);
  free(lo);
  free(di);
  free(up);
  free(rhs);
  return rc;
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

static int expand(Compiler *c, const SpecNode *item, ModelBeam *b, double beta) {
  int n = 0;
  for (int r = 0; r < b->nregion; r++) n += b->region[r].elements;
  double *s = calloc((size_t)n + 1, sizeof *s);
  int k = 0;
  for (int r = 0; r < b->nregion; r++)
    for (int i = 0; i < b->region[r].elements; i++, k++)
      s[k] = b->region[r].s0 + (b->region[r].s1 - b->region[r].s0) * i / b->region[r].elements;
  s[n] = b->length;
  compile_beam_nodes(c, b, n, s);

  const int ngrid = (int)ceil(b->length / GRID_STEP);
  const double h = b->length / ngrid;
  double *phi = calloc((size_t)ngrid + 1, sizeof *phi);
  char msg[256];
  int rc = twist_rate(b, ngrid, h, phi, msg, sizeof msg);
  const int warping = b->warping_restrained;
  b->warping_restrained = 0;
  double *phi_free = calloc((size_t)ngrid + 1, sizeof *phi_free);
  if (rc == 0) rc = twist_rate(b, ngrid, h, phi_free, msg, sizeof msg);
  b->warping_restrained = warping;
  if (rc == 0) {
    b->torsion_Nm_rad = 1.0 / integrate(phi, ngrid, h, 0.0, b->length);
    b->torsion_free_Nm_rad = 1.0 / integrate(phi_free, ngrid, h, 0.0, b->length);
  }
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
    BeamProps bp = {b->E * pp.A, b->G * pp.J, b->E * Iy, b->E * Iz, ky * b->G * pp.A, kz * b->G * pp.A, b->theory_eb};
    bp.GJ = L / integrate(phi, ngrid, h, s[e], s[e + 1]);
    BeamElement *el = compile_push_element(c);
    beam_init(el, &bp, L);
    if (b->warping_restrained) {
      el->warping_GJ = b->G * pp.J;
      el->warping_ECw = b->E * pp.Cw;
      el->warping_GKw = warping_shear_stiffness(b, &pp);
      el->warping_rhoCw = b->density * pp.Cw;
    }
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
  }
  if (rc == 0) centre_nodes(c, b);
  free(s);
  free(phi);
  free(phi_free);
  if (rc) return spec_fail(c->err, c->spec, item, "bad section along the beam: %s", msg);
  return 0;
}

int compile_torsion_beam(Compiler *c, const SpecNode *item, const double *ends, ModelBeam *b) {
  static const char *const keys[] = {"name", "from", "to", "z_axis", "material", "theory", "damping",
                                     "warping", "warping_shear", "shear_centre_offset", "regions", NULL};
  static const char *const placed_keys[] = {"z_axis", "material", "theory", "damping", "warping",
                                            "warping_shear", "shear_centre_offset", "regions", NULL};
  static const char *const warpings[] = {"restrained", "free", NULL};
  if (spec_check_keys(c->spec, item, "torsion beam", ends ? placed_keys : keys, c->err)) return -1;
  int warping = 0;
  double beta;
  b->shear_centre_offset = 1;
  b->warping_shear = 1;
  if (compile_beam_common(c, item, ends, b, &beta) ||
      spec_enum(c->spec, item, "warping", 0, warpings, &warping, c->err) < 0 ||
      spec_bool(c->spec, item, "warping_shear", 0, &b->warping_shear, c->err) < 0 ||
      spec_bool(c->spec, item, "shear_centre_offset", 0, &b->shear_centre_offset, c->err) < 0 ||
      compile_regions(c, item, b))
    return -1;
  b->thin_walled = 1;
  b->warping_restrained = warping == 0;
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
