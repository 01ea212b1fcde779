/* ccx.c: the CalculiX (ccx 2.20) cross-check of a torsion beam, written from plain geometry.
 *
 * The beam is meshed as S8R shells on the profile midlines: a structured grid of axial
 * divisions x divisions per profile segment, on a "half grid" of rows and columns where every
 * even/even point is an element corner and every even/odd or odd/even point a mid-side node
 * (odd/odd points are not nodes: S8R is serendipity). The s = 0 row is clamped (dofs 1-6,
 * which makes ccx tie each expanded shell node rigidly); the s = L row is made rigid by a
 * spider of stiff, massless B32 beams from one hub node to every node of that row, and the
 * load goes on the hub as *CLOAD. src/README.md ("CalculiX facts") says why not *RIGID BODY or
 * *COUPLING. A free end (job->free_end: free to warp, as a cantilever's tip is) has no spider:
 * its load is written as consistent nodal forces on the end row (end_loads). The .dat is read
 * back: displacements of node sets, eigenfrequencies. A diagnostic variant
 * (job->hold_section_plane) holds every interior corner row rigid in its own plane by *EQUATION,
 * the section's distortion prevented and its warping left free (write_plane_holds).
 *
 * Everything is printed with %.10g from values computed in a fixed order, so one job always
 * gives the same deck bytes. */
#include "ccx/ccx.h"

#include <errno.h>
#include <fcntl.h>
#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#define CCX_MAX_NODES 4000000L /* guard against absurd mesh sizes */
#define CCX_SPOKE_SHARE 0.7    /* spokes with |cos(spoke, ex)| below this use ex as 1-direction */
#define CCX_HUB_MERGE 1e-3     /* a hub this close (x mesh_size) to an end-section node is that node */

/* ---------------------------------------------------------------- small vector helpers */

static double dot3(const double a[3], const double b[3]) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
static double norm3(const double a[3]) { return sqrt(dot3(a, a)); }
static double nz(double v) { return v == 0.0 ? 0.0 : v; } /* never print "-0" */
static double lerp(double a, double b, double v) { return a + v * (b - a); }

static int finite3(const double a[3]) { return isfinite(a[0]) && isfinite(a[1]) && isfinite(a[2]); }

/* ---------------------------------------------------------------- validation */

static int nseg_of(const CcxStation *st) { return st->closed ? st->n : st->n - 1; }

static int check_station(const CcxStation *st, int k, char *err, size_t errlen) {
  if (st->n < 2 || st->n > CCX_MAX_POINTS) {
    snprintf(err, errlen, "ccx: station %d: %d profile points (need 2..%d)", k, st->n, CCX_MAX_POINTS);
    return -1;
  }
  if (st->closed && st->n < 3) {
    snprintf(err, errlen, "ccx: station %d: a closed profile needs at least 3 points, has %d", k, st->n);
    return -1;
  }
  if (!isfinite(st->s)) {
    snprintf(err, errlen, "ccx: station %d: s is not finite", k);
    return -1;
  }
  for (int i = 0; i < st->n; i++)
    if (!isfinite(st->y[i]) || !isfinite(st->z[i])) {
      snprintf(err, errlen, "ccx: station %d: point %d is not finite", k, i);
      return -1;
    }
  for (int i = 0; i < nseg_of(st); i++) {
    const int j = (i + 1) % st->n;
    if (!(st->t[i] > 0.0) || !isfinite(st->t[i])) {
      snprintf(err, errlen, "ccx: station %d: thickness of segment %d is %g (must be > 0)", k, i, st->t[i]);
      return -1;
    }
    if (hypot(st->y[j] - st->y[i], st->z[j] - st->z[i]) <= 1e-9) {
      snprintf(err, errlen, "ccx: station %d: segment %d (points %d-%d) has zero length", k, i, i, j);
      return -1;
    }
  }
  return 0;
}

static int check_frame(const CcxBeamJob *job, char *err, size_t errlen) {
  const double *e[3] = {job->ex, job->ey, job->ez};
  if (!finite3(job->origin) || !finite3(job->hub) || !finite3(job->force) || !finite3(job->moment)) {
    snprintf(err, errlen, "ccx: origin, hub, force and moment must be finite");
    return -1;
  }
  for (int a = 0; a < 3; a++)
    for (int b = a; b < 3; b++) {
      const double d = dot3(e[a], e[b]) - (a == b ? 1.0 : 0.0);
      if (!(fabs(d) <= 1e-6)) {
        snprintf(err, errlen, "ccx: beam frame ex, ey, ez is not orthonormal (e%c . e%c off by %.3g)",
                 "xyz"[a], "xyz"[b], d);
        return -1;
      }
    }
  return 0;
}

static int check_job(const CcxBeamJob *job, char *err, size_t errlen) {
  if (!job || !job->station || job->nstation < 2) {
    snprintf(err, errlen, "ccx: a beam needs at least 2 stations, got %d", job && job->station ? job->nstation : 0);
    return -1;
  }
  if (check_frame(job, err, errlen)) return -1;
  const CcxStation *st = job->station;
  if (!(fabs(st[0].s) <= 1e-9)) {
    snprintf(err, errlen, "ccx: the first station must be at s = 0, is at %g m", st[0].s);
    return -1;
  }
  for (int k = 0; k < job->nstation; k++) {
    if (check_station(&st[k], k, err, errlen)) return -1;
    if (k == 0) continue;
    if (st[k].n != st[0].n || !st[k].closed != !st[0].closed) {
      snprintf(err, errlen,
               "ccx: station %d has a different profile topology (%d points, %s) than station 0 "
               "(%d points, %s); interpolation needs the same",
               k, st[k].n, st[k].closed ? "closed" : "open", st[0].n, st[0].closed ? "closed" : "open");
      return -1;
    }
    if (!(st[k].s > st[k - 1].s)) {
      snprintf(err, errlen, "ccx: station s must be strictly increasing: station %d at %g m, station %d at %g m",
               k - 1, st[k - 1].s, k, st[k].s);
      return -1;
    }
  }
  if (!(job->mesh_size > 0.0) || !isfinite(job->mesh_size)) {
    snprintf(err, errlen, "ccx: mesh_size must be > 0, is %g m", job->mesh_size);
    return -1;
  }
  if (!(job->E > 0.0) || !isfinite(job->E) || !(job->nu > -1.0 && job->nu < 0.5)) {
    snprintf(err, errlen, "ccx: material needs E > 0 and -1 < nu < 0.5 (E = %g Pa, nu = %g)", job->E, job->nu);
    return -1;
  }
  if (job->nmodes < 0) {
    snprintf(err, errlen, "ccx: nmodes must be >= 0, is %d", job->nmodes);
    return -1;
  }
  if (!(job->density >= 0.0) || !isfinite(job->density) || (job->nmodes > 0 && !(job->density > 0.0))) {
    snprintf(err, errlen, "ccx: density must be %s, is %g kg/m^3", job->nmodes > 0 ? "> 0 for a frequency analysis" : ">= 0",
             job->density);
    return -1;
  }
  if (!(job->spoke_stiffness_factor >= 0.0) || !isfinite(job->spoke_stiffness_factor)) {
    snprintf(err, errlen, "ccx: spoke_stiffness_factor must be > 0 (or 0 for the default), is %g",
             job->spoke_stiffness_factor);
    return -1;
  }
  return 0;
}

/* ---------------------------------------------------------------- mesh */

typedef struct {
  const CcxBeamJob *job;
  int nseg, closed;
  int np;         /* profile elements */
  int na;         /* axial elements */
  int nc, nr;     /* half-grid columns, rows */
  int *segdiv;    /* [nseg] profile elements per segment */
  int *col_seg;   /* [nc] segment of a half-grid column */
  double *col_u;  /* [nc] parameter 0..1 along that segment */
  int *row_int;   /* [nr] station interval of a half-grid row */
  double *row_v;  /* [nr] parameter 0..1 in that interval */
  int *id;        /* [nr * nc] node id, 0 where no node */
  int nshell;     /* shell nodes */
  double tmax;    /* largest sheet thickness */
} Mesh;

static void mesh_free(Mesh *m) {
  free(m->segdiv);
  free(m->col_seg);
  free(m->col_u);
  free(m->row_int);
  free(m->row_v);
  free(m->id);
}

static int divisions(double len, double h) {
  const double d = ceil(len / h - 1e-9);
  return d < 1.0 ? 1 : (int)d;
}

static int mesh_build(Mesh *m, const CcxBeamJob *job, char *err, size_t errlen) {
  const CcxStation *st = job->station;
  memset(m, 0, sizeof *m);
  m->job = job;
  m->closed = st[0].closed != 0;
  m->nseg = nseg_of(&st[0]);
  m->segdiv = calloc((size_t)m->nseg, sizeof *m->segdiv);
  if (!m->segdiv) goto oom;
  /* Profile divisions from the longest instance of each segment along the beam. */
  for (int i = 0; i < m->nseg; i++) {
    const int j = (i + 1) % st[0].n;
    double len = 0.0;
    for (int k = 0; k < job->nstation; k++) {
      const double l = hypot(st[k].y[j] - st[k].y[i], st[k].z[j] - st[k].z[i]);
      if (l > len) len = l;
      if (st[k].t[i] > m->tmax) m->tmax = st[k].t[i];
    }
    const double dv = ceil(len / job->mesh_size - 1e-9);
    if (dv > 1e6) {
      snprintf(err, errlen, "ccx: mesh_size %g m is too small for the profile", job->mesh_size);
      return -1;
    }
    m->segdiv[i] = divisions(len, job->mesh_size);
    m->np += m->segdiv[i];
  }
  double na = 0.0;
  for (int k = 0; k + 1 < job->nstation; k++) na += ceil((st[k + 1].s - st[k].s) / job->mesh_size - 1e-9);
  m->nc = m->closed ? 2 * m->np : 2 * m->np + 1;
  if (na * 2.0 * (double)m->nc > (double)CCX_MAX_NODES) {
    snprintf(err, errlen, "ccx: mesh_size %g m gives more than %ld nodes", job->mesh_size, CCX_MAX_NODES);
    return -1;
  }
  m->na = 0;
  for (int k = 0; k + 1 < job->nstation; k++) m->na += divisions(st[k + 1].s - st[k].s, job->mesh_size);
  m->nr = 2 * m->na + 1;
  m->col_seg = malloc((size_t)m->nc * sizeof *m->col_seg);
  m->col_u = malloc((size_t)m->nc * sizeof *m->col_u);
  m->row_int = malloc((size_t)m->nr * sizeof *m->row_int);
  m->row_v = malloc((size_t)m->nr * sizeof *m->row_v);
  m->id = calloc((size_t)m->nr * (size_t)m->nc, sizeof *m->id);
  if (!m->col_seg || !m->col_u || !m->row_int || !m->row_v || !m->id) goto oom;
  int c = 0;
  for (int i = 0; i < m->nseg; i++)
    for (int h = 0; h < 2 * m->segdiv[i]; h++, c++) {
      m->col_seg[c] = i;
      m->col_u[c] = (double)h / (2.0 * m->segdiv[i]);
    }
  if (!m->closed) { /* last column: end of the last segment */
    m->col_seg[c] = m->nseg - 1;
    m->col_u[c] = 1.0;
  }
  int r = 0;
  for (int k = 0; k + 1 < job->nstation; k++) {
    const int nd = 2 * divisions(st[k + 1].s - st[k].s, job->mesh_size);
    for (int h = 0; h < nd; h++, r++) {
      m->row_int[r] = k;
      m->row_v[r] = (double)h / nd;
    }
  }
  m->row_int[r] = job->nstation - 2;
  m->row_v[r] = 1.0;
  int next = 1;
  for (r = 0; r < m->nr; r++)
    for (c = 0; c < m->nc; c++)
      if (!(r % 2 && c % 2)) m->id[r * m->nc + c] = next++;
  m->nshell = next - 1;
  return 0;
oom:
  snprintf(err, errlen, "ccx: out of memory");
  return -1;
}

/* Node id of half-grid point (r, c); columns wrap for a closed profile. */
static int node_at(const Mesh *m, int r, int c) {
  if (m->closed) c %= m->nc;
  return m->id[r * m->nc + c];
}

/* World position of half-grid point (r, c). */
static void point_at(const Mesh *m, int r, int c, double x[3]) {
  const CcxBeamJob *job = m->job;
  const CcxStation *a = &job->station[m->row_int[r]], *b = a + 1;
  const double v = m->row_v[r];
  const int i = m->col_seg[c], j = (i + 1) % a->n;
  const double u = m->col_u[c];
  const double s = lerp(a->s, b->s, v);
  const double yi = lerp(a->y[i], b->y[i], v), zi = lerp(a->z[i], b->z[i], v);
  const double yj = lerp(a->y[j], b->y[j], v), zj = lerp(a->z[j], b->z[j], v);
  const double y = lerp(yi, yj, u), z = lerp(zi, zj, u);
  for (int k = 0; k < 3; k++) x[k] = job->origin[k] + s * job->ex[k] + y * job->ey[k] + z * job->ez[k];
}

/* Thickness of shell element (axial a, profile b): segment thickness interpolated at mid-length. */
static double thickness_at(const Mesh *m, int a, int b) {
  const int r = 2 * a + 1, i = m->col_seg[2 * b + 1];
  const CcxStation *s0 = &m->job->station[m->row_int[r]];
  return lerp(s0->t[i], s0[1].t[i], m->row_v[r]);
}

/* ---------------------------------------------------------------- deck writing */

static void write_list(FILE *f, const int *ids, int n) {
  for (int i = 0; i < n; i++) fprintf(f, "%d%s", ids[i], (i % 10 == 9 || i == n - 1) ? "\n" : ", ");
}

static void write_nodes(FILE *f, const Mesh *m) {
  fprintf(f, "*NODE, NSET=NSHELL\n");
  for (int r = 0; r < m->nr; r++)
    for (int c = 0; c < m->nc; c++) {
      const int id = m->id[r * m->nc + c];
      double x[3];
      if (!id) continue;
      point_at(m, r, c, x);
      fprintf(f, "%d, %.10g, %.10g, %.10g\n", id, nz(x[0]), nz(x[1]), nz(x[2]));
    }
}

static void write_shells(FILE *f, const Mesh *m) {
  fprintf(f, "*ELEMENT, TYPE=S8R, ELSET=ESHELL\n");
  int e = 1;
  for (int a = 0; a < m->na; a++)
    for (int b = 0; b < m->np; b++, e++) {
      const int r = 2 * a, c = 2 * b;
      fprintf(f, "%d, %d, %d, %d, %d, %d, %d, %d, %d\n", e, node_at(m, r, c), node_at(m, r, c + 2),
              node_at(m, r + 2, c + 2), node_at(m, r + 2, c), node_at(m, r, c + 1), node_at(m, r + 1, c + 2),
              node_at(m, r + 2, c + 1), node_at(m, r + 1, c));
    }
}

static int cmp_double(const void *pa, const void *pb) {
  const double a = *(const double *)pa, b = *(const double *)pb;
  return (a > b) - (a < b);
}

/* One *SHELL SECTION per distinct element thickness (sorted), each on its own element set. */
static int write_shell_sections(FILE *f, const Mesh *m, char *err, size_t errlen) {
  const int ne = m->na * m->np;
  double *t = malloc((size_t)ne * sizeof *t), *u = malloc((size_t)ne * sizeof *u);
  int *list = malloc((size_t)ne * sizeof *list);
  if (!t || !u || !list) {
    free(t), free(u), free(list);
    snprintf(err, errlen, "ccx: out of memory");
    return -1;
  }
  for (int a = 0; a < m->na; a++)
    for (int b = 0; b < m->np; b++) t[a * m->np + b] = thickness_at(m, a, b);
  memcpy(u, t, (size_t)ne * sizeof *u);
  qsort(u, (size_t)ne, sizeof *u, cmp_double);
  int nu = 0;
  for (int i = 0; i < ne; i++)
    if (!nu || u[i] != u[nu - 1]) u[nu++] = u[i];
  for (int g = 0; g < nu; g++) {
    int n = 0;
    for (int e = 0; e < ne; e++)
      if (t[e] == u[g]) list[n++] = e + 1;
    fprintf(f, "*ELSET, ELSET=ET%d\n", g + 1);
    write_list(f, list, n);
  }
  for (int g = 0; g < nu; g++)
    fprintf(f, "*SHELL SECTION, ELSET=ET%d, MATERIAL=SHEET\n%.10g\n", g + 1, u[g]);
  free(t), free(u), free(list);
  return 0;
}

/* Column of the node of half-grid row r the hub at hubx sits on (within CCX_HUB_MERGE x
 * mesh_size), or -1. */
static int hub_column(const Mesh *m, int r, const double hubx[3]) {
  const CcxBeamJob *job = m->job;
  for (int c = 0; c < m->nc; c++) {
    double x[3], d[3];
    point_at(m, r, c, x);
    for (int k = 0; k < 3; k++) d[k] = x[k] - hubx[k];
    if (norm3(d) < CCX_HUB_MERGE * job->mesh_size) return c;
  }
  return -1;
}

/* Spider: one B32 (hub, mid, end node) per node of half-grid row r except the one the hub
 * may be merged with (column skip, or -1). The hub sits at hubx. Mid nodes are numbered from
 * *next_node on, elements from *next_elem on (both advanced); the sets are NSPOKE<tag> and
 * ESPOKE<tag>1/2. Two section groups by the 1-direction: ex, or ey for spokes nearly along ex. */
static int write_spider(FILE *f, const Mesh *m, int r, const double hubx[3], int hub, int skip, const char *tag,
                        int *next_node, int *next_elem, char *err, size_t errlen) {
  const CcxBeamJob *job = m->job;
  int *grp = malloc((size_t)m->nc * sizeof *grp);
  if (!grp) {
    snprintf(err, errlen, "ccx: out of memory");
    return -1;
  }
  fprintf(f, "*NODE, NSET=NSPOKE%s\n", tag);
  const int first_mid = *next_node;
  int mid = first_mid;
  for (int c = 0; c < m->nc; c++) {
    double x[3], d[3];
    grp[c] = -1;
    if (c == skip) continue;
    point_at(m, r, c, x);
    for (int k = 0; k < 3; k++) d[k] = x[k] - hubx[k];
    const double len = norm3(d);
    grp[c] = fabs(dot3(d, job->ex)) / len < CCX_SPOKE_SHARE ? 0 : 1;
    fprintf(f, "%d, %.10g, %.10g, %.10g\n", mid++, nz(0.5 * (x[0] + hubx[0])), nz(0.5 * (x[1] + hubx[1])),
            nz(0.5 * (x[2] + hubx[2])));
  }
  const int e0 = *next_elem;
  int count[2] = {0, 0};
  for (int g = 0; g < 2; g++) {
    for (int c = 0; c < m->nc; c++) count[g] += grp[c] == g;
    if (!count[g]) continue;
    fprintf(f, "*ELEMENT, TYPE=B32, ELSET=ESPOKE%s%d\n", tag, g + 1);
    for (int c = 0, k = 0; c < m->nc; c++) {
      if (grp[c] == g) fprintf(f, "%d, %d, %d, %d\n", e0 + k, hub, first_mid + k, node_at(m, r, c));
      k += grp[c] >= 0;
    }
  }
  free(grp);
  for (int g = 0; g < 2; g++) {
    const double *n1 = g == 0 ? job->ex : job->ey;
    if (!count[g]) continue;
    fprintf(f, "*BEAM SECTION, ELSET=ESPOKE%s%d, MATERIAL=SPOKE, SECTION=CIRC\n%.10g\n%.10g, %.10g, %.10g\n", tag,
            g + 1, m->tmax, nz(n1[0]), nz(n1[1]), nz(n1[2]));
  }
  *next_node = mid;
  *next_elem = e0 + count[0] + count[1];
  return 0;
}

/* The two end-section nodes farthest apart normal to ex (first pair found wins). */
static void pick_probes(const Mesh *m, CcxMeshInfo *info) {
  const CcxBeamJob *job = m->job;
  const int r = m->nr - 1;
  double best = -1.0;
  for (int a = 0; a < m->nc; a++)
    for (int b = a + 1; b < m->nc; b++) {
      double xa[3], xb[3], d[3];
      point_at(m, r, a, xa);
      point_at(m, r, b, xb);
      for (int k = 0; k < 3; k++) d[k] = xb[k] - xa[k];
      const double dx = dot3(d, job->ex), d2 = dot3(d, d) - dx * dx;
      if (d2 > best) {
        best = d2;
        info->probe_nodes[0] = node_at(m, r, a);
        info->probe_nodes[1] = node_at(m, r, b);
        memcpy(info->probe_xyz[0], xa, sizeof xa);
        memcpy(info->probe_xyz[1], xb, sizeof xb);
      }
    }
}

static void write_row_set(FILE *f, const Mesh *m, const char *name, int r) {
  fprintf(f, "*NSET, NSET=%s\n", name);
  int n = 0;
  for (int c = 0; c < m->nc; c++, n++) fprintf(f, "%d%s", node_at(m, r, c), (n % 10 == 9 || c == m->nc - 1) ? "\n" : ", ");
}

static void write_materials(FILE *f, const CcxBeamJob *job) {
  const double fac = job->spoke_stiffness_factor > 0.0 ? job->spoke_stiffness_factor : CCX_SPOKE_FACTOR_DEFAULT;
  fprintf(f, "*MATERIAL, NAME=SHEET\n*ELASTIC\n%.10g, %.10g\n", job->E, job->nu);
  if (job->density > 0.0) fprintf(f, "*DENSITY\n%.10g\n", job->density);
  fprintf(f, "** spokes: modulus = %.10g x E, massless\n", fac);
  fprintf(f, "*MATERIAL, NAME=SPOKE\n*ELASTIC\n%.10g, %.10g\n", fac * job->E, job->nu);
  if (job->nmodes > 0) fprintf(f, "*DENSITY\n0\n");
}

static void write_step(FILE *f, const CcxBeamJob *job, int hub) {
  fprintf(f, "*STEP\n");
  if (job->nmodes > 0) {
    /* the mode shapes at the hub and the probes, to tell bending from torsion */
    fprintf(f, "*FREQUENCY\n%d\n*NODE PRINT, NSET=NPROBE\nU\n", job->nmodes);
  } else {
    fprintf(f, "*STATIC\n*CLOAD\n");
    for (int k = 0; k < 3; k++)
      if (job->force[k] != 0.0) fprintf(f, "%d, %d, %.10g\n", hub, k + 1, job->force[k]);
    for (int k = 0; k < 3; k++)
      if (job->moment[k] != 0.0) fprintf(f, "%d, %d, %.10g\n", hub, k + 4, job->moment[k]);
    fprintf(f, "*NODE PRINT, NSET=NOUT\nU\n");
  }
  fprintf(f, "*END STEP\n");
}

/* The end row's nodes, positions and consistent edge weights t ds (Simpson: 1/6, 4/6, 1/6 of
 * each S8R edge's t l) into info. */
static int end_row(const Mesh *m, CcxMeshInfo *info, char *err, size_t errlen) {
  const int r = m->nr - 1, n = m->nc;
  if (n > CCX_MAX_END_NODES) {
    snprintf(err, errlen, "ccx: %d nodes on the free end (at most %d): use a coarser mesh", n, CCX_MAX_END_NODES);
    return -1;
  }
  const CcxStation *last = &m->job->station[m->job->nstation - 1];
  info->nend = n;
  for (int c = 0; c < n; c++) {
    info->end_node[c] = node_at(m, r, c);
    point_at(m, r, c, info->end_xyz[c]);
    info->end_w[c] = 0.0;
  }
  for (int b = 0; b < m->np; b++) {
    const int c0 = 2 * b, c2 = (2 * b + 2) % (m->closed ? m->nc : m->nc + 1);
    double d[3];
    for (int k = 0; k < 3; k++) d[k] = info->end_xyz[c2][k] - info->end_xyz[c0][k];
    const double tl = last->t[m->col_seg[2 * b + 1]] * norm3(d);
    info->end_w[c0] += tl / 6.0;
    info->end_w[2 * b + 1] += 4.0 * tl / 6.0;
    info->end_w[c2] += tl / 6.0;
  }
  return 0;
}

/* The hub's force and moment as consistent nodal forces on the free end row (see ccx.h). */
static int end_loads(FILE *f, const CcxBeamJob *job, const CcxMeshInfo *info, char *err, size_t errlen) {
  const int n = info->nend;
  double A = 0.0, C[3] = {0, 0, 0};
  for (int i = 0; i < n; i++) {
    A += info->end_w[i];
    for (int k = 0; k < 3; k++) C[k] += info->end_w[i] * info->end_xyz[i][k];
  }
  for (int k = 0; k < 3; k++) C[k] /= A;
  double Syy = 0, Szz = 0, Syz = 0;
  for (int i = 0; i < n; i++) {
    double r[3];
    for (int k = 0; k < 3; k++) r[k] = info->end_xyz[i][k] - C[k];
    const double y = dot3(r, job->ey), z = dot3(r, job->ez), w = info->end_w[i];
    Syy += w * y * y, Szz += w * z * z, Syz += w * y * z;
  }
  /* the moment about C: M + (hub - C) x F */
  double d[3], MC[3];
  for (int k = 0; k < 3; k++) d[k] = job->hub[k] - C[k];
  MC[0] = job->moment[0] + d[1] * job->force[2] - d[2] * job->force[1];
  MC[1] = job->moment[1] + d[2] * job->force[0] - d[0] * job->force[2];
  MC[2] = job->moment[2] + d[0] * job->force[1] - d[1] * job->force[0];
  /* axial stress a + b y + c z: its moment about C is (b Syz + c Szz) ey - (b Syy + c Syz) ez */
  const double my = dot3(MC, job->ey), mz = -dot3(MC, job->ez), det = Syy * Szz - Syz * Syz;
  if (!(det > 0.0)) {
    snprintf(err, errlen, "ccx: the free end's section has no bending stiffness one way: cannot place a moment on it");
    return -1;
  }
  const double a = dot3(job->force, job->ex) / A;
  const double b = (mz * Szz - my * Syz) / det, c = (my * Syy - mz * Syz) / det;
  const double fx = dot3(job->force, job->ex);
  double Fp[3];
  for (int k = 0; k < 3; k++) Fp[k] = job->force[k] - fx * job->ex[k];
  const double kt = dot3(MC, job->ex) / (Syy + Szz);
  fprintf(f, "** the load on the free end: consistent nodal forces of Navier's axial stress, a uniform shear\n"
             "** and a rigid rotation's field about the centroid (%.10g, %.10g, %.10g)\n",
          nz(C[0]), nz(C[1]), nz(C[2]));
  for (int i = 0; i < n; i++) {
    double r[3], t[3];
    for (int k = 0; k < 3; k++) r[k] = info->end_xyz[i][k] - C[k];
    const double y = dot3(r, job->ey), z = dot3(r, job->ez), sx = a + b * y + c * z;
    const double rot[3] = {job->ex[1] * r[2] - job->ex[2] * r[1], job->ex[2] * r[0] - job->ex[0] * r[2],
                           job->ex[0] * r[1] - job->ex[1] * r[0]};
    for (int k = 0; k < 3; k++) t[k] = info->end_w[i] * (sx * job->ex[k] + Fp[k] / A + kt * rot[k]);
    for (int k = 0; k < 3; k++)
      if (t[k] != 0.0) fprintf(f, "%d, %d, %.10g\n", info->end_node[i], k + 1, t[k]);
  }
  return 0;
}

/* One *EQUATION: n terms (node, dof 1-3, coefficient), four to a line (ccx reads at most 12
 * entries a line); zero coefficients are left out, and the first (dependent) term is the one of
 * node `dep` with the largest coefficient. */
static void write_equation(FILE *f, const int node[3], const double coef[3][3], int dep) {
  int n = 0, k0 = 0, w = 1;
  for (int k = 1; k < 3; k++)
    if (fabs(coef[dep][k]) > fabs(coef[dep][k0])) k0 = k;
  for (int i = 0; i < 3; i++)
    for (int k = 0; k < 3; k++) n += coef[i][k] != 0.0;
  fprintf(f, "%d\n%d, %d, %.12g", n, node[dep], k0 + 1, coef[dep][k0]);
  for (int i = 0; i < 3; i++)
    for (int k = 0; k < 3; k++)
      if (coef[i][k] != 0.0 && !(i == dep && k == k0))
        fprintf(f, "%s%d, %d, %.12g", w++ % 4 ? ", " : "\n", node[i], k + 1, nz(coef[i][k]));
  fprintf(f, "\n");
}

/* job->hold_section_plane: every interior corner row (the ends are clamped or spidered) moves
 * rigidly in its own plane, u_n = u_A + theta (dz_n, -dy_n) in the profile's (y, z), A and B
 * two anchors of the row (the profile's ends; a closed one's first and middle column), theta
 * from B's motion relative to A and A-B not stretched. The axial (warping) displacement is
 * left free. */
static void write_plane_holds(FILE *f, const Mesh *m) {
  const double *P = m->job->ey, *Q = m->job->ez;
  fprintf(f, "** the section held rigid in its plane at every interior corner row\n*EQUATION\n");
  const int cb = m->closed ? m->nc / 2 : m->nc - 1;
  for (int r = 2; r < m->nr - 1; r += 2) {
    double xa[3], xb[3], x[3], d[3];
    point_at(m, r, 0, xa);
    point_at(m, r, cb, xb);
    for (int k = 0; k < 3; k++) d[k] = xb[k] - xa[k];
    const double yb = dot3(d, P), zb = dot3(d, Q), d2 = yb * yb + zb * zb;
    double R[3];
    for (int k = 0; k < 3; k++) R[k] = (zb * P[k] - yb * Q[k]) / d2;
    const int nodes[3] = {0, node_at(m, r, 0), node_at(m, r, cb)};
    for (int c = 1; c < m->nc; c++) {
      if (c == cb) continue;
      int nn[3] = {node_at(m, r, c), nodes[1], nodes[2]};
      point_at(m, r, c, x);
      for (int k = 0; k < 3; k++) d[k] = x[k] - xa[k];
      const double yn = dot3(d, P), zn = dot3(d, Q);
      double a[3][3], b[3][3];
      for (int k = 0; k < 3; k++) {
        a[0][k] = P[k], a[1][k] = -P[k] + zn * R[k], a[2][k] = -zn * R[k];
        b[0][k] = Q[k], b[1][k] = -Q[k] - yn * R[k], b[2][k] = yn * R[k];
      }
      write_equation(f, nn, a, 0);
      write_equation(f, nn, b, 0);
    }
    double sAB[3][3] = {{0}};
    for (int k = 0; k < 3; k++) sAB[2][k] = yb * P[k] + zb * Q[k], sAB[1][k] = -sAB[2][k];
    write_equation(f, nodes, sAB, 2);
  }
}

/* The deck of a beam whose s = L end is free (job->free_end): no hub, no spider. */
static int write_free_end_beam(FILE *f, const CcxBeamJob *job, const Mesh *m, CcxMeshInfo *info, char *err,
                               size_t errlen) {
  info->free_end = 1;
  info->hub_node = 0;
  memcpy(info->hub_xyz, job->hub, sizeof info->hub_xyz);
  if (end_row(m, info, err, errlen)) return -1;
  fprintf(f, "*HEADING\nctbarig torsion beam, S8R shell cross-check\n");
  fprintf(f, "** %d axial x %d profile S8R elements, the s = L end free (free to warp: no spider)\n", m->na, m->np);
  write_nodes(f, m);
  write_shells(f, m);
  info->nodes = m->nshell;
  info->elements = m->na * m->np;
  write_row_set(f, m, "NCLAMP", 0);
  write_row_set(f, m, "NEND", m->nr - 1);
  fprintf(f, "*NSET, NSET=NOUT\nNSHELL\n*NSET, NSET=NPROBE\nNEND\n");
  write_materials(f, job);
  if (write_shell_sections(f, m, err, errlen)) return -1;
  if (job->hold_section_plane) write_plane_holds(f, m);
  fprintf(f, "*BOUNDARY\nNCLAMP, 1, 6\n*STEP\n");
  if (job->nmodes > 0) {
    fprintf(f, "*FREQUENCY\n%d\n*NODE PRINT, NSET=NPROBE\nU\n", job->nmodes);
  } else {
    fprintf(f, "*STATIC\n*CLOAD\n");
    if (end_loads(f, job, info, err, errlen)) return -1;
    fprintf(f, "*NODE PRINT, NSET=NOUT\nU\n");
  }
  fprintf(f, "*END STEP\n");
  return 0;
}

int ccx_write_beam(FILE *f, const CcxBeamJob *job, CcxMeshInfo *info, char *err, size_t errlen) {
  Mesh m;
  CcxMeshInfo local;
  if (!info) info = &local;
  memset(info, 0, sizeof *info);
  if (check_job(job, err, errlen)) return -1;
  if (mesh_build(&m, job, err, errlen)) {
    mesh_free(&m);
    return -1;
  }
  info->axial_divisions = m.na;
  info->profile_divisions = m.np;
  pick_probes(&m, info);
  if (job->free_end) {
    int rc = write_free_end_beam(f, job, &m, info, err, errlen);
    mesh_free(&m);
    if (!rc && ferror(f)) {
      snprintf(err, errlen, "ccx: write failed");
      rc = -1;
    }
    return rc;
  }
  const int skip = hub_column(&m, m.nr - 1, job->hub), hub = skip >= 0 ? node_at(&m, m.nr - 1, skip) : m.nshell + 1;
  info->hub_node = hub;
  info->axial_divisions = m.na;
  info->profile_divisions = m.np;
  pick_probes(&m, info);
  fprintf(f, "*HEADING\nctbarig torsion beam, S8R shell cross-check\n");
  fprintf(f, "** %d axial x %d profile S8R elements, spider of %d B32 spokes to hub node %d\n", m.na, m.np,
          m.nc - (skip >= 0), hub);
  write_nodes(f, &m);
  if (skip < 0)
    fprintf(f, "*NODE, NSET=NHUB\n%d, %.10g, %.10g, %.10g\n", hub, nz(job->hub[0]), nz(job->hub[1]), nz(job->hub[2]));
  else
    fprintf(f, "** the hub is end-section node %d\n*NSET, NSET=NHUB\n%d\n", hub, hub);
  write_shells(f, &m);
  int next_node = m.nshell + (skip < 0 ? 2 : 1), next_elem = m.na * m.np + 1;
  int rc = write_spider(f, &m, m.nr - 1, job->hub, hub, skip, "", &next_node, &next_elem, err, errlen);
  info->nodes = next_node - 1;
  info->elements = next_elem - 1;
  if (!rc) {
    write_row_set(f, &m, "NCLAMP", 0);
    write_row_set(f, &m, "NEND", m.nr - 1);
    fprintf(f, "*NSET, NSET=NOUT\nNHUB, NSHELL\n");
    fprintf(f, "*NSET, NSET=NPROBE\nNHUB, %d, %d\n", info->probe_nodes[0], info->probe_nodes[1]);
    write_materials(f, job);
    rc = write_shell_sections(f, &m, err, errlen);
  }
  if (!rc) {
    if (job->hold_section_plane) write_plane_holds(f, &m);
    fprintf(f, "*BOUNDARY\nNCLAMP, 1, 6\n");
    write_step(f, job, hub);
  }
  mesh_free(&m);
  if (!rc && ferror(f)) {
    snprintf(err, errlen, "ccx: write failed");
    rc = -1;
  }
  return rc;
}

FILE *ccx_deck_open(const char *dir, const char *job, char *path, size_t len, char *err, size_t errlen) {
  snprintf(path, len, "%s/%s.inp", dir, job);
  FILE *f = fopen(path, "w");
  if (!f) snprintf(err, errlen, "%s: cannot write: %s", path, strerror(errno));
  return f;
}

int ccx_deck_close(FILE *f, const char *path, int rc, char *err, size_t errlen) {
  if (fclose(f) != 0 && !rc) {
    snprintf(err, errlen, "%s: write failed: %s", path, strerror(errno));
    rc = -1;
  }
  return rc;
}

int ccx_write_beam_file(const char *dir, const char *job, const CcxBeamJob *bj, CcxMeshInfo *info, char *err,
                        size_t errlen) {
  char path[4096];
  FILE *f = ccx_deck_open(dir, job, path, sizeof path, err, errlen);
  return f ? ccx_deck_close(f, path, ccx_write_beam(f, bj, info, err, errlen), err, errlen) : -1;
}

int ccx_write_shell_beam(FILE *f, const CcxBeamJob *job, const double hub0[3], CcxShellParts *parts, char *err,
                         size_t errlen) {
  Mesh m;
  memset(parts, 0, sizeof *parts);
  if (check_job(job, err, errlen)) return -1;
  if (!finite3(hub0)) {
    snprintf(err, errlen, "ccx: the start hub must be finite");
    return -1;
  }
  if (mesh_build(&m, job, err, errlen)) {
    mesh_free(&m);
    return -1;
  }
  const double *hubx[2] = {hub0, job->hub};
  const int row[2] = {0, m.nr - 1};
  if (job->bare_ends) {
    if (m.nc > CCX_MAX_END_NODES) {
      snprintf(err, errlen, "ccx: %d nodes per end row (at most %d): use a coarser mesh", m.nc, CCX_MAX_END_NODES);
      mesh_free(&m);
      return -1;
    }
    parts->nend = m.nc;
    for (int e = 0; e < 2; e++)
      for (int c = 0; c < m.nc; c++) parts->end_node[e][c] = node_at(&m, row[e], c);
  }
  for (int e = 0; e < 2 && !job->bare_ends; e++)
    if (hub_column(&m, row[e], hubx[e]) >= 0) {
      snprintf(err, errlen, "ccx: the hub at the %s end lies on a shell node; a whole-axle deck needs it off the sheet",
               e ? "s = L" : "s = 0");
      mesh_free(&m);
      return -1;
    }
  parts->axial_divisions = m.na;
  parts->profile_divisions = m.np;
  parts->shell_nodes = m.nshell;
  parts->shell_elements = m.na * m.np;
  write_nodes(f, &m);
  int next_node = m.nshell + 1, next_elem = m.na * m.np + 1;
  if (!job->bare_ends) {
    parts->hub[0] = m.nshell + 1;
    parts->hub[1] = m.nshell + 2;
    next_node = m.nshell + 3;
    fprintf(f, "*NODE, NSET=NHUB\n");
    for (int e = 0; e < 2; e++)
      fprintf(f, "%d, %.10g, %.10g, %.10g\n", parts->hub[e], nz(hubx[e][0]), nz(hubx[e][1]), nz(hubx[e][2]));
  }
  write_shells(f, &m);
  static const char *const tags[2] = {"S", "E"};
  int rc = 0;
  for (int e = 0; e < 2 && !rc && !job->bare_ends; e++)
    rc = write_spider(f, &m, row[e], hubx[e], parts->hub[e], -1, tags[e], &next_node, &next_elem, err, errlen);
  if (!rc) {
    write_materials(f, job);
    rc = write_shell_sections(f, &m, err, errlen);
  }
  parts->next_node = next_node;
  parts->next_element = next_elem;
  mesh_free(&m);
  if (!rc && ferror(f)) {
    snprintf(err, errlen, "ccx: write failed");
    rc = -1;
  }
  return rc;
}

/* ---------------------------------------------------------------- running ccx */

/* Full path of an executable: as given if it has a '/', else searched in PATH. */
static int find_exe(const char *name, char *out, size_t len) {
  if (strchr(name, '/')) {
    snprintf(out, len, "%s", name);
    return access(out, X_OK) == 0 ? 0 : -1;
  }
  const char *p = getenv("PATH");
  if (!p) p = "/usr/bin:/bin";
  while (*p) {
    const char *q = strchr(p, ':');
    const size_t n = q ? (size_t)(q - p) : strlen(p);
    snprintf(out, len, "%.*s/%s", (int)n, n ? p : ".", name);
    struct stat sb;
    if (stat(out, &sb) == 0 && S_ISREG(sb.st_mode) && access(out, X_OK) == 0) return 0;
    p += n;
    if (*p == ':') p++;
  }
  return -1;
}

/* Looks through the log for failure markers; 0 if it shows a finished, clean job. */
static int check_log(const char *log, char *err, size_t errlen) {
  FILE *f = fopen(log, "r");
  if (!f) {
    snprintf(err, errlen, "%s: cannot read: %s", log, strerror(errno));
    return -1;
  }
  char line[1024];
  int finished = 0, rc = 0;
  while (fgets(line, sizeof line, f)) {
    line[strcspn(line, "\r\n")] = 0;
    /* an NLGEOM step prints " no convergence" after every iteration short of its tolerance; what
     * ends a job that failed is an *ERROR (e.g. "too many cutbacks") and no "Job finished" */
    if (strstr(line, "*ERROR") || strstr(line, "too many cutbacks")) {
      snprintf(err, errlen, "ccx failed (%s): %s", log, line);
      rc = -1;
      break;
    }
    if (strstr(line, "Job finished")) finished = 1;
  }
  fclose(f);
  if (!rc && !finished) {
    snprintf(err, errlen, "ccx did not finish (no \"Job finished\" in %s)", log);
    rc = -1;
  }
  return rc;
}

int ccx_run(const char *dir, const char *job, char *err, size_t errlen) {
  char exe[4096], inp[4096], log[4096];
  const char *name = getenv("CTBARIG_CCX");
  if (!name || !*name) name = "ccx";
  if (find_exe(name, exe, sizeof exe)) {
    snprintf(err, errlen, "ccx: cannot find the CalculiX solver \"%s\" (install calculix-ccx or set CTBARIG_CCX)",
             name);
    return -1;
  }
  snprintf(inp, sizeof inp, "%s/%s.inp", dir, job);
  snprintf(log, sizeof log, "%s/%s.log", dir, job);
  if (access(inp, R_OK)) {
    snprintf(err, errlen, "%s: cannot read: %s", inp, strerror(errno));
    return -1;
  }
  fflush(NULL);
  const pid_t pid = fork();
  if (pid < 0) {
    snprintf(err, errlen, "ccx: fork failed: %s", strerror(errno));
    return -1;
  }
  if (pid == 0) {
    /* open the log before chdir: its path is relative to where we were */
    const int fd = open(log, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0 || chdir(dir) != 0) _exit(126);
    dup2(fd, 1);
    dup2(fd, 2);
    close(fd);
    setenv("OMP_NUM_THREADS", "1", 1);
    setenv("CCX_NPROC_STIFFNESS", "1", 1);
    setenv("CCX_NPROC_EQUATION_SOLVER", "1", 1);
    setenv("CCX_NPROC_RESULTS", "1", 1);
    execl(exe, "ccx", "-i", job, (char *)NULL);
    _exit(127);
  }
  int status;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) {
      snprintf(err, errlen, "ccx: waitpid failed: %s", strerror(errno));
      return -1;
    }
  if (!WIFEXITED(status)) {
    snprintf(err, errlen, "ccx killed by signal %d (see %s)", WIFSIGNALED(status) ? WTERMSIG(status) : -1, log);
    return -1;
  }
  const int code = WEXITSTATUS(status);
  if (code == 126 || code == 127) {
    snprintf(err, errlen, "ccx: cannot %s (%s)", code == 126 ? "enter the job directory or write its log" : "execute",
             code == 126 ? dir : exe);
    return -1;
  }
  if (code != 0) {
    char why[1024];
    if (check_log(log, why, sizeof why) && strstr(why, "*ERROR"))
      snprintf(err, errlen, "%s (exit status %d)", why, code);
    else
      snprintf(err, errlen, "ccx exited with status %d (see %s)", code, log);
    return -1;
  }
  return check_log(log, err, errlen);
}

/* ---------------------------------------------------------------- reading the .dat */

/* A Fortran E-format number; ccx drops the 'E' of three-digit exponents ("0.1234567-100"). */
static int parse_num(const char **p, double *v) {
  char *end;
  *v = strtod(*p, &end);
  if (end == *p) return -1;
  if ((*end == '-' || *end == '+') && end[1] >= '0' && end[1] <= '9') {
    char *e2;
    const long ex = strtol(end, &e2, 10);
    *v *= pow(10.0, (double)ex);
    end = e2;
  }
  *p = end;
  return 0;
}

/* "id v1 v2 ... vn" with nv numbers; 0 if the line is such a row. */
static int parse_row(const char *line, long *id, int nv, double *v) {
  char *end;
  *id = strtol(line, &end, 10);
  if (end == line) return -1;
  const char *p = end;
  for (int i = 0; i < nv; i++)
    if (parse_num(&p, &v[i])) return -1;
  while (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n') p++;
  return *p ? -1 : 0;
}

typedef struct {
  int node, index;
} NodeKey;

static int cmp_key(const void *pa, const void *pb) {
  const NodeKey *a = pa, *b = pb;
  return (a->node > b->node) - (a->node < b->node);
}

int ccx_read_displacements(const char *dat_path, int n, const int *nodes, double (*u)[3], char *err,
                           size_t errlen) {
  return ccx_read_displacement_block(dat_path, -1, n, nodes, u, err, errlen);
}

int ccx_read_displacement_block(const char *dat_path, int which, int n, const int *nodes, double (*u)[3],
                                char *err, size_t errlen) {
  if (n <= 0) return 0;
  FILE *f = fopen(dat_path, "r");
  if (!f) {
    snprintf(err, errlen, "%s: cannot read: %s", dat_path, strerror(errno));
    return -1;
  }
  NodeKey *key = malloc((size_t)n * sizeof *key);
  unsigned char *seen = calloc((size_t)n, 1);
  if (!key || !seen) {
    free(key), free(seen), fclose(f);
    snprintf(err, errlen, "ccx: out of memory");
    return -1;
  }
  for (int i = 0; i < n; i++) key[i] = (NodeKey){nodes[i], i};
  qsort(key, (size_t)n, sizeof *key, cmp_key);
  char line[1024];
  int blocks = 0, in_block = 0;
  while (fgets(line, sizeof line, f)) {
    if (strstr(line, "displacements (vx,vy,vz)")) {
      if (which >= 0 && blocks > which) break; /* block `which` is complete */
      blocks++;
      in_block = 1;
      memset(seen, 0, (size_t)n);
      continue;
    }
    if (!in_block) continue;
    long id;
    double v[3];
    if (parse_row(line, &id, 3, v)) {
      if (strspn(line, " \t\r\n") != strlen(line)) in_block = 0; /* another block starts */
      continue;
    }
    const NodeKey probe = {(int)id, 0};
    const NodeKey *k = bsearch(&probe, key, (size_t)n, sizeof *key, cmp_key);
    for (; k && k > key && k[-1].node == probe.node; k--) {
    }
    for (; k && k < key + n && k->node == probe.node; k++) {
      memcpy(u[k->index], v, sizeof v);
      seen[k->index] = 1;
    }
  }
  fclose(f);
  int rc = 0;
  if (!blocks || (which >= 0 && blocks <= which)) {
    snprintf(err, errlen, "%s: no displacement output (*NODE PRINT U) block %d found", dat_path, which);
    rc = -1;
  }
  for (int i = 0; i < n && !rc; i++)
    if (!seen[i]) {
      snprintf(err, errlen, "%s: node %d is not in the last displacement block", dat_path, nodes[i]);
      rc = -1;
    }
  free(key), free(seen);
  return rc;
}

int ccx_read_frequencies(const char *dat_path, int n, double *hz, char *err, size_t errlen) {
  FILE *f = fopen(dat_path, "r");
  if (!f) {
    snprintf(err, errlen, "%s: cannot read: %s", dat_path, strerror(errno));
    return -1;
  }
  char line[1024];
  int state = 0, got = 0; /* state 1: inside an eigenvalue table */
  while (fgets(line, sizeof line, f)) {
    if (strstr(line, "E I G E N V A L U E   O U T P U T")) {
      state = 1;
      got = 0;
      continue;
    }
    if (state != 1) continue;
    long mode;
    double v[4];
    if (parse_row(line, &mode, 4, v)) {
      if (got > 0 && strspn(line, " \t\r\n") != strlen(line)) state = 0; /* table ended */
      continue;
    }
    if (mode == got + 1 && got < n) hz[got] = v[2];
    if (mode == got + 1) got++;
  }
  fclose(f);
  if (got < n) {
    snprintf(err, errlen, "%s: %d eigenfrequencies found, %d wanted", dat_path, got, n);
    return -1;
  }
  return 0;
}

/* A block header "<kind> ... for set NAME and time T": 1 when it is one for `set` at `time`. */
static int block_matches(const char *line, const char *kind, const char *set, double time) {
  if (!strstr(line, kind)) return 0;
  const char *p = strstr(line, " for set ");
  if (!p) return 0;
  p += 9;
  const size_t n = strlen(set);
  if (strncasecmp(p, set, n) != 0 || p[n] != ' ') return 0;
  const char *t = strstr(p + n, "time");
  double v;
  if (!t) return 0;
  t += 4;
  if (parse_num(&t, &v)) return 0;
  return fabs(v - time) <= 1e-6 * fmax(1.0, fabs(time));
}

int ccx_read_set_block(const char *dat_path, const char *kind, const char *set, double time, int n, const int *nodes,
                       double (*v)[3], char *err, size_t errlen) {
  if (n <= 0) return 0;
  FILE *f = fopen(dat_path, "r");
  if (!f) {
    snprintf(err, errlen, "%s: cannot read: %s", dat_path, strerror(errno));
    return -1;
  }
  unsigned char *seen = calloc((size_t)n, 1);
  if (!seen) {
    fclose(f);
    snprintf(err, errlen, "ccx: out of memory");
    return -1;
  }
  char line[1024];
  int found = 0, in_block = 0;
  while (fgets(line, sizeof line, f)) {
    if (strstr(line, " for set ")) {
      in_block = block_matches(line, kind, set, time);
      if (in_block) { /* the last matching block wins (the last increment at that time) */
        found = 1;
        memset(seen, 0, (size_t)n);
      }
      continue;
    }
    if (!in_block) continue;
    long id;
    double row[3];
    if (parse_row(line, &id, 3, row)) {
      if (strspn(line, " \t\r\n") != strlen(line)) in_block = 0;
      continue;
    }
    for (int i = 0; i < n; i++)
      if (nodes[i] == id) {
        memcpy(v[i], row, sizeof row);
        seen[i] = 1;
      }
  }
  fclose(f);
  int rc = 0;
  if (!found) {
    snprintf(err, errlen, "%s: no %s block for set %s at time %g", dat_path, kind, set, time);
    rc = -1;
  }
  for (int i = 0; i < n && !rc; i++)
    if (!seen[i]) {
      snprintf(err, errlen, "%s: node %d is not in the %s block of set %s at time %g", dat_path, nodes[i], kind, set,
               time);
      rc = -1;
    }
  free(seen);
  return rc;
}

int ccx_read_beam_result(const char *dat_path, const CcxBeamJob *job, const CcxMeshInfo *info, double hub_u[3],
                         double *twist, char *err, size_t errlen) {
  return ccx_read_beam_block(dat_path, -1, job, info, hub_u, twist, err, errlen);
}

/* The free end's rigid-body fit (see ccx.h): normal equations of u_i = u + w x (x_i - hub),
 * weights end_w, solved by LAPACK. */
static int free_end_motion(const char *dat_path, int which, const CcxBeamJob *job, const CcxMeshInfo *info,
                           double hub_u[3], double *twist, char *err, size_t errlen) {
  double (*u)[3] = malloc((size_t)info->nend * sizeof *u);
  if (!u) {
    snprintf(err, errlen, "ccx: out of memory");
    return -1;
  }
  int rc = ccx_read_displacement_block(dat_path, which, info->nend, info->end_node, u, err, errlen);
  double N[36] = {0}, rhs[6] = {0};
  for (int i = 0; rc == 0 && i < info->nend; i++) {
    double r[3];
    for (int k = 0; k < 3; k++) r[k] = info->end_xyz[i][k] - info->hub_xyz[k];
    /* u_i = B q, q = (u, w): B = [I, -[r]x] */
    const double B[3][6] = {{1, 0, 0, 0, r[2], -r[1]}, {0, 1, 0, -r[2], 0, r[0]}, {0, 0, 1, r[1], -r[0], 0}};
    for (int a = 0; a < 6; a++) {
      for (int k = 0; k < 3; k++) rhs[a] += info->end_w[i] * B[k][a] * u[i][k];
      for (int b = 0; b < 6; b++)
        for (int k = 0; k < 3; k++) N[a * 6 + b] += info->end_w[i] * B[k][a] * B[k][b];
    }
  }
  free(u);
  if (rc == 0 && LAPACKE_dposv(LAPACK_ROW_MAJOR, 'U', 6, 1, N, 6, rhs, 1) != 0) {
    snprintf(err, errlen, "ccx: the free end's nodes do not span a section (rigid-body fit singular)");
    rc = -1;
  }
  if (rc == 0 && hub_u) memcpy(hub_u, rhs, 3 * sizeof *rhs);
  if (rc == 0 && twist) *twist = dot3(rhs + 3, job->ex);
  return rc;
}

int ccx_read_beam_block(const char *dat_path, int which, const CcxBeamJob *job, const CcxMeshInfo *info,
                        double hub_u[3], double *twist, char *err, size_t errlen) {
  if (info->free_end) return free_end_motion(dat_path, which, job, info, hub_u, twist, err, errlen);
  const int nodes[3] = {info->hub_node, info->probe_nodes[0], info->probe_nodes[1]};
  double u[3][3];
  if (ccx_read_displacement_block(dat_path, which, 3, nodes, u, err, errlen)) return -1;
  if (hub_u) memcpy(hub_u, u[0], sizeof u[0]);
  if (twist) {
    double d[3], du[3], c[3];
    for (int k = 0; k < 3; k++) {
      d[k] = info->probe_xyz[1][k] - info->probe_xyz[0][k];
      du[k] = u[2][k] - u[1][k];
    }
    c[0] = d[1] * du[2] - d[2] * du[1];
    c[1] = d[2] * du[0] - d[0] * du[2];
    c[2] = d[0] * du[1] - d[1] * du[0];
    const double dx = dot3(d, job->ex), dperp2 = dot3(d, d) - dx * dx;
    if (!(dperp2 > 0.0)) {
      snprintf(err, errlen, "ccx: probe nodes %d and %d do not span the section", nodes[1], nodes[2]);
      return -1;
    }
    *twist = dot3(c, job->ex) / dperp2;
  }
  return 0;
}
