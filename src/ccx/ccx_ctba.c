/* ccx_ctba.c: the whole CTBA as a CalculiX (ccx 2.20) deck (see ccx_ctba.h), written from
 * plain geometry, and its .dat read back step by step.
 *
 * The recipes are the ones checked against hand models for ccx 2.20 (they avoid silent
 * failures):
 *   - a beam node inside a *RIGID BODY is tied in translation only, so the beam hub enters
 *     the arm's rigid body through a "hub cross": three stiff B31 beams from the hub to three
 *     plain member nodes, out of the end-section plane (one along the beam axis, outwards);
 *   - SPRING1/SPRING2 on rotational dofs of a beam node add no stiffness, so the bush's
 *     rotational springs act on the ROT NODE of the rigid body, whose "translations" are the
 *     rotation vector (ccx's rigid-body MPC turns them into the rotation by Rodrigues'
 *     formula); SPRING2 keeps the fixed direction of its *ORIENTATION, which matches a bush
 *     frame carried by the ground;
 *   - a nonzero *BOUNDARY on a node that SPRING2 elements reach (also through a rigid body)
 *     freezes it in a linear step, so the wheel centre is driven through a stiff T3D2 truss
 *     (no lateral stiffness in a linear step, compliance F / 1e12 m);
 *   - SPRINGA recovers its force with the deformed geometry even in a linear step, so the
 *     coil spring is a SPRING2 along its axis (exactly linear);
 *   - *SPRING constants are always written with a decimal point (%.10g of a whole number
 *     would be an *ERROR); one linear step per travel value, totals per step.
 * Why this deck is linear: with *STEP, NLGEOM the same recipes do not converge in ccx 2.20.
 * The residual stays at the rigid bodies' REF nodes (1e7 N after the first iteration, then
 * oscillating) whenever a beam node (the hub, or the cross's ends) is a member of a rigid
 * body, whatever the cross's stiffness (E x 1 .. 1e4) or element (B31, B32), and with the
 * actuator as a T3D2 truss (which ccx expands into a brick) even without the beam. Tying the
 * cross's ends to plain member nodes by stiff SPRING2 triples and driving the wheel centre
 * through a long SPRINGA made the design position converge (10 iterations), but the next
 * travel step of 35 mm still failed with "too many cutbacks" at the spiders. What converges
 * is the separate NLGEOM deck below, which has no beam element and no rigid body at all:
 * whatever a beam node touches in ccx 2.20 NLGEOM (its "knot", with shells or beams) threw
 * residuals of 1e5 .. 1e7 N after the first iteration of every travel increment (stiff B31
 * arms with the B32 spiders: each 7.8 mm travel step cut back to 5e-4 of its length, even
 * with the arms at 1 x E and the spokes at 100 x E), and *RIGID BODY on the shell's end
 * nodes stalled in the preload step ("too many cutbacks").
 *
 * Node and element ids continue after the shell beam's, in a fixed order, and every number
 * is printed with %.10g, so one job always gives the same bytes. */
#include "ccx/ccx_ctba.h"

#include "util/vec.h"

#include <errno.h>
#include <math.h>
#include <string.h>

#define CROSS_ARM 0.05 /* m, length of a hub-cross arm */
#define CROSS_SIDE 0.01 /* m, side of its square section */

static double nz(double v) { return v == 0.0 ? 0.0 : v; }

/* %.10g that always has a decimal point or an exponent (ccx reads "500" in *SPRING as no data). */
static void num(FILE *f, double v) {
  char buf[64];
  snprintf(buf, sizeof buf, "%.10g", nz(v));
  char *e = strpbrk(buf, "eE");
  if (strchr(buf, '.') || strpbrk(buf, "nN")) fputs(buf, f);
  else if (e) fprintf(f, "%.*s.%s", (int)(e - buf), buf, e); /* ccx reads "1e+12" as no data: "1.e+12" */
  else fprintf(f, "%s.", buf);
}

static void node(FILE *f, int id, const double x[3]) {
  fprintf(f, "%d, %.10g, %.10g, %.10g\n", id, nz(x[0]), nz(x[1]), nz(x[2]));
}

static int check_side(const CcxCtbaSide *s, int k, char *err, size_t errlen) {
  const char *tag = k ? "right" : "left";
  if (!v3_finite(s->pivot) || !v3_finite(s->wheel_centre) || !v3_finite(s->seat) || !v3_finite(s->spring_top)) {
    snprintf(err, errlen, "ccx_ctba: %s side: hardpoints must be finite", tag);
    return -1;
  }
  double d[3];
  for (int i = 0; i < 3; i++) d[i] = s->seat[i] - s->spring_top[i];
  if (!(v3_norm(d) > 1e-6)) {
    snprintf(err, errlen, "ccx_ctba: %s side: the spring has zero length", tag);
    return -1;
  }
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++) {
      const double e = v3_dot(s->bush_axes[a], s->bush_axes[b]) - (a == b);
      if (!(fabs(e) < 1e-6)) {
        snprintf(err, errlen, "ccx_ctba: %s side: the bush axes are not orthonormal", tag);
        return -1;
      }
    }
  for (int i = 0; i < 6; i++)
    if (!(s->bush_k[i] >= 0.0) || !isfinite(s->bush_k[i])) {
      snprintf(err, errlen, "ccx_ctba: %s side: bush stiffness %d is %g (must be finite and >= 0)", tag, i,
               s->bush_k[i]);
      return -1;
    }
  if (!(s->support_k >= 0.0) || !isfinite(s->support_k)) {
    snprintf(err, errlen, "ccx_ctba: %s side: the support stiffness must be finite and >= 0, is %g N/m", tag, s->support_k);
    return -1;
  }
  if (!(s->spring_k > 0.0) || !isfinite(s->spring_k)) {
    snprintf(err, errlen, "ccx_ctba: %s side: the spring stiffness must be > 0, is %g N/m", tag, s->spring_k);
    return -1;
  }
  return 0;
}

static int check_loads(const CcxCtbaJob *job, char *err, size_t errlen) {
  if (job->nload < 0 || job->nload > CCX_CTBA_MAX_LOADS) {
    snprintf(err, errlen, "ccx_ctba: %d loads (0..%d)", job->nload, CCX_CTBA_MAX_LOADS);
    return -1;
  }
  if (job->nload > 0 && (job->load_step < 0 || job->load_step >= job->nstep)) {
    snprintf(err, errlen, "ccx_ctba: the loads' step %d is not one of the %d steps", job->load_step + 1, job->nstep);
    return -1;
  }
  for (int i = 0; i < job->nload; i++) {
    const CcxCtbaLoad *l = &job->load[i];
    if ((l->side != 0 && l->side != 1) || !v3_finite(l->at) || !v3_finite(l->force) || !v3_finite(l->moment)) {
      snprintf(err, errlen, "ccx_ctba: load %d: its side must be 0 or 1, its point, force and moment finite", i + 1);
      return -1;
    }
  }
  return 0;
}

static int check_job(const CcxCtbaJob *job, char *err, size_t errlen) {
  if (job->nstep < 1 || job->nstep > CCX_CTBA_MAX_STEPS) {
    snprintf(err, errlen, "ccx_ctba: %d steps (1..%d)", job->nstep, CCX_CTBA_MAX_STEPS);
    return -1;
  }
  if (job->start_side != 0 && job->start_side != 1) {
    snprintf(err, errlen, "ccx_ctba: start_side must be 0 or 1");
    return -1;
  }
  if (!v3_finite(job->beam_start)) {
    snprintf(err, errlen, "ccx_ctba: the beam's start must be finite");
    return -1;
  }
  for (int k = 0; k < job->nstep; k++)
    if (!isfinite(job->travel[k][0]) || !isfinite(job->travel[k][1])) {
      snprintf(err, errlen, "ccx_ctba: the travel of step %d is not finite", k + 1);
      return -1;
    }
  if (check_loads(job, err, errlen)) return -1;
  return check_side(&job->side[0], 0, err, errlen) || check_side(&job->side[1], 1, err, errlen) ? -1 : 0;
}

/* The set NLOAD of the loads' nodes (printed every step), if there are loads. */
static void write_load_set(FILE *f, const CcxCtbaJob *job, const CcxCtbaInfo *info) {
  if (!job->nload) return;
  fprintf(f, "*NSET, NSET=NLOAD\n");
  for (int i = 0; i < job->nload; i++) fprintf(f, "%d%s", info->load_node[i], i + 1 < job->nload ? ", " : "\n");
}

/* The loads of the static-load case as *CLOAD (dead, world axes; totals, kept by the later
 * steps): each force at its point's node; the moments per side, summed, on moment_node[side]
 * (the linear deck's ROT NODE, whose dofs 1..3 take a moment; < 0: none). */
static void write_loads(FILE *f, const CcxCtbaJob *job, const int *load_node, const int moment_node[2]) {
  double M[2][3] = {{0, 0, 0}, {0, 0, 0}};
  fprintf(f, "*CLOAD\n");
  for (int i = 0; i < job->nload; i++) {
    const CcxCtbaLoad *l = &job->load[i];
    for (int c = 0; c < 3; c++) {
      if (l->force[c] != 0.0) fprintf(f, "%d, %d, %.10g\n", load_node[i], c + 1, l->force[c]);
      M[l->side][c] += l->moment[c];
    }
  }
  for (int s = 0; s < 2; s++)
    for (int c = 0; c < 3; c++)
      if (M[s][c] != 0.0 && moment_node[s] >= 0) fprintf(f, "%d, %d, %.10g\n", moment_node[s], c + 1, M[s][c]);
}

/* Node ids of one side, in the order they are numbered. */
typedef struct {
  int pivot, seat, cross[3], ref, rot, ground_t, ground_r, ground_s, driver;
  int e_cross, e_bush, e_spring, e_act; /* first element ids */
} SideIds;

static const char *const TAG[2] = {"L", "R"};

static void number_side(SideIds *id, int *next_node, int *next_elem) {
  id->pivot = (*next_node)++;
  id->seat = (*next_node)++;
  for (int i = 0; i < 3; i++) id->cross[i] = (*next_node)++;
  id->ref = (*next_node)++;
  id->rot = (*next_node)++;
  id->ground_t = (*next_node)++;
  id->ground_r = (*next_node)++;
  id->ground_s = (*next_node)++;
  id->driver = (*next_node)++;
  id->e_cross = *next_elem;
  *next_elem += 3;
  id->e_bush = *next_elem;
  *next_elem += 6;
  id->e_spring = (*next_elem)++;
  id->e_act = (*next_elem)++;
}

/* The side's parts: nodes, rigid body with the hub and its cross, bush, spring, actuator truss. */
static void write_side(FILE *f, const CcxCtbaJob *job, int k, const SideIds *id, const int *load_node, int hub,
                       const double hubx[3], double outward) {
  const CcxCtbaSide *s = &job->side[k];
  const char *t = TAG[k];
  const double *ex = job->beam.ex, *ey = job->beam.ey, *ez = job->beam.ez;
  /* the cross: along the axis outwards, and leaning outwards towards ey and towards ez */
  double arm[3][3];
  for (int i = 0; i < 3; i++) {
    arm[0][i] = outward * ex[i];
    arm[1][i] = (outward * ex[i] + ey[i]) / sqrt(2.0);
    arm[2][i] = (outward * ex[i] + ez[i]) / sqrt(2.0);
  }
  fprintf(f, "** ---------------- %s side: trailing arm, knuckle and spring seat as one rigid body\n", k ? "right" : "left");
  fprintf(f, "*NODE, NSET=NMEMBER_%s\n", t);
  node(f, id->pivot, s->pivot);
  node(f, id->seat, s->seat);
  for (int a = 0; a < 3; a++) {
    double x[3];
    for (int i = 0; i < 3; i++) x[i] = hubx[i] + CROSS_ARM * arm[a][i];
    node(f, id->cross[a], x);
  }
  for (int i = 0; i < job->nload; i++) /* the loads' points: member nodes too */
    if (job->load[i].side == k) node(f, load_node[i], job->load[i].at);
  fprintf(f, "*NODE, NSET=NREF_%s\n", t);
  node(f, id->ref, s->wheel_centre);
  fprintf(f, "*NODE, NSET=NROT_%s\n", t);
  node(f, id->rot, s->wheel_centre);
  fprintf(f, "*NODE, NSET=NGROUND_%s\n", t);
  node(f, id->ground_t, s->pivot);
  node(f, id->ground_r, s->pivot);
  node(f, id->ground_s, s->spring_top);
  fprintf(f, "*NODE, NSET=NDRV_%s\n", t);
  double drv[3];
  for (int i = 0; i < 3; i++) drv[i] = s->wheel_centre[i];
  drv[2] -= CCX_CTBA_ACTUATOR_LENGTH;
  node(f, id->driver, drv);
  fprintf(f, "*NSET, NSET=NBODY_%s\nNMEMBER_%s, %d\n", t, t, hub);
  fprintf(f, "** hub cross: the beam hub's rotation enters the rigid body through these beams\n");
  fprintf(f, "*ELEMENT, TYPE=B31, ELSET=ECROSS_%s1\n%d, %d, %d\n%d, %d, %d\n", t, id->e_cross, hub, id->cross[0],
          id->e_cross + 2, hub, id->cross[2]);
  fprintf(f, "*ELEMENT, TYPE=B31, ELSET=ECROSS_%s2\n%d, %d, %d\n", t, id->e_cross + 1, hub, id->cross[1]);
  fprintf(f, "*BEAM SECTION, ELSET=ECROSS_%s1, MATERIAL=CROSS, SECTION=RECT\n%.10g, %.10g\n%.10g, %.10g, %.10g\n", t,
          CROSS_SIDE, CROSS_SIDE, nz(ey[0]), nz(ey[1]), nz(ey[2]));
  fprintf(f, "*BEAM SECTION, ELSET=ECROSS_%s2, MATERIAL=CROSS, SECTION=RECT\n%.10g, %.10g\n%.10g, %.10g, %.10g\n", t,
          CROSS_SIDE, CROSS_SIDE, nz(ez[0]), nz(ez[1]), nz(ez[2]));
  fprintf(f, "*RIGID BODY, NSET=NBODY_%s, REF NODE=%d, ROT NODE=%d\n", t, id->ref, id->rot);

  fprintf(f, "** pivot bush: translations at the pivot node, rotations at the ROT NODE, bush axes\n");
  fprintf(f, "*ORIENTATION, NAME=OBUSH_%s, SYSTEM=RECTANGULAR\n%.10g, %.10g, %.10g, %.10g, %.10g, %.10g\n", t,
          nz(s->bush_axes[0][0]), nz(s->bush_axes[0][1]), nz(s->bush_axes[0][2]), nz(s->bush_axes[1][0]),
          nz(s->bush_axes[1][1]), nz(s->bush_axes[1][2]));
  for (int d = 0; d < 6; d++) {
    if (!(s->bush_k[d] > 0.0)) continue;
    const int a = d < 3 ? id->pivot : id->rot, b = d < 3 ? id->ground_t : id->ground_r;
    fprintf(f, "*ELEMENT, TYPE=SPRING2, ELSET=EBUSH_%s%d\n%d, %d, %d\n", t, d + 1, id->e_bush + d, a, b);
    fprintf(f, "*SPRING, ELSET=EBUSH_%s%d, ORIENTATION=OBUSH_%s\n%d, %d\n", t, d + 1, t, d % 3 + 1, d % 3 + 1);
    num(f, s->bush_k[d]);
    fputc('\n', f);
  }
  double ax[3], b[3] = {1, 0, 0};
  for (int i = 0; i < 3; i++) ax[i] = s->spring_top[i] - s->seat[i];
  if (fabs(ax[0]) > 0.9 * v3_norm(ax)) b[0] = 0, b[1] = 1; /* any b off the axis */
  fprintf(f, "** coil spring: SPRING2 along its design axis, its stiffness at the design length\n");
  fprintf(f, "*ORIENTATION, NAME=OSPRING_%s, SYSTEM=RECTANGULAR\n%.10g, %.10g, %.10g, %.10g, %.10g, %.10g\n", t,
          nz(ax[0]), nz(ax[1]), nz(ax[2]), b[0], b[1], b[2]);
  fprintf(f, "*ELEMENT, TYPE=SPRING2, ELSET=ESPRING_%s\n%d, %d, %d\n", t, id->e_spring, id->seat, id->ground_s);
  fprintf(f, "*SPRING, ELSET=ESPRING_%s, ORIENTATION=OSPRING_%s\n1, 1\n", t, t);
  num(f, s->spring_k);
  fputc('\n', f);
  fprintf(f, "** actuator: a truss from the driver node %g m below the wheel centre%s\n", CCX_CTBA_ACTUATOR_LENGTH,
          s->support_k > 0.0 ? " (the tyre's vertical rate in series with the rig's actuator)" : "");
  fprintf(f, "*ELEMENT, TYPE=T3D2, ELSET=EACT_%s\n%d, %d, %d\n", t, id->e_act, id->driver, id->ref);
}

/* ---------------------------------------------------------------- the NLGEOM deck
 *
 * Recipes (checked with ccx 2.20 by hand models before they were written here):
 *   - no beam element and no *RIGID BODY: each arm (with its knuckle and spring seat) is a
 *     lattice of stiff SPRINGA trusses (line springs, exact in NLGEOM, translations only): the
 *     pivot node to the six lever nodes and the octahedron of the levers' 12 edges, then the
 *     wheel centre, the seat, the point masses and every node of the beam's end row each tied
 *     to those seven; so the end row of the shell is held in translation only (its sheet can
 *     still turn about the row, as with *RIGID BODY on shell nodes, where the spider of the
 *     linear deck also holds the rotations);
 *   - the bush: its translations are three SPRING2 from the pivot node to a fixed ground node
 *     in the bush axes (exactly the rig's law: the pivot's displacement in fixed axes); its
 *     rotations act on lever nodes at pivot +- a e_i: for the rotation about e_k (e_i x e_j =
 *     e_k) two SPRING2 along e_j on the nodes +- a e_i and two along e_i on the nodes +- a e_j,
 *     each of K_k / (4 a^2), so that the four measure the skew part of the arm's rotation (the
 *     rotation vector to second order, like the rig's bush); each is NONLINEAR with the law
 *     F(u) = K asin(u/a) / (4 a sqrt(1 - (u/a)^2)), which makes the moment exactly K theta for
 *     a rotation about one bush axis (the turn of the lever and of its force); the pairs'
 *     translational stiffness, sum over k != m of K_k / (2 a^2) along e_m, is taken off the
 *     pivot's springs;
 *   - the coil spring: a linear SPRINGA (force along the current line) from the seat to a node
 *     placed at the spring's free length along its axis, moved in step 1 to the spring's top:
 *     the preload comes out of the geometry, exactly k (free length - length);
 *   - gravity: *CLOAD of each point mass's weight at its node on the arm (dead loads, world
 *     axes) and *DLOAD GRAV on the shell (its sheet density);
 *   - the wheel centres held in z by a stiff SPRING2 (z only) from a driver node whose z is
 *     the travel (the K&C pads: free in x, y and the rotations); one *STEP, NLGEOM per travel
 *     value, each continuing from the last, with *CONTROLS that let the increments grow;
 *   - a static-load case: two steps at the design height, the loads in the second, each force
 *     on a node at its point tied to its arm's pivot and six levers, the moments as couples on
 *     the lever nodes (nl_write_couples). */
#define NL_TRUSS_K 1e10   /* N/m, each truss of the arms' lattices */
#define NL_TABLE_N 121       /* points of the lever springs' law, u/a from -0.6 to 0.6 */
#define NL_TABLE_S 0.6
#define NL_INC_FIRST "0.05, 1., 1e-05, 0.25"  /* initial, period, min, max: the preload step */
#define NL_INC_TRAVEL "0.5, 1., 1e-05, 1."   /* the travel steps */
/* I0 IR IP IC IL IG IS IA: more iterations before a cutback, growth after convergence in < 8 */
#define NL_CONTROLS "*CONTROLS, PARAMETERS=TIME INCREMENTATION\n8, 10, 9, 30, 10, 8, , 10"
#define NL_SAME 1e-9         /* m: a mass this close to a node of the arm is put on it */

typedef struct {
  int pivot, ref, seat, lever[6], mass[CCX_CTBA_MAX_MASSES], ground_b, ground_s, driver;
  unsigned char mass_new[CCX_CTBA_MAX_MASSES]; /* mass i has a node of its own (first at its place) */
  int e_arm, narm, e_bush, nbush, e_spring, e_act;
} NlIds;

/* the bush's lever springs: which exist (rotation k with K_k > 0) */
static int nl_rot_on(const CcxCtbaSide *s, int k) { return s->bush_k[3 + k] > 0.0; }

/* The pivot spring along e_m after the lever pairs' share is taken off. */
static double nl_pivot_k(const CcxCtbaSide *s, int m, double a) {
  double k = s->bush_k[m];
  for (int r = 0; r < 3; r++)
    if (r != m) k -= s->bush_k[3 + r] / (2.0 * a * a);
  return k;
}

static int nl_check_side(const CcxCtbaSide *s, int k, double a, char *err, size_t errlen) {
  const char *tag = k ? "right" : "left";
  if (!(s->spring_free_length > 0.0) || !isfinite(s->spring_free_length)) {
    snprintf(err, errlen, "ccx_ctba: %s side: the spring's free length must be > 0, is %g m", tag,
             s->spring_free_length);
    return -1;
  }
  for (int m = 0; m < 3; m++)
    if (!(nl_pivot_k(s, m, a) > 0.5 * s->bush_k[m])) {
      snprintf(err, errlen,
               "ccx_ctba: %s side: the NLGEOM deck needs the bush's translational stiffness %d (%g N/m) to exceed "
               "twice its lever share (%g N/m)",
               tag, m, s->bush_k[m], 2.0 * (s->bush_k[m] - nl_pivot_k(s, m, a)));
      return -1;
    }
  if (s->nmass < 0 || s->nmass > CCX_CTBA_MAX_MASSES) {
    snprintf(err, errlen, "ccx_ctba: %s side: %d point masses (0..%d)", tag, s->nmass, CCX_CTBA_MAX_MASSES);
    return -1;
  }
  for (int i = 0; i < s->nmass; i++)
    if (!v3_finite(s->mass_at[i]) || !(s->mass[i] >= 0.0) || !isfinite(s->mass[i])) {
      snprintf(err, errlen, "ccx_ctba: %s side: point mass %d must be finite and >= 0", tag, i);
      return -1;
    }
  return 0;
}

static void nl_number_side(const CcxCtbaSide *s, int nend, NlIds *id, int *next_node, int *next_elem) {
  memset(id, 0, sizeof *id);
  id->pivot = (*next_node)++;
  id->ref = (*next_node)++;
  id->seat = (*next_node)++;
  for (int i = 0; i < 6; i++) id->lever[i] = (*next_node)++;
  int nfresh = 0;
  for (int i = 0; i < s->nmass; i++) {
    const double *x = s->mass_at[i];
    if (v3_dist(x, s->wheel_centre) <= NL_SAME) id->mass[i] = id->ref;
    else if (v3_dist(x, s->seat) <= NL_SAME) id->mass[i] = id->seat;
    else if (v3_dist(x, s->pivot) <= NL_SAME) id->mass[i] = id->pivot;
    else {
      id->mass[i] = -1;
      for (int j = 0; j < i; j++)
        if (v3_dist(x, s->mass_at[j]) <= NL_SAME) id->mass[i] = id->mass[j];
      if (id->mass[i] < 0) id->mass[i] = (*next_node)++, id->mass_new[i] = 1, nfresh++;
    }
  }
  id->ground_b = (*next_node)++;
  id->ground_s = (*next_node)++;
  id->driver = (*next_node)++;
  id->e_arm = *next_elem;
  id->narm = 6 + 12 + 7 * (2 + nfresh + nend); /* the octahedron, then 7 trusses per tied node */
  *next_elem += id->narm;
  id->e_bush = *next_elem;
  id->nbush = 3;
  for (int r = 0; r < 3; r++) id->nbush += nl_rot_on(s, r) ? 4 : 0;
  *next_elem += id->nbush;
  id->e_spring = (*next_elem)++;
  id->e_act = (*next_elem)++;
}

/* the spring's node at its free length along the axis, from the seat */
static void nl_free_top(const CcxCtbaSide *s, double x[3]) {
  double d[3];
  v3_sub(d, s->spring_top, s->seat);
  v3_copy(x, s->seat);
  v3_axpy(x, s->spring_free_length / v3_norm(d), d);
}

static void nl_write_side(FILE *f, const CcxCtbaJob *job, int k, const NlIds *id, int nend, const int *end,
                          CcxCtbaInfo *info) {
  const CcxCtbaSide *s = &job->side[k];
  const char *t = TAG[k];
  const double a = CCX_CTBA_LEVER;
  fprintf(f, "** ---------------- %s side: trailing arm, knuckle and spring seat as a lattice of stiff trusses\n",
          k ? "right" : "left");
  fprintf(f, "*NODE, NSET=NARM_%s\n", t);
  node(f, id->pivot, s->pivot);
  node(f, id->ref, s->wheel_centre);
  node(f, id->seat, s->seat);
  double lx[6][3];
  for (int i = 0; i < 6; i++) {
    for (int c = 0; c < 3; c++) lx[i][c] = s->pivot[c] + (i % 2 ? -a : a) * s->bush_axes[i / 2][c];
    node(f, id->lever[i], lx[i]);
  }
  for (int i = 0; i < s->nmass; i++)
    if (id->mass_new[i]) node(f, id->mass[i], s->mass_at[i]);
  fprintf(f, "*NODE, NSET=NGROUND_%s\n", t);
  node(f, id->ground_b, s->pivot);
  double top0[3];
  nl_free_top(s, top0);
  node(f, id->ground_s, top0);
  fprintf(f, "*NODE, NSET=NDRV_%s\n", t);
  node(f, id->driver, s->wheel_centre);
  /* the lattice: the pivot to the six levers and the octahedron's 12 edges (rigid), then every
   * other node of the arm (wheel centre, seat, masses, the beam's end row) to all seven */
  fprintf(f, "*ELEMENT, TYPE=SPRINGA, ELSET=ETRUSS_%s\n", t);
  int e = id->e_arm;
  for (int i = 0; i < 6; i++) fprintf(f, "%d, %d, %d\n", e++, id->pivot, id->lever[i]);
  for (int i = 0; i < 6; i++)
    for (int j = i + 1; j < 6; j++)
      if (i / 2 != j / 2) fprintf(f, "%d, %d, %d\n", e++, id->lever[i], id->lever[j]);
  const int ntie = 2 + nend;
  for (int n = 0; n < ntie + s->nmass; n++) {
    int tied;
    if (n == 0) tied = id->ref;
    else if (n == 1) tied = id->seat;
    else if (n < ntie) tied = end[n - 2];
    else if (id->mass_new[n - ntie]) tied = id->mass[n - ntie];
    else continue;
    fprintf(f, "%d, %d, %d\n", e++, tied, id->pivot);
    for (int i = 0; i < 6; i++) fprintf(f, "%d, %d, %d\n", e++, tied, id->lever[i]);
  }
  fprintf(f, "*SPRING, ELSET=ETRUSS_%s\n\n", t);
  num(f, NL_TRUSS_K);
  fputc('\n', f);

  fprintf(f, "** pivot bush: translations at the pivot node, rotations on the lever nodes (a = %g m), bush axes\n", a);
  fprintf(f, "*ORIENTATION, NAME=OBUSH_%s, SYSTEM=RECTANGULAR\n%.10g, %.10g, %.10g, %.10g, %.10g, %.10g\n", t,
          nz(s->bush_axes[0][0]), nz(s->bush_axes[0][1]), nz(s->bush_axes[0][2]), nz(s->bush_axes[1][0]),
          nz(s->bush_axes[1][1]), nz(s->bush_axes[1][2]));
  e = id->e_bush;
  for (int m = 0; m < 3; m++, e++) {
    fprintf(f, "*ELEMENT, TYPE=SPRING2, ELSET=EBUSH_%sT%d\n%d, %d, %d\n", t, m + 1, e, id->pivot, id->ground_b);
    fprintf(f, "*SPRING, ELSET=EBUSH_%sT%d, ORIENTATION=OBUSH_%s\n%d, %d\n", t, m + 1, t, m + 1, m + 1);
    num(f, nl_pivot_k(s, m, a));
    fputc('\n', f);
  }
  for (int r = 0; r < 3; r++) {
    if (!nl_rot_on(s, r)) continue;
    const int i = (r + 1) % 3, j = (r + 2) % 3;
    /* levers +- a e_i with springs along e_j, levers +- a e_j with springs along e_i */
    const int lev[4] = {id->lever[2 * i], id->lever[2 * i + 1], id->lever[2 * j], id->lever[2 * j + 1]};
    const int dof[4] = {j + 1, j + 1, i + 1, i + 1};
    fprintf(f, "*ELEMENT, TYPE=SPRING2, ELSET=EBUSH_%sR%d_%d\n", t, r + 1, j + 1);
    for (int q = 0; q < 2; q++) fprintf(f, "%d, %d, %d\n", e + q, lev[q], id->ground_b);
    fprintf(f, "*ELEMENT, TYPE=SPRING2, ELSET=EBUSH_%sR%d_%d\n", t, r + 1, i + 1);
    for (int q = 2; q < 4; q++) fprintf(f, "%d, %d, %d\n", e + q, lev[q], id->ground_b);
    e += 4;
    for (int q = 0; q < 4; q += 2) {
      fprintf(f, "*SPRING, ELSET=EBUSH_%sR%d_%d, ORIENTATION=OBUSH_%s, NONLINEAR\n%d, %d\n", t, r + 1, dof[q], t,
              dof[q], dof[q]);
      const double K = s->bush_k[3 + r];
      for (int n = 0; n < NL_TABLE_N; n++) {
        const double x = NL_TABLE_S * (2.0 * n / (NL_TABLE_N - 1) - 1.0);
        num(f, K * asin(x) / (4.0 * a * sqrt(1.0 - x * x)));
        fputs(", ", f);
        num(f, a * x);
        fputc('\n', f);
      }
    }
  }
  fprintf(f, "** coil spring: SPRINGA from the seat to its free length along the axis (moved to the top in step 1)\n");
  fprintf(f, "*ELEMENT, TYPE=SPRINGA, ELSET=ESPRING_%s\n%d, %d, %d\n", t, id->e_spring, id->seat, id->ground_s);
  fprintf(f, "*SPRING, ELSET=ESPRING_%s\n\n", t);
  num(f, s->spring_k);
  fputc('\n', f);
  fprintf(f, "** actuator: a SPRING2 in world z from a driver node at the wheel centre (held in x, y; its z is the\n"
             "** travel) to the wheel centre, which is free in x, y\n");
  fprintf(f, "*ELEMENT, TYPE=SPRING2, ELSET=EACT_%s\n%d, %d, %d\n*SPRING, ELSET=EACT_%s\n3, 3\n", t, id->e_act, id->ref,
          id->driver, t);
  num(f, CCX_CTBA_ACTUATOR_K);
  fputc('\n', f);
  info->ref[k] = id->ref;
  info->driver[k] = id->driver;
  info->pivot[k] = id->pivot;
  info->bush_ground[k] = id->ground_b;
  info->spring_ground[k] = id->ground_s;
  for (int i = 0; i < 6; i++) info->lever[k][i] = id->lever[i];
  memcpy(info->lever_axis[k], s->bush_axes, sizeof s->bush_axes);
}

/* The loads' points: a node each, tied like the arm's other nodes to its pivot and six levers
 * by stiff trusses (elements from e). */
static void nl_write_load_points(FILE *f, const CcxCtbaJob *job, const NlIds id[2], const int *load_node, int e) {
  if (!job->nload) return;
  fprintf(f, "** the loads' points, tied into their arm's lattice\n*NODE, NSET=NLOADPT\n");
  for (int i = 0; i < job->nload; i++) node(f, load_node[i], job->load[i].at);
  fprintf(f, "*ELEMENT, TYPE=SPRINGA, ELSET=ETRUSS_LOAD\n");
  for (int i = 0; i < job->nload; i++) {
    const NlIds *s = &id[job->load[i].side];
    fprintf(f, "%d, %d, %d\n", e++, load_node[i], s->pivot);
    for (int l = 0; l < 6; l++) fprintf(f, "%d, %d, %d\n", e++, load_node[i], s->lever[l]);
  }
  fprintf(f, "*SPRING, ELSET=ETRUSS_LOAD\n\n");
  num(f, NL_TRUSS_K);
  fputc('\n', f);
}

/* The loads' moments, summed per side, as couples of dead forces on the lever nodes: m_k about
 * the bush axis e_k is +-m_k / (2 a) e_j on the levers at +-a e_i (e_i x e_j = e_k). A couple
 * turns with the arm by second order only (its forces stay perpendicular to the levers about
 * the moment's own axis); the rig's moment is a world-fixed vector. */
static void nl_write_couples(FILE *f, const CcxCtbaJob *job, const NlIds id[2]) {
  const double a = CCX_CTBA_LEVER;
  for (int s = 0; s < 2; s++) {
    double M[3] = {0, 0, 0}, F[6][3];
    memset(F, 0, sizeof F);
    for (int i = 0; i < job->nload; i++)
      if (job->load[i].side == s) v3_add(M, M, job->load[i].moment);
    const double(*e)[3] = job->side[s].bush_axes;
    for (int k = 0; k < 3; k++) {
      const int i = (k + 1) % 3, j = (k + 2) % 3;
      const double mk = v3_dot(M, e[k]) / (2.0 * a);
      v3_axpy(F[2 * i], mk, e[j]);
      v3_axpy(F[2 * i + 1], -mk, e[j]);
    }
    for (int l = 0; l < 6; l++)
      for (int c = 0; c < 3; c++)
        if (F[l][c] != 0.0) fprintf(f, "%d, %d, %.10g\n", id[s].lever[l], c + 1, F[l][c]);
  }
}

static int nl_write(FILE *f, const CcxCtbaJob *job, CcxCtbaInfo *info, char *err, size_t errlen) {
  const double a = CCX_CTBA_LEVER;
  for (int k = 0; k < 2; k++)
    if (nl_check_side(&job->side[k], k, a, err, errlen)) return -1;
  if (job->side[0].support_k > 0.0 || job->side[1].support_k > 0.0) {
    snprintf(err, errlen, "ccx_ctba: the NLGEOM deck holds the wheel centres rigidly: no tyres (use the linear deck)");
    return -1;
  }
  if (!v3_finite(job->gravity)) {
    snprintf(err, errlen, "ccx_ctba: gravity must be finite");
    return -1;
  }
  fprintf(f, "*HEADING\nctbarig CTBA, whole axle, NLGEOM: S8R shell torsion beam, truss-lattice arms, bushes, springs\n");
  fprintf(f, "** units: m, N, kg, s, Pa; rotations in rad\n");
  CcxBeamJob bare = job->beam;
  bare.bare_ends = 1;
  if (ccx_write_shell_beam(f, &bare, job->beam_start, &info->shell, err, errlen)) return -1;
  int next_node = info->shell.next_node, next_elem = info->shell.next_element;
  NlIds id[2];
  for (int k = 0; k < 2; k++) nl_number_side(&job->side[k], info->shell.nend, &id[k], &next_node, &next_elem);
  info->nlgeom = 1;
  info->lever_arm = a;
  info->nload = job->nload;
  for (int i = 0; i < job->nload; i++) info->load_node[i] = next_node++;
  const int e_load = next_elem;
  next_elem += 7 * job->nload;
  for (int k = 0; k < 2; k++) {
    const int end = k == job->start_side ? 0 : 1;
    nl_write_side(f, job, k, &id[k], info->shell.nend, info->shell.end_node[end], info);
  }
  nl_write_load_points(f, job, id, info->load_node, e_load);
  write_load_set(f, job, info);
  info->nodes = next_node - 1;
  info->elements = next_elem - 1;
  fprintf(f, "*NSET, NSET=NDRV\n%d, %d\n", id[0].driver, id[1].driver);
  fprintf(f, "*NSET, NSET=NKIN\n%d, %d, %d, %d\n", id[0].ref, id[1].ref, id[0].pivot, id[1].pivot);
  for (int k = 0; k < 2; k++)
    fprintf(f, "%d, %d, %d, %d, %d, %d\n", id[k].lever[0], id[k].lever[1], id[k].lever[2], id[k].lever[3],
            id[k].lever[4], id[k].lever[5]);
  fprintf(f, "*NSET, NSET=NREACT\n%d, %d, %d, %d\n", id[0].ground_b, id[1].ground_b, id[0].ground_s, id[1].ground_s);
  fprintf(f, "*BOUNDARY\nNGROUND_L, 1, 3\nNGROUND_R, 1, 3\nNDRV_L, 1, 3\nNDRV_R, 1, 3\n");
  const double g = v3_norm(job->gravity);
  for (int k = 0; k < job->nstep; k++) {
    fprintf(f, "** step %d: wheel-centre travel %.10g / %.10g m (left / right)%s%s\n", k + 1, nz(job->travel[k][0]),
            nz(job->travel[k][1]), k ? "" : "; the springs' preload and gravity",
            job->nload && k == job->load_step ? "; the rig's loads" : "");
    fprintf(f, "*STEP, NLGEOM, INC=1000\n*STATIC\n%s\n%s\n*BOUNDARY\n", k ? NL_INC_TRAVEL : NL_INC_FIRST, NL_CONTROLS);
    for (int s = 0; s < 2; s++) fprintf(f, "%d, 3, 3, %.10g\n", id[s].driver, nz(job->travel[k][s]));
    if (k == 0) {
      for (int s = 0; s < 2; s++) {
        double top0[3];
        nl_free_top(&job->side[s], top0);
        for (int c = 0; c < 3; c++)
          fprintf(f, "%d, %d, %d, %.10g\n", id[s].ground_s, c + 1, c + 1, nz(job->side[s].spring_top[c] - top0[c]));
      }
      if (g > 0.0) {
        fprintf(f, "*CLOAD\n");
        for (int s = 0; s < 2; s++) {
          const CcxCtbaSide *sd = &job->side[s];
          for (int i = 0; i < sd->nmass; i++) {
            int first = 1;
            double m = 0.0;
            for (int j = 0; j < sd->nmass; j++)
              if (id[s].mass[j] == id[s].mass[i]) {
                if (j < i) first = 0;
                m += sd->mass[j];
              }
            if (!first) continue;
            for (int c = 0; c < 3; c++) {
              if (job->gravity[c] == 0.0) continue;
              fprintf(f, "%d, %d, %.10g\n", id[s].mass[i], c + 1, m * job->gravity[c]);
            }
          }
        }
        fprintf(f, "*DLOAD\nESHELL, GRAV, %.10g, %.10g, %.10g, %.10g\n", g, nz(job->gravity[0] / g),
                nz(job->gravity[1] / g), nz(job->gravity[2] / g));
      }
    }
    if (job->nload && k == job->load_step) {
      write_loads(f, job, info->load_node, (const int[2]){-1, -1});
      nl_write_couples(f, job, id);
    }
    fprintf(f, "*NODE PRINT, NSET=NDRV\nRF\n*NODE PRINT, NSET=NKIN\nU\n*NODE PRINT, NSET=NREACT\nRF\n");
    if (job->nload) fprintf(f, "*NODE PRINT, NSET=NLOAD\nU\n");
    fprintf(f, "*END STEP\n");
  }
  if (ferror(f)) {
    snprintf(err, errlen, "ccx_ctba: write failed");
    return -1;
  }
  return 0;
}

int ccx_write_ctba(FILE *f, const CcxCtbaJob *job, CcxCtbaInfo *info, char *err, size_t errlen) {
  CcxCtbaInfo local;
  if (!info) info = &local;
  memset(info, 0, sizeof *info);
  if (check_job(job, err, errlen)) return -1;
  if (job->nlgeom) return nl_write(f, job, info, err, errlen);
  fprintf(f, "*HEADING\nctbarig CTBA, whole axle: S8R shell torsion beam, rigid arms, bushes, springs, actuators\n");
  fprintf(f, "** units: m, N, kg, s, Pa; rotations in rad\n");
  if (ccx_write_shell_beam(f, &job->beam, job->beam_start, &info->shell, err, errlen)) return -1;
  int next_node = info->shell.next_node, next_elem = info->shell.next_element;
  SideIds id[2];
  for (int k = 0; k < 2; k++) number_side(&id[k], &next_node, &next_elem);
  info->nload = job->nload;
  for (int i = 0; i < job->nload; i++) info->load_node[i] = next_node++;
  for (int k = 0; k < 2; k++) {
    const int end = k == job->start_side ? 0 : 1; /* which beam end this arm carries */
    write_side(f, job, k, &id[k], info->load_node, info->shell.hub[end], end ? job->beam.hub : job->beam_start,
               end ? 1.0 : -1.0);
    info->ref[k] = id[k].ref;
    info->rot[k] = id[k].rot;
    info->pivot[k] = id[k].pivot;
    info->driver[k] = id[k].driver;
    info->bush_ground[k] = id[k].ground_t;
    info->bush_rot_ground[k] = id[k].ground_r;
    info->spring_ground[k] = id[k].ground_s;
  }
  info->nodes = next_node - 1;
  info->elements = next_elem - 1;
  const double fac = job->beam.spoke_stiffness_factor > 0.0 ? job->beam.spoke_stiffness_factor : CCX_SPOKE_FACTOR_DEFAULT;
  fprintf(f, "** hub crosses: modulus = %.10g x E, massless\n*MATERIAL, NAME=CROSS\n*ELASTIC\n%.10g, %.10g\n", fac,
          fac * job->beam.E, job->beam.nu);
  for (int k = 0; k < 2; k++) {
    const double ka = job->side[k].support_k > 0.0 ? job->side[k].support_k : CCX_CTBA_ACTUATOR_K;
    fprintf(f, "** actuator truss: EA = %.10g N/m x its length\n*MATERIAL, NAME=ACT_%s\n*ELASTIC\n%.10g, 0.\n", ka,
            TAG[k], ka * CCX_CTBA_ACTUATOR_LENGTH);
    fprintf(f, "*SOLID SECTION, ELSET=EACT_%s, MATERIAL=ACT_%s\n1.\n", TAG[k], TAG[k]);
  }
  fprintf(f, "*NSET, NSET=NKIN\n%d, %d, %d, %d, %d, %d\n", id[0].ref, id[1].ref, id[0].rot, id[1].rot, id[0].pivot,
          id[1].pivot);
  fprintf(f, "*NSET, NSET=NREACT\n%d, %d, %d, %d, %d, %d\n", id[0].ground_t, id[1].ground_t, id[0].ground_r,
          id[1].ground_r, id[0].ground_s, id[1].ground_s);
  fprintf(f, "*NSET, NSET=NDRV\n%d, %d\n", id[0].driver, id[1].driver);
  write_load_set(f, job, info);
  fprintf(f, "*BOUNDARY\nNGROUND_L, 1, 3\nNGROUND_R, 1, 3\nNDRV, 1, 3\n");
  for (int k = 0; k < job->nstep; k++) {
    fprintf(f, "** step %d: wheel-centre travel %.10g / %.10g m (left / right)%s\n", k + 1, nz(job->travel[k][0]),
            nz(job->travel[k][1]), job->nload && k == job->load_step ? "; the rig's loads" : "");
    fprintf(f, "*STEP\n*STATIC\n*BOUNDARY\n");
    for (int s = 0; s < 2; s++) fprintf(f, "%d, 3, 3, %.10g\n", id[s].driver, nz(job->travel[k][s]));
    if (job->nload && k == job->load_step) {
      const int rot[2] = {id[0].rot, id[1].rot};
      write_loads(f, job, info->load_node, rot);
    }
    fprintf(f, "*NODE PRINT, NSET=NDRV\nRF\n*NODE PRINT, NSET=NKIN\nU\n*NODE PRINT, NSET=NREACT\nRF\n");
    if (job->nload) fprintf(f, "*NODE PRINT, NSET=NLOAD\nU\n");
    fprintf(f, "*END STEP\n");
  }
  if (ferror(f)) {
    snprintf(err, errlen, "ccx_ctba: write failed");
    return -1;
  }
  return 0;
}

int ccx_write_ctba_file(const char *dir, const char *name, const CcxCtbaJob *job, CcxCtbaInfo *info, char *err,
                        size_t errlen) {
  char path[4096];
  FILE *f = ccx_deck_open(dir, name, path, sizeof path, err, errlen);
  return f ? ccx_deck_close(f, path, ccx_write_ctba(f, job, info, err, errlen), err, errlen) : -1;
}

/* The displacements of the loads' points at time t, if there are loads. */
static int read_load_u(const char *dat_path, const CcxCtbaInfo *info, double t, CcxCtbaStep *out, char *err,
                       size_t errlen) {
  return info->nload ? ccx_read_set_block(dat_path, "displacements", "NLOAD", t, info->nload, info->load_node,
                                          out->load_u, err, errlen)
                     : 0;
}

/* The NLGEOM deck's step: the arm's rotation from its lever nodes (the images of the bush axes). */
static int nl_read_step(const char *dat_path, const CcxCtbaInfo *info, int step, CcxCtbaStep *out, char *err,
                        size_t errlen) {
  const double t = step + 1.0, a = info->lever_arm;
  int kin[16] = {info->ref[0], info->ref[1], info->pivot[0], info->pivot[1]};
  for (int k = 0; k < 2; k++)
    for (int i = 0; i < 6; i++) kin[4 + 6 * k + i] = info->lever[k][i];
  const int react[4] = {info->bush_ground[0], info->bush_ground[1], info->spring_ground[0], info->spring_ground[1]};
  double f[2][3], u[16][3], r[4][3];
  memset(out, 0, sizeof *out);
  if (ccx_read_set_block(dat_path, "forces", "NDRV", t, 2, info->driver, f, err, errlen) ||
      ccx_read_set_block(dat_path, "displacements", "NKIN", t, 16, kin, u, err, errlen) ||
      ccx_read_set_block(dat_path, "forces", "NREACT", t, 4, react, r, err, errlen))
    return -1;
  for (int s = 0; s < 2; s++) {
    out->actuator_force[s] = f[s][2];
    memcpy(out->wheel_centre_u[s], u[s], sizeof u[s]);
    memcpy(out->pivot_u[s], u[2 + s], sizeof u[s]);
    memcpy(out->bush_force[s], r[s], sizeof r[s]);
    memcpy(out->spring_force[s], r[2 + s], sizeof r[s]);
    /* c_i = R e_i from the lever pair i; the columns of R are sum_i c_i (e_i)_j */
    double c[3][3], col[3][3];
    for (int i = 0; i < 3; i++)
      for (int m = 0; m < 3; m++)
        c[i][m] = info->lever_axis[s][i][m] + (u[4 + 6 * s + 2 * i][m] - u[4 + 6 * s + 2 * i + 1][m]) / (2.0 * a);
    for (int j = 0; j < 3; j++)
      for (int m = 0; m < 3; m++) col[j][m] = c[0][m] * info->lever_axis[s][0][j] + c[1][m] * info->lever_axis[s][1][j] +
                                              c[2][m] * info->lever_axis[s][2][j];
    double ex[3], ey[3], ez[3], q[4]; /* R's columns, orthonormalised (Gram-Schmidt) */
    v3_scale(ex, col[0], 1.0 / v3_norm(col[0]));
    v3_copy(ey, col[1]);
    v3_axpy(ey, -v3_dot(ex, col[1]), ex);
    v3_scale(ey, ey, 1.0 / v3_norm(ey));
    v3_cross(ez, ex, ey);
    q_from_axes(q, ex, ey, ez);
    q_to_rotvec(out->rotation[s], q);
  }
  return read_load_u(dat_path, info, t, out, err, errlen);
}

int ccx_read_ctba_step(const char *dat_path, const CcxCtbaInfo *info, int step, CcxCtbaStep *out, char *err,
                       size_t errlen) {
  const double t = step + 1.0;
  const int drv[2] = {info->driver[0], info->driver[1]};
  const int kin[6] = {info->ref[0], info->ref[1], info->rot[0], info->rot[1], info->pivot[0], info->pivot[1]};
  const int react[6] = {info->bush_ground[0],     info->bush_ground[1],   info->bush_rot_ground[0],
                        info->bush_rot_ground[1], info->spring_ground[0], info->spring_ground[1]};
  double f[2][3], u[6][3], r[6][3];
  memset(out, 0, sizeof *out);
  if (info->nlgeom) return nl_read_step(dat_path, info, step, out, err, errlen);
  if (ccx_read_set_block(dat_path, "forces", "NDRV", t, 2, drv, f, err, errlen) ||
      ccx_read_set_block(dat_path, "displacements", "NKIN", t, 6, kin, u, err, errlen) ||
      ccx_read_set_block(dat_path, "forces", "NREACT", t, 6, react, r, err, errlen))
    return -1;
  for (int s = 0; s < 2; s++) {
    out->actuator_force[s] = f[s][2];
    memcpy(out->wheel_centre_u[s], u[s], sizeof u[s]);
    memcpy(out->rotation[s], u[2 + s], sizeof u[s]);
    memcpy(out->pivot_u[s], u[4 + s], sizeof u[s]);
    memcpy(out->bush_force[s], r[s], sizeof r[s]);
    memcpy(out->bush_moment[s], r[2 + s], sizeof r[s]);
    memcpy(out->spring_force[s], r[4 + s], sizeof r[s]);
  }
  return read_load_u(dat_path, info, t, out, err, errlen);
}
