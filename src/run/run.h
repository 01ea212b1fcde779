/* run.h: one run of a rig, `ctbarig run RIG.yaml`: the run directory (lock, partial, commit),
 * run.log, the progress line, the simulation, the outputs (channels, plots, frames), the
 * rig's comparison with its reference, summary.json and the one-line result. One file per
 * job: command.c (the options), run.c (the order of the jobs), interrupt.c (SIGINT/SIGTERM),
 * progress.c, log.c (run.log's model lines), frames.c, compare.c, status.c (what a run that
 * did not settle or failed says), junit.c (a JUnit case for a rig that failed before its
 * comparison). */
#ifndef CTBARIG_RUN_RUN_H
#define CTBARIG_RUN_RUN_H

#include <stddef.h>
#include <stdio.h>

#include "channels/channels.h"
#include "compare/compare.h"
#include "model/model.h"
#include "output/output.h"
#include "render/render.h"
#include "scenario/scenario.h"

typedef struct {
  const char *out;  /* --out DIR, or NULL: out/RIG */
  const char **sets; /* the --set overrides, in order (for the reports) */
  int nset;
  int quiet;        /* no progress line, no warnings on stderr */
  int no_compare;   /* skip the rig's compare block */
  int frames;       /* render frames */
  int video;        /* and encode them (implies frames) */
} RunOptions;

/* Runs the compiled rig into its run directory; the exit code (cli.h). */
int run_rig(const RunOptions *o, const Model *m);

/* ---- the jobs (internal to src/run/) ---- */

/* interrupt.c: the first SIGINT/SIGTERM writes DIR.partial/summary.json "interrupted" and sets
 * the flag run_interrupted() returns (the signal, 0: none): the run stops at its next point,
 * writes what it recorded and ends by run_interrupt_exit (the process dies of the signal). A
 * second signal adds a line to run.log, removes DIR.lock and ends the process at once. */
int run_interrupt_arm(const Model *m, const RunDir *rd); /* 0, or -1 */
void run_interrupt_log(int fd);                          /* run.log's descriptor, -1: none */
void run_interrupt_block(int block);                     /* the commit is not cut short */
void run_interrupt_disarm(void);
int run_interrupted(void);
const char *run_interrupt_name(void);                    /* "SIGINT" or "SIGTERM" */
_Noreturn void run_interrupt_exit(void);                 /* dies of the signal */

/* progress.c: the progress line (a live line on a terminal, a line every 5 s otherwise). */
typedef struct {
  int tty;
  int width;        /* characters of the live line shown, to clear */
  long last_line;   /* s: when the last non-terminal line was printed */
} RunProgress;
void run_progress(void *user, const ScenarioProgressInfo *p);
/* The line's text: "point 17/41, travel +23.4 mm, settling", "design position, travel +0 mm,
 * settling", "travel +12.5 mm, running, t = 0.250 s of 1 s", "load factor +1, settling, t =
 * 2.300 s of at most 83 s, residual 3.10e-04 (settle.force 1e-06)". */
void run_progress_text(const ScenarioProgressInfo *p, char *buf, size_t len);
void run_progress_clear(RunProgress *p);

/* log.c: run.log's description of the model, and the tables that were extrapolated. */
void run_log_model(FILE *log, const Model *m);
void run_log_extrapolation(const RunOptions *o, const Model *m, const long *extrapolated, long steps, FILE *log);

/* frames.c: the last frames, the contact sheet and the video into partial/frames: 0, or -1
 * with err (a run that failed already keeps its own message). Frees the renderer. */
int run_finish_frames(const RunOptions *o, const Model *m, Renderer *frames, const char *partial, int failed, FILE *log,
                      char *err, size_t errlen);

/* compare.c: the rig's compare block against the run being written in dir (its channels.csv,
 * and its KPIs for a reference summary): 0 (pass or fail, see r), -1 with err, or
 * CMP_WRITE_FAILED. */
int run_compare(const Model *m, const char *dir, const KpiSet *kpi, CmpReport *r, FILE *log, char *err, size_t errlen);

/* status.c: what a run that did not settle says: the point (and its input) and the residual
 * that failed, e.g. "point 3 of 41 (travel +10 mm) did not settle within test.settle.max_time:
 * equilibrium residual 2.1e-05, settle.force 1e-06". */
void run_unsettled_message(const Model *m, const ScenarioResult *r, char *msg, size_t len);
/* The name of a KPI that is not a finite number, or NULL. */
const char *run_nonfinite_kpi(const KpiSet *kpi);

/* junit.c: DIR/compare/junit.xml with one failing case (the rig's name, the status and the
 * message) for a rig with a compare block that did not get to its comparison: a JUnit
 * dashboard shows it red, not missing. 0, or -1 with err. */
int run_junit_failure(const char *dir, const Model *m, const char *status, const char *message, char *err,
                      size_t errlen);

#endif
