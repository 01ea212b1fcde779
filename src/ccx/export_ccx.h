/* export_ccx.h: the model's torsion beam as a CalculiX job (see ccx.h), for `ctbarig
 * export-ccx` and for the tests that compare ctbarig with CalculiX. */
#ifndef CTBARIG_OUTPUT_EXPORT_CCX_H
#define CTBARIG_OUTPUT_EXPORT_CCX_H

#include <stddef.h>

#include "model/model.h"
#include "ccx/ccx.h"

#define CCX_EXPORT_STATIONS 64 /* stations of one exported beam */

typedef struct {
  CcxBeamJob job;
  CcxStation station[CCX_EXPORT_STATIONS];
  int beam;           /* model beam index */
  double load_dir[3]; /* unit: direction of the static load's force (or moment) */
  int load_is_moment;
} CcxExport;

/* The stations of thin-walled beam b: the regions' own profiles at their positions (a
 * constant region at both its ends, a station shared by two regions once). At most max;
 * 0, or -1 with a message. */
int export_ccx_stations(const ModelBeam *b, CcxStation *station, int max, int *n, char *err, size_t errlen);

/* The shell of thin-walled beam b in a job: its stations (into station[CCX_EXPORT_STATIONS]),
 * its frame, material and the mesh size (m); hub, loads and steps are the caller's. 0 or -1. */
int export_ccx_beam_shell(const ModelBeam *b, double mesh_size, CcxStation *station, CcxBeamJob *j, char *err,
                          size_t errlen);

/* The first thin-walled beam of the model as a shell job: stations from its regions, its
 * start clamped (the model must clamp BEAM.start and nothing else), the test's loads on
 * BEAM.end at the hub (the end node), or nmodes > 0 for a *FREQUENCY step. mesh_size in m.
 * 0, or -1 with a message. */
int export_ccx_job(const Model *m, int nmodes, double mesh_size, CcxExport *x, char *err, size_t errlen);

/* The FE values matching the model's KPI: displacement along the load (m) or twist about the
 * moment (rad), read from a finished run. */
int export_ccx_result(const CcxExport *x, const CcxMeshInfo *info, const char *dat_path, double *value,
                      char *err, size_t errlen);

/* What a mode mostly is, in the beam's axes. */
typedef enum { MODE_AXIAL, MODE_LATERAL, MODE_VERTICAL, MODE_TORSION } ModeKind;
const char *export_mode_kind_name(ModeKind k);
/* ctbarig's: from the kinetic-energy shares of scenario_linear_modes (tx, ty, tz, rx, ry, rz;
 * a rotation about y goes with bending along z, about z with bending along y). */
ModeKind export_mode_kind_of_shares(const double share[6]);
/* CalculiX's: from the free end's motion in mode `mode` (0-based): the hub's translation along
 * ex, ey, ez and the end's twist times the probes' half distance. 0 or -1. */
int export_ccx_mode_kind(const CcxExport *x, const CcxMeshInfo *info, const char *dat_path, int mode,
                         ModeKind *kind, char *err, size_t errlen);

#endif
