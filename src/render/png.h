/* png.h: images to and from PNG files with libpng (written as 8-bit RGB, no alpha): the frames
 * (RGBA rows bottom-up, as GL stores them), the plots (RGB rows top-down, as PLplot's memory
 * device fills them), and a writer thread that compresses one image while the caller makes
 * the next. Every write is checked: a failure names the file and the system's reason. */
#ifndef CTBARIG_RENDER_PNG_H
#define CTBARIG_RENDER_PNG_H

#include <stddef.h>

/* An image in memory: height rows of width pixels, `channels` bytes each (3: RGB; 4: RGBA,
 * the alpha byte is not written), the bottom row first when bottom_up (GL), else the top. */
typedef struct {
  const unsigned char *px;
  int width, height;
  int channels;
  int bottom_up;
} PngPixels;

/* Writes the image to path as RGB at zlib level `level` (1..9). 0, or -1 with err (the path
 * is removed). */
int render_png_write_pixels(const char *path, const PngPixels *img, int level, char *err, size_t errlen);

/* The same for a width x height RGBA image with its rows bottom-up (a frame). */
int render_png_write(const char *path, const unsigned char *rgba, int width, int height, int level, char *err,
                     size_t errlen);

/* Reads the PNG at path into a new width x height RGBA image (rows bottom-up, like the
 * frames; alpha 255), to free(). 0, or -1 with err. */
int render_png_read(const char *path, unsigned char **rgba, int *width, int *height, char *err, size_t errlen);

/* --- the writer thread -------------------------------------------------------------------
 * One image is compressed on the thread while the caller prepares the next; a second one
 * waits in a copy. The files and their bytes are those render_png_write_pixels writes. */
typedef struct PngWriter PngWriter;

/* Starts the thread (it blocks every signal: they stay with the caller's threads). NULL with
 * err. */
PngWriter *render_png_writer_create(char *err, size_t errlen);

/* Queues path <- a copy of img at `level`; waits while an earlier image still waits. 0, or -1
 * with err: out of memory, or the first earlier image that could not be written (then
 * nothing more is queued). */
int render_png_writer_put(PngWriter *w, const char *path, const PngPixels *img, int level, char *err, size_t errlen);

/* Waits until every queued image is written. 0, or -1 with the first failure's err. */
int render_png_writer_wait(PngWriter *w, char *err, size_t errlen);

/* Waits for the queue, stops the thread, frees. NULL is ignored. */
void render_png_writer_free(PngWriter *w);

#endif
