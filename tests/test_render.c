/* test_render.c: the frames of `ctbarig run --frames` (src/render/).
 *  - the scene (GL-free): the reference CTBA gives triangles, the grid lines, a twist range;
 *    its parts are closed surfaces wound consistently (every edge is run once each way, which
 *    is what lets gl.c cull back faces), the meshes are the range drawn from both sides;
 *  - a frame of the reference CTBA is not blank: many pixels differ from the background;
 *  - the same state gives the same pixels, in one context and in a fresh one;
 *  - a known point lands where its projection says: the left wheel's rim face, projected with
 *    the frame's own camera matrices, has the rim's colour (amber: red > green > blue) there;
 *  - a golden image: a 320 x 180 frame of the design pose against tests/data/render/, within a
 *    tolerance (Mesa versions may move an edge pixel; a changed model, camera or colour fails);
 *  - the CLI: --frames writes DIR/frames/frame_000001.png ... (one per quasi-static point), the
 *    same run gives the same bytes (also with LP_NUM_THREADS=1: llvmpipe's thread count does
 *    not change a pixel), no --frames writes no frames; a bad render key is FILE:LINE:COL;
 *    frames/contact_sheet.png (its size from the tiling, not blank); --video without ffmpeg on
 *    PATH warns and still succeeds;
 *  - the text (FreeType, DejaVu Sans): °, ± and − draw ink (a space none), the minus is wider
 *    than the hyphen; a font file that cannot be opened fails --frames with its name;
 *  - the contact sheet: every tile has exactly its frame's shrunk pixels (no label on it), its
 *    label in a strip of its own under it with dark text; the twist legend has the same pixels
 *    in every frame of a run (one colour range for the run); the range is the 1-2-5 step over
 *    the largest twist extent (a node turned 4 deg: extent 4 (n-1)/n deg);
 *  - --video: an H.264 MP4 that ffprobe reads, 1280 x 720, one frame per frame PNG;
 *  - the PNG writer thread: its files have the bytes of a direct write; an image it cannot
 *    write fails the next put and the wait with the file and the reason, and nothing more is
 *    queued; a run whose frames fill the disk (a small tmpfs, as root) fails with the frame's
 *    file and "No space left on device";
 *  - the render stack is loaded for --frames only: the executable does not need OSMesa or
 *    assimp (readelf -d), and a renderer module that cannot be loaded fails the run with its
 *    path and the reason, before anything is simulated. */
#include <errno.h>
#include <png.h>
#include <stdlib.h>
#include <sys/mount.h>
#include <sys/stat.h>
#include <unistd.h>

#include "check.h"
#include "render/font.h"
#include "render/png.h"
#include "render/sheet.h"
#include "files.h"
#include "render/render.h"
#include "render/scene.h"
#include "rig_run.h"

#define RIG CTBARIG_SOURCE_DIR "/rigs/ctba_opposite_wheel_travel.yaml"

static Pose *design(const Model *m) {
  Pose *p = malloc((size_t)m->nbody * sizeof *p);
  for (int i = 0; i < m->nbody; i++) p[i] = m->body[i].pose0;
  return p;
}

typedef struct {
  long a[3], b[3]; /* the edge's ends in um, a < b */
  int dir;         /* +1 when the triangle runs a -> b, -1 when b -> a */
} Edge;

static int edge_order(const void *x, const void *y) {
  const Edge *e = x, *f = y;
  for (int k = 0; k < 3; k++)
    if (e->a[k] != f->a[k]) return e->a[k] < f->a[k] ? -1 : 1;
  for (int k = 0; k < 3; k++)
    if (e->b[k] != f->b[k]) return e->b[k] < f->b[k] ? -1 : 1;
  return 0;
}

static int point_less(const long p[3], const long q[3]) {
  for (int k = 0; k < 3; k++)
    if (p[k] != q[k]) return p[k] < q[k];
  return 0;
}

/* Edges of the triangles [lo, hi) (vertex indices) that are not run exactly as often one way
 * as the other: 0 for closed surfaces with a consistent winding. */
static long unbalanced_edges(const Scene *s, int lo, int hi) {
  Edge *e = malloc((size_t)(hi - lo) * sizeof *e);
  long n = 0, bad = 0;
  for (int t = lo; t + 2 < hi; t += 3)
    for (int j = 0; j < 3; j++) {
      long p[3], q[3];
      for (int k = 0; k < 3; k++) {
        p[k] = lrint(1e6 * s->tri[t + j].p[k]);
        q[k] = lrint(1e6 * s->tri[t + (j + 1) % 3].p[k]);
      }
      if (!point_less(p, q) && !point_less(q, p)) continue; /* a degenerate edge */
      const int fwd = point_less(p, q);
      memcpy(e[n].a, fwd ? p : q, sizeof p), memcpy(e[n].b, fwd ? q : p, sizeof q);
      e[n++].dir = fwd ? 1 : -1;
    }
  qsort(e, (size_t)n, sizeof *e, edge_order);
  for (long i = 0; i < n;) {
    long j = i, sum = 0;
    for (; j < n && edge_order(&e[i], &e[j]) == 0; j++) sum += e[j].dir;
    bad += sum != 0;
    i = j;
  }
  free(e);
  return bad;
}

static void test_scene(const Model *m) {
  Scene s;
  Pose *p = design(m);
  scene_init(&s);
  CHECK(scene_build(m, p, 1.0, &s) == 0);
  CHECK(s.ntri > 3000 && s.ntri % 3 == 0);
  CHECK(s.has_twist);
  CHECK_NEAR(s.twist_range * 180 / M_PI, 0.1, 1e-12); /* no twist at the design pose: the floor */
  /* the box holds both tyres (track 1500 mm, 630 mm tyres) */
  CHECK(s.lo[1] < -0.8 && s.hi[1] > 0.8 && s.hi[2] - s.lo[2] > 0.6);
  SceneGround g;
  scene_ground_for(m, &s, &g);
  CHECK_NEAR(g.z, -0.315, 1e-9);
  scene_add_ground(&s, &g);
  CHECK(s.nline > 20);
  CHECK(s.mesh_lo == s.mesh_hi); /* no meshes */
  const long open = unbalanced_edges(&s, 0, s.ntri);
  printf("scene: %d triangles, %ld edges not closed\n", s.ntri / 3, open);
  CHECK(open == 0);
  scene_free(&s);
  free(p);
}

static long differing(const unsigned char *px, int n, const double bg[3]) {
  long count = 0;
  for (int i = 0; i < n; i++) {
    int d = 0;
    for (int k = 0; k < 3; k++) d += abs(px[4 * i + k] - (int)(255 * bg[k] + 0.5));
    count += d > 30;
  }
  return count;
}

static void test_frames(const Model *m) {
  char err[512] = "";
  Renderer *r = render_create(m, NULL, err, sizeof err);
  if (!r) fprintf(stderr, "render_create: %s\n", err);
  CHECK(r != NULL);
  if (!r) return;
  const int w = m->render.width, h = m->render.height, n = w * h;
  CHECK(w == 1280 && h == 720);
  Pose *p = design(m);
  const unsigned char *px;
  CHECK(render_image(r, p, 0.0, NULL, &px, err, sizeof err) == 0);
  unsigned char *first = malloc((size_t)n * 4);
  memcpy(first, px, (size_t)n * 4);
  const long busy = differing(first, n, m->render.background);
  printf("frame: %ld of %d pixels differ from the background\n", busy, n);
  CHECK(busy > n / 20);

  CHECK(render_image(r, p, 0.0, NULL, &px, err, sizeof err) == 0);
  CHECK(memcmp(first, px, (size_t)n * 4) == 0);
  Renderer *r2 = render_create(m, NULL, err, sizeof err);
  CHECK(r2 && render_image(r2, p, 0.0, NULL, &px, err, sizeof err) == 0);
  CHECK(r2 && memcmp(first, px, (size_t)n * 4) == 0);
  render_free(r2);

  /* the rim's outer face of the left wheel, where the camera says it is */
  double face[3], at[2];
  scene_wheel_face(m, p, 1.0, 0, face);
  CHECK(scene_project(render_camera(r), face, at) == 0);
  const int x = (int)at[0], y = (int)at[1];
  CHECK(x > 0 && x < w && y > 0 && y < h);
  if (x > 0 && x < w && y > 0 && y < h) {
    const unsigned char *c = first + ((size_t)(h - 1 - y) * (size_t)w + (size_t)x) * 4; /* bottom-up rows */
    float rim[3];
    scene_part_colour(PART_RIM, rim);
    printf("left rim face at (%d, %d): rgb %d %d %d (rim colour %.0f %.0f %.0f before shading)\n", x, y, c[0], c[1],
           c[2], 255 * rim[0], 255 * rim[1], 255 * rim[2]);
    CHECK(c[0] > c[1] + 30 && c[1] > c[2] + 30 && c[0] > 100);
    /* the same hue as the rim: the channels' ratios within 15 % */
    CHECK_NEAR((double)c[1] / c[0], rim[1] / rim[0], 0.15);
  }
  free(first);
  free(p);
  render_free(r);
}

/* --- the golden image ------------------------------------------------------------------ */

/* Regenerate after an intended change of the picture (and look at it first):
 *   CTBARIG_REGEN_GOLDEN=1 build/test_render   (from the source tree)
 * writes the frame to GOLDEN instead of comparing with it. */
#define GOLDEN "tests/data/render/golden_ctba_320x180.png"
#define GOLDEN_MEAN 0.5   /* mean |difference| per channel, 0..255 */
#define GOLDEN_OFF 40     /* a pixel is off when a channel differs by more than this ... */
#define GOLDEN_FRAC 0.002 /* ... and at most this fraction of the pixels may be off */

static void test_golden(Model *m) {
  const ModelRender saved = m->render;
  m->render.width = 320, m->render.height = 180;
  char err[512] = "";
  Renderer *r = render_create(m, NULL, err, sizeof err);
  Pose *p = design(m);
  const unsigned char *px = NULL;
  CHECK(r && render_image(r, p, 0.0, NULL, &px, err, sizeof err) == 0);
  const int n = 320 * 180;
  if (px && getenv("CTBARIG_REGEN_GOLDEN")) {
    CHECK(render_png_write(GOLDEN, px, 320, 180, 9, err, sizeof err) == 0);
    printf("golden image written to %s\n", GOLDEN);
  }
  unsigned char *gold = NULL;
  int w = 0, h = 0;
  const int read = px && render_png_read(GOLDEN, &gold, &w, &h, err, sizeof err) == 0;
  if (!read) fprintf(stderr, "golden: %s\n", err);
  CHECK(read && w == 320 && h == 180);
  if (read && w == 320 && h == 180) {
    double sum = 0;
    long off = 0;
    for (int i = 0; i < n; i++) {
      int worst = 0;
      for (int k = 0; k < 3; k++) {
        const int d = abs(px[4 * i + k] - gold[4 * i + k]);
        sum += d;
        if (d > worst) worst = d;
      }
      off += worst > GOLDEN_OFF;
    }
    const double mean = sum / (3.0 * n);
    printf("golden: mean |difference| %.4f, %ld of %d pixels off by more than %d\n", mean, off, n, GOLDEN_OFF);
    CHECK(mean < GOLDEN_MEAN);
    CHECK(off <= (long)(GOLDEN_FRAC * n));
  }
  free(gold);
  free(p);
  render_free(r);
  m->render = saved;
}

/* --- the command line ------------------------------------------------------------------- */

static char tmpdir[256];

static int run(const char *env, const char *out, const char *extra) {
  char cmd[2048];
  snprintf(cmd, sizeof cmd, "%s %s run %s --quiet --no-compare --set test.points=4 --out %s/%s %s >%s/log 2>&1", env,
           CTBARIG_BINARY, RIG, tmpdir, out, extra, tmpdir);
  const int st = system(cmd);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static int exists(const char *dir, const char *file) {
  char path[600];
  struct stat st;
  snprintf(path, sizeof path, "%s/%s", dir, file);
  return stat(path, &st) == 0;
}

/* 1 when both files exist and have the same bytes. */
static int same_file(const char *a, const char *b) {
  FILE *fa = fopen(a, "rb"), *fb = fopen(b, "rb");
  int same = fa && fb;
  while (same) {
    const int ca = fgetc(fa), cb = fgetc(fb);
    if (ca != cb) same = 0;
    if (ca == EOF) break;
  }
  if (fa) fclose(fa);
  if (fb) fclose(fb);
  return same;
}

static void check_png_size(const char *path, int w, int h) {
  png_image img;
  memset(&img, 0, sizeof img);
  img.version = PNG_IMAGE_VERSION;
  CHECK(png_image_begin_read_from_file(&img, path) != 0);
  CHECK(img.width == (png_uint_32)w && img.height == (png_uint_32)h);
  png_image_free(&img);
}

/* DIR/frames/contact_sheet.png: k tiles of frames w x h, and not blank. */
static void check_sheet(const char *out, int k, int w, int h) {
  char path[600], err[512];
  int sw, sh, gw = 0, gh = 0;
  unsigned char *px = NULL;
  snprintf(path, sizeof path, "%s/%s/frames/contact_sheet.png", tmpdir, out);
  sheet_size(k, w, h, &sw, &sh);
  CHECK(sw == (k < 3 ? k : 3) * (w / 3) + 4 * ((k < 3 ? k : 3) + 1));
  const int read = render_png_read(path, &px, &gw, &gh, err, sizeof err) == 0;
  if (!read) fprintf(stderr, "%s\n", err);
  CHECK(read && gw == sw && gh == sh);
  if (read) {
    static const double white[3] = {1, 1, 1};
    const long busy = differing(px, gw * gh, white);
    printf("contact sheet %s: %d x %d px, %ld pixels differ from the background\n", out, gw, gh, busy);
    CHECK(busy > (long)gw * gh / 20);
  }
  free(px);
}

/* The key frames: first, last, the extremes, then the middles of the widest gaps. */
static void test_pick(void) {
  const double v[11] = {0, 1, 2, 5, 2, 0, -2, -7, -2, 0, NAN};
  int pick[SHEET_FRAMES];
  CHECK(sheet_pick(v, 11, 6, pick) == 6);
  static const int want[6] = {0, 1, 3, 5, 7, 10}; /* 0, 10, max 3, min 7; gap 3..7 -> 5; then 0..3 (first) -> 1 */
  for (int i = 0; i < 6; i++) CHECK(pick[i] == want[i]);
  CHECK(sheet_pick(v, 2, 6, pick) == 2 && pick[0] == 0 && pick[1] == 1);
  CHECK(sheet_pick(NULL, 1, 6, pick) == 1 && pick[0] == 0);
}

/* --- text ------------------------------------------------------------------------------- */

/* Pixels of a 200 x 60 white image that text drawn at 20 px changes. */
static long inked(const char *text) {
  unsigned char *px = malloc(200 * 60 * 4);
  memset(px, 255, 200 * 60 * 4);
  FontImage img = {px, 200, 60, 0};
  static const unsigned char black[3] = {0, 0, 0};
  font_draw(&img, 10, 10, 20, text, black);
  long n = 0;
  for (int i = 0; i < 200 * 60; i++) n += px[4 * i] != 255;
  free(px);
  return n;
}

/* FreeType and DejaVu Sans: °, ± and − (U+2212) are drawn (a space draws nothing; the minus is
 * longer than the hyphen), widths add up, the line box is taller than the size. */
static void test_font(void) {
  char err[512] = "";
  CHECK(font_init(err, sizeof err) == 0);
  if (err[0]) fprintf(stderr, "font_init: %s\n", err);
  const long space = inked(" "), deg = inked("\u00b0"), pm = inked("\u00b1"), minus = inked("\u2212"),
             hyphen = inked("-"), missing = inked("\u4e00"); /* a CJK ideograph: not in DejaVu Sans */
  printf("text at 20 px: ' ' %ld, degree %ld, plus-minus %ld, minus %ld, hyphen %ld, CJK (missing) %ld pixels\n",
         space, deg, pm, minus, hyphen, missing);
  CHECK(space == 0);
  CHECK(deg > 10 && pm > deg && minus > hyphen);
  CHECK(font_width("\u2212", 20) > font_width("-", 20)); /* the minus is as wide as a digit, the hyphen is not */
  CHECK(font_width("10\u00b0", 20) == font_width("1", 20) + font_width("0", 20) + font_width("\u00b0", 20));
  CHECK(font_line(20) > 20 && font_line(20) < 30);
}

/* --- the contact sheet and the fixed twist colours ------------------------------------- */

/* The tile of frame (w x h, bottom-up) as sheet.c shrinks it: each tile pixel the mean of
 * the frame pixels it covers (rounded). 1 when tile i of the sheet has exactly those pixels. */
static int tile_is_frame(const unsigned char *sheet, int sw, int sh, int i, const unsigned char *frame, int w, int h) {
  const int tw = w / SHEET_SHRINK, th = h / SHEET_SHRINK;
  int x0, y0;
  sheet_tile_origin(i, w, h, &x0, &y0);
  for (int ty = 0; ty < th; ty++)
    for (int tx = 0; tx < tw; tx++) {
      unsigned sum[3] = {0, 0, 0}, n = 0;
      for (int y = ty * h / th; y < (ty + 1) * h / th; y++)
        for (int x = tx * w / tw; x < (tx + 1) * w / tw; x++, n++)
          for (int k = 0; k < 3; k++) sum[k] += frame[((size_t)(h - 1 - y) * w + x) * 4 + k];
      const unsigned char *p = sheet + ((size_t)(sh - 1 - (y0 + ty)) * sw + (x0 + tx)) * 4;
      for (int k = 0; k < 3; k++)
        if (p[k] != (sum[k] + n / 2) / n) return 0;
    }
  return 1;
}

/* Run "a" (4 points: 0, +43.3, -43.3, 0 mm): every tile of the contact sheet is its frame,
 * shrunk, untouched by any label (a label strip of its own under each tile, inside the sheet,
 * holding dark text, above the next row); and the twist legend (bar and range labels) has the
 * same pixels in every frame: one colour range for the whole run, which reaches +-43 mm of
 * opposite travel (5 deg of twist: the range is 5 deg or 10 deg, not the 0.1 deg floor of the
 * design pose), so the frames' beam colours can be compared. */
static void check_sheet_tiles_and_legend(void) {
  char path[700], err[512];
  unsigned char *sheet = NULL, *frame[4] = {NULL, NULL, NULL, NULL};
  int sw = 0, sh = 0, w = 0, h = 0, ok = 1;
  snprintf(path, sizeof path, "%s/a/frames/contact_sheet.png", tmpdir);
  ok &= render_png_read(path, &sheet, &sw, &sh, err, sizeof err) == 0;
  for (int i = 0; i < 4 && ok; i++) {
    snprintf(path, sizeof path, "%s/a/frames/frame_%06d.png", tmpdir, i + 1);
    ok &= render_png_read(path, &frame[i], &w, &h, err, sizeof err) == 0;
  }
  if (!ok) fprintf(stderr, "%s\n", err);
  CHECK(ok && w == 1280 && h == 720);
  if (ok && w == 1280 && h == 720) {
    const int th = h / SHEET_SHRINK, strip = sheet_strip_height(th);
    for (int i = 0; i < 4; i++) {
      int x0, y0;
      sheet_tile_origin(i, w, h, &x0, &y0);
      CHECK(tile_is_frame(sheet, sw, sh, i, frame[i], w, h));
      CHECK(y0 + th + strip <= sh);
      if (i + SHEET_COLUMNS < 4) {
        int nx, ny;
        sheet_tile_origin(i + SHEET_COLUMNS, w, h, &nx, &ny);
        CHECK(ny >= y0 + th + strip);
      }
      long dark = 0;
      for (int y = y0 + th; y < y0 + th + strip; y++)
        for (int x = x0; x < x0 + w / SHEET_SHRINK; x++) dark += sheet[((size_t)(sh - 1 - y) * sw + x) * 4] < 100;
      printf("contact sheet tile %d: the frame's pixels, %ld dark label pixels in the strip under it\n", i + 1, dark);
      CHECK(dark > 200);
    }
    /* the legend: the top right 260 x 260 px (title, colour bar and its labels) */
    long differ = 0;
    for (int i = 1; i < 4; i++)
      for (int y = 0; y < 260; y++)
        for (int x = w - 260; x < w; x++)
          differ += memcmp(frame[0] + ((size_t)(h - 1 - y) * w + x) * 4, frame[i] + ((size_t)(h - 1 - y) * w + x) * 4, 3) != 0;
    printf("twist legend: %ld pixels differ between frame 1 (design pose) and frames 2-4\n", differ);
    CHECK(differ == 0);
  }
  free(sheet);
  for (int i = 0; i < 4; i++) free(frame[i]);
}

/* The colour range: the 1-2-5 step at or above the extent, never below 0.1 deg; a run's range
 * is that of the largest extent it reached, fixed before its first frame is drawn. */
static void test_twist_scale(const Model *m) {
  const double deg = M_PI / 180;
  CHECK_NEAR(scene_twist_scale(0.0) / deg, 0.1, 1e-12);
  CHECK_NEAR(scene_twist_scale(3.8 * deg) / deg, 5.0, 1e-12);
  CHECK_NEAR(scene_twist_scale(5.2 * deg) / deg, 10.0, 1e-12);
  Pose *p = design(m);
  CHECK(scene_twist_extent(m, p) < 1e-12);
  /* one end node of the first beam turned 4 deg about the beam's axis: the mean moves by
   * 4/(n) deg, the extent is 4 (n - 1)/n deg */
  const ModelBeam *b = &m->beam[0];
  const int nn = b->elements + 1, end = b->first_body + b->elements;
  double ax[3], dq[4], rv[3];
  q_axis(ax, b->frame.q, 0);
  v3_scale(rv, ax, 4 * deg);
  q_from_rotvec(dq, rv);
  q_mul(p[end].q, dq, m->body[end].pose0.q);
  CHECK_NEAR(scene_twist_extent(m, p) / deg, 4.0 * (nn - 1) / nn, 1e-9);
  char err[512];
  Renderer *r = render_create(m, NULL, err, sizeof err);
  CHECK(r && render_twist_range(r) == 0.0);
  if (r) {
    const unsigned char *px;
    render_fix_twist_range(r, 10 * deg);
    CHECK(render_image(r, p, 0.0, NULL, &px, err, sizeof err) == 0);
    CHECK_NEAR(render_twist_range(r) / deg, 10.0, 1e-12);
  }
  render_free(r);
  free(p);
}

/* --video: without ffmpeg on PATH a warning (stderr and run.log), the frames and exit 0; with
 * ffmpeg (only if this machine has it) frames/video.mp4. */
static void test_video(void) {
  char dir[300], path[700];
  CHECK(run("PATH=/nonexistent", "v", "--video") == 0);
  snprintf(dir, sizeof dir, "%s/v/frames", tmpdir);
  CHECK(exists(dir, "frame_000004.png") && exists(dir, "contact_sheet.png") && !exists(dir, "video.mp4"));
  snprintf(path, sizeof path, "%s/log", tmpdir);
  char *log = read_file(path);
  CHECK(log && strstr(log, "warning: no video: ffmpeg is not on PATH"));
  free(log);
  snprintf(path, sizeof path, "%s/v/run.log", tmpdir);
  log = read_file(path);
  CHECK(log && strstr(log, "warning: no video: ffmpeg is not on PATH"));
  free(log);
  /* ffmpeg is in the package list (tools/lib.sh): the video is an H.264 MP4 that ffprobe reads,
   * one video frame per frame PNG (4), at the frames' size */
  CHECK(system("command -v ffmpeg >/dev/null 2>&1 && command -v ffprobe >/dev/null 2>&1") == 0);
  CHECK(run("", "w", "--video") == 0);
  snprintf(dir, sizeof dir, "%s/w/frames", tmpdir);
  CHECK(exists(dir, "video.mp4"));
  char cmd[1200];
  snprintf(cmd, sizeof cmd,
           "ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=codec_name,width,height,nb_read_frames "
           "-of csv=p=0 %s/video.mp4 >%s/probe 2>&1", dir, tmpdir);
  CHECK(system(cmd) == 0);
  snprintf(path, sizeof path, "%s/probe", tmpdir);
  log = read_file(path);
  printf("ffprobe video.mp4: %s", log ? log : "(nothing)\n");
  CHECK(log && strncmp(log, "h264,1280,720,4", 15) == 0);
  free(log);
}

static void test_cli(void) {
  char dir[300], a[700], b[700];
  CHECK(run("", "a", "--frames") == 0);
  CHECK(run("LP_NUM_THREADS=1", "b", "--frames") == 0);
  CHECK(run("", "c", "") == 0);
  snprintf(dir, sizeof dir, "%s/a/frames", tmpdir);
  CHECK(exists(dir, "frame_000001.png") && exists(dir, "frame_000004.png") && !exists(dir, "frame_000005.png"));
  for (int i = 1; i <= 4; i++) {
    snprintf(a, sizeof a, "%s/a/frames/frame_%06d.png", tmpdir, i);
    snprintf(b, sizeof b, "%s/b/frames/frame_%06d.png", tmpdir, i);
    CHECK(same_file(a, b));
  }
  check_png_size(a, 1280, 720);
  snprintf(dir, sizeof dir, "%s/c", tmpdir);
  CHECK(exists(dir, "summary.json") && !exists(dir, "frames"));
  snprintf(a, sizeof a, "%s/a/run.log", tmpdir);
  char *log = read_file(a);
  CHECK(log && strstr(log, "frames: 4 written"));
  free(log);
  /* a smaller frame from the rig's render block, through --set */
  CHECK(run("", "d", "--frames --set 'render={width: 320, height: 200, camera: top}'") == 0);
  snprintf(a, sizeof a, "%s/d/frames/frame_000002.png", tmpdir);
  check_png_size(a, 320, 200);
  check_sheet("a", 4, 1280, 720);
  check_sheet("d", 4, 320, 200);
  check_sheet_tiles_and_legend();
  /* a font that cannot be opened fails the run with its file and the reason */
  CHECK(run("CTBARIG_FONT=/nonexistent.ttf", "f", "--frames") != 0);
  snprintf(a, sizeof a, "%s/log", tmpdir);
  log = read_file(a);
  CHECK(log && strstr(log, "/nonexistent.ttf: FreeType cannot open the font"));
  free(log);
  test_video();
}

/* A 64 x 48 test image, RGBA bottom-up. */
static unsigned char *test_image(int seed) {
  unsigned char *px = malloc(64 * 48 * 4);
  for (int i = 0; i < 64 * 48; i++)
    for (int k = 0; k < 4; k++) px[4 * i + k] = (unsigned char)(i * (k + 1) + seed * 7);
  return px;
}

static void test_writer(void) {
  char err[512] = "", direct[400], queued[400], bad[400], after[400];
  snprintf(direct, sizeof direct, "%s/direct.png", tmpdir);
  snprintf(queued, sizeof queued, "%s/queued.png", tmpdir);
  snprintf(bad, sizeof bad, "%s/no_such_dir/bad.png", tmpdir);
  snprintf(after, sizeof after, "%s/after.png", tmpdir);
  unsigned char *a = test_image(1), *b = test_image(2);
  PngWriter *w = render_png_writer_create(err, sizeof err);
  CHECK(w != NULL);
  if (!w) return;
  const PngPixels img = {a, 64, 48, 4, 1}, img2 = {b, 64, 48, 4, 1};
  CHECK(render_png_write(direct, a, 64, 48, 2, err, sizeof err) == 0);
  CHECK(render_png_writer_put(w, queued, &img, 2, err, sizeof err) == 0);
  memset(a, 0, 64 * 48 * 4); /* the writer has its own copy */
  CHECK(render_png_writer_wait(w, err, sizeof err) == 0);
  CHECK(same_file(direct, queued));
  CHECK(render_png_writer_put(w, bad, &img2, 2, err, sizeof err) == 0); /* fails on the thread ... */
  CHECK(render_png_writer_wait(w, err, sizeof err) == -1);              /* ... and is reported */
  char want[600];
  snprintf(want, sizeof want, "cannot write %s: No such file or directory", bad);
  if (!strstr(err, want)) fprintf(stderr, "writer: got '%s', want '%s'\n", err, want);
  CHECK(strstr(err, want) != NULL);
  err[0] = '\0';
  CHECK(render_png_writer_put(w, after, &img2, 2, err, sizeof err) == -1 && strstr(err, want));
  CHECK(render_png_writer_wait(w, err, sizeof err) == -1);
  render_png_writer_free(w);
  CHECK(!exists(tmpdir, "after.png"));
  free(a), free(b);
}

/* Frames onto a full disk: the writer thread's ENOSPC fails the run, naming the frame (250 kB:
 * the run's small files and two of its 1280 x 720 frames, about 95 kB each, fit; not four). */
static void test_frames_full_disk(void) {
  char dir[400], path[500];
  snprintf(dir, sizeof dir, "%s/small", tmpdir);
  CHECK(mkdir(dir, 0777) == 0);
  if (geteuid() != 0 || mount("tmpfs", dir, "tmpfs", 0, "size=250k") != 0) {
    printf("frames on a full disk: skipped (needs root to mount a small tmpfs: %s)\n", strerror(errno));
    return;
  }
  CHECK(run("", "small/run", "--frames --set 'outputs={plots: []}'") == 3);
  snprintf(path, sizeof path, "%s/log", tmpdir);
  char *log = read_file(path), want[600];
  snprintf(want, sizeof want, "run failed: cannot write %s/run.partial/frames/frame_0000", dir);
  const int says = log && strstr(log, want) && strstr(log, ".png: No space left on device");
  if (!says) fprintf(stderr, "frames on a full disk: got '%s', want '%s...png: No space left on device'\n", log, want);
  else printf("frames on a full disk: %s", strstr(log, "run failed"));
  CHECK(says);
  free(log);
  umount(dir);
}

/* readelf -d: no libOSMesa, no libassimp among the executable's NEEDED libraries. */
static void test_needed(void) {
  char cmd[1200], path[400];
  snprintf(path, sizeof path, "%s/needed", tmpdir);
  snprintf(cmd, sizeof cmd, "readelf -d %s > %s 2>&1", CTBARIG_BINARY, path);
  CHECK(system(cmd) == 0);
  char *text = read_file(path);
  CHECK(text && strstr(text, "(NEEDED)") && strstr(text, "[libc.so.6]")); /* readelf read it */
  CHECK(text && !strstr(text, "libOSMesa") && !strstr(text, "libassimp") && !strstr(text, "libLLVM"));
  free(text);
}

static void test_module_missing(void) {
  char path[400];
  CHECK(run("CTBARIG_GL_MODULE=/nonexistent/ctbarig_gl.so", "nomodule", "--frames") == 3);
  snprintf(path, sizeof path, "%s/log", tmpdir);
  char *log = read_file(path);
  CHECK(log && strstr(log, "run failed: --frames needs the renderer module, which cannot be loaded: "
                           "/nonexistent/ctbarig_gl.so: cannot open shared object file"));
  free(log);
  snprintf(path, sizeof path, "%s/nomodule/summary.json", tmpdir);
  char *summary = read_file(path);
  CHECK(summary && strstr(summary, "\"status\": \"failed\"") && strstr(summary, "\"steps\": 0,"));
  free(summary);
}

static void test_errors(void) {
  char *rig = read_file(CTBARIG_SOURCE_DIR "/rigs/cantilever_table1.yaml");
  CHECK(rig != NULL);
  if (!rig) return;
  static const struct { const char *block, *want; } cases[] = {
      {"render:\n  width: 640\n  camra: top\n", "x.yaml:%d:3: unknown key 'camra' in render (did you mean 'camera'?)"},
      {"render:\n  camera: front\n", "x.yaml:%d:11: 'front' is not a valid camera"},
      {"render:\n  camera: {eye: [0, 0, 1000], target: [0, 0, 1000]}\n", "x.yaml:%d:"},
      {"render:\n  width: 10\n", "x.yaml:%d:10: frames are 64..4096"},
      {"render:\n  background: [0, 0, 300]\n", "x.yaml:%d:15: background is [R, G, B]"},
  };
  int lines = 1;
  for (const char *c = rig; *c; c++) lines += *c == '\n';
  if (rig[strlen(rig) - 1] == '\n') lines--;
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    const size_t n = strlen(rig) + strlen(cases[i].block) + 2;
    char *text = malloc(n), want[256];
    snprintf(text, n, "%s%s%s", rig, rig[strlen(rig) - 1] == '\n' ? "" : "\n", cases[i].block);
    SpecError err;
    Spec *spec = spec_load_string("x.yaml", text, &err);
    Model *m = spec ? model_compile(spec, &err) : NULL;
    CHECK(spec && !m);
    const int line = lines + 1 + (strstr(cases[i].block, "width: 640") ? 2 : 1);
    snprintf(want, sizeof want, cases[i].want, i == 3 ? lines + 2 : line);
    if (!m && !strstr(err.msg, want)) fprintf(stderr, "got '%s', want '%s'\n", err.msg, want);
    CHECK(!m && strstr(err.msg, want));
    model_free(m);
    spec_free(spec);
    free(text);
  }
  free(rig);
}

/* Meshes from assets/ (assimp): a brake drum OBJ on each knuckle adds its 128 triangles per
 * wheel to the scene, moving with the knuckle; a missing mesh is an error at its line. */
static void test_meshes(void) {
  char rig[400], missing[400];
  snprintf(rig, sizeof rig, "%s/meshes.yaml", tmpdir);
  snprintf(missing, sizeof missing, "%s/missing.yaml", tmpdir);
  const char *head = "rig: m\nmodel: !include " CTBARIG_SOURCE_DIR "/rigs/ctba_reference.yaml\n"
                     "test: {type: wheel_travel, travel: opposite, amplitude: 10, points: 3, period: 0.1, step: 0.002,\n"
                     "       settle: {velocity: 1, angular_velocity: 1, max_time: 1.0}}\n";
  char text[2000];
  snprintf(text, sizeof text, "%srender:\n  meshes:\n    - {part: axle.knuckle_L, file: %s/assets/meshes/brake_drum.obj, offset: [0, -40, 0]}\n"
           "    - {part: axle.knuckle_R, file: %s/assets/meshes/brake_drum.obj, offset: [0, 40, 0], colour: [90, 90, 90]}\n",
           head, CTBARIG_SOURCE_DIR, CTBARIG_SOURCE_DIR);
  write_file(rig, text);
  snprintf(text, sizeof text, "%srender:\n  meshes:\n    - {part: axle.knuckle_L, file: no_such_drum.obj}\n", head);
  write_file(missing, text);
  Model *with = rig_compile(rig, NULL, 0), *without = rig_compile(RIG, NULL, 0);
  CHECK(with && without && with->render.nmesh == 2 && with->render.mesh[0].ntri == 128);
  if (with && without) {
    Scene a, b;
    scene_init(&a), scene_init(&b);
    Pose *pa = design(with), *pb = design(without);
    CHECK(scene_build(with, pa, 1.0, &a) == 0 && scene_build(without, pb, 1.0, &b) == 0);
    printf("meshes: %d triangles with two brake drums, %d without\n", a.ntri / 3, b.ntri / 3);
    CHECK(a.ntri - b.ntri == 3 * 256);
    CHECK(a.mesh_hi - a.mesh_lo == 3 * 256); /* the drums: both sides drawn */
    CHECK(unbalanced_edges(&a, 0, a.mesh_lo) == 0 && unbalanced_edges(&a, a.mesh_hi, a.ntri) == 0);
    free(pa), free(pb);
    scene_free(&a), scene_free(&b);
  }
  model_free(with), model_free(without);
  char cmd[1200], errpath[400];
  snprintf(errpath, sizeof errpath, "%s/missing.err", tmpdir);
  snprintf(cmd, sizeof cmd, "%s run %s --frames --out %s/missing_out 2> %s", CTBARIG_BINARY, missing, tmpdir, errpath);
  const int status = system(cmd);
  char *err = read_file(errpath), want[600];
  snprintf(want, sizeof want, "missing.yaml:7:36: cannot read mesh '%s/no_such_drum.obj'", tmpdir);
  if (!err || !strstr(err, want)) fprintf(stderr, "missing mesh: got '%s', want '%s'\n", err ? err : "", want);
  CHECK(WIFEXITED(status) && WEXITSTATUS(status) == 2 && err && strstr(err, want));
  CHECK(!exists(tmpdir, "missing_out"));
  free(err);
}

int main(void) {
  snprintf(tmpdir, sizeof tmpdir, "/tmp/ctbarig_test_render_XXXXXX");
  CHECK(mkdtemp(tmpdir) != NULL);
  Model *m = rig_compile(RIG, NULL, 0);
  CHECK(m != NULL);
  if (m) {
    test_scene(m);
    test_frames(m);
    test_golden(m);
    test_twist_scale(m);
  }
  model_free(m);
  test_font();
  test_pick();
  test_writer();
  test_frames_full_disk();
  test_needed();
  test_module_missing();
  test_cli();
  test_errors();
  test_meshes();
  char cmd[300];
  snprintf(cmd, sizeof cmd, "rm -rf %s", tmpdir);
  if (system(cmd) != 0) fprintf(stderr, "could not remove %s\n", tmpdir);
  printf("%d checks, %d failures\n", check_count, check_failures);
  return check_failures != 0;
}
