/* png.c: PNG writing and reading with libpng, and the writer thread (see png.h).
 *
 * Speed: the rows are handed to libpng in place (bottom-up frames by reversed row pointers, the
 * alpha byte stripped by libpng), with no row filter and a low zlib level. Measured on 1280 x
 * 720 frames and plots: filter None is the cheapest and, on their flat backgrounds, as small
 * as Sub (a frame 124 kB at level 2, 8 ms; a plot 60 kB, 6 ms; libpng's default of trying
 * every filter at level 6, which cairo uses, 25-37 ms). The bytes written go through our own
 * write callback, so a failed fwrite or fclose reports the file and errno. */
#include <errno.h>
#include <png.h>
#include <pthread.h>
#include <setjmp.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "render/png.h"

/* The state of one write: the file, and where a failure is described. */
typedef struct {
  FILE *f;
  const char *path;
  char *err;
  size_t errlen;
  int io_failed; /* err already names the file and the system's reason */
} PngOut;

static void io_failure(PngOut *o, int e) {
  if (!o->io_failed) snprintf(o->err, o->errlen, "cannot write %.900s: %s", o->path, strerror(e));
  o->io_failed = 1;
}

static void on_error(png_structp png, png_const_charp msg) {
  PngOut *o = png_get_error_ptr(png);
  if (!o->io_failed) snprintf(o->err, o->errlen, "libpng: %.900s: %s", o->path, msg);
  png_longjmp(png, 1);
}

static void on_warning(png_structp png, png_const_charp msg) {
  (void)png, (void)msg; /* warnings do not change the file */
}

static void on_write(png_structp png, png_bytep data, size_t n) {
  PngOut *o = png_get_io_ptr(png);
  if (fwrite(data, 1, n, o->f) != n) {
    io_failure(o, errno);
    png_error(png, "write failed");
  }
}

static void on_flush(png_structp png) {
  PngOut *o = png_get_io_ptr(png);
  if (fflush(o->f) != 0) {
    io_failure(o, errno);
    png_error(png, "flush failed");
  }
}

/* Compresses the image into o->f. 0, or -1 with o->err. */
static int encode(PngOut *o, const PngPixels *img, png_bytep *rows, int level) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, o, on_error, on_warning);
  png_infop info = png ? png_create_info_struct(png) : NULL;
  volatile int rc = -1;
  if (!png || !info) {
    snprintf(o->err, o->errlen, "libpng: out of memory for %.900s", o->path);
  } else if (setjmp(png_jmpbuf(png)) == 0) {
    const size_t stride = (size_t)img->width * (size_t)img->channels;
    for (int y = 0; y < img->height; y++)
      rows[y] = (png_bytep)(img->px + (size_t)(img->bottom_up ? img->height - 1 - y : y) * stride);
    png_set_write_fn(png, o, on_write, on_flush);
    png_set_compression_level(png, level);
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_NONE);
    png_set_IHDR(png, info, (png_uint_32)img->width, (png_uint_32)img->height, 8, PNG_COLOR_TYPE_RGB,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    if (img->channels == 4) png_set_filler(png, 0, PNG_FILLER_AFTER); /* the alpha byte is dropped */
    png_write_image(png, rows);
    png_write_end(png, NULL);
    rc = 0;
  }
  png_destroy_write_struct(png ? &png : NULL, info ? &info : NULL);
  return rc;
}

int render_png_write_pixels(const char *path, const PngPixels *img, int level, char *err, size_t errlen) {
  PngOut o = {NULL, path, err, errlen, 0};
  png_bytep *rows = malloc((size_t)img->height * sizeof *rows);
  if (!rows) {
    snprintf(err, errlen, "out of memory for %.900s", path);
    return -1;
  }
  if (!(o.f = fopen(path, "wb"))) {
    io_failure(&o, errno);
    free(rows);
    return -1;
  }
  int rc = encode(&o, img, rows, level);
  if (fclose(o.f) != 0 && rc == 0) {
    io_failure(&o, errno);
    rc = -1;
  }
  if (rc) remove(path);
  free(rows);
  return rc;
}

int render_png_write(const char *path, const unsigned char *rgba, int width, int height, int level, char *err,
                     size_t errlen) {
  const PngPixels img = {rgba, width, height, 4, 1};
  return render_png_write_pixels(path, &img, level, err, errlen);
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

/* --- the writer thread ------------------------------------------------------------------ */

/* An image to write: its own copy of the pixels. */
typedef struct {
  char *path;
  PngPixels img;
  int level;
  unsigned char *buf;
  size_t cap;
} PngJob;

struct PngWriter {
  pthread_t thread;
  pthread_mutex_t mu;
  pthread_cond_t changed; /* any of the flags below changed (broadcast) */
  int pending;            /* `next` holds an image for the thread */
  int busy;               /* the thread is writing `work` */
  int quit;
  int failed;             /* an image could not be written: err says why */
  PngJob next, work;
  char err[1024];
};

static void *writer_main(void *arg) {
  PngWriter *w = arg;
  pthread_mutex_lock(&w->mu);
  for (;;) {
    while (!w->pending && !w->quit) pthread_cond_wait(&w->changed, &w->mu);
    if (!w->pending) break;
    const PngJob taken = w->next; /* swap the buffers: the caller may fill `next` again */
    w->next = w->work, w->work = taken;
    w->pending = 0, w->busy = 1;
    const int skip = w->failed;
    pthread_cond_broadcast(&w->changed);
    pthread_mutex_unlock(&w->mu);
    char err[1024];
    const int rc = skip ? 0 : render_png_write_pixels(w->work.path, &w->work.img, w->work.level, err, sizeof err);
    pthread_mutex_lock(&w->mu);
    if (rc && !w->failed) {
      w->failed = 1;
      snprintf(w->err, sizeof w->err, "%s", err);
    }
    w->busy = 0;
    pthread_cond_broadcast(&w->changed);
  }
  pthread_mutex_unlock(&w->mu);
  return NULL;
}

PngWriter *render_png_writer_create(char *err, size_t errlen) {
  PngWriter *w = calloc(1, sizeof *w);
  if (!w) {
    snprintf(err, errlen, "out of memory for the PNG writer");
    return NULL;
  }
  pthread_mutex_init(&w->mu, NULL);
  pthread_cond_init(&w->changed, NULL);
  sigset_t all, old;
  sigfillset(&all);
  pthread_sigmask(SIG_SETMASK, &all, &old); /* the thread inherits the full mask */
  const int rc = pthread_create(&w->thread, NULL, writer_main, w);
  pthread_sigmask(SIG_SETMASK, &old, NULL);
  if (rc != 0) {
    snprintf(err, errlen, "cannot start the PNG writer thread: %s", strerror(rc));
    pthread_cond_destroy(&w->changed);
    pthread_mutex_destroy(&w->mu);
    free(w);
    return NULL;
  }
  return w;
}

/* The first failure's message, if any (called with the lock held). */
static int failure(PngWriter *w, char *err, size_t errlen) {
  if (w->failed) snprintf(err, errlen, "%s", w->err);
  return w->failed ? -1 : 0;
}

int render_png_writer_put(PngWriter *w, const char *path, const PngPixels *img, int level, char *err, size_t errlen) {
  pthread_mutex_lock(&w->mu);
  while (w->pending && !w->failed) pthread_cond_wait(&w->changed, &w->mu);
  const int failed = failure(w, err, errlen);
  pthread_mutex_unlock(&w->mu);
  if (failed) return -1;
  /* `next` is ours until pending is set: the thread only reads it then */
  PngJob *j = &w->next;
  const size_t n = (size_t)img->width * (size_t)img->height * (size_t)img->channels;
  char *p = strdup(path);
  if (n > j->cap) {
    unsigned char *b = realloc(j->buf, n);
    if (b) j->buf = b, j->cap = n;
  }
  if (!p || n > j->cap) {
    free(p);
    snprintf(err, errlen, "out of memory for %.900s", path);
    return -1;
  }
  memcpy(j->buf, img->px, n);
  free(j->path);
  j->path = p, j->img = *img, j->img.px = j->buf, j->level = level;
  pthread_mutex_lock(&w->mu);
  w->pending = 1;
  pthread_cond_broadcast(&w->changed);
  pthread_mutex_unlock(&w->mu);
  return 0;
}

int render_png_writer_wait(PngWriter *w, char *err, size_t errlen) {
  pthread_mutex_lock(&w->mu);
  while (w->pending || w->busy) pthread_cond_wait(&w->changed, &w->mu);
  const int rc = failure(w, err, errlen);
  pthread_mutex_unlock(&w->mu);
  return rc;
}

void render_png_writer_free(PngWriter *w) {
  if (!w) return;
  pthread_mutex_lock(&w->mu);
  w->quit = 1;
  pthread_cond_broadcast(&w->changed);
  pthread_mutex_unlock(&w->mu);
  pthread_join(w->thread, NULL);
  pthread_cond_destroy(&w->changed);
  pthread_mutex_destroy(&w->mu);
  free(w->next.path), free(w->next.buf);
  free(w->work.path), free(w->work.buf);
  free(w);
}
