/* render.c: the frame driver. Per frame: the scene at the bodies' poses (scene.c), drawn by
 * gl.c, then the overlay on the CPU: a caption (rig, simulated time, the rig's main channels:
 * the x and first y of its first plot, e.g. roll angle and roll torque for wheel travel), the
 * twist legend of the beams and the triad's axis letters, then the PNG: handed to png.c's
 * writer thread, which compresses frame k while frame k+1 is simulated and drawn (the bytes
 * are those of a direct write; a failed write fails the next frame or render_flush). At the
 * end (render_finish) the contact sheet of a few key frames (sheet.c). */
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

struct Renderer {
  const Model *m;
  char dir[1024];
  GlContext *gl;
  PngWriter *writer; /* with a dir: the frames' PNGs */
  Scene scene;
  SceneGround ground;
  SceneCamera cam;
  int count;
  double next_t;     /* fps > 0: simulated time of the next frame */
  double seconds;
  double *t, *value; /* per frame written: simulated time, main channel (NaN if none) */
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
  if (frame_the_model(r, err, errlen) || !(r->gl = gl_context_create(m->render.width, m->render.height, err, errlen)) ||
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
  free(r->t);
  free(r->value);
  free(r);
}

const SceneCamera *render_camera(const Renderer *r) { return &r->cam; }
int render_count(const Renderer *r) { return r->count; }
double render_seconds(const Renderer *r) { return r->seconds; }

/* --- overlay ---------------------------------------------------------------------------- */

/* Dark text on a light background, light text on a dark one. */
static void ink(const double bg[3], unsigned char rgb[3]) {
  const double luma = 0.2126 * bg[0] + 0.7152 * bg[1] + 0.0722 * bg[2];
  const unsigned char v = luma > 0.5 ? 20 : 235;
  rgb[0] = rgb[1] = rgb[2] = v;
}

static int text_scale(const Renderer *r) { return r->m->render.height >= 600 ? 2 : 1; }

/* "name = value unit" of channel `name` in the last row of ch, or "" if it has none. */
static void channel_text(const Channels *ch, const char *name, char *out, size_t len) {
  out[0] = '\0';
  const int c = ch && ch->rows ? channels_find(ch, name) : -1;
  if (c < 0) return;
  const ChannelDef *def = &ch->def[c];
  const double v = ch->data[(ch->rows - 1) * (size_t)ch->nchan + (size_t)c] * def->scale;
  snprintf(out, len, "%s = %.4g%s%s", name, v, strcmp(def->unit, "-") ? " " : "", strcmp(def->unit, "-") ? def->unit : "");
}

static void caption(Renderer *r, FontImage *img, double t, const Channels *ch) {
  const Model *m = r->m;
  const int sc = text_scale(r), x = 8 * sc, line = FONT_LINE * sc;
  unsigned char fg[3];
  char buf[512], xs[160] = "", ys[160] = "";
  ink(m->render.background, fg);
  font_draw(img, x, x, sc, m->rig, fg);
  if (m->nplot > 0) {
    channel_text(ch, m->plot[0].x, xs, sizeof xs);
    channel_text(ch, m->plot[0].y[0], ys, sizeof ys);
  }
  snprintf(buf, sizeof buf, "t = %.4f s%s%s%s%s", t, xs[0] ? "   " : "", xs, ys[0] ? "   " : "", ys);
  font_draw(img, x, x + line + sc * 2, sc, buf, fg);
  if (m->render.deformation_scale != 1.0) {
    snprintf(buf, sizeof buf, "displacements x %g", m->render.deformation_scale);
    font_draw(img, x, x + 2 * line + sc * 4, sc, buf, fg);
  }
}

/* The twist colour bar at the right edge, with its range. */
static void legend(Renderer *r, FontImage *img) {
  if (!r->scene.has_twist) return;
  const int sc = text_scale(r), w = 14 * sc, h = 90 * sc, x = img->width - w - 70 * sc, y = 12 * sc;
  unsigned char fg[3], c[3];
  char buf[64];
  ink(r->m->render.background, fg);
  font_draw(img, x - 30 * sc, y, sc, "beam twist", fg);
  const int top = y + FONT_LINE * sc + 4 * sc;
  for (int j = 0; j < h; j++) {
    float rgb[3];
    scene_twist_colour(1.0 - 2.0 * j / (h - 1), rgb);
    for (int k = 0; k < 3; k++) c[k] = (unsigned char)lrint(255.0 * rgb[k]);
    font_fill(img, x, top + j, w, 1, c, 1.0);
  }
  const double deg = r->scene.twist_range * 180.0 / M_PI;
  const int tx = x + w + 4 * sc, half = FONT_LINE * sc / 2 - sc;
  snprintf(buf, sizeof buf, "+%.3g deg", deg);
  font_draw(img, tx, top - half + sc, sc, buf, fg);
  font_draw(img, tx, top + h / 2 - half, sc, "0", fg);
  snprintf(buf, sizeof buf, "-%.3g deg", deg);
  font_draw(img, tx, top + h - half - sc, sc, buf, fg);
}

/* x, y, z beside the triad's tips. */
static void triad_letters(Renderer *r, FontImage *img) {
  static const char *const names[3] = {"x", "y", "z"};
  const int sc = text_scale(r);
  for (int k = 0; k < 3; k++) {
    double tip[3], px[2];
    float rgb[3];
    unsigned char c[3];
    v3_copy(tip, r->ground.origin);
    tip[k] += 1.15 * r->ground.triad;
    if (scene_project(&r->cam, tip, px)) continue;
    scene_part_colour(PART_AXIS_X + k, rgb);
    for (int j = 0; j < 3; j++) c[j] = (unsigned char)lrint(255.0 * rgb[j]);
    font_draw(img, (int)px[0] - 2 * sc, (int)px[1] - 4 * sc, sc, names[k], c);
  }
}

/* The main channel (the first plot's first y, as in the caption) in the last row of ch. */
static double main_value(const Renderer *r, const Channels *ch) {
  const int c = ch && ch->rows && r->m->nplot > 0 ? channels_find(ch, r->m->plot[0].y[0]) : -1;
  return c < 0 ? NAN : ch->data[(ch->rows - 1) * (size_t)ch->nchan + (size_t)c];
}

static int remember(Renderer *r, double t, const Channels *ch, char *err, size_t errlen) {
  if (r->count == r->cap) {
    const int cap = r->cap ? 2 * r->cap : 64;
    double *nt = realloc(r->t, (size_t)cap * sizeof *nt);
    if (nt) r->t = nt;
    double *nv = nt ? realloc(r->value, (size_t)cap * sizeof *nv) : NULL;
    if (!nv) {
      snprintf(err, errlen, "out of memory for the frame list");
      return -1;
    }
    r->value = nv, r->cap = cap;
  }
  r->t[r->count] = t, r->value[r->count] = main_value(r, ch);
  return 0;
}

/* --- frames ----------------------------------------------------------------------------- */

int render_image(Renderer *r, const Pose *pose, double t, const Channels *ch, const unsigned char **rgba, char *err,
                 size_t errlen) {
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
  FontImage img = {px, r->m->render.width, r->m->render.height};
  caption(r, &img, t, ch);
  legend(r, &img);
  triad_letters(r, &img);
  *rgba = px;
  return 0;
}

int render_frame(void *renderer, const SimData *d, const Channels *ch, char *err, size_t errlen) {
  Renderer *r = renderer;
  const double fps = r->m->render.fps;
  if (fps > 0 && r->count > 0 && d->t < r->next_t - 1e-9) return 0;
  if (fps > 0) r->next_t = (floor(d->t * fps + 1e-9) + 1.0) / fps;
  const double start = wall_clock();
  const unsigned char *px;
  char path[1200];
  if (render_image(r, d->pose, d->t, ch, &px, err, errlen)) return -1;
  snprintf(path, sizeof path, "%s/frame_%06d.png", r->dir, r->count + 1);
  const PngPixels img = {px, r->m->render.width, r->m->render.height, 4, 1};
  if (render_png_writer_put(r->writer, path, &img, r->m->render.png_level, err, errlen) ||
      remember(r, d->t, ch, err, errlen))
    return -1;
  r->count++;
  r->seconds += wall_clock() - start;
  return 0;
}

int render_flush(Renderer *r, char *err, size_t errlen) {
  if (!r->writer) return 0;
  const double start = wall_clock();
  const int rc = render_png_writer_wait(r->writer, err, errlen);
  r->seconds += wall_clock() - start;
  return rc;
}

int render_finish(Renderer *r, char *err, size_t errlen) {
  if (render_flush(r, err, errlen)) return -1;
  if (!r->dir[0] || r->count == 0) return 0;
  int pick[SHEET_FRAMES];
  const int k = sheet_pick(r->value, r->count, SHEET_FRAMES, pick);
  return sheet_write(r->dir, pick, k, r->t, r->m->render.background, r->m->render.png_level, err, errlen);
}
