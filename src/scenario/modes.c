/* modes.c: natural frequencies of the linearised model (a check the paper did not make).
 *
 * About the initial pose every element row has C = 0, so the stiffness is exactly
 * K = J^T diag(k) J, with J = dC/dq taken by central differences of the same beam_rows()
 * the simulation uses; the geometric term sum k C d2C/dq2 vanishes. Generalised coordinates
 * are, per free body, a translation and a rotation in its body axes, in which the lumped mass
 * matrix is diagonal (m, m, m, Ixx, Iyy, Izz). K phi = w^2 M phi is solved with LAPACK
 * (dsygv). Fixed bodies carry no coordinates.
 *
 * Thin-walled elements get what the time-domain model replaces by an equivalent torsion
 * stiffness: a warping degree of freedom psi at every node whose warping is free (a free end
 * too, fixed or not; restrained nodes, torsion_beam.c, keep psi = 0) and per element the energy
 *   1/2 GJ/L dtheta^2 + 1/2 E Cw/L dpsi^2 + 1/2 G Kw/L (dtheta - L (psi_a + psi_b)/2)^2
 * (the torsion analogue of a Timoshenko beam: theta ~ deflection, psi ~ rotation), with the
 * warping inertia rho Cw. So the warping stiffness of a mode shape is in the modes. Where the
 * profile changes along the beam, the taper terms of the warping strain (torsion_beam.c) join
 * that energy: per element, with psi_m = (psi_a + psi_b)/2, psi' = dpsi/L, phi = dtheta/L,
 *   L/2 [E (2 Hg psi_m psi' + Dgg psi_m^2 - 2 Hf psi' phi - 2 Dgf psi_m phi + Dff phi^2)]
 * (with psi^2 integrated exactly along the element, L^2/12 psi'^2 more)
 * (the same as the static model's, so an end torque on this K twists the beam as the static
 * model does), and their parts in 1, y, z shift the axial and bending rows by psi_m and phi:
 * the strain -psi g + phi f of a tapered wall bends the beam, so lateral bending and torsion
 * couple beyond the shear-centre offset.
 *
 * The run names each mode by its kinetic-energy shares ("lateral-torsional" when torsion and a
 * transverse direction both carry 20 % or more) and checks the discretisation: the same rig
 * with every beam's elements doubled (Model refined, compiled by model_compile) must move the
 * highest requested frequency by less than 1 %, else the log warns (KPI refinement_change_pct).
 *
 * The same K and M answer three checks of the modal model against others: its static answer to
 * loads (scenario_modal_static: the reference beam's tip under a lateral force or moment is
 * CalculiX's within 0.1 %, its twist under a torque the time-domain static solver's within
 * 0.2 %; the static solver is up to 1.4 % softer in lateral bending, by taper_coupling's
 * MIN_RESIDUAL in torsion_beam.c: tests/test_modes.c), a mode's shape (scenario_modal_shape) and the
 * Rayleigh quotient of any motion with each element's energy by rows (scenario_modal_rayleigh),
 * a CalculiX mode's section motions say. On the reference beam's CalculiX mode 5 (spider tip)
 * the shells' section motions carried 1.0003 of the shells' modal mass on M but 5.0 % less
 * strain energy on K than the shells' eigenvalue, 25-40 % less in the centre region's 50 mm
 * bands at the twist's antinodes (ccx *EL PRINT ELSE): the beam was too soft there, not too
 * heavy; the thickness warping of the constant regions (torsion_beam.c) was what it missed. */
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "scenario/scenario.h"

#define FD_STEP 1e-7 /* m and rad */

/* Row values of element e with body `moved` perturbed by dq (or none when moved < 0). A warping
 * element's rows leave out the time-domain twist coupling (BeamElement twist_coupling): the
 * modal model has the warping coordinate it stands for, and puts the taper strain's parts on
 * the rows by psi and phi itself. */
static void element_rows(const Model *m, int e, int moved, const double dq[6], PhysRow rows[6]) {
  BeamElement el = m->elem[e];
  Pose a = m->body[el.body_a].pose0, b = m->body[el.body_b].pose0;
  if (moved == el.body_a) a = pose_perturbed(&a, dq);
  if (moved == el.body_b) b = pose_perturbed(&b, dq);
  if (el.warping_ECw > 0.0) {
    el.twist_coupling[0] = el.twist_coupling[1] = el.twist_coupling[2] = 0.0;
    memset(el.shear_coupling, 0, sizeof el.shear_coupling);
  }
  beam_rows(&el, &a, &b, rows);
}

/* Warping coordinate of each body: -1 unless it is a node of a warping element and its warping
 * is free (ModelBody warping_free; a clamped node can be free to warp). */
static int *warping_dofs(const Model *m, int *n) {
  int *count = calloc((size_t)m->nbody, sizeof *count), *w = malloc((size_t)m->nbody * sizeof *w);
  for (int e = 0; e < m->nelem; e++)
    if (m->elem[e].warping_ECw > 0.0) {
      count[m->elem[e].body_a]++;
      count[m->elem[e].body_b]++;
    }
  for (int i = 0; i < m->nbody; i++) w[i] = (count[i] >= 1 && m->body[i].warping_free) ? (*n)++ : -1;
  free(count);
  return w;
}

/* The modal system: body coordinates (dof0, -1 for a fixed body) and warping coordinates
 * (wdof) numbered, and K and M (n x n, row major) assembled. 0, or -1 with err. */
typedef struct {
  int n, *dof0, *wdof;
  double *K, *M;
} ModalSystem;

static void modal_free(ModalSystem *s) {
  free(s->dof0), free(s->wdof), free(s->K), free(s->M);
  memset(s, 0, sizeof *s);
}

/* only_elem, only_part >= 0: K of that element alone, or of that part alone (the rows 0-5,
 * or 6 the warping block); M whole. */
static int modal_assemble_part(const Model *m, ModalSystem *s, int only_elem, int only_part, char *err, size_t errlen) {
  memset(s, 0, sizeof *s);
  int *dof0 = malloc((size_t)m->nbody * sizeof *dof0), n = 0;
  for (int i = 0; i < m->nbody; i++) {
    dof0[i] = m->body[i].fixed ? -1 : n;
    if (!m->body[i].fixed) n += 6;
  }
  int *wdof = warping_dofs(m, &n); /* after the body coordinates */
  double *K = calloc((size_t)n * n, sizeof *K), *M = calloc((size_t)n * n, sizeof *M);
  s->n = n, s->dof0 = dof0, s->wdof = wdof, s->K = K, s->M = M;
  if (!K || !M) {
    snprintf(err, errlen, "out of memory for the %d x %d modal matrices", n, n);
    modal_free(s);
    return -1;
  }
  /* Each element couples only its two bodies: assemble its 12 (+2 warping) columns of J. */
  for (int e = 0; e < m->nelem; e++) {
    const BeamElement *el = &m->elem[e];
    const int ends[2] = {el->body_a, el->body_b}, skip = only_elem >= 0 && e != only_elem;
    int col[14];
    double J[6][14] = {{0}}, k[6];
    for (int s = 0; s < 2; s++) {
      for (int j = 0; j < 6; j++) col[6 * s + j] = dof0[ends[s]] < 0 ? -1 : dof0[ends[s]] + j;
      col[12 + s] = wdof[ends[s]];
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
    for (int r = 0; r < 6; r++) k[r] = el->k[r];
    const int warping = el->warping_ECw > 0.0;
    double j3[14] = {0}, taper_psi2 = 0.0;
    if (warping) { /* St-Venant and the warping in the block below; the taper strain's parts in
                    * 1, y, z on the axial and bending rows */
      static const int rows[3] = {0, 4, 5};
      k[3] = 0.0;
      for (int c = 0; c < 14; c++) j3[c] = J[3][c];
      for (int i = 0; i < 3; i++) {
        const int r = rows[i];
        J[r][12] += 0.5 * el->warping_rows_psi[i];
        J[r][13] += 0.5 * el->warping_rows_psi[i];
        for (int c = 0; c < 14; c++) J[r][c] += el->warping_rows_phi[i] * j3[c] / el->L;
        taper_psi2 += k[r] * el->warping_rows_psi[i] * el->warping_rows_psi[i] / el->L;
      }
    }
    for (int r = 0; r < 6; r++)
      for (int a = 0; a < 14; a++) {
        if (col[a] < 0 || J[r][a] == 0.0 || skip || (only_part >= 0 && only_part != r)) continue;
        for (int b = 0; b < 14; b++)
          if (col[b] >= 0) K[(size_t)col[a] * n + col[b]] += J[r][a] * k[r] * J[r][b];
      }
    if (warping && !skip && (only_part < 0 || only_part == 6)) {
      /* the element's warping at its middle, its warping rate and its twist rate:
       * q = (psi_m, psi', phi) = ((psi_a + psi_b)/2, (psi_b - psi_a)/L, dtheta/L) */
      double B[3][14] = {{0}};
      B[0][12] = B[0][13] = 0.5;
      B[1][12] = -1.0 / el->L;
      B[1][13] = 1.0 / el->L;
      for (int c = 0; c < 14; c++) B[2][c] = j3[c] / el->L;
      /* the density in q, at the middle; exact for the linear psi but for its square, where
       * psi^2 integrates to L (psi_m^2 + L^2 psi'^2 / 12): the taper's psi^2 (E int g^2 t ds,
       * its parts in 1, y, z included) gets that L^2/12 on psi'^2, G Kw is left at the
       * middle (reduced, as a Timoshenko beam's shear) */
      const double gkw = el->warping_GKw, dgg = el->warping_EDgg, dgf = el->warping_EDgf;
      const double Q[3][3] = {{dgg + gkw, el->warping_EHg, -dgf - gkw},
                              {el->warping_EHg, el->warping_ECw + (dgg + taper_psi2) * el->L * el->L / 12.0, -el->warping_EHf},
                              {-dgf - gkw, -el->warping_EHf, el->warping_GJ + el->warping_EDff + gkw}};
      double QB[3][14];
      for (int p = 0; p < 3; p++)
        for (int c = 0; c < 14; c++) QB[p][c] = Q[p][0] * B[0][c] + Q[p][1] * B[1][c] + Q[p][2] * B[2][c];
      for (int a = 0; a < 14; a++) {
        if (col[a] < 0) continue;
        for (int b = 0; b < 14; b++) {
          if (col[b] < 0) continue;
          double sum = 0.0;
          for (int p = 0; p < 3; p++) sum += B[p][a] * QB[p][b];
          K[(size_t)col[a] * n + col[b]] += el->L * sum;
        }
      }
    }
    for (int s = 0; s < 2; s++) /* warping inertia */
      if (wdof[ends[s]] >= 0) M[(size_t)wdof[ends[s]] * n + wdof[ends[s]]] += 0.5 * el->warping_rhoCw * el->L;
  }
  for (int i = 0; i < m->nbody; i++) {
    if (dof0[i] < 0) continue;
    const double diag[6] = {m->body[i].mass, m->body[i].mass, m->body[i].mass,
                            m->body[i].inertia[0], m->body[i].inertia[1], m->body[i].inertia[2]};
    const size_t o = (size_t)dof0[i];
    for (int k = 0; k < 6; k++) M[(o + k) * n + o + k] = diag[k];
    /* the mass off the origin couples translation and rotation, M_v,w = -m [c]x, and adds the
     * products of inertia -m c_i c_j of the parallel-axis theorem (its diagonal terms are in the
     * lumped inertia already), so M is the rigid body's */
    const double *c = m->body[i].com, mc = m->body[i].mass;
    const double S[3][3] = {{0, -c[2], c[1]}, {c[2], 0, -c[0]}, {-c[1], c[0], 0}};
    for (int r = 0; r < 3; r++)
      for (int q = 0; q < 3; q++) {
        M[(o + r) * n + o + 3 + q] = -mc * S[r][q];
        M[(o + 3 + q) * n + o + r] = -mc * S[r][q];
        if (r != q) M[(o + 3 + r) * n + o + 3 + q] = -mc * c[r] * c[q];
      }
  }
  return 0;
}

static int modal_assemble(const Model *m, ModalSystem *s, char *err, size_t errlen) {
  return modal_assemble_part(m, s, -1, -1, err, errlen);
}

/* A body's coordinates q (its origin's motion and rotation, body axes; NULL: a fixed body) as
 * the motion of its anchor in world axes. */
static void anchor_motion(const ModelBody *body, const double *q, double u[6]) {
  memset(u, 0, 6 * sizeof *u);
  if (!q) return;
  double t[3];
  v3_cross(t, q + 3, body->anchor);
  v3_add(t, t, q);
  q_rotate(u, body->pose0.q, t);
  q_rotate(u + 3, body->pose0.q, q + 3);
}

int scenario_modal_static(const Model *m, const double (*load)[6], double (*u)[6], char *err, size_t errlen) {
  ModalSystem sys;
  if (modal_assemble(m, &sys, err, errlen)) return -1;
  const int n = sys.n;
  double *f = calloc((size_t)n, sizeof *f);
  if (!f) {
    snprintf(err, errlen, "out of memory");
    modal_free(&sys);
    return -1;
  }
  for (int i = 0; i < m->nbody; i++) { /* each load at the anchor: in body axes, about the origin */
    const ModelBody *b = &m->body[i];
    const int o = sys.dof0[i];
    if (o < 0) continue;
    double qc[4], fb[3], mb[3], arm[3];
    q_conj(qc, b->pose0.q);
    q_rotate(fb, qc, load[i]);
    q_rotate(mb, qc, load[i] + 3);
    v3_cross(arm, b->anchor, fb);
    v3_add(mb, mb, arm);
    for (int k = 0; k < 3; k++) f[o + k] = fb[k], f[o + 3 + k] = mb[k];
  }
  const lapack_int info = LAPACKE_dposv(LAPACK_ROW_MAJOR, 'U', n, 1, sys.K, n, f, 1);
  int rc = 0;
  if (info != 0) {
    snprintf(err, errlen, "the modal stiffness is not positive definite (LAPACK dposv info = %d)", (int)info);
    rc = -1;
  }
  for (int i = 0; rc == 0 && i < m->nbody; i++) anchor_motion(&m->body[i], sys.dof0[i] < 0 ? NULL : f + sys.dof0[i], u[i]);
  free(f);
  modal_free(&sys);
  return rc;
}

int scenario_modal_shape(const Model *m, int mode, double (*u)[6], char *err, size_t errlen) {
  ModalSystem sys;
  if (modal_assemble(m, &sys, err, errlen)) return -1;
  const int n = sys.n;
  double *w = calloc((size_t)n, sizeof *w);
  const lapack_int info = w && mode >= 0 && mode < n ? LAPACKE_dsygv(LAPACK_ROW_MAJOR, 1, 'V', 'U', n, sys.K, n, sys.M, n, w) : -1;
  int rc = 0;
  if (info != 0) {
    snprintf(err, errlen, "the eigen solver (LAPACK dsygv) failed with info = %d", (int)info);
    rc = -1;
  }
  for (int i = 0; rc == 0 && i < m->nbody; i++) {
    const int o = sys.dof0[i];
    double q[6];
    for (int d = 0; o >= 0 && d < 6; d++) q[d] = sys.K[(size_t)(o + d) * n + mode];
    anchor_motion(&m->body[i], o < 0 ? NULL : q, u[i]);
  }
  free(w);
  modal_free(&sys);
  return rc;
}

int scenario_modal_rayleigh(const Model *m, const double (*u)[6], double *hz, double energy[2],
                            double (*part_energy)[7], char *err, size_t errlen) {
  ModalSystem sys;
  if (modal_assemble(m, &sys, err, errlen)) return -1;
  const int n = sys.n;
  double *q = calloc((size_t)n + 1, sizeof *q);
  if (!q) {
    snprintf(err, errlen, "out of memory for the Rayleigh quotient of %d coordinates", n);
    modal_free(&sys);
    return -1;
  }
  int nb = 0;
  for (int i = 0; i < m->nbody; i++) {
    const int o = sys.dof0[i];
    if (o < 0) continue;
    nb = o + 6 > nb ? o + 6 : nb;
    double qc[4], t[3], r[3], arm[3];
    q_conj(qc, m->body[i].pose0.q);
    q_rotate(r, qc, u[i] + 3);
    q_rotate(t, qc, u[i]);
    v3_cross(arm, r, m->body[i].anchor); /* the origin's motion: t - r x anchor */
    v3_sub(t, t, arm);
    for (int k = 0; k < 3; k++) q[o + k] = t[k], q[o + 3 + k] = r[k];
  }
  /* the warping coordinates condensed: K_ww q_w = -K_wb q_b */
  const int nw = n - nb;
  int rc = 0;
  if (nw > 0) {
    double *Kww = calloc((size_t)nw * nw, sizeof *Kww), *rhs = calloc((size_t)nw, sizeof *rhs);
    if (!Kww || !rhs) {
      snprintf(err, errlen, "out of memory condensing %d warping coordinates", nw);
      rc = -1;
    }
    for (int a = 0; rc == 0 && a < nw; a++) {
      for (int b = 0; b < nw; b++) Kww[a * nw + b] = sys.K[(size_t)(nb + a) * n + nb + b];
      for (int b = 0; b < nb; b++) rhs[a] -= sys.K[(size_t)(nb + a) * n + b] * q[b];
    }
    if (rc == 0 && LAPACKE_dposv(LAPACK_ROW_MAJOR, 'U', nw, 1, Kww, nw, rhs, 1) != 0) {
      snprintf(err, errlen, "condensing the warping failed (its stiffness is not positive definite)");
      rc = -1;
    }
    for (int a = 0; rc == 0 && a < nw; a++) q[nb + a] = rhs[a];
    free(Kww), free(rhs);
  }
  if (rc) { /* nothing filled in */
    free(q);
    modal_free(&sys);
    return rc;
  }
  double U = 0, T = 0;
  for (int a = 0; a < n; a++)
    for (int b = 0; b < n; b++) U += q[a] * sys.K[(size_t)a * n + b] * q[b], T += q[a] * sys.M[(size_t)a * n + b] * q[b];
  *hz = sqrt(U / T) / (2 * M_PI);
  if (energy) energy[0] = U, energy[1] = T;
  for (int e = 0; part_energy && rc == 0 && e < m->nelem; e++)
    for (int p = 0; p < 7; p++) {
      ModalSystem one;
      part_energy[e][p] = 0.0;
      if (modal_assemble_part(m, &one, e, p, err, errlen)) {
        rc = -1;
        break;
      }
      for (int a = 0; a < n; a++)
        for (int b = 0; b < n; b++) part_energy[e][p] += q[a] * one.K[(size_t)a * n + b] * q[b];
      modal_free(&one);
    }
  free(q);
  modal_free(&sys);
  return rc; /* an element's energy that failed: modal_assemble_part's message in err */
}

int scenario_linear_modes(const Model *m, int count, double *hz, double (*share)[6], char *err,
                          size_t errlen) {
  ModalSystem sys;
  if (modal_assemble(m, &sys, err, errlen)) return -1;
  const int n = sys.n, *dof0 = sys.dof0;
  double *K = sys.K, *M = sys.M;
  if (count > n) {
    snprintf(err, errlen, "%d modes asked for, but the model has only %d degrees of freedom", count, n);
    modal_free(&sys);
    return -1;
  }
  double *w = calloc((size_t)n, sizeof *w);
  if (!w) {
    snprintf(err, errlen, "out of memory for the %d x %d modal matrices", n, n);
    modal_free(&sys);
    return -1;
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
    /* Eigenvectors are M-normalised, in the columns of K: energy share phi_i^2 M_ii (the
     * warping inertia is left out of the shares). */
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
  modal_free(&sys);
  free(w);
  return rc;
}

/* A mode whose torsion and a transverse direction both carry at least this share of its
 * kinetic energy is "lateral-torsional" (coupled by the shear-centre offset or the taper). */
#define COUPLED_SHARE 0.2
/* The refinement check: the highest requested frequency may move this much on doubling the
 * elements. */
#define REFINE_LIMIT 0.01

/* What a mode is, from its kinetic energy shares (tx, ty, tz, rx, ry, rz): the direction
 * that carries most of it, or "lateral-torsional (y)" / "(z)" when torsion and a transverse
 * direction both carry COUPLED_SHARE or more. */
const char *scenario_mode_kind(const double share[6]) {
  static const char *const names[6] = {"axial (x)", "transverse y", "transverse z",
                                       "torsion (about x)", "rotation about y", "rotation about z"};
  const int lateral = share[1] >= share[2] ? 1 : 2;
  if (share[3] >= COUPLED_SHARE && share[lateral] >= COUPLED_SHARE)
    return lateral == 1 ? "lateral-torsional (y)" : "lateral-torsional (z)";
  int best = 0;
  for (int d = 1; d < 6; d++)
    if (share[d] > share[best]) best = d;
  return names[best];
}

/* The refinement check: the highest requested frequency of m against that of m->refined
 * (every beam's elements doubled). *change is the relative change (NAN when it cannot be
 * made); a warning goes to log when it is REFINE_LIMIT or more. */
static int refinement_check(const Model *m, int count, double f, double *change, FILE *log, char *err,
                            size_t errlen) {
  *change = NAN;
  if (!m->refined) {
    if (log) fprintf(log, "warning: no refinement check of the modes (the model with the elements doubled: %s)\n",
                     m->refine_error);
    return 0;
  }
  double *hz = calloc((size_t)count, sizeof *hz);
  if (!hz) {
    snprintf(err, errlen, "out of memory");
    return -1;
  }
  int rc = scenario_linear_modes(m->refined, count, hz, NULL, err, errlen);
  if (rc == 0) {
    *change = (hz[count - 1] - f) / f;
    if (log && fabs(*change) >= REFINE_LIMIT)
      fprintf(log,
              "warning: too few elements for %d modes: mode %d moves %+.2f %% (%.6g -> %.6g Hz) when every beam's "
              "elements are doubled (limit %.0f %%); refine the beams' or regions' elements\n",
              count, count, 100.0 * *change, f, hz[count - 1], 100.0 * REFINE_LIMIT);
    else if (log)
      fprintf(log, "refinement check: mode %d moves %+.3f %% when the elements are doubled (limit %.0f %%)\n", count,
              100.0 * *change, 100.0 * REFINE_LIMIT);
  }
  free(hz);
  return rc;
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
      if (hooks && hooks->log) {
        static const char *const tag[6] = {"tx", "ty", "tz", "rx", "ry", "rz"};
        fprintf(hooks->log, "mode %d: %.6g Hz, %s; energy shares", k + 1, hz[k], scenario_mode_kind(share[k]));
        for (int s = 0; s < 6; s++)
          if (share[k][s] >= 0.005) fprintf(hooks->log, " %s %.2f", tag[s], share[k][s]);
        fprintf(hooks->log, "\n");
      }
    }
    double change = NAN;
    if (count > 0) rc = refinement_check(m, count, hz[count - 1], &change, hooks ? hooks->log : NULL, err, errlen);
    if (rc == 0 && isfinite(change)) kpi_set(kpi, "refinement_change_pct", "%", 100.0 * change);
    result->settled = 1; /* nothing to settle: the answer is exact for the linear model */
  }
  free(hz);
  free(share);
  return rc;
}
