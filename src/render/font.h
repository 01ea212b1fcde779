/* font.h: a small embedded bitmap font (printable ASCII) blitted into RGBA frames, for
 * captions and legends; no font library. Glyphs are 5 x 8 dots (7 above the baseline, one
 * descender row) in a 6 x 10 cell, drawn at an integer scale. */
#ifndef CTBARIG_RENDER_FONT_H
#define CTBARIG_RENDER_FONT_H

#define FONT_ADVANCE 6  /* dots from one character to the next */
#define FONT_LINE 10    /* dots from one line to the next */

/* An RGBA image, rows from the bottom up (as GL and OSMesa store them). */
typedef struct {
  unsigned char *px;
  int width, height;
} FontImage;

/* Draws text with its top-left corner at (x, y) px (y down from the top of the image), each
 * dot scale x scale px, in colour rgb (0..255); clipped to the image. Characters outside
 * 32..126 are drawn as '?'. */
void font_draw(FontImage *img, int x, int y, int scale, const char *text, const unsigned char rgb[3]);

/* The width in px of text at the given scale. */
int font_width(const char *text, int scale);

/* Fills the rectangle (x, y from the top-left, w x h px) with rgb blended at alpha (0..1). */
void font_fill(FontImage *img, int x, int y, int w, int h, const unsigned char rgb[3], double alpha);

#endif
