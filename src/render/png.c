/* png.c: PNG writing and reading with libpng, and the writer thread (see png.h).
 *
 * Speed: libpng writes the file's signature, header and chunk framing (with their CRCs); the
 * image data (IDAT) is one zlib stream made by libdeflate from the rows packed as RGB with
 * filter None. Measured on a 1280 x 720 frame of the default rig (one core): zlib level 2
 * through libpng 7.1 ms and 120 kB, libdeflate level 2 4.8 ms and 96 kB (its level 1, another
 * match finder, is slower on these flat backgrounds: 8.1 ms); filter None is as small as Sub
 * and Up there and the cheapest; Z_RLE is no faster and twice as large; libpng's default
 * (every filter, level 6, which cairo uses) 25-37 ms. libdeflate's output depends only on its
 * input, its level and its version: the same bytes run to run. The bytes written go through
 * our own write callback, so a failed fwrite or fclose reports the file and errno. */
#include <errno.h>
#include <libdeflate.h>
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

/* Buffers of one writer kept from image to image (fresh memory per frame costs page faults):
 * the rows packed for IDAT, the compressed stream and the compressor of `level`. */
typedef struct {
  unsigned char *raw, *z;
  size_t rawcap, zcap;
  struct libdeflate_compressor *c;
  int level;
} PngScratch;

static void scratch_free(PngScratch *sc) {
  free(sc->raw), free(sc->z);
  if (sc->c) libdeflate_free_compressor(sc->c);
  memset(sc, 0, sizeof *sc);
}

/* Grows *buf to n bytes. 0, or -1 when out of memory. */
static int reserve(unsigned char **buf, size_t *cap, size_t n) {
  if (n <= *cap) return 0;
  unsigned char *b = realloc(*buf, n);
  if (!b) return -1;
  *buf = b, *cap = n;
  return 0;
}

/* The image's IDAT data: each row top-down, its filter byte (0, None) and its RGB bytes (an
 * alpha byte dropped), compressed into one zlib stream at `level`. Its length, or 0 when out
 * of memory. */
static size_t compress_rows(PngScratch *sc, const PngPixels *img, int level) {
  const size_t w = (size_t)img->width, stride = w * (size_t)img->channels, row = 1 + 3 * w;
  const size_t n = row * (size_t)img->height;
  if (!sc->c || sc->level != level) {
    if (sc->c) libdeflate_free_compressor(sc->c);
    sc->level = level;
    if (!(sc->c = libdeflate_alloc_compressor(level))) return 0;
  }
  if (reserve(&sc->raw, &sc->rawcap, n) || reserve(&sc->z, &sc->zcap, libdeflate_zlib_compress_bound(sc->c, n)))
    return 0;
  for (int y = 0; y < img->height; y++) {
    const unsigned char *src = img->px + (size_t)(img->bottom_up ? img->height - 1 - y : y) * stride;
    unsigned char *d = sc->raw + (size_t)y * row;
    *d++ = 0;
    if (img->channels == 3) {
      memcpy(d, src, 3 * w);
    } else {
      for (size_t x = 0; x < w; x++, d += 3, src += img->channels) d[0] = src[0], d[1] = src[1], d[2] = src[2];
    }
  }
  return libdeflate_zlib_compress(sc->c, sc->raw, n, sc->z, sc->zcap);
}

/* Compresses the image into o->f. 0, or -1 with o->err. */
static int encode(PngOut *o, const PngPixels *img, int level, PngScratch *sc) {
  const size_t nz = compress_rows(sc, img, level);
  if (nz == 0) {
    snprintf(o->err, o->errlen, "out of memory for %.900s", o->path);
    return -1;
  }
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, o, on_error, on_warning);
  png_infop info = png ? png_create_info_struct(png) : NULL;
  volatile int rc = -1;
  if (!png || !info) {
    snprintf(o->err, o->errlen, "libpng: out of memory for %.900s", o->path);
  } else if (setjmp(png_jmpbuf(png)) == 0) {
    png_set_write_fn(png, o, on_write, on_flush);
    png_set_IHDR(png, info, (png_uint_32)img->width, (png_uint_32)img->height, 8, PNG_COLOR_TYPE_RGB,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    /* the data in one IDAT chunk (it is under 2^31 bytes), then IEND */
    png_write_chunk(png, (png_const_bytep) "IDAT", sc->z, nz);
    png_write_chunk(png, (png_const_bytep) "IEND", NULL, 0);
    rc = 0;
  }
  png_destroy_write_struct(png ? &png : NULL, info ? &info : NULL);
  return rc;
}

/* render_png_write_pixels with the writer's buffers. */
static int write_pixels(const char *path, const PngPixels *img, int level, PngScratch *sc, char *err, size_t errlen) {
  PngOut o = {NULL, path, err, errlen, 0};
  if (!(o.f = fopen(path, "wb"))) {
    io_failure(&o, errno);
    return -1;
  }
  int rc = encode(&o, img, level, sc);
  if (fclose(o.f) != 0 && rc == 0) {
    io_failure(&o, errno);
    rc = -1;
  }
  if (rc) remove(path);
  return rc;
}

int render_png_write_pixels(const char *path, const PngPixels *img, int level, char *err, size_t errlen) {
  PngScratch sc = {0};
  const int rc = write_pixels(path, img, level, &sc, err, errlen);
  scratch_free(&sc);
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
  PngScratch scratch;     /* the thread's */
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
    const int rc = skip ? 0 : write_pixels(w->work.path, &w->work.img, w->work.level, &w->scratch, err, sizeof err);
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
  scratch_free(&w->scratch);
  free(w);
}
