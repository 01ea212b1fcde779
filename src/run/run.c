/* run.c (run): the order of the jobs of one run (see run.h): the checks before anything runs,
 * the run directory and run.log, the simulation with its progress line and frames, the
 * outputs, the comparison, summary.json, the commit and the one-line result. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli/cli.h"
#include "output/plot.h"
#include "report/report.h"
#include "run/run.h"
#include "sim/sim.h"

/* What the jobs after the simulation share. */
typedef struct {
  const RunOptions *o;
  const Model *m;
  RunDir rd;
  FILE *log;
  char *log_path;
  Channels ch;
  KpiSet kpi;
  ScenarioResult result;
  SimData *d;
  RunInfo info;
  CmpReport *cmp;
  int failed;     /* the run failed (err) */
  int wrote;      /* every output so far written (else werr) */
  int outputs;    /* channels.csv and the plots were written (write_outputs ran) */
  RunProgress prog;
  Renderer *frames;
  char err[1024], werr[1024], unsettled[512];
  char where[256]; /* where the run is: the last progress text, or the last recorded row */
} Run;

static void write_outputs(Run *r);
static int write_reports(Run *r);

/* The run failed with msg (after what was already written): status failed. */
static void fail(Run *r, const char *msg) {
  if (msg != r->err) snprintf(r->err, sizeof r->err, "%s", msg);
  r->failed = 1;
  r->info.status = "failed", r->info.message = r->err;
  fprintf(r->log, "FAILED: %s\n", r->err);
}

/* A write failed: the run is not committed, summary.json (if it can be written) says why. */
static void write_failed(Run *r, const char *msg) {
  r->wrote = 0;
  if (msg != r->werr) snprintf(r->werr, sizeof r->werr, "%s", msg);
}

/* --out (or out/RIG) checked and locked, DIR.partial/run.log open: 0, or EXIT_RUN. */
static int open_run(Run *r) {
  char *default_out = r->o->out ? NULL : output_join("out", r->m->rig);
  if (!r->o->out && !default_out) {
    fprintf(stderr, "ctbarig: out of memory\n");
    return EXIT_RUN;
  }
  const int opened = output_open(&r->rd, r->o->out ? r->o->out : default_out, r->err, sizeof r->err);
  free(default_out);
  if (opened != 0) { /* before anything runs: a file, a symbolic link, a foreign directory, a lock */
    fprintf(stderr, "ctbarig: %s\n", r->err);
    output_close(&r->rd);
    return EXIT_RUN;
  }
  r->log_path = output_join(r->rd.partial, "run.log");
  r->log = r->log_path ? fopen(r->log_path, "w") : NULL;
  if (!r->log || run_interrupt_arm(r->m, &r->rd)) {
    fprintf(stderr, "ctbarig: %s: cannot write: %s\n", r->log_path ? r->log_path : r->rd.partial, strerror(errno));
    if (r->log) fclose(r->log);
    free(r->log_path);
    run_interrupt_disarm();
    output_close(&r->rd);
    return EXIT_RUN;
  }
  setvbuf(r->log, NULL, _IOLBF, 0); /* each line on disk as it is written: an interrupted run keeps them */
  run_interrupt_log(fileno(r->log));
  run_log_model(r->log, r->m);
  return 0;
}

/* An interrupted run (the first SIGINT/SIGTERM, see interrupt.c) ends here, in the ordinary
 * flow of the program (a hook between two steps, or a job's end): run.log says where it was,
 * channels.csv and the plots of what it recorded (a plot it cannot draw is a line in
 * run.log), summary.json and report.html with status interrupted in DIR.partial, which is not
 * committed (DIR stays as it was); DIR.lock removed; the process dies of the signal. */
static _Noreturn void finish_interrupted(Run *r) {
  run_progress_clear(&r->prog);
  if (r->frames) { /* the frames so far on disk; no contact sheet or video */
    char ferr[1024];
    run_finish_frames(r->o, r->m, r->frames, r->rd.partial, 1, r->log, ferr, sizeof ferr);
    r->frames = NULL;
  }
  if (r->outputs) /* the test had ended: the signal came while its outputs or comparison were written */
    snprintf(r->err, sizeof r->err, "interrupted by %s after the test, while its outputs and comparison were written; "
             "%zu row%s of channels recorded, the comparison not finished", run_interrupt_name(), r->ch.rows,
             r->ch.rows == 1 ? "" : "s");
  else
    snprintf(r->err, sizeof r->err, "interrupted by %s %s%s; %zu row%s of channels recorded, the test did not end",
             run_interrupt_name(), r->where[0] ? "at " : "before the test's first point", r->where, r->ch.rows,
             r->ch.rows == 1 ? "" : "s");
  r->failed = 1;
  fprintf(r->log, "INTERRUPTED: %s\n", r->err);
  ScenarioResult result = r->result; /* the test did not end: not settled, whatever its points were */
  result.settled = 0;
  r->info.status = "interrupted", r->info.message = r->err, r->info.result = &result, r->info.compare = NULL;
  if (!r->outputs) write_outputs(r);
  run_interrupt_log(-1);
  char lerr[1024];
  if (output_fclose(r->log, r->log_path, lerr, sizeof lerr) != 0 && r->wrote) write_failed(r, lerr);
  r->log = NULL;
  char *summary_path = output_join(r->rd.partial, "summary.json");
  const int summarised = summary_path && output_summary(summary_path, r->m, &r->ch, &r->kpi, &r->info, r->werr,
                                                        sizeof r->werr) == 0;
  free(summary_path);
  if (summarised) write_reports(r); /* report.html: status interrupted, what was recorded */
  if (r->werr[0]) fprintf(stderr, "ctbarig: while writing the interrupted run: %s\n", r->werr);
  fprintf(stderr, "ctbarig: %s\nctbarig: what it recorded is in %s (report.html); %s is unchanged\n", r->err,
          r->rd.partial, r->rd.dir);
  output_close(&r->rd); /* DIR.lock removed */
  run_interrupt_exit();
}

/* The scenario's progress hook: where the run is, the progress line (unless --quiet) and,
 * once a signal came, the end of the run (between two steps: a settling that goes on for
 * long stops too). */
static void on_progress(void *user, const ScenarioProgressInfo *p) {
  Run *r = user;
  run_progress_text(p, r->where, sizeof r->where);
  if (run_interrupted()) finish_interrupted(r);
  if (!r->o->quiet) run_progress(&r->prog, p);
}

/* The scenario's hook after each recorded row: the frame (--frames); once a signal came, the
 * run stops here (the scenario returns, see simulate). */
static int on_row(void *user, const SimData *d, const Channels *ch, char *err, size_t errlen) {
  Run *r = user;
  if (ch->rows > 0 && ch->nchan > 1) { /* the row's time and the test's input (channels.csv's first columns) */
    const double *row = ch->data + (ch->rows - 1) * (size_t)ch->nchan;
    snprintf(r->where, sizeof r->where, "row %zu (%s = %.6g %s, %s = %.6g %s)", ch->rows, ch->def[0].name,
             row[0] * ch->def[0].scale, ch->def[0].unit, ch->def[1].name, row[1] * ch->def[1].scale, ch->def[1].unit);
  }
  if (run_interrupted()) {
    snprintf(err, errlen, "interrupted");
    return -1;
  }
  return r->frames ? render_frame(r->frames, d, ch, err, errlen) : 0;
}

/* The rig's test, with its progress line and frames; the status it earned. */
static void simulate(Run *r) {
  const RunOptions *o = r->o;
  const Model *m = r->m;
  r->prog = (RunProgress){isatty(STDERR_FILENO) && !o->quiet, 0, 0};
  char *frames_dir = o->frames ? output_join(r->rd.partial, "frames") : NULL;
  if (o->frames) /* the GL context exists only for a run with --frames */
    r->frames = frames_dir ? render_create(m, frames_dir, r->err, sizeof r->err) : NULL;
  free(frames_dir);
  ScenarioHooks hooks = {on_progress, r, r->log, on_row, r};
  r->d = o->frames && !r->frames ? NULL : sim_create(m, r->err, sizeof r->err);
  r->failed = !r->d || scenario_run(m, r->d, &hooks, &r->ch, &r->kpi, &r->result, r->err, sizeof r->err);
  if (run_interrupted()) finish_interrupted(r);
  run_progress_clear(&r->prog);
  Renderer *frames = r->frames;
  r->frames = NULL;
  const char *bad_kpi = r->failed || !r->result.settled ? NULL : run_nonfinite_kpi(&r->kpi);
  if (bad_kpi) { /* a number the run did not compute is not a result */
    snprintf(r->err, sizeof r->err, "KPI %s is not a finite number", bad_kpi);
    r->failed = 1;
  }
  if (frames && run_finish_frames(o, m, frames, r->rd.partial, r->failed, r->log, r->err, sizeof r->err)) r->failed = 1;
  if (!r->failed && !r->result.settled) run_unsettled_message(m, &r->result, r->unsettled, sizeof r->unsettled);
  int coordinates = 0, bandwidth = 0;
  if (r->d) phys_solve_shape(r->d->world, &coordinates, &bandwidth);
  const SimData *d = r->d;
  RunInfo info = {r->failed ? "failed" : r->result.settled ? "ok" : "not_settled",
                  r->failed ? r->err : r->result.settled ? "" : r->unsettled, &r->result, d ? d->steps : 0,
                  d ? d->t : 0.0, d ? phys_last_row_count(d->world) : 0, coordinates, bandwidth,
                  d ? d->extrapolated : NULL, NULL};
  r->info = info;
  if (r->failed) fprintf(r->log, "FAILED: %s\n", r->err);
  else if (!r->result.settled) fprintf(r->log, "NOT SETTLED: %s\n", r->unsettled);
  run_log_extrapolation(o, m, d ? d->extrapolated : NULL, d ? d->steps : 0, r->log);
}

/* channels.csv and the plots. A run that did not settle keeps its status: a plot it cannot
 * draw (too few rows) is a line in run.log, not a failure. */
static void write_outputs(Run *r) {
  r->outputs = 1;
  char *csv_path = output_join(r->rd.partial, "channels.csv");
  r->wrote = csv_path && output_csv(csv_path, &r->ch, r->werr, sizeof r->werr) == 0;
  if (!csv_path) snprintf(r->werr, sizeof r->werr, "out of memory");
  free(csv_path);
  const int interrupted = run_interrupted() != 0; /* the plots of what was recorded */
  if (!r->wrote || (r->failed && !interrupted)) return;
  char perr[1024];
  const int plotted = output_plots(r->rd.partial, r->m, &r->ch, &r->kpi, perr, sizeof perr);
  if (plotted == PLOT_WRITE_FAILED) write_failed(r, perr);
  else if (plotted && interrupted) fprintf(r->log, "plots: not drawn: %s\n", perr);
  else if (plotted && r->result.settled) fail(r, perr); /* a plot the rig asked for cannot be drawn */
  else if (plotted) fprintf(r->log, "plots: not drawn: %s\n", perr);
}

/* The rig's compare block, for a run that settled; a rig with one that did not get there gets
 * a failing JUnit case instead. */
static void compare_outputs(Run *r) {
  const Model *m = r->m;
  if (!r->wrote || !m->compare.enabled || r->o->no_compare) return;
  if (!r->failed && r->result.settled) {
    r->cmp = calloc(1, sizeof *r->cmp);
    const int compared = r->cmp ? run_compare(m, r->rd.partial, &r->kpi, r->cmp, r->log, r->err, sizeof r->err) : -1;
    if (!r->cmp) snprintf(r->err, sizeof r->err, "out of memory");
    if (compared == CMP_WRITE_FAILED) write_failed(r, r->err);
    else if (compared) fail(r, r->err);
    else {
      r->info.status = r->cmp->failed ? "fail" : "pass";
      if (r->cmp->failed) r->info.message = "outside the tolerance of the rig's reference (compare/compare.json)";
      r->info.compare = r->cmp;
      return;
    }
  }
  if (r->wrote && run_junit_failure(r->rd.partial, m, r->info.status, r->info.message, r->werr, sizeof r->werr))
    r->wrote = 0;
}

/* The writers that read the finished run from its files (a report of the whole run, say) go
 * here: after every output, the comparison and summary.json, before the commit. 1 written (or
 * nothing to write), 0 with r->werr. */
static int write_reports(Run *r) {
  return report_run(r->rd.partial, r->o->sets, r->o->nset, r->werr, sizeof r->werr) == 0; /* DIR/report.html */
}

/* run.log closed, summary.json written, the reports, DIR.partial renamed to DIR: 1, or 0. */
static int commit(Run *r) {
  /* From here a signal waits until the run is committed (and acts then); one that came during
   * the outputs or the comparison ends the run as interrupted, before run.log is closed (it
   * writes to it), with the signals unblocked again (a second one still ends it at once). */
  run_interrupt_block(1);
  if (run_interrupted()) {
    run_interrupt_block(0);
    finish_interrupted(r);
  }
  run_interrupt_log(-1);
  char lerr[1024];
  if (output_fclose(r->log, r->log_path, lerr, sizeof lerr) != 0 && r->wrote) write_failed(r, lerr);
  r->log = NULL;
  free(r->log_path);
  r->log_path = NULL;
  if (!r->wrote) { /* summary.json (if it can be written) says why the run was not committed */
    r->info.status = "failed";
    r->info.message = r->werr;
  }
  char *summary_path = output_join(r->rd.partial, "summary.json");
  const int summarised = summary_path && output_summary(summary_path, r->m, &r->ch, &r->kpi, &r->info,
                                                        r->wrote ? r->werr : lerr, sizeof r->werr) == 0;
  free(summary_path);
  r->wrote = r->wrote && summarised;
  r->wrote = r->wrote && write_reports(r);
  const int committed = r->wrote && output_commit(&r->rd, r->werr, sizeof r->werr) == 0;
  run_interrupt_disarm();
  run_interrupt_block(0);
  return committed;
}

int run_rig(const RunOptions *o, const Model *m) {
  if (m->compare.enabled && !o->no_compare && !cli_compare_files_ok(m)) return EXIT_INPUT;
  Run *r = calloc(1, sizeof *r);
  if (!r) {
    fprintf(stderr, "ctbarig: out of memory\n");
    return EXIT_RUN;
  }
  r->o = o, r->m = m;
  int rc = open_run(r);
  if (rc) {
    free(r);
    return rc;
  }
  channels_init(&r->ch);
  if (m->nplot > 0 || (m->compare.enabled && !o->no_compare)) /* the plots' fixed cost during the simulation */
    plot_prepare(m->plot_width, m->plot_height);
  simulate(r);
  write_outputs(r);
  if (run_interrupted()) finish_interrupted(r);
  compare_outputs(r);
  const int committed = commit(r);
  sim_free(r->d);
  channels_free(&r->ch);
  if (!committed) {
    fprintf(stderr, "ctbarig: run failed: %s\nctbarig: the incomplete run is in %s; %s is unchanged\n",
            r->werr[0] ? r->werr : "out of memory", r->rd.partial, r->rd.dir);
    rc = EXIT_RUN;
  } else {
    printf("%s: %s", m->rig, r->info.status);
    for (int i = 0; i < r->kpi.n; i++) printf("  %s = %.6g", r->kpi.kpi[i].name, r->kpi.kpi[i].value);
    printf("\noutputs in %s/ (channels.csv, summary.json, run.log%s)\n", r->rd.dir, o->frames ? ", frames/" : "");
    if (r->failed) fprintf(stderr, "ctbarig: run failed: %s\n", r->err);
    else if (!r->result.settled) fprintf(stderr, "ctbarig: not settled: %s\n", r->unsettled);
    const Kpi *refine = kpi_find(&r->kpi, "refinement_change_pct"); /* the modes' refinement check */
    if (refine && fabs(refine->value) >= 1.0)
      fprintf(stderr, "ctbarig: warning: too few elements for the modes: mode %d moves %+.2f %% when every beam's "
                      "elements are doubled (limit 1 %%; %s/run.log)\n", m->test.modes, refine->value, r->rd.dir);
    const int compare_failed = r->cmp && r->cmp->failed;
    if (compare_failed)
      fprintf(stderr, "ctbarig: %d checks outside the tolerance of the reference: %s/compare/\n", r->cmp->failed,
              r->rd.dir);
    rc = r->failed || !r->result.settled ? EXIT_RUN : compare_failed ? EXIT_TOLERANCE : 0;
  }
  output_close(&r->rd);
  free(r->cmp);
  free(r);
  return rc;
}
