/* compile_render.c: the rig file's optional `render:` block -> Model.render, what
 * `ctbarig run --frames` draws (src/render/). Every key is optional:
 *
 *   render:
 *     width: 1280                  # px, 64..4096 (default 1280 x 720)
 *     height: 720
 *     fps: 0                       # frames per second of simulated time; 0 (default): one
 *                                  #   frame per recorded row (per quasi-static point)
 *     camera: front_three_quarter  # front_three_quarter, rear_three_quarter, rear, side, top, or a free camera
 *                                  #   {eye: [x, y, z], target: [x, y, z], fov: 35} (mm, deg)
 *     deformation_scale: 1         # displacements from the design pose drawn this many times
 *     background: [255, 255, 255]  # RGB, 0..255
 *     png_level: 2                 # compression level of the frames (libdeflate), 1 (fast) .. 9 (small) */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model/compile.h"
#include "model/mesh.h"

static void render_defaults(ModelRender *r) {
  memset(r, 0, sizeof *r);
  r->width = 1280, r->height = 720;
  r->camera = CAMERA_FRONT_THREE_QUARTER;
  r->fov = 35.0 * DEG;
  r->deformation_scale = 1.0;
  v3_set(r->background, 1.0, 1.0, 1.0);
  r->png_level = 2;
}

static int free_camera(Compiler *c, const SpecNode *cam, ModelRender *r) {
  static const char *const keys[] = {"eye", "target", "fov", NULL};
  double fov = 35.0;
  if (spec_check_keys(c->spec, cam, "render.camera", keys, c->err) ||
      spec_vector(c->spec, cam, "eye", 1, 3, r->eye, c->err) ||
      spec_vector(c->spec, cam, "target", 1, 3, r->target, c->err) ||
      spec_number(c->spec, cam, "fov", 0, &fov, c->err) < 0)
    return -1;
  if (!(fov >= 5.0 && fov <= 120.0)) return compile_fail_at(c, cam, "fov", "fov is the vertical field of view, 5..120 deg");
  if (v3_dist(r->eye, r->target) < 1.0) return compile_fail_at(c, cam, "target", "the camera's eye and target coincide");
  v3_scale(r->eye, r->eye, MM);
  v3_scale(r->target, r->target, MM);
  r->fov = fov * DEG;
  r->camera = CAMERA_FREE;
  return 0;
}

static int camera(Compiler *c, const SpecNode *block, ModelRender *r) {
  static const char *const presets[] = {"rear_three_quarter", "rear", "side", "top", "front_three_quarter", NULL};
  const SpecNode *cam = spec_get(block, "camera");
  if (!cam) return 0;
  if (cam->kind == SPEC_MAP) return free_camera(c, cam, r);
  int preset;
  if (spec_enum(c->spec, block, "camera", 1, presets, &preset, c->err)) return -1;
  r->camera = (CameraPreset)preset;
  return 0;
}

static int background(Compiler *c, const SpecNode *block, ModelRender *r) {
  double rgb[3];
  const int rc = spec_vector(c->spec, block, "background", 0, 3, rgb, c->err);
  if (rc) return rc < 0 ? -1 : 0;
  for (int k = 0; k < 3; k++)
    if (!(rgb[k] >= 0.0 && rgb[k] <= 255.0))
      return compile_fail_at(c, block, "background", "background is [R, G, B], each 0..255");
  v3_scale(r->background, rgb, 1.0 / 255.0);
  return 0;
}

/* `meshes: [{part, file, scale, offset, rotation, colour}, ...]`: each file loaded now, so a
 * missing or unreadable mesh is an error at its line, before anything runs. */
static int meshes(Compiler *c, const SpecNode *block, ModelRender *r) {
  static const char *const keys[] = {"part", "file", "scale", "offset", "rotation", "colour", NULL};
  const SpecNode *list = compile_seq(c, block, "meshes", 0);
  if (!list) return spec_get(block, "meshes") ? -1 : 0;
  r->mesh = calloc((size_t)list->n, sizeof *r->mesh);
  if (!r->mesh) return spec_fail(c->err, c->spec, list, "out of memory");
  for (int i = 0; i < list->n; i++) {
    const SpecNode *item = list->items[i];
    ModelMesh *mesh = &r->mesh[r->nmesh++];
    const char *part;
    double scale = 1.0, off[3] = {0, 0, 0}, rot[3] = {0, 0, 0}, rgb[3] = {160, 160, 170};
    if (spec_check_keys(c->spec, item, "mesh", keys, c->err) || spec_string(c->spec, item, "part", 1, &part, c->err) ||
        compile_positive(c, item, "scale", 0, 0, &scale) < 0 || spec_vector(c->spec, item, "offset", 0, 3, off, c->err) < 0 ||
        spec_vector(c->spec, item, "rotation", 0, 3, rot, c->err) < 0 ||
        spec_vector(c->spec, item, "colour", 0, 3, rgb, c->err) < 0)
      return -1;
    mesh->body = model_find_body(c->m, part);
    if (mesh->body < 0) {
      char msg[200];
      snprintf(msg, sizeof msg, "no part '%s' (a body, e.g. axle.trailing_arm_L or axle.knuckle_L)", part);
      return compile_fail_at(c, item, "part", msg);
    }
    const SpecNode *file = spec_get(item, "file");
    if (!file || file->kind != SPEC_SCALAR) return spec_fail(c->err, c->spec, item, "a mesh needs 'file' (OBJ, STL, glTF)");
    compile_rig_path(c, file, mesh->file, sizeof mesh->file);
    for (int k = 0; k < 3; k++) mesh->colour[k] = (float)(rgb[k] / 255.0);
    Pose place; /* the mesh's frame in the body's: offset (mm) and a rotation vector (deg) */
    v3_scale(place.p, off, MM);
    v3_scale(rot, rot, DEG);
    q_from_rotvec(place.q, rot);
    char msg[400];
    if (mesh_load(mesh->file, scale * MM, &place, &mesh->ntri, &mesh->p, &mesh->n, msg, sizeof msg))
      return compile_fail_at(c, item, "file", msg);
  }
  return 0;
}

int compile_render(Compiler *c, const SpecNode *root) {
  static const char *const keys[] = {"width", "height", "fps", "camera", "deformation_scale",
                                     "background", "png_level", "meshes", NULL};
  ModelRender *r = &c->m->render;
  render_defaults(r);
  const SpecNode *block = spec_get(root, "render");
  if (!block) return 0;
  if (spec_check_keys(c->spec, block, "render", keys, c->err) ||
      spec_int(c->spec, block, "width", 0, &r->width, c->err) < 0 ||
      spec_int(c->spec, block, "height", 0, &r->height, c->err) < 0 ||
      compile_positive(c, block, "fps", 0, 1, &r->fps) < 0 ||
      spec_number(c->spec, block, "deformation_scale", 0, &r->deformation_scale, c->err) < 0 ||
      spec_int(c->spec, block, "png_level", 0, &r->png_level, c->err) < 0 ||
      camera(c, block, r) || background(c, block, r) || meshes(c, block, r))
    return -1;
  if (r->width < 64 || r->width > 4096 || r->height < 64 || r->height > 4096)
    return compile_fail_at(c, block, r->width < 64 || r->width > 4096 ? "width" : "height",
                           "frames are 64..4096 x 64..4096 px");
  if (!(r->deformation_scale >= 0.0 && r->deformation_scale <= 1e4))
    return compile_fail_at(c, block, "deformation_scale", "deformation_scale must be 0..10000");
  if (r->png_level < 1 || r->png_level > 9) return compile_fail_at(c, block, "png_level", "png_level is 1..9 (the PNG compression level)");
  return 0;
}
