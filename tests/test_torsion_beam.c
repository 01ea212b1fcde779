/* test_torsion_beam.c: the torsion beam template and its CalculiX cross-check.
 *  - the reference beam expands into the paper's 5 + 1 + 5 elements, and its lumped mass is
 *    the steel of its profiles (integrated here from the channel geometry, independently);
 *  - a vertical force through the centroid of a sideways channel twists it by
 *    F e L / (G J), e the centroid-to-shear-centre distance (closed form for a channel);
 *  - bad profiles and regions are rejected with FILE:LINE:COL;
 *  - ctbarig against a CalculiX S8R shell model written from the same rig data: the static
 *    bending test of the reference beam within the paper's own error (3.7 %), the shell mesh
 *    converged, and static torsion of a uniform open section within the paper's 4.4 %. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

#include "check.h"
#include "rig_run.h"
#include "model/model.h"
#include "model/profile.h"
#include "model/warping_memo.h"
#include "ccx/export_ccx.h"
#include "scenario/scenario.h"
#include "sim/sim.h"
#include "spec/spec.h"

#define RIGS CTBARIG_SOURCE_DIR "/rigs/"

static Model *compile(const char *rig, const char *const *sets, int nset) { return rig_compile(rig, sets, nset); }

/* The rig's test in memory into ch and kpi; 1 when it ran and settled. */
static int run(const Model *m, Channels *ch, KpiSet *kpi) {
  ScenarioResult res;
  return rig_run(m, ch, kpi, &res);
}

/* The rig's KPI `name`, NAN on failure. */
static double run_kpi(const Model *m, const char *name) {
  Channels ch;
  KpiSet kpi = {0};
  const double v = run(m, &ch, &kpi) ? kpi_find(&kpi, name)->value : NAN;
  channels_free(&ch);
  return v;
}

/* Midline length of the rig file's flared channel (web, flange legs at `flare` deg). */
static double channel_length(double web, double flange) { return web + 2.0 * flange; }

static void test_template(void) {
  Model *m = compile(RIGS "torsion_beam_bending.yaml", NULL, 0);
  CHECK(m != NULL);
  if (!m) return;
  CHECK(m->nbeam == 1 && m->beam[0].thin_walled && m->nelem == 11 && m->nbody == 12);
  const double want_L[11] = {50, 50, 50, 50, 50, 600, 50, 50, 50, 50, 50};
  for (int e = 0; e < 11; e++) CHECK_NEAR(m->elem[e].L * 1e3, want_L[e], 1e-9);
  /* Mass: rho t times the midline area. Along a transition the web goes linearly from 100 to
   * 30 mm, the legs (80 mm, their length does not change under the flare interpolation to
   * first order; integrate exactly below) from flare 8 to 25 deg. */
  const double rho = 7850.0, t = 0.006;
  double area = 0.6 * channel_length(0.030, 0.080); /* the constant region */
  const int N = 2000;
  for (int i = 0; i < N; i++) { /* one transition, midpoint rule on the interpolated points */
    const double u = (i + 0.5) / N, deg = M_PI / 180.0;
    const double web = 0.100 + u * (0.030 - 0.100);
    /* leg end points interpolated between the two profiles, as the model does */
    const double y0 = 0.050 + 0.080 * sin(8 * deg), z0 = 0.080 * cos(8 * deg);
    const double y1 = 0.015 + 0.080 * sin(25 * deg), z1 = 0.080 * cos(25 * deg);
    const double ty = y0 + u * (y1 - y0), tz = z0 + u * (z1 - z0);
    area += 2.0 * (0.25 / N) * (web + 2.0 * hypot(ty - web / 2, tz));
  }
  double mass = 0;
  for (int b = 0; b < m->nbody; b++) mass += m->body[b].mass;
  printf("reference torsion beam: %.6f kg (geometry %.6f kg)\n", mass, rho * t * area);
  CHECK_REL(mass, rho * t * area, 2e-3); /* elements sample the section at mid-station */
  model_free(m);
}

static void test_offset_twist(void) {
  /* Uniform channel, web h = 60 mm vertical, flanges b = 40 mm, t = 4 mm, 1000 mm long,
   * warping free, the centroid on the beam axis; 200 N down at the tip, on the axis. */
  const double h = 0.060, b = 0.040, t = 0.004, L = 1.0, F = 200.0, G = 210e9 / 2.6;
  /* J with the free-edge correction (the default): Roark's 0.105 t^4 off each flange tip */
  const double yc = b * b / (h + 2 * b), ys = 3 * b * b / (h + 6 * b), J = (h + 2 * b) * t * t * t / 3 - 0.21 * pow(t, 4);
  char offset[128];
  snprintf(offset, sizeof offset, "model.profiles=[{name: c, shape: channel, web: 60, flange: 40, thickness: 4, "
                                  "rotate: 90, offset: [%.9g, 0]}]", yc * 1e3);
  const char *sets[] = {offset,
                        "model.torsion_beams.tb.to=[0, -450, 0]",
                        "model.torsion_beams.tb.regions=[{type: constant, length: 1000, elements: 4, stations: [c]}]",
                        "model.torsion_beams.tb.warping=free",
                        "test.loads=[{node: tb.end, force: [0, 0, -200]}]"};
  Model *m = compile(RIGS "torsion_beam_bending.yaml", sets, 5);
  CHECK(m != NULL);
  if (!m) return;
  /* the compiled element sees the centroid on the axis and the shear centre e behind it */
  CHECK_NEAR(m->elem[0].centroid[0], 0.0, 1e-9);
  CHECK_REL(fabs(m->elem[0].shear_centre[0]), yc + ys, 1e-6);
  Channels ch;
  KpiSet kpi = {0};
  CHECK(run(m, &ch, &kpi));
  const double *last = ch.data + (ch.rows - 1) * (size_t)ch.nchan;
  /* tip rotation about the beam axis (world -y): rotation vector y component, negated */
  const double twist = -last[channels_find(&ch, "tip_ry")];
  const double want = F * (yc + ys) * L / (G * J);
  printf("channel loaded through its centroid: twist %.6f rad (F e L / GJ = %.6f rad)\n", twist, want);
  CHECK_REL(fabs(twist), want, 1e-2);
  channels_free(&ch);
  model_free(m);
}

/* Warping per end against Vlasov's closed forms (rigid warping shear, warping_shear: false):
 * a uniform channel (web h = 60 mm, flanges b = 40 mm, t = 4 mm, L = 1000 mm), root clamped
 * and restrained, 200 N m at the tip, lambda = sqrt(G J / (E Cw)),
 *   tip free:        theta(x) = T/(G J) [x - (sinh(lambda L) - sinh(lambda (L - x))) / (lambda cosh(lambda L))]
 *   tip restrained:  theta(L) = T/(G J) [L - 2 tanh(lambda L / 2) / lambda],
 *                    theta(L/2) = theta(L) / 2 (symmetry),
 * with J = (h + 2 b) t^3 / 3 - 2 x 0.105 t^4 (the free-edge correction, the default) and Cw = t b^3 h^2 (3 b + 2 h) / (12 (6 b + h)) (Timoshenko &
 * Gere) by hand. The whole beam's stiffness, the twist at mid-span from the elements'
 * equivalent GJ in series, and the time-domain run's tip twist, each within 0.5 %. */
static void test_warping_per_end(void) {
  const double h = 0.060, b = 0.040, t = 0.004, L = 1.0, T = 200.0, E = 210e9, G = E / 2.6;
  const double J = (h + 2 * b) * t * t * t / 3 - 0.21 * pow(t, 4), Cw = t * b * b * b * h * h * (3 * b + 2 * h) / (12 * (6 * b + h));
  const double lam = sqrt(G * J / (E * Cw));
  const double free_L = T / (G * J) * (L - tanh(lam * L) / lam);
  const double free_half = T / (G * J) * (L / 2 - (sinh(lam * L) - sinh(lam * L / 2)) / (lam * cosh(lam * L)));
  const double both_L = T / (G * J) * (L - 2 * tanh(lam * L / 2) / lam);
  static const char *const ends[2] = {"model.torsion_beams.tb.warping={start: restrained, end: free}",
                                      "model.torsion_beams.tb.warping=restrained"};
  const double want_L[2] = {free_L, both_L}, want_half[2] = {free_half, both_L / 2};
  for (int c = 0; c < 2; c++) {
    const char *sets[] = {"model.profiles=[{name: c, shape: channel, web: 60, flange: 40, thickness: 4}]",
                          "model.torsion_beams.tb.to=[0, -450, 0]",
                          "model.torsion_beams.tb.regions=[{type: constant, length: 1000, elements: 10, stations: [c]}]",
                          "model.torsion_beams.tb.warping_shear=false", ends[c],
                          "model.torsion_beams.tb.large_twist=false"}; /* the linear theory, at 26-37 deg */
    Model *m = compile(RIGS "torsion_beam_torsion.yaml", sets, 6);
    CHECK(m != NULL);
    if (!m) continue;
    const ModelBeam *beam = &m->beam[0];
    CHECK(beam->warping_end[0] == 1 && beam->warping_end[1] == (c == 1));
    CHECK(m->body[beam->first_body + beam->elements].warping_free == (c == 0));
    double half = 0.0; /* rad per N m over the first five elements */
    for (int e = 0; e < 5; e++) half += 1.0 / m->elem[beam->first_elem + e].k[3];
    const double tip = run_kpi(m, "twist_angle_deg") * M_PI / 180;
    printf("channel, root restrained, tip %s: tip twist %.6f rad (Vlasov %.6f, %+.3f %%), beam %.6f rad, "
           "mid-span %.6f rad (Vlasov %.6f, %+.3f %%); free warping T L / G J = %.6f rad\n",
           c ? "restrained" : "free", tip, want_L[c], 100 * (tip / want_L[c] - 1), T / beam->torsion_Nm_rad,
           T * half, want_half[c], 100 * (T * half / want_half[c] - 1), T * L / (G * J));
    CHECK_REL(T / beam->torsion_Nm_rad, want_L[c], 0.005);
    CHECK_REL(T * half, want_half[c], 0.005);
    CHECK_REL(tip, want_L[c], 0.005);
    model_free(m);
  }
  /* a clamp at mid-span welds the section there: its warping is restrained too (the tip free) */
  const char *sets[] = {"model.profiles=[{name: c, shape: channel, web: 60, flange: 40, thickness: 4}]",
                        "model.torsion_beams.tb.to=[0, -450, 0]",
                        "model.torsion_beams.tb.regions=[{type: constant, length: 1000, elements: 10, stations: [c]}]",
                        "model.torsion_beams.tb.warping_shear=false", ends[0],
                        "model.supports=[{type: clamp, node: tb.start}, {type: clamp, node: tb.node5}]"};
  Model *m = compile(RIGS "torsion_beam_torsion.yaml", sets, 6);
  CHECK(m != NULL);
  if (m) {
    const ModelBeam *beam = &m->beam[0];
    CHECK(beam->warping_welds == 1 && !m->body[beam->first_body + 5].warping_free);
    /* the outer half is a root-restrained, tip-free cantilever of L/2 */
    double outer = 0.0;
    for (int e = 5; e < 10; e++) outer += 1.0 / m->elem[beam->first_elem + e].k[3];
    const double want = T / (G * J) * (L / 2 - tanh(lam * L / 2) / lam);
    printf("clamped at mid-span: the outer half twists %.6f rad (Vlasov %.6f, %+.3f %%)\n", T * outer, want,
           100 * (T * outer / want - 1));
    CHECK_REL(T * outer, want, 0.005);
    model_free(m);
  }
}

typedef struct {
  const char *yaml_profile; /* the profiles list */
  const char *regions;
  int line, col;
  const char *message;
} BadProfile;

static void test_bad_profiles(void) {
  static const char *const head =
      "rig: bad\n"
      "model:\n"
      "  materials: [{name: steel, E: 210000, nu: 0.3, density: 7.85e-6}]\n";
  static const char *const tail =
      "  torsion_beams:\n"
      "    - name: tb\n"
      "      from: [0, 0, 0]\n"
      "      to: [0, -300, 0]\n"
      "      z_axis: [0, 0, 1]\n"
      "      material: steel\n"
      "%s"
      "  supports: [{type: clamp, node: tb.start}]\n"
      "test: {type: modes, count: 1}\n";
  static const char *const ok_regions =
      "      regions: [{type: constant, length: 300, stations: [p]}]\n";
  static const BadProfile cases[] = {
      /* a bow tie: segment 2 crosses segment 0 */
      {"  profiles:\n    - name: p\n      shape: polyline\n      thickness: 2\n"
       "      points: [[0, 0], [40, 40], [40, 0], [0, 40]]\n",
       NULL, 8, 34, "bad profile: segment 2 intersects segment 0"},
      {"  profiles:\n    - {name: p, shape: channel, web: 60, flange: 40, thickness: 0}\n", NULL, 5, 65,
       "thickness must be > 0"},
      {"  profiles:\n    - {name: p, shape: channel, web: 60, flange: 40, thickness: -3}\n", NULL, 5, 65,
       "thickness must be > 0"},
      {"  profiles:\n    - name: p\n      shape: polyline\n      thickness: [4, 8]\n"
       "      points: [[0, 0], [40, 0], [40, 5]]\n",
       NULL, 8, 24, "segment 1: thickness 0.008 m exceeds its length 0.005 m"},
      {"  profiles:\n    - {name: p, shape: channel, web: 60, flange: 40, thickness: 4}\n",
       "      regions: [{type: transition, length: 300, stations: []}]\n", 12, 59,
       "a transition region with no stations"},
      {"  profiles:\n    - {name: p, shape: channel, web: 60, flange: 40, thickness: 4}\n",
       "      regions: [{type: transition, length: 300, stations: [p]}]\n", 12, 59,
       "a transition region needs at least 2 stations"},
      {"  profiles:\n    - {name: p, shape: channel, web: 60, flange: 40, thickness: 4}\n",
       "      regions: [{type: constant, length: 250, stations: [p]}]\n", 12, 16,
       "the region lengths add up to 250 mm"},
      /* the warping key: per end, each restrained or free */
      {"  profiles:\n    - {name: p, shape: channel, web: 60, flange: 40, thickness: 4}\n",
       "      warping: {start: restrained, tip: free}\n      regions: [{type: constant, length: 300, stations: [p]}]\n",
       12, 36, "unknown key 'tip'"},
      {"  profiles:\n    - {name: p, shape: channel, web: 60, flange: 40, thickness: 4}\n",
       "      warping: {end: loose}\n      regions: [{type: constant, length: 300, stations: [p]}]\n", 12, 22,
       "loose"},
      {"  profiles:\n    - {name: p, shape: channel, web: 60, flange: 40, thickness: 4}\n",
       "      warping: [free]\n      regions: [{type: constant, length: 300, stations: [p]}]\n", 12, 16,
       "expected restrained, free or {start: restrained|free, end: restrained|free}"},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    char yaml[2048], body[1024], where[64];
    snprintf(body, sizeof body, tail, cases[i].regions ? cases[i].regions : ok_regions);
    snprintf(yaml, sizeof yaml, "%s%s%s", head, cases[i].yaml_profile, body);
    SpecError err;
    Spec *spec = spec_load_string("bad.yaml", yaml, &err);
    CHECK(spec != NULL);
    if (!spec) continue;
    Model *m = model_compile(spec, &err);
    CHECK(m == NULL);
    snprintf(where, sizeof where, "bad.yaml:%d:%d: ", cases[i].line, cases[i].col);
    CHECK(strncmp(err.msg, where, strlen(where)) == 0);
    CHECK_STR_CONTAINS(err.msg, cases[i].message);
    if (strncmp(err.msg, where, strlen(where)) != 0) fprintf(stderr, "  case %zu: %s\n", i, err.msg);
    model_free(m);
    spec_free(spec);
  }
}

/* CalculiX's KPI for one rig, in KPI units; hold: the shells' sections held rigid in their
 * planes (CcxBeamJob.hold_section_plane: no distortion). */
static double ccx_kpi_held(const Model *m, double mesh, const char *dir, const char *job, int hold, int *ok) {
  CcxExport x;
  CcxMeshInfo info;
  char err[1024], dat[600];
  double fe = NAN;
  *ok = export_ccx_job(m, 0, mesh, &x, err, sizeof err) == 0;
  x.job.hold_section_plane = hold;
  *ok = *ok && ccx_write_beam_file(dir, job, &x.job, &info, err, sizeof err) == 0 &&
        ccx_run(dir, job, err, sizeof err) == 0;
  snprintf(dat, sizeof dat, "%s/%s.dat", dir, job);
  if (*ok) *ok = export_ccx_result(&x, &info, dat, &fe, err, sizeof err) == 0;
  if (!*ok) fprintf(stderr, "ccx: %s\n", err);
  return fe * (x.load_is_moment ? 180.0 / M_PI : 1e3);
}

static double ccx_kpi(const Model *m, double mesh, const char *dir, const char *job, int *ok) {
  return ccx_kpi_held(m, mesh, dir, job, 0, ok);
}

static void test_against_calculix(void) {
  char dir[] = "/tmp/ctbarig_test_tb_XXXXXX";
  if (!mkdtemp(dir)) return;
  int ok;
  Model *m = compile(RIGS "torsion_beam_bending.yaml", NULL, 0);
  CHECK(m != NULL);
  if (!m) return;
  const double ours = run_kpi(m, "tip_displacement_mm");
  const double fe10 = ccx_kpi(m, 0.010, dir, "bend10", &ok);
  CHECK(ok);
  const double fe20 = ccx_kpi(m, 0.020, dir, "bend20", &ok);
  CHECK(ok);
  printf("bending, 200 N: ctbarig %.5f mm, CalculiX %.5f mm (20 mm mesh %.5f, %+.3f %%), %+.2f %%\n", ours,
         fe10, fe20, 100 * (fe20 / fe10 - 1), 100 * (ours / fe10 - 1));
  CHECK_REL(ours, fe10, 0.037);   /* the paper's own error */
  CHECK_REL(fe20, fe10, 0.005);   /* the shell model is converged */
  model_free(m);

  /* Torsion of a uniform open section (the reference beam's centre profile all along). */
  const char *sets[] = {"model.torsion_beams.tb.regions=[{type: constant, length: 1100, elements: 11, stations: [centre]}]"};
  m = compile(RIGS "torsion_beam_torsion.yaml", sets, 1);
  CHECK(m != NULL);
  if (!m) return;
  const double twist = run_kpi(m, "twist_angle_deg");
  const double fe = ccx_kpi(m, 0.010, dir, "torsion", &ok);
  CHECK(ok);
  printf("torsion of the uniform centre profile, 200 N m: ctbarig %.5f deg, CalculiX %.5f deg, %+.2f %%\n",
         twist, fe, 100 * (twist / fe - 1));
  CHECK_REL(twist, fe, 0.044);    /* the paper's own error */
  model_free(m);
  /* The same with J = sum b t^3 / 3 (printed only: src/README.md's table of the free-edge correction). */
  const char *sets_plain[] = {sets[0], "model.torsion_beams.tb.free_edge_correction=false"};
  m = compile(RIGS "torsion_beam_torsion.yaml", sets_plain, 2);
  CHECK(m != NULL);
  if (!m) return;
  printf("torsion of the uniform centre profile, J without the free-edge correction: %+.2f %%\n",
         100 * (run_kpi(m, "twist_angle_deg") / fe - 1));
  model_free(m);

  /* Torsion of the reference beam (250 mm transitions): the taper terms of the warping
   * strain; without them -15.5 %. With J less 0.105 t^4 per free edge (the default) -2.1 %,
   * with sum b t^3 / 3 -3.8 %: the measurement the default rests on (src/README.md). With the
   * (experimental, not default) distortional mode of the transitions' sections -0.7 %. */
  m = compile(RIGS "torsion_beam_torsion.yaml", NULL, 0);
  CHECK(m != NULL);
  if (!m) return;
  const double twist_default = run_kpi(m, "twist_angle_deg");
  const double fe_ref = ccx_kpi(m, 0.010, dir, "torsion_ref", &ok);
  CHECK(ok);
  model_free(m);
  const char *plain_J[] = {"model.torsion_beams.tb.free_edge_correction=false"};
  m = compile(RIGS "torsion_beam_torsion.yaml", plain_J, 1);
  CHECK(m != NULL);
  if (!m) return;
  const double twist_plain = run_kpi(m, "twist_angle_deg");
  printf("torsion of the reference beam, 200 N m: ctbarig %.5f deg, CalculiX %.5f deg, %+.2f %% (J without the "
         "free-edge correction %.5f deg, %+.2f %%)\n",
         twist_default, fe_ref, 100 * (twist_default / fe_ref - 1), twist_plain, 100 * (twist_plain / fe_ref - 1));
  CHECK_REL(twist_default, fe_ref, 0.025); /* issue 15 aims at 2 %: rigid sections miss it */
  CHECK(fabs(twist_default / fe_ref - 1) < fabs(twist_plain / fe_ref - 1));
  model_free(m);
  const char *distorting[] = {"model.torsion_beams.tb.distortion=true"};
  m = compile(RIGS "torsion_beam_torsion.yaml", distorting, 1);
  CHECK(m != NULL);
  if (!m) return;
  const double twist_ref = run_kpi(m, "twist_angle_deg");
  printf("torsion of the reference beam with the distortional mode (distortion: true), 200 N m: ctbarig %.5f deg, "
         "%+.2f %%\n", twist_ref, 100 * (twist_ref / fe_ref - 1));
  CHECK_REL(twist_ref, fe_ref, 0.02); /* issue 15's aim, 2 % */
  model_free(m);
  /* The distortion: the same shells with every section held rigid in its plane (no distortion,
   * free warping) are 1.7 % stiffer, and the beam without its distortional mode
   * (`distortion: false`) agrees with them within 1 % (-0.5 %); the mode relieves the beam by
   * about what holding the sections stiffens the shells. */
  m = compile(RIGS "torsion_beam_torsion.yaml", NULL, 0);
  CHECK(m != NULL);
  if (!m) return;
  const double twist_rigid = twist_default;
  const double fe_held = ccx_kpi_held(m, 0.010, dir, "torsion_held", 1, &ok);
  CHECK(ok);
  printf("torsion of the reference beam, sections held in their planes: CalculiX %.5f deg (%+.2f %% against the "
         "free shells), ctbarig %+.2f %% without the distortion (%.5f deg; with it %+.2f %% against the free "
         "shells, the mode's relief %+.2f %%)\n",
         fe_held, 100 * (fe_held / fe_ref - 1), 100 * (twist_rigid / fe_held - 1), twist_rigid,
         100 * (twist_ref / fe_ref - 1), 100 * (twist_ref / twist_rigid - 1));
  CHECK_REL(twist_rigid, fe_held, 0.01);
  CHECK(fe_held < 0.99 * fe_ref);     /* distortion: more than 1 % of the shells' twist */
  CHECK(twist_ref > 1.01 * twist_rigid); /* and of the beam's */
  model_free(m);
  /* The same end torque moves the free end's axis sideways (along x, the profiles' y) by the
   * shear-centre offset and, in the transitions, by the lateral bending of the taper strain
   * (the time-domain rows' twist coupling): CalculiX's hub 0.773 mm/deg (README), 0.947 mm/deg
   * without the coupling. The uniform beam's elements have none. */
  m = compile(RIGS "torsion_beam_torsion.yaml", NULL, 0);
  CHECK(m != NULL);
  if (!m) return;
  Channels ch;
  KpiSet kpi = {0};
  CHECK(run(m, &ch, &kpi));
  const double dx = 1e3 * ch.data[(ch.rows - 1) * (size_t)ch.nchan + (size_t)channels_find(&ch, "tip_dx")];
  const double tw = kpi_find(&kpi, "twist_angle_deg")->value;
  printf("reference beam, 200 N m: the free end's axis %.4f mm sideways per degree of twist (CalculiX 0.773)\n",
         fabs(dx / tw));
  CHECK_REL(fabs(dx / tw), 0.773, 0.01);
  CHECK_REL(tw, 7.6776, 0.001); /* rigid sections (the default; 7.8015 with the distortional mode);
                                  * 7.6887 before the centre region took the thickness warping (mode5) */
  channels_free(&ch);
  model_free(m);
  /* The same with the distortional mode, which is then in every solve of the grid (the
   * couplings too): 0.7681 mm/deg when the couplings kept rigid sections' */
  m = compile(RIGS "torsion_beam_torsion.yaml", distorting, 1);
  CHECK(m != NULL);
  if (!m) return;
  KpiSet kpi_d = {0};
  CHECK(run(m, &ch, &kpi_d));
  const double dx_d = 1e3 * ch.data[(ch.rows - 1) * (size_t)ch.nchan + (size_t)channels_find(&ch, "tip_dx")];
  const double tw_d = kpi_find(&kpi_d, "twist_angle_deg")->value;
  printf("reference beam with the distortional mode, 200 N m: the free end's axis %.4f mm sideways per degree of "
         "twist (CalculiX 0.773)\n", fabs(dx_d / tw_d));
  CHECK_REL(fabs(dx_d / tw_d), 0.773, 0.01);
  channels_free(&ch);
  model_free(m);
  m = compile(RIGS "torsion_beam_torsion.yaml", sets, 1);
  CHECK(m != NULL);
  if (!m) return;
  for (int e = 0; e < m->nelem; e++)
    for (int j = 0; j < 3; j++) CHECK(m->elem[e].twist_coupling[j] == 0.0);
  model_free(m);
  char cmd[300];
  snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
  if (system(cmd) != 0) fprintf(stderr, "could not remove %s\n", dir);
}

/* ctbarig's and CalculiX's first N modes of a modes rig; 1 on success. */
enum { N = 6 };
typedef struct {
  double hz[N], share[N][6], fe[N];
  ModeKind ours[N], theirs[N];
} Modes;

static int modes_both(const Model *m, const char *dir, Modes *r) {
  char err[1024], dat[600];
  CcxExport x;
  CcxMeshInfo info;
  int ok = scenario_linear_modes(m, N, r->hz, r->share, err, sizeof err) == 0 &&
           export_ccx_job(m, N, 0.010, &x, err, sizeof err) == 0 &&
           ccx_write_beam_file(dir, "modes", &x.job, &info, err, sizeof err) == 0 &&
           ccx_run(dir, "modes", err, sizeof err) == 0;
  snprintf(dat, sizeof dat, "%s/modes.dat", dir);
  ok = ok && ccx_read_frequencies(dat, N, r->fe, err, sizeof err) == 0;
  for (int k = 0; ok && k < N; k++) {
    r->ours[k] = export_mode_kind_of_shares(r->share[k]);
    ok = export_ccx_mode_kind(&x, &info, dat, k, &r->theirs[k], err, sizeof err) == 0;
  }
  if (!ok) fprintf(stderr, "modes: %s\n", err);
  return ok;
}

/* Modes against CalculiX *FREQUENCY on the same shell model.
 *  - uniform open section (the centre profile all along, 44 elements): the first four modes,
 *    lateral bending + torsion coupled through the shear-centre offset, vertical bending and
 *    torsion, of the same kind and within the aim of 3 %: this needs the warping degree of
 *    freedom and the mass at the centroid of the modal model;
 *  - the reference beam: its two vertical bending modes within 3 %, and, with the taper terms
 *    of the warping strain in the modal model (their parts in 1, y, z on the axial and bending
 *    rows: they couple the lateral bending to the torsion), modes 1 to 4 and 6 in order within
 *    3 % (mode 5, lateral bending, is -5.0 %; modes 3 and 4, lateral bending + torsion about
 *    evenly, are named differently by the energy shares and by CalculiX's free end, so only
 *    their frequencies are compared). */
static void test_modes_against_calculix(void) {
  char dir[] = "/tmp/ctbarig_test_tbm_XXXXXX";
  if (!mkdtemp(dir)) return;
  Modes r;
  const char *uniform[] = {"model.torsion_beams.tb.regions=[{type: constant, length: 1100, elements: 44, stations: [centre]}]"};
  Model *m = compile(RIGS "torsion_beam_modes.yaml", uniform, 1);
  CHECK(m != NULL);
  if (m && modes_both(m, dir, &r)) {
    for (int k = 0; k < 4; k++) {
      printf("uniform beam mode %d (%s): ctbarig %.4f Hz, CalculiX %.4f Hz (%s), %+.2f %%\n", k + 1,
             export_mode_kind_name(r.ours[k]), r.hz[k], r.fe[k], export_mode_kind_name(r.theirs[k]),
             100 * (r.hz[k] / r.fe[k] - 1));
      CHECK(r.ours[k] == r.theirs[k]);
      CHECK_REL(r.hz[k], r.fe[k], 0.03);
    }
  } else {
    CHECK(0);
  }
  model_free(m);

  m = compile(RIGS "torsion_beam_modes.yaml", NULL, 0);
  CHECK(m != NULL);
  int vertical = 0;
  if (m && modes_both(m, dir, &r)) {
    for (int k = 0, j = 0; k < N; k++) {
      if (r.ours[k] != MODE_VERTICAL) continue;
      while (j < N && r.theirs[j] != MODE_VERTICAL) j++;
      CHECK(j < N);
      if (j >= N) break;
      printf("reference beam, vertical bending: ctbarig %.4f Hz, CalculiX %.4f Hz (its mode %d), %+.2f %%\n",
             r.hz[k], r.fe[j], j + 1, 100 * (r.hz[k] / r.fe[j] - 1));
      CHECK_REL(r.hz[k], r.fe[j], 0.03);
      vertical++;
      j++;
    }
  }
  CHECK(vertical == 2); /* the first six hold two vertical bending modes */
  if (m && vertical == 2) {
    static const int agree[] = {0, 1, 2, 3, 4, 5}; /* mode 5 since the centre's thickness warping (mode5) */
    for (size_t i = 0; i < sizeof agree / sizeof agree[0]; i++) {
      const int k = agree[i];
      printf("reference beam mode %d (%s): ctbarig %.4f Hz, CalculiX %.4f Hz (%s), %+.2f %%\n", k + 1,
             export_mode_kind_name(r.ours[k]), r.hz[k], r.fe[k], export_mode_kind_name(r.theirs[k]),
             100 * (r.hz[k] / r.fe[k] - 1));
      CHECK_REL(r.hz[k], r.fe[k], 0.03);
    }
  }
  model_free(m);
  char cmd[300];
  snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
  if (system(cmd) != 0) fprintf(stderr, "could not remove %s\n", dir);
}

/* A clamped-free channel (web 60, flanges 40, t 4 mm, 1000 mm, 40 elements) against CalculiX
 * shells with the tip free (no spider: the deck built as the physical case is). With the tip
 * free to warp in ctbarig's modal model too, all six modes in order within 2 %; with the tip
 * held (what the modal model did before a free end had a warping coordinate) the coupled
 * lateral-torsional modes are far too high. */
static void test_free_tip_modes(void) {
  char dir[] = "/tmp/ctbarig_test_tbf_XXXXXX";
  if (!mkdtemp(dir)) return;
  const char *sets[] = {"model.profiles=[{name: c, shape: channel, web: 60, flange: 40, thickness: 4}]",
                        "model.torsion_beams.tb.to=[0, -450, 0]",
                        "model.torsion_beams.tb.regions=[{type: constant, length: 1000, elements: 40, stations: [c]}]",
                        "model.torsion_beams.tb.warping={start: restrained, end: free}"};
  Model *m = compile(RIGS "torsion_beam_modes.yaml", sets, 4);
  Modes r;
  CHECK(m != NULL);
  if (m && modes_both(m, dir, &r)) {
    for (int k = 0; k < N; k++) {
      printf("free-tip channel mode %d (%s): ctbarig %.4f Hz, CalculiX without the spider %.4f Hz, %+.2f %%\n", k + 1,
             scenario_mode_kind(r.share[k]), r.hz[k], r.fe[k], 100 * (r.hz[k] / r.fe[k] - 1));
      CHECK_REL(r.hz[k], r.fe[k], 0.02);
    }
    /* the tip held in ctbarig: its lateral-torsional modes against the same free-tip shells */
    const char *held[] = {sets[0], sets[1], sets[2], "model.torsion_beams.tb.warping=restrained"};
    Model *h = compile(RIGS "torsion_beam_modes.yaml", held, 4);
    double hz[N], share[N][6];
    char err[256];
    CHECK(h && scenario_linear_modes(h, N, hz, share, err, sizeof err) == 0);
    /* the held tip's modes 2, 3, 5, 6 are the free tip's lateral-torsional 2, 3, 4, 6 */
    static const int held_k[4] = {1, 2, 4, 5}, free_k[4] = {1, 2, 3, 5};
    double worst = 0.0;
    for (int i = 0; h && i < 4; i++) {
      const double err_held = hz[held_k[i]] / r.fe[free_k[i]] - 1;
      printf("  tip held: %s %.4f Hz against the shells' %.4f Hz, %+.2f %%\n", scenario_mode_kind(share[held_k[i]]),
             hz[held_k[i]], r.fe[free_k[i]], 100 * err_held);
      worst = fmax(worst, err_held);
    }
    CHECK(worst > 0.05); /* what a held tip costs */
    model_free(h);
  } else {
    CHECK(0);
  }
  model_free(m);
  char cmd[300];
  snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
  if (system(cmd) != 0) fprintf(stderr, "could not remove %s\n", dir);
}

/* The distortional mode's frame (profile_frame_response) against beam theory: a straight strip
 * (2a = 100 mm, t = 4 mm) under the self-equilibrated load q = x^2 - a^2/3 across it bends as a
 * free-free Euler-Bernoulli beam of E t^3 / (12 (1 - nu^2)): M = (x^2 - a^2)^2 / 12, so
 * q.K^-1.q = int M^2 / EI dx = 256 a^9 / (315 144 EI) (the load's work on the sampled mode over
 * the mode's stiffness, independent of its scale), within 0.1 % (the frame elements are
 * cubic); a load with resultants only (uniform, linear) has no distortional part. And the
 * distortion vanishes where the beam does not taper: a uniform beam's elements are the same
 * bytes with and without it. */
static void test_distortion_frame(void) {
  const double a = 0.05, t = 0.004, E = 210e9, nu = 0.3, EI = E * t * t * t / (12 * (1 - nu * nu));
  static const double gx[3] = {0.1127016653792583, 0.5, 0.8872983346207417}, gw[3] = {5.0 / 18, 8.0 / 18, 5.0 / 18};
  const double yz[4] = {-a, 0.01, a, 0.01};
  Profile p;
  profile_polyline(&p, 2, yz, t, 0);
  double q[3], flat[3] = {1, 1, 1}, lin[3];
  for (int i = 0; i < 3; i++) {
    const double x = -a + 2 * a * gx[i];
    q[i] = x * x - a * a / 3, lin[i] = x;
  }
  static ProfileFrame fr;
  char msg[256];
  CHECK(profile_frame_response(&p, E, nu, q, &fr, msg, sizeof msg) == 0);
  double work = 0.0;
  for (int j = 0; j < PROFILE_FRAME_SUB; j++)
    for (int i = 0; i < 3; i++) {
      const double x = -a + 2 * a * (j + gx[i]) / PROFILE_FRAME_SUB;
      work += 2 * a / PROFILE_FRAME_SUB * gw[i] * (x * x - a * a / 3) * fr.dn[3 * j + i];
    }
  const double want = 256 * pow(a, 9) / (315.0 * 144 * EI);
  printf("distortion frame, strip under x^2 - a^2/3: q.K^-1.q %.6e, beam theory %.6e (%+.3f %%)\n", work * work / fr.k,
         want, 100 * (work * work / fr.k / want - 1));
  CHECK_REL(work * work / fr.k, want, 1e-3);
  CHECK(profile_frame_response(&p, E, nu, flat, &fr, msg, sizeof msg) == 1);
  CHECK(profile_frame_response(&p, E, nu, lin, &fr, msg, sizeof msg) == 1);
  const char *uniform[] = {"model.torsion_beams.tb.regions=[{type: constant, length: 1100, elements: 11, stations: [centre]}]",
                           "model.torsion_beams.tb.distortion=false"};
  Model *with = compile(RIGS "torsion_beam_torsion.yaml", uniform, 1), *without = compile(RIGS "torsion_beam_torsion.yaml", uniform, 2);
  CHECK(with && without && with->nelem == without->nelem);
  if (with && without && with->nelem == without->nelem)
    CHECK(memcmp(with->elem, without->elem, (size_t)with->nelem * sizeof *with->elem) == 0);
  model_free(with), model_free(without);
}

/* The warping memo (src/model/warping_memo.c): a study compiles one axle once per test; the
 * second test's beam comes from the memo with exactly the bytes a solve gives, and a design that
 * changes the beam is solved again. */
static int same_beams(const Model *a, const Model *b) {
  if (a->nelem != b->nelem || a->nbeam != b->nbeam) return 0;
  for (int i = 0; i < a->nbeam; i++)
    if (a->beam[i].torsion_Nm_rad != b->beam[i].torsion_Nm_rad ||
        a->beam[i].torsion_free_Nm_rad != b->beam[i].torsion_free_Nm_rad)
      return 0;
  return memcmp(a->elem, b->elem, (size_t)a->nelem * sizeof *a->elem) == 0;
}

static void test_warping_memo(void) {
  const char *const thin[] = {"model.profiles.centre.thickness=5.5", "model.profiles.end.thickness=5.5"};
  warping_memo_enable(0);
  Model *parallel0 = compile(RIGS "ctba_parallel_wheel_travel.yaml", NULL, 0);
  Model *thin0 = compile(RIGS "ctba_parallel_wheel_travel.yaml", thin, 2);
  warping_memo_enable(1);
  const unsigned long h0 = warping_memo_hits();
  Model *opposite = compile(RIGS "ctba_opposite_wheel_travel.yaml", NULL, 0); /* solved, remembered */
  const unsigned long h1 = warping_memo_hits();
  Model *parallel = compile(RIGS "ctba_parallel_wheel_travel.yaml", NULL, 0); /* the same beam */
  const unsigned long h2 = warping_memo_hits();
  Model *thin1 = compile(RIGS "ctba_parallel_wheel_travel.yaml", thin, 2); /* another beam */
  const unsigned long h3 = warping_memo_hits();
  CHECK(parallel0 && thin0 && opposite && parallel && thin1);
  if (parallel0 && thin0 && opposite && parallel && thin1) {
    CHECK(h1 == h0 && h2 == h1 + 1 && h3 == h2);
    CHECK(same_beams(parallel, parallel0));
    CHECK(same_beams(thin1, thin0));
    CHECK(!same_beams(thin1, parallel0));
    printf("warping memo: hits %lu (opposite) %lu (parallel, same axle) %lu (thinner wall); elements identical "
           "with and without: %d, %d\n",
           h1 - h0, h2 - h1, h3 - h2, same_beams(parallel, parallel0), same_beams(thin1, thin0));
  }
  model_free(parallel0), model_free(thin0), model_free(opposite), model_free(parallel), model_free(thin1);
}

int main(void) {
  test_warping_memo();
  test_template();
  test_distortion_frame();
  test_offset_twist();
  test_warping_per_end();
  test_bad_profiles();
  test_against_calculix();
  test_modes_against_calculix();
  test_free_tip_modes();
  return check_report("test_torsion_beam");
}
