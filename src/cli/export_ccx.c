/* export_ccx.c (cli): `ctbarig export-ccx RIG.yaml DIR`: the rig as a CalculiX deck (the torsion
 * beam as S8R shells, or the whole CTBA on its wheel-travel or static-load rig), and with --run
 * CalculiX's result beside ctbarig's. The decks and result readers are in ccx/ccx*.c and
 * ccx/export_ccx*.c; this file is the command around them. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cli/cli.h"
#include "ccx/export_ccx.h"
#include "ccx/export_ccx_ctba.h"
#include "output/output.h"
#include "scenario/scenario.h"
#include "sim/sim.h"
#include "util/number.h"

static const char *const USAGE =
    "usage: ctbarig export-ccx RIG.yaml DIR [--mesh-size MM] [--modes N] [--nlgeom] [--run]\n"
    "                          [--set PATH=VALUE ...] [--include-root DIR] [--quiet]\n"
    "\n"
    "Writes the rig as a CalculiX deck to DIR/RIG.inp (DIR is created):\n"
    "  - a torsion beam rig: S8R shells on the profile midlines (a structured mesh from the same\n"
    "    profiles and stations), the same material, the clamped end fixed, the loaded end made\n"
    "    rigid by a spider of stiff B32 beams to a hub node, the rig's loads on the hub;\n"
    "  - a CTBA on a wheel_travel or static_load rig: the whole axle (the torsion beam as shells,\n"
    "    the arms, bushes, springs and pads), one step per point of the rig.\n"
    "\n"
    "options:\n"
    "  --mesh-size MM     element size of the shells, mm (default 10)\n"
    "  --modes N          a torsion beam rig: a *FREQUENCY step for the first N modes (1 to 50)\n"
    "                     instead of the static step; written to DIR/RIG_modes.inp\n"
    "  --nlgeom           the whole-axle deck geometrically nonlinear (NLGEOM steps: the springs'\n"
    "                     preload and gravity first, then the loads)\n"
    "  --run              run CalculiX (ccx, or $CTBARIG_CCX) in DIR and print its result beside\n"
    "                     ctbarig's: the KPI, the modes paired by kind, the whole axle's KPIs\n"
    "                     (also DIR/RIG_ccx.csv and RIG_ccx.json, a reference for compare:) or\n"
    "                     its static state\n"
    "  --set PATH=VALUE   override a value of the rig file; repeatable (see 'ctbarig run --help')\n"
    "  --include-root DIR every !include of the rig file must be inside DIR\n"
    "  --quiet            no warnings\n"
    "\n"
    "Exit status: 0 written (and run), 1 usage error, 2 invalid rig file or a rig this deck cannot\n"
    "model, 3 the deck could not be written or CalculiX (or the rig's run) failed.\n";

/* The options of export-ccx the moved code reads. */
typedef struct {
  const char *dir;  /* the output directory */
  double mesh_size; /* mm */
  int modes;        /* > 0 writes a *FREQUENCY step */
  int run_ccx;      /* run ccx and compare */
  int nlgeom;       /* the whole-axle deck geometrically nonlinear */
} Args;

/* Runs the model's test in memory: its KPIs and, if keep is not NULL, its channels (the
 * caller frees them; no output directory). */
static int run_in_memory(const Model *m, KpiSet *kpi, Channels *keep, char *err, size_t errlen) {
  Channels ch;
  ScenarioResult result;
  channels_init(&ch);
  err[0] = '\0';
  SimData *d = sim_create(m, err, errlen);
  int rc = !d || scenario_run(m, d, NULL, &ch, kpi, &result, err, errlen) || !result.settled ? -1 : 0;
  if (rc != 0 && !*err) snprintf(err, errlen, "the run did not settle");
  sim_free(d);
  if (keep) *keep = ch;
  else channels_free(&ch);
  return rc;
}

static int run_quietly(const Model *m, KpiSet *kpi, char *err, size_t errlen) {
  return run_in_memory(m, kpi, NULL, err, errlen);
}

/* DIR/RIG_ccx.EXT (its name into path) opened for writing: the file, or NULL with err "PATH:
 * cannot write: strerror". Its writes are checked when it is closed (output_fclose: "PATH:
 * write failed: strerror"). */
static FILE *open_output(const char *dir, const Model *m, const char *ext, char path[1200], char *err, size_t errlen) {
  snprintf(path, 1200, "%.900s/%s_ccx.%s", dir, m->rig, ext);
  FILE *f = fopen(path, "w");
  if (!f) snprintf(err, errlen, "%.900s: cannot write: %s", path, strerror(errno));
  return f;
}

/* DIR/RIG_ccx.csv (the rig's channels at every point, file units, from CalculiX) and
 * DIR/RIG_ccx.json (its KPIs): a reference a rig's compare block can use. */
static int write_ctba_points(const char *dir, const Model *m, const CcxCtbaPoint *p, const CcxCtbaKpis *k, char *err,
                             size_t errlen) {
  char path[1200];
  const double R = 180.0 / M_PI;
  FILE *f = open_output(dir, m, "csv", path, err, errlen);
  if (!f) return -1;
  fprintf(f, "travel_input [mm],wheel_centre_z_L [mm],wheel_centre_z_R [mm],roll_angle [deg],actuator_force_L [N],"
             "actuator_force_R [N],roll_torque [N m],trailing_arm_axial_force_L [N],trailing_arm_axial_force_R [N],"
             "toe_L [deg],toe_R [deg],camber_L [deg],camber_R [deg]\n");
  for (int i = 0; i < m->test.points; i++)
    fprintf(f, "%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g\n", 1e3 * p[i].input,
            1e3 * p[i].z[0], 1e3 * p[i].z[1], R * p[i].roll, p[i].force[0], p[i].force[1], p[i].torque,
            p[i].axial_force[0], p[i].axial_force[1], R * p[i].toe[0], R * p[i].toe[1], R * p[i].camber[0],
            R * p[i].camber[1]);
  if (output_fclose(f, path, err, errlen)) return -1;
  f = open_output(dir, m, "json", path, err, errlen);
  if (!f) return -1;
  const int opp = m->test.travel == TRAVEL_OPPOSITE;
  fprintf(f, "{\n  \"source\": \"CalculiX, ctbarig export-ccx --run\",\n  \"kpi\": {\n");
  if (opp)
    fprintf(f, "    \"roll_stiffness_Nm_per_deg\": %.10g,\n    \"roll_steer_deg_per_deg\": %.10g,\n"
               "    \"roll_camber_deg_per_deg\": %.10g,\n", k->roll_stiffness, k->roll_steer, k->roll_camber);
  else
    fprintf(f, "    \"wheel_rate_N_per_mm\": %.10g,\n    \"ride_steer_deg_per_mm\": %.10g,\n"
               "    \"ride_camber_deg_per_mm\": %.10g,\n", k->wheel_rate, k->ride_steer, k->ride_camber);
  fprintf(f, "    \"trailing_arm_axial_force_p2p_N\": %.10g,\n    \"trailing_arm_axial_force_p2p_R_N\": %.10g\n  }\n}\n",
          k->axial_force_p2p[0], k->axial_force_p2p[1]);
  return output_fclose(f, path, err, errlen);
}

/* DIR/RIG_ccx.json for a static-load job: CalculiX's state against the design position, in
 * file units, its KPI under the rig's name (a reference a compare block's summary can use). */
static int write_static_json(const char *dir, const Model *m, int nlgeom, const CcxCtbaStatic *c, char *err,
                             size_t errlen) {
  char path[1200];
  const double R = 180.0 / M_PI;
  FILE *f = open_output(dir, m, "json", path, err, errlen);
  if (!f) return -1;
  const int rot = m->test.probe_is_rotation;
  fprintf(f, "{\n  \"source\": \"CalculiX, whole axle, %s (ctbarig export-ccx --run)\",\n  \"kpi\": {\"%s\": %.10g},\n",
          nlgeom ? "NLGEOM" : "linear", rot ? "twist_angle_deg" : "tip_displacement_mm", c->probe_along * (rot ? R : 1e3));
  fprintf(f, "  \"from_design\": {\"toe_L_deg\": %.10g, \"toe_R_deg\": %.10g, \"camber_L_deg\": %.10g, "
             "\"camber_R_deg\": %.10g,\n", R * c->toe[0], R * c->toe[1], R * c->camber[0], R * c->camber[1]);
  fprintf(f, "    \"tip_dx_mm\": %.10g, \"tip_dy_mm\": %.10g, \"tip_dz_mm\": %.10g, \"tip_rx_deg\": %.10g, "
             "\"tip_ry_deg\": %.10g, \"tip_rz_deg\": %.10g,\n", 1e3 * c->probe_u[0], 1e3 * c->probe_u[1],
          1e3 * c->probe_u[2], R * c->probe_rot[0], R * c->probe_rot[1], R * c->probe_rot[2]);
  fprintf(f, "    \"wheel_centre_x_L_mm\": %.10g, \"wheel_centre_x_R_mm\": %.10g, \"track_change_mm\": %.10g, "
             "\"actuator_force_L_N\": %.10g, \"actuator_force_R_N\": %.10g}\n}\n", 1e3 * c->centre_x[0],
          1e3 * c->centre_x[1], 1e3 * c->track_change, c->actuator_force[0], c->actuator_force[1]);
  return output_fclose(f, path, err, errlen);
}

/* One row of the static-load comparison: the difference in the row's unit, and in per cent of
 * CalculiX's value where that is not a mere rounding residue (>= 1 % of the largest value of
 * its kind, `scale`). */
static void static_row(const char *name, const char *unit, double ours, double theirs, double scale) {
  printf("%-28s %-5s %14.6g %14.6g %12.4g", name, unit, ours, theirs, ours - theirs);
  if (fabs(theirs) >= 0.01 * scale && theirs != 0.0) printf(" %+8.2f%%\n", 100 * (ours / theirs - 1));
  else printf(" %9s\n", "-");
}

/* The static-load comparison: like with like, both from the design position. */
static void print_static(const Model *m, const CcxCtbaExport *x, const CcxCtbaStatic *o, const CcxCtbaStatic *c) {
  const double R = 180.0 / M_PI;
  double sa = 0.0, sd = 0.0, sf = 0.0; /* the largest CalculiX angle, displacement and force */
  for (int k = 0; k < 3; k++) sa = fmax(sa, fabs(c->probe_rot[k])), sd = fmax(sd, fabs(c->probe_u[k]));
  for (int w = 0; w < 2; w++) {
    sa = fmax(sa, fmax(fabs(c->toe[w]), fabs(c->camber[w])));
    sd = fmax(sd, fmax(fabs(c->centre_x[w]), fabs(c->centre_z[w])));
    sf = fmax(sf, fabs(c->actuator_force[w]));
  }
  sd = fmax(sd, fabs(c->track_change));
  const int nl = x->job.nlgeom;
  printf("compared: the settled state against the design position: ctbarig's from the rig's run (its last row;\n"
         "toe and camber less their design values), CalculiX's from its %s (the pads at the design height, the\n"
         "rig's %d load%s at %s point%s)%s\n", nl ? "NLGEOM steps (1: the springs' preload and gravity, 2: the loads)" : "linear step",
         m->nload, m->nload == 1 ? "" : "s", m->nload == 1 ? "its" : "their", m->nload == 1 ? "" : "s",
         !nl && (x->preloaded || x->gravity) ? "; NOT like with like: the rig's gravity and spring preload are not in the deck" : "");
  printf("%-28s %-5s %14s %14s %12s %9s\n", "quantity", "unit", "ctbarig", "CalculiX", "diff", "diff %");
  static const char *const side[2] = {"L", "R"};
  char name[48];
  for (int w = 0; w < 2; w++) snprintf(name, sizeof name, "toe_%s change", side[w]), static_row(name, "deg", R * o->toe[w], R * c->toe[w], R * sa);
  for (int w = 0; w < 2; w++)
    snprintf(name, sizeof name, "camber_%s change", side[w]), static_row(name, "deg", R * o->camber[w], R * c->camber[w], R * sa);
  static const char *const ax[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; k++) snprintf(name, sizeof name, "tip_d%s", ax[k]), static_row(name, "mm", 1e3 * o->probe_u[k], 1e3 * c->probe_u[k], 1e3 * sd);
  for (int k = 0; k < 3; k++)
    snprintf(name, sizeof name, "tip_r%s", ax[k]), static_row(name, "deg", R * o->probe_rot[k], R * c->probe_rot[k], R * sa);
  if (m->test.probe_is_rotation) static_row("twist_angle_deg (KPI)", "deg", R * o->probe_along, R * c->probe_along, R * sa);
  else static_row("tip_displacement_mm (KPI)", "mm", 1e3 * o->probe_along, 1e3 * c->probe_along, 1e3 * sd);
  for (int w = 0; w < 2; w++)
    snprintf(name, sizeof name, "wheel_centre_x_%s", side[w]), static_row(name, "mm", 1e3 * o->centre_x[w], 1e3 * c->centre_x[w], 1e3 * sd);
  for (int w = 0; w < 2; w++)
    snprintf(name, sizeof name, "wheel_centre_z_%s", side[w]), static_row(name, "mm", 1e3 * o->centre_z[w], 1e3 * c->centre_z[w], 1e3 * sd);
  static_row("track_change", "mm", 1e3 * o->track_change, 1e3 * c->track_change, 1e3 * sd);
  for (int w = 0; w < 2; w++)
    snprintf(name, sizeof name, "actuator_force_%s", side[w]), static_row(name, "N", o->actuator_force[w], c->actuator_force[w], sf);
}

/* --run of a static-load job: CalculiX, then the rig in memory, side by side. */
static int run_static(const Args *a, const Model *m, const CcxCtbaExport *x, const CcxCtbaInfo *info) {
  char err[1024] = "", dat[1200];
  snprintf(dat, sizeof dat, "%s/%s.dat", a->dir, m->rig);
  CcxCtbaStatic fe, ours;
  KpiSet kpi = {0};
  Channels ch;
  channels_init(&ch);
  int rc = ccx_run(a->dir, m->rig, err, sizeof err) || export_ccx_ctba_static_result(x, info, dat, &fe, err, sizeof err) ||
           write_static_json(a->dir, m, x->job.nlgeom, &fe, err, sizeof err) || run_in_memory(m, &kpi, &ch, err, sizeof err) ||
           export_ccx_ctba_static_of_run(x, &ch, &ours, err, sizeof err);
  channels_free(&ch);
  if (rc) {
    fprintf(stderr, "ctbarig: %s\n", err);
    return EXIT_RUN;
  }
  print_static(m, x, &ours, &fe);
  return 0;
}

/* `ctbarig export-ccx` for a CTBA on the wheel travel rig or under a static load on its pads:
 * the whole-axle deck, and with --run the rig's KPIs (or its state) from CalculiX beside
 * ctbarig's. */
static int command_export_ctba(const Args *a, const Model *m) {
  static CcxCtbaExport x; /* large: stations and steps */
  CcxCtbaInfo info;
  char err[1024];
  if (a->modes) {
    fprintf(stderr, "ctbarig: --modes applies to a torsion beam rig, not to the whole-axle deck\n");
    return EXIT_INPUT;
  }
  if (export_ccx_ctba_job(m, a->mesh_size * 1e-3, a->nlgeom, &x, err, sizeof err)) {
    fprintf(stderr, "ctbarig: %s\n", err);
    return EXIT_INPUT;
  }
  if (mkdir(a->dir, 0777) != 0 && errno != EEXIST) {
    fprintf(stderr, "ctbarig: %s: cannot create: %s\n", a->dir, strerror(errno));
    return EXIT_RUN;
  }
  if (ccx_write_ctba_file(a->dir, m->rig, &x.job, &info, err, sizeof err)) {
    fprintf(stderr, "ctbarig: %s\n", err);
    return EXIT_RUN;
  }
  char steps[160];
  if (x.static_load)
    snprintf(steps, sizeof steps, "%d %s step%s: the pads at the design height, the rig's %d load%s", x.job.nstep,
             a->nlgeom ? "NLGEOM" : "linear", x.job.nstep == 1 ? "" : "s", m->nload, m->nload == 1 ? "" : "s");
  else
    snprintf(steps, sizeof steps, "%d %s steps for the rig's %d points", x.job.nstep, a->nlgeom ? "NLGEOM" : "linear",
             m->test.points);
  printf("%s/%s.inp: whole axle, %d nodes, %d elements (torsion beam %d x %d S8R shells, mesh size %g mm), %s%s%s\n",
         a->dir, m->rig, info.nodes, info.elements, info.shell.axial_divisions, info.shell.profile_divisions,
         a->mesh_size, steps, x.bush_tangent ? "; bush tables as their tangent at 0" : "",
         a->nlgeom && x.spring_tangent ? "; spring tables as their tangent at the design length" : "");
  if (a->nlgeom && x.gravity)
    printf("gravity: the torsion beam's shell weighs its sheet density (the model's beam nodes: %.6g kg)\n",
           x.beam_mass);
  if (!a->nlgeom && (x.preloaded || x.gravity))
    printf("note: the deck is linear and has no %s%s%s; compare with --set test.gravity=[0,0,0] "
           "--set model.ctba.spring.preload=0%s\n",
           x.preloaded ? "spring preload" : "", x.preloaded && x.gravity ? " and no " : "", x.gravity ? "gravity" : "",
           x.static_load ? "" : " at a small test.amplitude");
  if (!a->run_ccx) return 0;
  if (x.static_load) return run_static(a, m, &x, &info);
  char dat[1200];
  snprintf(dat, sizeof dat, "%s/%s.dat", a->dir, m->rig);
  CcxCtbaKpis fe;
  KpiSet kpi = {0};
  CcxCtbaPoint *pts = calloc((size_t)m->test.points, sizeof *pts);
  if (!pts || ccx_run(a->dir, m->rig, err, sizeof err) || export_ccx_ctba_result(&x, &info, dat, pts, &fe, err, sizeof err) ||
      write_ctba_points(a->dir, m, pts, &fe, err, sizeof err) || run_quietly(m, &kpi, err, sizeof err)) {
    fprintf(stderr, "ctbarig: %s\n", err[0] ? err : "out of memory");
    free(pts);
    return EXIT_RUN;
  }
  free(pts);
  const int opp = m->test.travel == TRAVEL_OPPOSITE;
  const struct { const char *name; double value; } rows[] = {
      {opp ? "roll_stiffness_Nm_per_deg" : "wheel_rate_N_per_mm", opp ? fe.roll_stiffness : fe.wheel_rate},
      {"trailing_arm_axial_force_p2p_N", fe.axial_force_p2p[0]},
      {"trailing_arm_axial_force_p2p_R_N", fe.axial_force_p2p[1]},
      {opp ? "roll_steer_deg_per_deg" : "ride_steer_deg_per_mm", opp ? fe.roll_steer : fe.ride_steer},
      {opp ? "roll_camber_deg_per_deg" : "ride_camber_deg_per_mm", opp ? fe.roll_camber : fe.ride_camber}};
  printf("%-34s %14s %14s %9s\n", "KPI", "ctbarig", "CalculiX", "diff");
  for (size_t i = 0; i < sizeof rows / sizeof rows[0]; i++) {
    const Kpi *k = kpi_find(&kpi, rows[i].name);
    if (!k) continue;
    printf("%-34s %14.6g %14.6g %+8.2f%%\n", rows[i].name, k->value, rows[i].value, 100 * (k->value / rows[i].value - 1));
  }
  return 0;
}

/* `ctbarig export-ccx`: the deck, its mesh facts, and with --run the FE result. */
static int command_export_ccx(const Args *a, const Model *m) {
  if (m->nwheel == 2 && (m->test.type == TEST_WHEEL_TRAVEL || m->test.type == TEST_STATIC_LOAD))
    return command_export_ctba(a, m);
  if (a->nlgeom) {
    fprintf(stderr, "ctbarig: --nlgeom applies to the whole-axle deck of a CTBA wheel-travel rig, not to a "
                    "torsion beam rig\n");
    return EXIT_INPUT;
  }
  CcxExport x;
  CcxMeshInfo info;
  char err[1024], job[MODEL_NAME + 16];
  if (export_ccx_job(m, a->modes, a->mesh_size * 1e-3, &x, err, sizeof err)) {
    fprintf(stderr, "ctbarig: %s\n", err);
    return EXIT_INPUT;
  }
  snprintf(job, sizeof job, "%s%s", m->rig, a->modes ? "_modes" : "");
  if (mkdir(a->dir, 0777) != 0 && errno != EEXIST) {
    fprintf(stderr, "ctbarig: %s: cannot create: %s\n", a->dir, strerror(errno));
    return EXIT_RUN;
  }
  if (ccx_write_beam_file(a->dir, job, &x.job, &info, err, sizeof err)) {
    fprintf(stderr, "ctbarig: %s\n", err);
    return EXIT_RUN;
  }
  if (info.free_end)
    printf("%s/%s.inp: %d nodes, %d elements (%d x %d S8R shells, mesh size %g mm), the s = L end free to warp "
           "(no spider)\n", a->dir, job, info.nodes, info.elements, info.axial_divisions, info.profile_divisions,
           a->mesh_size);
  else
    printf("%s/%s.inp: %d nodes, %d elements (%d x %d S8R shells, mesh size %g mm), hub node %d\n", a->dir, job,
           info.nodes, info.elements, info.axial_divisions, info.profile_divisions, a->mesh_size, info.hub_node);
  if (!a->run_ccx) return 0;
  char dat[1200];
  snprintf(dat, sizeof dat, "%s/%s.dat", a->dir, job);
  if (ccx_run(a->dir, job, err, sizeof err)) {
    fprintf(stderr, "ctbarig: %s\n", err);
    return EXIT_RUN;
  }
  if (a->modes) {
    double fe[50], hz[50], share[50][6];
    const int n = a->modes > 50 ? 50 : a->modes;
    if (ccx_read_frequencies(dat, n, fe, err, sizeof err) || scenario_linear_modes(m, n, hz, share, err, sizeof err)) {
      fprintf(stderr, "ctbarig: %s\n", err);
      return EXIT_RUN;
    }
    /* Side by side in order, with what each mode mostly is (ctbarig: kinetic-energy shares;
     * CalculiX: the free end's motion). */
    printf("%4s %12s %-22s %13s %-22s %8s\n", "mode", "ctbarig [Hz]", "", "CalculiX [Hz]", "", "diff");
    for (int k = 0; k < n; k++) {
      ModeKind theirs;
      if (export_ccx_mode_kind(&x, &info, dat, k, &theirs, err, sizeof err)) {
        fprintf(stderr, "ctbarig: %s\n", err);
        return EXIT_RUN;
      }
      const ModeKind ours = export_mode_kind_of_shares(share[k]);
      printf("%4d %12.5g %-22s %13.5g %-22s %+7.2f%%%s\n", k + 1, hz[k], export_mode_kind_name(ours), fe[k],
             export_mode_kind_name(theirs), 100 * (hz[k] / fe[k] - 1), ours == theirs ? "" : "  (kinds differ)");
    }
    return 0;
  }
  double fe;
  KpiSet kpi = {0};
  if (export_ccx_result(&x, &info, dat, &fe, err, sizeof err) || run_quietly(m, &kpi, err, sizeof err)) {
    fprintf(stderr, "ctbarig: %s\n", err);
    return EXIT_RUN;
  }
  const char *name = x.load_is_moment ? "twist_angle_deg" : "tip_displacement_mm";
  const double scale = x.load_is_moment ? 180.0 / M_PI : 1e3;
  const Kpi *k = kpi_find(&kpi, name);
  if (!k) {
    fprintf(stderr, "ctbarig: the run has no KPI %s\n", name);
    return EXIT_RUN;
  }
  printf("%s: ctbarig %.6g, CalculiX %.6g, diff %+.2f%%\n", name, k->value, fe * scale,
         100 * (k->value / (fe * scale) - 1));
  return 0;
}

enum { OPT_MESH_SIZE = CLI_OPT_OWN, OPT_MODES, OPT_NLGEOM, OPT_RUN };

/* --mesh-size MM or --modes N: 0, or EXIT_USAGE after the message. */
static int number_option(const char *command, int modes, const char *text, Args *a) {
  double v = 0.0;
  const int bad = number_parse(text, &v) != 0;
  if (bad || !(v > 0) || v > 1e4 || (modes && (v != floor(v) || v > 50)))
    return cli_usage_error(command, "--%s needs %s, got '%s'", modes ? "modes" : "mesh-size",
                           modes ? "a whole number from 1 to 50" : "a size in mm", text);
  if (modes) a->modes = (int)v;
  else a->mesh_size = v;
  return 0;
}

int cli_export_ccx(int argc, char **argv) {
  static const struct option options[] = {CLI_RIG_OPTIONS,
                                          {"mesh-size", required_argument, NULL, OPT_MESH_SIZE},
                                          {"modes", required_argument, NULL, OPT_MODES},
                                          {"nlgeom", no_argument, NULL, OPT_NLGEOM},
                                          {"run", no_argument, NULL, OPT_RUN},
                                          {0}};
  CliRig r = {0};
  Args a = {NULL, 10.0, 0, 0, 0};
  int rc = 0, c;
  optind = 0;
  while ((c = cli_rig_getopt(&r, argc, argv, options, USAGE, &rc)) != -1) {
    if (c == OPT_MESH_SIZE || c == OPT_MODES) rc = number_option(argv[0], c == OPT_MODES, optarg, &a);
    else if (c == OPT_NLGEOM) a.nlgeom = 1;
    else if (c == OPT_RUN) a.run_ccx = 1;
    else if (c == 1 && !a.dir) a.dir = optarg;
    else if (c == 1) rc = cli_usage_error(argv[0], "a rig file and a directory, got also '%s'", optarg);
  }
  if (r.help) {
    free(r.sets);
    return 0;
  }
  if (rc == 0 && !a.dir) rc = cli_usage_error(argv[0], "needs an output directory");
  Model *m = rc ? NULL : cli_load_model(&r);
  if (rc == 0) rc = m ? command_export_ccx(&a, m) : EXIT_INPUT;
  model_free(m);
  free(r.sets);
  return rc;
}
