/* rowsolve_internal.h: what rowsolve.c (the implicit step) and statics.c (the static residual
 * and tangent, in the same coordinates) share: the solver's structure and its kinematics.
 * Private to src/physics/. */
#ifndef CTBARIG_ROWSOLVE_INTERNAL_H
#define CTBARIG_ROWSOLVE_INTERNAL_H

#include <stddef.h>

#include "physics/rowsolve.h"

/* The moving ends of a whole group (rowsolve.c): first coordinate, sign (a -, b +) and p_b -
 * p_root of each, in slot order; at_root: b is that tree's base (d = 0: T is the identity). */
typedef struct {
  int n, x[2], at_root[2];
  double sgn[2], d[2][3];
} RsEnds;

struct RowSolve {
  int nbody, ntree, nrow, maxdof, ncoord, kd, last_rows;
  RsBody *body;
  RsTree *tree;
  int *topo;      /* nbody: parents before children */
  int *u0;        /* ntree + 1: first coordinate of each tree in the caller's u */
  int *x0;        /* ntree: first coordinate of each tree in the solve order */
  int *s0;        /* nbody: body i's S (6 x ndof, row major) at S + s0[i] */
  unsigned char *unit; /* nbody: S = (1 0), the base of a free tree */
  int *m0;        /* ntree: tree t's M (ndof x ndof, row major, lower) at M + m0[t] */
  double *S, *M;
  int *slot_tree; /* nrow * 2: the tree of each Jacobian slot of a row, -1 if unused */
  int *row_body;  /* nrow * 2: each row's bodies a and b, its group's (the rows' own are not read) */
  double *jac;    /* nrow * 2 * maxdof: the rows' Jacobians, slot after slot */
  double *band, *rhs; /* (kd + 1) x ncoord, ncoord: K and r, then u+ */
  int ngroup;
  int *row0;      /* ngroup + 1: the groups' rows */
  double *local;  /* (2 maxdof)^2: one group's K block */
  double *jc;     /* 2 maxdof: one row's Jacobian on the group's coordinates */
  int *idx;       /* 2 maxdof: those coordinates in the solve order */
  double (*wrench)[6]; /* nbody: the static solve's loads per body (statics.c) */
  unsigned char *held; /* ncoord: the coordinates the last static tangent held (solve order) */
  int factored;   /* 1: band holds the last static tangent's Cholesky factor (until the next solve) */
  int *root;      /* ntree: each tree's base body */
  unsigned char *rigid; /* nbody: on a free base with welds only between: S = T(p - p_root)^T (rowsolve.c) */
  unsigned char *whole; /* ngroup: every end of the group rigid or still, on two trees (rowsolve.c) */
  unsigned char *need_s; /* nbody: the implicit step reads S_i (or a child's S does) */
  /* the implicit step's solve (rowsolve.c): a past step's factor, refined to this step's K */
  double *step_band;  /* (kd + 1) x ncoord, lower band: the step's K, then its Cholesky factor */
  int step_factor;    /* 1: step_band holds the factor of the K of step length step_h */
  double step_h, knorm; /* that step length, and that K's largest diagonal entry */
  double rscale;      /* the largest single contribution to r this step: what r is known to */
  double *stiff;      /* nrow: h (h k + c) of each row this step (0: a plain force) */
  double *rate;       /* nrow: J u+ of each row (the refinement's last product) */
  double *r0, *res;   /* ncoord: r, and the residual r - K u+ (then its correction) */
  RsEnds *ends;       /* ngroup: the whole groups' ends this step */
  int reuse;          /* 1: refine with the past factor (rs_set_factor_reuse) */
  long nstep, nfactor, nrefine; /* implicit steps, factorisations, corrections (rs_step_counts) */
};

/* 1 when body's tree has coordinates (it can move). */
static inline int rs_moves(const RowSolve *s, int body) { return s->tree[s->body[body].tree].ndof > 0; }

/* S_i of every body at `pose` (see rowsolve.c). */
void rs_kinematics(RowSolve *s, const Pose *pose);
/* q += S^T w for w = (torque; force) on a body with S (n columns; unit: S = 1). */
void rs_add_transposed(const double *S, int n, int unit, const double w[6], double *q);
/* Row `row`'s Jacobian into its slots (after rs_kinematics). */
void rs_row_jacobian(RowSolve *s, const Pose *pose, const PhysRow *r, int row);
/* Where K(i, j), i <= j (solve-order coordinates), is in the upper band, column major. */
size_t rs_band_index(const RowSolve *s, int i, int j);

#endif
