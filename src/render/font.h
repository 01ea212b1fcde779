/* font.h: text in RGBA frames (captions, legends, the contact sheet's labels), drawn with
 * FreeType from DejaVu Sans (Debian fonts-dejavu-core), anti-aliased; UTF-8, so the captions
 * can say °, ± and − (U+2212). Sizes are in px (the em height). */
#ifndef CTBARIG_RENDER_FONT_H
#define CTBARIG_RENDER_FONT_H

#include <stddef.h>

/* The font file (CTBARIG_FONT in the environment overrides it). */
#define FONT_FILE "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"

/* An RGBA image, rows from the bottom up (as GL and OSMesa store them). */
typedef struct {
  unsigned char *px;
  int width, height;
  int right; /* > 0: nothing is drawn at x >= right (a clip); 0: the image's width */
} FontImage;

/* Loads the font once per process (later calls return at once). 0, or -1 with err naming the
 * file and FreeType's reason. The other functions draw nothing (width 0) without it. */
int font_init(char *err, size_t errlen);

/* Draws UTF-8 text with the top of its line box at (x, y) px (y down from the top of the
 * image), at `size` px, in colour rgb (0..255), blended by the glyphs' coverage; clipped to
 * the image. A character the font lacks is drawn as the font's missing-glyph box. */
void font_draw(FontImage *img, int x, int y, int size, const char *text, const unsigned char rgb[3]);

/* The advance width in px of text at `size`, and the height of its line box (ascender to
 * descender, the step from one line to the next). */
int font_width(const char *text, int size);
int font_line(int size);

/* Fills the rectangle (x, y from the top-left, w x h px) with rgb blended at alpha (0..1). */
void font_fill(FontImage *img, int x, int y, int w, int h, const unsigned char rgb[3], double alpha);

#endif
