/* render.c: the frame driver. During the run each due frame is only recorded (render_frame:
 * the bodies' poses, the caption's text, the contact sheet's label); render_flush draws them
 * all afterwards, so the beam twist colours of every frame share one range, the largest the
 * run reached (a first pass over the recorded states: the colour of a twist is the same in
 * every frame). Per frame: the scene at the recorded poses (scene.c), drawn by gl.c, then the
 * overlay on the CPU with FreeType (font.c): a caption (rig, simulated time, the test's input,
 * the rig's main channels: the x and first y of its first plot, e.g. roll angle and roll
 * torque), the twist legend and the triad's axis letters; then the PNG, handed to png.c's
 * writer thread, which compresses frame k while frame k+1 is drawn (the bytes are those of a
 * direct write). At the end (render_finish) the contact sheet of a few key frames (sheet.c). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "render/font.h"
#include "render/gl.h"
#include "render/png.h"
#include "render/render.h"
#include "render/sheet.h"

/* A frame recorded during the run, drawn by render_flush. */
typedef struct {
  double t, input, value; /* s; the test's input and the main channel in SI (NaN if none) */
  char line[400];         /* the caption's second line */
  char label[200];        /* the contact sheet's label */
} FrameRec;

struct Renderer {
  const Model *m;
  char dir[1024];
  GlContext *gl;
  PngWriter *writer; /* with a dir: the frames' PNGs */
  Scene scene;
  SceneGround ground;
  SceneCamera cam;
  int count, drawn;  /* frames recorded; frames drawn and queued to the writer */
  double next_t;     /* fps > 0: simulated time of the next frame */
  double seconds;
  double extent;     /* rad: the largest beam twist extent of the frames recorded */
  FrameRec *rec;     /* per frame recorded */
  Pose *pose;        /* count x nbody: the bodies' poses of each frame */
  int cap;
};

static double wall_clock(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static Pose *design_poses(const Model *m) {
  Pose *p = malloc((size_t)m->nbody * sizeof *p);
  for (int i = 0; p && i < m->nbody; i++) p[i] = m->body[i].pose0;
  return p;
}

/* The camera and the floor, from the scene at the design pose. */
static int frame_the_model(Renderer *r, char *err, size_t errlen) {
  Pose *p = design_poses(r->m);
  const int rc = !p || scene_build(r->m, p, 1.0, &r->scene);
  free(p);
  if (rc || !(r->scene.lo[0] <= r->scene.hi[0])) {
    snprintf(err, errlen, rc ? "out of memory for the scene" : "the model has nothing to draw");
    return -1;
  }
  scene_ground_for(r->m, &r->scene, &r->ground);
  double lo[3], hi[3];
  v3_copy(lo, r->scene.lo), v3_copy(hi, r->scene.hi);
  lo[2] = fmin(lo[2], r->ground.z);
  scene_camera(&r->m->render, lo, hi, &r->cam);
  return 0;
}

Renderer *render_create(const Model *m, const char *dir, char *err, size_t errlen) {
  Renderer *r = calloc(1, sizeof *r);
  if (!r) {
    snprintf(err, errlen, "out of memory");
    return NULL;
  }
  r->m = m;
  scene_init(&r->scene);
  if (dir) snprintf(r->dir, sizeof r->dir, "%s", dir);
  if (dir && mkdir(dir, 0777) != 0 && errno != EEXIST) {
    snprintf(err, errlen, "%.900s: cannot create: %s", dir, strerror(errno));
    render_free(r);
    return NULL;
  }
  if (font_init(err, errlen) || frame_the_model(r, err, errlen) ||
      !(r->gl = gl_context_create(m->render.width, m->render.height, err, errlen)) ||
      (dir && !(r->writer = render_png_writer_create(err, errlen)))) {
    render_free(r);
    return NULL;
  }
  return r;
}

void render_free(Renderer *r) {
  if (!r) return;
  render_png_writer_free(r->writer);
  gl_context_free(r->gl);
  scene_free(&r->scene);
  free(r->rec);
  free(r->pose);
  free(r);
}

const SceneCamera *render_camera(const Renderer *r) { return &r->cam; }
int render_count(const Renderer *r) { return r->count; }
double render_seconds(const Renderer *r) { return r->seconds; }
double render_twist_range(const Renderer *r) { return r->scene.twist_fixed; }

void render_fix_twist_range(Renderer *r, double range) { r->scene.twist_fixed = range > 0 ? range : 0.0; }

/* --- overlay ---------------------------------------------------------------------------- */

/* Dark text on a light background, light text on a dark one. */
static void ink(const double bg[3], unsigned char rgb[3]) {
  const double luma = 0.2126 * bg[0] + 0.7152 * bg[1] + 0.0722 * bg[2];
  const unsigned char v = luma > 0.5 ? 20 : 235;
  rgb[0] = rgb[1] = rgb[2] = v;
}

/* The caption's text size in px: 20 at 720 px high, never below 10. */
static int text_size(int height) { return height / 36 > 10 ? height / 36 : 10; }

/* v with 4 significant digits, a real minus sign (U+2212), "+" before a positive value when
 * plus is set, and its unit: "°" for deg, nothing for "-", else " unit". */
static void value_text(double v, const char *unit, int plus, char *out, size_t len) {
  char num[64];
  if (fabs(v) < 1e-6) v = 0.0; /* rounding noise (1e-15 mm of a sine's zero) is 0 */
  snprintf(num, sizeof num, "%.4g", fabs(v));
  const char *sign = v < 0 ? "\u2212" : plus && v > 0 ? "+" : "";
  const int deg = !strcmp(unit, "deg"), none = !strcmp(unit, "-");
  snprintf(out, len, "%s%s%s%s", sign, num, deg ? "\u00b0" : none ? "" : " ", deg || none ? "" : unit);
}

/* Channel c of the last row of ch, in its file unit. */
static double last_value(const Channels *ch, int c) {
  return ch->data[(ch->rows - 1) * (size_t)ch->nchan + (size_t)c] * ch->def[c].scale;
}

/* "name = value" of channel `name` in the last row of ch, or "" if it has none. */
static void channel_text(const Channels *ch, const char *name, int plus, char *out, size_t len) {
  out[0] = '\0';
  const int c = ch && ch->rows && name ? channels_find(ch, name) : -1;
  if (c < 0) return;
  char v[96];
  value_text(last_value(ch, c), ch->def[c].unit, plus, v, sizeof v);
  if (snprintf(out, len, "%s = %s", name, v) < 0) out[0] = '\0'; /* a caption too long is cut */
}

/* The test's input: the channel after "time" (wheel travel: travel_input; static load:
 * load_factor), or -1. */
static int input_channel(const Channels *ch) {
  return ch && ch->rows && ch->nchan > 1 && !strcmp(ch->def[0].name, "time") ? 1 : -1;
}

/* The time a frame shows: the recorded row's `time` channel where there is one (a static
 * solver's point is on the input's path: the world's clock does not move), else the world's. */
static double frame_time(double t, const Channels *ch) {
  return input_channel(ch) >= 0 ? last_value(ch, 0) : t;
}

/* The caption's second line: time, the test's input and the first plot's x and first y. */
static void caption_line(const Renderer *r, double t, const Channels *ch, char *out, size_t len) {
  const Model *m = r->m;
  const int in = input_channel(ch);
  t = frame_time(t, ch);
  char is[160] = "", xs[160] = "", ys[160] = "";
  if (in >= 0) channel_text(ch, ch->def[in].name, 1, is, sizeof is);
  if (m->nplot > 0) {
    if (in < 0 || strcmp(m->plot[0].x, ch->def[in].name)) channel_text(ch, m->plot[0].x, 0, xs, sizeof xs);
    channel_text(ch, m->plot[0].y[0], 0, ys, sizeof ys);
  }
  snprintf(out, len, "t = %.4f s%s%s%s%s%s%s", t, is[0] ? "   " : "", is, xs[0] ? "   " : "", xs, ys[0] ? "   " : "", ys);
}

/* The contact sheet's label of frame number n (from 1): the test's input, then the time. */
static void sheet_label(double t, const Channels *ch, int n, char *out, size_t len) {
  const int in = input_channel(ch);
  char is[160] = "";
  if (in >= 0) channel_text(ch, ch->def[in].name, 1, is, sizeof is);
  snprintf(out, len, "#%d   %s%st = %.4f s", n, is, is[0] ? "   " : "", frame_time(t, ch));
}

static void caption(Renderer *r, FontImage *img, const char *line) {
  const Model *m = r->m;
  const int size = text_size(m->render.height), x = size / 2, step = font_line(size);
  unsigned char fg[3];
  char buf[96];
  ink(m->render.background, fg);
  font_draw(img, x, x, size, m->rig, fg);
  font_draw(img, x, x + step, size, line, fg);
  if (m->render.deformation_scale != 1.0) {
    snprintf(buf, sizeof buf, "displacements \u00d7 %g", m->render.deformation_scale);
    font_draw(img, x, x + 2 * step, size, buf, fg);
  }
}

/* The twist colour bar at the right edge, with its range (fixed over the run by render_flush). */
static void legend(Renderer *r, FontImage *img) {
  if (!r->scene.has_twist) return;
  const int size = text_size(r->m->render.height), sc = size / 10 > 1 ? size / 10 : 1;
  const int w = 14 * sc, h = 90 * sc, x = img->width - w - 80 * sc, y = size / 2;
  unsigned char fg[3], c[3];
  char buf[64], v[48];
  ink(r->m->render.background, fg);
  font_draw(img, x - 40 * sc, y, size, "beam twist", fg);
  const int top = y + font_line(size) + 4 * sc;
  for (int j = 0; j < h; j++) {
    float rgb[3];
    scene_twist_colour(1.0 - 2.0 * j / (h - 1), rgb);
    for (int k = 0; k < 3; k++) c[k] = (unsigned char)lrint(255.0 * rgb[k]);
    font_fill(img, x, top + j, w, 1, c, 1.0);
  }
  const double deg = r->scene.twist_range * 180.0 / M_PI;
  const int tx = x + w + 4 * sc, half = font_line(size) / 2;
  value_text(deg, "deg", 1, v, sizeof v);
  font_draw(img, tx, top - half, size, v, fg);
  font_draw(img, tx, top + h / 2 - half, size, "0\u00b0", fg);
  value_text(-deg, "deg", 0, buf, sizeof buf);
  font_draw(img, tx, top + h - half, size, buf, fg);
}

/* x, y, z beside the triad's tips. */
static void triad_letters(Renderer *r, FontImage *img) {
  static const char *const names[3] = {"x", "y", "z"};
  const int size = text_size(r->m->render.height);
  for (int k = 0; k < 3; k++) {
    double tip[3], px[2];
    float rgb[3];
    unsigned char c[3];
    v3_copy(tip, r->ground.origin);
    tip[k] += 1.15 * r->ground.triad;
    if (scene_project(&r->cam, tip, px)) continue;
    scene_part_colour(PART_AXIS_X + k, rgb);
    for (int j = 0; j < 3; j++) c[j] = (unsigned char)lrint(255.0 * rgb[j]);
    font_draw(img, (int)px[0] - size / 4, (int)px[1] - size / 2, size, names[k], c);
  }
}

/* The main channel (the first plot's first y, as in the caption) in the last row of ch, SI. */
static double main_value(const Renderer *r, const Channels *ch) {
  const int c = ch && ch->rows && r->m->nplot > 0 ? channels_find(ch, r->m->plot[0].y[0]) : -1;
  return c < 0 ? NAN : ch->data[(ch->rows - 1) * (size_t)ch->nchan + (size_t)c];
}

/* Records frame r->count: its caption, label, values and the bodies' poses. */
static int remember(Renderer *r, const Pose *pose, double t, const Channels *ch, char *err, size_t errlen) {
  const size_t nb = (size_t)r->m->nbody;
  if (r->count == r->cap) {
    const int cap = r->cap ? 2 * r->cap : 64;
    FrameRec *nr = realloc(r->rec, (size_t)cap * sizeof *nr);
    if (nr) r->rec = nr;
    Pose *np = nr ? realloc(r->pose, (size_t)cap * nb * sizeof *np) : NULL;
    if (!np) {
      snprintf(err, errlen, "out of memory for the frame list");
      return -1;
    }
    r->pose = np, r->cap = cap;
  }
  FrameRec *f = &r->rec[r->count];
  const int in = input_channel(ch);
  f->t = t, f->value = main_value(r, ch);
  f->input = in >= 0 ? ch->data[(ch->rows - 1) * (size_t)ch->nchan + (size_t)in] : NAN;
  caption_line(r, t, ch, f->line, sizeof f->line);
  sheet_label(t, ch, r->count + 1, f->label, sizeof f->label);
  memcpy(r->pose + (size_t)r->count * nb, pose, nb * sizeof *pose);
  r->extent = fmax(r->extent, scene_twist_extent(r->m, pose));
  r->count++;
  return 0;
}

/* --- frames ----------------------------------------------------------------------------- */

static int draw(Renderer *r, const Pose *pose, const char *line, const unsigned char **rgba, char *err, size_t errlen) {
  unsigned char *px;
  scene_clear(&r->scene);
  if (scene_build(r->m, pose, r->m->render.deformation_scale, &r->scene)) {
    snprintf(err, errlen, "out of memory for the scene");
    return -1;
  }
  scene_add_ground(&r->scene, &r->ground);
  if (r->scene.oom) {
    snprintf(err, errlen, "out of memory for the scene");
    return -1;
  }
  if (gl_context_draw(r->gl, &r->scene, &r->cam, r->m->render.background, &px, err, errlen)) return -1;
  FontImage img = {px, r->m->render.width, r->m->render.height, 0};
  caption(r, &img, line);
  legend(r, &img);
  triad_letters(r, &img);
  *rgba = px;
  return 0;
}

int render_image(Renderer *r, const Pose *pose, double t, const Channels *ch, const unsigned char **rgba, char *err,
                 size_t errlen) {
  char line[400];
  caption_line(r, t, ch, line, sizeof line);
  return draw(r, pose, line, rgba, err, errlen);
}

int render_frame(void *renderer, const SimData *d, const Channels *ch, char *err, size_t errlen) {
  Renderer *r = renderer;
  const double fps = r->m->render.fps;
  if (fps > 0 && r->count > 0 && d->t < r->next_t - 1e-9) return 0;
  if (fps > 0) r->next_t = (floor(d->t * fps + 1e-9) + 1.0) / fps;
  const double start = wall_clock();
  const int rc = remember(r, d->pose, d->t, ch, err, errlen);
  r->seconds += wall_clock() - start;
  return rc;
}

/* Draws the recorded frames not drawn yet, each queued to the writer thread (which compresses
 * frame k while frame k + 1 is drawn), with the twist colour range of the whole run. */
static int draw_recorded(Renderer *r, char *err, size_t errlen) {
  if (r->drawn < r->count && !(r->scene.twist_fixed > 0)) r->scene.twist_fixed = scene_twist_scale(r->extent);
  for (; r->drawn < r->count; r->drawn++) {
    const unsigned char *px;
    char path[1200];
    const FrameRec *f = &r->rec[r->drawn];
    if (draw(r, r->pose + (size_t)r->drawn * (size_t)r->m->nbody, f->line, &px, err, errlen)) return -1;
    snprintf(path, sizeof path, "%s/frame_%06d.png", r->dir, r->drawn + 1);
    const PngPixels img = {px, r->m->render.width, r->m->render.height, 4, 1};
    if (render_png_writer_put(r->writer, path, &img, r->m->render.png_level, err, errlen)) return -1;
  }
  return 0;
}

int render_flush(Renderer *r, char *err, size_t errlen) {
  if (!r->writer) return 0;
  const double start = wall_clock();
  int rc = draw_recorded(r, err, errlen);
  char werr[1024];
  const int wrc = render_png_writer_wait(r->writer, rc ? werr : err, rc ? sizeof werr : errlen);
  r->seconds += wall_clock() - start;
  return rc || wrc ? -1 : 0;
}

int render_finish(Renderer *r, char *err, size_t errlen) {
  if (render_flush(r, err, errlen)) return -1;
  if (!r->dir[0] || r->count == 0) return 0;
  int pick[SHEET_FRAMES];
  double *value = malloc((size_t)r->count * sizeof *value);
  const char **label = malloc(SHEET_FRAMES * sizeof *label);
  if (!value || !label) {
    free(value), free(label);
    snprintf(err, errlen, "out of memory for the contact sheet");
    return -1;
  }
  for (int i = 0; i < r->count; i++) value[i] = r->rec[i].value;
  const int k = sheet_pick(value, r->count, SHEET_FRAMES, pick);
  for (int i = 0; i < k; i++) label[i] = r->rec[pick[i]].label;
  const int rc = sheet_write(r->dir, pick, k, label, r->m->render.background, r->m->render.png_level, err, errlen);
  free(value), free(label);
  return rc;
}
