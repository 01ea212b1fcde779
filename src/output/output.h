/* output.h: what a run leaves on disk. A run writes into DIR.partial and renames it to DIR
 * when it is finished and every write succeeded, so a directory named DIR always holds a
 * complete run whose summary.json says whether it passed. */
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

/* DIR/plots/NAME.png and .svg for every plot of the model. 0, -1 (a plot cannot be drawn) or
 * PLOT_WRITE_FAILED (a file could not be written). */
int output_plots(const char *run_dir, const Model *m, const Channels *ch, const KpiSet *kpi, char *err, size_t errlen);

/* The longest --out: the files of a run go a few levels below it, within Linux's PATH_MAX
 * (4096), and the buffers that hold their paths are OUTPUT_PATH_MAX long. */
#define OUTPUT_DIR_MAX 3072
#define OUTPUT_PATH_MAX 4096

/* A run directory being written. */
typedef struct {
  char *dir;     /* DIR, as given (without trailing slashes) */
  char *partial; /* DIR.partial: the run being written */
  char *old;     /* DIR.old: the previous run, only while the new one is renamed in */
  char *lock;    /* DIR.lock: held (flock) for the whole run */
  int lock_fd;
} RunDir;

/* Before anything runs: DIR must be absent, an empty directory or a previous run (it has a
 * summary.json); a regular file, a symbolic link (dangling or not), a foreign directory or a
 * path over OUTPUT_DIR_MAX is refused. Takes DIR.lock, so a second run into DIR fails at once
 * with a message; restores DIR from DIR.old if a crash interrupted a commit; creates a fresh
 * DIR.partial. 0, or -1 with err (then call output_close). */
int output_open(RunDir *rd, const char *dir, char *err, size_t errlen);
/* DIR.partial becomes DIR: the previous run is renamed to DIR.old, DIR.partial to DIR, then
 * DIR.old is removed, so a crash at any moment leaves the old run or the new one whole. */
int output_commit(RunDir *rd, char *err, size_t errlen);
/* Releases the lock and frees rd. A run not committed stays in DIR.partial. */
void output_close(RunDir *rd);

/* Takes the lock file `lock` of directory `dir` (flock, released by the kernel if the process
 * dies) for a ctbarig `who` ("run", "study"): a second holder fails at once with
 * "another ctbarig run is writing DIR (it holds DIR.lock) ...". 0 and *fd, or -1 with err. */
int output_lock(const char *lock, const char *dir, const char *who, int *fd, char *err, size_t errlen);
/* Removes the lock file and releases the lock (fd < 0: nothing to do). */
void output_unlock(const char *lock, int fd);

/* "DIR/NAME", malloc'd (NULL when out of memory). */
char *output_join(const char *dir, const char *name);

/* fclose that reports every failed write of the stream, not only the last flush's:
 * 0, or -1 with err "PATH: write failed: No space left on device". */
int output_fclose(FILE *f, const char *path, char *err, size_t errlen);

#endif
