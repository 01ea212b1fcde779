/* progress.c (run): the progress line of a run on stderr: where the run is by the test's own
 * measure (the point of the points and its input, the time in the cycle, the residual), a
 * live line on a terminal and a line every 5 s otherwise. */
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "run/run.h"

void run_progress_text(const ScenarioProgressInfo *p, char *buf, size_t len) {
  size_t n = 0;
#define ADD(...) (n += (size_t)snprintf(buf + n, n < len ? len - n : 0, __VA_ARGS__))
  if (p->points > 0 && p->point > 0) ADD("point %d/%d, ", p->point, p->points);
  else if (p->points > 0) ADD("design position, ");
  if (p->input) ADD("%s %+.4g%s%s, ", p->input, p->value, p->unit[0] ? " " : "", p->unit);
  ADD("%s", p->what);
  if (p->points == 0 && p->t_end > 0) ADD(", t = %.3f s of %s%.4g s", p->t, p->residual_limit > 0 ? "at most " : "", p->t_end);
  if (p->residual_limit > 0) ADD(", residual %.2e (settle.force %.2g)", p->residual, p->residual_limit);
#undef ADD
}

void run_progress(void *user, const ScenarioProgressInfo *info) {
  RunProgress *p = user;
  char line[256];
  run_progress_text(info, line, sizeof line);
  if (p->tty) {
    const int w = (int)strlen(line) + 9;
    fprintf(stderr, "\rctbarig: %s%*s", line, p->width > w ? p->width - w : 0, "");
    p->width = w > p->width ? w : p->width;
    return;
  }
  const long now = (long)time(NULL);
  if (now - p->last_line >= 5) {
    fprintf(stderr, "ctbarig: %s\n", line);
    p->last_line = now;
  }
}

void run_progress_clear(RunProgress *p) {
  if (p->width > 0) fprintf(stderr, "\r%*s\r", p->width, "");
  p->width = 0;
}
