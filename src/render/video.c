/* video.c: the MP4 of a run's frames, by running ffmpeg (posix_spawnp: found on PATH, no
 * shell, so no quoting of the directory). ffmpeg reads no stdin and prints only its errors. */
#include <errno.h>
#include <fcntl.h>
#include <spawn.h>
#include <stdio.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "render/video.h"

extern char **environ;

int render_video(const char *dir, double fps, char *msg, size_t len) {
  char in[1100], out[1100], rate[64];
  snprintf(in, sizeof in, "%s/frame_%%06d.png", dir);
  snprintf(out, sizeof out, "%s/video.mp4", dir);
  snprintf(rate, sizeof rate, "%.6g", fps);
  char *argv[] = {"ffmpeg", "-nostdin", "-y", "-loglevel", "error", "-framerate", rate, "-i", in,
                  "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264", "-pix_fmt", "yuv420p", out, NULL};
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  pid_t pid;
  const int rc = posix_spawnp(&pid, "ffmpeg", &fa, NULL, argv, environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc == ENOENT) {
    snprintf(msg, len, "no video: ffmpeg is not on PATH (the frames are written)");
    return 1;
  }
  if (rc != 0) {
    snprintf(msg, len, "no video: cannot run ffmpeg: %s", strerror(rc));
    return -1;
  }
  int st;
  while (waitpid(pid, &st, 0) < 0)
    if (errno != EINTR) {
      snprintf(msg, len, "no video: waiting for ffmpeg: %s", strerror(errno));
      return -1;
    }
  if (!WIFEXITED(st) || WEXITSTATUS(st) != 0) {
    snprintf(msg, len, "no video: ffmpeg failed (exit %d)", WIFEXITED(st) ? WEXITSTATUS(st) : -1);
    unlink(out);
    return -1;
  }
  snprintf(msg, len, "video: frames/video.mp4 (H.264, %s frames/s)", rate);
  return 0;
}
