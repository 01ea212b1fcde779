/* test_run_safety.c: a run never loses a previous run and never says ok about what it did
 * not verify (issue 11's reproducers, each as the user would meet it):
 *  - inputs that are not regular files (/dev/zero, a FIFO) are refused at once, by check,
 *    run and compare;
 *  - a bad --out (a regular file, a dangling symbolic link, a foreign directory, a path too
 *    long) is refused before the simulation starts, and leaves no DIR.partial;
 *  - DIR.lock: a second run into a locked DIR fails at once; two runs started together give
 *    one complete run and one clear refusal;
 *  - a crash between the commit's two renames is recovered by the next run;
 *  - SIGINT/SIGTERM stop the run at its next point: DIR.partial has what it recorded, its
 *    summary.json and report.html say interrupted (where, by which signal), never ok; a second
 *    signal ends it at once;
 *  - a full filesystem (a small tmpfs, when the test runs as root) never gives a committed
 *    incomplete run nor exit 0 with files missing, and the previous run stays whole;
 *  - non-finite KPIs make the run failed with the KPI's name;
 *  - check refuses what run would refuse (missing reference, bad plot name, inf% tolerance). */
#define _GNU_SOURCE
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/file.h>
#include <sys/mount.h>
#include <sys/statvfs.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "check.h"
#include "files.h"

#define CANTILEVER CTBARIG_SOURCE_DIR "/rigs/cantilever_table1.yaml"
#define CTBA CTBARIG_SOURCE_DIR "/rigs/ctba_opposite_wheel_travel.yaml"

static char tmp[256];

static int exists(const char *path) {
  struct stat st;
  return lstat(path, &st) == 0;
}

/* tmp/NAME, in one of 8 rotating buffers (enough for any one call below). */
static char *in_tmp(const char *name) {
  static char buf[8][1200];
  static int k;
  char *p = buf[k++ % 8];
  snprintf(p, sizeof buf[0], "%s/%s", tmp, name);
  return p;
}

/* Runs `ctbarig ARGS`; exit code (128 + N when killed by signal N), stdout/stderr malloc'd. */
static int ctbarig(const char *args, char **out, char **err) {
  char cmd[8192];
  snprintf(cmd, sizeof cmd, "%s %s >%s/stdout 2>%s/stderr", CTBARIG_BINARY, args, tmp, tmp);
  const int st = system(cmd);
  if (out) *out = read_file(in_tmp("stdout"));
  if (err) *err = read_file(in_tmp("stderr"));
  return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + (WIFSIGNALED(st) ? WTERMSIG(st) : 0);
}

static void expect(const char *args, int want_rc, const char *want_err) {
  char *out = NULL, *err = NULL;
  const int rc = ctbarig(args, &out, &err);
  const int ok = rc == want_rc && err && strstr(err, want_err) && (!out || !strstr(out, ": ok"));
  if (!ok) fprintf(stderr, "ctbarig %s\n  want exit %d and '%s', got %d: %s\n", args, want_rc, want_err, rc, err ? err : "");
  CHECK(ok);
  free(out);
  free(err);
}

static void test_not_regular_files(void) {
  char a[2000];
  expect("check /dev/zero", 2, "/dev/zero: cannot read: not a regular file (a character device)");
  snprintf(a, sizeof a, "compare /dev/zero %s --x x --tol y=1%%", CANTILEVER);
  expect(a, 2, "/dev/zero: cannot read: not a regular file (a character device)");
  CHECK(mkfifo(in_tmp("fifo"), 0600) == 0);
  snprintf(a, sizeof a, "rig: r\nmodel: !include %s\n", in_tmp("fifo"));
  write_file(in_tmp("fifo.yaml"), a);
  snprintf(a, sizeof a, "check %s", in_tmp("fifo.yaml"));
  expect(a, 2, "fifo.yaml:2:8: cannot read the included file");
  expect(a, 2, "not a regular file (a FIFO)");
  snprintf(a, sizeof a, "check %s --set compare.reference=/dev/zero", CTBA);
  expect(a, 2, "cannot read the reference '/dev/zero': not a regular file (a character device)");
}

/* A bad --out is refused before anything runs: no DIR.partial, no simulation. */
static void test_bad_out(void) {
  char a[6000], partial[1300];
  write_file(in_tmp("afile"), "not a run\n");
  CHECK(symlink("/nonexistent/ctbarig", in_tmp("dangling")) == 0);
  CHECK(mkdir(in_tmp("foreign"), 0777) == 0);
  write_file(in_tmp("foreign/thesis.tex"), "mine\n");
  static const struct { const char *name, *want; } cases[] = {
      {"afile", "exists and is not a directory; not replacing it"},
      {"dangling", "is a symbolic link to nothing; give the directory itself as --out"},
      {"foreign", "exists and is not a ctbarig run directory (no summary.json); not replacing it"},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    snprintf(a, sizeof a, "run %s --quiet --out %s", CTBA, in_tmp(cases[i].name));
    expect(a, 3, cases[i].want);
    snprintf(partial, sizeof partial, "%s.partial", in_tmp(cases[i].name));
    CHECK(!exists(partial));
  }
  char *content = read_file(in_tmp("foreign/thesis.tex"));
  CHECK(content && strcmp(content, "mine\n") == 0);
  free(content);
  char longdir[3200];
  memset(longdir, 'd', sizeof longdir - 1);
  longdir[sizeof longdir - 1] = '\0';
  snprintf(a, sizeof a, "run %s --quiet --out %s/%s", CTBA, tmp, longdir);
  expect(a, 3, "characters long, more than the 3072 a run directory may have");
}

/* DIR.lock held by someone else: the run fails at once and touches nothing. */
static void test_lock(void) {
  char a[2000];
  snprintf(a, sizeof a, "run %s --quiet --out %s", CANTILEVER, in_tmp("locked"));
  CHECK(ctbarig(a, NULL, NULL) == 0); /* a previous run */
  char *before = read_file(in_tmp("locked/summary.json"));
  const int fd = open(in_tmp("locked.lock"), O_RDWR | O_CREAT, 0666);
  CHECK(fd >= 0 && flock(fd, LOCK_EX | LOCK_NB) == 0);
  expect(a, 3, "another ctbarig run is writing");
  char *after = read_file(in_tmp("locked/summary.json"));
  CHECK(before && after && strcmp(before, after) == 0);
  CHECK(!exists(in_tmp("locked.partial")));
  close(fd);
  unlink(in_tmp("locked.lock"));
  free(before), free(after);
}

/* Two runs started together into one --out: one complete run and one refusal, never a mix. */
static void test_concurrent(void) {
  char cmd[4096];
  snprintf(cmd, sizeof cmd,
           "(%s run %s --quiet --out %s >/dev/null 2>%s & %s run %s --quiet --out %s >/dev/null 2>%s & "
           "wait %%1; echo $? >%s; wait %%2; echo $? >%s)",
           CTBARIG_BINARY, CTBA, in_tmp("both"), in_tmp("err1"), CTBARIG_BINARY, CTBA, in_tmp("both"), in_tmp("err2"),
           in_tmp("rc1"), in_tmp("rc2"));
  CHECK(system(cmd) == 0);
  char *rc1 = read_file(in_tmp("rc1")), *rc2 = read_file(in_tmp("rc2"));
  char *e1 = read_file(in_tmp("err1")), *e2 = read_file(in_tmp("err2"));
  const int r1 = rc1 ? atoi(rc1) : -1, r2 = rc2 ? atoi(rc2) : -1;
  /* Usually one wins and one is refused; if the second starts after the first ended, both pass. */
  const int one_refused = (r1 == 0 && r2 == 3 && e2 && strstr(e2, "another ctbarig run is writing")) ||
                          (r2 == 0 && r1 == 3 && e1 && strstr(e1, "another ctbarig run is writing"));
  if (!(one_refused || (r1 == 0 && r2 == 0)))
    fprintf(stderr, "concurrent runs: exit %d (%s) and %d (%s)\n", r1, e1 ? e1 : "", r2, e2 ? e2 : "");
  CHECK(one_refused || (r1 == 0 && r2 == 0));
  printf("two runs into one --out: exit %d and %d (%s)\n", r1, r2, one_refused ? "one refused at once" : "one after the other");
  char *summary = read_file(in_tmp("both/summary.json"));
  CHECK(summary && strstr(summary, "\"status\": \"pass\""));
  static const char *const files[] = {"channels.csv", "run.log", "plots/roll_torque.png", "plots/camber.svg",
                                      "compare/compare.json", "compare/junit.xml"};
  for (size_t i = 0; i < sizeof files / sizeof files[0]; i++) {
    char p[1300];
    snprintf(p, sizeof p, "%s/%s", in_tmp("both"), files[i]);
    CHECK(exists(p));
  }
  CHECK(!exists(in_tmp("both.partial")) && !exists(in_tmp("both.old")) && !exists(in_tmp("both.lock")));
  free(rc1), free(rc2), free(e1), free(e2), free(summary);
}

/* A crash between DIR -> DIR.old and DIR.partial -> DIR: the next run puts DIR.old back, then
 * replaces it as usual. */
static void test_recover_commit(void) {
  char a[2000];
  snprintf(a, sizeof a, "run %s --quiet --out %s", CANTILEVER, in_tmp("crash"));
  CHECK(ctbarig(a, NULL, NULL) == 0);
  char old[1300];
  snprintf(old, sizeof old, "%s.old", in_tmp("crash"));
  CHECK(rename(in_tmp("crash"), old) == 0);
  CHECK(ctbarig(a, NULL, NULL) == 0);
  CHECK(exists(in_tmp("crash/summary.json")) && !exists(old));
}

/* Starts `ctbarig run RIG --quiet --no-compare --out tmp/NAME [SET...]` (NULL-terminated
 * --set texts) with its output discarded, and waits until its run.log has text and then
 * `settle_us` more: the child's pid. */
static pid_t start_run(const char *rig, const char *name, int settle_us, const char *const *sets) {
  const pid_t pid = fork();
  if (pid == 0) {
    const int null = open("/dev/null", O_WRONLY);
    dup2(null, 1), dup2(null, 2);
    const char *argv[32] = {"ctbarig", "run", rig, "--quiet", "--no-compare", "--out", in_tmp(name)};
    int n = 7;
    for (int i = 0; sets && sets[i] && n < 29; i++) argv[n++] = "--set", argv[n++] = sets[i];
    argv[n] = NULL;
    execv(CTBARIG_BINARY, (char *const *)argv);
    _exit(127);
  }
  CHECK(pid > 0);
  char log[1300];
  snprintf(log, sizeof log, "%s.partial/run.log", in_tmp(name));
  for (int i = 0; i < 200; i++) { /* until the run has started writing (at most 10 s) */
    struct stat st;
    if (stat(log, &st) == 0 && st.st_size > 0) break;
    usleep(50000);
  }
  usleep((useconds_t)settle_us);
  return pid;
}

/* tmp/NAME.partial/FILE, read (malloc'd, NULL if missing). */
static char *partial_file(const char *name, const char *file) {
  char path[1400];
  snprintf(path, sizeof path, "%s.partial/%s", in_tmp(name), file);
  return read_file(path);
}

/* The interrupted run NAME: it died of `sig`, DIR was not committed and its lock is gone,
 * summary.json says interrupted by SIGNAME and never ok, run.log says it. */
static void check_interrupted(pid_t pid, int sig, const char *name, const char *signame) {
  int st = 0;
  waitpid(pid, &st, 0);
  CHECK(WIFSIGNALED(st) && WTERMSIG(st) == sig);
  char *s = partial_file(name, "summary.json"), *l = partial_file(name, "run.log"), want[64], lock[1300];
  snprintf(want, sizeof want, "interrupted by %s", signame);
  CHECK(s && strstr(s, "\"status\": \"interrupted\"") && strstr(s, want) && !strstr(s, "\"status\": \"ok\""));
  CHECK(l && strstr(l, "rig ctba_opposite_wheel_travel") && strstr(l, "INTERRUPTED"));
  snprintf(lock, sizeof lock, "%s.lock", in_tmp(name));
  CHECK(!exists(in_tmp(name)) && !exists(lock));
  free(s), free(l);
}

/* The report of an interrupted run: its status is interrupted, it says by which signal and
 * where (`where`), and nothing in it claims the run ended (no status ok, pass or fail, no
 * "settled" verdict). */
static void check_interrupted_report(const char *name, const char *signame, const char *where) {
  char *h = partial_file(name, "report.html"), want[160];
  CHECK(h != NULL);
  if (!h) return;
  snprintf(want, sizeof want, "Interrupted: interrupted by %s at %s", signame, where);
  CHECK(strstr(h, want) != NULL);
  CHECK(strstr(h, "What it recorded is incomplete.") && strstr(h, "(interrupted)</title>"));
  CHECK(!strstr(h, ">ok<") && !strstr(h, ">pass<") && !strstr(h, "The run settled"));
  free(h);
}

/* SIGINT during a dynamic hold that cannot settle (the static solver, the default, would find
 * the equilibria in milliseconds and end first): the run stops between two steps, at the
 * design position, before any row; summary.json, run.log and report.html say so. */
static void test_interrupt(void) {
  static const char *const sets[] = {"test.solver=dynamic", "test.settle.velocity=1e-30", "test.settle.max_time=1000",
                                     NULL};
  const pid_t pid = start_run(CTBA, "int", 200000, sets);
  kill(pid, SIGINT);
  check_interrupted(pid, SIGINT, "int", "SIGINT");
  check_interrupted_report("int", "SIGINT", "design position, travel +0 mm, settling; 0 rows of channels recorded");
  char *s = partial_file("int", "summary.json");
  CHECK(s && strstr(s, "\"settled\": false"));
  free(s);
}

/* SIGTERM during a long dynamic cycle (the default rig's travel at 0.01 Hz, in real time: a
 * 100 s cycle): the run stops after its next recorded row; channels.csv has every row the
 * message counts, the plots of what was recorded are drawn and in report.html. */
static void test_interrupt_rows(void) {
  char rig[2400];
  snprintf(rig, sizeof rig,
           "rig: ctba_opposite_wheel_travel\nmodel: !include %s/rigs/ctba_reference.yaml\n"
           "test: {type: wheel_travel, travel: opposite, amplitude: 50, input: sine, frequency: 0.01, step: 0.002,\n"
           "       gravity: [0, 0, -9810], settle: {velocity: 0.01, angular_velocity: 0.01, steps: 5, max_time: 2}}\n",
           CTBARIG_SOURCE_DIR);
  write_file(in_tmp("slow.yaml"), rig);
  const pid_t pid = start_run(in_tmp("slow.yaml"), "rows", 300000, NULL);
  kill(pid, SIGTERM);
  check_interrupted(pid, SIGTERM, "rows", "SIGTERM");
  check_interrupted_report("rows", "SIGTERM", "row ");
  char *s = partial_file("rows", "summary.json"), *c = partial_file("rows", "channels.csv");
  const char *m = s ? strstr(s, "interrupted by SIGTERM at row ") : NULL;
  long row = m ? strtol(m + strlen("interrupted by SIGTERM at row "), NULL, 10) : 0, lines = 0;
  for (const char *p = c; p && *p; p++) lines += *p == '\n';
  CHECK(row >= 2 && lines == row + 1); /* the header and every row recorded */
  free(s), free(c);
  char *svg = partial_file("rows", "plots/roll_torque.svg"), *h = partial_file("rows", "report.html");
  CHECK(svg && strstr(svg, "</svg>") && h && strstr(h, "plots/roll_torque.svg"));
  free(svg), free(h);
}

/* A second signal ends the run at once, whatever the first had started: the process dies of
 * it, summary.json says interrupted by it. */
static void test_interrupt_twice(void) {
  static const char *const sets[] = {"test.solver=dynamic", "test.settle.velocity=1e-30", "test.settle.max_time=1000",
                                     NULL};
  const pid_t pid = start_run(CTBA, "twice", 200000, sets);
  kill(pid, SIGINT);
  usleep(1000);
  kill(pid, SIGTERM);
  check_interrupted(pid, SIGTERM, "twice", "SIGTERM");
}

/* Free space of the filesystem holding PATH, kB. */
static long free_kb(const char *path) {
  struct statvfs v;
  return statvfs(path, &v) == 0 ? (long)(v.f_bavail * v.f_frsize / 1024) : -1;
}

/* A nearly full filesystem: at every fill level the run either completes (exit 0, every file)
 * or fails with the file and the reason, leaving the previous run whole. Needs root (mount).
 * The tmpfs holds two runs (the previous one is kept until the new one is complete); the fill
 * levels are set from what the first run took, so that they cross the point where the second
 * no longer fits whatever a run's size. */
static void test_full_disk(void) {
  char dir[1300], a[3000];
  snprintf(dir, sizeof dir, "%s/small", tmp);
  CHECK(mkdir(dir, 0777) == 0);
  if (geteuid() != 0 || mount("tmpfs", dir, "tmpfs", 0, "size=6000k") != 0) {
    printf("full disk: skipped (needs root to mount a small tmpfs: %s)\n", strerror(errno));
    return;
  }
  char run[1400], filler[1400], summary[1500];
  snprintf(run, sizeof run, "%s/run", dir);
  snprintf(filler, sizeof filler, "%s/filler", dir);
  snprintf(summary, sizeof summary, "%s/summary.json", run);
  snprintf(a, sizeof a, "run %s --quiet --out %s", CTBA, run);
  const long before = free_kb(dir);
  CHECK(ctbarig(a, NULL, NULL) == 0);
  const long after = free_kb(dir), need = before - after; /* what one run takes */
  /* 14 fill levels 100 kB apart around the fill at which a second run no longer fits */
  const long edge = after - need, first = edge > 700 ? edge - 700 : 0;
  printf("full disk: a run takes %ld kB, %ld kB free after the first\n", need, after);
  char *good = read_file(summary);
  int failed = 0, passed = 0;
  for (long kb = first; kb <= first + 1300; kb += 100) {
    FILE *f = fopen(filler, "wb");
    static char zeros[1024];
    for (long i = 0; f && i < kb; i++) fwrite(zeros, 1, sizeof zeros, f);
    if (f) fclose(f);
    char *out = NULL, *err = NULL;
    const int rc = ctbarig(a, &out, &err);
    char *now = read_file(summary);
    if (rc == 0) { /* the new run replaced the old one: it is the one to keep from now on */
      passed++;
      CHECK(now && strstr(now, "\"status\": \"pass\""));
      free(good);
      good = now ? strdup(now) : NULL;
    } else {
      failed++;
      const int says = err && (strstr(err, "write failed: No space left on device") || strstr(err, "not written whole") ||
                               strstr(err, "No space left"));
      if (!says || rc != 3) fprintf(stderr, "full disk at %ld kB: exit %d: %s\n", kb, rc, err ? err : "");
      CHECK(rc == 3 && says);
      CHECK(out && !strstr(out, "pass")); /* nothing that looks like a good run */
      CHECK(now && good && strcmp(now, good) == 0); /* the previous run, untouched */
    }
    free(out), free(err), free(now);
    unlink(filler);
  }
  printf("full disk: %d fill levels passed whole, %d failed with the previous run kept\n", passed, failed);
  CHECK(passed > 0 && failed > 0); /* the sweep crossed the point where the disk is full */
  free(good);
  umount(dir);
}

/* The audit's false-ok inputs: NaN KPIs are a failure, named. */
static void test_nonfinite_kpis(void) {
  char a[2000];
  snprintf(a, sizeof a, "run %s --quiet --no-compare --out %s --set test.amplitude=1e-12", CTBA, in_tmp("tiny"));
  expect(a, 3, "run failed: KPI roll_stiffness_Nm_per_deg is not a finite number");
  char *s = read_file(in_tmp("tiny/summary.json"));
  CHECK(s && strstr(s, "\"status\": \"failed\"") && strstr(s, "roll_stiffness_Nm_per_deg is not a finite number"));
  free(s);
}

/* check refuses what run would refuse before it simulates. */
static void test_check_parity(void) {
  char a[2000];
  snprintf(a, sizeof a, "check %s --set compare.reference=no_such.csv", CTBA);
  expect(a, 2, "cannot read the reference");
  snprintf(a, sizeof a, "check %s --set 'outputs={plots: [{name: a/b, x: roll_angle, y: toe_L}]}'", CTBA);
  expect(a, 2, "a plot's name is its file name");
  static const char *const tolerances[] = {"inf%", "1e309%", "inf", "0", "-1%", "0x5"};
  for (size_t i = 0; i < sizeof tolerances / sizeof tolerances[0]; i++) {
    snprintf(a, sizeof a, "check %s --set compare.tolerances.roll_torque=%s", CTBA, tolerances[i]);
    expect(a, 2, "a tolerance is a finite number > 0");
  }
  snprintf(a, sizeof a, "check %s --set test.amplitude=0x1p3", CTBA);
  expect(a, 2, "'0x1p3' is not a decimal number");
}

int main(void) {
  snprintf(tmp, sizeof tmp, "/tmp/ctbarig_test_run_safety_XXXXXX");
  if (!mkdtemp(tmp)) return 1;
  test_not_regular_files();
  test_bad_out();
  test_lock();
  test_concurrent();
  test_recover_commit();
  test_interrupt();
  test_interrupt_rows();
  test_interrupt_twice();
  test_full_disk();
  test_nonfinite_kpis();
  test_check_parity();
  char cmd[400];
  snprintf(cmd, sizeof cmd, "rm -rf %s", tmp);
  if (system(cmd) != 0) fprintf(stderr, "could not remove %s\n", tmp);
  return check_report("test_run_safety");
}
