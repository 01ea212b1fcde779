/* model.h: the compiled rig, immutable during a run (the mjModel idea).
 *
 * model_compile() turns a Spec (the rig file tree) into a Model: SI units, validated, with
 * integer ids instead of names. Templates (a beam split into nodes and elements, later the
 * CTBA) are expanded here, so the simulation sees only generic bodies, elements and loads.
 * Everything that changes during a run lives in SimData (src/sim/data.h), never here. */
#ifndef CTBARIG_MODEL_H
#define CTBARIG_MODEL_H

#include "elements/beam.h"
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
} ModelBody;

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
  int warping_restrained; /* thin-walled: both ends welded, warping restrained */
  int shear_centre_offset; /* thin-walled: honour the shear-centre offset (else at the centroid) */
  int warping_shear;     /* thin-walled: shear deformation of the warping torsion (else Vlasov) */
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
  double force[3];  /* N, world, at the body frame origin, full value (ramped by the rig) */
  double moment[3]; /* N m, world */
} ModelLoad;

typedef enum { TEST_STATIC_LOAD, TEST_MODES } TestType;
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
  double settle_force;  /* ... and |sum of loads + reactions| / |loads| below this */
  int settle_steps;     /* ... for this many consecutive steps */
  double gravity[3];    /* m/s^2 */
  int probe_body;       /* body whose displacement is the KPI (the first load's body) */
  double probe_dir[3];  /* unit direction of the first load's force (or moment) */
  int probe_is_rotation; /* 1 when the first load is a pure moment */
  int modes;            /* TEST_MODES: how many natural frequencies */
} ModelTest;

typedef struct {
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
  ModelTest test;
} Model;

/* Compiles a rig. NULL with err filled ("FILE:LINE:COL: ...") on any invalid input. */
Model *model_compile(const Spec *spec, SpecError *err);
void model_free(Model *m);

/* The profile of a thin-walled beam at axial position s (m). */
void model_profile_at(const ModelBeam *b, double s, Profile *out);

/* Body id by name ("beam.end"), or -1. */
int model_find_body(const Model *m, const char *name);

#endif
