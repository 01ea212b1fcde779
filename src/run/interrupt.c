/* interrupt.c (run): SIGINT and SIGTERM during a run. The first signal writes
 * DIR.partial/summary.json with status "interrupted" (text made before the run, written with
 * write(2): async-signal-safe; the record says so whatever happens next) and sets a flag: the
 * run stops at its next point (run.c: the hooks and the jobs check run_interrupted), writes
 * what it recorded, summary.json and report.html with status interrupted, and dies of the
 * signal (run_interrupt_exit). A second signal does what the first did before: adds a line to
 * run.log (line-buffered, so everything before is on disk), removes DIR.lock and dies of the
 * signal at once. */
#include <fcntl.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <jansson.h>

#include "run/run.h"

static struct {
  char *summary_path;     /* DIR.partial/summary.json */
  const char *lock_path;  /* DIR.lock, removed on the way out like at the end of a run */
  char *text[2];          /* its content for SIGINT, SIGTERM */
  int log_fd;             /* run.log, -1 before it is open */
} interrupt_state = {NULL, NULL, {NULL, NULL}, -1};

static volatile sig_atomic_t interrupted_by; /* the first signal, 0: none yet */

static void write_all(int fd, const char *text) {
  size_t n = strlen(text);
  while (n > 0) {
    const ssize_t k = write(fd, text, n);
    if (k <= 0) return;
    text += k, n -= (size_t)k;
  }
}

static void write_summary(int term) {
  const int fd = open(interrupt_state.summary_path, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd >= 0) {
    write_all(fd, interrupt_state.text[term]);
    close(fd);
  }
}

static void on_interrupt(int sig) {
  const int term = sig == SIGTERM;
  write_summary(term);
  if (!interrupted_by) { /* the first: the run stops at its next point and writes what it has */
    interrupted_by = sig;
    write_all(STDERR_FILENO, term ? "\nctbarig: interrupted (SIGTERM): stopping at the next point (a second signal stops at once)\n"
                                  : "\nctbarig: interrupted (SIGINT): stopping at the next point (a second signal stops at once)\n");
    return;
  }
  if (interrupt_state.lock_path) unlink(interrupt_state.lock_path);
  if (interrupt_state.log_fd >= 0) write_all(interrupt_state.log_fd, term ? "INTERRUPTED by SIGTERM\n" : "INTERRUPTED by SIGINT\n");
  write_all(STDERR_FILENO, term ? "\nctbarig: interrupted (SIGTERM); the partial run is in the .partial directory\n"
                                : "\nctbarig: interrupted (SIGINT); the partial run is in the .partial directory\n");
  signal(sig, SIG_DFL);
  raise(sig);
}

/* Prepares the interrupted summary of the run being written in `partial`: 0, or -1. */
int run_interrupt_arm(const Model *m, const RunDir *rd) {
  static const char *const names[2] = {"SIGINT", "SIGTERM"};
  interrupt_state.summary_path = output_join(rd->partial, "summary.json");
  interrupt_state.lock_path = rd->lock;
  for (int i = 0; i < 2; i++) {
    char msg[64];
    snprintf(msg, sizeof msg, "interrupted by %s before the run ended", names[i]);
    json_t *j = json_pack("{s:s, s:s, s:s}", "rig", m->rig, "status", "interrupted", "message", msg);
    char *text = j ? json_dumps(j, JSON_INDENT(2)) : NULL;
    json_decref(j);
    interrupt_state.text[i] = text ? realloc(text, strlen(text) + 2) : NULL;
    if (!interrupt_state.text[i]) {
      free(text);
      return -1;
    }
    strcat(interrupt_state.text[i], "\n");
  }
  if (!interrupt_state.summary_path) return -1;
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_interrupt;
  sigemptyset(&sa.sa_mask);
  sigaddset(&sa.sa_mask, SIGINT), sigaddset(&sa.sa_mask, SIGTERM);
  return sigaction(SIGINT, &sa, NULL) || sigaction(SIGTERM, &sa, NULL) ? -1 : 0;
}

/* Blocks (1) or unblocks (0) the two signals: the commit of a finished run is not cut short;
 * a signal that came during it acts once it is done. */
void run_interrupt_block(int block) {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT), sigaddset(&set, SIGTERM);
  sigprocmask(block ? SIG_BLOCK : SIG_UNBLOCK, &set, NULL);
}

void run_interrupt_disarm(void) {
  signal(SIGINT, SIG_DFL);
  signal(SIGTERM, SIG_DFL);
  free(interrupt_state.summary_path);
  free(interrupt_state.text[0]);
  free(interrupt_state.text[1]);
  interrupt_state.summary_path = interrupt_state.text[0] = interrupt_state.text[1] = NULL;
  interrupt_state.lock_path = NULL;
  interrupt_state.log_fd = -1;
}

void run_interrupt_log(int fd) { interrupt_state.log_fd = fd; }

int run_interrupted(void) { return interrupted_by; }

const char *run_interrupt_name(void) { return interrupted_by == SIGTERM ? "SIGTERM" : "SIGINT"; }

_Noreturn void run_interrupt_exit(void) {
  const int sig = interrupted_by ? interrupted_by : SIGINT;
  run_interrupt_disarm();
  run_interrupt_block(0);
  signal(sig, SIG_DFL);
  raise(sig);
  _exit(128 + sig); /* not reached: the signal's default action ends the process */
}
