/* results.c (study): the study directory, resumable in place.
 *
 * DIR is locked for the whole study (DIR.lock, flock: a second study into DIR fails at once).
 * DIR/designs.jsonl is the journal: a header line with the study's fingerprint, then one line
 * per complete design (every test's status, message and KPIs, values exact), appended and
 * flushed as each design completes, in completion order. A study run again into DIR skips the
 * designs its journal has (a last line cut short by a crash is dropped); a journal of another
 * study (another fingerprint: the file, a rig or the designs changed) is refused. results.csv
 * and study.json are made from the journal's designs, sorted by id, and each is written to
 * NAME.tmp and renamed, so DIR never holds half a table. Shards are study directories of
 * their own; `study merge` reads their journals. */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <dirent.h>

#include <jansson.h>

#include "output/output.h"
#include "study/study.h"
#include "util/file.h"

static int fail(char *err, size_t errlen, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static int fail(char *err, size_t errlen, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(err, errlen, fmt, ap);
  va_end(ap);
  return -1;
}

/* ---- a test's result as JSON ---- */

json_t *study_test_json(const TestResult *r) {
  json_t *k = json_array();
  for (int i = 0; k && i < r->nkpi; i++)
    json_array_append_new(k, json_pack("[s, s, o]", r->kpi[i].name, r->kpi[i].unit,
                                       isfinite(r->kpi[i].value) ? json_real(r->kpi[i].value) : json_null()));
  return json_pack("{s:s, s:s, s:o}", "status", study_status_name(r->status), "message", r->message, "kpi", k);
}

int study_test_from_json(const json_t *j, TestResult *r) {
  const char *status = NULL, *message = NULL;
  json_t *k = NULL;
  memset(r, 0, sizeof *r);
  if (json_unpack((json_t *)j, "{s:s, s:s, s:o}", "status", &status, "message", &message, "kpi", &k) || !json_is_array(k))
    return -1;
  int found = 0;
  for (int s = 0; s <= TEST_INVALID; s++)
    if (strcmp(status, study_status_name((TestStatus)s)) == 0) r->status = (TestStatus)s, found = 1;
  if (!found || json_array_size(k) > STUDY_KPI_MAX) return -1;
  snprintf(r->message, sizeof r->message, "%s", message);
  for (size_t i = 0; i < json_array_size(k); i++) {
    const char *name = NULL, *unit = NULL;
    json_t *v = NULL;
    if (json_unpack(json_array_get(k, i), "[s, s, o]", &name, &unit, &v)) return -1;
    snprintf(r->kpi[i].name, sizeof r->kpi[i].name, "%s", name);
    snprintf(r->kpi[i].unit, sizeof r->kpi[i].unit, "%s", unit);
    r->kpi[i].value = json_is_number(v) ? json_number_value(v) : NAN;
  }
  r->nkpi = (int)json_array_size(k);
  return 0;
}

/* ---- the journal ---- */

static char *header_line(const Study *st) {
  json_t *h = json_pack("{s:s, s:s, s:i, s:i, s:i}", "study", st->name, "fingerprint", "", "designs", st->ndesign, "tests",
                        st->ntest, "parameters", st->nparam);
  char fp[32];
  snprintf(fp, sizeof fp, "%016llx", (unsigned long long)st->fingerprint);
  if (h) json_object_set_new(h, "fingerprint", json_string(fp));
  char *text = h ? json_dumps(h, JSON_COMPACT | JSON_PRESERVE_ORDER) : NULL;
  json_decref(h);
  return text;
}

static char *design_line(const Study *st, const DesignResult *r) {
  json_t *x = json_array(), *tests = json_array();
  for (int j = 0; x && j < st->nparam; j++) json_array_append_new(x, json_real(st->x[(size_t)(r->id - 1) * st->nparam + j]));
  for (int t = 0; tests && t < st->ntest; t++) json_array_append_new(tests, study_test_json(&r->test[t]));
  json_t *line = json_pack("{s:i, s:o, s:o}", "id", r->id, "x", x, "tests", tests);
  char *text = line ? json_dumps(line, JSON_COMPACT | JSON_PRESERVE_ORDER) : NULL;
  json_decref(line);
  return text;
}

/* One journal line into res[id - 1]; -1 if it is not a design of this study. */
static int parse_design(const Study *st, const char *line, DesignResult *res) {
  json_error_t je;
  json_t *j = json_loads(line, 0, &je), *tests = NULL;
  int id = 0, rc = -1;
  if (j && !json_unpack(j, "{s:i, s:o}", "id", &id, "tests", &tests) && id >= 1 && id <= st->ndesign &&
      json_array_size(tests) == (size_t)st->ntest) {
    DesignResult *r = &res[id - 1];
    rc = 0;
    for (int t = 0; rc == 0 && t < st->ntest; t++) rc = study_test_from_json(json_array_get(tests, (size_t)t), &r->test[t]);
    r->done = rc == 0;
  }
  json_decref(j);
  return rc;
}

/* Reads a journal: its header must be this study's; the complete lines go into res. *good is
 * the length of the text up to the last complete line. */
static int read_journal(const char *path, const Study *st, DesignResult *res, int *found, size_t *good, char *err,
                        size_t errlen) {
  char *text = NULL, why[256];
  size_t len = 0;
  *found = 0, *good = 0;
  if (file_read(path, FILE_READ_MAX, &text, &len, why, sizeof why)) return fail(err, errlen, "%s: cannot read: %s", path, why);
  char *want = header_line(st), *nl = strchr(text, '\n');
  int rc = 0;
  if (!want) rc = fail(err, errlen, "out of memory");
  else if (!nl || (size_t)(nl - text) != strlen(want) || strncmp(text, want, strlen(want)) != 0)
    rc = fail(err, errlen, "%s is the journal of another study, or of this one before its file, a rig or its designs changed "
              "(fingerprint %016llx); use another --out or remove it", path, (unsigned long long)st->fingerprint);
  for (char *p = nl ? nl + 1 : NULL; rc == 0 && p && *p;) {
    char *end = strchr(p, '\n');
    if (!end) break; /* cut short by a crash: dropped */
    *end = '\0';
    if (parse_design(st, p, res)) rc = fail(err, errlen, "%s: a line that is not a design of this study: %.100s", path, p);
    else (*found)++;
    p = end + 1;
    *good = (size_t)(p - text);
  }
  if (rc == 0 && *good == 0) *good = (size_t)(nl - text) + 1;
  free(want);
  free(text);
  return rc;
}

int study_read_journal(const char *dir, const Study *st, DesignResult *res, int *found, char *err, size_t errlen) {
  char *path = output_join(dir, "designs.jsonl");
  size_t good = 0;
  const int rc = path ? read_journal(path, st, res, found, &good, err, errlen) : fail(err, errlen, "out of memory");
  free(path);
  return rc;
}

static int is_study_dir(const char *dir) {
  DIR *d = opendir(dir);
  if (!d) return 0;
  struct dirent *e;
  int foreign = 0, ours = 0;
  while ((e = readdir(d))) {
    if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, "..")) continue;
    ours |= !strcmp(e->d_name, "designs.jsonl") || !strcmp(e->d_name, "study.json");
    foreign |= strcmp(e->d_name, "slurm") && strcmp(e->d_name, "shards"); /* --slurm makes these first */
  }
  closedir(d);
  return !foreign || ours;
}

static int mkdirs(const char *path) {
  char buf[OUTPUT_PATH_MAX];
  if (strlen(path) >= sizeof buf) return -1;
  snprintf(buf, sizeof buf, "%s", path);
  for (char *p = buf + 1; *p; p++)
    if (*p == '/') {
      *p = '\0';
      if (mkdir(buf, 0777) && errno != EEXIST) return -1;
      *p = '/';
    }
  return mkdir(buf, 0777) && errno != EEXIST ? -1 : 0;
}

static int check_dir(const char *dir, char *err, size_t errlen) {
  struct stat st;
  if (strlen(dir) > OUTPUT_DIR_MAX) return fail(err, errlen, "--out is longer than %d characters", OUTPUT_DIR_MAX);
  if (lstat(dir, &st) != 0) return errno == ENOENT ? 0 : fail(err, errlen, "%s: %s", dir, strerror(errno));
  if (S_ISLNK(st.st_mode)) return fail(err, errlen, "%s is a symbolic link; give the directory itself as --out", dir);
  if (!S_ISDIR(st.st_mode)) return fail(err, errlen, "%s exists and is not a directory; not replacing it", dir);
  if (!is_study_dir(dir))
    return fail(err, errlen, "%s exists and is not a ctbarig study directory (no designs.jsonl); not writing into it", dir);
  return 0;
}

int study_dir_open(StudyDir *sd, const char *dir, const Study *st, DesignResult *res, char *err, size_t errlen) {
  memset(sd, 0, sizeof *sd);
  sd->lock_fd = -1;
  size_t n = strlen(dir);
  while (n > 1 && dir[n - 1] == '/') n--;
  if (n == 0) return fail(err, errlen, "--out is empty");
  sd->dir = strndup(dir, n);
  sd->lock = sd->dir ? malloc(n + 6) : NULL;
  if (!sd->lock) return fail(err, errlen, "out of memory");
  snprintf(sd->lock, n + 6, "%s.lock", sd->dir);
  if (check_dir(sd->dir, err, errlen)) return -1;
  if (mkdirs(sd->dir)) return fail(err, errlen, "%s: cannot create: %s", sd->dir, strerror(errno));
  if (output_lock(sd->lock, sd->dir, "study", &sd->lock_fd, err, errlen) || check_dir(sd->dir, err, errlen)) return -1;
  sd->journal_path = output_join(sd->dir, "designs.jsonl");
  if (!sd->journal_path) return fail(err, errlen, "out of memory");
  struct stat s;
  if (stat(sd->journal_path, &s) == 0) {
    int found = 0;
    size_t good = 0;
    if (read_journal(sd->journal_path, st, res, &found, &good, err, errlen)) return -1;
    if ((size_t)s.st_size != good && truncate(sd->journal_path, (off_t)good) != 0)
      return fail(err, errlen, "%s: cannot drop its incomplete last line: %s", sd->journal_path, strerror(errno));
    sd->journal = fopen(sd->journal_path, "a");
    return sd->journal ? 0 : fail(err, errlen, "%s: cannot append: %s", sd->journal_path, strerror(errno));
  }
  char *header = header_line(st);
  sd->journal = header ? fopen(sd->journal_path, "w") : NULL;
  if (!sd->journal) {
    free(header);
    return fail(err, errlen, "%s: cannot write: %s", sd->journal_path, strerror(errno));
  }
  fprintf(sd->journal, "%s\n", header);
  free(header);
  if (fflush(sd->journal) || ferror(sd->journal)) return fail(err, errlen, "%s: write failed: %s", sd->journal_path, strerror(errno));
  return 0;
}

int study_dir_append(StudyDir *sd, const Study *st, const DesignResult *r, char *err, size_t errlen) {
  char *line = design_line(st, r);
  if (!line) return fail(err, errlen, "out of memory");
  fprintf(sd->journal, "%s\n", line);
  free(line);
  if (fflush(sd->journal) || ferror(sd->journal))
    return fail(err, errlen, "%s: write failed: %s", sd->journal_path, strerror(errno ? errno : EIO));
  return 0;
}

void study_dir_close(StudyDir *sd) {
  if (sd->journal) fclose(sd->journal);
  output_unlock(sd->lock, sd->lock_fd);
  free(sd->dir);
  free(sd->lock);
  free(sd->journal_path);
  memset(sd, 0, sizeof *sd);
  sd->lock_fd = -1;
}

/* ---- results.csv ---- */

void study_kpi_columns(const Study *st, const DesignResult *res, int n, KpiColumns *cols) {
  memset(cols, 0, sizeof *cols);
  for (int d = 0; d < n; d++) {
    if (!res[d].done) continue;
    for (int t = 0; t < st->ntest; t++) {
      const TestResult *r = &res[d].test[t];
      for (int k = 0; k < r->nkpi; k++) {
        int have = 0;
        for (int c = 0; c < cols->nkpi[t] && !have; c++) have = strcmp(cols->kpi[t][c].name, r->kpi[k].name) == 0;
        if (!have && cols->nkpi[t] < STUDY_KPI_MAX) cols->kpi[t][cols->nkpi[t]++] = r->kpi[k];
      }
    }
  }
}

double study_kpi_value(const TestResult *r, const char *name) {
  if (r->status != TEST_OK) return NAN;
  for (int k = 0; k < r->nkpi; k++)
    if (strcmp(r->kpi[k].name, name) == 0) return r->kpi[k].value;
  return NAN;
}

static int test_index(const Study *st, const char *name) {
  for (int t = 0; t < st->ntest; t++)
    if (strcmp(st->test[t].name, name) == 0) return t;
  return -1;
}

int study_targets_met(const Study *st, const TestResult *tests) {
  if (st->ntarget == 0) return -1;
  for (int i = 0; i < st->ntarget; i++) {
    const StudyTarget *g = &st->target[i];
    const double v = study_kpi_value(&tests[test_index(st, g->test)], g->kpi);
    const int ok = g->kind == TARGET_VALUE ? fabs(v - g->value) <= g->tol : v >= g->min && v <= g->max;
    if (!ok) return 0; /* NAN: not met */
  }
  return 1;
}

static void csv_text(FILE *f, const char *t) {
  if (!strpbrk(t, ",\"\n\r")) {
    fputs(t, f);
    return;
  }
  fputc('"', f);
  for (const char *c = t; *c; c++) {
    if (*c == '"') fputc('"', f);
    fputc(*c, f);
  }
  fputc('"', f);
}

static void csv_header(FILE *f, const Study *st, const KpiColumns *cols) {
  fputs("id", f);
  for (int j = 0; j < st->nparam; j++) {
    fputc(',', f);
    if (st->param[j].unit[0]) fprintf(f, "%s [%s]", st->param[j].name, st->param[j].unit);
    else fputs(st->param[j].name, f);
  }
  if (st->ntarget) fputs(",targets", f);
  for (int t = 0; t < st->ntest; t++) {
    fprintf(f, ",%s.status", st->test[t].name);
    for (int k = 0; k < cols->nkpi[t]; k++) fprintf(f, ",%s.%s [%s]", st->test[t].name, cols->kpi[t][k].name, cols->kpi[t][k].unit);
    fprintf(f, ",%s.message", st->test[t].name);
  }
  fputc('\n', f);
}

static void csv_row(FILE *f, const Study *st, const DesignResult *r, const double *x, const KpiColumns *cols) {
  fprintf(f, "%d", r->id);
  for (int j = 0; j < st->nparam; j++) fprintf(f, ",%.10g", x[j]);
  if (st->ntarget) fprintf(f, ",%s", study_targets_met(st, r->test) ? "met" : "missed");
  for (int t = 0; t < st->ntest; t++) {
    fprintf(f, ",%s", study_status_name(r->test[t].status));
    for (int k = 0; k < cols->nkpi[t]; k++) {
      const double v = study_kpi_value(&r->test[t], cols->kpi[t][k].name);
      fputc(',', f);
      if (isfinite(v)) fprintf(f, "%.10g", v);
    }
    fputc(',', f);
    csv_text(f, r->test[t].message);
  }
  fputc('\n', f);
}

/* Opens PATH.tmp; study_close_tmp renames it to PATH once every write succeeded. */
static FILE *open_tmp(const char *path, char **tmp, char *err, size_t errlen) {
  *tmp = malloc(strlen(path) + 5);
  if (!*tmp) {
    fail(err, errlen, "out of memory");
    return NULL;
  }
  sprintf(*tmp, "%s.tmp", path);
  FILE *f = fopen(*tmp, "w");
  if (!f) fail(err, errlen, "%s: cannot write: %s", *tmp, strerror(errno));
  return f;
}

static int close_tmp(FILE *f, const char *path, char *tmp, char *err, size_t errlen) {
  int rc = output_fclose(f, tmp, err, errlen);
  if (rc == 0 && rename(tmp, path) != 0) rc = fail(err, errlen, "%s: cannot rename to %s: %s", tmp, path, strerror(errno));
  if (rc) remove(tmp);
  free(tmp);
  return rc;
}

int study_write_results(const char *path, const Study *st, const DesignResult *res, int n, const KpiColumns *cols,
                        char *err, size_t errlen) {
  char *tmp = NULL;
  FILE *f = open_tmp(path, &tmp, err, errlen);
  if (!f) {
    free(tmp);
    return -1;
  }
  csv_header(f, st, cols);
  for (int d = 0; d < n; d++)
    if (res[d].done) csv_row(f, st, &res[d], &st->x[(size_t)d * st->nparam], cols);
  return close_tmp(f, path, tmp, err, errlen);
}

int study_write_file(const char *path, const char *text, char *err, size_t errlen) {
  char *tmp = NULL;
  FILE *f = open_tmp(path, &tmp, err, errlen);
  if (!f) {
    free(tmp);
    return -1;
  }
  fputs(text, f);
  return close_tmp(f, path, tmp, err, errlen);
}

/* ---- study.json ---- */

static const char *doe_name(DoeType t) {
  static const char *const names[] = {"none", "full_factorial", "latin_hypercube", "one_at_a_time", "csv"};
  return names[t];
}

static json_t *parameters_json(const Study *st) {
  json_t *a = json_array();
  for (int j = 0; a && j < st->nparam; j++) {
    const StudyParam *p = &st->param[j];
    json_t *paths = json_array(), *levels = json_array();
    for (int k = 0; k < p->npath; k++) json_array_append_new(paths, json_string(p->path[k]));
    for (int k = 0; k < p->nlevel; k++) json_array_append_new(levels, json_real(p->levels[k]));
    json_array_append_new(a, json_pack("{s:s, s:s, s:o, s:f, s:f, s:f, s:o}", "name", p->name, "unit", p->unit, "paths", paths,
                                       "base", p->base, "low", p->lo, "high", p->hi, "levels", levels));
  }
  return a;
}

static json_t *targets_json(const Study *st) {
  json_t *a = json_array();
  for (int i = 0; a && i < st->ntarget; i++) {
    const StudyTarget *g = &st->target[i];
    char kpi[STUDY_NAME + STUDY_KPI_NAME + 2];
    snprintf(kpi, sizeof kpi, "%s.%s", g->test, g->kpi);
    if (g->kind == TARGET_VALUE)
      json_array_append_new(a, json_pack("{s:s, s:f, s:f}", "kpi", kpi, "value", g->value, "tolerance", g->tol));
    else
      json_array_append_new(a, json_pack("{s:s, s:o, s:o}", "kpi", kpi, "min", isfinite(g->min) ? json_real(g->min) : json_null(),
                                         "max", isfinite(g->max) ? json_real(g->max) : json_null()));
  }
  return a;
}

static json_t *counts_json(const Study *st, const DesignResult *res, int n) {
  int complete = 0, ok = 0, met = 0, status[4] = {0};
  for (int d = 0; d < n; d++) {
    if (!res[d].done) continue;
    complete++;
    int all = 1;
    for (int t = 0; t < st->ntest; t++) status[res[d].test[t].status]++, all &= res[d].test[t].status == TEST_OK;
    ok += all;
    met += study_targets_met(st, res[d].test) == 1;
  }
  return json_pack("{s:i, s:i, s:i, s:i, s:{s:i, s:i, s:i, s:i}}", "designs", st->ndesign, "complete", complete,
                   "all_tests_ok", ok, "met_targets", met, "tests", "ok", status[TEST_OK], "not_settled",
                   status[TEST_NOT_SETTLED], "failed", status[TEST_FAILED], "invalid", status[TEST_INVALID]);
}

static void add_text(json_t *root, const char *key, const char *text) {
  json_error_t je;
  json_t *j = text ? json_loads(text, 0, &je) : NULL;
  if (j) json_object_set_new(root, key, j);
}

int study_write_json(const char *path, const Study *st, const DesignResult *res, int n, const StudyRunInfo *info,
                     char *err, size_t errlen) {
  json_t *tests = json_array(), *root = json_object();
  for (int t = 0; tests && t < st->ntest; t++)
    json_array_append_new(tests, json_pack("{s:s, s:s}", "name", st->test[t].name, "rig", st->test[t].rig));
  char fp[32], shard[32];
  snprintf(fp, sizeof fp, "%016llx", (unsigned long long)st->fingerprint);
  snprintf(shard, sizeof shard, "%d/%d", info->shard, info->nshard);
  json_object_set_new(root, "study", json_string(st->name));
  json_object_set_new(root, "file", json_string(st->abs_file));
  json_object_set_new(root, "fingerprint", json_string(fp));
  json_object_set_new(root, "tests", tests);
  json_t *sets = json_array();
  for (int i = 0; sets && i < st->ncli_set; i++) json_array_append_new(sets, json_string(st->cli_set[i]));
  json_object_set_new(root, "command_line_sets", sets);
  json_object_set_new(root, "parameters", parameters_json(st));
  json_object_set_new(root, "design", json_pack("{s:s, s:i, s:i, s:I, s:s}", "type", doe_name(st->doe), "levels", st->levels,
                                                "samples", st->samples, "seed", (json_int_t)st->seed, "file", st->csv));
  json_object_set_new(root, "targets", targets_json(st));
  json_object_set_new(root, "counts", counts_json(st, res, n));
  json_object_set_new(root, "evaluated_now", json_integer(info->evaluated));
  json_object_set_new(root, "resumed", json_integer(info->resumed));
  json_object_set_new(root, "wall_time_s", json_real(info->wall_time));
  json_object_set_new(root, "engine", json_pack("{s:s, s:i, s:o, s:I, s:I}", "type", info->engine, "jobs", info->jobs, "shard",
                                                info->nshard ? json_string(shard) : json_null(), "runs_of_checked_models",
                                                (json_int_t)info->stats.runs_of_kept, "runs_compiled_again",
                                                (json_int_t)info->stats.runs_compiled));
  add_text(root, "optimise", info->optimise_json);
  add_text(root, "verify_fe", info->fe_json);
  char *text = json_dumps(root, JSON_INDENT(2) | JSON_PRESERVE_ORDER | JSON_REAL_PRECISION(17));
  json_decref(root);
  if (!text) return fail(err, errlen, "out of memory");
  const size_t len = strlen(text);
  char *with_nl = realloc(text, len + 2);
  if (!with_nl) {
    free(text);
    return fail(err, errlen, "out of memory");
  }
  memcpy(with_nl + len, "\n", 2);
  const int rc = study_write_file(path, with_nl, err, errlen);
  free(with_nl);
  return rc;
}
