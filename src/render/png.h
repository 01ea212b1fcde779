/* png.h: frames to and from PNG files with libpng (8-bit RGB, no alpha). */
#ifndef CTBARIG_RENDER_PNG_H
#define CTBARIG_RENDER_PNG_H

#include <stddef.h>

/* Writes the width x height RGBA image (rows bottom-up, as GL stores them; the alpha byte is
 * dropped) to path as RGB at zlib level `level` (1..9). 0, or -1 with err. */
int render_png_write(const char *path, const unsigned char *rgba, int width, int height, int level, char *err,
                     size_t errlen);

/* Reads the PNG at path into a new width x height RGBA image (rows bottom-up, like the
 * frames; alpha 255), to free(). 0, or -1 with err. */
int render_png_read(const char *path, unsigned char **rgba, int *width, int *height, char *err, size_t errlen);

#endif
