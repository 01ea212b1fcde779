/* evaluate.c (study): one test of one design, in memory. The test's rig is loaded afresh,
 * its own set: list applied, then the test's overrides, then every parameter path set to the
 * design's value with spec_set (as --set would: "%.17g", so the model gets the design's exact
 * number), compiled and run like `ctbarig run --no-compare` without an output directory.
 * Also the best design as a rig file of its own (study_write_rig). */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <jansson.h>

#include "channels/channels.h"
#include "model/model.h"
#include "output/output.h"
#include "scenario/scenario.h"
#include "sim/sim.h"
#include "study/study.h"

const char *study_status_name(TestStatus s) {
  static const char *const names[] = {"ok", "not_settled", "failed", "invalid"};
  return names[s];
}

char **study_design_sets(const Study *st, int t, const double *x, int *n) {
  const StudyTest *test = &st->test[t];
  int count = test->nset;
  for (int j = 0; j < st->nparam; j++) count += st->param[j].npath;
  char **sets = calloc((size_t)count + 1, sizeof *sets);
  *n = 0;
  if (!sets) return NULL;
  for (int i = 0; i < test->nset; i++) sets[(*n)++] = strdup(test->set[i]);
  for (int j = 0; j < st->nparam; j++)
    for (int k = 0; k < st->param[j].npath; k++) {
      char buf[320];
      snprintf(buf, sizeof buf, "%s=%.17g", st->param[j].path[k], x[j]);
      sets[(*n)++] = strdup(buf);
    }
  for (int i = 0; i < *n; i++)
    if (!sets[i]) {
      study_sets_free(sets, *n);
      *n = 0;
      return NULL;
    }
  return sets;
}

void study_sets_free(char **sets, int n) {
  for (int i = 0; sets && i < n; i++) free(sets[i]);
  free(sets);
}

static void set_message(TestResult *r, TestStatus status, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
static void set_message(TestResult *r, TestStatus status, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(r->message, sizeof r->message, fmt, ap);
  va_end(ap);
  r->status = status;
  for (char *c = r->message; *c; c++) /* one CSV field, one line */
    if (*c == '\n' || *c == '\r') *c = ' ';
}

/* The test's rig with the design applied, compiled; NULL with r set. */
static Model *load_design(const Study *st, int t, const double *x, TestResult *r) {
  SpecError err;
  int n = 0;
  char **sets = study_design_sets(st, t, x, &n);
  if (!sets) {
    set_message(r, TEST_FAILED, "out of memory");
    return NULL;
  }
  Spec *spec = spec_load_in(st->test[t].rig, st->include_root, &err);
  int rc = spec ? spec_apply_sets(spec, "set", &err) : -1;
  for (int i = 0; rc == 0 && i < n; i++) rc = spec_set(spec, sets[i], &err);
  Model *m = rc == 0 ? model_compile(spec, &err) : NULL;
  if (!m) set_message(r, TEST_INVALID, "%s", err.msg);
  spec_free(spec);
  study_sets_free(sets, n);
  return m;
}

Model *study_compile_design(const Study *st, int t, const double *x, TestResult *r) {
  memset(r, 0, sizeof *r);
  return load_design(st, t, x, r);
}

void study_run_model(const Model *m, TestResult *r) {
  memset(r, 0, sizeof *r);
  char err[1024] = "";
  Channels ch;
  KpiSet kpi = {0};
  ScenarioResult result = {0};
  channels_init(&ch);
  SimData *d = sim_create(m, err, sizeof err);
  if (!d || scenario_run(m, d, NULL, &ch, &kpi, &result, err, sizeof err)) {
    set_message(r, TEST_FAILED, "%s", err[0] ? err : "the run failed");
  } else if (!result.settled) {
    set_message(r, TEST_NOT_SETTLED, "%s", m->test.type == TEST_WHEEL_TRAVEL ? "a point did not settle within test.settle.max_time"
                                                                              : "the run did not settle within test.max_time");
  } else {
    r->status = TEST_OK;
    for (int i = 0; i < kpi.n && r->status == TEST_OK; i++)
      if (!isfinite(kpi.kpi[i].value)) set_message(r, TEST_FAILED, "KPI %s is not a finite number", kpi.kpi[i].name);
  }
  for (int i = 0; i < kpi.n && i < STUDY_KPI_MAX; i++) {
    snprintf(r->kpi[i].name, sizeof r->kpi[i].name, "%s", kpi.kpi[i].name);
    snprintf(r->kpi[i].unit, sizeof r->kpi[i].unit, "%s", kpi.kpi[i].unit);
    r->kpi[i].value = kpi.kpi[i].value;
    r->nkpi = i + 1;
  }
  sim_free(d);
  channels_free(&ch);
}

void study_evaluate(const Study *st, int t, const double *x, int run, TestResult *r) {
  Model *m = study_compile_design(st, t, x, r);
  if (m && run) study_run_model(m, r);
  model_free(m);
}

/* ---- the design as a rig file ---------------------------------------------------------------- */

/* A plain scalar that reads back as the same text (in block and flow context alike). */
static int plain_ok(const char *t) {
  if (!t[0] || t[0] == ' ' || t[strlen(t) - 1] == ' ' || strchr("-?:!&*|>'\"%@`#", t[0])) {
    if (!(t[0] == '-' && t[1] && t[1] != ' ')) return 0; /* -5 is fine */
  }
  if (strpbrk(t, ",[]{}#\"'\n\t\\")) return 0;
  return strstr(t, ": ") == NULL && t[strlen(t) - 1] != ':';
}

static void emit_scalar(FILE *f, const char *t, int quoted) {
  if (!quoted && plain_ok(t)) {
    fputs(t, f);
    return;
  }
  fputc('"', f);
  for (const char *c = t; *c; c++) {
    if (*c == '"' || *c == '\\') fputc('\\', f);
    if (*c == '\n') fputs("\\n", f);
    else if (*c == '\t') fputs("\\t", f);
    else fputc(*c, f);
  }
  fputc('"', f);
}

/* A relative file name in the tree (property_file:, a mesh's file:) as an absolute path, from
 * the directory of the file it was written in. */
static void emit_path(FILE *f, const SpecNode *n, const char *rig) {
  const char *from = n->file ? n->file : rig, *slash = strrchr(from, '/');
  char joined[4096], real[4096];
  if (n->text[0] == '/' || !n->text[0]) {
    emit_scalar(f, n->text, n->quoted);
    return;
  }
  if (slash) snprintf(joined, sizeof joined, "%.*s/%s", (int)(slash - from), from, n->text);
  else snprintf(joined, sizeof joined, "%s", n->text);
  emit_scalar(f, realpath(joined, real) ? real : joined, 1);
}

static int is_path_key(const char *key) { return strcmp(key, "property_file") == 0 || strcmp(key, "file") == 0; }

static void emit_flow(FILE *f, const SpecNode *n, const char *key, const char *rig) {
  if (n->kind == SPEC_SCALAR) {
    if (key && is_path_key(key)) emit_path(f, n, rig);
    else emit_scalar(f, n->text, n->quoted);
    return;
  }
  fputc(n->kind == SPEC_MAP ? '{' : '[', f);
  for (int i = 0; i < n->n; i++) {
    if (i) fputs(", ", f);
    if (n->kind == SPEC_MAP) {
      emit_scalar(f, n->keys[i]->text, n->keys[i]->quoted);
      fputs(": ", f);
    }
    emit_flow(f, n->items[i], n->kind == SPEC_MAP ? n->keys[i]->text : NULL, rig);
  }
  fputc(n->kind == SPEC_MAP ? '}' : ']', f);
}

static void emit_block(FILE *f, const SpecNode *map, int indent, int top, const char *rig) {
  for (int i = 0; i < map->n; i++) {
    const char *key = map->keys[i]->text;
    const SpecNode *v = map->items[i];
    if (top && (strcmp(key, "compare") == 0 || strcmp(key, "set") == 0)) continue;
    fprintf(f, "%*s", indent, "");
    emit_scalar(f, key, map->keys[i]->quoted);
    fputc(':', f);
    if (v->kind == SPEC_MAP && v->n > 0) {
      fputc('\n', f);
      emit_block(f, v, indent + 2, 0, rig);
    } else if (v->kind == SPEC_SEQ && v->n > 0 && v->items[0]->kind != SPEC_SCALAR) {
      fputc('\n', f);
      for (int k = 0; k < v->n; k++) {
        fprintf(f, "%*s- ", indent + 2, "");
        emit_flow(f, v->items[k], NULL, rig);
        fputc('\n', f);
      }
    } else {
      fputc(' ', f);
      emit_flow(f, v, key, rig);
      fputc('\n', f);
    }
  }
}

int study_write_rig(const Study *st, int t, const double *x, const char *path, char *err, size_t errlen) {
  SpecError e;
  Spec *spec = spec_load_in(st->test[t].rig, st->include_root, &e);
  if (!spec) {
    snprintf(err, errlen, "%s", e.msg);
    return -1;
  }
  int n = 0;
  char **sets = study_design_sets(st, t, x, &n);
  FILE *f = sets ? fopen(path, "w") : NULL;
  if (!f) {
    snprintf(err, errlen, "%.900s: cannot write", path);
    spec_free(spec);
    study_sets_free(sets, n);
    return -1;
  }
  const SpecNode *root = spec_root(spec), *own = spec_get(root, "set");
  fprintf(f, "# %s: test %s of study %s (%s), one design: the rig %s with its includes inlined,\n"
             "# without its compare: block, and the design's overrides in set: below.\n",
          path, st->test[t].name, st->name, st->file, st->test[t].rig);
  emit_block(f, root, 0, 1, spec_file(spec));
  fputs("set:\n", f);
  for (int i = 0; own && own->kind == SPEC_SEQ && i < own->n; i++) {
    fputs("  - ", f);
    emit_scalar(f, own->items[i]->text, 1);
    fputc('\n', f);
  }
  for (int i = 0; i < n; i++) {
    fputs("  - ", f);
    emit_scalar(f, sets[i], 1);
    fputc('\n', f);
  }
  study_sets_free(sets, n);
  spec_free(spec);
  return output_fclose(f, path, err, errlen);
}

/* ---- runs kept on disk ----------------------------------------------------------------------- */

int study_spawn(char *const argv[], const char *log, char *err, size_t errlen) {
  fflush(NULL);
  const pid_t pid = fork();
  if (pid < 0) {
    snprintf(err, errlen, "cannot fork: %s", strerror(errno));
    return -1;
  }
  if (pid == 0) {
    if (log) {
      const int fd = open(log, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
      if (fd < 0 || dup2(fd, STDOUT_FILENO) < 0 || dup2(fd, STDERR_FILENO) < 0) _exit(127);
    }
    execv(argv[0], argv);
    _exit(127);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) {
      snprintf(err, errlen, "waitpid: %s", strerror(errno));
      return -1;
    }
  if (WIFSIGNALED(status)) {
    snprintf(err, errlen, "%s died of signal %d (%s)", argv[0], WTERMSIG(status), strsignal(WTERMSIG(status)));
    return -1;
  }
  if (WEXITSTATUS(status) == 127) {
    snprintf(err, errlen, "cannot run %s", argv[0]);
    return -1;
  }
  return WEXITSTATUS(status);
}

static int read_summary(const char *path, TestResult *r) {
  json_error_t je;
  json_t *j = json_load_file(path, 0, &je), *kpi = NULL, *units = NULL;
  const char *status = NULL, *message = NULL;
  int rc = -1;
  if (j && !json_unpack(j, "{s:s, s:s, s:o, s:{s:o}}", "status", &status, "message", &message, "kpi", &kpi, "units", "kpi",
                        &units)) {
    const char *key;
    json_t *v;
    r->status = !strcmp(status, "ok") ? TEST_OK : !strcmp(status, "not_settled") ? TEST_NOT_SETTLED : TEST_FAILED;
    snprintf(r->message, sizeof r->message, "%s", message);
    json_object_foreach(kpi, key, v) {
      if (r->nkpi >= STUDY_KPI_MAX) break;
      StudyKpi *k = &r->kpi[r->nkpi++];
      const json_t *u = json_object_get(units, key);
      snprintf(k->name, sizeof k->name, "%s", key);
      snprintf(k->unit, sizeof k->unit, "%s", json_is_string(u) ? json_string_value(u) : "");
      k->value = json_is_number(v) ? json_number_value(v) : NAN;
    }
    rc = 0;
  }
  json_decref(j);
  return rc;
}

static int make_dir(const char *path) { return mkdir(path, 0777) != 0 && errno != EEXIST ? -1 : 0; }

void study_evaluate_kept(const Study *st, int t, int id, const double *x, TestResult *r) {
  char dir[4200], rig[4400], out[4400], log[4400], summary[4500], err[1024];
  memset(r, 0, sizeof *r);
  snprintf(dir, sizeof dir, "%s/%d", st->keep_dir, id);
  snprintf(rig, sizeof rig, "%s/%s.yaml", dir, st->test[t].name);
  snprintf(out, sizeof out, "%s/%s", dir, st->test[t].name);
  snprintf(log, sizeof log, "%s/%s.out", dir, st->test[t].name);
  snprintf(summary, sizeof summary, "%s/summary.json", out);
  if (make_dir(st->keep_dir) || make_dir(dir)) {
    set_message(r, TEST_FAILED, "%s: cannot create: %s", dir, strerror(errno));
    return;
  }
  if (study_write_rig(st, t, x, rig, err, sizeof err)) {
    set_message(r, TEST_FAILED, "%s", err);
    return;
  }
  char *argv[] = {(char *)st->exe, "run", rig, "--out", out, "--no-compare", "--quiet", NULL};
  const int rc = study_spawn(argv, log, err, sizeof err);
  if (rc < 0) set_message(r, TEST_FAILED, "%s", err);
  else if (rc == 2) set_message(r, TEST_INVALID, "ctbarig run %s: the rig was refused (%s)", rig, log);
  else if (read_summary(summary, r)) set_message(r, TEST_FAILED, "%s: no summary (exit %d; %s)", summary, rc, log);
}
