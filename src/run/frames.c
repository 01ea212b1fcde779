/* frames.c (run): the end of a run's frames: the last PNGs on disk, the contact sheet and,
 * with --video, frames/video.mp4 (a video that cannot be made is a warning, not a failure). */
#include <stdio.h>
#include <stdlib.h>

#include "render/video.h"
#include "run/run.h"

/* Renders the frames of the run (contact sheet, video) into partial/frames: 0, or -1 with err
 * (a run that failed already keeps its own message). */
int run_finish_frames(const RunOptions *a, const Model *m, Renderer *frames, const char *partial, int failed, FILE *log,
                         char *err, size_t errlen) {
  char ferr[1024];
  int rc = render_flush(frames, failed ? ferr : err, failed ? sizeof ferr : errlen); /* the last PNGs on disk */
  const int n = render_count(frames);
  const double s = render_seconds(frames);
  if (rc == 0)
    fprintf(log, "frames: %d written to frames/ (%d x %d px), %.3f s wall, %.1f frames/s\n", n, m->render.width,
            m->render.height, s, s > 0 ? n / s : 0.0);
  if (rc == 0 && !failed && render_finish(frames, err, errlen)) rc = -1; /* the contact sheet */
  else if (rc == 0 && !failed && n > 0) fprintf(log, "frames: contact_sheet.png\n");
  render_free(frames);
  if (rc == 0 && !failed && a->video && n > 0) { /* a video that cannot be made is a warning, not a failure */
    char msg[256], *dir = output_join(partial, "frames");
    const int v = dir ? render_video(dir, m->render.fps > 0 ? m->render.fps : 10.0, msg, sizeof msg) : -1;
    if (!dir) snprintf(msg, sizeof msg, "video: out of memory");
    fprintf(log, "%s%s\n", v ? "warning: " : "", msg);
    if (v) fprintf(stderr, "ctbarig: warning: %s\n", msg);
    free(dir);
  }
  return rc;
}

