/* test_run_safety.c: a run never loses a previous run and never says ok about what it did
 * not verify (issue 11's reproducers, each as the user would meet it):
 *  - inputs that are not regular files (/dev/zero, a FIFO) are refused at once, by check,
 *    run and compare;
 *  - a bad --out (a regular file, a dangling symbolic link, a foreign directory, a path too
 *    long) is refused before the simulation starts, and leaves no DIR.partial;
 *  - DIR.lock: a second run into a locked DIR fails at once; two runs started together give
 *    one complete run and one clear refusal;
 *  - a crash between the commit's two renames is recovered by the next run;
 *  - SIGINT writes status interrupted into DIR.partial/summary.json;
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

/* SIGINT during a run: DIR.partial/summary.json says interrupted, run.log says why. */
static void test_interrupt(void) {
  const pid_t pid = fork();
  if (pid == 0) {
    const int null = open("/dev/null", O_WRONLY);
    dup2(null, 1), dup2(null, 2);
    /* a dynamic hold that cannot settle: the run goes on until it is interrupted (the static
     * solver, the default, would find the equilibria in milliseconds and end first) */
    execl(CTBARIG_BINARY, "ctbarig", "run", CTBA, "--quiet", "--no-compare", "--out", in_tmp("int"), "--set",
          "test.solver=dynamic", "--set", "test.settle.velocity=1e-30", "--set", "test.settle.max_time=1000",
          (char *)NULL);
    _exit(127);
  }
  CHECK(pid > 0);
  char log[1300];
  snprintf(log, sizeof log, "%s.partial/run.log", in_tmp("int"));
  for (int i = 0; i < 200; i++) { /* until the run has started writing (at most 10 s) */
    struct stat st;
    if (stat(log, &st) == 0 && st.st_size > 0) break;
    usleep(50000);
  }
  usleep(200000);
  kill(pid, SIGINT);
  int st = 0;
  waitpid(pid, &st, 0);
  CHECK(WIFSIGNALED(st) && WTERMSIG(st) == SIGINT);
  char summary[1300];
  snprintf(summary, sizeof summary, "%s.partial/summary.json", in_tmp("int"));
  char *s = read_file(summary), *l = read_file(log);
  CHECK(s && strstr(s, "\"status\": \"interrupted\"") && strstr(s, "interrupted by SIGINT"));
  CHECK(l && strstr(l, "rig ctba_opposite_wheel_travel") && strstr(l, "INTERRUPTED by SIGINT"));
  CHECK(!exists(in_tmp("int")) && !exists(in_tmp("int.lock")));
  free(s), free(l);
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
  test_full_disk();
  test_nonfinite_kpis();
  test_check_parity();
  char cmd[400];
  snprintf(cmd, sizeof cmd, "rm -rf %s", tmp);
  if (system(cmd) != 0) fprintf(stderr, "could not remove %s\n", tmp);
  return check_report("test_run_safety");
}
