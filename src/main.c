/* main.c: the ctbarig command line.
 *
 *   ctbarig run RIG.yaml [--out DIR] [--set path=value ...] [--quiet] [--frames] [--video]
 *   ctbarig check RIG.yaml [--set path=value ...]
 *
 * The flow of a run is the flow of the data: rig file -> Spec (+ --set) -> Model ->
 * SimData + scenario -> Channels/KPIs -> DIR/{channels.csv, summary.json, run.log}.
 * Input errors print one line "FILE:LINE:COL: what is wrong" and exit 2 without output. */
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <sys/stat.h>
#include <unistd.h>
#include <math.h>

#include <jansson.h>

#include "channels/channels.h"
#include "model/model.h"
#include "output/export_ccx.h"
#include "output/export_ccx_ctba.h"
#include "output/output.h"
#include "output/plot.h"
#include "render/render.h"
#include "render/video.h"
#include "scenario/scenario.h"
#include "sim/sim.h"
#include "spec/spec.h"
#include "compare/command.h"
#include "study/study.h"
#include "util/file.h"
#include "util/number.h"

#define EXIT_INPUT 2    /* the rig file or the command line is wrong */
#define EXIT_RUN 3      /* the simulation failed or did not settle */

static const char *const USAGE =
    "usage: ctbarig COMMAND [options]\n"
    "\n"
    "Headless multibody test rig for twist-beam rear axles (coupled torsion beam axles).\n"
    "\n"
    "commands:\n"
    "  run RIG.yaml     run the rig's test and write its outputs (see 'ctbarig run --help')\n"
    "  check RIG.yaml   validate the rig file (and --set overrides) without running it\n"
    "  section RIG.yaml print the properties of every profile and of every torsion-beam element\n"
    "  export-ccx RIG.yaml DIR [--mesh-size MM] [--modes N] [--nlgeom] [--run]\n"
    "                   write the rig's torsion beam as a CalculiX shell model (S8R on the\n"
    "                   profile midlines, the same clamp and load) to DIR/RIG.inp, or for a\n"
    "                   CTBA on a wheel_travel or static_load rig the whole axle (--nlgeom:\n"
    "                   geometrically nonlinear); --modes N writes a *FREQUENCY step instead;\n"
    "                   --run runs ccx and prints its result beside ctbarig's\n"
    "  compare RESULT REFERENCE.csv --x NAME --tol NAME=TOL ...\n"
    "                   a run (or CSV) against reference curves: max and RMS error per\n"
    "                   channel, overlay plots, compare.json, junit.xml (see 'ctbarig compare --help')\n"
    "  study STUDY.yaml [--out DIR] [--jobs N] [--shard I/N] [--slurm] ...\n"
    "                   a design study: every design of the study file through its rigs, in\n"
    "                   parallel; results.csv, sensitivities, plots, optimisation (see\n"
    "                   'ctbarig study --help'); 'study merge DIR... --out DIR' merges shards\n"
    "  help             this text\n"
    "\n"
    "Rig files are YAML in mm, N, N mm, deg, kg, s and MPa; see README.md for every key.\n"
    "Exit status: 0 success, 1 usage error, 2 invalid rig file, 3 run failed or did not settle.\n";

static const char *const RUN_USAGE =
    "usage: ctbarig run RIG.yaml [--out DIR] [--set PATH=VALUE ...] [--quiet] [--frames] [--video]\n"
    "       ctbarig check RIG.yaml [--set PATH=VALUE ...]\n"
    "\n"
    "options:\n"
    "  --out DIR          output directory (default: out/RIGNAME). Written as DIR.partial and\n"
    "                     renamed to DIR when the run ends; DIR/summary.json 'status' says\n"
    "                     ok, not_settled or failed, or pass or fail for a rig with a compare\n"
    "                     block (its reports and overlay plots in DIR/compare/).\n"
    "  --set PATH=VALUE   override a value of the rig file before validation; repeatable.\n"
    "                     PATH is dotted: map keys, list indexes from 0, or the 'name' of a\n"
    "                     list item, e.g. --set model.beams.beam.elements=16\n"
    "                     --set model.beams.0.to=[500,0,0] --set test.step=0.0005\n"
    "                     Every part of PATH but the last must exist.\n"
    "  --quiet            no progress line\n"
    "  --include-root DIR every !include of the rig file (after symbolic links and ..) must be\n"
    "                     inside DIR: for rig files one does not trust, e.g. in CI\n"
    "  --no-compare       skip the rig's compare block (for studies that change the model)\n"
    "  --frames           render the rig (OpenGL, off-screen) to DIR/frames/frame_000001.png ...:\n"
    "                     one frame per recorded row (per quasi-static point), or at the rig's\n"
    "                     render: fps of simulated time; size, camera, deformation scale and\n"
    "                     background from its render: block; also frames/contact_sheet.png\n"
    "                     (up to six key frames, labelled with their simulated time)\n"
    "  --video            --frames and frames/video.mp4 (ffmpeg, if on PATH; render: fps\n"
    "                     frames/s, or 10 for one frame per point); without ffmpeg a warning\n"
    "                     on stderr and in run.log, not a failure\n"
    "\n"
    "outputs in DIR:\n"
    "  channels.csv       one column per channel, header 'name [unit]'\n"
    "  summary.json       rig, status, kpi (name -> number), units, solver settings, settle\n"
    "                     test, steps, wall time\n"
    "  run.log            what the run did\n"
    "  plots/             the rig's plots (outputs: plots:, or its test type's), PNG and SVG\n"
    "  frames/            with --frames: frame_000001.png ... (the rig rendered, 1280 x 720),\n"
    "                     contact_sheet.png; with --video also video.mp4\n";

typedef struct {
  const char *command;
  const char *rig;
  const char *out;
  const char *include_root; /* --include-root: includes must be inside it */
  const char **sets;
  int nset;
  int quiet;
  const char *dir;    /* export-ccx: the output directory */
  double mesh_size;   /* export-ccx: mm */
  int modes;          /* export-ccx: > 0 writes a *FREQUENCY step */
  int run_ccx;        /* export-ccx: run ccx and compare */
  int nlgeom;         /* export-ccx: the whole-axle deck geometrically nonlinear */
  int no_compare;     /* run: skip the rig's compare block */
  int frames;         /* run: render frames */
  int video;          /* run: and encode them (implies frames) */
} Args;

static int usage_error(const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  fprintf(stderr, "ctbarig: ");
  vfprintf(stderr, fmt, ap);
  fprintf(stderr, "\n(see 'ctbarig --help')\n");
  va_end(ap);
  return 1;
}

static int parse_args(int argc, char **argv, Args *a) {
  memset(a, 0, sizeof *a);
  a->sets = calloc((size_t)argc, sizeof *a->sets);
  if (argc < 2) return usage_error("no command given");
  a->command = argv[1];
  const int export = strcmp(a->command, "export-ccx") == 0;
  for (int i = 2; i < argc; i++) {
    const char *arg = argv[i];
    if (strcmp(arg, "--help") == 0 || strcmp(arg, "-h") == 0) {
      fputs(RUN_USAGE, stdout);
      exit(0);
    } else if (strcmp(arg, "--out") == 0 || strcmp(arg, "--set") == 0) {
      if (i + 1 >= argc) return usage_error("%s needs a value", arg);
      if (arg[2] == 'o') a->out = argv[++i];
      else a->sets[a->nset++] = argv[++i];
    } else if (strcmp(arg, "--include-root") == 0) {
      if (i + 1 >= argc) return usage_error("%s needs a directory", arg);
      a->include_root = argv[++i];
    } else if (strncmp(arg, "--include-root=", 15) == 0) {
      a->include_root = arg + 15;
    } else if (strncmp(arg, "--out=", 6) == 0) {
      a->out = arg + 6;
    } else if (strncmp(arg, "--set=", 6) == 0) {
      a->sets[a->nset++] = arg + 6;
    } else if (strcmp(arg, "--quiet") == 0) {
      a->quiet = 1;
    } else if (strcmp(arg, "--no-compare") == 0) {
      a->no_compare = 1;
    } else if (strcmp(arg, "--frames") == 0) {
      a->frames = 1;
    } else if (strcmp(arg, "--video") == 0) {
      a->frames = a->video = 1;
    } else if (!export && (strcmp(arg, "--run") == 0 || strcmp(arg, "--mesh-size") == 0 || strcmp(arg, "--modes") == 0 ||
                           strcmp(arg, "--nlgeom") == 0)) {
      return usage_error("%s is an option of export-ccx", arg);
    } else if (strcmp(arg, "--run") == 0) {
      a->run_ccx = 1;
    } else if (strcmp(arg, "--nlgeom") == 0) {
      a->nlgeom = 1;
    } else if (strcmp(arg, "--mesh-size") == 0 || strcmp(arg, "--modes") == 0) {
      double v = 0.0;
      if (i + 1 >= argc) return usage_error("%s needs a value", arg);
      const int modes = arg[3] == 'o', bad = number_parse(argv[++i], &v) != 0;
      if (bad || !(v > 0) || v > 1e4 || (modes && (v != floor(v) || v > 50)))
        return usage_error("%s needs %s, got '%s'", arg, modes ? "a whole number from 1 to 50" : "a size in mm", argv[i]);
      if (modes) a->modes = (int)v;
      else a->mesh_size = v;
    } else if (arg[0] == '-') {
      return usage_error("unknown option '%s'", arg);
    } else if (!a->rig) {
      a->rig = arg;
    } else if (!a->dir && export) {
      a->dir = arg;
    } else {
      return usage_error("more than one rig file ('%s' and '%s')", a->rig, arg);
    }
  }
  if (!a->rig) return usage_error("%s needs a rig file", a->command);
  if (a->frames && strcmp(a->command, "run") != 0)
    return usage_error("%s is an option of run", a->video ? "--video" : "--frames");
  if (strcmp(a->command, "export-ccx") == 0 && !a->dir) return usage_error("export-ccx needs an output directory");
  if (!a->mesh_size) a->mesh_size = 10.0;
  return 0;
}

/* Rig file + overrides -> Model, or NULL after printing the one-line error. */
static Model *load_model(const Args *a) {
  SpecError err;
  Spec *spec = spec_load_in(a->rig, a->include_root, &err);
  if (!spec) {
    fprintf(stderr, "%s\n", err.msg);
    return NULL;
  }
  int rc = spec_apply_sets(spec, "set", &err);
  for (int i = 0; rc == 0 && i < a->nset; i++) rc = spec_set(spec, a->sets[i], &err);
  if (rc) {
    fprintf(stderr, "%s\n", err.msg);
    spec_free(spec);
    return NULL;
  }
  Model *m = model_compile(spec, &err);
  if (!m) fprintf(stderr, "%s\n", err.msg);
  for (int i = 0; m && !a->quiet && i < m->nwarning; i++) fprintf(stderr, "%s\n", m->warning[i]); /* FILE:LINE:COL: warning: */
  spec_free(spec);
  return m;
}

/* Progress: a live line on a terminal, a line every few seconds otherwise. */
typedef struct {
  int tty;
  int shown;
  time_t last_line;
} Progress;

static void progress(void *user, double t, double t_end, const char *what) {
  Progress *p = user;
  if (p->tty) {
    fprintf(stderr, "\rctbarig: %s  t = %.4f s of at most %.4g s   ", what, t, t_end);
    p->shown = 1;
  } else {
    time_t now = time(NULL);
    if (now - p->last_line >= 5) {
      fprintf(stderr, "ctbarig: %s  t = %.4f s of at most %.4g s\n", what, t, t_end);
      p->last_line = now;
    }
  }
}

/* "restrained at both ends", "restrained at the start, free at the end", ... plus the welds. */
static const char *warping_text(const ModelBeam *b, char *buf, size_t len) {
  static const char *const word[2] = {"free", "restrained"};
  if (b->warping_end[0] == b->warping_end[1])
    snprintf(buf, len, "%s at both ends", word[b->warping_end[0]]);
  else
    snprintf(buf, len, "%s at the start, %s at the end", word[b->warping_end[0]], word[b->warping_end[1]]);
  if (b->warping_welds)
    snprintf(buf + strlen(buf), len - strlen(buf), ", restrained at %d welded or clamped interior node%s",
             b->warping_welds, b->warping_welds > 1 ? "s" : "");
  return buf;
}

static void log_model(FILE *log, const Model *m) {
  fprintf(log, "rig %s (%s)\n", m->rig, m->file);
  fprintf(log, "model: %d bodies, %d beam elements, %d force elements, %d loads\n", m->nbody, m->nelem, m->nforce,
          m->nload);
  for (int f = 0; f < m->nforce; f++) {
    static const char *const kinds[] = {"bush", "spring", "damper", "bump stop"};
    const ModelForce *fe = &m->force[f];
    fprintf(log, "  %s %s: %s -> %s\n", kinds[fe->type], fe->name, m->body[fe->body_a].name, m->body[fe->body_b].name);
  }
  for (int i = 0; i < m->nbody; i++)
    if (m->body[i].weld >= 0)
      fprintf(log, "  %s %s %s\n", m->body[i].name, m->body[i].hinge ? "on a revolute joint to" : "welded to",
              m->body[m->body[i].weld].name);
  for (int b = 0; b < m->nbeam; b++) {
    const ModelBeam *beam = &m->beam[b];
    const char *theory = beam->theory_eb ? "Euler-Bernoulli" : "Timoshenko";
    if (beam->thin_walled) {
      char wt[160];
      fprintf(log,
              "torsion beam %s: L = %.6g mm, %d regions, %d elements, %s, warping %s, torsion stiffness "
              "%.6g N m/deg (St-Venant only %.6g); per element: ctbarig section\n",
              beam->name, beam->length * 1e3, beam->nregion, beam->elements, theory,
              warping_text(beam, wt, sizeof wt), beam->torsion_Nm_rad * M_PI / 180,
              beam->torsion_free_Nm_rad * M_PI / 180);
      continue;
    }
    fprintf(log,
            "beam %s: L = %.6g mm, %d elements, %s, EA = %.6g N, GJ = %.6g N m^2, EIyy = %.6g N m^2, "
            "EIzz = %.6g N m^2, kGA = %.6g / %.6g N\n",
            beam->name, beam->length * 1e3, beam->elements, theory, beam->props.EA, beam->props.GJ,
            beam->props.EIyy, beam->props.EIzz, beam->props.kGAy, beam->props.kGAz);
  }
  if (m->test.type == TEST_MODES)
    fprintf(log, "test: modes, the first %d natural frequencies of the linearised model\n", m->test.modes);
  else if (m->test.type == TEST_WHEEL_TRAVEL)
    fprintf(log, "test: wheel_travel, %s, %s input, amplitude %.6g mm, period %.6g s, %s, step %.6g s\n",
            m->test.travel == TRAVEL_OPPOSITE ? "opposite" : m->test.travel == TRAVEL_PARALLEL ? "parallel" : "single",
            m->test.input == INPUT_SINE ? "sine" : m->test.input == INPUT_RAMP ? "ramp" : "table",
            m->test.amplitude * 1e3, m->test.period,
            m->test.dynamic ? "dynamic" : "quasi-static", m->test.step);
  else
    fprintf(log, "test: static_load, %s solver, %s integrator, step %.6g s, ramp %.6g s, max %.6g s\n",
            m->test.static_solver ? "static" : "dynamic", m->test.solver == SOLVER_EXPLICIT ? "explicit" : "implicit",
            m->test.step, m->test.ramp,
            m->test.max_time);
}

/* `ctbarig section`: what the section calculator made of the profiles and beams. */
static int command_section(const Model *m) {
  for (int i = 0; i < m->nprofile; i++) {
    ProfileProps pp;
    char msg[256];
    if (profile_props(&m->profile[i].profile, &pp, msg, sizeof msg)) {
      fprintf(stderr, "ctbarig: profile %s: %s\n", m->profile[i].name, msg);
      return EXIT_INPUT;
    }
    profile_print(stdout, m->profile[i].name, &m->profile[i].profile, &pp);
    printf("\n");
  }
  for (int b = 0; b < m->nbeam; b++) {
    const ModelBeam *beam = &m->beam[b];
    char wt[160];
    printf("beam %s: L = %.6g mm, %d elements, %s%s%s\n", beam->name, beam->length * 1e3, beam->elements,
           beam->theory_eb ? "Euler-Bernoulli" : "Timoshenko", beam->thin_walled ? ", warping " : "",
           beam->thin_walled ? warping_text(beam, wt, sizeof wt) : "");
    if (beam->thin_walled)
      printf("  torsion stiffness of the whole beam: %.6g N m/deg with warping as modelled, %.6g N m/deg "
             "St-Venant only (x %.4f)\n",
             beam->torsion_Nm_rad * M_PI / 180, beam->torsion_free_Nm_rad * M_PI / 180,
             beam->torsion_Nm_rad / beam->torsion_free_Nm_rad);
    printf("  %4s %10s %12s %12s %12s %12s %12s %10s %10s %10s %10s\n", "elem", "L [mm]", "EA [N]",
           "GJeq [N m2]", "EIyy [N m2]", "EIzz [N m2]", "kz [N/mm]", "yc [mm]", "zc [mm]", "ys [mm]", "zs [mm]");
    for (int e = beam->first_elem; e < beam->first_elem + beam->elements; e++) {
      const BeamElement *el = &m->elem[e];
      const double L = el->L;
      printf("  %4d %10.4g %12.6g %12.6g %12.6g %12.6g %12.6g %10.4g %10.4g %10.4g %10.4g\n",
             e - beam->first_elem, L * 1e3, el->k[0] * L, el->k[3] * L, el->k[4] * L, el->k[5] * L,
             el->k[2] * 1e-3, el->centroid[0] * 1e3,
             el->centroid[1] * 1e3, el->shear_centre[0] * 1e3, el->shear_centre[1] * 1e3);
    }
  }
  return 0;
}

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

/* DIR/RIG_ccx.csv (the rig's channels at every point, file units, from CalculiX) and
 * DIR/RIG_ccx.json (its KPIs): a reference a rig's compare block can use. */
static int write_ctba_points(const char *dir, const Model *m, const CcxCtbaPoint *p, const CcxCtbaKpis *k, char *err,
                             size_t errlen) {
  char path[1200];
  const double R = 180.0 / M_PI;
  snprintf(path, sizeof path, "%s/%s_ccx.csv", dir, m->rig);
  FILE *f = fopen(path, "w");
  if (!f) {
    snprintf(err, errlen, "cannot write %.900s", path);
    return -1;
  }
  fprintf(f, "travel_input [mm],wheel_centre_z_L [mm],wheel_centre_z_R [mm],roll_angle [deg],actuator_force_L [N],"
             "actuator_force_R [N],roll_torque [N m],trailing_arm_axial_force_L [N],trailing_arm_axial_force_R [N],"
             "toe_L [deg],toe_R [deg],camber_L [deg],camber_R [deg]\n");
  for (int i = 0; i < m->test.points; i++)
    fprintf(f, "%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g\n", 1e3 * p[i].input,
            1e3 * p[i].z[0], 1e3 * p[i].z[1], R * p[i].roll, p[i].force[0], p[i].force[1], p[i].torque,
            p[i].axial_force[0], p[i].axial_force[1], R * p[i].toe[0], R * p[i].toe[1], R * p[i].camber[0],
            R * p[i].camber[1]);
  if (output_fclose(f, path, err, errlen)) return -1;
  snprintf(path, sizeof path, "%s/%s_ccx.json", dir, m->rig);
  f = fopen(path, "w");
  if (f) {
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
  snprintf(err, errlen, "%.900s: cannot write: %s", path, strerror(errno));
  return -1;
}

/* DIR/RIG_ccx.json for a static-load job: CalculiX's state against the design position, in
 * file units, its KPI under the rig's name (a reference a compare block's summary can use). */
static int write_static_json(const char *dir, const Model *m, int nlgeom, const CcxCtbaStatic *c, char *err,
                             size_t errlen) {
  char path[1200];
  const double R = 180.0 / M_PI;
  snprintf(path, sizeof path, "%s/%s_ccx.json", dir, m->rig);
  FILE *f = fopen(path, "w");
  if (!f) {
    snprintf(err, errlen, "%.900s: cannot write: %s", path, strerror(errno));
    return -1;
  }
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

/* The rig's compare block against the run being written in `dir` (its channels.csv; its
 * summary.json is written after this, so the KPIs go to a scratch file for the comparison). */
static int run_compare(const Model *m, const char *dir, const KpiSet *kpi, CmpReport *r, FILE *log, char *err,
                       size_t errlen) {
  const ModelCompare *k = &m->compare;
  CmpOptions *o = calloc(1, sizeof *o);
  char csv[4096], out[4096], kpis[4096];
  if (!o) {
    snprintf(err, errlen, "out of memory");
    return -1;
  }
  o->x = k->x;
  o->nmap = k->nmap;
  for (int i = 0; i < k->nmap; i++) {
    snprintf(o->map_ref[i], CMP_NAME, "%s", k->map_ref[i]);
    snprintf(o->map_res[i], CMP_NAME, "%s", k->map_res[i]);
  }
  o->ntol = k->ntol;
  for (int i = 0; i < k->ntol; i++) {
    snprintf(o->tol[i].name, CMP_NAME, "%s", k->tol_name[i]);
    o->tol[i].relative = k->tol_relative[i];
    o->tol[i].value = k->tol_value[i];
  }
  snprintf(csv, sizeof csv, "%s/channels.csv", dir);
  snprintf(out, sizeof out, "%s/compare", dir);
  snprintf(kpis, sizeof kpis, "%s/kpi.json", dir);
  int rc = 0;
  if (k->summary[0]) { /* the run's KPIs as a summary the comparison can read */
    FILE *f = fopen(kpis, "w");
    rc = f ? 0 : CMP_WRITE_FAILED;
    if (f) {
      fprintf(f, "{\"kpi\": {");
      for (int i = 0; i < kpi->n; i++) fprintf(f, "%s\"%s\": %.17g", i ? ", " : "", kpi->kpi[i].name, kpi->kpi[i].value);
      fprintf(f, "}}\n");
      rc = output_fclose(f, kpis, err, errlen) ? CMP_WRITE_FAILED : 0;
    } else {
      snprintf(err, errlen, "%.900s: cannot write: %s", kpis, strerror(errno));
    }
    o->result_summary = kpis;
    o->reference_summary = k->summary;
  }
  o->out_dir = out;
  o->title = m->rig;
  fprintf(log, "compare against %s over %s:\n", k->reference, k->x);
  if (rc == 0) rc = cmp_check(csv, k->reference, o, r, log, err, errlen);
  if (rc == 0) fprintf(log, "compare: %s, %d of %d checks outside their tolerance\n", r->failed ? "FAIL" : "pass", r->failed, r->n);
  if (k->summary[0]) remove(kpis);
  free(o);
  return rc;
}

/* A compare block's files must be readable before the run starts. */
static int compare_files_ok(const Model *m) {
  const ModelCompare *k = &m->compare;
  char why[128];
  if (file_check(k->reference, why, sizeof why)) {
    fprintf(stderr, "%scannot read the reference '%s': %s\n", k->reference_at, k->reference, why);
    return 0;
  }
  if (k->summary[0] && file_check(k->summary, why, sizeof why)) {
    fprintf(stderr, "%scannot read the reference summary '%s': %s\n", k->summary_at, k->summary, why);
    return 0;
  }
  return 1;
}

/* ---- interruption ---------------------------------------------------------------------------
 * SIGINT and SIGTERM during a run: the handler writes DIR.partial/summary.json with status
 * "interrupted" (text made before the run, written with write(2): async-signal-safe), adds a
 * line to run.log (line-buffered, so everything before is on disk) and dies of the signal. */
static struct {
  char *summary_path;     /* DIR.partial/summary.json */
  const char *lock_path;  /* DIR.lock, removed on the way out like at the end of a run */
  char *text[2];          /* its content for SIGINT, SIGTERM */
  int log_fd;             /* run.log, -1 before it is open */
} interrupt_state = {NULL, NULL, {NULL, NULL}, -1};

static void write_all(int fd, const char *text) {
  size_t n = strlen(text);
  while (n > 0) {
    const ssize_t k = write(fd, text, n);
    if (k <= 0) return;
    text += k, n -= (size_t)k;
  }
}

static void on_interrupt(int sig) {
  const int term = sig == SIGTERM;
  const int fd = open(interrupt_state.summary_path, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd >= 0) {
    write_all(fd, interrupt_state.text[term]);
    close(fd);
  }
  if (interrupt_state.lock_path) unlink(interrupt_state.lock_path);
  if (interrupt_state.log_fd >= 0) write_all(interrupt_state.log_fd, term ? "INTERRUPTED by SIGTERM\n" : "INTERRUPTED by SIGINT\n");
  write_all(STDERR_FILENO, term ? "\nctbarig: interrupted (SIGTERM); the partial run is in the .partial directory\n"
                                : "\nctbarig: interrupted (SIGINT); the partial run is in the .partial directory\n");
  signal(sig, SIG_DFL);
  raise(sig);
}

/* Prepares the interrupted summary of the run being written in `partial`: 0, or -1. */
static int interrupt_arm(const Model *m, const RunDir *rd) {
  static const char *const names[2] = {"SIGINT", "SIGTERM"};
  interrupt_state.summary_path = output_join(rd->partial, "summary.json");
  interrupt_state.lock_path = rd->lock;
  for (int i = 0; i < 2; i++) {
    char msg[64];
    snprintf(msg, sizeof msg, "interrupted by %s before the run ended", names[i]);
    json_t *j = json_pack("{s:s, s:s, s:s}", "rig", m->rig, "status", "interrupted", "message", msg);
    char *text = j ? json_dumps(j, JSON_INDENT(2)) : NULL;
    json_decref(j);
    interrupt_state.text[i] = text ? realloc(text, strlen(text) + 2) : NULL;
    if (!interrupt_state.text[i]) {
      free(text);
      return -1;
    }
    strcat(interrupt_state.text[i], "\n");
  }
  if (!interrupt_state.summary_path) return -1;
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_interrupt;
  sigemptyset(&sa.sa_mask);
  sigaddset(&sa.sa_mask, SIGINT), sigaddset(&sa.sa_mask, SIGTERM);
  return sigaction(SIGINT, &sa, NULL) || sigaction(SIGTERM, &sa, NULL) ? -1 : 0;
}

/* Blocks (1) or unblocks (0) the two signals: the commit of a finished run is not cut short;
 * a signal that came during it acts once it is done. */
static void interrupt_block(int block) {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT), sigaddset(&set, SIGTERM);
  sigprocmask(block ? SIG_BLOCK : SIG_UNBLOCK, &set, NULL);
}

static void interrupt_disarm(void) {
  signal(SIGINT, SIG_DFL);
  signal(SIGTERM, SIG_DFL);
  free(interrupt_state.summary_path);
  free(interrupt_state.text[0]);
  free(interrupt_state.text[1]);
  interrupt_state.summary_path = interrupt_state.text[0] = interrupt_state.text[1] = NULL;
  interrupt_state.lock_path = NULL;
  interrupt_state.log_fd = -1;
}

/* A run that finished but has a KPI that is not a number: its name, or NULL. */
static const char *nonfinite_kpi(const KpiSet *kpi) {
  for (int i = 0; i < kpi->n; i++)
    if (!isfinite(kpi->kpi[i].value)) return kpi->kpi[i].name;
  return NULL;
}

/* Renders the frames of the run (contact sheet, video) into partial/frames: 0, or -1 with err
 * (a run that failed already keeps its own message). */
static int finish_frames(const Args *a, const Model *m, Renderer *frames, const char *partial, int failed, FILE *log,
                         char *err, size_t errlen) {
  char ferr[1024];
  int rc = render_flush(frames, failed ? ferr : err, failed ? sizeof ferr : errlen); /* the last PNGs on disk */
  const int n = render_count(frames);
  const double s = render_seconds(frames);
  if (rc == 0)
    fprintf(log, "frames: %d written to frames/ (%d x %d px), %.3f s wall, %.1f frames/s\n", n, m->render.width,
            m->render.height, s, s > 0 ? n / s : 0.0);
  if (rc == 0 && !failed && render_finish(frames, err, errlen)) rc = -1; /* the contact sheet */
  else if (rc == 0 && !failed && n > 0) fprintf(log, "frames: contact_sheet.png\n");
  render_free(frames);
  if (rc == 0 && !failed && a->video && n > 0) { /* a video that cannot be made is a warning, not a failure */
    char msg[256], *dir = output_join(partial, "frames");
    const int v = dir ? render_video(dir, m->render.fps > 0 ? m->render.fps : 10.0, msg, sizeof msg) : -1;
    if (!dir) snprintf(msg, sizeof msg, "video: out of memory");
    fprintf(log, "%s%s\n", v ? "warning: " : "", msg);
    if (v) fprintf(stderr, "ctbarig: warning: %s\n", msg);
    free(dir);
  }
  return rc;
}

static void log_extrapolation(const Args *a, const Model *m, const SimData *d, FILE *log) {
  for (int f = 0; d && f < m->nforce; f++)
    if (d->extrapolated[f] > 0) {
      fprintf(log, "warning: %s: its table was extrapolated (linearly, with the end segment's slope) in %ld steps\n",
              m->force[f].name, d->extrapolated[f]);
      if (!a->quiet)
        fprintf(stderr, "ctbarig: warning: %s: table extrapolated beyond its rows in %ld of %ld steps\n",
                m->force[f].name, d->extrapolated[f], d->steps);
    }
}

static int command_run(const Args *a, Model *m) {
  char err[1024] = "", werr[1024] = "";
  if (m->compare.enabled && !a->no_compare && !compare_files_ok(m)) return EXIT_INPUT;
  char *default_out = a->out ? NULL : output_join("out", m->rig);
  RunDir rd;
  if (!a->out && !default_out) {
    fprintf(stderr, "ctbarig: out of memory\n");
    return EXIT_RUN;
  }
  const int opened = output_open(&rd, a->out ? a->out : default_out, err, sizeof err);
  free(default_out);
  if (opened != 0) { /* before anything runs: a file, a symbolic link, a foreign directory, a lock */
    fprintf(stderr, "ctbarig: %s\n", err);
    output_close(&rd);
    return EXIT_RUN;
  }
  char *log_path = output_join(rd.partial, "run.log");
  FILE *log = log_path ? fopen(log_path, "w") : NULL;
  if (!log || interrupt_arm(m, &rd)) {
    fprintf(stderr, "ctbarig: %s: cannot write: %s\n", log_path ? log_path : rd.partial, strerror(errno));
    if (log) fclose(log);
    free(log_path);
    interrupt_disarm();
    output_close(&rd);
    return EXIT_RUN;
  }
  setvbuf(log, NULL, _IOLBF, 0); /* each line on disk as it is written: an interrupted run keeps them */
  interrupt_state.log_fd = fileno(log);
  log_model(log, m);

  Channels ch;
  KpiSet kpi = {0};
  ScenarioResult result = {0};
  channels_init(&ch);
  Progress prog = {isatty(STDERR_FILENO) && !a->quiet, 0, time(NULL)};
  Renderer *frames = NULL;
  char *frames_dir = a->frames ? output_join(rd.partial, "frames") : NULL;
  if (a->frames) /* the GL context exists only for a run with --frames */
    frames = frames_dir ? render_create(m, frames_dir, err, sizeof err) : NULL;
  free(frames_dir);
  ScenarioHooks hooks = {a->quiet ? NULL : progress, &prog, log, frames ? render_frame : NULL, frames};
  SimData *d = a->frames && !frames ? NULL : sim_create(m, err, sizeof err);
  int failed = !d || scenario_run(m, d, &hooks, &ch, &kpi, &result, err, sizeof err);
  if (prog.shown) fprintf(stderr, "\r%70s\r", "");
  const char *bad_kpi = failed ? NULL : nonfinite_kpi(&kpi);
  if (bad_kpi) { /* a number the run did not compute is not a result */
    snprintf(err, sizeof err, "KPI %s is not a finite number", bad_kpi);
    failed = 1;
  }
  if (frames && finish_frames(a, m, frames, rd.partial, failed, log, err, sizeof err)) failed = 1;

  const char *unsettled = m->test.type == TEST_WHEEL_TRAVEL ? "a point did not settle within test.settle.max_time"
                                                             : "the run did not settle within test.max_time";
  int coordinates = 0, bandwidth = 0;
  if (d) phys_solve_shape(d->world, &coordinates, &bandwidth);
  RunInfo info = {failed ? "failed" : result.settled ? "ok" : "not_settled", failed ? err : result.settled ? "" : unsettled,
                  &result, d ? d->steps : 0, d ? d->t : 0.0, d ? phys_last_row_count(d->world) : 0, coordinates,
                  bandwidth, d ? d->extrapolated : NULL, NULL};
  if (failed) fprintf(log, "FAILED: %s\n", err);
  log_extrapolation(a, m, d, log);
  /* The outputs. A write that fails (werr) leaves the run uncommitted in DIR.partial. */
  char *csv_path = output_join(rd.partial, "channels.csv");
  int wrote = csv_path && output_csv(csv_path, &ch, werr, sizeof werr) == 0;
  free(csv_path);
  const int plotted = wrote && !failed ? output_plots(rd.partial, m, &ch, &kpi, err, sizeof err) : 0;
  if (plotted == PLOT_WRITE_FAILED) {
    wrote = 0;
    snprintf(werr, sizeof werr, "%s", err);
  } else if (plotted && result.settled) {
    failed = 1; /* a plot the rig asked for cannot be drawn: not a good run (one that did not settle stays that) */
    info.status = "failed", info.message = err;
    fprintf(log, "FAILED: %s\n", err);
  }
  CmpReport *cmp = NULL;
  if (wrote && !failed && result.settled && m->compare.enabled && !a->no_compare) { /* the rig checks itself against its reference */
    cmp = calloc(1, sizeof *cmp);
    const int compared = cmp ? run_compare(m, rd.partial, &kpi, cmp, log, err, sizeof err) : -1;
    if (compared == CMP_WRITE_FAILED) {
      wrote = 0;
      snprintf(werr, sizeof werr, "%s", err);
    } else if (compared) {
      failed = 1;
      info.status = "failed", info.message = err;
      fprintf(log, "FAILED: %s\n", err);
    } else if (result.settled) {
      info.status = cmp->failed ? "fail" : "pass";
      if (cmp->failed) info.message = "outside the tolerance of the rig's reference (compare/compare.json)";
    }
    info.compare = cmp;
  }
  interrupt_state.log_fd = -1;
  char lerr[1024];
  if (output_fclose(log, log_path, lerr, sizeof lerr) != 0 && wrote) {
    wrote = 0;
    snprintf(werr, sizeof werr, "%s", lerr);
  }
  free(log_path);
  if (!wrote) { /* summary.json (if it can be written) says why the run was not committed */
    info.status = "failed";
    info.message = werr;
  }
  interrupt_block(1); /* from here the run is complete: summary.json, then the commit */
  char *summary_path = output_join(rd.partial, "summary.json");
  const int summarised = summary_path && output_summary(summary_path, m, &ch, &kpi, &info, wrote ? werr : lerr,
                                                        sizeof werr) == 0;
  free(summary_path);
  wrote = wrote && summarised;
  const int committed = wrote && output_commit(&rd, werr, sizeof werr) == 0;
  interrupt_disarm();
  interrupt_block(0);
  sim_free(d);
  channels_free(&ch);
  if (!committed) {
    fprintf(stderr, "ctbarig: run failed: %s\nctbarig: the incomplete run is in %s; %s is unchanged\n",
            werr[0] ? werr : "out of memory", rd.partial, rd.dir);
    output_close(&rd);
    free(cmp);
    return EXIT_RUN;
  }

  printf("%s: %s", m->rig, info.status);
  for (int i = 0; i < kpi.n; i++) printf("  %s = %.6g", kpi.kpi[i].name, kpi.kpi[i].value);
  printf("\noutputs in %s/ (channels.csv, summary.json, run.log%s)\n", rd.dir, a->frames ? ", frames/" : "");
  if (failed) fprintf(stderr, "ctbarig: run failed: %s\n", err);
  else if (!result.settled) fprintf(stderr, "ctbarig: %s\n", info.message);
  const Kpi *refine = kpi_find(&kpi, "refinement_change_pct"); /* the modes' refinement check */
  if (refine && fabs(refine->value) >= 1.0)
    fprintf(stderr, "ctbarig: warning: too few elements for the modes: mode %d moves %+.2f %% when every beam's "
                    "elements are doubled (limit 1 %%; %s/run.log)\n", m->test.modes, refine->value, rd.dir);
  const int compare_failed = cmp && cmp->failed;
  if (compare_failed)
    fprintf(stderr, "ctbarig: %d checks outside the tolerance of the reference: %s/compare/\n", cmp->failed, rd.dir);
  free(cmp);
  output_close(&rd);
  return (failed || !result.settled || compare_failed) ? EXIT_RUN : 0;
}

int main(int argc, char **argv) {
  if (argc >= 2 && strcmp(argv[1], "compare") == 0) return cmp_main(argc, argv);
  if (argc >= 2 && strcmp(argv[1], "study") == 0) return study_main(argc, argv);
  if (argc >= 2 && (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0 ||
                    strcmp(argv[1], "help") == 0)) {
    fputs(USAGE, stdout);
    return 0;
  }
  Args a;
  int rc = parse_args(argc, argv, &a);
  if (rc == 0 && strcmp(a.command, "run") && strcmp(a.command, "check") && strcmp(a.command, "section") &&
      strcmp(a.command, "export-ccx"))
    rc = usage_error("unknown command '%s'", a.command);
  if (rc) {
    free(a.sets);
    return rc;
  }
  Model *m = load_model(&a);
  if (!m) rc = EXIT_INPUT;
  else if (strcmp(a.command, "check") == 0 && m->compare.enabled && !a.no_compare && !compare_files_ok(m))
    rc = EXIT_INPUT; /* what run refuses before it simulates, check refuses too */
  else if (strcmp(a.command, "check") == 0) printf("%s: ok (%d bodies, %d beam elements)\n", a.rig, m->nbody, m->nelem);
  else if (strcmp(a.command, "section") == 0) rc = command_section(m);
  else if (strcmp(a.command, "export-ccx") == 0) rc = command_export_ccx(&a, m);
  else rc = command_run(&a, m);
  model_free(m);
  free(a.sets);
  return rc;
}
