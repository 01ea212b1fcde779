/* adams.h: Adams/Car property files (TeimOrbit, teimorbit.h) turned into the force laws of
 * src/elements/, in SI whatever the file's [UNITS].
 *
 *   .bus  bushing: [FX_CURVE] .. [TZ_CURVE] {disp force} / {angle torque}, [DAMPING]
 *         FX_DAMPING .. TZ_DAMPING (optional, 0); [SHAPE] (graphics) is read and not used
 *   .spr  spring: [SPRING_DATA] FREE_LENGTH, [CURVE] {disp force}, disp = compression
 *   .dpr  damper: [CURVE] {velocity force}, extension positive
 *   .bum  bump stop: [CURVE] {disp force}, disp = penetration beyond contact
 * Every file has [MDI_HEADER] (FILE_TYPE must match the kind) and [UNITS] (LENGTH, FORCE,
 * ANGLE, TIME; MASS is checked if given). Any other block, a missing one, a unit not in the
 * list, a curve that is not 2 .. 64 rows of x strictly increasing, is refused with
 * "FILE:LINE:COL: what is wrong". */
#ifndef CTBARIG_PROPFILE_ADAMS_H
#define CTBARIG_PROPFILE_ADAMS_H

#include <stddef.h>

#include "elements/table.h"

/* SI per file unit. */
typedef struct {
  double length, force, angle, mass, time;
} AdamsUnits;

typedef struct {
  Law stiffness[6];   /* x, y, z: m -> N; about x, y, z: rad -> N m (tabular) */
  double damping[6];  /* N s/m, N m s/rad */
} AdamsBushing;

typedef struct {
  double free_length; /* m */
  Law force;          /* compression (m) -> N */
} AdamsSpring;

typedef struct {
  Law force;          /* velocity (m/s, extension positive) -> N */
} AdamsDamper;

typedef struct {
  Law force;          /* penetration beyond contact (m) -> N */
} AdamsBumpStop;

int adams_read_bushing(const char *path, AdamsBushing *out, char *err, size_t errlen);
int adams_read_spring(const char *path, AdamsSpring *out, char *err, size_t errlen);
int adams_read_damper(const char *path, AdamsDamper *out, char *err, size_t errlen);
int adams_read_bumpstop(const char *path, AdamsBumpStop *out, char *err, size_t errlen);

/* The SI factor of a unit name of [UNITS] for `kind` ("LENGTH", "FORCE", "ANGLE", "MASS",
 * "TIME"); 0 when the name is not known. */
double adams_unit(const char *kind, const char *name);

#endif
