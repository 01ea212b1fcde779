/* mesh.h: mesh files (OBJ, STL, glTF, ... whatever assimp reads) as triangles in a body's
 * coordinates, loaded when the rig file is compiled. */
#ifndef CTBARIG_MODEL_MESH_H
#define CTBARIG_MODEL_MESH_H

#include <stddef.h>

#include "util/vec.h"

/* Reads `path` with assimp (triangulated, smooth normals, node transforms applied), scales its
 * coordinates by `scale` (m per file unit) and places them by `place` (the mesh frame in the
 * body's). *p and *n get 9 floats per triangle (malloc'd). 0, or -1 with a message. */
int mesh_load(const char *path, double scale, const Pose *place, int *ntri, float **p, float **n, char *err,
              size_t errlen);

#endif
