/* export_ccx.c: Model -> CcxBeamJob. The stations are the regions' own profiles at their
 * positions, so the shell model interpolates exactly what the beam elements sample. */
#include "ccx/export_ccx.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static int add_station(CcxStation *station, int max, int *n, double s, const Profile *p) {
  if (*n > 0 && fabs(station[*n - 1].s - s) < 1e-12) return 0; /* shared by two regions */
  if (*n >= max) return -1;
  CcxStation *st = &station[(*n)++];
  memset(st, 0, sizeof *st);
  st->s = s;
  st->n = p->n;
  st->closed = p->closed;
  for (int i = 0; i < p->n; i++) {
    st->y[i] = p->y[i];
    st->z[i] = p->z[i];
    st->t[i] = p->t[i];
  }
  return 0;
}

int export_ccx_stations(const ModelBeam *b, CcxStation *station, int max, int *n, char *err, size_t errlen) {
  int full = 0;
  *n = 0;
  for (int r = 0; r < b->nregion; r++) {
    const ModelRegion *g = &b->region[r];
    if (g->nstation == 1) {
      full |= add_station(station, max, n, g->s0, &g->station[0]) || add_station(station, max, n, g->s1, &g->station[0]);
    } else {
      for (int k = 0; k < g->nstation; k++)
        full |= add_station(station, max, n, g->s0 + (g->s1 - g->s0) * k / (g->nstation - 1), &g->station[k]);
    }
  }
  if (full) {
    snprintf(err, errlen, "export-ccx: %s has more than %d stations", b->name, max);
    return -1;
  }
  return 0;
}

int export_ccx_beam_shell(const ModelBeam *b, double mesh_size, CcxStation *station, CcxBeamJob *j, char *err,
                          size_t errlen) {
  if (export_ccx_stations(b, station, CCX_EXPORT_STATIONS, &j->nstation, err, errlen)) return -1;
  j->station = station;
  v3_copy(j->origin, b->frame.p);
  q_axis(j->ex, b->frame.q, 0);
  q_axis(j->ey, b->frame.q, 1);
  q_axis(j->ez, b->frame.q, 2);
  j->E = b->E;
  j->nu = b->nu;
  j->density = b->density;
  j->mesh_size = mesh_size;
  return 0;
}

int export_ccx_job(const Model *m, int nmodes, double mesh_size, CcxExport *x, char *err, size_t errlen) {
  memset(x, 0, sizeof *x);
  x->beam = -1;
  for (int b = 0; b < m->nbeam && x->beam < 0; b++)
    if (m->beam[b].thin_walled) x->beam = b;
  if (x->beam < 0) {
    snprintf(err, errlen, "the model has no torsion beam to export");
    return -1;
  }
  const ModelBeam *b = &m->beam[x->beam];
  const int start = b->first_body, end = b->first_body + b->elements;
  for (int i = 0; i < m->nbody; i++)
    if (m->body[i].fixed != (i == start)) {
      snprintf(err, errlen, "export-ccx needs exactly one support, a clamp at %s.start", b->name);
      return -1;
    }
  CcxBeamJob *j = &x->job;
  if (export_ccx_beam_shell(b, mesh_size, x->station, j, err, errlen)) return -1;
  pose_apply(j->hub, &m->body[end].pose0, m->body[end].anchor); /* on the axis */
  /* the deck clamps the start (all dofs: warping restrained) and leaves a warping-free end free */
  if (m->body[start].warping_free) {
    snprintf(err, errlen, "export-ccx: the deck clamps %s.start, which restrains its warping, but the model leaves it "
             "free to warp (warping: {start: free})", b->name);
    return -1;
  }
  j->free_end = m->body[end].warping_free;
  j->nmodes = nmodes;
  if (nmodes > 0) return 0;
  if (m->test.type != TEST_STATIC_LOAD || m->nload == 0) {
    snprintf(err, errlen, "export-ccx: a static test needs loads (or use --modes N)");
    return -1;
  }
  for (int l = 0; l < m->nload; l++) {
    if (m->load[l].body != end) {
      snprintf(err, errlen, "export-ccx: every load must act on %s.end", b->name);
      return -1;
    }
    v3_add(j->force, j->force, m->load[l].force);
    v3_add(j->moment, j->moment, m->load[l].moment);
  }
  x->load_is_moment = m->test.probe_is_rotation;
  v3_copy(x->load_dir, m->test.probe_dir);
  return 0;
}

int export_ccx_result(const CcxExport *x, const CcxMeshInfo *info, const char *dat_path, double *value,
                      char *err, size_t errlen) {
  double u[3], twist;
  if (ccx_read_beam_result(dat_path, &x->job, info, u, &twist, err, errlen)) return -1;
  if (x->load_is_moment) {
    /* twist is about ex; the KPI is about the moment's direction */
    *value = twist * v3_dot(x->job.ex, x->load_dir);
  } else {
    *value = v3_dot(u, x->load_dir);
  }
  return 0;
}

const char *export_mode_kind_name(ModeKind k) {
  static const char *const names[] = {"axial", "lateral (y) bending", "vertical (z) bending", "torsion"};
  return names[k];
}

static ModeKind largest(const double w[4]) {
  int best = 0;
  for (int k = 1; k < 4; k++)
    if (w[k] > w[best]) best = k;
  return (ModeKind)best;
}

ModeKind export_mode_kind_of_shares(const double share[6]) {
  const double w[4] = {share[0], share[1] + share[5], share[2] + share[4], share[3]};
  return largest(w);
}

int export_ccx_mode_kind(const CcxExport *x, const CcxMeshInfo *info, const char *dat_path, int mode,
                         ModeKind *kind, char *err, size_t errlen) {
  double u[3], twist, d[3];
  if (ccx_read_beam_block(dat_path, mode, &x->job, info, u, &twist, err, errlen)) return -1;
  v3_sub(d, info->probe_xyz[1], info->probe_xyz[0]);
  v3_axpy(d, -v3_dot(d, x->job.ex), x->job.ex);
  const double w[4] = {fabs(v3_dot(u, x->job.ex)), fabs(v3_dot(u, x->job.ey)), fabs(v3_dot(u, x->job.ez)),
                       fabs(twist) * 0.5 * v3_norm(d)};
  *kind = largest(w);
  return 0;
}
