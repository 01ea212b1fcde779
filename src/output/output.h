/* output.h: what a run leaves on disk. A run writes into DIR.partial and renames it to DIR
 * when it is finished, so a directory named DIR always holds a complete run whose
 * summary.json says whether it passed. */
#ifndef CTBARIG_OUTPUT_H
#define CTBARIG_OUTPUT_H

#include <stddef.h>
#include <stdio.h>

#include "channels/channels.h"
#include "model/model.h"
#include "compare/compare.h"
#include "scenario/scenario.h"

/* channels.csv: one column per channel, header "name [unit]", values in file units. */
int output_csv(const char *path, const Channels *ch, char *err, size_t errlen);

typedef struct {
  const char *status;   /* "ok", "not_settled", "failed" */
  const char *message;  /* "" or what went wrong */
  const ScenarioResult *result;
  long steps;
  double sim_time;      /* s */
  int rows;             /* constraint rows per step (with a stiffness or damping, last step) */
  int coordinates;      /* the row solve's unknowns (the multibodies' coordinates) */
  int bandwidth;        /* and its half bandwidth */
  const long *extrapolated; /* nforce or NULL: steps with a force element's table extrapolated */
  const CmpReport *compare; /* the rig's compare block, or NULL */
} RunInfo;

/* summary.json: rig, status, kpi, units, solver settings, settle test, wall time. */
int output_summary(const char *path, const Model *m, const Channels *ch, const KpiSet *kpi,
                   const RunInfo *info, char *err, size_t errlen);

/* DIR/plots/NAME.png and .svg for every plot of the model. 0 or -1. */
int output_plots(const char *run_dir, const Model *m, const Channels *ch, const KpiSet *kpi, char *err, size_t errlen);

/* Creates DIR.partial (removing a stale one) and writes its path into partial. */
int output_begin(const char *dir, char *partial, size_t len, char *err, size_t errlen);
/* Replaces DIR by DIR.partial. An existing DIR is removed only if it holds a previous run
 * (a summary.json) or is empty. */
int output_commit(const char *dir, const char *partial, char *err, size_t errlen);

#endif
