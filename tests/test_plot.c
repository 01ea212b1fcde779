/* test_plot.c: the PLplot plots of src/output/plot.c.
 *  - a roll-stiffness style plot (a measured curve with markers, a dashed reference, a
 *    tolerance band and a lower error panel with +-limit lines) as PNG and SVG;
 *  - the PNG read back with libpng: exactly width x height, opaque white corners, pixels of
 *    the first series' colour (blue), of the second's (vermillion), of the band and dark
 *    pixels of the text and axes; no tIME chunk; the same spec gives the same bytes;
 *  - the SVG: XML/SVG header, the requested size, the title text; same bytes twice;
 *  - repeated calls in one process keep the caller's PLplot stream current;
 *  - a batch (PNGs compressed on a thread) writes the same bytes as plot_write, and names a
 *    PNG it cannot write;
 *  - plot_prepare (the first plot's loading on a thread) before the first plot;
 *  - an error panel of values about 5e-4 is labelled "error [10^-4 deg]" (no PLplot "(x10^n)"),
 *    and only the two axis labels are rotated (the y tick labels are horizontal);
 *  - the default plots of the opposite wheel travel rig each have their own KPI as subtitle
 *    (toe: roll steer, camber: roll camber, roll torque: roll stiffness);
 *  - constant data (zero y range) plots; text with PLplot's escape character '#';
 *  - the premise of plot.c's PNGs: PLplot's extcairo device on a white RGB24 surface and its
 *    memcairo device drawing over a white buffer give exactly the pixels of its pngcairo
 *    device (a page with lines, a fill and text);
 *  - errors: n = 1, NaN, width 0, unknown extension, band lo > hi, unwritable path; a spec
 *    that fails validation leaves an existing file untouched.
 * Files go into a mkdtemp() directory under /tmp that is removed at the end. With
 * CTBARIG_PLOT_EXAMPLE=DIR set, the example PNG and SVG are also copied to DIR.
 * Under AddressSanitizer the test re-executes itself with tests/lsan.supp (fontconfig leaks
 * inside Pango, under PLplot's cairo driver; see that file). */
#include <cairo.h>
#include <png.h>
#include <plplot.h>
#include <stdint.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include "check.h"
#include "output/output.h"
#include "output/plot.h"
#include "rig_run.h"

#define NP 61
#define W 1280
#define H 720

static char tmpdir[256];
static double ang[NP], meas[NP], ref[NP], blo[NP], bhi[NP], errpct[NP];

static void make_data(void) {
  for (int i = 0; i < NP; i++) {
    double a = -3.0 + 6.0 * i / (NP - 1); /* roll angle [deg] */
    ang[i] = a;
    ref[i] = 1000.0 * a;                  /* N m */
    meas[i] = 983.9 * a + 40.0 * sin(1.3 * a);
    blo[i] = ref[i] - 0.05 * fabs(ref[i]) - 60.0;
    bhi[i] = ref[i] + 0.05 * fabs(ref[i]) + 60.0;
    errpct[i] = 100.0 * (meas[i] - ref[i]) / (fabs(ref[i]) + 500.0);
  }
}

static PlotSeries series[2];
static PlotSeries lower;
static const double limit = 5.0;

static PlotSpec example_spec(void) {
  series[0] = (PlotSeries){.label = "ctbarig (measured)", .x = ang, .y = meas, .n = NP,
                           .markers = 1};
  series[1] = (PlotSeries){.label = "reference (# 1000 N m/deg)", .x = ang, .y = ref, .n = NP,
                           .dashed = 1};
  lower = (PlotSeries){.label = "error [%]", .x = ang, .y = errpct, .n = NP};
  return (PlotSpec){.title = "roll_stiffness rig",
                    .subtitle = "roll_stiffness_Nm_per_deg = 983.9 N m/deg",
                    .xlabel = "roll angle [deg]",
                    .ylabel = "roll moment [N m]",
                    .width = W,
                    .height = H,
                    .nseries = 2,
                    .series = series,
                    .band_x = ang,
                    .band_lo = blo,
                    .band_hi = bhi,
                    .nband = NP,
                    .band_label = "tolerance band",
                    .lower = &lower,
                    .lower_ylabel = "error [%]",
                    .lower_limit = &limit};
}

static char *slurp(const char *path, size_t *len) {
  FILE *f = fopen(path, "rb");
  if (!f)
    return NULL;
  fseek(f, 0, SEEK_END);
  long n = ftell(f);
  fseek(f, 0, SEEK_SET);
  char *buf = malloc((size_t)n + 1);
  if (buf && fread(buf, 1, (size_t)n, f) != (size_t)n) {
    free(buf);
    buf = NULL;
  }
  fclose(f);
  if (buf) {
    buf[n] = '\0';
    *len = (size_t)n;
  }
  return buf;
}

static int same_bytes(const char *a, const char *b) {
  size_t na = 0, nb = 0;
  char *x = slurp(a, &na), *y = slurp(b, &nb);
  int same = x && y && na == nb && memcmp(x, y, na) == 0;
  free(x);
  free(y);
  return same;
}

static void path_in(char *out, size_t len, const char *name) {
  snprintf(out, len, "%s/%s", tmpdir, name);
}

static int near_colour(const unsigned char *p, int r, int g, int b, int tol) {
  return abs(p[0] - r) <= tol && abs(p[1] - g) <= tol && abs(p[2] - b) <= tol;
}

/* ---------------------------------------------------------------- PNG */

static void check_png(const char *path) {
  /* Raw chunks: signature, IHDR size, and no tIME (a timestamp would break determinism). */
  size_t len = 0;
  char *raw = slurp(path, &len);
  CHECK(raw != NULL);
  if (!raw)
    return;
  CHECK(len > 8 && memcmp(raw, "\x89PNG\r\n\x1a\n", 8) == 0);
  int has_time = 0, chunks = 0;
  for (size_t off = 8; off + 8 <= len; chunks++) {
    const unsigned char *c = (const unsigned char *)raw + off;
    uint32_t n = (uint32_t)c[0] << 24 | (uint32_t)c[1] << 16 | (uint32_t)c[2] << 8 | c[3];
    if (memcmp(c + 4, "tIME", 4) == 0)
      has_time = 1;
    if (chunks == 0) {
      CHECK(memcmp(c + 4, "IHDR", 4) == 0);
      uint32_t w = (uint32_t)c[8] << 24 | (uint32_t)c[9] << 16 | (uint32_t)c[10] << 8 | c[11];
      uint32_t h = (uint32_t)c[12] << 24 | (uint32_t)c[13] << 16 | (uint32_t)c[14] << 8 | c[15];
      CHECK(w == W && h == H);
    }
    off += 12 + (size_t)n;
  }
  CHECK(!has_time);
  CHECK(chunks >= 3);
  free(raw);

  png_image img;
  memset(&img, 0, sizeof img);
  img.version = PNG_IMAGE_VERSION;
  CHECK(png_image_begin_read_from_file(&img, path) != 0);
  if (img.warning_or_error & PNG_IMAGE_ERROR) {
    fprintf(stderr, "libpng: %s\n", img.message);
    return;
  }
  CHECK(img.width == W && img.height == H);
  img.format = PNG_FORMAT_RGBA;
  unsigned char *px = malloc(PNG_IMAGE_SIZE(img));
  CHECK(px != NULL);
  if (!px)
    return;
  CHECK(png_image_finish_read(&img, NULL, px, 0, NULL) != 0);

  const int corners[4][2] = {{0, 0}, {W - 1, 0}, {0, H - 1}, {W - 1, H - 1}};
  for (int c = 0; c < 4; c++) {
    const unsigned char *p = px + 4 * ((size_t)corners[c][1] * W + (size_t)corners[c][0]);
    CHECK(p[0] == 255 && p[1] == 255 && p[2] == 255 && p[3] == 255);
  }
  /* Inside the frame (away from the title and tick labels): curve colours. Whole image:
   * dark text/axes pixels. */
  long blue = 0, verm = 0, band = 0, dark = 0, white = 0;
  for (int y = 0; y < H; y++)
    for (int x = 0; x < W; x++) {
      const unsigned char *p = px + 4 * ((size_t)y * W + (size_t)x);
      int inside = x > W / 10 && x < W - W / 20 && y > H / 10 && y < H - H / 10;
      if (inside && near_colour(p, 0, 114, 178, 40))
        blue++;
      if (inside && near_colour(p, 213, 94, 0, 40))
        verm++;
      if (inside && near_colour(p, 204, 224, 242, 6))
        band++;
      if (p[0] < 60 && p[1] < 60 && p[2] < 60)
        dark++;
      if (p[0] == 255 && p[1] == 255 && p[2] == 255)
        white++;
    }
  printf("png %s: blue %ld, vermillion %ld, band %ld, dark %ld, white %ld of %d\n", path, blue,
         verm, band, dark, white, W * H);
  CHECK(blue > 800);  /* a 2 px line over ~1100 px plus 61 markers */
  CHECK(verm > 500);  /* dashed: about half of a 2 px line */
  CHECK(band > 5000); /* the band's area, less what the curves cover */
  CHECK(dark > 3000);  /* frames, ticks, text */
  CHECK(white > W * H / 2);
  free(px);
}

/* ---------------------------------------------------------------- SVG */

/* PLplot's svg driver writes every character of a text as a character reference
 * ("&#x72;&#x6f;..."): decode the ASCII ones in place so the text can be searched. */
static void decode_char_refs(char *s) {
  char *out = s;
  while (*s) {
    unsigned v;
    int used = 0;
    if (s[0] == '&' && s[1] == '#' && s[2] == 'x' && sscanf(s, "&#x%x;%n", &v, &used) == 1 &&
        used > 0 && v >= 0x20 && v < 0x7f) {
      *out++ = (char)v;
      s += used;
    } else {
      *out++ = *s++;
    }
  }
  *out = '\0';
}

static void check_svg(const char *path) {
  size_t len = 0;
  char *s = slurp(path, &len);
  CHECK(s != NULL);
  if (!s)
    return;
  CHECK(strncmp(s, "<?xml", 5) == 0);
  CHECK_STR_CONTAINS(s, "<svg");
  CHECK_STR_CONTAINS(s, "width=\"1280pt\"");
  CHECK_STR_CONTAINS(s, "height=\"720pt\"");
  CHECK_STR_CONTAINS(s, "viewBox=\"0 0 1280 720\"");
  /* Text is kept as text: title, subtitle, axis labels, legend (with the '#'). */
  decode_char_refs(s);
  CHECK(strstr(s, "roll_stiffness rig") != NULL);
  CHECK(strstr(s, "roll_stiffness_Nm_per_deg = 983.9 N m/deg") != NULL);
  CHECK(strstr(s, "roll angle [deg]") != NULL);
  CHECK(strstr(s, "reference (# 1000 N m/deg)") != NULL);
  CHECK(strstr(s, "</svg>") != NULL);
  free(s);
}

/* The text of an SVG file with PLplot's character references decoded; NULL if unreadable. */
static char *svg_text(const char *path) {
  size_t len = 0;
  char *s = slurp(path, &len);
  if (s)
    decode_char_refs(s);
  return s;
}

/* An error panel of values about 5e-4 (an overlay's toe error in deg): drawn in units of
 * 10^-4, the factor in its axis label ("error [10^-4 deg]" with a superscript), and no
 * "(x10^-4)" of PLplot's own; tick labels are horizontal, so no text is rotated by 90 deg
 * except the two axis labels. */
static void test_lower_exponent(void) {
  static double e[NP];
  for (int i = 0; i < NP; i++)
    e[i] = 5e-4 * sin(ang[i]);
  const double lim = 5.356e-4;
  PlotSpec sp = example_spec();
  PlotSeries low = {.label = "result - reference", .x = ang, .y = e, .n = NP};
  sp.lower = &low, sp.lower_ylabel = "error [deg]", sp.lower_limit = &lim;
  char path[512], err[256] = "";
  path_in(path, sizeof path, "exponent.svg");
  CHECK(plot_write(path, &sp, err, sizeof err) == 0);
  char *s = svg_text(path);
  CHECK(s != NULL);
  if (s) {
    CHECK_STR_CONTAINS(s, "error [10");
    CHECK(strstr(s, "x10") == NULL && strstr(s, "(x") == NULL);
    const char *at = strstr(s, "error [10"), *deg = at ? strstr(at, " deg]") : NULL;
    CHECK(deg && strstr(at, "-4") && strstr(at, "-4") < deg); /* the superscript -4 before the unit */
    long rotated = 0;
    for (const char *p = s; (p = strstr(p, "transform=\"matrix(")) != NULL; p++)
      rotated += !strncmp(p + 18, "0.000000 ", 9) || !strncmp(p + 18, "-0.000000 ", 10); /* cos 0: 90 deg */
    printf("exponent plot: %ld texts rotated by 90 deg (the two y axis labels)\n", rotated);
    CHECK(rotated <= 2);
  }
  free(s);
}

/* Each default plot of the opposite wheel travel run has its own KPI as subtitle: toe the
 * roll steer, camber the roll camber, roll torque the roll stiffness, the arm force plot the
 * arm force's peak to peak (output_plots on an in-memory run, 9 points). */
static void test_plot_kpis(void) {
  static const char *const sets[] = {"test.points=9"};
  Model *m = rig_compile(CTBARIG_SOURCE_DIR "/rigs/ctba_opposite_wheel_travel.yaml", sets, 1);
  CHECK(m != NULL);
  if (!m)
    return;
  Channels ch;
  KpiSet kpi = {0};
  ScenarioResult res = {0};
  CHECK(rig_run(m, &ch, &kpi, &res));
  char dir[400], path[600], err[512] = "";
  path_in(dir, sizeof dir, "run");
  CHECK(mkdir(dir, 0777) == 0);
  CHECK(output_plots(dir, m, &ch, &kpi, err, sizeof err) == 0);
  static const char *const want[][2] = {{"toe", "roll_steer_deg_per_deg = "},
                                        {"camber", "roll_camber_deg_per_deg = "},
                                        {"roll_torque", "roll_stiffness_Nm_per_deg = "},
                                        {"trailing_arm_axial_force", "trailing_arm_axial_force_p2p_N = "}};
  for (int i = 0; i < 4; i++) {
    snprintf(path, sizeof path, "%s/plots/%s.svg", dir, want[i][0]);
    char *s = svg_text(path);
    CHECK_STR_CONTAINS(s, want[i][1]);
    if (strcmp(want[i][0], "roll_torque"))
      CHECK(s && !strstr(s, "roll_stiffness_Nm_per_deg")); /* no longer the roll stiffness on every plot */
    free(s);
  }
  channels_free(&ch);
  model_free(m);
}

/* ---------------------------------------------------------------- errors */

static void expect_error(const char *path, const PlotSpec *sp, const char *needle) {
  char err[256] = "";
  int rc = plot_write(path, sp, err, sizeof err);
  CHECK(rc == (strstr(needle, "cannot write") ? PLOT_WRITE_FAILED : -1));
  CHECK(err[0] != '\0');
  CHECK_STR_CONTAINS(err, needle);
}

static void test_errors(void) {
  char png[512];
  path_in(png, sizeof png, "err.png");
  PlotSpec sp = example_spec();

  PlotSeries one[2] = {series[0], series[1]};
  one[1].n = 1;
  sp.series = one;
  expect_error(png, &sp, "needs at least 2");
  CHECK(access(png, F_OK) != 0); /* validation failed: no file */

  double ynan[NP];
  memcpy(ynan, meas, sizeof ynan);
  ynan[7] = NAN;
  one[1] = series[1];
  one[0].y = ynan;
  expect_error(png, &sp, "not finite");
  one[0] = series[0];
  one[0].y = NULL;
  expect_error(png, &sp, "NULL");

  sp = example_spec();
  sp.width = 0;
  expect_error(png, &sp, "size");
  sp = example_spec();
  sp.height = PLOT_MAX_SIZE + 1;
  expect_error(png, &sp, "size");

  sp = example_spec();
  char jpg[512];
  path_in(jpg, sizeof jpg, "plot.jpg");
  expect_error(jpg, &sp, "unknown extension");
  path_in(jpg, sizeof jpg, "plot");
  expect_error(jpg, &sp, "unknown extension");
  expect_error(NULL, &sp, "path");
  path_in(jpg, sizeof jpg, "fam%n.png");
  expect_error(jpg, &sp, "%n");
  expect_error(png, NULL, "spec");

  sp.nseries = 0;
  expect_error(png, &sp, "no series");
  sp = example_spec();
  double hi2[NP];
  memcpy(hi2, bhi, sizeof hi2);
  hi2[3] = blo[3] - 1.0;
  sp.band_hi = hi2;
  expect_error(png, &sp, "band_lo[3]");
  sp = example_spec();
  sp.band_hi = NULL;
  expect_error(png, &sp, "band");
  sp = example_spec();
  double neg = -1.0;
  sp.lower_limit = &neg;
  expect_error(png, &sp, "lower_limit");
  sp = example_spec();
  sp.lower = NULL;
  expect_error(png, &sp, "lower_limit");
  sp = example_spec();
  PlotSeries lnan = lower;
  double enan[NP];
  memcpy(enan, errpct, sizeof enan);
  enan[NP - 1] = INFINITY;
  lnan.y = enan;
  sp.lower = &lnan;
  expect_error(png, &sp, "lower series y");

  /* Unwritable: clean error, not PLplot's exit(). */
  sp = example_spec();
  expect_error("/nonexistent-dir/x/plot.png", &sp, "cannot write");

  /* A validation error leaves an existing file as it was. */
  char keep[512];
  path_in(keep, sizeof keep, "keep.png");
  FILE *f = fopen(keep, "wb");
  CHECK(f != NULL);
  if (f) {
    fputs("previous", f);
    fclose(f);
  }
  sp.width = 0;
  expect_error(keep, &sp, "size");
  size_t len = 0;
  char *s = slurp(keep, &len);
  CHECK(s && len == 8 && memcmp(s, "previous", 8) == 0);
  free(s);
}

/* ---------------------------------------------------------------- misc */

static void test_constant_and_plain(void) {
  /* Constant y (zero range), no band, no lower panel, no subtitle, NULL labels. */
  double x[3] = {0.0, 1.0, 2.0}, y[3] = {983.9, 983.9, 983.9}, z[3] = {0.0, 0.0, 0.0};
  PlotSeries s[2] = {{.label = "constant", .x = x, .y = y, .n = 3},
                     {.label = NULL, .x = x, .y = y, .n = 3, .markers = 1}};
  PlotSpec sp = {.title = "constant", .xlabel = "t [s]", .ylabel = "M [N m]", .width = 640,
                 .height = 480, .nseries = 2, .series = s};
  char path[512], err[256] = "";
  path_in(path, sizeof path, "constant.png");
  CHECK(plot_write(path, &sp, err, sizeof err) == 0);
  if (err[0])
    fprintf(stderr, "constant: %s\n", err);
  s[0].y = z;
  s[1].y = z; /* constant zero */
  path_in(path, sizeof path, "zero.svg");
  CHECK(plot_write(path, &sp, err, sizeof err) == 0);
  sp.title = NULL;
  sp.xlabel = sp.ylabel = NULL;
  path_in(path, sizeof path, "zero.PNG"); /* extension is case-insensitive */
  CHECK(plot_write(path, &sp, err, sizeof err) == 0);
}

/* One small page with what the plots use: lines, a dashed line, a fill and text. */
static void draw_page(void) {
  double x[NP], y[NP], fx[4] = {-2.0, -1.0, -1.0, -2.0}, fy[4] = {-500.0, -500.0, 500.0, 500.0};
  for (int i = 0; i < NP; i++)
    x[i] = ang[i], y[i] = meas[i];
  pladv(0);
  plschr(3.0, 1.0);
  plvpor(0.15, 0.95, 0.15, 0.9);
  plwind(-3.0, 3.0, -3500.0, 3500.0);
  plcol0(3);
  plfill(4, fx, fy);
  plcol0(1);
  plwidth(1.0);
  plbox("bcnst", 0.0, 0, "bcnstv", 0.0, 0);
  plcol0(2);
  plwidth(2.0);
  plline(NP, x, y);
  pllsty(3);
  plline(NP, ang, ref);
  pllsty(1);
  plcol0(1);
  plmtex("t", 1.0, 0.5, 0.5, "memcairo = pngcairo");
  plmtex("l", 3.6, 0.5, 0.5, "roll moment [N m]");
}

/* Draws the page with `dev` into the file `path` (pngcairo), the RGB buffer `rgb` (memcairo,
 * pre-filled white) or the context `cr` (extcairo, on a surface painted white), in a stream of
 * its own. */
static void page_with(const char *dev, const char *path, unsigned char *rgb, cairo_t *cr, int w, int h) {
  PLINT prev, strm;
  plgstrm(&prev);
  plmkstrm(&strm);
  plsdev(dev);
  plspage(0.0, 0.0, w, h, 0, 0);
  if (cr) {
  } else if (rgb) {
    memset(rgb, 255, (size_t)w * (size_t)h * 3);
    plsmem(w, h, rgb);
  } else {
    plsfnam(path);
  }
  plscmap0n(4);
  plscol0(0, 255, 255, 255);
  plscol0(1, 0, 0, 0);
  plscol0(2, 0, 114, 178);
  plscol0(3, 204, 224, 242);
  plinit();
  if (cr)
    pl_cmd(PLESC_DEVINIT, cr);
  draw_page();
  plend1();
  plsstrm(prev);
}

static void test_memcairo_is_pngcairo(void) {
  enum { PW = 400, PH = 300 };
  char path[512];
  path_in(path, sizeof path, "pngcairo.png");
  static unsigned char mem[PW * PH * 3];
  page_with("pngcairo", path, NULL, NULL, PW, PH);
  page_with("memcairo", NULL, mem, NULL, PW, PH);
  /* extcairo (what plot.c draws its PNGs with) on an RGB24 surface painted white */
  cairo_surface_t *surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, PW, PH);
  cairo_t *cr = cairo_create(surface);
  cairo_set_source_rgb(cr, 1.0, 1.0, 1.0);
  cairo_paint(cr);
  page_with("extcairo", NULL, NULL, cr, PW, PH);
  cairo_surface_flush(surface);
  const unsigned char *ext = cairo_image_surface_get_data(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  long ext_differ = 0;
  for (int y = 0; y < PH; y++)
    for (int x = 0; x < PW; x++) {
      uint32_t p;
      memcpy(&p, ext + (size_t)y * (size_t)stride + 4 * (size_t)x, 4);
      const unsigned char *m = mem + 3 * ((size_t)y * PW + (size_t)x);
      ext_differ += m[0] != (unsigned char)(p >> 16) || m[1] != (unsigned char)(p >> 8) || m[2] != (unsigned char)p;
    }
  cairo_destroy(cr);
  cairo_surface_destroy(surface);
  png_image img;
  memset(&img, 0, sizeof img);
  img.version = PNG_IMAGE_VERSION;
  CHECK(png_image_begin_read_from_file(&img, path) != 0);
  img.format = PNG_FORMAT_RGBA;
  unsigned char *px = img.width == PW && img.height == PH ? malloc(PNG_IMAGE_SIZE(img)) : NULL;
  CHECK(px && png_image_finish_read(&img, NULL, px, 0, NULL) != 0);
  if (!px)
    return;
  long differ = 0, ink = 0;
  for (size_t i = 0; i < (size_t)PW * PH; i++) {
    differ += memcmp(px + 4 * i, mem + 3 * i, 3) != 0 || px[4 * i + 3] != 255;
    ink += mem[3 * i] < 128;
  }
  printf("memcairo vs pngcairo: %ld of %d pixels differ, %ld dark; extcairo vs memcairo: %ld differ\n", differ,
         PW * PH, ink, ext_differ);
  CHECK(ink > 1000); /* the page was drawn */
  CHECK(differ == 0 && ext_differ == 0);
  free(px);
  remove(path);
}

static void copy_file(const char *from, const char *dir, const char *name) {
  char to[1024];
  size_t len = 0;
  snprintf(to, sizeof to, "%s/%s", dir, name);
  char *s = slurp(from, &len);
  FILE *f = s ? fopen(to, "wb") : NULL;
  if (f) {
    fwrite(s, 1, len, f);
    fclose(f);
    printf("example: %s\n", to);
  }
  free(s);
}

/* A batch: the same files as plot_write (each PNG compressed on the batch's thread while the
 * next is drawn, the SVG between two PNGs written at once); a PNG that cannot be written is
 * named. */
static void test_batch(const PlotSpec *sp, const char *a_png, const char *a_svg) {
  char err[1024], png[512], svg[512], png2[512], bad[512];
  path_in(png, sizeof png, "batch.png");
  path_in(svg, sizeof svg, "batch.svg");
  path_in(png2, sizeof png2, "batch2.png");
  path_in(bad, sizeof bad, "no_such_dir/first.png");
  PlotBatch *batch = plot_batch_create();
  CHECK(batch != NULL);
  CHECK(plot_batch_write(batch, png, sp, err, sizeof err) == 0);
  CHECK(plot_batch_write(batch, svg, sp, err, sizeof err) == 0);
  CHECK(plot_batch_write(batch, png2, sp, err, sizeof err) == 0);
  CHECK(plot_batch_finish(batch, err, sizeof err) == 0);
  CHECK(same_bytes(a_png, png) && same_bytes(a_png, png2) && same_bytes(a_svg, svg));
  CHECK(plot_batch_finish(NULL, err, sizeof err) == 0);
  remove(png), remove(svg), remove(png2);

  batch = plot_batch_create();
  CHECK(plot_batch_write(batch, bad, sp, err, sizeof err) == PLOT_WRITE_FAILED && strstr(err, "no_such_dir/first.png"));
  CHECK(plot_batch_write(batch, "x.pdf", sp, err, sizeof err) == -1 && strstr(err, "unknown extension"));
  CHECK(plot_batch_finish(batch, err, sizeof err) == 0);
}

static void rm_tmpdir(void) {
  static const char *names[] = {"a.png", "b.png", "a.svg", "b.svg", "constant.png",
                                "zero.svg", "zero.PNG", "keep.png", "err.png", "loop.png"};
  char p[512];
  for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
    path_in(p, sizeof p, names[i]);
    remove(p);
  }
  rmdir(tmpdir);
}

#if defined(__SANITIZE_ADDRESS__)
/* LSan reads LSAN_OPTIONS at start-up only: set the suppressions and start again. A caller's
 * own suppressions= is left alone. */
static void use_lsan_suppressions(char **argv) {
  const char *cur = getenv("LSAN_OPTIONS");
  if (cur && strstr(cur, "suppressions="))
    return;
  static char opt[4096];
  snprintf(opt, sizeof opt, "%s%ssuppressions=%s/tests/lsan.supp", cur ? cur : "",
           cur && *cur ? ":" : "", CTBARIG_SOURCE_DIR);
  setenv("LSAN_OPTIONS", opt, 1);
  execv("/proc/self/exe", argv);
  perror("test_plot: execv /proc/self/exe (running without LSan suppressions)");
}
#endif

int main(int argc, char **argv) {
  (void)argc;
#if defined(__SANITIZE_ADDRESS__)
  use_lsan_suppressions(argv);
#else
  (void)argv;
#endif
  snprintf(tmpdir, sizeof tmpdir, "/tmp/ctbarig_plot_XXXXXX");
  if (!mkdtemp(tmpdir)) {
    perror("mkdtemp");
    return 1;
  }
  make_data();
  PlotSpec sp = example_spec();
  char a_png[512], b_png[512], a_svg[512], b_svg[512], err[256] = "";
  path_in(a_png, sizeof a_png, "a.png");
  path_in(b_png, sizeof b_png, "b.png");
  path_in(a_svg, sizeof a_svg, "a.svg");
  path_in(b_svg, sizeof b_svg, "b.svg");

  PLINT strm_before = -1, strm_after = -2;
  plgstrm(&strm_before);
  plot_prepare(sp.width, sp.height); /* the first plot waits for it */
  int rc = plot_write(a_png, &sp, err, sizeof err);
  CHECK(rc == 0);
  if (rc)
    fprintf(stderr, "plot_write: %s\n", err);
  CHECK(plot_write(a_svg, &sp, err, sizeof err) == 0);
  CHECK(plot_write(b_png, &sp, err, sizeof err) == 0);
  CHECK(plot_write(b_svg, &sp, err, sizeof err) == 0);
  plgstrm(&strm_after);
  CHECK(strm_before == strm_after);

  check_png(a_png);
  check_svg(a_svg);
  test_lower_exponent();
  test_plot_kpis();
  CHECK(same_bytes(a_png, b_png));
  CHECK(same_bytes(a_svg, b_svg));

  /* Many calls in one process (fresh stream each, nothing left behind). */
  char loop[512];
  path_in(loop, sizeof loop, "loop.png");
  for (int i = 0; i < 20; i++)
    CHECK(plot_write(loop, &sp, err, sizeof err) == 0);
  CHECK(same_bytes(loop, a_png));

  test_batch(&sp, a_png, a_svg);

  test_constant_and_plain();
  test_memcairo_is_pngcairo();
  test_errors();
  /* Still works after the errors. */
  CHECK(plot_write(b_png, &sp, err, sizeof err) == 0);
  CHECK(same_bytes(a_png, b_png));

  const char *keep = getenv("CTBARIG_PLOT_EXAMPLE");
  if (keep && *keep) {
    copy_file(a_png, keep, "plot_example.png");
    copy_file(a_svg, keep, "plot_example.svg");
  }
  rm_tmpdir();
  return check_report("test_plot");
}
