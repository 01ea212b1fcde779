/* png.c: PNG writing with libpng. The rows are handed to libpng bottom-up in place (no copy)
 * and the filler byte is stripped by libpng. Speed: one fixed filter (Sub, cheap and good on
 * flat backgrounds) and a low zlib level; level 1..3 keeps a 1280 x 720 frame at a few ms. */
#include <errno.h>
#include <png.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "render/png.h"

typedef struct {
  char *err;
  size_t errlen;
} PngErr;

static void on_error(png_structp png, png_const_charp msg) {
  PngErr *e = png_get_error_ptr(png);
  snprintf(e->err, e->errlen, "libpng: %s", msg);
  png_longjmp(png, 1);
}

static void on_warning(png_structp png, png_const_charp msg) {
  (void)png, (void)msg; /* warnings do not change the file */
}

int render_png_write(const char *path, const unsigned char *rgba, int width, int height, int level, char *err,
                     size_t errlen) {
  PngErr e = {err, errlen};
  png_bytep *rows = malloc((size_t)height * sizeof *rows);
  FILE *f = rows ? fopen(path, "wb") : NULL;
  if (!f) {
    snprintf(err, errlen, rows ? "cannot write %.900s: %s" : "out of memory for %.900s%s", path, rows ? strerror(errno) : "");
    free(rows);
    return -1;
  }
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &e, on_error, on_warning);
  png_infop info = png ? png_create_info_struct(png) : NULL;
  volatile int rc = -1;
  if (png && info && setjmp(png_jmpbuf(png)) == 0) {
    for (int y = 0; y < height; y++) rows[y] = (png_bytep)(rgba + (size_t)(height - 1 - y) * (size_t)width * 4);
    png_init_io(png, f);
    png_set_compression_level(png, level);
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
    png_set_IHDR(png, info, (png_uint_32)width, (png_uint_32)height, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    png_set_filler(png, 0, PNG_FILLER_AFTER); /* the input has an alpha byte to drop */
    png_write_image(png, rows);
    png_write_end(png, NULL);
    rc = 0;
  } else if (!png || !info) {
    snprintf(err, errlen, "libpng: out of memory");
  }
  png_destroy_write_struct(png ? &png : NULL, info ? &info : NULL);
  if (fclose(f) != 0 && rc == 0) {
    snprintf(err, errlen, "cannot write %.900s: %s", path, strerror(errno));
    rc = -1;
  }
  if (rc) remove(path);
  free(rows);
  return rc;
}

int render_png_read(const char *path, unsigned char **rgba, int *width, int *height, char *err, size_t errlen) {
  png_image img;
  memset(&img, 0, sizeof img);
  img.version = PNG_IMAGE_VERSION;
  *rgba = NULL;
  if (!png_image_begin_read_from_file(&img, path)) {
    snprintf(err, errlen, "cannot read %.900s: %s", path, img.message);
    return -1;
  }
  img.format = PNG_FORMAT_RGBA;
  const size_t stride = (size_t)img.width * 4;
  unsigned char *px = malloc(stride * img.height);
  /* a negative row stride: the bottom row first in the buffer */
  if (!px || !png_image_finish_read(&img, NULL, px, -(png_int_32)stride, NULL)) {
    snprintf(err, errlen, px ? "cannot read %.900s: %s" : "out of memory for %.900s%s", path, px ? img.message : "");
    png_image_free(&img);
    free(px);
    return -1;
  }
  *rgba = px, *width = (int)img.width, *height = (int)img.height;
  return 0;
}
