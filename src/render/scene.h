/* scene.h: what a frame shows, as GL-free primitives (triangles and lines with colours), and
 * the camera that looks at it. Built from the model and the body poses of one moment; gl.c
 * draws it, the tests inspect it without any GL. World axes ISO 8855 (x forward, y left,
 * z up), metres. */
#ifndef CTBARIG_RENDER_SCENE_H
#define CTBARIG_RENDER_SCENE_H

#include "model/model.h"
#include "util/vec.h"

typedef struct {
  float p[3]; /* m, world */
  float n[3]; /* unit normal (lines: unused) */
  float c[3]; /* RGB 0..1 */
} SceneVertex;

/* One colour per part (the torsion beam's comes from its twist colour map). */
typedef enum {
  PART_ARM, PART_TYRE, PART_RIM, PART_SPRING, PART_SEAT, PART_DAMPER_BODY, PART_DAMPER_ROD, PART_BUSH,
  PART_BEAM, PART_GRID, PART_AXIS_X, PART_AXIS_Y, PART_AXIS_Z, PART_COUNT
} ScenePart;

/* Triangles are wound counter-clockwise seen from the side their normals point to. Those of
 * the model's own parts form closed surfaces (every shape is capped), so gl.c may skip the
 * back faces; the rig's meshes (render: meshes:) may be open and are drawn from both sides:
 * they are the vertices mesh_lo .. mesh_hi of tri. */
typedef struct {
  int ntri, tri_cap;     /* vertices, three per triangle */
  SceneVertex *tri;
  int mesh_lo, mesh_hi;  /* vertices [mesh_lo, mesh_hi) of tri: open surfaces, both sides drawn */
  int nline, line_cap;   /* vertices, two per line (drawn unlit) */
  SceneVertex *line;
  double lo[3], hi[3];   /* m: bounding box of the triangles */
  int has_twist;         /* a thin-walled beam was drawn with the twist colour map */
  double twist_range;    /* rad: the map runs from -twist_range (blue) to +twist_range (red) */
  double twist_fixed;    /* rad, > 0: the range of every frame (kept by scene_clear; the
                          * renderer sets it from the whole run); 0: each frame its own */
  int oom;               /* an allocation failed: the scene is incomplete */
} Scene;

typedef struct {
  int width, height;     /* px */
  double eye[3];         /* m, world */
  double view[16], proj[16]; /* column-major (OpenGL): clip = proj * view * world */
} SceneCamera;

/* The floor the grid is drawn on and its extent, fixed for a run (from the design pose). */
typedef struct {
  double z;              /* m */
  double lo[2], hi[2];   /* m: x and y range of the grid */
  double step;           /* m between grid lines */
  double triad;          /* m: length of the axis triad's arrows */
  double origin[3];      /* m: where the triad stands */
} SceneGround;

void scene_init(Scene *s);
void scene_clear(Scene *s);  /* empties it, keeps the memory */
void scene_free(Scene *s);

/* The colour of a part (RGB 0..1, before shading). */
void scene_part_colour(ScenePart part, float rgb[3]);

/* The poses drawn for the bodies: displacements and rotations from the design pose scaled by
 * `scale` (1: as simulated). out has m->nbody entries. */
void scene_scaled_poses(const Model *m, const Pose *pose, double scale, Pose *out);

/* Every part of the model with its bodies at `pose` (as simulated; drawn at
 * scene_scaled_poses(scale)): wheels, trailing arms, springs, dampers, bushes, the rig's
 * meshes (render: meshes:, with their bodies) and beams (a
 * thin-walled beam as its profile swept along the node frames, coloured by its twist from the
 * design pose, unscaled). 0, or -1 when out of memory. */
int scene_build(const Model *m, const Pose *pose, double scale, Scene *s);

/* The grid and the axis triad. */
void scene_add_ground(Scene *s, const SceneGround *g);

/* A floor below the scene's bounding box (below the tyres when the model has wheels). */
void scene_ground_for(const Model *m, const Scene *design, SceneGround *g);

/* The camera of the render settings for a scene whose bounding box is lo..hi (presets frame
 * the whole box; a free camera uses its eye, target and fov). */
void scene_camera(const ModelRender *r, const double lo[3], const double hi[3], SceneCamera *cam);

/* Pixel coordinates (x right, y down, from the top-left corner of the image, pixel centres at
 * i + 0.5) of world point p. 0, or -1 when p is behind the camera. */
int scene_project(const SceneCamera *cam, const double p[3], double px[2]);

/* Where wheel w's rim (PART_RIM) is seen from outside: the centre of its outer face, world. */
void scene_wheel_face(const Model *m, const Pose *pose, double scale, int w, double out[3]);

/* The largest |twist - beam's mean twist| (rad) of any beam's nodes at `pose` (as simulated,
 * from the design pose), 0 without beams: what the twist colours of that state span. */
double scene_twist_extent(const Model *m, const Pose *pose);

/* The colour range (rad) for a twist extent (rad): at least 0.1 deg, rounded up to 1, 2 or 5
 * times a power of ten in deg. */
double scene_twist_scale(double extent);

/* The diverging twist colour map at v in [-1, 1] (blue, light grey, red). */
void scene_twist_colour(double v, float rgb[3]);

#endif
