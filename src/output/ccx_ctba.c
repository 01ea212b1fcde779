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
 * Why the deck is linear: with *STEP, NLGEOM the same recipes do not converge in ccx 2.20.
 * The residual stays at the rigid bodies' REF nodes (1e7 N after the first iteration, then
 * oscillating) whenever a beam node (the hub, or the cross's ends) is a member of a rigid
 * body, whatever the cross's stiffness (E x 1 .. 1e4) or element (B31, B32), and with the
 * actuator as a T3D2 truss (which ccx expands into a brick) even without the beam. Tying the
 * cross's ends to plain member nodes by stiff SPRING2 triples and driving the wheel centre
 * through a long SPRINGA made the design position converge (10 iterations), but the next
 * travel step of 35 mm still failed with "too many cutbacks" at the spiders.
 *
 * Node and element ids continue after the shell beam's, in a fixed order, and every number
 * is printed with %.10g, so one job always gives the same bytes. */
#include "output/ccx_ctba.h"

#include <errno.h>
#include <math.h>
#include <string.h>

#define CROSS_ARM 0.05 /* m, length of a hub-cross arm */
#define CROSS_SIDE 0.01 /* m, side of its square section */

static double nz(double v) { return v == 0.0 ? 0.0 : v; }
static double dot3(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static int finite3(const double a[3]) { return isfinite(a[0]) && isfinite(a[1]) && isfinite(a[2]); }

/* %.10g that always has a decimal point or an exponent (ccx reads "500" in *SPRING as no data). */
static void num(FILE *f, double v) {
  char buf[64];
  snprintf(buf, sizeof buf, "%.10g", nz(v));
  fputs(buf, f);
  if (!strpbrk(buf, ".eEn")) fputc('.', f);
}

static void node(FILE *f, int id, const double x[3]) {
  fprintf(f, "%d, %.10g, %.10g, %.10g\n", id, nz(x[0]), nz(x[1]), nz(x[2]));
}

static int check_side(const CcxCtbaSide *s, int k, char *err, size_t errlen) {
  const char *tag = k ? "right" : "left";
  if (!finite3(s->pivot) || !finite3(s->wheel_centre) || !finite3(s->seat) || !finite3(s->spring_top)) {
    snprintf(err, errlen, "ccx_ctba: %s side: hardpoints must be finite", tag);
    return -1;
  }
  double d[3];
  for (int i = 0; i < 3; i++) d[i] = s->seat[i] - s->spring_top[i];
  if (!(sqrt(dot3(d, d)) > 1e-6)) {
    snprintf(err, errlen, "ccx_ctba: %s side: the spring has zero length", tag);
    return -1;
  }
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++) {
      const double e = dot3(s->bush_axes[a], s->bush_axes[b]) - (a == b);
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
  if (!(s->spring_k > 0.0) || !isfinite(s->spring_k)) {
    snprintf(err, errlen, "ccx_ctba: %s side: the spring stiffness must be > 0, is %g N/m", tag, s->spring_k);
    return -1;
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
  if (!finite3(job->beam_start)) {
    snprintf(err, errlen, "ccx_ctba: the beam's start must be finite");
    return -1;
  }
  for (int k = 0; k < job->nstep; k++)
    if (!isfinite(job->travel[k][0]) || !isfinite(job->travel[k][1])) {
      snprintf(err, errlen, "ccx_ctba: the travel of step %d is not finite", k + 1);
      return -1;
    }
  return check_side(&job->side[0], 0, err, errlen) || check_side(&job->side[1], 1, err, errlen) ? -1 : 0;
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
static void write_side(FILE *f, const CcxCtbaJob *job, int k, const SideIds *id, int hub, const double hubx[3],
                       double outward) {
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
  if (fabs(ax[0]) > 0.9 * sqrt(dot3(ax, ax))) b[0] = 0, b[1] = 1; /* any b off the axis */
  fprintf(f, "** coil spring: SPRING2 along its design axis, its stiffness at the design length\n");
  fprintf(f, "*ORIENTATION, NAME=OSPRING_%s, SYSTEM=RECTANGULAR\n%.10g, %.10g, %.10g, %.10g, %.10g, %.10g\n", t,
          nz(ax[0]), nz(ax[1]), nz(ax[2]), b[0], b[1], b[2]);
  fprintf(f, "*ELEMENT, TYPE=SPRING2, ELSET=ESPRING_%s\n%d, %d, %d\n", t, id->e_spring, id->seat, id->ground_s);
  fprintf(f, "*SPRING, ELSET=ESPRING_%s, ORIENTATION=OSPRING_%s\n1, 1\n", t, t);
  num(f, s->spring_k);
  fputc('\n', f);
  fprintf(f, "** actuator: a truss from the driver node %g m below the wheel centre\n", CCX_CTBA_ACTUATOR_LENGTH);
  fprintf(f, "*ELEMENT, TYPE=T3D2, ELSET=EACT\n%d, %d, %d\n", id->e_act, id->driver, id->ref);
}

int ccx_write_ctba(FILE *f, const CcxCtbaJob *job, CcxCtbaInfo *info, char *err, size_t errlen) {
  CcxCtbaInfo local;
  if (!info) info = &local;
  memset(info, 0, sizeof *info);
  if (check_job(job, err, errlen)) return -1;
  fprintf(f, "*HEADING\nctbarig CTBA, whole axle: S8R shell torsion beam, rigid arms, bushes, springs, actuators\n");
  fprintf(f, "** units: m, N, kg, s, Pa; rotations in rad\n");
  if (ccx_write_shell_beam(f, &job->beam, job->beam_start, &info->shell, err, errlen)) return -1;
  int next_node = info->shell.next_node, next_elem = info->shell.next_element;
  SideIds id[2];
  for (int k = 0; k < 2; k++) number_side(&id[k], &next_node, &next_elem);
  for (int k = 0; k < 2; k++) {
    const int end = k == job->start_side ? 0 : 1; /* which beam end this arm carries */
    write_side(f, job, k, &id[k], info->shell.hub[end], end ? job->beam.hub : job->beam_start, end ? 1.0 : -1.0);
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
  fprintf(f, "** actuator truss: EA = %.10g N/m x its length\n*MATERIAL, NAME=ACT\n*ELASTIC\n%.10g, 0.\n",
          CCX_CTBA_ACTUATOR_K, CCX_CTBA_ACTUATOR_K * CCX_CTBA_ACTUATOR_LENGTH);
  fprintf(f, "*SOLID SECTION, ELSET=EACT, MATERIAL=ACT\n1.\n");
  fprintf(f, "*NSET, NSET=NKIN\n%d, %d, %d, %d, %d, %d\n", id[0].ref, id[1].ref, id[0].rot, id[1].rot, id[0].pivot,
          id[1].pivot);
  fprintf(f, "*NSET, NSET=NREACT\n%d, %d, %d, %d, %d, %d\n", id[0].ground_t, id[1].ground_t, id[0].ground_r,
          id[1].ground_r, id[0].ground_s, id[1].ground_s);
  fprintf(f, "*NSET, NSET=NDRV\n%d, %d\n", id[0].driver, id[1].driver);
  fprintf(f, "*BOUNDARY\nNGROUND_L, 1, 3\nNGROUND_R, 1, 3\nNDRV, 1, 3\n");
  for (int k = 0; k < job->nstep; k++) {
    fprintf(f, "** step %d: wheel-centre travel %.10g / %.10g m (left / right)\n", k + 1, nz(job->travel[k][0]),
            nz(job->travel[k][1]));
    fprintf(f, "*STEP\n*STATIC\n*BOUNDARY\n");
    for (int s = 0; s < 2; s++) fprintf(f, "%d, 3, 3, %.10g\n", id[s].driver, nz(job->travel[k][s]));
    fprintf(f, "*NODE PRINT, NSET=NDRV\nRF\n*NODE PRINT, NSET=NKIN\nU\n*NODE PRINT, NSET=NREACT\nRF\n*END STEP\n");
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

int ccx_read_ctba_step(const char *dat_path, const CcxCtbaInfo *info, int step, CcxCtbaStep *out, char *err,
                       size_t errlen) {
  const double t = step + 1.0;
  const int drv[2] = {info->driver[0], info->driver[1]};
  const int kin[6] = {info->ref[0], info->ref[1], info->rot[0], info->rot[1], info->pivot[0], info->pivot[1]};
  const int react[6] = {info->bush_ground[0],     info->bush_ground[1],   info->bush_rot_ground[0],
                        info->bush_rot_ground[1], info->spring_ground[0], info->spring_ground[1]};
  double f[2][3], u[6][3], r[6][3];
  memset(out, 0, sizeof *out);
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
  return 0;
}
