/* sheet.c: the contact sheet. The key frames are read back from the PNGs already written (no
 * frame is kept in memory during the run), box-filtered down to a third and tiled in order;
 * each tile gets a label "#N  t = T s" on a translucent strip. Deterministic: same frames,
 * same bytes. */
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

void sheet_size(int k, int width, int height, int *sheet_width, int *sheet_height) {
  int tw, th;
  tile_size(width, height, &tw, &th);
  const int cols = k < SHEET_COLUMNS ? k : SHEET_COLUMNS, rows = (k + SHEET_COLUMNS - 1) / SHEET_COLUMNS;
  *sheet_width = cols * tw + (cols + 1) * SHEET_GAP;
  *sheet_height = rows * th + (rows + 1) * SHEET_GAP;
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

static void label(FontImage *sheet, int x0, int y0, int tw, int th, int frame, double t) {
  static const unsigned char strip[3] = {255, 255, 255}, fg[3] = {20, 20, 20};
  const int sc = th >= 200 ? 2 : 1;
  char buf[96];
  snprintf(buf, sizeof buf, "#%d  t = %.4f s", frame, t);
  const int w = font_width(buf, sc) + 6 * sc;
  font_fill(sheet, x0, y0, w < tw ? w : tw, FONT_LINE * sc + 3 * sc, strip, 0.75);
  font_draw(sheet, x0 + 3 * sc, y0 + 2 * sc, sc, buf, fg);
}

int sheet_write(const char *dir, const int *pick, int k, const double *t, const double bg[3], int level, char *err,
                size_t errlen) {
  char path[1200];
  FontImage sheet = {NULL, 0, 0};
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
      const int x0 = SHEET_GAP + (i % SHEET_COLUMNS) * (tw + SHEET_GAP), y0 = SHEET_GAP + (i / SHEET_COLUMNS) * (th + SHEET_GAP);
      shrink_into(&sheet, x0, y0, px, w, h);
      label(&sheet, x0, y0, tw, th, pick[i] + 1, t[pick[i]]);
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
