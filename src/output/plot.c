/* plot.c: engineering line plots with PLplot (extcairo for .png, svg for .svg). See plot.h.
 *
 * PNG: PLplot's extcairo device draws with cairo into our own page (an image surface painted
 * white, which is what pngcairo paints first: the same pixels as memcairo and pngcairo, see
 * tests/test_plot.c), and render/png.c
 * writes it with libpng at a fast zlib level (PLOT_PNG_LEVEL): pngcairo writes through
 * cairo at zlib's default level with every row filter tried, 20 of its 26 ms per 1280 x 720
 * plot; now 6 ms. Every write is checked by the writer.
 *
 * The first plot's fixed cost (PLplot's cairo driver, Pango, fontconfig, the page) is paid on
 * a thread while the caller does something else (plot_prepare); a batch compresses each PNG
 * on a thread while the next plot is drawn.
 *
 * PLplot pitfalls handled here:
 *  - it keeps global state: every call creates its own stream (plmkstrm), ends it with plend1
 *    (which frees the stream) and makes the caller's stream current again. plend() is never
 *    called: it would also end the streams of anyone else in the process; the driver table
 *    and the loaded driver modules stay loaded (reachable, not leaked) for the next call.
 *  - an unknown device name makes plinit prompt on stdin, and a file it cannot open makes it
 *    retry and exit(): the device is looked up with plgDevs and the file is opened once by
 *    us before plinit, so neither can happen.
 *  - '#' starts a PLplot text escape: user text is copied with '#' doubled; "%n" in a file
 *    name is PLplot's family template and is refused.
 *  - non-fatal errors (plabort) are caught with plsError. */
#include "output/plot.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <signal.h>
#include <dlfcn.h>
#include <pthread.h>
#include <stdint.h>
#include <sys/mman.h>

#include <cairo.h>
#include <plplot.h>

#include "render/png.h"
#include "util/dl.h"

#define PLOT_PNG_LEVEL 2 /* the PNGs' compression level (libdeflate, render/png.c) */

/* Colour map 0 of the plot stream. */
enum {
  COL_BG = 0,      /* white */
  COL_FG = 1,      /* black: axes, text */
  COL_GRID = 2,    /* light grey */
  COL_BAND = 3,    /* light blue-grey band */
  COL_LIMIT = 4,   /* dark grey: limit lines */
  COL_SERIES = 5,  /* first series colour */
  NPALETTE = 7
};

/* Okabe & Ito (2008), "Color Universal Design": safe for the common colour-vision
 * deficiencies. Yellow is left out (too light on white). */
static const int palette[NPALETTE][3] = {
    {0, 114, 178},   /* blue */
    {213, 94, 0},    /* vermillion */
    {0, 158, 115},   /* bluish green */
    {204, 121, 167}, /* reddish purple */
    {230, 159, 0},   /* orange */
    {86, 180, 233},  /* sky blue */
    {0, 0, 0},       /* black */
};

#define LINE_STYLE_SOLID 1
#define LINE_STYLE_DASHED 3 /* PLplot's predefined 2 mm dash, 2 mm gap */
#define MARKER "#[0x25cf]"  /* U+25CF BLACK CIRCLE, drawn as text (in DejaVu Sans) */

static void seterr(char *err, size_t errlen, const char *fmt, ...) {
  if (!err || errlen == 0)
    return;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(err, errlen, fmt, ap);
  va_end(ap);
}

/* ---------------------------------------------------------------- validation */

static int check_values(const double *v, int n, const char *what, char *err, size_t errlen) {
  for (int i = 0; i < n; i++)
    if (!isfinite(v[i])) {
      seterr(err, errlen, "plot: %s[%d] is not finite (%g)", what, i, v[i]);
      return -1;
    }
  return 0;
}

static int check_series(const PlotSeries *s, const char *what, char *err, size_t errlen) {
  char name[96];
  if (!s->x || !s->y) {
    seterr(err, errlen, "plot: %s has no data (x or y is NULL)", what);
    return -1;
  }
  if (s->n < 2) {
    seterr(err, errlen, "plot: %s has %d point(s), needs at least 2", what, s->n);
    return -1;
  }
  snprintf(name, sizeof name, "%s x", what);
  if (check_values(s->x, s->n, name, err, errlen))
    return -1;
  snprintf(name, sizeof name, "%s y", what);
  return check_values(s->y, s->n, name, err, errlen);
}

static int check_spec(const PlotSpec *sp, char *err, size_t errlen) {
  if (sp->width < PLOT_MIN_SIZE || sp->width > PLOT_MAX_SIZE || sp->height < PLOT_MIN_SIZE ||
      sp->height > PLOT_MAX_SIZE) {
    seterr(err, errlen, "plot: size %d x %d outside %d..%d pixels", sp->width, sp->height,
           PLOT_MIN_SIZE, PLOT_MAX_SIZE);
    return -1;
  }
  if (sp->nseries < 1 || !sp->series) {
    seterr(err, errlen, "plot: no series (nseries = %d)", sp->nseries);
    return -1;
  }
  for (int i = 0; i < sp->nseries; i++) {
    char what[64];
    snprintf(what, sizeof what, "series %d", i);
    if (check_series(&sp->series[i], what, err, errlen))
      return -1;
  }
  if (sp->band_x || sp->band_lo || sp->band_hi) {
    if (!sp->band_x || !sp->band_lo || !sp->band_hi) {
      seterr(err, errlen, "plot: band needs band_x, band_lo and band_hi");
      return -1;
    }
    if (sp->nband < 2) {
      seterr(err, errlen, "plot: band has %d point(s), needs at least 2", sp->nband);
      return -1;
    }
    if (check_values(sp->band_x, sp->nband, "band_x", err, errlen) ||
        check_values(sp->band_lo, sp->nband, "band_lo", err, errlen) ||
        check_values(sp->band_hi, sp->nband, "band_hi", err, errlen))
      return -1;
    for (int i = 0; i < sp->nband; i++)
      if (sp->band_lo[i] > sp->band_hi[i]) {
        seterr(err, errlen, "plot: band_lo[%d] = %g is above band_hi[%d] = %g", i,
               sp->band_lo[i], i, sp->band_hi[i]);
        return -1;
      }
  }
  if (sp->lower) {
    if (check_series(sp->lower, "lower series", err, errlen))
      return -1;
    if (sp->lower_limit && !(isfinite(*sp->lower_limit) && *sp->lower_limit > 0.0)) {
      seterr(err, errlen, "plot: lower_limit must be finite and > 0 (got %g)", *sp->lower_limit);
      return -1;
    }
  } else if (sp->lower_limit) {
    seterr(err, errlen, "plot: lower_limit given without a lower series");
    return -1;
  }
  return 0;
}

/* ---------------------------------------------------------------- ranges */

typedef struct {
  double lo, hi;
} Range;

static void range_add(Range *r, const double *v, int n) {
  for (int i = 0; i < n; i++) {
    if (v[i] < r->lo)
      r->lo = v[i];
    if (v[i] > r->hi)
      r->hi = v[i];
  }
}

/* Widens r by frac of its span on each side; a (near) zero span becomes 10 % of the value,
 * or +-1 around zero. -1 when the span overflows. */
static int range_finish(Range *r, double frac) {
  double span = r->hi - r->lo;
  double mag = fmax(fabs(r->lo), fabs(r->hi));
  if (!isfinite(span))
    return -1;
  if (span <= 1e-12 * mag || span == 0.0) {
    double mid = 0.5 * (r->lo + r->hi);
    double half = mid != 0.0 ? 0.1 * fabs(mid) : 1.0;
    r->lo = mid - half;
    r->hi = mid + half;
    return 0;
  }
  r->lo -= frac * span;
  r->hi += frac * span;
  return isfinite(r->lo) && isfinite(r->hi) ? 0 : -1;
}

/* ---------------------------------------------------------------- text */

/* Copies s into a malloc'ed string with PLplot's escape character '#' doubled. */
static char *esc_text(const char *s) {
  if (!s)
    s = "";
  size_t n = 0;
  for (const char *p = s; *p; p++)
    n += *p == '#' ? 2 : 1;
  char *out = malloc(n + 1);
  if (!out)
    return NULL;
  char *q = out;
  for (const char *p = s; *p; p++) {
    *q++ = *p;
    if (*p == '#')
      *q++ = '#';
  }
  *q = '\0';
  return out;
}

/* ---------------------------------------------------------------- legend */

/* The legend's width in character heights for entries of at most maxlen characters: the
 * sample line and the text (a sans digit or letter is about 0.55 of the height wide). */
static double legend_chars(int maxlen) { return 0.6 * maxlen + 6.5; }

/* The longest legend text of the entries (band first when band_label is set). */
static int legend_maxlen(const PlotSeries *series, int nseries, const char *band_label) {
  int maxlen = band_label && *band_label ? (int)strlen(band_label) : 0;
  for (int i = 0; i < nseries; i++)
    if (series[i].label && (int)strlen(series[i].label) > maxlen)
      maxlen = (int)strlen(series[i].label);
  return maxlen;
}

/* Draws the legend of the given entries (band first when band_label is set) outside the
 * current panel, on its right (centred): it covers no data. */
static void draw_legend(const PlotSeries *series, int nseries, int first_colour,
                        const char *band_label, const double *bx, double vp_w_px, double font_px) {
  int n = 0, maxlen = 0;
  int nmax = nseries + 1;
  PLINT *opt = calloc((size_t)nmax, sizeof *opt);
  PLINT *tcol = calloc((size_t)nmax, sizeof *tcol);
  PLINT *bcol = calloc((size_t)nmax, sizeof *bcol);
  PLINT *bpat = calloc((size_t)nmax, sizeof *bpat);
  PLFLT *bscale = calloc((size_t)nmax, sizeof *bscale);
  PLFLT *bwidth = calloc((size_t)nmax, sizeof *bwidth);
  PLINT *lcol = calloc((size_t)nmax, sizeof *lcol);
  PLINT *lsty = calloc((size_t)nmax, sizeof *lsty);
  PLFLT *lwidth = calloc((size_t)nmax, sizeof *lwidth);
  PLINT *scol = calloc((size_t)nmax, sizeof *scol);
  PLFLT *sscale = calloc((size_t)nmax, sizeof *sscale);
  PLINT *snum = calloc((size_t)nmax, sizeof *snum);
  char **text = calloc((size_t)nmax, sizeof *text);
  const char **sym = calloc((size_t)nmax, sizeof *sym);
  if (!opt || !tcol || !bcol || !bpat || !bscale || !bwidth || !lcol || !lsty || !lwidth ||
      !scol || !sscale || !snum || !text || !sym)
    goto done;
  double lw = font_px / 7.5; /* the curves' width, see plot_write */
  if (band_label && *band_label && bx) {
    opt[n] = PL_LEGEND_COLOR_BOX;
    bcol[n] = COL_BAND;
    bpat[n] = 0;
    bscale[n] = 0.8;
    bwidth[n] = 1.0;
    text[n] = esc_text(band_label);
    sym[n] = "";
    n++;
  }
  for (int i = 0; i < nseries; i++) {
    const PlotSeries *s = &series[i];
    if (!s->label || !*s->label)
      continue;
    opt[n] = PL_LEGEND_LINE | (s->markers ? PL_LEGEND_SYMBOL : 0);
    lcol[n] = scol[n] = COL_SERIES + (first_colour + i) % NPALETTE;
    lsty[n] = s->dashed ? LINE_STYLE_DASHED : LINE_STYLE_SOLID;
    lwidth[n] = lw;
    sscale[n] = 0.5;
    snum[n] = 2;
    sym[n] = MARKER;
    text[n] = esc_text(s->label);
    n++;
  }
  for (int i = 0; i < n; i++) {
    if (!text[i])
      goto done;
    tcol[i] = COL_FG;
    int len = (int)strlen(text[i]);
    if (len > maxlen)
      maxlen = len;
  }
  if (n == 0)
    goto done;
  PLFLT lgw, lgh;
  plwidth(1.0);
  pllsty(LINE_STYLE_SOLID);
  pllegend(&lgw, &lgh, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX,
           PL_POSITION_OUTSIDE | PL_POSITION_RIGHT, 0.8 * font_px / vp_w_px, 0.0,
           3.2 * font_px / vp_w_px, COL_BG, COL_FG, LINE_STYLE_SOLID, 0, 0, n, opt, 1.0, 1.0,
           1.7, 0.0, tcol, (const char *const *)text, bcol, bpat, bscale, bwidth, lcol, lsty,
           lwidth, scol, sscale, snum, sym);
done:
  if (text)
    for (int i = 0; i < nmax; i++)
      free(text[i]);
  free(opt);
  free(tcol);
  free(bcol);
  free(bpat);
  free(bscale);
  free(bwidth);
  free(lcol);
  free(lsty);
  free(lwidth);
  free(scol);
  free(sscale);
  free(snum);
  free(text);
  free(sym);
}

/* cairo, for the PNG's page: loaded with dlopen when the first PNG is drawn (PLplot's cairo
 * driver loads it then too), so that a command or a run without plots does not pay for
 * mapping cairo and its libraries at start-up. */
#define CAIRO_FUNCTIONS(X)                                                                                    \
  X(cairo_arc) X(cairo_clip) X(cairo_create) X(cairo_destroy) X(cairo_fill) X(cairo_format_stride_for_width)     \
  X(cairo_identity_matrix) X(cairo_image_surface_create_for_data) X(cairo_new_path) X(cairo_new_sub_path)       \
  X(cairo_rectangle) X(cairo_restore) X(cairo_save) X(cairo_set_source_rgb) X(cairo_status)                     \
  X(cairo_surface_destroy) X(cairo_surface_flush) X(cairo_surface_mark_dirty) X(cairo_surface_status)
static struct {
  int tried, ok;
  char why[512]; /* why not, when tried and not ok */
#define CAIRO_POINTER(name) __typeof__(name) *name;
  CAIRO_FUNCTIONS(CAIRO_POINTER)
#undef CAIRO_POINTER
} cairo;

/* 1 when cairo's functions are loaded (once), else 0 with cairo.why. */
static int cairo_loaded(void) {
  if (!cairo.tried) {
    cairo.tried = 1;
#define CAIRO_SYMBOL(name) {#name, &cairo.name},
    const DlSymbol sym[] = {CAIRO_FUNCTIONS(CAIRO_SYMBOL)};
#undef CAIRO_SYMBOL
    cairo.ok = dl_load("libcairo.so.2", RTLD_NOW | RTLD_LOCAL, sym, (int)(sizeof sym / sizeof sym[0]), cairo.why,
                       sizeof cairo.why) != NULL;
  }
  return cairo.ok;
}

/* ---------------------------------------------------------------- drawing */

/* The point markers of s. On a PNG (cr: its page) filled circles of the marker glyph's size
 * (about half the text height across), drawn by cairo in one path: the glyph costs a Pango text
 * layout per point (40 ms of the default run's 12 PNGs), a PLplot polygon per point about as
 * much. On an SVG the glyph (a text element there, cheap). page_w, page_h: pixels. */
static void draw_markers(const PlotSeries *s, int colour, cairo_t *cr, double font_px, double page_w,
                         double page_h) {
  if (!cr) {
    plwidth(1.0);
    plschr(0.0, 0.5);
    plstring(s->n, s->x, s->y, MARKER);
    plschr(0.0, 1.0);
    return;
  }
  PLFLT vx0, vx1, vy0, vy1, wx0, wx1, wy0, wy1;
  plgvpd(&vx0, &vx1, &vy0, &vy1); /* the viewport, page fractions */
  plgvpw(&wx0, &wx1, &wy0, &wy1); /* its world window */
  const double x0 = vx0 * page_w, sx = (vx1 - vx0) * page_w / (wx1 - wx0);
  const double y0 = (1.0 - vy0) * page_h, sy = (vy1 - vy0) * page_h / (wy1 - wy0); /* pixel rows go down */
  const int *rgb = palette[colour % NPALETTE];
  cairo.cairo_save(cr);
  cairo.cairo_identity_matrix(cr); /* pixels */
  cairo.cairo_rectangle(cr, vx0 * page_w, (1.0 - vy1) * page_h, (vx1 - vx0) * page_w, (vy1 - vy0) * page_h);
  cairo.cairo_clip(cr);
  cairo.cairo_new_path(cr);
  for (int i = 0; i < s->n; i++) {
    cairo.cairo_new_sub_path(cr);
    cairo.cairo_arc(cr, x0 + (s->x[i] - wx0) * sx, y0 - (s->y[i] - wy0) * sy, 0.27 * font_px, 0.0, 2.0 * M_PI); /* 8 px */
  }
  cairo.cairo_set_source_rgb(cr, rgb[0] / 255.0, rgb[1] / 255.0, rgb[2] / 255.0);
  cairo.cairo_fill(cr);
  cairo.cairo_restore(cr);
}

static void draw_series(const PlotSeries *s, int colour, double lw, cairo_t *cr, double font_px, double page_w,
                        double page_h) {
  plcol0(COL_SERIES + colour % NPALETTE);
  plwidth(lw);
  pllsty(s->dashed ? LINE_STYLE_DASHED : LINE_STYLE_SOLID);
  plline(s->n, s->x, s->y);
  pllsty(LINE_STYLE_SOLID);
  if (s->markers)
    draw_markers(s, colour, cr, font_px, page_w, page_h);
}

/* Grid first (behind the curves); the axes box is drawn last, over the curves. */
static void draw_grid(void) {
  plcol0(COL_GRID);
  plwidth(1.0);
  pllsty(LINE_STYLE_SOLID);
  plbox("g", 0.0, 0, "g", 0.0, 0);
}

static void draw_axes(const char *xopt, const char *yopt, double ytick) {
  plcol0(COL_FG);
  plwidth(1.0);
  pllsty(LINE_STYLE_SOLID);
  plbox(xopt, 0.0, 0, yopt, ytick, 0);
}

/* A 1, 2 or 5 x 10^k step giving about `intervals` intervals over span (the lower panel: two,
 * it is short and PLplot's automatic ticks there crowd into the main panel's labels). */
static double nice_step(double span, double intervals) {
  const double raw = span / intervals, p = pow(10.0, floor(log10(raw))), f = raw / p;
  return (f < 1.5 ? 1.0 : f < 3.5 ? 2.0 : f < 7.5 ? 5.0 : 10.0) * p;
}

/* The widest tick label (characters) of the ticks step apart within r, as PLplot writes them
 * (fixed point with the step's decimals). */
static int tick_chars(Range r, double step) {
  const int decimals = step >= 1.0 ? 0 : (int)ceil(-log10(step) - 1e-9);
  int widest = 1;
  for (double t = ceil(r.lo / step) * step; t <= r.hi + 1e-9 * step; t += step) {
    char buf[64];
    const int n = snprintf(buf, sizeof buf, "%.*f", decimals, fabs(t) < 0.5 * step ? 0.0 : t);
    if (n > widest)
      widest = n;
  }
  return widest;
}

/* The power of ten the lower panel's values are shown in (0: as they are): values below 0.01
 * or from 1e5 up would get PLplot's own "(x10^n)", which collides with the axis label. */
static int axis_exponent(Range r) {
  const double m = fmax(fabs(r.lo), fabs(r.hi));
  if (!(m > 0) || (m >= 1e-2 && m < 1e5))
    return 0;
  return (int)floor(log10(m));
}

static void draw_band(const PlotSpec *sp, double *px, double *py) {
  int n = sp->nband;
  for (int i = 0; i < n; i++) {
    px[i] = sp->band_x[i];
    py[i] = sp->band_hi[i];
    px[2 * n - 1 - i] = sp->band_x[i];
    py[2 * n - 1 - i] = sp->band_lo[i];
  }
  plcol0(COL_BAND);
  plfill(2 * n, px, py);
}

/* Looks the PLplot device up without triggering plinit's interactive device prompt. */
/* PLplot's abort messages end in a newline. */
static void chomp(char *s) {
  size_t n = strlen(s);
  while (n > 0 && (s[n - 1] == '\n' || s[n - 1] == '\r'))
    s[--n] = '\0';
}

static int device_available(const char *dev) {
  enum { MAXDEV = 128 };
  const char *menu[MAXDEV], *names[MAXDEV];
  const char **pm = menu, **pn = names;
  int ndev = MAXDEV;
  plgDevs(&pm, &pn, &ndev);
  for (int i = 0; i < ndev; i++)
    if (names[i] && strcmp(names[i], dev) == 0)
      return 1;
  return 0;
}

/* PLplot's svg device reports no write errors (it writes the file when the page ends), so the
 * file is checked afterwards: it must end as an SVG ends, with </svg>. A full disk or a failed
 * write leaves a file cut short, which fails here. */
static int check_svg_written(const char *path, char *err, size_t errlen) {
  unsigned char tail[64];
  size_t got = 0;
  FILE *f = fopen(path, "rb");
  const int opened = f != NULL, open_errno = errno;
  if (f && fseek(f, -(long)sizeof tail, SEEK_END) != 0) rewind(f); /* a file shorter than the tail */
  if (f) got = fread(tail, 1, sizeof tail, f), fclose(f);
  while (got > 0 && (tail[got - 1] == '\n' || tail[got - 1] == ' ' || tail[got - 1] == '\r')) got--;
  if (got >= 6 && memcmp(tail + got - 6, "</svg>", 6) == 0) return 0;
  seterr(err, errlen, "plot: %s was not written whole (%s; a full disk?)", path,
         opened ? "it ends before its last element" : strerror(open_errno));
  return -1;
}

/* The PNG's page: one cairo image surface per process, reused by every plot of its size, its
 * pixels in a mapping populated when it is made (MAP_POPULATE: one call, not a page fault per
 * 4 kB, which a virtual machine makes dear) and turned into libpng's RGBX rows in place. This
 * replaces memcairo, which copies its RGB buffer into a fresh surface and back for every plot.
 * Kept for the process's life, like PLplot's driver modules. */
static struct {
  cairo_surface_t *surface;
  unsigned char *data;
  size_t size;
  int w, h;
} page;

static void page_forget(void) {
  if (page.surface)
    cairo.cairo_surface_destroy(page.surface);
  if (page.data)
    munmap(page.data, page.size);
  memset(&page, 0, sizeof page);
}

/* A context on the page of w x h pixels painted white (COL_BG, what pngcairo paints first), or
 * NULL when out of memory. */
static cairo_t *page_begin(int w, int h) {
  if (!cairo_loaded())
    return NULL;
  if (!page.surface || page.w != w || page.h != h) {
    page_forget();
    const int stride = cairo.cairo_format_stride_for_width(CAIRO_FORMAT_RGB24, w);
    if (stride != 4 * w) /* libpng reads the rows packed: always so for 32-bit pixels */
      return NULL;
    page.size = (size_t)stride * (size_t)h;
    page.data = mmap(NULL, page.size, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS | MAP_POPULATE, -1, 0);
    if (page.data == MAP_FAILED) {
      memset(&page, 0, sizeof page);
      return NULL;
    }
    page.surface = cairo.cairo_image_surface_create_for_data(page.data, CAIRO_FORMAT_RGB24, w, h, stride);
    page.w = w, page.h = h;
    if (cairo.cairo_surface_status(page.surface) != CAIRO_STATUS_SUCCESS) {
      page_forget();
      return NULL;
    }
  }
  memset(page.data, 0xff, page.size); /* white (a memset; cairo_paint is a slow generic fill here) */
  cairo.cairo_surface_mark_dirty(page.surface);
  cairo_t *cr = cairo.cairo_create(page.surface);
  if (cairo.cairo_status(cr) != CAIRO_STATUS_SUCCESS) {
    cairo.cairo_destroy(cr);
    return NULL;
  }
  return cr;
}

/* The page's pixels as RGBX bytes, top row first, made in place (cairo's RGB24 pixel is a
 * native 32-bit 0x00RRGGBB; the next plot paints the page anew). */
static const unsigned char *page_rgbx(void) {
  cairo.cairo_surface_flush(page.surface);
  unsigned char *px = page.data;
  for (size_t i = 0, n = (size_t)page.w * (size_t)page.h; i < n; i++, px += 4) {
    uint32_t p;
    memcpy(&p, px, 4);
    px[0] = (unsigned char)(p >> 16), px[1] = (unsigned char)(p >> 8), px[2] = (unsigned char)p, px[3] = 255;
  }
  cairo.cairo_surface_mark_dirty(page.surface);
  return page.data;
}

struct PlotBatch {
  PngWriter *writer;
};

/* The PNG of the page (rows top-down, RGBX): written now, or queued on the batch's thread
 * (which copies the pixels). */
static int write_png(PlotBatch *b, const char *path, const unsigned char *rgbx, int width, int height, char *err,
                     size_t errlen) {
  char msg[1024];
  const PngPixels img = {rgbx, width, height, 4, 0};
  const int rc = b ? render_png_writer_put(b->writer, path, &img, PLOT_PNG_LEVEL, msg, sizeof msg)
                   : render_png_write_pixels(path, &img, PLOT_PNG_LEVEL, msg, sizeof msg);
  if (rc == 0)
    return 0;
  seterr(err, errlen, "plot: %s", msg);
  return -1;
}


static int draw_file(PlotBatch *b, const char *path, const char *dev, const PlotSpec *sp, char *err, size_t errlen);
static void prepared(void);

/* Checks path and spec before anything is drawn; the device of the extension. 0, or -1. */
static int validate(const char *path, const PlotSpec *sp, const char **dev, char *err, size_t errlen) {
  if (err && errlen)
    err[0] = '\0';
  if (!path || !*path) {
    seterr(err, errlen, "plot: no output path");
    return -1;
  }
  if (!sp) {
    seterr(err, errlen, "plot: no spec");
    return -1;
  }
  const char *ext = strrchr(path, '.');
  if (ext && strcasecmp(ext, ".png") == 0)
    *dev = "extcairo";
  else if (ext && strcasecmp(ext, ".svg") == 0)
    *dev = "svg";
  else {
    seterr(err, errlen, "plot: %s: unknown extension (use .png or .svg)", path);
    return -1;
  }
  if (strstr(path, "%n")) { /* PLplot's family-file template: it would rewrite the name */
    seterr(err, errlen, "plot: %s: \"%%n\" in a file name is not supported", path);
    return -1;
  }
  return check_spec(sp, err, errlen);
}

int plot_write(const char *path, const PlotSpec *sp, char *err, size_t errlen) {
  const char *dev = NULL;
  return validate(path, sp, &dev, err, errlen) ? -1 : draw_file(NULL, path, dev, sp, err, errlen);
}

/* ---------------------------------------------------------------- the batch */

PlotBatch *plot_batch_create(void) {
  char msg[256];
  PlotBatch *b = malloc(sizeof *b);
  if (b && !(b->writer = render_png_writer_create(msg, sizeof msg))) {
    free(b);
    b = NULL;
  }
  return b;
}

int plot_batch_finish(PlotBatch *b, char *err, size_t errlen) {
  char msg[1024];
  int rc = 0;
  if (!b)
    return 0;
  if (render_png_writer_wait(b->writer, msg, sizeof msg)) {
    seterr(err, errlen, "plot: %s", msg);
    rc = PLOT_WRITE_FAILED;
  }
  render_png_writer_free(b->writer);
  free(b);
  return rc;
}

int plot_batch_write(PlotBatch *b, const char *path, const PlotSpec *sp, char *err, size_t errlen) {
  const char *dev = NULL;
  return validate(path, sp, &dev, err, errlen) ? -1 : draw_file(b, path, dev, sp, err, errlen);
}

/* ---------------------------------------------------------------- the warm-up */

/* The first plot of a process pays for loading PLplot's cairo driver with Pango, HarfBuzz and
 * fontconfig (its configuration and font cache) and for the page: about 30 ms. plot_prepare
 * does that on a thread of its own while the caller does something else (a run: its
 * simulation); every plot waits for it first. */
static struct {
  pthread_t thread;
  int started;
  int w, h;
} warm;

/* Waits for plot_prepare's thread (once). */
static void prepared(void) {
  if (warm.started == 1) {
    pthread_join(warm.thread, NULL);
    warm.started = 2;
  }
}

static void *warm_main(void *arg) {
  (void)arg;
  const double x[2] = {0.0, 1.0}, y[2] = {0.0, 1.0};
  const PlotSeries s = {"a [mm]", x, y, 2, 0, 1};
  const PlotSpec sp = {.title = "ctbarig", .subtitle = "x = 1 mm", .xlabel = "x [mm]", .ylabel = "y [mm]",
                       .width = warm.w, .height = warm.h, .nseries = 1, .series = &s};
  char err[256];
  draw_file(NULL, NULL, "extcairo", &sp, err, sizeof err); /* a failure shows in the plots themselves */
  return NULL;
}

void plot_prepare(int width, int height) {
  if (warm.started)
    return;
  warm.w = width >= PLOT_MIN_SIZE && width <= PLOT_MAX_SIZE ? width : 1280;
  warm.h = height >= PLOT_MIN_SIZE && height <= PLOT_MAX_SIZE ? height : 720;
  sigset_t all, old;
  sigfillset(&all);
  pthread_sigmask(SIG_SETMASK, &all, &old); /* the thread blocks every signal: they stay with the caller */
  warm.started = pthread_create(&warm.thread, NULL, warm_main, NULL) == 0;
  pthread_sigmask(SIG_SETMASK, &old, NULL);
  if (warm.started)
    atexit(prepared); /* a process that ends without plotting does not end under the thread */
}

/* Draws path (validated) with PLplot's device dev, its PNG compressed on b's thread (b NULL:
 * here). 0, -1 or PLOT_WRITE_FAILED with err. A NULL path (extcairo only): drawn into memory
 * and dropped (the warm-up). */
static int draw_file(PlotBatch *b, const char *path, const char *dev, const PlotSpec *sp, char *err, size_t errlen) {
  if (path)
    prepared();
  /* Ranges: x over everything, y of the main panel over its series and the band, y of the
   * lower panel over its series and the limit lines. */
  Range xr = {INFINITY, -INFINITY}, yr = {INFINITY, -INFINITY}, lr = {INFINITY, -INFINITY};
  for (int i = 0; i < sp->nseries; i++) {
    range_add(&xr, sp->series[i].x, sp->series[i].n);
    range_add(&yr, sp->series[i].y, sp->series[i].n);
  }
  if (sp->band_x) {
    range_add(&xr, sp->band_x, sp->nband);
    range_add(&yr, sp->band_lo, sp->nband);
    range_add(&yr, sp->band_hi, sp->nband);
  }
  if (sp->lower) {
    range_add(&xr, sp->lower->x, sp->lower->n);
    range_add(&lr, sp->lower->y, sp->lower->n);
    if (sp->lower_limit) {
      double l = *sp->lower_limit, m[2] = {-l, l};
      range_add(&lr, m, 2);
    }
  }
  if (range_finish(&xr, 0.02) || range_finish(&yr, 0.06) ||
      (sp->lower && range_finish(&lr, 0.08))) {
    seterr(err, errlen, "plot: data range too large to plot");
    return -1;
  }

  /* The lower panel in units of 10^e when its values are very small or large: the data
   * scaled here, the factor in its axis label ("error [10^-4 deg]"). */
  const int lexp = sp->lower ? axis_exponent(lr) : 0;
  const double lscale = pow(10.0, -lexp);
  double *ly = NULL;
  PlotSeries lower = sp->lower ? *sp->lower : (PlotSeries){0};
  if (lexp) {
    lr.lo *= lscale, lr.hi *= lscale;
    if ((ly = malloc((size_t)lower.n * sizeof *ly)))
      for (int i = 0; i < lower.n; i++)
        ly[i] = lower.y[i] * lscale;
    lower.y = ly;
  }
  char *title = esc_text(sp->title), *subtitle = esc_text(sp->subtitle);
  char *xlabel = esc_text(sp->xlabel), *ylabel = esc_text(sp->ylabel);
  char *lylabel = esc_text(sp->lower_ylabel);
  if (lexp && lylabel) { /* "error [deg]" -> "error [10#u-4#d deg]" (PLplot's superscript) */
    char *open = strchr(lylabel, '['), *scaled = malloc(strlen(lylabel) + 32);
    if (scaled && open)
      snprintf(scaled, strlen(lylabel) + 32, "%.*s[10#u%d#d %s", (int)(open - lylabel + 0), lylabel, lexp, open + 1);
    else if (scaled)
      snprintf(scaled, strlen(lylabel) + 32, "%s [10#u%d#d]", lylabel, lexp);
    free(lylabel);
    lylabel = scaled;
  }
  double *px = NULL, *py = NULL;
  if (sp->band_x) {
    px = malloc(2 * (size_t)sp->nband * sizeof *px);
    py = malloc(2 * (size_t)sp->nband * sizeof *py);
  }
  const int png = strcmp(dev, "extcairo") == 0;
  cairo_t *cr = png && cairo_loaded() ? page_begin(sp->width, sp->height) : NULL; /* the PNG's page, painted white */
  int rc = -1;
  if (png && !cairo.ok) {
    seterr(err, errlen, "plot: %s cannot be drawn: cairo cannot be loaded (%s)", path ? path : "a PNG", cairo.why);
    goto out_free;
  }
  if (!title || !subtitle || !xlabel || !ylabel || !lylabel || (sp->band_x && (!px || !py)) || (png && !cr) ||
      (lexp && !ly)) {
    seterr(err, errlen, "plot: out of memory");
    goto out_free;
  }

  PLINT prev_strm, strm;
  plgstrm(&prev_strm);
  /* plgDevs works on the current stream's library state only (no plinit). */
  if (!device_available(dev)) {
    seterr(err, errlen, "plot: PLplot device %s is not installed (%s)", dev,
           png ? "Debian package plplot-driver-cairo"
                                        : "Debian package libplplot17");
    goto out_free;
  }
  /* Open the file once ourselves: PLplot exits the process when it cannot. */
  FILE *probe = path ? fopen(path, "wb") : NULL;
  if (path && (!probe || fclose(probe) != 0)) {
    seterr(err, errlen, "plot: cannot write %s: %s", path, strerror(errno));
    rc = PLOT_WRITE_FAILED;
    goto out_free;
  }

  plmkstrm(&strm);
  if (strm < 0) {
    seterr(err, errlen, "plot: no free PLplot stream");
    plsstrm(prev_strm);
    if (path)
      remove(path);
    goto out_free;
  }
  PLINT plerr = 0;
  char plmsg[1024] = ""; /* filled by plabort's sprintf: longer than any PLplot message */
  plsError(&plerr, plmsg);

  /* Text and lines scale with the image (the smaller of height/720 and width/1000): 15 px
   * text and 2 px lines at 1280 x 720, never text under 9 px. */
  double W = sp->width, H = sp->height;
  double font_px = 15.0 * fmin(H / 720.0, W / 1000.0);
  if (font_px < 9.0)
    font_px = 9.0;
  double lw = font_px / 7.5;

  plsdev(dev);
  plspage(0.0, 0.0, sp->width, sp->height, 0, 0);
  if (!png)
    plsfnam(path);
  plscmap0n(COL_SERIES + NPALETTE);
  plscol0(COL_BG, 255, 255, 255);
  plscol0(COL_FG, 0, 0, 0);
  plscol0(COL_GRID, 215, 215, 215);
  plscol0(COL_BAND, 204, 224, 242);
  plscol0(COL_LIMIT, 90, 90, 90);
  for (int i = 0; i < NPALETTE; i++)
    plscol0(COL_SERIES + i, palette[i][0], palette[i][1], palette[i][2]);
  plinit();
  chomp(plmsg);
  if (plerr) {
    seterr(err, errlen, "plot: PLplot plinit failed for %s: %s", path ? path : "a plot", plmsg);
    goto out_end;
  }
  if (png)
    pl_cmd(PLESC_DEVINIT, cr); /* extcairo draws into our context (before the page begins) */
  pladv(0);
  /* Character height: PLplot's mm are 72 dpi points on both devices. */
  plschr(font_px * 25.4 / 72.0, 1.0);
  plsfont(PL_FCI_SANS, PL_FCI_UPRIGHT, PL_FCI_MEDIUM);
  /* Plain numbers up to 6 digits (PLplot's default switches to "x10^n" at 4). */
  plsxax(6, 0);
  plsyax(6, 0);

  /* Layout in page fractions, margins in character heights: on the left the horizontal y tick
   * labels (the widest of both panels; PLplot's digit is about 0.8 of its character height) and the axis label; on
   * the right the legends, outside the panels. */
  double cx = font_px / W, cy = font_px / H;
  const double ystep = nice_step(yr.hi - yr.lo, 6.0), lstep = sp->lower ? nice_step(lr.hi - lr.lo, 2.0) : 0.0;
  int ticks = tick_chars(yr, ystep);
  if (sp->lower && tick_chars(lr, lstep) > ticks)
    ticks = tick_chars(lr, lstep);
  const double ydisp = 0.85 * ticks + 1.2; /* the y axis label's distance from the axis */
  int lmax = legend_maxlen(sp->series, sp->nseries, sp->band_label);
  if (sp->lower && legend_maxlen(sp->lower, 1, NULL) > lmax)
    lmax = legend_maxlen(sp->lower, 1, NULL);
  double left = (ydisp + 1.2) * cx, right = 1.0 - (legend_chars(lmax) + 3.5) * cx;
  double top = 1.0 - (sp->subtitle ? 4.4 : 3.2) * cy;
  double bottom = 4.0 * cy;
  double main_bottom = bottom, lower_top = 0.0;
  if (sp->lower) {
    double plot_h = top - bottom;
    lower_top = bottom + 0.28 * plot_h;
    main_bottom = lower_top + 2.2 * cy; /* room for both panels' end tick labels */
  }
  double vp_w_px = (right - left) * W;

  /* Main panel. */
  plvpor(left, right, main_bottom, top);
  plwind(xr.lo, xr.hi, yr.lo, yr.hi);
  if (sp->band_x)
    draw_band(sp, px, py);
  draw_grid();
  for (int i = 0; i < sp->nseries; i++)
    draw_series(&sp->series[i], i, lw, cr, font_px, W, H);
  draw_axes(sp->lower ? "bcst" : "bcnst", "bcnstv", ystep);
  plcol0(COL_FG);
  plmtex("l", ydisp, 0.5, 0.5, ylabel);
  if (!sp->lower)
    plmtex("b", 2.9, 0.5, 0.5, xlabel);
  if (sp->subtitle) {
    plsfont(PL_FCI_SANS, PL_FCI_UPRIGHT, PL_FCI_BOLD);
    plschr(0.0, 1.3);
    plmtex("t", 2.1, 0.5, 0.5, title);
    plsfont(PL_FCI_SANS, PL_FCI_UPRIGHT, PL_FCI_MEDIUM);
    plschr(0.0, 1.0);
    plmtex("t", 0.7, 0.5, 0.5, subtitle);
  } else {
    plsfont(PL_FCI_SANS, PL_FCI_UPRIGHT, PL_FCI_BOLD);
    plschr(0.0, 1.3);
    plmtex("t", 1.0, 0.5, 0.5, title);
    plsfont(PL_FCI_SANS, PL_FCI_UPRIGHT, PL_FCI_MEDIUM);
    plschr(0.0, 1.0);
  }
  draw_legend(sp->series, sp->nseries, 0, sp->band_label, sp->band_x, vp_w_px, font_px);

  /* Lower panel: same x range. */
  if (sp->lower) {
    plvpor(left, right, bottom, lower_top);
    plwind(xr.lo, xr.hi, lr.lo, lr.hi);
    draw_grid();
    if (sp->lower_limit) {
      double l = *sp->lower_limit * lscale;
      double lx[2] = {xr.lo, xr.hi}, ly[2] = {l, l};
      plcol0(COL_LIMIT);
      plwidth(0.75 * lw);
      pllsty(LINE_STYLE_DASHED);
      plline(2, lx, ly);
      ly[0] = ly[1] = -l;
      plline(2, lx, ly);
      pllsty(LINE_STYLE_SOLID);
    }
    draw_series(&lower, sp->nseries, lw, cr, font_px, W, H);
    draw_axes("bcnst", "bcnstv", lstep);
    plcol0(COL_FG);
    plmtex("l", ydisp, 0.5, 0.5, lylabel);
    plmtex("b", 2.9, 0.5, 0.5, xlabel);
    draw_legend(&lower, 1, sp->nseries, NULL, NULL, (right - left) * W, font_px);
  }
  chomp(plmsg);
  if (plerr) {
    seterr(err, errlen, "plot: PLplot failed drawing %s: %s", path, plmsg);
    goto out_end;
  }
  rc = 0;

out_end:
  plend1(); /* ends the page (svg: writes the file), frees the stream */
  chomp(plmsg);
  if (rc == 0 && plerr) {
    seterr(err, errlen, "plot: PLplot failed writing %s: %s", path, plmsg);
    rc = -1;
  }
  plsstrm(prev_strm);
  if (path && rc == 0 && (png ? write_png(b, path, page_rgbx(), sp->width, sp->height, err, errlen)
                              : check_svg_written(path, err, errlen)))
    rc = PLOT_WRITE_FAILED;
  if (path && rc != 0)
    remove(path);
out_free:
  free(title);
  free(subtitle);
  free(xlabel);
  free(ylabel);
  free(lylabel);
  free(px);
  free(py);
  if (cr)
    cairo.cairo_destroy(cr);
  free(ly);
  return rc;
}
