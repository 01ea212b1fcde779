/* mesh.c: loading mesh files with assimp (see mesh.h). assimp (a large C++ library with its
 * own dependencies) is loaded with dlopen when the first mesh is read, so a rig without
 * meshes never maps it; its three functions keep the prototypes of assimp's headers. */
#include "model/mesh.h"

#include <assimp/cimport.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <dlfcn.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "util/dl.h"
#include "util/file.h"

#define MESH_MAX_TRIANGLES 2000000

#ifndef CTBARIG_ASSIMP_SONAME
#error "CTBARIG_ASSIMP_SONAME (assimp's shared library, e.g. libassimp.so.5) is set by CMakeLists.txt"
#endif

typedef struct {
  __typeof__(&aiImportFile) import_file;
  __typeof__(&aiReleaseImport) release_import;
  __typeof__(&aiGetErrorString) error_string;
} Assimp;

/* assimp's functions, loaded once (the library stays loaded). NULL with err. */
static const Assimp *assimp(const char *path, char *err, size_t errlen) {
  static Assimp a;
  if (a.import_file) return &a;
  Assimp got;
  const DlSymbol sym[] = {{"aiImportFile", &got.import_file},
                          {"aiReleaseImport", &got.release_import},
                          {"aiGetErrorString", &got.error_string}};
  char why[512];
  if (!dl_load(CTBARIG_ASSIMP_SONAME, RTLD_NOW | RTLD_LOCAL, sym, 3, why, sizeof why)) {
    snprintf(err, errlen, "cannot read mesh '%s': assimp cannot be loaded (%s)", path, why);
    return NULL;
  }
  a = got;
  return &a;
}

int mesh_load(const char *path, double scale, const Pose *place, int *ntri, float **p, float **n, char *err,
              size_t errlen) {
  *ntri = 0, *p = *n = NULL;
  char why[128];
  if (file_check(path, why, sizeof why)) {
    snprintf(err, errlen, "cannot read mesh '%s': %s", path, why);
    return -1;
  }
  const Assimp *ai = assimp(path, err, errlen);
  if (!ai) return -1;
  const struct aiScene *sc = ai->import_file(path, aiProcess_Triangulate | aiProcess_GenSmoothNormals |
                                                       aiProcess_PreTransformVertices | aiProcess_SortByPType);
  if (!sc) {
    snprintf(err, errlen, "cannot read mesh '%s': %s", path, ai->error_string());
    return -1;
  }
  long total = 0;
  for (unsigned i = 0; i < sc->mNumMeshes; i++)
    for (unsigned f = 0; f < sc->mMeshes[i]->mNumFaces; f++) total += sc->mMeshes[i]->mFaces[f].mNumIndices == 3;
  if (total == 0 || total > MESH_MAX_TRIANGLES) {
    snprintf(err, errlen, "mesh '%s' has %ld triangles (1 to %d)", path, total, MESH_MAX_TRIANGLES);
    ai->release_import(sc);
    return -1;
  }
  *p = malloc((size_t)total * 9 * sizeof **p);
  *n = malloc((size_t)total * 9 * sizeof **n);
  if (!*p || !*n) {
    free(*p), free(*n);
    *p = *n = NULL;
    ai->release_import(sc);
    snprintf(err, errlen, "mesh '%s': out of memory", path);
    return -1;
  }
  int k = 0;
  for (unsigned i = 0; i < sc->mNumMeshes; i++) {
    const struct aiMesh *m = sc->mMeshes[i];
    for (unsigned f = 0; f < m->mNumFaces; f++) {
      const struct aiFace *face = &m->mFaces[f];
      if (face->mNumIndices != 3) continue; /* points and lines */
      for (int v = 0; v < 3; v++) {
        const unsigned idx = face->mIndices[v];
        const double x[3] = {scale * m->mVertices[idx].x, scale * m->mVertices[idx].y, scale * m->mVertices[idx].z};
        double nn[3] = {0, 0, 1}, out[3], on[3];
        if (m->mNormals) nn[0] = m->mNormals[idx].x, nn[1] = m->mNormals[idx].y, nn[2] = m->mNormals[idx].z;
        pose_apply(out, place, x);
        q_rotate(on, place->q, nn);
        for (int j = 0; j < 3; j++) {
          (*p)[9 * k + 3 * v + j] = (float)out[j];
          (*n)[9 * k + 3 * v + j] = (float)on[j];
        }
      }
      k++;
    }
  }
  *ntri = k;
  ai->release_import(sc);
  return 0;
}
