/* font.c: the frames' text, drawn with FreeType from DejaVu Sans (font.h).
 *
 * One FT_Face for the process, opened by font_init on the thread that draws (render.c and
 * sheet.c: the main thread). Glyphs are rendered anti-aliased (FT_LOAD_RENDER, 8-bit
 * coverage) and kept in a small cache by (code point, size): a caption is re-drawn every frame
 * with the same few dozen glyphs. Hinting is FreeType's own (the same bytes every run). */
#include <ft2build.h>
#include FT_FREETYPE_H
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "render/font.h"

#define CACHE 512

typedef struct {
  unsigned code;
  int size, used;
  int left, top, advance; /* px: bitmap offset from the pen, above the baseline; pen advance */
  int w, h;
  unsigned char *bits; /* w x h coverage, rows top-down */
} Glyph;

static FT_Library lib;
static FT_Face face;
static Glyph cache[CACHE];

int font_init(char *err, size_t errlen) {
  if (face) return 0;
  const char *env = getenv("CTBARIG_FONT"), *path = env && *env ? env : FONT_FILE;
  FT_Error e = lib ? 0 : FT_Init_FreeType(&lib);
  if (e) {
    snprintf(err, errlen, "FreeType: cannot start (error %d)", e);
    return -1;
  }
  if ((e = FT_New_Face(lib, path, 0, &face)) != 0) {
    snprintf(err, errlen, "%.900s: FreeType cannot open the font (error %d; Debian fonts-dejavu-core)", path, e);
    face = NULL;
    return -1;
  }
  return 0;
}

/* The next code point of UTF-8 text at *s (advanced); U+FFFD for a malformed sequence. */
static unsigned next_code(const char **s) {
  const unsigned char *p = (const unsigned char *)*s;
  unsigned c = p[0];
  int n = c < 0x80 ? 0 : (c & 0xE0) == 0xC0 ? 1 : (c & 0xF0) == 0xE0 ? 2 : (c & 0xF8) == 0xF0 ? 3 : -1;
  if (n < 0) {
    (*s)++;
    return 0xFFFD;
  }
  c = n == 0 ? c : c & (0x3F >> n);
  for (int i = 1; i <= n; i++) {
    if ((p[i] & 0xC0) != 0x80) {
      *s += i;
      return 0xFFFD;
    }
    c = (c << 6) | (p[i] & 0x3F);
  }
  *s += n + 1;
  return c;
}

static int set_size(int size) {
  static int current = -1;
  if (size == current) return 0;
  if (FT_Set_Pixel_Sizes(face, 0, (FT_UInt)size)) return -1;
  current = size;
  return 0;
}

/* The glyph of code at size, from the cache or rendered into it; NULL if FreeType fails. */
static const Glyph *glyph(unsigned code, int size) {
  Glyph *g = &cache[(code * 31u + (unsigned)size) % CACHE];
  if (g->used && g->code == code && g->size == size) return g;
  if (!face || size < 1 || set_size(size) || FT_Load_Char(face, code, FT_LOAD_RENDER)) return NULL;
  const FT_GlyphSlot s = face->glyph;
  const FT_Bitmap *b = &s->bitmap;
  unsigned char *bits = malloc((size_t)b->width * b->rows + 1);
  if (!bits) return NULL;
  for (unsigned r = 0; r < b->rows; r++) memcpy(bits + (size_t)r * b->width, b->buffer + (long)r * b->pitch, b->width);
  free(g->bits);
  *g = (Glyph){code, size, 1, s->bitmap_left, s->bitmap_top, (int)((s->advance.x + 32) >> 6), (int)b->width,
               (int)b->rows, bits};
  return g;
}

/* The pixel (x, y from the top) of the bottom-up image, or NULL outside it. */
static unsigned char *pixel(FontImage *img, int x, int y) {
  if (x < 0 || y < 0 || x >= img->width || y >= img->height || (img->right > 0 && x >= img->right)) return NULL;
  return img->px + ((size_t)(img->height - 1 - y) * (size_t)img->width + (size_t)x) * 4;
}

static void blend(unsigned char *p, const unsigned char rgb[3], int a) { /* a: 0..255 */
  for (int k = 0; k < 3; k++) p[k] = (unsigned char)((p[k] * (255 - a) + rgb[k] * a + 127) / 255);
  p[3] = 255;
}

static int ascender(int size) { return face && !set_size(size) ? (int)((face->size->metrics.ascender + 63) >> 6) : 0; }

int font_line(int size) {
  if (!face || set_size(size)) return size;
  const FT_Size_Metrics *mt = &face->size->metrics;
  return (int)((mt->ascender - mt->descender + 63) >> 6);
}

void font_draw(FontImage *img, int x, int y, int size, const char *text, const unsigned char rgb[3]) {
  const int base = y + ascender(size);
  while (*text) {
    const Glyph *g = glyph(next_code(&text), size);
    if (!g) continue;
    for (int r = 0; r < g->h; r++)
      for (int c = 0; c < g->w; c++) {
        const int a = g->bits[(size_t)r * g->w + c];
        unsigned char *p = a ? pixel(img, x + g->left + c, base - g->top + r) : NULL;
        if (p) blend(p, rgb, a);
      }
    x += g->advance;
  }
}

int font_width(const char *text, int size) {
  int w = 0;
  while (*text) {
    const Glyph *g = glyph(next_code(&text), size);
    if (g) w += g->advance;
  }
  return w;
}

void font_fill(FontImage *img, int x, int y, int w, int h, const unsigned char rgb[3], double alpha) {
  const int a = (int)(alpha * 255.0 + 0.5);
  for (int j = 0; j < h; j++)
    for (int i = 0; i < w; i++) {
      unsigned char *p = pixel(img, x + i, y + j);
      if (p) blend(p, rgb, a);
    }
}
