/* report.h (report): DIR/report.html, one self-contained page for a run or a study, to hand
 * to a colleague: what was run, its status, KPIs, plots, comparison, frames, solver figures
 * and warnings. The page is written from the files of DIR alone (summary.json, run.log,
 * plots/, compare/, frames/; study.json, results.csv, sensitivity.csv, plots/), after they
 * are complete and before the directory is committed, so it says what the record says; it
 * embeds everything (SVG inline, PNG as data: URIs) and loads nothing. The same files give
 * the same bytes (no wall time, no date). */
#ifndef CTBARIG_REPORT_H
#define CTBARIG_REPORT_H

#include <stddef.h>

/* DIR/report.html for the run in `dir` (DIR.partial during a run); `sets` are the command
 * line's --set texts (nset of them), shown as the run's overrides. 0, or -1 with err
 * "PATH: what is wrong" (a file of the run that cannot be read, a write that failed). */
int report_run(const char *dir, const char *const *sets, int nset, char *err, size_t errlen);

/* DIR/report.html for the study in `dir`. 0, or -1 with err. */
int report_study(const char *dir, char *err, size_t errlen);

#endif
