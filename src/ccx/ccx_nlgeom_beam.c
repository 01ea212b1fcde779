/* ccx_nlgeom_beam.c: the NLGEOM CalculiX deck of a straight thin-walled cantilever at large
 * twist (ccx_nlgeom_beam.h). The mesh, the clamp and the end row's consistent nodal loads are
 * ccx_write_beam's (free_end); this file rewrites that deck: the shells beyond s = L into a
 * stiff material (the rigid end piece), the step geometrically nonlinear with *TIME POINTS, the
 * end row printed at each. The end's motion is the least-squares rigid motion of the end row
 * (Kabsch, by LAPACK's SVD: finite rotations), carried to the tip point; with rows_field every
 * node row of the flexible length is printed and fitted alike (the field along the beam). */
#define _GNU_SOURCE
#include "ccx/ccx_nlgeom_beam.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "util/vec.h"

#define MAX_NODE 200000

typedef struct {
  double (*x)[3]; /* node coordinates by id */
  unsigned char *stiff; /* element id -> beyond L */
  unsigned char *node;  /* node id -> a shell node */
} Mesh;

static double s_of(const CcxNlBeamJob *nj, const double x[3]) {
  const double d[3] = {x[0] - nj->job.origin[0], x[1] - nj->job.origin[1], x[2] - nj->job.origin[2]};
  return v3_dot(d, nj->job.ex);
}

/* Node and element lines of the deck text: coordinates and which elements are stiff. */
static void scan_mesh(const char *deck, const CcxNlBeamJob *nj, Mesh *m, int *nstiff) {
  int mode = 0; /* 1 nodes, 2 shells */
  *nstiff = 0;
  for (const char *p = deck; *p;) {
    const char *e = strchr(p, '\n');
    const size_t len = e ? (size_t)(e - p) : strlen(p);
    if (*p == '*') mode = strncmp(p, "*NODE, NSET=NSHELL", 18) == 0 ? 1 : strncmp(p, "*ELEMENT, TYPE=S8R", 18) == 0 ? 2 : 0;
    else if (mode == 1) {
      long id;
      double a, b, c;
      if (sscanf(p, "%ld , %lf , %lf , %lf", &id, &a, &b, &c) == 4 && id > 0 && id < MAX_NODE)
        m->x[id][0] = a, m->x[id][1] = b, m->x[id][2] = c, m->node[id] = 1;
    } else if (mode == 2) {
      long id, n[8];
      if (sscanf(p, "%ld , %ld , %ld , %ld , %ld , %ld , %ld , %ld , %ld", &id, &n[0], &n[1], &n[2], &n[3], &n[4], &n[5],
                 &n[6], &n[7]) == 9 && id > 0 && id < MAX_NODE) {
        double s = 0.0;
        for (int k = 0; k < 4; k++) s += 0.25 * s_of(nj, m->x[n[k] > 0 && n[k] < MAX_NODE ? n[k] : 0]);
        m->stiff[id] = s > nj->L;
        *nstiff += m->stiff[id];
      }
    }
    p += len + (e ? 1 : 0);
  }
}

/* The node rows of the flexible length (0 <= s <= L) into info, by s ascending. 0, or -1 with a
 * message when there are more rows or nodes in a row than info holds. */
static int collect_rows(const CcxNlBeamJob *nj, const Mesh *m, CcxNlBeamInfo *info, char *err, size_t errlen) {
  const double tol = 1e-7 * nj->L;
  info->nrow = 0;
  for (int id = 1; id < MAX_NODE; id++) {
    if (!m->node[id]) continue;
    const double s = s_of(nj, m->x[id]);
    if (s < -tol || s > nj->L + tol) continue;
    int r = 0;
    while (r < info->nrow && fabs(info->row_s[r] - s) > tol) r++;
    if (r == info->nrow) {
      if (r == CCX_NL_MAX_ROWS) return snprintf(err, errlen, "ccx_nlgeom_beam: more than %d node rows", CCX_NL_MAX_ROWS), -1;
      info->row_s[r] = s, info->row_n[r] = 0, info->nrow++;
    }
    if (info->row_n[r] == CCX_NL_ROW_NODES)
      return snprintf(err, errlen, "ccx_nlgeom_beam: more than %d nodes in a row", CCX_NL_ROW_NODES), -1;
    info->row_node[r][info->row_n[r]] = id;
    memcpy(info->row_xyz[r][info->row_n[r]++], m->x[id], sizeof m->x[id]);
  }
  for (int i = 1; i < info->nrow; i++) /* by s: insertion, a few hundred rows */
    for (int j = i; j > 0 && info->row_s[j] < info->row_s[j - 1]; j--) {
      const double ts = info->row_s[j];
      info->row_s[j] = info->row_s[j - 1], info->row_s[j - 1] = ts;
      const int tn = info->row_n[j];
      info->row_n[j] = info->row_n[j - 1], info->row_n[j - 1] = tn;
      int tid[CCX_NL_ROW_NODES];
      double txyz[CCX_NL_ROW_NODES][3];
      memcpy(tid, info->row_node[j], sizeof tid), memcpy(txyz, info->row_xyz[j], sizeof txyz);
      memcpy(info->row_node[j], info->row_node[j - 1], sizeof tid), memcpy(info->row_xyz[j], info->row_xyz[j - 1], sizeof txyz);
      memcpy(info->row_node[j - 1], tid, sizeof tid), memcpy(info->row_xyz[j - 1], txyz, sizeof txyz);
    }
  return 0;
}

/* The node set NFIELD of every row (rows_field). */
static void write_field_set(FILE *f, const CcxNlBeamInfo *info) {
  fprintf(f, "*NSET, NSET=NFIELD\n");
  int k = 0;
  for (int r = 0; r < info->nrow; r++)
    for (int i = 0; i < info->row_n[r]; i++) fprintf(f, "%d%s", info->row_node[r][i], (++k % 10 == 0) ? "\n" : ", ");
  if (k % 10) fprintf(f, "\n");
}

/* The thickness groups' sets as split: which halves have elements (a set ccx is given must). */
#define MAX_SETS 64
typedef struct {
  int n;
  char name[MAX_SETS][64];
  int count[MAX_SETS][2]; /* flexible, stiff */
} Sets;

/* An *ELSET block's ids split into the flexible set (NAME) and the stiff one (NAMES); an empty
 * half is not written. */
static void write_split_set(FILE *f, const char *name, const int *ids, int n, const Mesh *m, Sets *sets) {
  int *count = sets->n < MAX_SETS ? sets->count[sets->n] : NULL;
  if (count) snprintf(sets->name[sets->n++], sizeof sets->name[0], "%s", name);
  for (int pass = 0; pass < 2; pass++) {
    int k = 0;
    for (int i = 0; i < n; i++) k += m->stiff[ids[i]] == pass;
    if (count) count[pass] = k;
    if (k == 0) continue;
    fprintf(f, "*ELSET, ELSET=%s%s\n", name, pass ? "S" : "");
    k = 0;
    for (int i = 0; i < n; i++)
      if (m->stiff[ids[i]] == pass) fprintf(f, "%d%s", ids[i], (++k % 10 == 0) ? "\n" : ", ");
    if (k % 10) fprintf(f, "\n");
  }
}

/* The split counts of set `name` (flexible, stiff), or NULL. */
static const int *set_counts(const Sets *sets, const char *name) {
  for (int i = 0; i < sets->n; i++)
    if (strcmp(sets->name[i], name) == 0) return sets->count[i];
  return NULL;
}

/* The rewritten deck (see the top of the file) into f. */
static int rewrite(FILE *f, const char *deck, const CcxNlBeamJob *nj, const CcxNlBeamInfo *info, const Mesh *m, char *err,
                   size_t errlen) {
  int *ids = malloc(MAX_NODE * sizeof *ids), nid = 0;
  char set[64] = "";
  static Sets sets;
  sets.n = 0;
  if (!ids) return snprintf(err, errlen, "ccx_nlgeom_beam: out of memory"), -1;
  const double fac = nj->end_factor > 0.0 ? nj->end_factor : 1e3;
  for (const char *p = deck; *p;) {
    const char *e = strchr(p, '\n');
    const int len = (int)(e ? (size_t)(e - p) : strlen(p));
    if (set[0] && *p == '*') { /* the end of an *ELSET ET block */
      write_split_set(f, set, ids, nid, m, &sets);
      set[0] = '\0';
    }
    if (strncmp(p, "*ELSET, ELSET=ET", 16) == 0) {
      snprintf(set, sizeof set, "%.*s", len - 14, p + 14);
      nid = 0;
    } else if (set[0]) {
      for (const char *q = p; q < p + len;) {
        char *end;
        const long v = strtol(q, &end, 10);
        if (end == q) { q++; continue; }
        if (v > 0 && v < MAX_NODE && nid < MAX_NODE) ids[nid++] = (int)v;
        q = end;
      }
    } else if (strncmp(p, "*SHELL SECTION, ELSET=ET", 24) == 0) {
      char name[64];
      double t;
      const char *tl = e ? e + 1 : p + len;
      if (sscanf(p + 22, "%63[^,]", name) != 1 || sscanf(tl, "%lf", &t) != 1) {
        free(ids);
        return snprintf(err, errlen, "ccx_nlgeom_beam: cannot read '%.*s'", len, p), -1;
      }
      const int *cnt = set_counts(&sets, name);
      if (!cnt || cnt[0] > 0) fprintf(f, "%.*s\n%.10g\n", len, p, t);
      if (cnt && cnt[1] > 0) fprintf(f, "*SHELL SECTION, ELSET=%sS, MATERIAL=STIFF\n%.10g\n", name, t);
      const char *te = strchr(tl, '\n');
      p = te ? te + 1 : tl + strlen(tl);
      continue;
    } else if (strncmp(p, "*MATERIAL, NAME=SHEET", 21) == 0) {
      fprintf(f, "** the rigid end piece beyond s = %.10g: modulus %.10g x E\n*MATERIAL, NAME=STIFF\n*ELASTIC\n%.10g, %.10g\n",
              nj->L, fac, fac * nj->job.E, nj->job.nu);
      fprintf(f, "%.*s\n", len, p);
    } else if (strncmp(p, "*STEP", 5) == 0 && len == 5) {
      if (nj->rows_field) write_field_set(f, info);
      fprintf(f, "*TIME POINTS, NAME=TP\n");
      for (int k = 0; k < nj->ntime; k++) fprintf(f, "%.10g%s", nj->time[k], k + 1 < nj->ntime ? ", " : "\n");
      fprintf(f, "*STEP, NLGEOM, INC=1000\n");
    } else if (strncmp(p, "*STATIC", 7) == 0 && len == 7) {
      fprintf(f, "*STATIC\n%.10g, 1., 1e-05, %.10g\n", nj->time[0], nj->time[0]);
    } else if (strncmp(p, "*NODE PRINT, NSET=NOUT", 22) == 0) {
      fprintf(f, "*NODE PRINT, NSET=NEND, TIME POINTS=TP\n");
      if (nj->rows_field) fprintf(f, "U\n*NODE PRINT, NSET=NFIELD, TIME POINTS=TP\n"); /* U: the line that follows */
    } else {
      fprintf(f, "%.*s\n", len, p);
    }
    p += len + (e ? 1 : 0);
  }
  free(ids);
  return 0;
}

/* The end row's nodal loads from the deck's *CLOAD block. */
static void scan_loads(const char *deck, CcxNlBeamInfo *info) {
  memset(info->load, 0, sizeof info->load);
  const char *c = strstr(deck, "*CLOAD\n");
  if (!c) return;
  for (const char *p = strchr(c, '\n') + 1; *p && (*p != '*' || p[1] == '*');) {
    int id, dof;
    double v;
    if (sscanf(p, "%d , %d , %lf", &id, &dof, &v) == 3 && dof >= 1 && dof <= 3)
      for (int i = 0; i < info->mesh.nend; i++)
        if (info->mesh.end_node[i] == id) info->load[i][dof - 1] += v;
    const char *e = strchr(p, '\n');
    if (!e) break;
    p = e + 1;
  }
}

int ccx_nlgeom_beam_write(const char *dir, const char *job, const CcxNlBeamJob *nj, CcxNlBeamInfo *info, char *err,
                          size_t errlen) {
  if (nj->ntime < 1 || nj->ntime > CCX_NL_MAX_TIMES || !(nj->L > 0.0) || !(nj->end_length > 0.0)) {
    snprintf(err, errlen, "ccx_nlgeom_beam: need 1..%d time points, L > 0 and an end piece", CCX_NL_MAX_TIMES);
    return -1;
  }
  CcxBeamJob bj = nj->job;
  bj.free_end = 1;
  bj.nmodes = 0;
  char *deck = NULL;
  size_t size = 0;
  FILE *mem = open_memstream(&deck, &size);
  if (!mem) return snprintf(err, errlen, "ccx_nlgeom_beam: out of memory"), -1;
  int rc = ccx_write_beam(mem, &bj, &info->mesh, err, errlen);
  if (fclose(mem) != 0 && rc == 0) rc = -1, snprintf(err, errlen, "ccx_nlgeom_beam: out of memory");
  Mesh m = {calloc(MAX_NODE, sizeof *m.x), calloc(MAX_NODE, 1), calloc(MAX_NODE, 1)};
  if (rc == 0 && (!m.x || !m.stiff || !m.node)) rc = -1, snprintf(err, errlen, "ccx_nlgeom_beam: out of memory");
  if (rc == 0) {
    scan_mesh(deck, nj, &m, &info->stiff_elements);
    scan_loads(deck, info);
    info->nrow = 0;
    if (nj->rows_field) rc = collect_rows(nj, &m, info, err, errlen);
  }
  if (rc == 0) {
    char path[600];
    FILE *f = ccx_deck_open(dir, job, path, sizeof path, err, errlen);
    if (!f) rc = -1;
    else rc = ccx_deck_close(f, path, rewrite(f, deck, nj, info, &m, err, errlen), err, errlen);
  }
  free(m.x), free(m.stiff), free(m.node), free(deck);
  return rc;
}

/* The rotation R (row-major) that best carries the points a_i - ca onto b_i - cb (Kabsch). */
static int kabsch(int n, const double (*a)[3], const double (*b)[3], const double ca[3], const double cb[3], double R[3][3]) {
  double H[9] = {0}, S[3], U[9], Vt[9], sup[2];
  for (int i = 0; i < n; i++)
    for (int r = 0; r < 3; r++)
      for (int c = 0; c < 3; c++) H[3 * r + c] += (a[i][r] - ca[r]) * (b[i][c] - cb[c]);
  if (LAPACKE_dgesvd(LAPACK_ROW_MAJOR, 'A', 'A', 3, 3, H, 3, S, U, 3, Vt, 3, sup)) return -1;
  /* H = U S Vt; R = V diag(1, 1, d) U^T */
  double V[3][3], Ut[3][3];
  for (int r = 0; r < 3; r++)
    for (int c = 0; c < 3; c++) V[r][c] = Vt[3 * c + r], Ut[r][c] = U[3 * c + r];
  const double det = V[0][0] * (V[1][1] * V[2][2] - V[1][2] * V[2][1]) - V[0][1] * (V[1][0] * V[2][2] - V[1][2] * V[2][0]) +
                     V[0][2] * (V[1][0] * V[2][1] - V[1][1] * V[2][0]);
  const double detu = Ut[0][0] * (Ut[1][1] * Ut[2][2] - Ut[1][2] * Ut[2][1]) -
                      Ut[0][1] * (Ut[1][0] * Ut[2][2] - Ut[1][2] * Ut[2][0]) +
                      Ut[0][2] * (Ut[1][0] * Ut[2][1] - Ut[1][1] * Ut[2][0]);
  const double d[3] = {1.0, 1.0, det * detu < 0.0 ? -1.0 : 1.0};
  for (int r = 0; r < 3; r++)
    for (int c = 0; c < 3; c++) R[r][c] = V[r][0] * d[0] * Ut[0][c] + V[r][1] * d[1] * Ut[1][c] + V[r][2] * d[2] * Ut[2][c];
  return 0;
}

/* Rotation vector of the rotation matrix R (row-major; its columns are the turned axes). */
static void rotvec_of(const double R[3][3], double v[3]) {
  const double ex[3] = {R[0][0], R[1][0], R[2][0]}, ey[3] = {R[0][1], R[1][1], R[2][1]};
  const double ez[3] = {R[0][2], R[1][2], R[2][2]};
  double q[4];
  q_from_axes(q, ex, ey, ez);
  q_to_rotvec(v, q);
}

/* The rigid motion of the points x_i that moved to y_i (n of them): the point P that `at` moved
 * to and the rotation vector. 0, or -1 when the SVD fails. */
static int fit_motion(int n, const double (*x)[3], const double (*y)[3], const double at[3], double P[3], double rv[3]) {
  double ca[3] = {0, 0, 0}, cb[3] = {0, 0, 0}, R[3][3];
  for (int i = 0; i < n; i++)
    for (int c = 0; c < 3; c++) ca[c] += x[i][c] / n, cb[c] += y[i][c] / n;
  if (kabsch(n, x, y, ca, cb, R)) return -1;
  for (int c = 0; c < 3; c++) P[c] = cb[c] + R[c][0] * (at[0] - ca[0]) + R[c][1] * (at[1] - ca[1]) + R[c][2] * (at[2] - ca[2]);
  rotvec_of(R, rv);
  return 0;
}

int ccx_nlgeom_beam_read(const char *dir, const char *job, const CcxNlBeamJob *nj, const CcxNlBeamInfo *info, int k,
                         CcxNlBeamResult *r, char *err, size_t errlen) {
  const int n = info->mesh.nend;
  if (k < 0 || k >= nj->ntime || n < 3) return snprintf(err, errlen, "ccx_nlgeom_beam: no time point %d", k), -1;
  char dat[600];
  snprintf(dat, sizeof dat, "%s/%s.dat", dir, job);
  double (*u)[3] = malloc((size_t)n * sizeof *u), (*y)[3] = malloc((size_t)n * sizeof *y);
  int rc = !u || !y ? -1 : ccx_read_set_block(dat, "displacements", "NEND", nj->time[k], n, info->mesh.end_node, u, err, errlen);
  if (rc == 0) {
    for (int i = 0; i < n; i++)
      for (int c = 0; c < 3; c++) y[i][c] = info->mesh.end_xyz[i][c] + u[i][c];
    double P[3];
    rc = fit_motion(n, (const double (*)[3])info->mesh.end_xyz, (const double (*)[3])y, nj->tip, P, r->rotvec);
    if (rc) snprintf(err, errlen, "ccx_nlgeom_beam: the end's rotation: SVD failed");
    else {
      for (int c = 0; c < 3; c++) r->u[c] = P[c] - nj->tip[c];
      memset(r->force, 0, sizeof r->force);
      memset(r->moment, 0, sizeof r->moment);
      for (int i = 0; i < n; i++) {
        double f[3], arm[3], m[3];
        v3_scale(f, info->load[i], nj->time[k]);
        v3_sub(arm, y[i], P);
        v3_cross(m, arm, f);
        v3_add(r->force, r->force, f);
        v3_add(r->moment, r->moment, m);
      }
    }
  }
  free(u), free(y);
  return rc;
}

int ccx_nlgeom_beam_read_rows(const char *dir, const char *job, const CcxNlBeamJob *nj, const CcxNlBeamInfo *info,
                              int k, double (*rotvec)[3], double (*disp)[3], char *err, size_t errlen) {
  if (k < 0 || k >= nj->ntime || info->nrow < 1)
    return snprintf(err, errlen, "ccx_nlgeom_beam: no time point %d or no rows (rows_field)", k), -1;
  int n = 0;
  for (int r = 0; r < info->nrow; r++) n += info->row_n[r];
  int *ids = malloc((size_t)n * sizeof *ids);
  double (*u)[3] = malloc((size_t)n * sizeof *u), (*y)[3] = malloc(CCX_NL_ROW_NODES * sizeof *y);
  int rc = ids && u && y ? 0 : -1;
  if (rc) snprintf(err, errlen, "ccx_nlgeom_beam: out of memory");
  for (int r = 0, j = 0; rc == 0 && r < info->nrow; r++)
    for (int i = 0; i < info->row_n[r]; i++) ids[j++] = info->row_node[r][i];
  char dat[600];
  snprintf(dat, sizeof dat, "%s/%s.dat", dir, job);
  if (rc == 0) rc = ccx_read_set_block(dat, "displacements", "NFIELD", nj->time[k], n, ids, u, err, errlen);
  for (int r = 0, j = 0; rc == 0 && r < info->nrow; j += info->row_n[r++]) {
    if (info->row_n[r] < 3) {
      snprintf(err, errlen, "ccx_nlgeom_beam: row %d has %d nodes", r, info->row_n[r]);
      rc = -1;
      break;
    }
    for (int i = 0; i < info->row_n[r]; i++)
      for (int c = 0; c < 3; c++) y[i][c] = info->row_xyz[r][i][c] + u[j + i][c];
    double at[3], P[3];
    for (int c = 0; c < 3; c++) at[c] = nj->tip[c] - (nj->L - info->row_s[r]) * nj->job.ex[c];
    if (fit_motion(info->row_n[r], (const double (*)[3])info->row_xyz[r], (const double (*)[3])y, at, P, rotvec[r])) {
      snprintf(err, errlen, "ccx_nlgeom_beam: row %d's rotation: SVD failed", r);
      rc = -1;
      break;
    }
    for (int c = 0; c < 3; c++) disp[r][c] = P[c] - at[c];
  }
  free(ids), free(u), free(y);
  return rc;
}
