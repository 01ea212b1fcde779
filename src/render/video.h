/* video.h: `ctbarig run --video`: DIR/frames/video.mp4 from the frames, by ffmpeg when it is
 * on PATH (H.264, yuv420p; odd sizes padded to even). */
#ifndef CTBARIG_RENDER_VIDEO_H
#define CTBARIG_RENDER_VIDEO_H

#include <stddef.h>

/* Encodes dir/frame_%06d.png into dir/video.mp4 at fps frames per second. 0 written; 1 no
 * ffmpeg on PATH; -1 ffmpeg failed. msg says what happened in one line (without the dir). */
int render_video(const char *dir, double fps, char *msg, size_t len);

#endif
