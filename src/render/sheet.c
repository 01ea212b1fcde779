/* sheet.c: the contact sheet. The key frames are read back from the PNGs already written (no
 * frame is kept in memory), box-filtered down to a third and tiled in order; under each tile a
 * strip of its own (white, outside the tile: nothing of the frame is covered) with its label,
 * e.g. "#11   travel_input = +50 mm   t = 0.0000 s". Deterministic: same frames, same bytes. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "render/font.h"
#include "render/png.h"
#include "render/sheet.h"

static int picked(const int *pick, int k, int i) {
  for (int j = 0; j < k; j++)
    if (pick[j] == i) return 1;
  return 0;
}

static int add(int *pick, int k, int i) {
  if (picked(pick, k, i)) return k;
  pick[k] = i;
  return k + 1;
}

static int ascending(const void *a, const void *b) { return *(const int *)a - *(const int *)b; }

/* The frame of the largest (sign 1) or smallest (sign -1) value, or -1 if none is a number. */
static int extreme(const double *value, int n, double sign) {
  int best = -1;
  for (int i = 0; i < n; i++)
    if (isfinite(value[i]) && (best < 0 || sign * value[i] > sign * value[best])) best = i;
  return best;
}

int sheet_pick(const double *value, int n, int want, int *pick) {
  if (want > n) want = n;
  if (want <= 0) return 0;
  int k = add(pick, 0, 0);
  if (k < want) k = add(pick, k, n - 1);
  for (int s = 1; s >= -1 && k < want; s -= 2) {
    const int e = value ? extreme(value, n, s) : -1;
    if (e >= 0) k = add(pick, k, e);
  }
  qsort(pick, (size_t)k, sizeof *pick, ascending);
  while (k < want) { /* the middle of the widest gap (the first of equal ones) */
    int at = 0;
    for (int j = 1; j + 1 < k; j++)
      if (pick[j + 1] - pick[j] > pick[at + 1] - pick[at]) at = j;
    k = add(pick, k, (pick[at] + pick[at + 1]) / 2);
    qsort(pick, (size_t)k, sizeof *pick, ascending);
  }
  return k;
}

static void tile_size(int width, int height, int *tw, int *th) {
  *tw = width / SHEET_SHRINK > 1 ? width / SHEET_SHRINK : 1;
  *th = height / SHEET_SHRINK > 1 ? height / SHEET_SHRINK : 1;
}

int sheet_text_size(int tile_height) { return tile_height >= 200 ? 14 : 10; }

int sheet_strip_height(int tile_height) { return font_line(sheet_text_size(tile_height)) + 6; }

void sheet_size(int k, int width, int height, int *sheet_width, int *sheet_height) {
  int tw, th;
  tile_size(width, height, &tw, &th);
  const int cols = k < SHEET_COLUMNS ? k : SHEET_COLUMNS, rows = (k + SHEET_COLUMNS - 1) / SHEET_COLUMNS;
  *sheet_width = cols * tw + (cols + 1) * SHEET_GAP;
  *sheet_height = rows * (th + sheet_strip_height(th)) + (rows + 1) * SHEET_GAP;
}

void sheet_tile_origin(int i, int width, int height, int *x0, int *y0) {
  int tw, th;
  tile_size(width, height, &tw, &th);
  *x0 = SHEET_GAP + (i % SHEET_COLUMNS) * (tw + SHEET_GAP);
  *y0 = SHEET_GAP + (i / SHEET_COLUMNS) * (th + sheet_strip_height(th) + SHEET_GAP);
}

/* The frame (w x h, bottom-up) box-filtered into the tile at (x0, y0) from the sheet's
 * top-left; both images bottom-up. */
static void shrink_into(FontImage *sheet, int x0, int y0, const unsigned char *src, int w, int h) {
  int tw, th;
  tile_size(w, h, &tw, &th);
  for (int ty = 0; ty < th; ty++) {
    const int sy0 = ty * h / th, sy1 = (ty + 1) * h / th;
    unsigned char *row = sheet->px + (size_t)(sheet->height - 1 - (y0 + ty)) * (size_t)sheet->width * 4;
    for (int tx = 0; tx < tw; tx++) {
      const int sx0 = tx * w / tw, sx1 = (tx + 1) * w / tw;
      unsigned sum[3] = {0, 0, 0}, count = 0;
      for (int sy = sy0; sy < sy1; sy++)
        for (int sx = sx0; sx < sx1; sx++, count++) {
          const unsigned char *p = src + ((size_t)(h - 1 - sy) * (size_t)w + (size_t)sx) * 4;
          for (int c = 0; c < 3; c++) sum[c] += p[c];
        }
      unsigned char *d = row + (size_t)(x0 + tx) * 4;
      for (int c = 0; c < 3; c++) d[c] = (unsigned char)((sum[c] + count / 2) / count);
      d[3] = 255;
    }
  }
}

/* The label strip under the tile at (x0, y0), tw x th: the text clipped to the tile's width. */
static void label(FontImage *sheet, int x0, int y0, int tw, int th, const char *text) {
  static const unsigned char strip[3] = {255, 255, 255}, fg[3] = {20, 20, 20};
  const int size = sheet_text_size(th), sh = sheet_strip_height(th);
  font_fill(sheet, x0, y0 + th, tw, sh, strip, 1.0);
  FontImage clip = {sheet->px, sheet->width, sheet->height, x0 + tw}; /* nothing right of the tile */
  font_draw(&clip, x0 + 4, y0 + th + 3, size, text, fg);
}

int sheet_write(const char *dir, const int *pick, int k, const char *const *labels, const double bg[3], int level,
                char *err, size_t errlen) {
  char path[1200];
  FontImage sheet = {NULL, 0, 0, 0};
  int fw = 0, fh = 0, tw = 0, th = 0, rc = 0;
  for (int i = 0; i < k && rc == 0; i++) {
    unsigned char *px;
    int w, h;
    snprintf(path, sizeof path, "%s/frame_%06d.png", dir, pick[i] + 1);
    if (render_png_read(path, &px, &w, &h, err, errlen)) {
      rc = -1;
      break;
    }
    if (!sheet.px) { /* the first frame gives the size */
      fw = w, fh = h;
      tile_size(w, h, &tw, &th);
      sheet_size(k, w, h, &sheet.width, &sheet.height);
      sheet.px = malloc((size_t)sheet.width * (size_t)sheet.height * 4);
      if (!sheet.px) {
        snprintf(err, errlen, "out of memory for the contact sheet");
        rc = -1;
      }
      for (size_t p = 0; !rc && p < (size_t)sheet.width * (size_t)sheet.height; p++) {
        for (int c = 0; c < 3; c++) sheet.px[4 * p + c] = (unsigned char)lrint(255.0 * bg[c]);
        sheet.px[4 * p + 3] = 255;
      }
    }
    if (!rc && (w != fw || h != fh)) {
      snprintf(err, errlen, "%.900s: %d x %d px, the first frame is %d x %d", path, w, h, fw, fh);
      rc = -1;
    }
    if (!rc) {
      int x0, y0;
      sheet_tile_origin(i, w, h, &x0, &y0);
      shrink_into(&sheet, x0, y0, px, w, h);
      label(&sheet, x0, y0, tw, th, labels[i]);
    }
    free(px);
  }
  if (rc == 0 && sheet.px) {
    snprintf(path, sizeof path, "%s/contact_sheet.png", dir);
    rc = render_png_write(path, sheet.px, sheet.width, sheet.height, level, err, errlen);
  }
  free(sheet.px);
  return rc;
}
