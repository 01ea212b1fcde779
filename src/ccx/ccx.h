/* ccx.h: the CalculiX cross-check of a torsion beam. The same beam the Timoshenko elements
 * model is written as an S8R shell model on the profile midlines (clamped at s = 0, loaded
 * through a rigid spider of B32 beams at s = L), run with `ccx`, and read back from the .dat.
 * Plain geometry in, plain numbers out: no dependency on the model layer.
 *
 * Conventions (all SI): a profile point (y, z) of a station at axial position s is the world
 * point origin + s ex + y ey + z ez. Between consecutive stations every profile point and every
 * segment thickness is interpolated linearly in s. Node ids are 1-based ccx node numbers. */
#ifndef CTBARIG_OUTPUT_CCX_H
#define CTBARIG_OUTPUT_CCX_H

#include <stddef.h>
#include <stdio.h>

#define CCX_MAX_POINTS 64
/* Spoke factor used when CcxBeamJob.spoke_stiffness_factor is 0. */
#define CCX_SPOKE_FACTOR_DEFAULT 1e4
/* Spoke factor of the whole-CTBA deck's spiders (toe needs them stiffer: export_ccx_ctba.c). */
#define CCX_CTBA_SPOKE_FACTOR 1e5

typedef struct {
  double s;                      /* m, axial position from the start end (s of first station = 0) */
  int n;                         /* midline points of the profile, >= 2 (>= 3 if closed) */
  double y[CCX_MAX_POINTS], z[CCX_MAX_POINTS]; /* m, profile midline in the beam's section plane */
  double t[CCX_MAX_POINTS];      /* m, thickness of segment i (point i -> i+1; closed: n segments) */
  int closed;                    /* 1: segment n-1 joins point n-1 back to point 0 */
} CcxStation;

typedef struct {
  double origin[3];              /* world position of the beam axis at s = 0, m */
  double ex[3], ey[3], ez[3];    /* orthonormal beam frame in world: axis along ex; profile (y, z)
                                    coordinates are along ey, ez */
  int nstation;                  /* >= 2, strictly increasing s; between consecutive stations the
                                    profile is interpolated point by point (same n and closed) */
  const CcxStation *station;
  double E, nu, density;         /* Pa, -, kg/m^3 (density > 0 required when nmodes > 0) */
  double mesh_size;              /* target element edge length, m (axial and along the profile) */
  double hub[3];                 /* world point of the loaded end's reference node (on the s = L
                                    end), m; within mesh_size/1000 of a node of that end section
                                    (e.g. a V's apex) the hub IS that node (no spoke to it) */
  double force[3], moment[3];    /* N, N m at the hub, world (static analysis) */
  int nmodes;                    /* 0: one static step; > 0: *FREQUENCY with this many modes, no load */
  int free_end;                  /* ccx_write_beam: 1 leaves the s = L end free (free to warp): no
                                    spider, no hub node; the load at the hub goes on the end row as
                                    consistent nodal forces (see ccx_write_beam), and the end's
                                    motion is the section's rigid-body fit (ccx_read_beam_block) */
  int hold_section_plane;        /* ccx_write_beam: 1 holds every interior corner row of the mesh
                                    rigid in its own plane (*EQUATION): the section cannot distort,
                                    it warps freely; a diagnostic (what distortion costs) */
  int bare_ends;                 /* ccx_write_shell_beam only: 1 writes neither hubs nor spiders and
                                    lists the end rows' nodes in CcxShellParts.end_node, for the
                                    caller to tie (the NLGEOM whole-axle deck, ccx_ctba.c) */
  double spoke_stiffness_factor; /* f: every spoke is a massless solid circular B32 beam of radius
                                    t_max (largest sheet thickness of the job) and modulus f E, so
                                    EA = f E pi t_max^2, EI = f E pi t_max^4 / 4, GJ = f G pi t_max^4/2.
                                    0 means CCX_SPOKE_FACTOR_DEFAULT (1e4); 1e4 -> 1e5 changes the
                                    tube results by < 0.015 % (tests/test_ccx.c); much above 1e5
                                    the solve starts to lose digits */
} CcxBeamJob;

#define CCX_MAX_END_NODES 1024
typedef struct {
  int nodes, elements;           /* counts of the written mesh (shell + hub + spokes) */
  int hub_node;                  /* node id of the hub */
  int probe_nodes[2];            /* two nodes on the loaded end section, far apart, for the twist */
  double probe_xyz[2][3];        /* their undeformed world positions, m */
  int axial_divisions;           /* S8R elements along the beam */
  int profile_divisions;         /* S8R elements around the profile */
  int free_end;                  /* the job's free_end: no hub node (hub_node 0); the end row's nodes,
                                    their undeformed world positions and edge weights (m^2, the
                                    consistent weights t ds) follow, for the section fit */
  int nend;
  int end_node[CCX_MAX_END_NODES];
  double end_xyz[CCX_MAX_END_NODES][3];
  double end_w[CCX_MAX_END_NODES];
  double hub_xyz[3];             /* the hub point (job->hub) */
} CcxMeshInfo;

/* Writes the deck: S8R shells on the profile midlines (structured mesh: axial divisions x
 * divisions per profile segment, each sized from mesh_size; thickness per element, interpolated
 * at the element's mid-length, grouped into one *SHELL SECTION per distinct value), the s = 0
 * end clamped (all its nodes, dofs 1-6), the s = L end made rigid by a spider of stiff B32
 * beams from the hub node to every node of that end section, the load as *CLOAD on the hub
 * (dofs 1-3 forces, 4-6 moments, world axes) and *NODE PRINT U for the node set NOUT (the hub
 * and every shell node); for nmodes > 0 a *FREQUENCY step instead (eigenvalues go to the .dat).
 * With job->free_end the s = L end is left free (a free end is free to warp): no spider and
 * no hub; the hub's force F and moment M are moved to the end section's centroid C (of the
 * edge weights t ds) and written as *CLOAD on every node of the end row, f_i = w_i sigma_i
 * with the consistent (Simpson) weights w_i of the S8R edges and the traction
 *   sigma = ex (a + b y + c z) + F_perp / A + k ex x (x - C)
 * (Navier's axial stress of F . ex and the bending moments, which has no bimoment; the
 * transverse force as a uniform shear; the torque about the axis through C as a rigid
 * rotation's field), whose resultant is exactly F and M; the node sets NOUT and NPROBE are
 * then the shell nodes and the end row.
 * The same job always gives the same bytes. info may be NULL. 0, or -1 with a message. */
int ccx_write_beam(FILE *f, const CcxBeamJob *job, CcxMeshInfo *info, char *err, size_t errlen);

/* dir/job.inp opened for writing (its path into path), or NULL with a message. */
FILE *ccx_deck_open(const char *dir, const char *job, char *path, size_t len, char *err, size_t errlen);
/* Closes a deck opened by ccx_deck_open; rc is the writer's result, a failed close makes it -1. */
int ccx_deck_close(FILE *f, const char *path, int rc, char *err, size_t errlen);

/* ccx_write_beam into dir/job.inp. */
int ccx_write_beam_file(const char *dir, const char *job, const CcxBeamJob *bj, CcxMeshInfo *info,
                        char *err, size_t errlen);

/* The shell beam as one part of a larger deck (ccx_ctba.c): the same S8R mesh as
 * ccx_write_beam, but both ends made rigid by spiders (node sets NSPOKES / NSPOKEE, element
 * sets ESPOKES1/2 / ESPOKEE1/2) to two separate hub nodes (set NHUB): hub[0] at hub0 (on the
 * s = 0 end), hub[1] at job->hub (s = L); then the materials SHEET and SPOKE and the shell
 * sections. No boundary conditions, no step, no load (job->force, moment and nmodes are not
 * used). Shell elements are the set ESHELL. Neither hub may lie on a shell node. */
typedef struct {
  int hub[2];                    /* node ids of the hubs at s = 0 and s = L (0 with bare_ends) */
  int nend;                      /* bare_ends: nodes per end row, and their ids at s = 0 and s = L */
  int end_node[2][CCX_MAX_END_NODES];
  int next_node, next_element;   /* the first ids the rest of the deck may use */
  int axial_divisions, profile_divisions;
  int shell_nodes, shell_elements;
} CcxShellParts;

int ccx_write_shell_beam(FILE *f, const CcxBeamJob *job, const double hub0[3], CcxShellParts *parts, char *err,
                         size_t errlen);

/* Runs `ccx -i JOB` in dir (JOB without .inp) with OMP_NUM_THREADS=1 (deterministic);
 * stdout/stderr go to dir/JOB.log. The executable is $CTBARIG_CCX if set, else `ccx` from PATH.
 * Fails with a message if ccx is missing, exits non-zero, or the log shows an *ERROR, no
 * convergence, or no "Job finished". 0 or -1. */
int ccx_run(const char *dir, const char *job, char *err, size_t errlen);

/* Reads the displacements (m, world) of the listed nodes from the .dat file: the last
 * "displacements (vx,vy,vz)" block (last increment of the last step). 0 or -1. */
int ccx_read_displacements(const char *dat_path, int n, const int *nodes, double (*u)[3], char *err,
                           size_t errlen);

/* The same from displacement block `which` (0-based; -1 the last): with *FREQUENCY, block k is
 * the shape of mode k + 1 at the hub and the probes (set NPROBE). 0 or -1. */
int ccx_read_displacement_block(const char *dat_path, int which, int n, const int *nodes, double (*u)[3],
                                char *err, size_t errlen);

/* The rows of the listed nodes from the block of `kind` ("displacements" for *NODE PRINT U,
 * "forces" for RF) that ccx printed for node set `set` at total time `time` (the last such
 * block: the last increment that ended at that time; a static step k of length 1 ends at
 * time k). 0, or -1 with a message when the block or a node is missing. */
int ccx_read_set_block(const char *dat_path, const char *kind, const char *set, double time, int n, const int *nodes,
                       double (*v)[3], char *err, size_t errlen);

/* Reads the first n eigenfrequencies (Hz, the "CYCLES/TIME" column) from the .dat file. 0 or -1. */
int ccx_read_frequencies(const char *dat_path, int n, double *hz, char *err, size_t errlen);

/* Convenience for callers: the hub displacement (m, world) and the twist angle (rad) about ex
 * of the loaded end, right-handed about ex, from the two probe nodes (small rotation:
 * theta = ex . (d x du) / |d_perp|^2, d = probe 1 - probe 0 undeformed, d_perp its part normal
 * to ex). Either output may be NULL. 0 or -1. */
int ccx_read_beam_result(const char *dat_path, const CcxBeamJob *job, const CcxMeshInfo *info,
                         double hub_u[3], double *twist, char *err, size_t errlen);

/* The same from displacement block `which` (0-based, -1 the last): with *FREQUENCY, the shape
 * of mode which + 1 at the free end. With info->free_end (no hub node) the end's motion is the
 * weighted least-squares rigid-body fit of the end row's displacements, u_i = u_hub + w x
 * (x_i - hub) (the warping, orthogonal to 1, y, z, drops out): hub_u = u_hub, twist = w . ex. */
int ccx_read_beam_block(const char *dat_path, int which, const CcxBeamJob *job, const CcxMeshInfo *info,
                        double hub_u[3], double *twist, char *err, size_t errlen);

#endif
