/* test_ccx.c: the CalculiX shell cross-check (src/ccx/ccx.c) against closed forms.
 * Runs the real `ccx` (calculix-ccx 2.20) on S8R shell models of
 *  - a thin-walled 60 x 40 x 3 mm steel tube, 1 m, clamped at s = 0, with a 1000 N transverse
 *    force and a 200 N m torque on the spider hub at s = L (one run: by the double symmetry the
 *    force gives no twist and the torque no hub translation): tip deflection vs
 *    P L^3/(3 E I) + P L/(kappa G A) (Cowper's kappa), twist vs T L/(G J) (Bredt);
 *  - the same tube at half the mesh size (convergence) and with 10x the spoke stiffness;
 *  - the first two bending frequencies vs Euler-Bernoulli;
 *  - a tapered tube over three stations (twist vs the integral of T/(G J(s)));
 *  - the tube with the hub off the end plane (force and moment carried by the spider);
 *  - an open channel: restrained warping makes it stiffer than T L/(G sum b t^3/3);
 *  - an open V loaded at its apex node (the hub merged with it): close to St Venant;
 * plus writer determinism, job rejection, and the .dat readers on tests/data/ccx/sample.dat.
 * Decks go into a mkdtemp() directory under /tmp that is removed at the end. */
#include <dirent.h>
#include <stdlib.h>
#include <time.h>
#include <unistd.h>

#include "check.h"
#include "ccx/ccx.h"

static const double E = 210e9, NU = 0.3, RHO = 7850.0;
#define G_MOD (E / (2.0 * (1.0 + NU)))

static char tmpdir[256];

/* ---------------------------------------------------------------- jobs */

/* Rectangular tube midline a (along y) x c (along z), wall t, centred on the axis. */
static void tube_station(CcxStation *st, double s, double a, double c, double t) {
  const double y[4] = {-a / 2, a / 2, a / 2, -a / 2}, z[4] = {-c / 2, -c / 2, c / 2, c / 2};
  memset(st, 0, sizeof *st);
  st->s = s;
  st->n = 4;
  st->closed = 1;
  for (int i = 0; i < 4; i++) {
    st->y[i] = y[i];
    st->z[i] = z[i];
    st->t[i] = t;
  }
}

/* An open profile of n points (y, z), uniform wall t, at station s. */
static void open_station(CcxStation *st, double s, int n, const double *y, const double *z, double t) {
  memset(st, 0, sizeof *st);
  st->s = s;
  st->n = n;
  for (int i = 0; i < n; i++) {
    st->y[i] = y[i];
    st->z[i] = z[i];
    st->t[i] = t;
  }
}

static CcxBeamJob base_job(const CcxStation *st, int nst, double L, double mesh) {
  CcxBeamJob j;
  memset(&j, 0, sizeof j);
  j.ex[0] = j.ey[1] = j.ez[2] = 1.0;
  j.nstation = nst;
  j.station = st;
  j.E = E;
  j.nu = NU;
  j.density = RHO;
  j.mesh_size = mesh;
  j.hub[0] = L;
  return j;
}

/* Writes, runs and reads one static job; 0 on success (failures are reported). */
static int run_static(const char *name, const CcxBeamJob *job, double hub_u[3], double *twist) {
  char err[1024], dat[512];
  CcxMeshInfo info;
  if (ccx_write_beam_file(tmpdir, name, job, &info, err, sizeof err) || ccx_run(tmpdir, name, err, sizeof err)) {
    fprintf(stderr, "%s: %s\n", name, err);
    CHECK(0);
    return -1;
  }
  snprintf(dat, sizeof dat, "%s/%s.dat", tmpdir, name);
  if (ccx_read_beam_result(dat, job, &info, hub_u, twist, err, sizeof err)) {
    fprintf(stderr, "%s: %s\n", name, err);
    CHECK(0);
    return -1;
  }
  printf("  %-8s %5d nodes %5d elements (%d x %d S8R): hub u = (%.6e, %.6e, %.6e) m, twist = %.6e rad\n", name,
         info.nodes, info.elements, info.axial_divisions, info.profile_divisions, hub_u[0], hub_u[1], hub_u[2],
         *twist);
  return 0;
}

/* ---------------------------------------------------------------- closed forms */

typedef struct {
  double A, Iy, Iz, J_bredt, J_sv, kappa_y;
} TubeProps;

/* Thin-walled rectangular tube, midline a (y) x c (z), wall t; shell theory also has the walls'
 * own plate bending (c t^3/12 terms) and St Venant torsion (sum b t^3/3). */
static TubeProps tube_props(double a, double c, double t) {
  TubeProps p;
  p.A = 2.0 * (a + c) * t;
  p.Iz = 2.0 * t * a * a * a / 12.0 + 2.0 * (c * t * a * a / 4.0 + c * t * t * t / 12.0);
  p.Iy = 2.0 * t * c * c * c / 12.0 + 2.0 * (a * t * c * c / 4.0 + a * t * t * t / 12.0);
  p.J_bredt = 4.0 * (a * c) * (a * c) * t / (2.0 * (a + c));
  p.J_sv = 2.0 * (a + c) * t * t * t / 3.0;
  /* Cowper (1966), thin-walled box, shear along y: webs of depth h = a, flanges of width b = c. */
  const double m = c / a, n = c / a;
  p.kappa_y = 10.0 * (1.0 + NU) * (1.0 + 3.0 * m) * (1.0 + 3.0 * m) /
              ((12.0 + 72.0 * m + 150.0 * m * m + 90.0 * m * m * m) +
               NU * (11.0 + 66.0 * m + 135.0 * m * m + 90.0 * m * m * m) +
               10.0 * n * n * ((3.0 + NU) * m + 3.0 * m * m));
  return p;
}

/* ---------------------------------------------------------------- tests */

static void test_tube(void) {
  const double L = 1.0, a = 0.06, c = 0.04, t = 0.003, P = 1000.0, T = 200.0;
  CcxStation st[2];
  tube_station(&st[0], 0.0, a, c, t);
  tube_station(&st[1], L, a, c, t);
  const TubeProps p = tube_props(a, c, t);
  const double d_bend = P * L * L * L / (3.0 * E * p.Iz), d_shear = P * L / (p.kappa_y * G_MOD * p.A);
  const double th_bredt = T * L / (G_MOD * p.J_bredt), th_shell = T * L / (G_MOD * (p.J_bredt + p.J_sv));

  CcxBeamJob job = base_job(st, 2, L, 0.02);
  job.force[1] = P;
  job.moment[0] = T;
  double u20[3], tw20, u10[3], tw10, uf[3], twf;
  if (run_static("tube20", &job, u20, &tw20)) return;
  printf("  tube 60x40x3, 20 mm mesh: deflection %.6e m vs PL^3/3EI + PL/kGA = %.6e m (kappa %.4f): %+.3f %%\n",
         u20[1], d_bend + d_shear, p.kappa_y, 100.0 * (u20[1] / (d_bend + d_shear) - 1.0));
  printf("  twist %.6e rad vs TL/(G J_Bredt) = %.6e (%+.3f %%), vs TL/(G (J_Bredt + sum bt^3/3)) = %.6e (%+.3f %%)\n",
         tw20, th_bredt, 100.0 * (tw20 / th_bredt - 1.0), th_shell, 100.0 * (tw20 / th_shell - 1.0));
  /* 1 %: the clamp restrains Poisson contraction and warping (shear lag) near the root and
   * Cowper's kappa is an approximation; the shear term is only 0.8 % of the deflection. */
  CHECK_REL(u20[1], d_bend + d_shear, 0.01);
  /* Bredt within 1.5 % (thin-wall idealisation); with the walls' own St Venant stiffness the
   * shell is within 0.5 % (what is left is restrained warping of a non-square box at both ends). */
  CHECK_REL(tw20, th_bredt, 0.015);
  CHECK_REL(tw20, th_shell, 0.005);
  /* Symmetry: the force gives no twist, the torque no hub translation off the force direction. */
  CHECK(fabs(u20[0]) < 1e-4 * fabs(u20[1]) && fabs(u20[2]) < 1e-4 * fabs(u20[1]));

  job.mesh_size = 0.01;
  if (run_static("tube10", &job, u10, &tw10)) return;
  printf("  mesh 20 -> 10 mm: deflection %+.4f %%, twist %+.4f %%\n", 100.0 * (u10[1] / u20[1] - 1.0),
         100.0 * (tw10 / tw20 - 1.0));
  CHECK_REL(u10[1], u20[1], 0.002);
  CHECK_REL(tw10, tw20, 0.002);

  job.mesh_size = 0.02;
  job.spoke_stiffness_factor = 10.0 * CCX_SPOKE_FACTOR_DEFAULT;
  if (run_static("tubek10", &job, uf, &twf)) return;
  printf("  spoke factor %g -> %g: deflection %+.4f %%, twist %+.4f %%\n", CCX_SPOKE_FACTOR_DEFAULT,
         10.0 * CCX_SPOKE_FACTOR_DEFAULT, 100.0 * (uf[1] / u20[1] - 1.0), 100.0 * (twf / tw20 - 1.0));
  CHECK_REL(uf[1], u20[1], 0.0005);
  CHECK_REL(twf, tw20, 0.0005);
}

static void test_frequencies(void) {
  const double L = 1.0, a = 0.06, c = 0.04, t = 0.003;
  CcxStation st[2];
  tube_station(&st[0], 0.0, a, c, t);
  tube_station(&st[1], L, a, c, t);
  CcxBeamJob job = base_job(st, 2, L, 0.02);
  job.nmodes = 4;
  char err[1024], dat[512];
  double hz[4];
  if (ccx_write_beam_file(tmpdir, "modes", &job, NULL, err, sizeof err) || ccx_run(tmpdir, "modes", err, sizeof err)) {
    fprintf(stderr, "modes: %s\n", err);
    CHECK(0);
    return;
  }
  snprintf(dat, sizeof dat, "%s/modes.dat", tmpdir);
  if (ccx_read_frequencies(dat, 4, hz, err, sizeof err)) {
    fprintf(stderr, "modes: %s\n", err);
    CHECK(0);
    return;
  }
  const TubeProps p = tube_props(a, c, t);
  const double b1 = 1.8751040687 * 1.8751040687 / (2.0 * M_PI);
  const double f_weak = b1 * sqrt(E * p.Iy / (RHO * p.A * L * L * L * L));
  const double f_strong = b1 * sqrt(E * p.Iz / (RHO * p.A * L * L * L * L));
  printf("  modes: %.4f %.4f %.4f %.4f Hz; Euler-Bernoulli first bending %.4f (weak, %+.3f %%), %.4f (strong, %+.3f %%)\n",
         hz[0], hz[1], hz[2], hz[3], f_weak, 100.0 * (hz[0] / f_weak - 1.0), f_strong,
         100.0 * (hz[1] / f_strong - 1.0));
  /* Shear deformation and rotary inertia only lower the frequency, by well under 2 % here. */
  CHECK_REL(hz[0], f_weak, 0.02);
  CHECK_REL(hz[1], f_strong, 0.02);
  CHECK(hz[0] < f_weak && hz[1] < f_strong);
}

/* Three stations, size and thickness changing: twist vs integral of T/(G J(s)) ds with J of the
 * interpolated section (Simpson). Exercises the point-by-point interpolation and the
 * per-element thickness sections. */
static void test_taper(void) {
  const double s[3] = {0.0, 0.4, 1.0}, a[3] = {0.06, 0.07, 0.05}, c[3] = {0.04, 0.045, 0.036},
               t[3] = {0.003, 0.004, 0.003}, T = 200.0;
  CcxStation st[3];
  for (int k = 0; k < 3; k++) tube_station(&st[k], s[k], a[k], c[k], t[k]);
  CcxBeamJob job = base_job(st, 3, 1.0, 0.02);
  job.moment[0] = T;
  double u[3], tw;
  if (run_static("taper", &job, u, &tw)) return;
  double theta = 0.0;
  for (int k = 0; k < 2; k++) {
    const int n = 2000;
    const double h = (s[k + 1] - s[k]) / n;
    for (int i = 0; i <= n; i++) {
      const double v = (double)i / n, w = (i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0);
      const TubeProps p = tube_props(a[k] + v * (a[k + 1] - a[k]), c[k] + v * (c[k + 1] - c[k]),
                                     t[k] + v * (t[k + 1] - t[k]));
      theta += w * h / 3.0 * T / (G_MOD * (p.J_bredt + p.J_sv));
    }
  }
  printf("  taper: twist %.6e rad vs integral T/(G J(s)) = %.6e (%+.3f %%)\n", tw, theta, 100.0 * (tw / theta - 1.0));
  CHECK_REL(tw, theta, 0.01);
}

/* Hub 30 mm beyond the end plane: the spokes are inclined (both 1-direction groups are used)
 * and carry the force's moment P e: hub deflection P/(EI) (L^3/3 + e L^2 + e^2 L) + shear. */
static void test_hub_offset(void) {
  const double L = 1.0, a = 0.06, c = 0.04, t = 0.003, P = 1000.0, T = 200.0, e = 0.03;
  CcxStation st[2];
  tube_station(&st[0], 0.0, a, c, t);
  tube_station(&st[1], L, a, c, t);
  CcxBeamJob job = base_job(st, 2, L, 0.02);
  job.hub[0] = L + e;
  job.force[1] = P;
  job.moment[0] = T;
  double u[3], tw;
  if (run_static("offset", &job, u, &tw)) return;
  const TubeProps p = tube_props(a, c, t);
  const double d = P / (E * p.Iz) * (L * L * L / 3.0 + e * L * L + e * e * L) + P * L / (p.kappa_y * G_MOD * p.A);
  const double th = T * L / (G_MOD * (p.J_bredt + p.J_sv));
  printf("  hub offset %.0f mm: deflection %.6e vs %.6e m (%+.3f %%), twist %+.3f %% vs shell Bredt\n", e * 1e3, u[1],
         d, 100.0 * (u[1] / d - 1.0), 100.0 * (tw / th - 1.0));
  CHECK_REL(u[1], d, 0.01);
  CHECK_REL(tw, th, 0.005);
}

/* A uniform channel of length L (web h along z, flanges b along +y, wall t), its hub on the
 * shear centre and the torque T about x on it (st: its two stations, kept by the caller). */
static CcxBeamJob channel_job(CcxStation st[2], double L, double h, double b, double t, double T) {
  const double y[4] = {b, 0.0, 0.0, b}, z[4] = {h / 2, h / 2, -h / 2, -h / 2};
  for (int k = 0; k < 2; k++) open_station(&st[k], k * L, 4, y, z, t);
  CcxBeamJob job = base_job(st, 2, L, 0.02);
  job.hub[1] = -3.0 * b * b / (h + 6.0 * b); /* the shear centre */
  job.moment[0] = T;
  return job;
}

/* The channel's warping constant (sectorial, about its shear centre). */
static double channel_Cw(double h, double b, double t) {
  return t * b * b * b * h * h * (3.0 * b + 2.0 * h) / (12.0 * (6.0 * b + h));
}

/* Open channel (web 80 mm along z, flanges 40 mm along +y, 4 mm): both ends restrained against
 * warping (clamp, rigid spider), so the twist is below the free-warping T L/(G sum b t^3/3). */
static void test_channel(void) {
  const double L = 1.0, h = 0.08, b = 0.04, t = 0.004, T = 20.0;
  CcxStation st[2];
  CcxBeamJob job = channel_job(st, L, h, b, t, T);
  double u[3], tw;
  if (run_static("channel", &job, u, &tw)) return;
  const double J = (h + 2.0 * b) * t * t * t / 3.0, th_free = T * L / (G_MOD * J);
  /* Vlasov, both ends warping-restrained: theta = T/(G J) (L - 2 tanh(lambda L / 2) / lambda). */
  const double Gamma = channel_Cw(h, b, t);
  const double lam = sqrt(G_MOD * J / (E * Gamma));
  const double th_vlasov = T / (G_MOD * J) * (L - 2.0 * tanh(lam * L / 2.0) / lam);
  printf("  channel: twist %.6e rad; free warping TL/GJ = %.6e (ratio %.3f); Vlasov restrained %.6e (ratio %.3f)\n", tw,
         th_free, tw / th_free, th_vlasov, tw / th_vlasov);
  CHECK(isfinite(tw) && tw > 0.0);
  CHECK(tw < th_free);
}

/* Open V (two 60 mm legs at 90 degrees, 4 mm), hub merged with the apex node: the legs meet
 * at the shear centre, so there is no primary warping and the twist is close to the St Venant
 * T L/(G sum b t^3/3). Within 5 %: the free long edges make a plate strip about 0.63 t/b = 4 %
 * softer than b t^3/3 (as in 3D elasticity), and the clamped and rigid ends stiffen it by about
 * (6 cm)/L (measured at L = 0.5, 1, 2, 4 m); at 1 m the ends win: -2.1 % converged, -3.1 % on
 * this 20 mm mesh. */
static void test_vee(void) {
  const double L = 1.0, leg = 0.06, t = 0.004, T = 20.0, q = leg * sqrt(0.5);
  CcxStation st[2];
  const double y[3] = {-q, 0.0, q}, z[3] = {q, 0.0, q};
  for (int k = 0; k < 2; k++) open_station(&st[k], k * L, 3, y, z, t);
  CcxBeamJob job = base_job(st, 2, L, 0.02); /* hub at (L, 0, 0): the apex */
  job.moment[0] = T;
  double u[3], tw;
  if (run_static("vee", &job, u, &tw)) return;
  const double th_free = T * L / (G_MOD * 2.0 * leg * t * t * t / 3.0);
  printf("  vee: twist %.6e rad vs St Venant TL/GJ = %.6e (%+.3f %%)\n", tw, th_free, 100.0 * (tw / th_free - 1.0));
  CHECK_REL(tw, th_free, 0.05);
}

/* A free end (job.free_end): no spider, the load as consistent nodal forces on the end row.
 * Their resultant, summed here from the deck's *CLOAD lines and the end row's positions, is
 * exactly the hub's force and moment (a channel, the hub off the section, every component). */
static void test_free_end_loads(void) {
  const double L = 0.5, h = 0.08, b = 0.04, t = 0.004;
  CcxStation st[2];
  const double y[4] = {b, 0.0, 0.0, b}, z[4] = {h / 2, h / 2, -h / 2, -h / 2};
  for (int k = 0; k < 2; k++) open_station(&st[k], k * L, 4, y, z, t);
  CcxBeamJob job = base_job(st, 2, L, 0.01);
  job.free_end = 1;
  job.hub[1] = -0.013, job.hub[2] = 0.021;
  const double F[3] = {120.0, -250.0, 310.0}, M[3] = {17.0, -9.0, 4.0};
  memcpy(job.force, F, sizeof F);
  memcpy(job.moment, M, sizeof M);
  static CcxMeshInfo info;
  char *buf = NULL, err[256];
  size_t len;
  FILE *f = open_memstream(&buf, &len);
  CHECK(f && ccx_write_beam(f, &job, &info, err, sizeof err) == 0);
  if (f) fclose(f);
  CHECK(info.free_end && info.hub_node == 0 && info.nend == 2 * info.profile_divisions + 1);
  CHECK(buf && !strstr(buf, "B32") && strstr(buf, "no spider"));
  double sf[3] = {0, 0, 0}, sm[3] = {0, 0, 0};
  int lines = 0;
  const char *p = buf ? strstr(buf, "*CLOAD\n") : NULL;
  while (p && (p = strchr(p, '\n')) && p[1] == '*' && p[2] == '*') p++; /* the comment lines */
  for (; p && p[1] != '*'; p = strchr(p, '\n'), lines++) {
    int node, dof;
    double v;
    if (sscanf(p + 1, "%d, %d, %lf", &node, &dof, &v) != 3) break;
    int i = 0;
    while (i < info.nend && info.end_node[i] != node) i++;
    CHECK(i < info.nend && dof >= 1 && dof <= 3);
    if (i == info.nend) break;
    double fv[3] = {0, 0, 0}, r[3];
    fv[dof - 1] = v;
    for (int k = 0; k < 3; k++) r[k] = info.end_xyz[i][k] - job.hub[k], sf[k] += fv[k];
    sm[0] += r[1] * fv[2] - r[2] * fv[1];
    sm[1] += r[2] * fv[0] - r[0] * fv[2];
    sm[2] += r[0] * fv[1] - r[1] * fv[0];
    p++;
  }
  printf("  free end: %d nodal loads, resultant (%.6g, %.6g, %.6g) N, (%.6g, %.6g, %.6g) N m\n", lines, sf[0], sf[1],
         sf[2], sm[0], sm[1], sm[2]);
  CHECK(lines > 3 * info.nend / 2);
  for (int k = 0; k < 3; k++) {
    CHECK_NEAR(sf[k], F[k], 1e-9 * 400.0);
    CHECK_NEAR(sm[k], M[k], 1e-9 * 400.0);
  }
  free(buf);
}

/* Torsion of open sections with the tip free to warp (no spider; the torque as nodal forces):
 *  - a channel (h 80, b 40, t 4 mm, 1 m) against Vlasov's root-restrained, tip-free
 *    T/(G J) (L - tanh(lambda L) / lambda) (it lies between the both-restrained spider deck
 *    of test_channel and free warping);
 *  - a V (two 50 mm legs at 90 deg, 4 mm, 0.5 m), whose only warping is the thickness warping
 *    Cw = 2 b^3 t^3 / 36: against the same closed form with J = sum b t^3 / 3 and with J less
 *    0.105 t^4 per free edge (profile.h J_edge): the shells lie nearer the corrected J, which
 *    is why a torsion beam can take it (free_edge_correction). */
static void test_free_end_torsion(void) {
  {
    const double L = 1.0, h = 0.08, b = 0.04, t = 0.004, T = 20.0;
    CcxStation st[2];
    CcxBeamJob job = channel_job(st, L, h, b, t, T);
    job.free_end = 1;
    double u[3], tw;
    if (run_static("channel_free", &job, u, &tw)) return;
    const double J = (h + 2.0 * b) * t * t * t / 3.0;
    const double Gamma = channel_Cw(h, b, t);
    const double lam = sqrt(G_MOD * J / (E * Gamma));
    const double th = T / (G_MOD * J) * (L - tanh(lam * L) / lam);
    const double Je = J - 2.0 * 0.105 * pow(t, 4), lame = sqrt(G_MOD * Je / (E * Gamma));
    const double the = T / (G_MOD * Je) * (L - tanh(lame * L) / lame);
    printf("  channel, tip free: twist %.6e rad, Vlasov root-restrained tip-free %.6e (%+.3f %%), with J_edge %.6e "
           "(%+.3f %%), free warping %.6e\n",
           tw, th, 100.0 * (tw / th - 1.0), the, 100.0 * (tw / the - 1.0), T * L / (G_MOD * J));
    printf("  channel, tip free, the closed forms' twist against the shells': with J %+.2f %%, with J_edge %+.2f %%\n",
           100.0 * (th / tw - 1.0), 100.0 * (the / tw - 1.0)); /* as the vee's line (src/README.md's table) */
    CHECK(fabs(tw / the - 1.0) < fabs(tw / th - 1.0)); /* the shells nearer the free-edge correction */
    CHECK_REL(tw, th, 0.05); /* the spider deck against both-restrained Vlasov: +3.1 % (test_channel) */
    CHECK(tw > 0.03284 && tw < T * L / (G_MOD * J)); /* between both restrained and free warping */
  }
  {
    const double L = 0.5, leg = 0.05, t = 0.004, T = 20.0, q = leg * sqrt(0.5);
    CcxStation st[2];
    const double y[3] = {-q, 0.0, q}, z[3] = {q, 0.0, q};
    for (int k = 0; k < 2; k++) open_station(&st[k], k * L, 3, y, z, t);
    CcxBeamJob job = base_job(st, 2, L, 0.01);
    job.free_end = 1;
    job.moment[0] = T;
    double u[3], tw;
    if (run_static("vee_free", &job, u, &tw)) return;
    const double Cw = 2.0 * pow(leg * t, 3) / 36.0, J = 2.0 * leg * t * t * t / 3.0, Je = J - 2.0 * 0.105 * pow(t, 4);
    const double lam = sqrt(G_MOD * J / (E * Cw)), lame = sqrt(G_MOD * Je / (E * Cw));
    const double th = T / (G_MOD * J) * (L - tanh(lam * L) / lam), the = T / (G_MOD * Je) * (L - tanh(lame * L) / lame);
    printf("  vee, tip free: twist %.6e rad; Vlasov with the thickness warping %.6e (%+.3f %%), with J_edge %.6e "
           "(%+.3f %%); St Venant %.6e (%+.3f %%)\n",
           tw, th, 100.0 * (th / tw - 1.0), the, 100.0 * (the / tw - 1.0), T * L / (G_MOD * J),
           100.0 * (T * L / (G_MOD * J) / tw - 1.0));
    CHECK(fabs(the / tw - 1.0) < fabs(th / tw - 1.0));
    CHECK_REL(the, tw, 0.035);
  }
}

/* ---------------------------------------------------------------- writer, rejection, readers */

static char *write_mem(const CcxBeamJob *job, size_t *len, char *err, size_t errlen, int *rc) {
  char *buf = NULL;
  FILE *f = open_memstream(&buf, len);
  if (!f) return NULL;
  *rc = ccx_write_beam(f, job, NULL, err, errlen);
  fclose(f);
  return buf;
}

static void expect_reject(const CcxBeamJob *job, const char *needle) {
  char err[512] = "";
  size_t len;
  int rc = 0;
  char *buf = write_mem(job, &len, err, sizeof err, &rc);
  CHECK(rc == -1);
  CHECK_STR_CONTAINS(err, needle);
  free(buf);
}

static void test_writer(void) {
  CcxStation st[3];
  tube_station(&st[0], 0.0, 0.06, 0.04, 0.003);
  tube_station(&st[1], 0.5, 0.07, 0.04, 0.004);
  tube_station(&st[2], 1.0, 0.06, 0.04, 0.003);
  CcxBeamJob job = base_job(st, 3, 1.0, 0.05);
  job.force[2] = 100.0;
  job.moment[0] = -50.0;
  char err[512] = "";
  size_t n1, n2;
  int rc1 = -1, rc2 = -1;
  char *b1 = write_mem(&job, &n1, err, sizeof err, &rc1), *b2 = write_mem(&job, &n2, err, sizeof err, &rc2);
  CHECK(b1 && b2 && rc1 == 0 && rc2 == 0);
  CHECK(b1 && b2 && n1 == n2 && memcmp(b1, b2, n1) == 0);
  CHECK_STR_CONTAINS(b1, "*ELEMENT, TYPE=S8R");
  CHECK_STR_CONTAINS(b1, "TYPE=B32");
  CHECK_STR_CONTAINS(b1, "*BOUNDARY\nNCLAMP, 1, 6\n");
  CHECK_STR_CONTAINS(b1, "*CLOAD\n");
  CHECK_STR_CONTAINS(b1, ", 3, 100\n");
  CHECK_STR_CONTAINS(b1, ", 4, -50\n");
  CHECK_STR_CONTAINS(b1, "*NODE PRINT, NSET=NOUT\nU\n");
  CHECK(b1 && !strstr(b1, "-0,") && !strstr(b1, "-0\n"));
  CHECK(b1 && !strstr(b1, "*EQUATION"));
  free(b1);
  free(b2);
  /* the held-section variant: one *EQUATION block, two equations per node of each interior
   * corner row but the two anchors and one for the anchors, at most 12 entries a line */
  CcxBeamJob held = job;
  held.hold_section_plane = 1;
  char *bh = write_mem(&held, &n1, err, sizeof err, &rc1);
  CHECK(bh && rc1 == 0);
  if (bh) {
    const char *eq = strstr(bh, "*EQUATION\n");
    CHECK(eq != NULL && strstr(eq + 1, "*EQUATION") == NULL);
    int equations = 0, widest = 0;
    for (const char *l = eq ? strchr(eq, '\n') + 1 : bh; eq && *l && *l != '*'; l = strchr(l, '\n') + 1) {
      int commas = 0;
      for (const char *c = l; *c != '\n'; c++) commas += *c == ',';
      if (commas == 0) equations++;
      if (commas + 1 > widest) widest = commas + 1;
    }
    /* 20 axial divisions: 19 interior corner rows of 12 half-grid columns (a closed profile) */
    CHECK(equations == 19 * (2 * (12 - 2) + 1));
    CHECK(widest <= 12);
    free(bh);
  }

  CcxMeshInfo info;
  FILE *f = fopen("/dev/null", "w");
  CHECK(f && ccx_write_beam(f, &job, &info, err, sizeof err) == 0);
  if (f) fclose(f);
  /* 20 axial x (2 + 1 + 2 + 1) profile elements at 50 mm; one B32 spoke per end node (12). */
  CHECK(info.axial_divisions == 20 && info.profile_divisions == 6);
  CHECK(info.elements == 20 * 6 + 12);
  CHECK(info.nodes == 41 * 12 - 20 * 6 + 1 + 12);
  CHECK(info.hub_node == 41 * 12 - 20 * 6 + 1);
  CHECK_NEAR(info.probe_xyz[0][0], 1.0, 1e-12);
  CHECK_NEAR(info.probe_xyz[1][0], 1.0, 1e-12);
  CHECK_NEAR(hypot(info.probe_xyz[1][1] - info.probe_xyz[0][1], info.probe_xyz[1][2] - info.probe_xyz[0][2]),
             hypot(0.06, 0.04), 1e-12);

  CcxBeamJob bad = job;
  bad.nstation = 1;
  expect_reject(&bad, "at least 2 stations");
  CcxStation sb[3];
  memcpy(sb, st, sizeof st);
  bad = job;
  bad.station = sb;
  sb[1].n = 3;
  expect_reject(&bad, "station 1 has a different profile topology");
  sb[1] = st[1];
  sb[2].closed = 0;
  expect_reject(&bad, "station 2 has a different profile topology");
  sb[2] = st[2];
  sb[2].s = 0.5;
  expect_reject(&bad, "strictly increasing");
  sb[2] = st[2];
  sb[1].t[2] = 0.0;
  expect_reject(&bad, "thickness of segment 2");
  sb[1] = st[1];
  sb[1].y[1] = sb[1].y[0];
  sb[1].z[1] = sb[1].z[0];
  expect_reject(&bad, "zero length");
  sb[1] = st[1];
  sb[0].s = 0.1;
  expect_reject(&bad, "first station must be at s = 0");
  bad = job;
  bad.mesh_size = 0.0;
  expect_reject(&bad, "mesh_size must be > 0");
  bad.mesh_size = -0.01;
  expect_reject(&bad, "mesh_size must be > 0");
  bad = job;
  bad.ey[0] = 0.1;
  expect_reject(&bad, "not orthonormal");
  bad = job;
  bad.nmodes = 3;
  bad.density = 0.0;
  expect_reject(&bad, "density must be > 0");

  /* A hub on an end-section node (here a corner) is that node: no hub node, no spoke to it. */
  CcxBeamJob on = job;
  on.hub[1] = -0.03;
  on.hub[2] = -0.02;
  f = fopen("/dev/null", "w");
  CHECK(f && ccx_write_beam(f, &on, &info, err, sizeof err) == 0);
  if (f) fclose(f);
  CHECK(info.hub_node > 0 && info.hub_node <= 41 * 12 - 20 * 6);
  CHECK(info.nodes == 41 * 12 - 20 * 6 + 11);
  CHECK(info.elements == 20 * 6 + 11);
}

static void test_run_failures(void) {
  char err[1024] = "";
  /* A deck ccx rejects: the *ERROR line is reported. */
  char path[512];
  snprintf(path, sizeof path, "%s/bad.inp", tmpdir);
  FILE *f = fopen(path, "w");
  if (f) {
    fputs("*NODE\n1, 0, 0, 0\n*ELEMENT, TYPE=S8R\n1, 1, 2, 3, 4, 5, 6, 7, 8\n*STEP\n*STATIC\n*END STEP\n", f);
    fclose(f);
  }
  CHECK(ccx_run(tmpdir, "bad", err, sizeof err) == -1);
  CHECK_STR_CONTAINS(err, "*ERROR");
  CHECK(ccx_run(tmpdir, "nosuchjob", err, sizeof err) == -1);
  CHECK_STR_CONTAINS(err, "nosuchjob.inp");
  setenv("CTBARIG_CCX", "/nonexistent/ccx", 1);
  CHECK(ccx_run(tmpdir, "bad", err, sizeof err) == -1);
  CHECK_STR_CONTAINS(err, "cannot find the CalculiX solver");
  unsetenv("CTBARIG_CCX");
}

/* sample.dat: two displacement blocks (the last one counts), a Fortran exponent without 'E',
 * an eigenvalue table. */
static void test_readers(void) {
  const char *dat = "tests/data/ccx/sample.dat";
  char err[512] = "";
  const int nodes[3] = {7, 3, 7};
  double u[3][3];
  CHECK(ccx_read_displacements(dat, 3, nodes, u, err, sizeof err) == 0);
  CHECK_NEAR(u[0][0], 7.5e-3, 1e-15);
  CHECK_NEAR(u[0][1], -1.25e-4, 1e-15);
  CHECK_NEAR(u[0][2], 0.0, 1e-300);
  CHECK_NEAR(u[1][0], 3.0e-1, 1e-15);
  CHECK(fabs(u[1][2] - 1.234567e-101) < 1e-110);
  CHECK_NEAR(u[2][0], u[0][0], 0.0);
  const int missing[1] = {99};
  CHECK(ccx_read_displacements(dat, 1, missing, u, err, sizeof err) == -1);
  CHECK_STR_CONTAINS(err, "node 99");
  double hz[3];
  CHECK(ccx_read_frequencies(dat, 3, hz, err, sizeof err) == 0);
  CHECK_NEAR(hz[0], 49.37229, 1e-9);
  CHECK_NEAR(hz[2], 298.4129, 1e-9);
  CHECK(ccx_read_frequencies(dat, 4, hz, err, sizeof err) == -1);
  CHECK_STR_CONTAINS(err, "3 eigenfrequencies found, 4 wanted");
  CHECK(ccx_read_displacements("tests/data/ccx/nonexistent.dat", 1, nodes, u, err, sizeof err) == -1);
  CHECK_STR_CONTAINS(err, "cannot read");
}

static void remove_tmpdir(void) {
  DIR *d = opendir(tmpdir);
  if (d) {
    struct dirent *e;
    char path[1024];
    while ((e = readdir(d)))
      if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) {
        snprintf(path, sizeof path, "%s/%s", tmpdir, e->d_name);
        unlink(path);
      }
    closedir(d);
  }
  rmdir(tmpdir);
}

int main(void) {
  snprintf(tmpdir, sizeof tmpdir, "/tmp/ctbarig_ccx_XXXXXX");
  if (!mkdtemp(tmpdir)) {
    perror("mkdtemp");
    return 1;
  }
  struct timespec t0, t1;
  clock_gettime(CLOCK_MONOTONIC, &t0);
  test_writer();
  test_readers();
  test_run_failures();
  test_tube();
  test_frequencies();
  test_taper();
  test_hub_offset();
  test_channel();
  test_vee();
  test_free_end_loads();
  test_free_end_torsion();
  clock_gettime(CLOCK_MONOTONIC, &t1);
  printf("  ccx runs took %.1f s\n", (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec));
  if (!getenv("CTBARIG_KEEP_CCX")) remove_tmpdir();
  else printf("  decks kept in %s\n", tmpdir);
  return check_report("test_ccx");
}
