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
 * is per pixel, so only the rectangle the scene's vertices project into is resolved and the
 * rest of the frame is cleared to the background, which is what the resolve would give there
 * (resolve() below; the default rig: about 70 % of the frame). Back faces of the model's own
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

struct GlContext {
  OSMesaContext ctx;
  int width, height;
  unsigned char *buffer;  /* the OSMesa colour buffer, RGBA */
  GLuint fbo, colour, depth;   /* multisample renderbuffers */
  GLuint program, vao, vbo;
  GLint u_mvp, u_eye, u_light, u_lit;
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

static void context_free(GlContext *g);

static GlContext *context_create(int width, int height, char *err, size_t errlen) {
  static const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_STENCIL_BITS, 0,
                                OSMESA_PROFILE, OSMESA_CORE_PROFILE, OSMESA_CONTEXT_MAJOR_VERSION, 3,
                                OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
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
  glGenVertexArrays(1, &g->vao);
  glBindVertexArray(g->vao);
  glGenBuffers(1, &g->vbo);
  glBindBuffer(GL_ARRAY_BUFFER, g->vbo);
  for (GLuint a = 0; a < 3; a++) {
    glEnableVertexAttribArray(a);
    glVertexAttribPointer(a, 3, GL_FLOAT, GL_FALSE, sizeof(SceneVertex), (const void *)(a * 3 * sizeof(float)));
  }
  return g;
}

static void context_free(GlContext *g) {
  if (!g) return;
  if (g->ctx) {
    if (g->vbo) glDeleteBuffers(1, &g->vbo);
    if (g->vao) glDeleteVertexArrays(1, &g->vao);
    if (g->colour) glDeleteRenderbuffers(1, &g->colour);
    if (g->depth) glDeleteRenderbuffers(1, &g->depth);
    if (g->fbo) glDeleteFramebuffers(1, &g->fbo);
    if (g->program) glDeleteProgram(g->program);
    OSMesaMakeCurrent(NULL, NULL, GL_UNSIGNED_BYTE, 0, 0);
    OSMesaDestroyContext(g->ctx);
  }
  free(g->buffer);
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

/* What a frame's primitives can cover, from their vertices projected on the CPU. */
typedef struct {
  int x0, y0, x1, y1; /* px, GL window coordinates (y up): the rectangle to resolve */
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

/* The window rectangle the scene can touch (its vertices' projections, 2 px wider for lines and
 * multisampling, clipped to the frame; the whole frame when a projection is not defined), and
 * whether back faces may be culled: closed surfaces seen from outside them, none cut open by
 * the near plane, show only their front faces (a back face is always behind one). */
static void coverage(const GlContext *g, const Scene *s, const double M[16], const double eye[3], Coverage *cv) {
  double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
  double wlo[3] = {INFINITY, INFINITY, INFINITY}, whi[3] = {-INFINITY, -INFINITY, -INFINITY};
  int clipped = 0;
  *cv = (Coverage){0, 0, g->width, g->height, 0};
  if (cover_vertices(s->tri, s->ntri, M, 1, lo, hi, wlo, whi, &clipped) ||
      cover_vertices(s->line, s->nline, M, 0, lo, hi, wlo, whi, &clipped))
    return;
  int outside = 0;
  for (int k = 0; k < 3; k++) outside |= eye[k] < wlo[k] || eye[k] > whi[k];
  cv->cull = outside && !clipped;
  if (!(lo[0] <= hi[0])) { /* nothing to draw */
    cv->x1 = cv->y1 = 0;
    return;
  }
  const double px[2] = {0.5 * (lo[0] + 1.0) * g->width - 2.0, 0.5 * (hi[0] + 1.0) * g->width + 2.0};
  const double py[2] = {0.5 * (lo[1] + 1.0) * g->height - 2.0, 0.5 * (hi[1] + 1.0) * g->height + 2.0};
  cv->x0 = (int)fmax(0.0, floor(px[0])), cv->x1 = (int)fmin(g->width, ceil(px[1]));
  cv->y0 = (int)fmax(0.0, floor(py[0])), cv->y1 = (int)fmin(g->height, ceil(py[1]));
}

static void draw_range(GLint first, GLsizei n, GLenum mode) {
  if (n > 0) glDrawArrays(mode, first, n);
}

static void upload(const SceneVertex *v, int n) {
  glBufferData(GL_ARRAY_BUFFER, (GLsizeiptr)((size_t)n * sizeof *v), v, GL_STREAM_DRAW);
}

/* The resolve of the multisampled frame into OSMesa's buffer. Only the covered rectangle holds
 * anything but the background: the rest is cleared to it instead (the same bytes: four samples
 * of the clear colour resolve to the clear colour), which saves its share of the resolve, the
 * costliest step after the drawing (~9 ms CPU for a whole 1280 x 720 frame on llvmpipe). */
static void resolve(const GlContext *g, const Coverage *cv) {
  glBindFramebuffer(GL_READ_FRAMEBUFFER, g->fbo);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
  const int whole = cv->x0 == 0 && cv->y0 == 0 && cv->x1 == g->width && cv->y1 == g->height;
  if (!whole) glClear(GL_COLOR_BUFFER_BIT);
  if (cv->x1 > cv->x0 && cv->y1 > cv->y0)
    glBlitFramebuffer(cv->x0, cv->y0, cv->x1, cv->y1, cv->x0, cv->y0, cv->x1, cv->y1, GL_COLOR_BUFFER_BIT, GL_NEAREST);
}

static int context_draw(GlContext *g, const Scene *s, const SceneCamera *cam, const double background[3],
                        unsigned char **rgba, char *err, size_t errlen) {
  double M[16];
  float mvp[16], eye[3], light[3];
  for (int c = 0; c < 4; c++)
    for (int r = 0; r < 4; r++) {
      double x = 0.0;
      for (int k = 0; k < 4; k++) x += cam->proj[k * 4 + r] * cam->view[c * 4 + k];
      M[c * 4 + r] = x;
      mvp[c * 4 + r] = (float)x;
    }
  for (int k = 0; k < 3; k++) eye[k] = (float)cam->eye[k];
  key_light(cam, light);
  Coverage cv;
  coverage(g, s, M, cam->eye, &cv);

  glBindFramebuffer(GL_FRAMEBUFFER, g->fbo);
  glViewport(0, 0, g->width, g->height);
  glEnable(GL_DEPTH_TEST);
  glEnable(GL_MULTISAMPLE);
  glFrontFace(GL_CCW);
  glCullFace(GL_BACK);
  glClearColor((float)background[0], (float)background[1], (float)background[2], 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glUseProgram(g->program);
  glUniformMatrix4fv(g->u_mvp, 1, GL_FALSE, mvp);
  glUniform3fv(g->u_eye, 1, eye);
  glUniform3fv(g->u_light, 1, light);
  glBindVertexArray(g->vao);
  glBindBuffer(GL_ARRAY_BUFFER, g->vbo);
  glUniform1i(g->u_lit, 0);
  if (s->nline > 0) upload(s->line, s->nline), draw_range(0, s->nline, GL_LINES);
  glUniform1i(g->u_lit, 1);
  if (s->ntri > 0) {
    upload(s->tri, s->ntri);
    if (cv.cull) glEnable(GL_CULL_FACE); /* the parts' closed surfaces: a back face is always hidden */
    draw_range(0, s->mesh_lo, GL_TRIANGLES);
    draw_range(s->mesh_hi, s->ntri - s->mesh_hi, GL_TRIANGLES);
    glDisable(GL_CULL_FACE); /* the meshes: both sides */
    draw_range(s->mesh_lo, s->mesh_hi - s->mesh_lo, GL_TRIANGLES);
  }

  resolve(g, &cv);
  glFinish();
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
