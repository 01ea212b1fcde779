/* test_ccx_taper_lateral.c: lateral bending of the tapered reference torsion beam alone against
 * CalculiX, the case where the twist-bend coupling of the taper (BeamElement twist_coupling,
 * shear_coupling, coupled_k; torsion_beam.c taper_coupling) decides the answer.
 *
 * rigs/torsion_beam_bending.yaml (the reference beam, 5 + 1 + 5 elements, clamped at its left
 * end) with its load turned horizontal: 200 N along the profiles' y (world x) at the free end's
 * axis, and a 100 N m moment about z (world) there. CalculiX: the rig's own S8R shell deck
 * (export-ccx, 10 mm), whose loaded end is rigid (a spider of stiff beams to the hub, as the
 * beam's ends welded to the trailing arms are) and whose clamped end is clamped; the end's
 * displacement and rotation are the least-squares rigid motion of every node of the loaded
 * end section (read from the .inp and the .dat here, independently of ctbarig's model).
 *
 * Asserted, both cases: the tip displacement along x and the end's rotation about z within 2 %
 * (measured: force -0.10 % and +1.34 %, moment +1.32 % and +1.36 %). Printed: the twist (the
 * lateral force acts at the axis, about 45 mm from the shear centre, so it twists the beam:
 * -3.4 %, as the static warping model itself and the reference beam's torsion gap, README; the
 * moment twists CalculiX's beam by 4e-4 deg, ctbarig's, whose two transitions mirror, not at
 * all). Before the coupling was taken from the static warping model the force case was +8.9 %
 * in displacement and +14.5 % in rotation. Printed, not asserted: the same with the
 * (experimental) distortional mode in every solve, which misses 2 % (force +1.8 % and +3.7 %,
 * moment +3.7 % and +3.7 %; +16 % in rotation before the mode's strain had its change along the
 * beam, the tilted walls' shear and a warping free of the section's own turn). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "ccx/export_ccx.h"
#include "rig_run.h"

#define RIG CTBARIG_SOURCE_DIR "/rigs/torsion_beam_bending.yaml"
#define MESH 0.010 /* m */
#define MAX_END 256
#define RAD2DEG (180.0 / M_PI)

/* The loaded end section's node ids and undeformed positions (m) from the deck: the set NEND
 * and the shell nodes. Returns the count, or -1. */
static int end_nodes(const char *inp, int *id, double (*x)[3]) {
  FILE *f = fopen(inp, "r");
  if (!f) return -1;
  char line[4096];
  int n = 0, mode = 0; /* 1: shell nodes, 2: NEND */
  static double xyz[200000][3];
  static char have[200000];
  memset(have, 0, sizeof have);
  while (fgets(line, sizeof line, f)) {
    if (line[0] == '*') {
      mode = strncmp(line, "*NODE, NSET=NSHELL", 18) == 0 ? 1 : strncmp(line, "*NSET, NSET=NEND", 16) == 0 ? 2 : 0;
      continue;
    }
    if (mode == 1) {
      long k;
      double a, b, c;
      if (sscanf(line, "%ld , %lf , %lf , %lf", &k, &a, &b, &c) == 4 && k > 0 && k < 200000) {
        xyz[k][0] = a, xyz[k][1] = b, xyz[k][2] = c;
        have[k] = 1;
      }
    } else if (mode == 2) {
      for (char *p = strtok(line, ", \n"); p; p = strtok(NULL, ", \n")) {
        const long k = strtol(p, NULL, 10);
        if (k > 0 && k < 200000 && n < MAX_END) id[n++] = (int)k;
      }
    }
  }
  fclose(f);
  for (int i = 0; i < n; i++) {
    if (!have[id[i]]) return -1;
    memcpy(x[i], xyz[id[i]], sizeof x[i]);
  }
  return n;
}

/* The least-squares rigid motion u = t + theta x (x - c) of n points (c their mean): with
 * r = x - c and sum r = 0, t is the mean of u and sum (|r|^2 I - r r^T) theta = sum r x u. Into
 * t the motion of the point p, t + theta x (p - c), and theta. */
static void rigid_fit(int n, const double (*x)[3], const double (*u)[3], const double p[3], double t[3], double th[3]) {
  double c[3] = {0, 0, 0}, A[3][3] = {{0}}, b[3] = {0, 0, 0};
  t[0] = t[1] = t[2] = 0.0;
  for (int i = 0; i < n; i++)
    for (int k = 0; k < 3; k++) c[k] += x[i][k] / n, t[k] += u[i][k] / n;
  for (int i = 0; i < n; i++) {
    const double r[3] = {x[i][0] - c[0], x[i][1] - c[1], x[i][2] - c[2]};
    const double rr = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
    for (int p = 0; p < 3; p++)
      for (int q = 0; q < 3; q++) A[p][q] += (p == q ? rr : 0.0) - r[p] * r[q];
    b[0] += r[1] * u[i][2] - r[2] * u[i][1];
    b[1] += r[2] * u[i][0] - r[0] * u[i][2];
    b[2] += r[0] * u[i][1] - r[1] * u[i][0];
  }
  const double det = A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) - A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0]) +
                     A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0]);
  for (int k = 0; k < 3; k++) { /* Cramer */
    double M[3][3];
    memcpy(M, A, sizeof M);
    for (int p = 0; p < 3; p++) M[p][k] = b[p];
    th[k] = (M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) - M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0]) +
             M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0])) /
            det;
  }
  const double d[3] = {p[0] - c[0], p[1] - c[1], p[2] - c[2]};
  t[0] += th[1] * d[2] - th[2] * d[1];
  t[1] += th[2] * d[0] - th[0] * d[2];
  t[2] += th[0] * d[1] - th[1] * d[0];
}

/* ctbarig's end motion (m, rad, world) under the rig with the sets; 1 on success, the model
 * in *out unless NULL (else freed). */
static int ours_run(const char *const *sets, int nset, double ours[6], Model **out) {
  Model *m = rig_compile(RIG, sets, nset);
  if (!m) return 0;
  Channels ch;
  KpiSet kpi = {0};
  ScenarioResult res;
  const int ok = rig_run(m, &ch, &kpi, &res);
  if (ok) {
    static const char *const names[6] = {"tip_dx", "tip_dy", "tip_dz", "tip_rx", "tip_ry", "tip_rz"};
    for (int k = 0; k < 6; k++) ours[k] = rig_channel(&ch, ch.rows - 1, names[k]); /* SI */
  }
  channels_free(&ch);
  if (out) *out = m;
  else model_free(m);
  return ok;
}

/* The rig with the load `load` (a --set of test.loads), ctbarig's (rigid sections, the default;
 * and with the distortional mode, `distortion: true`, in dist) and CalculiX's end motion:
 * displacement (m) and rotation (rad), world. 1 on success. */
static int both(const char *root, const char *tag, const char *load, double ours[6], double dist[6], double fe[6]) {
  const char *sets[] = {load, "model.torsion_beams.tb.distortion=true"};
  Model *m = NULL;
  int ok = ours_run(sets, 2, dist, NULL) && ours_run(sets, 1, ours, &m);
  if (!m) return 0;
  CcxExport x;
  CcxMeshInfo info;
  char err[1024] = "", inp[700], dat[700];
  ok = ok && export_ccx_job(m, 0, MESH, &x, err, sizeof err) == 0 &&
       ccx_write_beam_file(root, tag, &x.job, &info, err, sizeof err) == 0 && ccx_run(root, tag, err, sizeof err) == 0;
  model_free(m);
  if (!ok) {
    fprintf(stderr, "%s: %s\n", tag, err);
    return 0;
  }
  snprintf(inp, sizeof inp, "%s/%s.inp", root, tag);
  snprintf(dat, sizeof dat, "%s/%s.dat", root, tag);
  int id[MAX_END];
  double xyz[MAX_END][3], u[MAX_END][3];
  const int n = end_nodes(inp, id, xyz);
  if (n < 6 || ccx_read_displacements(dat, n, id, u, err, sizeof err)) {
    fprintf(stderr, "%s: the end section's nodes (%d): %s\n", tag, n, err);
    return 0;
  }
  rigid_fit(n, (const double (*)[3])xyz, (const double (*)[3])u, x.job.hub, fe, fe + 3); /* at the end's axis */
  return 1;
}

static double pct(double a, double b) { return 100.0 * (a / b - 1.0); }

static void lateral_case(const char *root, const char *tag, const char *what, const char *load) {
  double o[6], d[6], c[6];
  const int ok = both(root, tag, load, o, d, c);
  CHECK(ok);
  if (!ok) return;
  printf("reference beam alone, %s, ctbarig / CalculiX (10 mm shells, rigid end): tip x %.6g / %.6g mm (%+.2f %%), "
         "end rotation about z %.6g / %.6g deg (%+.2f %%), twist %.6g / %.6g deg\n",
         what, 1e3 * o[0], 1e3 * c[0], pct(o[0], c[0]), RAD2DEG * o[5], RAD2DEG * c[5], pct(o[5], c[5]),
         RAD2DEG * o[4], RAD2DEG * c[4]);
  CHECK_REL(o[0], c[0], 0.02);
  CHECK_REL(o[5], c[5], 0.02);
  /* the distortional mode (experimental, in every solve of the grid): printed, it misses 2 % */
  printf("  with the distortional mode: tip x %.6g mm (%+.2f %%), end rotation about z %.6g deg (%+.2f %%), twist %.6g "
         "deg\n", 1e3 * d[0], pct(d[0], c[0]), RAD2DEG * d[5], pct(d[5], c[5]), RAD2DEG * d[4]);
}

int main(void) {
  char tmpl[] = "/tmp/ctbarig_ccx_taper_lateral_XXXXXX";
  const char *root = mkdtemp(tmpl);
  CHECK(root != NULL);
  if (!root) return check_report("test_ccx_taper_lateral");
  lateral_case(root, "force", "200 N along x at the free end's axis", "test.loads=[{node: tb.end, force: [200, 0, 0]}]");
  lateral_case(root, "moment", "100 N m about z at the free end", "test.loads=[{node: tb.end, moment: [0, 0, 100000]}]");
  char cmd[300];
  snprintf(cmd, sizeof cmd, "rm -rf %s", root);
  if (system(cmd) != 0) fprintf(stderr, "could not remove %s\n", root);
  return check_report("test_ccx_taper_lateral");
}
