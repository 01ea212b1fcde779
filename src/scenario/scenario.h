/* scenario.h: rig drivers. A driver moves loads or actuators over time, steps the
 * simulation, records channels and decides when a quasi-static point has settled. */
#ifndef CTBARIG_SCENARIO_H
#define CTBARIG_SCENARIO_H

#include <stdio.h>

#include "channels/channels.h"
#include "model/model.h"
#include "sim/sim.h"

typedef struct {
  int settled;            /* 1: the convergence test passed */
  double settle_time;     /* s, simulated time when it passed */
  double velocity_residual; /* m/s, fastest node at the end */
  double angular_residual;  /* rad/s, fastest turning node at the end */
  double force_residual;  /* -, the equilibrium residual (sim/equilibrium.c) at the end (wheel travel:
                           * the largest of the points) */
  int npoint;             /* the equilibrium points (the design hold first for wheel travel, the end of
                           * a static load) ... */
  const SimPoint *point;  /* ... in the SimData of the run: valid until sim_free */
  double wall_time;       /* s */
  int points;             /* quasi-static points recorded (wheel travel) */
  int has_compliance;     /* wheel travel: the wheel-centre compliance at the design position */
  double compliance[12][12]; /* see scenario_wheel_compliance */
} ScenarioResult;

/* Where a run is, for its progress line. */
typedef struct {
  const char *what;   /* "settling", "moving", "running" */
  int point, points;  /* a quasi-static test: the point being solved (1-based; 0: the design
                       * position) of `points`; points 0: the test has no points */
  const char *input;  /* the test's input ("travel", "load factor"), or NULL */
  double value;       /* its value now, in `unit` */
  const char *unit;   /* "mm", "" */
  double t, t_end;    /* s simulated: in the dynamic cycle (t_end its length), or since the start of
                       * a dynamic settling (t_end the most it may take) */
  double residual, residual_limit; /* the equilibrium residual now and settle.force (limit 0: none) */
} ScenarioProgressInfo;

/* Called about every half second of wall time with where the run is. */
typedef void (*ScenarioProgress)(void *user, const ScenarioProgressInfo *p);

/* Called after every recorded row of channels (the last row of ch), with the state it was
 * recorded from (e.g. to render a frame); non-zero stops the run with its message in err. */
typedef int (*ScenarioFrame)(void *user, const SimData *d, const Channels *ch, char *err, size_t errlen);

typedef struct {
  ScenarioProgress progress;
  void *user;
  FILE *log;              /* may be NULL */
  ScenarioFrame frame;    /* may be NULL */
  void *frame_user;
} ScenarioHooks;

/* The frame hook of `hooks` (if any) for the row just recorded: 0, or -1 with err. */
static inline int scenario_frame(const ScenarioHooks *hooks, const SimData *d, const Channels *ch, char *err,
                                 size_t errlen) {
  return hooks && hooks->frame && hooks->frame(hooks->frame_user, d, ch, err, errlen) ? -1 : 0;
}

/* Runs the model's test. Fills channels and KPIs. 0 when the run completed (settled or not,
 * see result), -1 with err on a simulation failure. */
int scenario_run(const Model *m, SimData *d, const ScenarioHooks *hooks, Channels *ch,
                 KpiSet *kpi, ScenarioResult *result, char *err, size_t errlen);

/* One line of run.log about equilibrium point p: "  point INDEX: INPUT = VALUE UNIT, how it
 * was found" (index -1: "design"); the input is p->input * scale. */
void scenario_log_point(FILE *log, int index, const char *input, const char *unit, double scale, const SimPoint *p);

/* The drivers scenario_run dispatches to, one per test type. */
int scenario_static_load(const Model *m, SimData *d, const ScenarioHooks *hooks, Channels *ch,
                         KpiSet *kpi, ScenarioResult *result, char *err, size_t errlen);
int scenario_modes(const Model *m, SimData *d, const ScenarioHooks *hooks, Channels *ch,
                   KpiSet *kpi, ScenarioResult *result, char *err, size_t errlen);
int scenario_wheel_travel(const Model *m, SimData *d, const ScenarioHooks *hooks, Channels *ch,
                          KpiSet *kpi, ScenarioResult *result, char *err, size_t errlen);

/* The 12 x 12 compliance of the two wheel centres (rows: x, y, z displacement and x, y, z
 * rotation of the left, then the right centre, world axes, m and rad; columns: force x, y, z
 * and moment x, y, z at the left, then the right centre, N and N m) of the model linearised
 * about the poses `pose` without its actuators, whose loads (wheel_load, N upward) stay on as
 * dead loads with gravity: K by central differences of the static forces (so preloads give
 * their geometric stiffness), C = G^T K^-1 G. 0, or -1 with err. */
int scenario_wheel_compliance(const Model *m, const Pose *pose, const double wheel_load[2], double C[12][12],
                              char *err, size_t errlen);

/* The same matrix at the state d's world holds now, with K the static solver's analytic tangent
 * (physics/statics.c) in the multibodies' coordinates (the wheels' spin held) instead of central
 * differences in the free bodies': what the wheel travel rig reports. 0, or -1 with err. */
int scenario_wheel_compliance_tangent(const Model *m, SimData *d, const double wheel_load[2], double C[12][12],
                                      char *err, size_t errlen);

/* Natural frequencies (Hz) of the model linearised about its initial pose: K from the
 * element rows (J^T diag(k) J, J by central differences), M lumped; free bodies only.
 * Fills hz[0..count-1] in ascending order and, when share is not NULL, the kinetic-energy
 * share of each mode in the six body-frame directions (tx, ty, tz, rx, ry, rz) of its nodes.
 * 0, or -1 with err. */
/* What a mode is, from its kinetic energy shares (tx, ty, tz, rx, ry, rz; modes.c): "transverse
 * y", "torsion (about x)", ..., or "lateral-torsional (y)" / "(z)" when torsion and a transverse
 * direction each carry 20 % or more. */
const char *scenario_mode_kind(const double share[6]);
int scenario_linear_modes(const Model *m, int count, double *hz, double (*share)[6], char *err,
                          size_t errlen);
/* Mode `mode` (from 0) of the modal model (modes.c), M-normalised: every body's anchor motion,
 * world (translation, rotation; zero for a fixed body). */
int scenario_modal_shape(const Model *m, int mode, double (*u)[6], char *err, size_t errlen);
/* The Rayleigh quotient of a motion of the modal model (modes.c): every body's anchor motion,
 * world (translation m, rotation rad; a CalculiX mode's section motions, say), the warping
 * coordinates condensed (the least strain energy for that motion); *hz = sqrt(U / T) / 2 pi,
 * and energy[0] = u^T K u, energy[1] = u^T M u when energy is not NULL; part_energy (when not
 * NULL, nelem rows): u^T K u of each element's rows 0-5 (axial, shear y, z, torsion, bending y, z)
 * and [6] its warping block (St-Venant, warping, warping shear, taper terms). */
int scenario_modal_rayleigh(const Model *m, const double (*u)[6], double *hz, double energy[2],
                            double (*part_energy)[7], char *err, size_t errlen);
/* The modal model's static answer (modes.c): K u = f for per-body world loads (force N, moment
 * N m) at each body's anchor (the loads' point); u: every anchor's world displacement (m) and
 * rotation (rad), zero for a fixed body. */
int scenario_modal_static(const Model *m, const double (*load)[6], double (*u)[6], char *err, size_t errlen);

#endif
