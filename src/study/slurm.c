/* slurm.c (study): a study as a Slurm job array. DIR/slurm/array.sbatch runs one shard per
 * array task (`ctbarig study STUDY --shard I/N --out DIR/shards/I --jobs J`, I the task id,
 * J the task's CPUs), merge.sbatch merges the shards into DIR (`ctbarig study merge
 * DIR/shards/1 ... DIR/shards/N --out DIR`), and submit.sh submits the array and then the merge with
 * --dependency=afterok on it. Paths are absolute, so the scripts run from anywhere on a
 * cluster that shares the file system. A shard that is submitted again resumes (its journal). */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "output/output.h"
#include "study/study.h"

static int mkdir_p(const char *path) {
  char buf[OUTPUT_PATH_MAX];
  snprintf(buf, sizeof buf, "%s", path);
  for (char *p = buf + 1; *p; p++)
    if (*p == '/') {
      *p = '\0';
      if (mkdir(buf, 0777) && errno != EEXIST) return -1;
      *p = '/';
    }
  return mkdir(buf, 0777) && errno != EEXIST ? -1 : 0;
}

/* A shell word in single quotes. */
static void quoted(char *out, size_t size, const char *s) {
  size_t n = 0;
  if (n + 1 < size) out[n++] = '\'';
  for (const char *c = s; *c && n + 5 < size; c++) {
    if (*c == '\'') memcpy(out + n, "'\\''", 4), n += 4;
    else out[n++] = *c;
  }
  if (n + 1 < size) out[n++] = '\'';
  out[n] = '\0';
}

static int write_script(const char *dir, const char *name, const char *text, char *err, size_t errlen) {
  char *path = output_join(dir, name);
  const int rc = path ? study_write_file(path, text, err, errlen) : -1;
  if (rc == 0) chmod(path, 0755);
  free(path);
  return rc;
}

int study_write_slurm(const Study *st, const char *exe, const char *dir, int nshard, int jobs, char *err, size_t errlen) {
  char abs[OUTPUT_PATH_MAX], sdir[OUTPUT_PATH_MAX + 16], q_exe[2 * OUTPUT_PATH_MAX], q_file[2 * OUTPUT_PATH_MAX],
      q_dir[2 * OUTPUT_PATH_MAX];
  if (mkdir_p(dir) || !realpath(dir, abs)) {
    snprintf(err, errlen, "%s: cannot create: %s", dir, strerror(errno));
    return -1;
  }
  snprintf(sdir, sizeof sdir, "%s/slurm", abs);
  if (mkdir_p(sdir)) {
    snprintf(err, errlen, "%s: cannot create: %s", sdir, strerror(errno));
    return -1;
  }
  quoted(q_exe, sizeof q_exe, exe);
  quoted(q_file, sizeof q_file, st->abs_file);
  quoted(q_dir, sizeof q_dir, abs);
  char q_sets[16 * 1100] = "";
  for (int i = 0; i < st->ncli_set; i++) {
    char q[1100];
    quoted(q, sizeof q, st->cli_set[i]);
    snprintf(q_sets + strlen(q_sets), sizeof q_sets - strlen(q_sets), " --set %s", q);
  }
  const size_t size = 4 * (strlen(q_exe) + strlen(q_file) + strlen(q_dir)) + strlen(q_sets) + 4096;
  char *text = malloc(size);
  if (!text) {
    snprintf(err, errlen, "out of memory");
    return -1;
  }
  snprintf(text, size,
           "#!/bin/bash\n"
           "# Study %s (%d designs) as a job array: one shard per task (ctbarig study --slurm).\n"
           "#SBATCH --job-name=%s\n"
           "#SBATCH --array=1-%d\n"
           "#SBATCH --cpus-per-task=%d\n"
           "#SBATCH --output=%s/slurm/shard_%%a.log\n"
           "set -euo pipefail\n"
           "exec %s study %s%s --shard \"${SLURM_ARRAY_TASK_ID}/%d\" --out %s/shards/\"${SLURM_ARRAY_TASK_ID}\" "
           "--jobs \"${SLURM_CPUS_PER_TASK:-%d}\" --timeout %.17g\n",
           st->name, st->ndesign, st->name, nshard, jobs, abs, q_exe, q_file, q_sets, nshard, q_dir, jobs, st->timeout);
  int rc = write_script(sdir, "array.sbatch", text, err, errlen);
  snprintf(text, size,
           "#!/bin/bash\n"
           "# Study %s: the shards of array.sbatch merged into %s (results.csv, plots, study.json).\n"
           "#SBATCH --job-name=%s-merge\n"
           "#SBATCH --output=%s/slurm/merge.log\n"
           "set -euo pipefail\n"
           "shards=()\n"
           "for ((i = 1; i <= %d; i++)); do shards+=(%s/shards/\"$i\"); done\n"
           "exec %s study merge \"${shards[@]}\" --out %s\n",
           st->name, abs, st->name, abs, nshard, q_dir, q_exe, q_dir);
  if (rc == 0) rc = write_script(sdir, "merge.sbatch", text, err, errlen);
  snprintf(text, size,
           "#!/bin/sh\n"
           "# Submits study %s: the shards as a job array, then the merge once all of them succeeded.\n"
           "set -eu\n"
           "array=$(sbatch --parsable %s/slurm/array.sbatch)\n"
           "array=${array%%%%;*}\n"
           "merge=$(sbatch --parsable --dependency=afterok:\"$array\" %s/slurm/merge.sbatch)\n"
           "echo \"submitted job array $array (%d shards) and merge job ${merge%%%%;*}\"\n",
           st->name, q_dir, q_dir, nshard);
  if (rc == 0) rc = write_script(sdir, "submit.sh", text, err, errlen);
  free(text);
  return rc;
}
