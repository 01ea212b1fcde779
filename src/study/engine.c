/* engine.c (study): the local engine, a pool of fork()ed workers.
 *
 * Why processes and not threads: each Bullet world is its own (per SimData), but what a run
 * calls is not all thread-safe. Bullet 3.24 keeps global statistics that every world writes
 * without synchronisation during its steps and collision passes (gNumClampedCcdMotions,
 * gNumSplitImpulseRecoveries, gActualNbTests, ...: data races, however harmless their values);
 * PLplot keeps global state; and the other libraries (libyaml, jansson, LAPACK, assimp,
 * OSMesa) were not audited. Processes take the question away, and more: a design that crashes
 * (a bug, an abort in a library) or leaks fails alone. So each worker is forked once from the
 * main process after the study is compiled (copy-on-write: it pays no process start, no exec,
 * no library loading) and evaluates many designs in its own memory; a worker that dies fails
 * only the test it was running, and a new one is forked in its place.
 *
 * One job is one test of one design: "R t id x1 ... xp" (R run, C check only; id names the
 * run directory of --keep-runs; the values %.17g, exact) on the worker's request pipe; the
 * answer is one JSON line (study_test_json) on its result pipe. The main process hands out jobs in design order and polls the result pipes; it
 * alone writes files and draws plots. */
#include <errno.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include <jansson.h>

#include "study/study.h"

typedef struct {
  pid_t pid;
  int to, from;      /* request pipe (write end), result pipe (read end); -1: none */
  int job;           /* the job it runs, or -1 */
  char *buf;         /* the result line being read */
  size_t len, cap;
} Worker;

struct Engine {
  const Study *st;
  int n;
  Worker *w;
};

static int write_all(int fd, const char *p, size_t n) {
  while (n > 0) {
    const ssize_t k = write(fd, p, n);
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return -1;
    p += k, n -= (size_t)k;
  }
  return 0;
}

/* ---- the worker ---- */

static void worker_answer(int out, const TestResult *r) {
  json_t *j = study_test_json(r);
  char *text = j ? json_dumps(j, JSON_COMPACT) : NULL;
  json_decref(j);
  if (!text || write_all(out, text, strlen(text)) || write_all(out, "\n", 1)) _exit(3);
  free(text);
}

static void worker_loop(const Study *st, int in, int out) {
  FILE *f = fdopen(in, "r");
  char *line = NULL;
  size_t cap = 0;
  double *x = calloc((size_t)st->nparam + 1, sizeof *x);
  TestResult *r = malloc(sizeof *r);
  if (!f || !x || !r) _exit(3);
  while (getline(&line, &cap, f) > 0) {
    char *p = line + 1;
    const int run = line[0] == 'R';
    const long t = strtol(p, &p, 10), id = strtol(p, &p, 10);
    for (int j = 0; j < st->nparam; j++) x[j] = strtod(p, &p); /* written by us with %.17g */
    if (t < 0 || t >= st->ntest) _exit(3);
    if (run && st->keep_dir[0]) study_evaluate_kept(st, (int)t, (int)id, x, r);
    else study_evaluate(st, (int)t, x, run, r);
    worker_answer(out, r);
  }
  free(line);
  free(x);
  free(r);
  _exit(0);
}

static void close_fd(int *fd) {
  if (*fd >= 0) close(*fd);
  *fd = -1;
}

static int spawn(Engine *e, int i, char *err, size_t errlen) {
  int req[2], res[2];
  if (pipe(req)) {
    snprintf(err, errlen, "cannot make a pipe: %s", strerror(errno));
    return -1;
  }
  if (pipe(res)) {
    snprintf(err, errlen, "cannot make a pipe: %s", strerror(errno));
    close(req[0]), close(req[1]);
    return -1;
  }
  fflush(NULL); /* nothing buffered is written twice */
  const pid_t pid = fork();
  if (pid < 0) {
    snprintf(err, errlen, "cannot fork a worker: %s", strerror(errno));
    close(req[0]), close(req[1]), close(res[0]), close(res[1]);
    return -1;
  }
  if (pid == 0) {
    for (int k = 0; k < e->n; k++) /* the other workers' pipes: their EOFs must not wait for us */
      if (k != i) close_fd(&e->w[k].to), close_fd(&e->w[k].from);
    close(req[1]), close(res[0]);
    signal(SIGPIPE, SIG_DFL);
    worker_loop(e->st, req[0], res[1]);
  }
  close(req[0]), close(res[1]);
  Worker *w = &e->w[i];
  w->pid = pid, w->to = req[1], w->from = res[0], w->job = -1, w->len = 0;
  return 0;
}

Engine *engine_start(const Study *st, int jobs, char *err, size_t errlen) {
  Engine *e = calloc(1, sizeof *e);
  if (e) e->w = calloc((size_t)(jobs > 0 ? jobs : 1), sizeof *e->w);
  if (!e || !e->w) {
    free(e);
    snprintf(err, errlen, "out of memory");
    return NULL;
  }
  e->st = st;
  e->n = jobs > 0 ? jobs : 1;
  for (int i = 0; i < e->n; i++) e->w[i].to = e->w[i].from = -1, e->w[i].job = -1;
  signal(SIGPIPE, SIG_IGN); /* a dead worker's pipe is an error to handle, not a signal */
  for (int i = 0; i < e->n; i++)
    if (spawn(e, i, err, errlen)) {
      engine_stop(e);
      return NULL;
    }
  return e;
}

static void reap(Worker *w, char *why, size_t size) {
  int status = 0;
  close_fd(&w->to), close_fd(&w->from);
  if (w->pid > 0 && waitpid(w->pid, &status, 0) == w->pid) {
    if (WIFSIGNALED(status)) snprintf(why, size, "the worker running it died of signal %d (%s)", WTERMSIG(status), strsignal(WTERMSIG(status)));
    else snprintf(why, size, "the worker running it exited with status %d", WEXITSTATUS(status));
  } else {
    snprintf(why, size, "the worker running it was lost");
  }
  w->pid = 0;
}

void engine_stop(Engine *e) {
  if (!e) return;
  for (int i = 0; i < e->n; i++) {
    char why[128];
    Worker *w = &e->w[i];
    close_fd(&w->to); /* EOF: the worker ends */
    if (w->pid > 0) reap(w, why, sizeof why);
    free(w->buf);
  }
  free(e->w);
  free(e);
}

typedef struct {
  int n, run, ntest;
  const int *ids;
  const double *x;
  TestResult *r;
  int *left;         /* tests still to come per design */
  int next;          /* next job: design next / ntest, test next % ntest */
} Batch;

static int send_job(Engine *e, Worker *w, Batch *b, char *err, size_t errlen) {
  const int job = b->next++, d = job / b->ntest, t = job % b->ntest;
  char *msg = malloc(32 + (size_t)e->st->nparam * 26);
  if (!msg) {
    snprintf(err, errlen, "out of memory");
    return -1;
  }
  int len = sprintf(msg, "%c %d %d", b->run ? 'R' : 'C', t, b->ids[d]);
  for (int j = 0; j < e->st->nparam; j++) len += sprintf(msg + len, " %.17g", b->x[(size_t)d * e->st->nparam + j]);
  msg[len++] = '\n';
  w->job = job;
  w->len = 0;
  const int rc = write_all(w->to, msg, (size_t)len);
  free(msg);
  return rc ? 1 : 0; /* 1: the worker is gone; its read end says how */
}

/* A job's result is in: count it, and report the design when all its tests are. */
static int finish(Batch *b, int job, EngineDone done, void *user, char *err, size_t errlen) {
  const int d = job / b->ntest;
  if (--b->left[d] == 0 && done) return done(user, d, &b->r[(size_t)d * b->ntest], err, errlen);
  return 0;
}

/* Reads what worker w has written; a complete line finishes its job. 1 when it finished one. */
static int read_worker(Engine *e, int i, Batch *b, char *err, size_t errlen) {
  Worker *w = &e->w[i];
  char chunk[4096];
  const ssize_t k = read(w->from, chunk, sizeof chunk);
  if (k < 0 && errno == EINTR) return 0;
  if (k <= 0) { /* the worker died with the job */
    TestResult *r = &b->r[w->job];
    memset(r, 0, sizeof *r);
    r->status = TEST_FAILED;
    reap(w, r->message, sizeof r->message);
    if (spawn(e, i, err, errlen)) return -1;
    return 1;
  }
  if (w->len + (size_t)k + 1 > w->cap) {
    const size_t cap = (w->len + (size_t)k + 1) * 2;
    char *buf = realloc(w->buf, cap);
    if (!buf) {
      snprintf(err, errlen, "out of memory");
      return -1;
    }
    w->buf = buf, w->cap = cap;
  }
  memcpy(w->buf + w->len, chunk, (size_t)k);
  w->len += (size_t)k;
  if (w->buf[w->len - 1] != '\n') return 0;
  w->buf[w->len] = '\0';
  json_error_t je;
  json_t *j = json_loads(w->buf, 0, &je);
  const int bad = !j || study_test_from_json(j, &b->r[w->job]);
  json_decref(j);
  if (bad) {
    snprintf(err, errlen, "a worker answered what is not a result: %.200s", w->buf);
    return -1;
  }
  return 1;
}

int engine_run(Engine *e, int n, const int *ids, const double *x, int run, TestResult *r, EngineDone done, void *user,
               char *err, size_t errlen) {
  Batch b = {n, run, e->st->ntest, ids, x, r, calloc((size_t)(n > 0 ? n : 1), sizeof(int)), 0};
  struct pollfd *fds = calloc((size_t)e->n, sizeof *fds);
  int *who = calloc((size_t)e->n, sizeof *who);
  int rc = b.left && fds && who ? 0 : -1, running = 0;
  if (rc) snprintf(err, errlen, "out of memory");
  for (int d = 0; d < n && b.left; d++) b.left[d] = b.ntest;
  const int total = n * b.ntest;
  while (rc == 0 && (b.next < total || running > 0)) {
    for (int i = 0; rc == 0 && i < e->n && b.next < total; i++) /* every idle worker gets a job */
      if (e->w[i].job < 0) {
        const int sent = send_job(e, &e->w[i], &b, err, errlen);
        if (sent < 0) rc = -1;
        else running++;
      }
    int nfd = 0;
    for (int i = 0; i < e->n; i++)
      if (e->w[i].job >= 0) fds[nfd].fd = e->w[i].from, fds[nfd].events = POLLIN, fds[nfd].revents = 0, who[nfd++] = i;
    if (rc || nfd == 0) break;
    if (poll(fds, (nfds_t)nfd, -1) < 0) {
      if (errno == EINTR) continue;
      snprintf(err, errlen, "poll: %s", strerror(errno));
      rc = -1;
      break;
    }
    for (int k = 0; rc == 0 && k < nfd; k++) {
      if (!(fds[k].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      const int job = e->w[who[k]].job, got = read_worker(e, who[k], &b, err, errlen);
      if (got < 0) rc = -1;
      if (got == 1) {
        e->w[who[k]].job = -1;
        running--;
        if (finish(&b, job, done, user, err, errlen)) rc = -1;
      }
    }
  }
  free(b.left);
  free(fds);
  free(who);
  return rc;
}
