/* modes.c: natural frequencies of the linearised model (a check the paper did not make).
 *
 * About the initial pose every element row has C = 0, so the stiffness is exactly
 * K = J^T diag(k) J, with J = dC/dq taken by central differences of the same beam_rows()
 * the simulation uses; the geometric term sum k C d2C/dq2 vanishes. Generalised coordinates
 * are, per free body, a translation and a rotation in its body axes, in which the lumped mass
 * matrix is diagonal (m, m, m, Ixx, Iyy, Izz). K phi = w^2 M phi is solved with LAPACK
 * (dsygv). Fixed bodies carry no coordinates. */
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "scenario/scenario.h"

#define FD_STEP 1e-7 /* m and rad */

/* Pose of body b perturbed by dq (translation then rotation, body axes). */
static Pose perturbed(const Pose *T, const double dq[6]) {
  Pose r = *T;
  double dp[3], dr[4];
  q_rotate(dp, T->q, dq);
  v3_add(r.p, r.p, dp);
  q_from_rotvec(dr, dq + 3);
  q_mul(r.q, T->q, dr);
  q_normalize(r.q);
  return r;
}

/* Row values of element e with body `moved` perturbed by dq (or none when moved < 0). */
static void element_rows(const Model *m, int e, int moved, const double dq[6], PhysRow rows[6]) {
  const BeamElement *el = &m->elem[e];
  Pose a = m->body[el->body_a].pose0, b = m->body[el->body_b].pose0;
  if (moved == el->body_a) a = perturbed(&a, dq);
  if (moved == el->body_b) b = perturbed(&b, dq);
  beam_rows(el, &a, &b, rows);
}

int scenario_linear_modes(const Model *m, int count, double *hz, double (*share)[6], char *err,
                          size_t errlen) {
  int *dof0 = malloc((size_t)m->nbody * sizeof *dof0), n = 0;
  for (int i = 0; i < m->nbody; i++) {
    dof0[i] = m->body[i].fixed ? -1 : n;
    if (!m->body[i].fixed) n += 6;
  }
  if (count > n) {
    snprintf(err, errlen, "%d modes asked for, but the model has only %d degrees of freedom", count, n);
    free(dof0);
    return -1;
  }
  double *K = calloc((size_t)n * n, sizeof *K), *M = calloc((size_t)n * n, sizeof *M);
  double *w = calloc((size_t)n, sizeof *w);
  /* Each element couples only its two bodies: assemble its 12 columns of J, row by row. */
  for (int e = 0; e < m->nelem; e++) {
    const int ends[2] = {m->elem[e].body_a, m->elem[e].body_b};
    double J[6][12] = {{0}};
    for (int s = 0; s < 2; s++) {
      if (dof0[ends[s]] < 0) continue;
      for (int j = 0; j < 6; j++) {
        double dq[6] = {0};
        PhysRow plus[6], minus[6];
        dq[j] = FD_STEP;
        element_rows(m, e, ends[s], dq, plus);
        dq[j] = -FD_STEP;
        element_rows(m, e, ends[s], dq, minus);
        for (int r = 0; r < 6; r++) J[r][6 * s + j] = (plus[r].C - minus[r].C) / (2 * FD_STEP);
      }
    }
    for (int r = 0; r < 6; r++)
      for (int a = 0; a < 12; a++) {
        const int ia = dof0[ends[a / 6]];
        if (ia < 0 || J[r][a] == 0.0) continue;
        for (int b = 0; b < 12; b++) {
          const int ib = dof0[ends[b / 6]];
          if (ib < 0) continue;
          K[(size_t)(ia + a % 6) * n + ib + b % 6] += J[r][a] * m->elem[e].k[r] * J[r][b];
        }
      }
  }
  for (int i = 0; i < m->nbody; i++) {
    if (dof0[i] < 0) continue;
    const double diag[6] = {m->body[i].mass, m->body[i].mass, m->body[i].mass,
                            m->body[i].inertia[0], m->body[i].inertia[1], m->body[i].inertia[2]};
    for (int k = 0; k < 6; k++) M[(size_t)(dof0[i] + k) * n + dof0[i] + k] = diag[k];
  }
  const lapack_int info = LAPACKE_dsygv(LAPACK_ROW_MAJOR, 1, share ? 'V' : 'N', 'U', n, K, n, M, n, w);
  int rc = 0;
  if (info != 0) {
    snprintf(err, errlen, "the eigen solver (LAPACK dsygv) failed with info = %d", (int)info);
    rc = -1;
  }
  for (int k = 0; rc == 0 && k < count; k++) {
    hz[k] = sqrt(fmax(w[k], 0.0)) / (2.0 * M_PI);
    if (!share) continue;
    /* Eigenvectors are M-normalised, in the columns of K: energy share phi_i^2 M_ii. */
    double sum[6] = {0};
    for (int i = 0; i < m->nbody; i++) {
      if (dof0[i] < 0) continue;
      for (int d = 0; d < 6; d++) {
        const size_t row = (size_t)(dof0[i] + d);
        const double phi = K[row * n + k];
        const double mass = d < 3 ? m->body[i].mass : m->body[i].inertia[d - 3];
        sum[d] += phi * phi * mass;
      }
    }
    const double total = sum[0] + sum[1] + sum[2] + sum[3] + sum[4] + sum[5];
    for (int d = 0; d < 6; d++) share[k][d] = total > 0 ? sum[d] / total : 0.0;
  }
  free(dof0);
  free(K);
  free(M);
  free(w);
  return rc;
}

/* The direction that carries most of a mode's kinetic energy, as a word. */
static const char *mode_kind(const double share[6]) {
  static const char *const names[6] = {"axial (x)", "transverse y", "transverse z",
                                       "torsion (about x)", "rotation about y", "rotation about z"};
  int best = 0;
  for (int d = 1; d < 6; d++)
    if (share[d] > share[best]) best = d;
  return names[best];
}

int scenario_modes(const Model *m, SimData *d, const ScenarioHooks *hooks, Channels *ch,
                   KpiSet *kpi, ScenarioResult *result, char *err, size_t errlen) {
  (void)d;
  memset(result, 0, sizeof *result);
  const int count = m->test.modes;
  double *hz = calloc((size_t)count, sizeof *hz);
  double (*share)[6] = calloc((size_t)count, sizeof *share);
  int rc = scenario_linear_modes(m, count, hz, share, err, errlen);
  if (rc == 0) {
    const int c_mode = channels_add(ch, "mode", "-", 1.0);
    const int c_freq = channels_add(ch, "frequency", "Hz", 1.0);
    static const char *const share_names[6] = {"share_tx", "share_ty", "share_tz",
                                               "share_rx", "share_ry", "share_rz"};
    int c_share[6];
    for (int s = 0; s < 6; s++) c_share[s] = channels_add(ch, share_names[s], "-", 1.0);
    for (int k = 0; k < count; k++) {
      double *row = channels_append(ch);
      if (!row) break;
      row[c_mode] = k + 1;
      row[c_freq] = hz[k];
      for (int s = 0; s < 6; s++) row[c_share[s]] = share[k][s];
      char name[48];
      snprintf(name, sizeof name, "frequency_%d_Hz", k + 1);
      kpi_set(kpi, name, "Hz", hz[k]);
      if (hooks && hooks->log) fprintf(hooks->log, "mode %d: %.6g Hz, mostly %s\n", k + 1, hz[k], mode_kind(share[k]));
    }
    result->settled = 1; /* nothing to settle: the answer is exact for the linear model */
  }
  free(hz);
  free(share);
  return rc;
}
