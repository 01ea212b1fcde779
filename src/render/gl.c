/* gl.c: OpenGL 3.3 core drawing into an OSMesa buffer: the renderer module (gl.h). Built as a
 * shared module linked with OSMesa, loaded by gl_load.c for --frames only; its one exported
 * symbol is the GlModule table at the end of this file.
 *
 * Anti-aliasing: 4x MSAA. The scene is drawn into a multisampled framebuffer (an RGBA8
 * multisample texture and a 24-bit depth renderbuffer), then resolved into the default
 * framebuffer, which is the OSMesa buffer itself: its bytes are the frame (bottom-up RGBA),
 * no glReadPixels copy; glBlitFramebuffer does the resolve. (Measured on llvmpipe at
 * 1280 x 720: the resolve costs 7-9 ms whether it is a blit, a texelFetch shader pass or a
 * 2x supersampled render downsampled by a linear fetch; the blit is the least code.) Its cost
 * is per pixel, so only the rectangle the triangles project into is resolved (the default rig:
 * about a third of the frame); the rest of the frame is the ground image, the lines (the floor
 * grid) on the background drawn and resolved once for the run and pasted on the CPU, which is
 * what the resolve gives there (context_draw below). Measured with a glFinish after each step
 * (CPU ms per frame, llvmpipe's threads and ours, the default rig): the resolve 7-9 -> 3.7,
 * the lines 2.4-3.1 -> 1.4, the paste 0.15. Back faces of the model's own
 * parts, closed surfaces (scene.h), are culled when the eye is outside them: they are always
 * hidden, and skipping them halves llvmpipe's cost per triangle, the largest of a frame; only
 * samples on silhouette edges, where a back face tied a front one in depth, change (with the
 * spring wire's end caps, which close it, about ten pixels of the default rig's frame).
 * Shading: Blinn-Phong in world space, one key light over the camera's right shoulder (the
 * default camera looks from the axle's front left: it lights the near wheel's outer face) plus
 * ambient, normals turned towards the eye (two-sided: the meshes); lines unlit.
 *
 * llvmpipe rasterises in tiles on LP_NUM_THREADS threads; a pixel's value does not depend on
 * the thread that drew it (checked by tests/test_render.c with the default thread count). */
#include <malloc.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
#include <GL/gl.h>
#include <GL/glext.h>

#include "render/gl.h"

#define SAMPLES 4

/* A vertex buffer that keeps its storage: it is only reallocated when a scene outgrows it. */
typedef struct {
  GLuint vao, vbo;
  size_t cap; /* bytes */
} Stream;

struct GlContext {
  OSMesaContext ctx;
  int width, height;
  unsigned char *buffer;  /* the OSMesa colour buffer, RGBA */
  GLuint fbo, colour, depth;   /* multisample renderbuffers */
  GLuint program;
  GLint u_mvp, u_eye, u_light, u_lit;
  Stream tris, lines;
  /* The lines alone on the background (the floor grid: the same in every frame), resolved:
   * what every pixel outside the triangles' rectangle is. Valid while the lines, the camera
   * and the background are those it was drawn with. */
  unsigned char *ground;  /* width x height RGBA, bottom-up, or NULL */
  SceneVertex *ground_line; /* the lines it was drawn with */
  int ground_nline, ground_cap;
  float ground_mvp[16], ground_bg[3];
};

static const char *const VERTEX_SHADER =
    "#version 330 core\n"
    "layout(location = 0) in vec3 pos;\n"
    "layout(location = 1) in vec3 normal;\n"
    "layout(location = 2) in vec3 colour;\n"
    "uniform mat4 mvp;\n"
    "out vec3 v_pos, v_normal, v_colour;\n"
    "void main() {\n"
    "  v_pos = pos; v_normal = normal; v_colour = colour;\n"
    "  gl_Position = mvp * vec4(pos, 1.0);\n"
    "}\n";

static const char *const FRAGMENT_SHADER =
    "#version 330 core\n"
    "in vec3 v_pos, v_normal, v_colour;\n"
    "uniform vec3 eye, light;\n"
    "uniform int lit;\n"
    "out vec4 frag;\n"
    "void main() {\n"
    "  if (lit == 0) { frag = vec4(v_colour, 1.0); return; }\n"
    "  vec3 n = normalize(v_normal), v = normalize(eye - v_pos);\n"
    "  if (dot(n, v) < 0.0) n = -n;\n"
    "  vec3 h = normalize(light + v);\n"
    "  float diffuse = max(dot(n, light), 0.0);\n"
    "  float specular = diffuse > 0.0 ? pow(max(dot(n, h), 0.0), 48.0) : 0.0;\n"
    "  vec3 c = v_colour * (0.32 + 0.68 * diffuse) + vec3(0.28 * specular);\n"
    "  frag = vec4(min(c, vec3(1.0)), 1.0);\n"
    "}\n";

static GLuint shader(GLenum kind, const char *src, char *err, size_t errlen) {
  GLuint s = glCreateShader(kind);
  GLint ok = 0;
  glShaderSource(s, 1, &src, NULL);
  glCompileShader(s);
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[512] = "";
    glGetShaderInfoLog(s, sizeof log, NULL, log);
    snprintf(err, errlen, "GL: the %s shader does not compile: %s", kind == GL_VERTEX_SHADER ? "vertex" : "fragment", log);
    glDeleteShader(s);
    return 0;
  }
  return s;
}

static GLuint link(const char *vsrc, const char *fsrc, char *err, size_t errlen) {
  GLuint vs = shader(GL_VERTEX_SHADER, vsrc, err, errlen);
  GLuint fs = vs ? shader(GL_FRAGMENT_SHADER, fsrc, err, errlen) : 0;
  if (!fs) {
    if (vs) glDeleteShader(vs);
    return 0;
  }
  GLuint p = glCreateProgram();
  glAttachShader(p, vs);
  glAttachShader(p, fs);
  glLinkProgram(p);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    snprintf(err, errlen, "GL: a shader program does not link");
    glDeleteProgram(p);
    return 0;
  }
  return p;
}

static int program(GlContext *g, char *err, size_t errlen) {
  if (!(g->program = link(VERTEX_SHADER, FRAGMENT_SHADER, err, errlen))) return -1;
  g->u_mvp = glGetUniformLocation(g->program, "mvp");
  g->u_eye = glGetUniformLocation(g->program, "eye");
  g->u_light = glGetUniformLocation(g->program, "light");
  g->u_lit = glGetUniformLocation(g->program, "lit");
  return 0;
}

static int framebuffer(GlContext *g, char *err, size_t errlen) {
  glGenFramebuffers(1, &g->fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, g->fbo);
  glGenRenderbuffers(1, &g->colour);
  glBindRenderbuffer(GL_RENDERBUFFER, g->colour);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, SAMPLES, GL_RGBA8, g->width, g->height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, g->colour);
  glGenRenderbuffers(1, &g->depth);
  glBindRenderbuffer(GL_RENDERBUFFER, g->depth);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, SAMPLES, GL_DEPTH_COMPONENT24, g->width, g->height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, g->depth);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    snprintf(err, errlen, "GL: the %dx MSAA framebuffer is not complete", SAMPLES);
    return -1;
  }
  return 0;
}

static void stream_create(Stream *st) {
  glGenVertexArrays(1, &st->vao);
  glBindVertexArray(st->vao);
  glGenBuffers(1, &st->vbo);
  glBindBuffer(GL_ARRAY_BUFFER, st->vbo);
  for (GLuint a = 0; a < 3; a++) {
    glEnableVertexAttribArray(a);
    glVertexAttribPointer(a, 3, GL_FLOAT, GL_FALSE, sizeof(SceneVertex), (const void *)(a * 3 * sizeof(float)));
  }
}

static void stream_free(Stream *st) {
  if (st->vbo) glDeleteBuffers(1, &st->vbo);
  if (st->vao) glDeleteVertexArrays(1, &st->vao);
}

/* Binds st with v's n vertices in it. Its storage is reused while they fit (a new buffer per
 * frame costs llvmpipe an allocation, its zeroing and the page faults of fresh memory). */
static void stream_upload(Stream *st, const SceneVertex *v, int n) {
  const size_t bytes = (size_t)n * sizeof *v;
  glBindVertexArray(st->vao);
  glBindBuffer(GL_ARRAY_BUFFER, st->vbo);
  if (bytes > st->cap) {
    st->cap = bytes + bytes / 4;
    glBufferData(GL_ARRAY_BUFFER, (GLsizeiptr)st->cap, NULL, GL_DYNAMIC_DRAW);
  }
  if (bytes > 0) glBufferSubData(GL_ARRAY_BUFFER, 0, (GLsizeiptr)bytes, v);
}

static void context_free(GlContext *g);

static GlContext *context_create(int width, int height, char *err, size_t errlen) {
  static const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 0, OSMESA_STENCIL_BITS, 0,
                                OSMESA_PROFILE, OSMESA_CORE_PROFILE, OSMESA_CONTEXT_MAJOR_VERSION, 3,
                                OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
  /* llvmpipe allocates and frees its per-draw buffers (the vertex stage's outputs, the bins)
   * every frame; above glibc's mmap threshold each is fresh memory, and a page fault costs
   * several microseconds (on this VM ~10): keep freed memory in the heap instead. */
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  GlContext *g = calloc(1, sizeof *g);
  if (!g || !(g->buffer = malloc((size_t)width * (size_t)height * 4))) {
    free(g);
    snprintf(err, errlen, "out of memory for a %d x %d frame", width, height);
    return NULL;
  }
  g->width = width, g->height = height;
  g->ctx = OSMesaCreateContextAttribs(attribs, NULL);
  if (!g->ctx) {
    snprintf(err, errlen, "OSMesa: cannot create an OpenGL 3.3 core context (libosmesa6, llvmpipe)");
    context_free(g);
    return NULL;
  }
  if (!OSMesaMakeCurrent(g->ctx, g->buffer, GL_UNSIGNED_BYTE, width, height)) {
    snprintf(err, errlen, "OSMesa: cannot bind a %d x %d buffer", width, height);
    context_free(g);
    return NULL;
  }
  if (program(g, err, errlen) || framebuffer(g, err, errlen)) {
    context_free(g);
    return NULL;
  }
  stream_create(&g->tris);
  stream_create(&g->lines);
  return g;
}

static void context_free(GlContext *g) {
  if (!g) return;
  if (g->ctx) {
    stream_free(&g->tris);
    stream_free(&g->lines);
    if (g->colour) glDeleteRenderbuffers(1, &g->colour);
    if (g->depth) glDeleteRenderbuffers(1, &g->depth);
    if (g->fbo) glDeleteFramebuffers(1, &g->fbo);
    if (g->program) glDeleteProgram(g->program);
    OSMesaMakeCurrent(NULL, NULL, GL_UNSIGNED_BYTE, 0, 0);
    OSMesaDestroyContext(g->ctx);
  }
  free(g->buffer);
  free(g->ground);
  free(g->ground_line);
  free(g);
}

/* The key light: from behind the camera, above and to its right (world direction, unit). */
static void key_light(const SceneCamera *cam, float light[3]) {
  const double *V = cam->view; /* rows of the rotation: right, up, back */
  double l[3], n = 0.0;
  for (int k = 0; k < 3; k++) {
    l[k] = 0.45 * V[k * 4 + 0] + 0.75 * V[k * 4 + 1] + 0.65 * V[k * 4 + 2];
    n += l[k] * l[k];
  }
  n = n > 0 ? 1.0 / sqrt(n) : 0.0;
  for (int k = 0; k < 3; k++) light[k] = (float)(l[k] * n);
}

/* What a frame's triangles can cover, from the vertices projected on the CPU. */
typedef struct {
  int x0, y0, x1, y1; /* px, GL window coordinates (y up): the rectangle drawn and resolved;
                       * empty when there are no triangles, the whole frame when a projection
                       * is not defined */
  int cull;           /* back faces of closed surfaces may be skipped: the eye is outside the
                       * triangles' bounding box and the near plane clips no vertex */
} Coverage;

/* Widens the window box (lo, hi) and the world box (wlo, whi; triangles only) by n vertices.
 * 0, or -1 when a vertex is at or behind the eye plane (its projection bounds nothing);
 * *clipped is set when one is in front of the near plane. */
static int cover_vertices(const SceneVertex *v, int n, const double M[16], int world, double lo[2], double hi[2],
                          double wlo[3], double whi[3], int *clipped) {
  for (int i = 0; i < n; i++) {
    const float *p = v[i].p;
    double c[4];
    for (int r = 0; r < 4; r++) c[r] = M[r] * p[0] + M[4 + r] * p[1] + M[8 + r] * p[2] + M[12 + r];
    if (!(c[3] > 0)) return -1;
    if (c[2] < -c[3]) *clipped = 1;
    for (int k = 0; k < 2; k++) {
      lo[k] = fmin(lo[k], c[k] / c[3]);
      hi[k] = fmax(hi[k], c[k] / c[3]);
    }
    for (int k = 0; world && k < 3; k++) wlo[k] = fmin(wlo[k], p[k]), whi[k] = fmax(whi[k], p[k]);
  }
  return 0;
}

/* The window rectangle the triangles can touch (their vertices' projections, 2 px wider for
 * multisampling, clipped to the frame; the whole frame when a projection of a triangle's or a
 * line's vertex is not defined), and whether back faces may be culled: closed surfaces seen
 * from outside them, none cut open by the near plane, show only their front faces (a back face
 * is always behind one). Outside the rectangle a frame is its lines alone (the ground image). */
static void coverage(const GlContext *g, const Scene *s, const double M[16], const double eye[3], Coverage *cv) {
  double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
  double llo[2] = {INFINITY, INFINITY}, lhi[2] = {-INFINITY, -INFINITY};
  double wlo[3] = {INFINITY, INFINITY, INFINITY}, whi[3] = {-INFINITY, -INFINITY, -INFINITY};
  int clipped = 0;
  *cv = (Coverage){0, 0, g->width, g->height, 0};
  if (cover_vertices(s->tri, s->ntri, M, 1, lo, hi, wlo, whi, &clipped) ||
      cover_vertices(s->line, s->nline, M, 0, llo, lhi, wlo, whi, &clipped))
    return;
  int outside = 0;
  for (int k = 0; k < 3; k++) outside |= eye[k] < wlo[k] || eye[k] > whi[k];
  cv->cull = outside && !clipped;
  if (!(lo[0] <= hi[0])) { /* no triangles */
    cv->x1 = cv->y1 = 0;
    return;
  }
  const double px[2] = {0.5 * (lo[0] + 1.0) * g->width - 2.0, 0.5 * (hi[0] + 1.0) * g->width + 2.0};
  const double py[2] = {0.5 * (lo[1] + 1.0) * g->height - 2.0, 0.5 * (hi[1] + 1.0) * g->height + 2.0};
  cv->x0 = (int)fmax(0.0, floor(px[0])), cv->x1 = (int)fmin(g->width, ceil(px[1]));
  cv->y0 = (int)fmax(0.0, floor(py[0])), cv->y1 = (int)fmin(g->height, ceil(py[1]));
  if (cv->x1 <= cv->x0 || cv->y1 <= cv->y0) cv->x1 = cv->y1 = cv->x0 = cv->y0 = 0;
}

static void draw_range(GLint first, GLsizei n, GLenum mode) {
  if (n > 0) glDrawArrays(mode, first, n);
}

/* The state every pass draws with: the multisampled framebuffer, the program and its matrices. */
static void begin_pass(const GlContext *g, const float mvp[16], const float eye[3], const float light[3],
                       const float bg[3]) {
  glBindFramebuffer(GL_FRAMEBUFFER, g->fbo);
  glViewport(0, 0, g->width, g->height);
  glEnable(GL_DEPTH_TEST);
  glEnable(GL_MULTISAMPLE);
  glFrontFace(GL_CCW);
  glCullFace(GL_BACK);
  glClearColor(bg[0], bg[1], bg[2], 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glUseProgram(g->program);
  glUniformMatrix4fv(g->u_mvp, 1, GL_FALSE, mvp);
  glUniform3fv(g->u_eye, 1, eye);
  glUniform3fv(g->u_light, 1, light);
}

/* The lines (unlit), from the lines' resident buffer. */
static void draw_lines(const GlContext *g, const Scene *s) {
  glUniform1i(g->u_lit, 0);
  glBindVertexArray(g->lines.vao);
  draw_range(0, s->nline, GL_LINES);
}

/* The multisampled rectangle x0..x1, y0..y1 resolved into OSMesa's buffer (a blit). */
static void resolve(const GlContext *g, int x0, int y0, int x1, int y1) {
  glBindFramebuffer(GL_READ_FRAMEBUFFER, g->fbo);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
  glBlitFramebuffer(x0, y0, x1, y1, x0, y0, x1, y1, GL_COLOR_BUFFER_BIT, GL_NEAREST);
}

/* Whether the ground image shows these lines under this camera on this background. */
static int ground_current(const GlContext *g, const Scene *s, const float mvp[16], const float bg[3]) {
  return g->ground && g->ground_nline == s->nline && !memcmp(g->ground_mvp, mvp, sizeof g->ground_mvp) &&
         !memcmp(g->ground_bg, bg, sizeof g->ground_bg) &&
         (s->nline == 0 || !memcmp(g->ground_line, s->line, (size_t)s->nline * sizeof *s->line));
}

/* The ground image: the frame with the lines alone (the floor grid), drawn, resolved and kept;
 * the lines stay in their buffer for the frames. 0, or -1 when out of memory. */
static int draw_ground(GlContext *g, const Scene *s, const float mvp[16], const float eye[3], const float light[3],
                       const float bg[3]) {
  const size_t bytes = (size_t)g->width * (size_t)g->height * 4;
  if (!g->ground && !(g->ground = malloc(bytes))) return -1;
  if (s->nline > g->ground_cap) {
    SceneVertex *l = realloc(g->ground_line, (size_t)s->nline * sizeof *l);
    if (!l) return -1;
    g->ground_line = l, g->ground_cap = s->nline;
  }
  g->ground_nline = -1; /* not current until it is drawn */
  stream_upload(&g->lines, s->line, s->nline);
  begin_pass(g, mvp, eye, light, bg);
  draw_lines(g, s);
  resolve(g, 0, 0, g->width, g->height);
  glFinish();
  memcpy(g->ground, g->buffer, bytes);
  if (s->nline > 0) memcpy(g->ground_line, s->line, (size_t)s->nline * sizeof *s->line);
  memcpy(g->ground_mvp, mvp, sizeof g->ground_mvp);
  memcpy(g->ground_bg, bg, sizeof g->ground_bg);
  g->ground_nline = s->nline;
  return 0;
}

/* The ground image outside the rectangle cv into OSMesa's buffer (inside it is the frame's). */
static void paste_ground(const GlContext *g, const Coverage *cv) {
  const size_t row = (size_t)g->width * 4;
  for (int y = 0; y < g->height; y++) {
    unsigned char *d = g->buffer + (size_t)y * row;
    const unsigned char *o = g->ground + (size_t)y * row;
    if (y < cv->y0 || y >= cv->y1) {
      memcpy(d, o, row);
    } else {
      memcpy(d, o, (size_t)cv->x0 * 4);
      memcpy(d + (size_t)cv->x1 * 4, o + (size_t)cv->x1 * 4, (size_t)(g->width - cv->x1) * 4);
    }
  }
}

/* A frame: the lines and triangles drawn into the multisampled buffer, cleared, drawn and
 * resolved only inside the triangles' rectangle (a scissor: the clears, the lines' fragments
 * and the resolve cost per pixel; the default rig's triangles cover about a third of the
 * frame); outside it the frame is the ground image, the same samples resolved once for the
 * run. A pixel outside the rectangle has no triangle sample, so its resolved value is the
 * ground's: the bytes are those of drawing and resolving the whole frame. */
static int context_draw(GlContext *g, const Scene *s, const SceneCamera *cam, const double background[3],
                        unsigned char **rgba, char *err, size_t errlen) {
  double M[16];
  float mvp[16], eye[3], light[3], bg[3];
  for (int c = 0; c < 4; c++)
    for (int r = 0; r < 4; r++) {
      double x = 0.0;
      for (int k = 0; k < 4; k++) x += cam->proj[k * 4 + r] * cam->view[c * 4 + k];
      M[c * 4 + r] = x;
      mvp[c * 4 + r] = (float)x;
    }
  for (int k = 0; k < 3; k++) eye[k] = (float)cam->eye[k], bg[k] = (float)background[k];
  key_light(cam, light);
  Coverage cv;
  coverage(g, s, M, cam->eye, &cv);
  const int whole = cv.x0 == 0 && cv.y0 == 0 && cv.x1 == g->width && cv.y1 == g->height;
  if (whole) {
    if (!ground_current(g, s, mvp, bg)) g->ground_nline = -1; /* the lines are uploaded below */
  } else if (!ground_current(g, s, mvp, bg) && draw_ground(g, s, mvp, eye, light, bg)) {
    snprintf(err, errlen, "out of memory for a %d x %d frame", g->width, g->height);
    return -1;
  }
  if (cv.x1 > cv.x0) {
    if (whole && g->ground_nline != s->nline) stream_upload(&g->lines, s->line, s->nline);
    glEnable(GL_SCISSOR_TEST);
    glScissor(cv.x0, cv.y0, cv.x1 - cv.x0, cv.y1 - cv.y0);
    begin_pass(g, mvp, eye, light, bg);
    draw_lines(g, s);
    glUniform1i(g->u_lit, 1);
    if (s->ntri > 0) {
      stream_upload(&g->tris, s->tri, s->ntri);
      if (cv.cull) glEnable(GL_CULL_FACE); /* the parts' closed surfaces: a back face is always hidden */
      draw_range(0, s->mesh_lo, GL_TRIANGLES);
      draw_range(s->mesh_hi, s->ntri - s->mesh_hi, GL_TRIANGLES);
      glDisable(GL_CULL_FACE); /* the meshes: both sides */
      draw_range(s->mesh_lo, s->mesh_hi - s->mesh_lo, GL_TRIANGLES);
    }
    resolve(g, cv.x0, cv.y0, cv.x1, cv.y1);
    glDisable(GL_SCISSOR_TEST);
    glFinish();
  }
  if (!whole) paste_ground(g, &cv);
  const GLenum e = glGetError();
  if (e != GL_NO_ERROR) {
    snprintf(err, errlen, "GL error 0x%04x while drawing a frame", (unsigned)e);
    return -1;
  }
  *rgba = g->buffer;
  return 0;
}

__attribute__((visibility("default"))) const GlModule ctbarig_gl_module = {
    GL_MODULE_ABI, sizeof(Scene), sizeof(SceneCamera), sizeof(SceneVertex), context_create, context_free, context_draw};
