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
 * answer is one line on its result pipe: 'K' (a check whose compiled model the worker kept, or
 * a run of a kept model) or '-', then the result as JSON (study_test_json). The main process hands out the checks
 * in blocks of designs (a design's tests to one worker, one after another) and the runs to the
 * workers that kept their models, polls the result pipes; it alone writes files and draws plots.
 *
 * A design is compiled once: the worker that checked a test of a design keeps its model (up
 * to its share of STUDY_CACHE_BYTES) and the run of that test goes to the same worker, which
 * runs the kept model and frees it. Each worker first takes the runs whose models it holds,
 * in design order; an idle worker with none left takes one from the end of the longest other
 * list and compiles it again. Where a job ran never changes its result: a run of a model does
 * not change the model (const), and the model is the same compiled twice.
 *
 * Timeouts: a job that takes longer than st->timeout seconds is stopped (its worker killed,
 * SIGKILL, and replaced); its test fails with "timed out after N s", the others go on. */
#include <errno.h>
#include <malloc.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <jansson.h>

#include "study/study.h"

typedef struct {
  pid_t pid;
  int to, from;      /* request pipe (write end), result pipe (read end); -1: none */
  int job;           /* the job it runs, or -1 */
  double started;    /* s (monotonic), when it got the job */
  int timed_out;     /* it was stopped for taking too long ... */
  char stopped[128]; /* ... and why */
  char *buf;         /* the result line being read */
  size_t len, cap;
} Worker;

struct Engine {
  const Study *st;
  int n;
  Worker *w;
  pid_t *holder;     /* per design test ((id - 1) * ntest + t): the worker that keeps its model, or 0 */
  long nkey;
  EngineStats stats;
};

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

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

static void worker_answer(int out, const TestResult *r, int kept) {
  json_t *j = study_test_json(r);
  char *text = j ? json_dumps(j, JSON_COMPACT) : NULL;
  json_decref(j);
  if (!text || write_all(out, kept ? "K" : "-", 1) || write_all(out, text, strlen(text)) || write_all(out, "\n", 1)) _exit(3);
  free(text);
}

/* The models this worker compiled for checks, kept for the runs: per design test, within a
 * share of STUDY_CACHE_BYTES (the heap the compile took, measured). */
typedef struct {
  Model **m;
  long n;
  double bytes, budget;
} Kept;

static Model **kept_slot(Kept *k, const Study *st, long id, long t) {
  if (id < 1 || id > st->ndesign) return NULL;
  if (!k->m) {
    k->n = (long)st->ndesign * st->ntest;
    k->m = calloc((size_t)k->n, sizeof *k->m);
    if (!k->m) return NULL;
  }
  return &k->m[(id - 1) * st->ntest + t];
}

static void worker_job(const Study *st, Kept *k, int run, long t, long id, const double *x, TestResult *r, int out) {
  Model **slot = kept_slot(k, st, id, t);
  if (run && st->keep_dir[0]) {
    study_evaluate_kept(st, (int)t, (int)id, x, r);
  } else if (run && slot && *slot) { /* compiled by this worker's check */
    study_run_model(*slot, r);
    model_free(*slot);
    *slot = NULL;
    worker_answer(out, r, 1);
    return;
  } else if (run) {
    study_evaluate(st, (int)t, x, 1, r);
  } else {
    const size_t before = mallinfo2().uordblks;
    Model *m = study_compile_design(st, (int)t, x, r);
    const double bytes = (double)mallinfo2().uordblks - (double)before;
    if (m && slot && !*slot && k->bytes + bytes <= k->budget) {
      *slot = m;
      k->bytes += bytes;
      worker_answer(out, r, 1);
      return;
    }
    model_free(m);
  }
  worker_answer(out, r, 0);
}

static void worker_loop(const Study *st, int in, int out, int jobs) {
  FILE *f = fdopen(in, "r");
  char *line = NULL;
  size_t cap = 0;
  double *x = calloc((size_t)st->nparam + 1, sizeof *x);
  TestResult *r = malloc(sizeof *r);
  Kept k = {NULL, 0, 0.0, STUDY_CACHE_BYTES / (jobs > 0 ? jobs : 1)};
  if (!f || !x || !r) _exit(3);
  while (getline(&line, &cap, f) > 0) {
    char *p = line + 1;
    const int run = line[0] == 'R';
    const long t = strtol(p, &p, 10), id = strtol(p, &p, 10);
    for (int j = 0; j < st->nparam; j++) x[j] = strtod(p, &p); /* written by us with %.17g */
    if (t < 0 || t >= st->ntest) _exit(3);
    worker_job(st, &k, run, t, id, x, r, out);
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
    worker_loop(e->st, req[0], res[1], e->n);
  }
  close(req[0]), close(res[1]);
  Worker *w = &e->w[i];
  w->pid = pid, w->to = req[1], w->from = res[0], w->job = -1, w->len = 0, w->timed_out = 0;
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
  e->nkey = (long)st->ndesign * st->ntest;
  e->holder = calloc((size_t)(e->nkey > 0 ? e->nkey : 1), sizeof *e->holder);
  if (!e->holder) {
    free(e->w), free(e);
    snprintf(err, errlen, "out of memory");
    return NULL;
  }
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
    if (w->timed_out) snprintf(why, size, "%s", w->stopped);
    else if (WIFSIGNALED(status)) snprintf(why, size, "the worker running it died of signal %d (%s)", WTERMSIG(status), strsignal(WTERMSIG(status)));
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
  free(e->holder);
  free(e->w);
  free(e);
}

/* The jobs of one engine_run: job = design d * ntest + test t. Runs are queued per worker
 * (the jobs whose models it kept, in order) and in one list of the rest (queue[e->n]). */
typedef struct {
  int *job;
  int head, tail;
} Queue;

typedef struct {
  int n, run, ntest;
  const int *ids;
  const double *x;
  TestResult *r;
  int *left;         /* tests still to come per design */
  char *taken;       /* per job: sent to a worker */
  Queue *queue;      /* e->n + 1 */
  int sent;          /* jobs sent so far */
} Batch;

static long key_of(const Engine *e, const Batch *b, int job) {
  const int id = b->ids[job / b->ntest];
  return id >= 1 && id <= e->st->ndesign ? (long)(id - 1) * b->ntest + job % b->ntest : -1;
}

/* Which queue job goes to. Checks: worker i takes the i-th block of designs, each design's
 * tests one after another, so its tests' compiles of the same axle solve the torsion beam's
 * warping once (src/model/warping_memo.c); idle workers still take from the others' tails.
 * Runs: its model's holder if that worker is still the one that kept it. */
static int queue_of(const Engine *e, const Batch *b, int job) {
  if (!b->run) return (int)((long)(job / b->ntest) * e->n / (b->n > 0 ? b->n : 1));
  const long key = key_of(e, b, job);
  if (key >= 0 && e->holder[key] > 0)
    for (int i = 0; i < e->n; i++)
      if (e->w[i].pid == e->holder[key]) return i;
  return e->n;
}

static int batch_init(Engine *e, Batch *b) {
  const int total = b->n * b->ntest;
  b->left = calloc((size_t)(b->n > 0 ? b->n : 1), sizeof *b->left);
  b->taken = calloc((size_t)(total > 0 ? total : 1), 1);
  b->queue = calloc((size_t)e->n + 1, sizeof *b->queue);
  if (!b->left || !b->taken || !b->queue) return -1;
  for (int d = 0; d < b->n; d++) b->left[d] = b->ntest;
  int *count = calloc((size_t)e->n + 1, sizeof *count), *where = malloc(sizeof(int) * (size_t)(total > 0 ? total : 1));
  int rc = count && where ? 0 : -1;
  for (int j = 0; rc == 0 && j < total; j++) count[where[j] = queue_of(e, b, j)]++;
  for (int q = 0; rc == 0 && q <= e->n; q++)
    if (!(b->queue[q].job = malloc(sizeof(int) * (size_t)(count[q] > 0 ? count[q] : 1)))) rc = -1;
  for (int j = 0; rc == 0 && j < total; j++) {
    Queue *q = &b->queue[where[j]];
    q->job[q->tail++] = j;
  }
  free(count), free(where);
  return rc;
}

static void batch_free(Engine *e, Batch *b) {
  for (int q = 0; b->queue && q <= e->n; q++) free(b->queue[q].job);
  free(b->queue), free(b->taken), free(b->left);
}

static int queue_size(const Queue *q) { return q->tail - q->head; }

/* The next job for worker i: its own, then the unowned ones, then the last of the longest
 * other queue (its owner would come to it last). -1: none left. */
static int next_job(Engine *e, Batch *b, int i) {
  Queue *own[2] = {&b->queue[i], &b->queue[e->n]};
  for (int k = 0; k < 2; k++) {
    Queue *q = own[k];
    while (q->head < q->tail && b->taken[q->job[q->head]]) q->head++;
    if (q->head < q->tail) return q->job[q->head++];
  }
  for (;;) {
    Queue *longest = NULL;
    for (int k = 0; k < e->n; k++) {
      Queue *q = &b->queue[k];
      while (q->head < q->tail && b->taken[q->job[q->tail - 1]]) q->tail--;
      if (k != i && queue_size(q) > 0 && (!longest || queue_size(q) > queue_size(longest))) longest = q;
    }
    if (!longest) return -1;
    const int job = longest->job[--longest->tail];
    if (!b->taken[job]) return job;
  }
}

static int send_job(Engine *e, int i, Batch *b, int job, char *err, size_t errlen) {
  Worker *w = &e->w[i];
  const int d = job / b->ntest, t = job % b->ntest;
  char *msg = malloc(32 + (size_t)e->st->nparam * 26);
  if (!msg) {
    snprintf(err, errlen, "out of memory");
    return -1;
  }
  int len = sprintf(msg, "%c %d %d", b->run ? 'R' : 'C', t, b->ids[d]);
  for (int j = 0; j < e->st->nparam; j++) len += sprintf(msg + len, " %.17g", b->x[(size_t)d * e->st->nparam + j]);
  msg[len++] = '\n';
  b->taken[job] = 1;
  b->sent++;
  w->job = job;
  w->len = 0;
  w->started = now();
  const long key = key_of(e, b, job);
  if (b->run && key >= 0) e->holder[key] = 0; /* the model is run (and freed) or compiled again */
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

/* Reads what worker i has written; a complete line finishes its job. 1 when it finished one. */
static int read_worker(Engine *e, int i, Batch *b, char *err, size_t errlen) {
  Worker *w = &e->w[i];
  char chunk[4096];
  const ssize_t k = read(w->from, chunk, sizeof chunk);
  if (k < 0 && errno == EINTR) return 0;
  if (k <= 0) { /* the worker died with the job (or was stopped) */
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
  json_t *j = w->len > 1 ? json_loads(w->buf + 1, 0, &je) : NULL;
  const int bad = !j || (w->buf[0] != 'K' && w->buf[0] != '-') || study_test_from_json(j, &b->r[w->job]);
  json_decref(j);
  if (bad) {
    snprintf(err, errlen, "a worker answered what is not a result: %.200s", w->buf);
    return -1;
  }
  const long key = key_of(e, b, w->job);
  if (!b->run && key >= 0) e->holder[key] = w->buf[0] == 'K' ? w->pid : 0;
  if (b->run && w->buf[0] == 'K') e->stats.runs_of_kept++;
  else if (b->run) e->stats.runs_compiled++;
  return 1;
}

/* Stops the workers whose job has run longer than the timeout; the time poll may wait (ms). */
static int watch_timeouts(Engine *e) {
  const double limit = e->st->timeout, t = now();
  double wait = -1.0;
  if (!(limit > 0)) return -1;
  for (int i = 0; i < e->n; i++) {
    Worker *w = &e->w[i];
    if (w->job < 0 || w->timed_out) continue;
    const double left = w->started + limit - t;
    if (left <= 0) {
      w->timed_out = 1;
      snprintf(w->stopped, sizeof w->stopped, "timed out after %g s (the study's timeout; its worker was stopped)", limit);
      kill(w->pid, SIGKILL); /* its result pipe then reads EOF: read_worker fails the test */
    } else if (wait < 0 || left < wait) {
      wait = left;
    }
  }
  return wait < 0 ? -1 : (int)fmin(ceil(1e3 * wait) + 1, 1e9);
}

int engine_run(Engine *e, int n, const int *ids, const double *x, int run, TestResult *r, EngineDone done, void *user,
               char *err, size_t errlen) {
  Batch b = {n, run, e->st->ntest, ids, x, r, NULL, NULL, NULL, 0};
  struct pollfd *fds = calloc((size_t)e->n, sizeof *fds);
  int *who = calloc((size_t)e->n, sizeof *who);
  int rc = fds && who && batch_init(e, &b) == 0 ? 0 : -1, running = 0;
  if (rc) snprintf(err, errlen, "out of memory");
  const int total = n * b.ntest;
  while (rc == 0 && (b.sent < total || running > 0)) {
    for (int i = 0; rc == 0 && i < e->n && b.sent < total; i++) /* every idle worker gets a job */
      if (e->w[i].job < 0) {
        const int job = next_job(e, &b, i);
        if (job < 0) break;
        const int sent = send_job(e, i, &b, job, err, errlen);
        if (sent < 0) rc = -1;
        else running++;
      }
    int nfd = 0;
    for (int i = 0; i < e->n; i++)
      if (e->w[i].job >= 0) fds[nfd].fd = e->w[i].from, fds[nfd].events = POLLIN, fds[nfd].revents = 0, who[nfd++] = i;
    if (rc || nfd == 0) break;
    const int got_fds = poll(fds, (nfds_t)nfd, watch_timeouts(e));
    if (got_fds < 0) {
      if (errno == EINTR) continue;
      snprintf(err, errlen, "poll: %s", strerror(errno));
      rc = -1;
      break;
    }
    if (got_fds == 0) {
      watch_timeouts(e);
      continue;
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
  batch_free(e, &b);
  free(fds);
  free(who);
  return rc;
}

EngineStats engine_stats(const Engine *e) { return e->stats; }
