/* model.h: the compiled rig, immutable during a run (the mjModel idea).
 *
 * model_compile() turns a Spec (the rig file tree) into a Model: SI units, validated, with
 * integer ids instead of names. Templates (a beam split into nodes and elements, later the
 * CTBA) are expanded here, so the simulation sees only generic bodies, elements and loads.
 * Everything that changes during a run lives in SimData (src/sim/data.h), never here. */
#ifndef CTBARIG_MODEL_H
#define CTBARIG_MODEL_H

#include "elements/beam.h"
#include "elements/bumpstop.h"
#include "elements/bush.h"
#include "elements/damper.h"
#include "elements/spring.h"
#include "model/profile.h"
#include "model/section.h"
#include "spec/spec.h"
#include "util/vec.h"

#define MODEL_NAME 64

typedef struct {
  char name[MODEL_NAME + 16]; /* "beam.node3" */
  double mass;           /* kg */
  double inertia[3];     /* kg m^2, principal, body axes, about the body origin */
  double com[3];         /* m, body axes: centre of mass (compile-time only; after compiling
                          * the body frame sits at the centre of mass and this is zero) */
  double anchor[3];      /* m, body axes: the node's point on its beam's axis, where loads act
                          * and what probes measure (a thin-walled beam's nodes sit at their
                          * sections' centroid, off the axis; zero for other bodies) */
  Pose pose0;            /* initial pose, world (m) */
  int fixed;             /* welded to the ground */
  int weld;              /* the body this one is welded to (a fixed link of that body's
                          * Featherstone multibody), or -1: the base of its own */
  int hinge;             /* 1: not welded but on a revolute joint to `weld` (a real joint) ... */
  double hinge_pivot[3], hinge_axis[3]; /* ... through this point, about this axis (world, design) */
  int warping_free;      /* a thin-walled beam's node whose section is free to warp (the modes give
                          * it a warping coordinate); 0 where it is restrained, or not such a node */
} ModelBody;

/* A force element between two bodies (spring, damper, bump stop: one row along their line;
 * bush: six rows). Only the member of its type is used. */
typedef enum { FORCE_BUSH, FORCE_SPRING, FORCE_DAMPER, FORCE_BUMPSTOP } ForceType;

typedef struct {
  char name[MODEL_NAME + 16]; /* "axle.spring_L" */
  ForceType type;
  int body_a, body_b;
  Bush bush;
  Spring spring;
  Damper damper;
  BumpStop bumpstop;
} ModelForce;

/* A named point on a body (a template's hardpoints), for channels, actuators and frames. */
typedef struct {
  char name[MODEL_NAME + 32]; /* "axle.wheel_centre_L" */
  int body;
  double p[3];           /* m, body coordinates */
  double world0[3];      /* m, world, at the design position */
} ModelPoint;

/* A wheel as K&C rigs see it: its centre (where the rig's pad acts), its spin axis and the
 * pivot bush of its trailing arm. wheel[0] is the left (y > 0), wheel[1] the right. */
typedef struct {
  int centre;            /* point id of the wheel centre */
  double spin_axis[3];   /* unit, outward, in the centre's body coordinates */
  int pivot;             /* force id of the arm's pivot bush, or -1 */
  int pivot_point;       /* point id of the pivot, or -1 */
  int pad_point;         /* point id the rig's pad holds: the wheel centre, or the contact patch
                          * of a tyre (a point on a pad body tied to the wheel by the tyre's bush) */
  int patch_point;       /* point id of the contact patch on the wheel's carrier, or -1 */
  double pad_compliance; /* m/N: vertical compliance between the pad and the wheel centre (a
                          * tyre's 1/k_z; 0 when the pad holds the centre itself) */
} ModelWheel;

/* An actuator of the rig: one row holding the height (world z) of a point at the
 * scenario's target, stiff enough that its compliance does not matter (the channels use the
 * point's actual height). */
typedef struct {
  int point;
  double k;              /* N/m */
} ModelActuator;

#define MODEL_MAX_STATIONS 8

typedef struct {
  char name[MODEL_NAME];
  Profile profile;       /* m, placed in the section plane */
} ModelProfile;

/* A region of a thin-walled beam: its profile is interpolated linearly between `nstation`
 * profiles spread evenly from s0 to s1 (one profile: constant). */
typedef struct {
  int transition;        /* 0 constant, 1 transition */
  double s0, s1;         /* m, from the beam's start */
  int elements;
  int nstation;
  Profile station[MODEL_MAX_STATIONS];
} ModelRegion;

/* A beam as the user wrote it, before it was split into elements. A thin-walled beam (a
 * torsion beam) has regions of profiles; a uniform beam one solid section. */
typedef struct {
  char name[MODEL_NAME];
  int thin_walled;
  Pose frame;      /* origin at `from`, x along the beam, z the section's z */
  int nregion;
  ModelRegion *region;
  int warping_end[2];    /* thin-walled: 1 where the start / end is warping-restrained (the
                          * `warping` key); interior nodes are restrained where welded or clamped */
  int warping_welds;     /* thin-walled: interior nodes restrained by a weld or a clamp */
  int warping_restrained; /* thin-walled: both ends restrained (warping_end[0] && warping_end[1]);
                           * kept for callers that print it: the model reads warping_end */
  int shear_centre_offset; /* thin-walled: honour the shear-centre offset (else at the centroid) */
  int warping_shear;     /* thin-walled: shear deformation of the warping torsion (else Vlasov) */
  int warping_taper;     /* thin-walled: the taper terms of the warping strain (torsion_beam.c) */
  int free_edge_J;       /* thin-walled: J with the free-edge correction (ProfileProps J_edge) */
  int large_twist;       /* thin-walled: Wagner's and the trapeze terms (model/section_wagner.c) */
  int distortion;        /* thin-walled: the section's distortion where it tapers (torsion_beam.c) */
  double nu;
  double torsion_free_Nm_rad;   /* thin-walled: T / twist of the whole beam, St-Venant only */
  double torsion_Nm_rad;        /* the same with warping as modelled */
  int first_body;  /* node bodies first_body .. first_body + elements */
  int first_elem;  /* elements first_elem .. first_elem + elements - 1 */
  int elements;
  double length;   /* m */
  BeamProps props;
  SectionProps section;
  double E, G, density; /* Pa, Pa, kg/m^3 */
  int theory_eb;   /* 1: Euler-Bernoulli */
} ModelBeam;

typedef struct {
  int body;
  double at[3];     /* m, body coordinates: where the load acts (the node's anchor, or a point) */
  double force[3];  /* N, world, at `at`, full value (ramped by the rig) */
  double moment[3]; /* N m, world */
} ModelLoad;

typedef enum { TEST_STATIC_LOAD, TEST_MODES, TEST_WHEEL_TRAVEL } TestType;
typedef enum { TRAVEL_OPPOSITE, TRAVEL_PARALLEL, TRAVEL_SINGLE, TRAVEL_ROLL } TravelMode;
typedef enum { INPUT_SINE, INPUT_RAMP, INPUT_TABLE, INPUT_FILE } InputShape;

/* The columns of a wheel_travel load-case file (test.input: file, model/compile_test.c), SI:
 * the pads' heights from the design (m), forces (N) at the contact patches (a tyre's) and at
 * the wheel centres, moments about z on the knuckles (N m). */
enum { CASE_PAD_L, CASE_PAD_R, CASE_PATCH_FX_L, CASE_PATCH_FY_L, CASE_PATCH_FX_R, CASE_PATCH_FY_R, CASE_CENTRE_FX_L,
       CASE_CENTRE_FY_L, CASE_CENTRE_FX_R, CASE_CENTRE_FY_R, CASE_MZ_L, CASE_MZ_R, CASE_COLS };
#define MODEL_MAX_CASES 256
typedef enum { SOLVER_IMPLICIT, SOLVER_EXPLICIT } SolverMethod;

typedef struct {
  TestType type;
  SolverMethod solver;
  double step;          /* s */
  int record_every;     /* channels are recorded every this many steps (and at the end) */
  double ramp;          /* s, load ramp duration (smoothstep) */
  double max_time;      /* s, give up if not settled by then */
  double settle_velocity; /* m/s: every node slower than this ... */
  double settle_angular;  /* rad/s: ... and turning slower than this ... */
  double settle_force;  /* ... and then in equilibrium: the equilibrium residual (sim/equilibrium.c)
                         * below this (static_load: and |loads + reactions| / |loads| too) */
  int settle_steps;     /* ... for this many consecutive steps */
  int static_solver;    /* 1: equilibria by Newton's method (sim/statics.c), 0: by dynamic settling */
  double settle_correction; /* the static solver's correction tolerance (relative to the model's size) */
  double gravity[3];    /* m/s^2 */
  int probe_body;       /* body whose displacement is the KPI (the first load's body) */
  double probe_at[3];   /* m, body coordinates: the point it is measured at (the first load's) */
  double probe_dir[3];  /* unit direction of the first load's force (or moment) */
  int probe_is_rotation; /* 1 when the first load is a pure moment */
  int modes;            /* TEST_MODES: how many natural frequencies */
  /* TEST_WHEEL_TRAVEL: the wheel centres' heights follow `input` (opposite: left +u, right
   * -u; parallel: both +u). Quasi-static: `points` equilibria, the input moving between them
   * in period / (points - 1) and held until settled (at most settle_time each). Dynamic:
   * the input in real time over `period`, recorded every record_every steps. */
  TravelMode travel;
  InputShape input;
  double amplitude;     /* m */
  Table input_table;    /* INPUT_TABLE: time (s, from 0 to period) -> travel (m) */
  int points;
  double period;        /* s */
  int dynamic;
  double settle_time;   /* s, per quasi-static point */
  double actuator_k;    /* N/m */
  /* TRAVEL_ROLL: the input (amplitude, table values) is the roll angle of the pads (rad): left
   * +u, right -u with u = T/2 tan(angle), T the wheel centres' design track, plus a common
   * heave that keeps the pads' total vertical load at its design value. */
  /* INPUT_FILE: one quasi-static point per load case (row), `points` of them */
  double cases[MODEL_MAX_CASES][CASE_COLS];
  int case_body[4];     /* the bodies the forces act on: patch L, patch R, centre L, centre R */
  double case_at[4][3]; /* m, in those bodies: the points */
} ModelTest;

/* The rig file's `compare:` block: the run checks itself against a reference (compare/). */
#define MODEL_MAX_CHECKS 64
typedef struct {
  int enabled;
  char reference[1024];  /* CSV path, resolved against the rig file's directory */
  char summary[1024];    /* reference summary.json for KPI tolerances, or "" */
  char reference_at[1100], summary_at[1100]; /* "FILE:LINE:COL: " of the two paths in the rig file */
  char x[64];            /* the x channel */
  int nmap;
  char map_ref[MODEL_MAX_CHECKS][64], map_res[MODEL_MAX_CHECKS][64]; /* the reference's name -> ours */
  int ntol;
  char tol_name[MODEL_MAX_CHECKS][64];
  int tol_relative[MODEL_MAX_CHECKS];   /* a fraction of the reference's peak |y| */
  double tol_value[MODEL_MAX_CHECKS];
} ModelCompare;

/* The car around the axle, for the K&C metrics that need it (anti-lift, anti-squat). */
typedef struct {
  int present;
  double wheelbase;        /* m */
  double cg_height;        /* m, above the ground */
  double rear_brake_share; /* 0..1: the rear axle's fraction of the braking force */
} ModelVehicle;

/* One plot of the rig file's `outputs: plots:` (or a default of the test type). */
#define MODEL_MAX_PLOTS 16
#define MODEL_MAX_PLOT_Y 6
typedef struct {
  char name[64];         /* file name without extension */
  char x[64];
  int ny;
  char y[MODEL_MAX_PLOT_Y][64];
} ModelPlot;

/* The rig file's `render:` block: how `ctbarig run --frames` draws the rig (src/render/). */
typedef enum {
  CAMERA_REAR_THREE_QUARTER, CAMERA_REAR, CAMERA_SIDE, CAMERA_TOP, CAMERA_FRONT_THREE_QUARTER, CAMERA_FREE
} CameraPreset;
typedef struct {
  int width, height;     /* px */
  double fps;            /* frames per second of simulated time; 0: one frame per recorded row
                          * (per quasi-static point for wheel travel) */
  CameraPreset camera;
  double eye[3], target[3]; /* m, world (CAMERA_FREE) */
  double fov;            /* rad, vertical field of view */
  double deformation_scale; /* displacements from the design pose are drawn this many times */
  double background[3];  /* 0..1 RGB */
  int png_level;         /* zlib level of the frames, 1..9 */
  int nmesh;             /* meshes from assets/ drawn with a body (render: meshes:) */
  struct ModelMesh *mesh;
} ModelRender;

/* A mesh file loaded with assimp when the rig is compiled, drawn moving with its body. */
typedef struct ModelMesh {
  int body;
  char file[1024];
  float colour[3];       /* 0..1 */
  int ntri;
  float *p, *n;          /* 9 * ntri: vertex positions (m) and normals, in the body's coordinates */
} ModelMesh;

#define MODEL_MAX_WARNINGS 8
#define MODEL_WARNING 800

typedef struct Model {
  char rig[MODEL_NAME];  /* rig name */
  char file[512];        /* rig file path */
  int nbody;
  ModelBody *body;
  int nprofile;
  ModelProfile *profile;
  int nbeam;
  ModelBeam *beam;
  int nelem;
  BeamElement *elem;     /* body ids in elements are model body ids */
  int nload;
  ModelLoad *load;
  int nforce;
  ModelForce *force;
  int npoint;
  ModelPoint *point;
  int nwheel;            /* 0, or 2 (left, right) when a template made wheels */
  ModelWheel wheel[2];
  int nactuator;
  ModelActuator actuator[2];
  ModelTest test;
  ModelVehicle vehicle;
  int nplot;             /* the plots every run writes (the rig's, or its test type's defaults) */
  ModelPlot plot[MODEL_MAX_PLOTS];
  int plot_width, plot_height; /* px */
  ModelCompare compare;
  ModelRender render;
  int nwarning;          /* what the compiler accepted but the run should say: "FILE:LINE:COL: warning: ..." */
  char warning[MODEL_MAX_WARNINGS][MODEL_WARNING];
  struct Model *refined; /* TEST_MODES: the same rig with every beam's and region's elements
                          * doubled, for the modes' refinement check; NULL if it cannot be made
                          * (refine_error says why) */
  char refine_error[256];
} Model;

/* Compiles a rig. NULL with err filled ("FILE:LINE:COL: ...") on any invalid input. */
Model *model_compile(const Spec *spec, SpecError *err);
void model_free(Model *m);
/* A thin-walled beam's warping conditions in words ("restrained at both ends", "restrained at the
 * start, free at the end", plus the welded or clamped interior nodes) into buf (torsion_beam.c). */
const char *model_warping_text(const ModelBeam *b, char *buf, size_t len);

/* The profile of a thin-walled beam at axial position s (m). */
void model_profile_at(const ModelBeam *b, double s, Profile *out);

/* Body id by name ("beam.end"), or -1. */
int model_find_body(const Model *m, const char *name);

/* The wheel travel input u (m) at fraction s of the test's period: sine (0, +A, 0, -A, 0), ramp
 * (the same path at constant speed) or the test's table. */
double model_test_input(const ModelTest *t, double s);
/* How wheel w (0 left, 1 right) follows the input u: +1, or for the right wheel -1 (opposite),
 * +1 (parallel) or 0 (single: the right pad holds its height). */
double model_travel_sign(const ModelTest *t, int w);

/* "opposite", "parallel", ... and "sine", "ramp", ...: for run.log. */
const char *model_travel_name(const ModelTest *t);
const char *model_input_name(const ModelTest *t);

/* Point id by name ("axle.wheel_centre_L"), or -1. */
int model_find_point(const Model *m, const char *name);

/* The body at the base of b's multibody (b itself unless welded). */
int model_root(const Model *m, int b);

/* Number of rows of force element f (6 for a bush, 1 otherwise). */
int model_force_rows(const ModelForce *f);

#endif
