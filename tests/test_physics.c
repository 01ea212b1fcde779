/* test_physics.c: the Bullet bridge and its compliant rows.
 *  - a 0.05 kg node on a 1e11 N/m row is stable at h = 1e-3 s and settles to F/k;
 *  - a chain of 0.05 kg nodes on beam elements of 1e8 to 1e11 N/m (mass ratio 1e4 to the
 *    clamp-side node) is stable at h = 1e-3 s and gives the series-spring static answer;
 *  - explicit forces (addBaseForce) give the same static answer at a small step;
 *  - at rest a row's force is exactly -k C;
 *  - a welded body is a fixed link: it moves with its root, carries its mass (momentum of
 *    the pair), takes rows and external forces, and rows between two parts of one multibody
 *    are internal;
 *  - a row's bias is a force: implicit with a stiffness, a plain force without;
 *  - a hinged body is a revolute Featherstone link: a pendulum swings with the closed-form
 *    period, and a row on the hinged link holds it at T / k;
 *  - the velocities read back are those the poses move with, for every body of several
 *    multibodies (a free body, a pendulum, a free base with a welded and a hinged link):
 *    against the differences of their poses, step by step;
 *  - in motion, a mass on a spring-damper row follows the implicit step's own recurrence,
 *    v+ (1 + h (h k + c) / m) = v - h (k x - F) / m, x+ = x + h v+, step for step (a body
 *    turned out of the world axes);
 *  - the row solve with a past step's factor, refined (rowsolve.c), gives the direct solve's
 *    forces and loads (a fresh factorisation every step) on a chain of free bodies with a
 *    hinged link, step after step as the poses drift, and factorises again when they jump. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "elements/beam.h"
#include "physics/physics.h"
#include "physics/rowsolve.h"
#include "util/so3.h"

static void test_single_stiff_row(void) {
  PhysSettings s = {1e-3, {0, 0, 0}, 0};
  PhysWorld *w = phys_create(&s);
  Pose p0, p1;
  pose_identity(&p0);
  pose_identity(&p1);
  p1.p[0] = 0.1;
  const double I[3] = {1e-5, 1e-5, 1e-5};
  const int a = phys_add_body(w, 0, I, &p0, 1), b = phys_add_body(w, 0.05, I, &p1, 0);
  const int g = phys_add_row_group(w, a, b, 6);
  const double k = 1e11, F = 1200.0;
  char err[256] = "";
  int ok = 1;
  double vmax_late = 0;
  for (int it = 0; it < 500 && ok; it++) {
    Pose pb;
    phys_get_pose(w, b, &pb);
    PhysRow r[6] = {0};
    double rv[3];
    q_to_rotvec(rv, pb.q);
    for (int i = 0; i < 6; i++) {
      r[i].body_a = a;
      r[i].body_b = b;
      v3_copy(r[i].point, pb.p);
      r[i].k = k;
      r[i].c = 1e-4 * k;
      if (i < 3) {
        r[i].lin[i] = 1.0;
        r[i].C = pb.p[i] - p1.p[i];
      } else {
        r[i].ang[i - 3] = 1.0;
        r[i].C = rv[i - 3];
      }
    }
    phys_set_rows(w, g, r);
    const double f[3] = {0, 0, -F}, t[3] = {0, 0, 0};
    phys_set_external(w, b, f, t);
    ok = phys_step(w, err, sizeof err) == 0;
    double v[3], om[3];
    phys_get_velocity(w, b, v, om);
    if (it > 400) vmax_late = fmax(vmax_late, v3_norm(v));
  }
  CHECK(ok);
  Pose pb;
  phys_get_pose(w, b, &pb);
  double rf[6];
  phys_row_forces(w, g, rf);
  CHECK_REL(pb.p[2], -F / k, 1e-6);
  CHECK_NEAR(vmax_late, 0.0, 1e-9);
  CHECK_REL(rf[2], F, 1e-6);       /* row force = -k C at rest */
  CHECK_NEAR(rf[0], 0.0, 1e-6);
  phys_destroy(w);
}

/* A straight chain of n beam elements along x, clamped at node 0, tip force along x:
 * the axial stiffnesses add in series. Element k_axial spans 1e8 .. 1e11 N/m. rows: how the
 * rows reach the world (CHAIN_COPY: phys_set_rows per group; CHAIN_IN_PLACE: phys_use_rows;
 * CHAIN_MIXED: in place, and every third step group 0 by phys_set_rows, which hands the
 * world back its own rows, the other groups' as the caller's array held them). */
enum { CHAIN_COPY, CHAIN_IN_PLACE, CHAIN_MIXED };
static double chain_tip_rows(int explicit_forces, double h, int steps, double *vlate, int rows) {
  enum { N = 6 };
  PhysSettings s = {h, {0, 0, 0}, explicit_forces};
  PhysWorld *w = phys_create(&s);
  int body[N + 1];
  const double L = 0.01, I[3] = {2e-7, 2e-7, 2e-7};
  for (int i = 0; i <= N; i++) {
    Pose p;
    pose_identity(&p);
    p.p[0] = i * L;
    body[i] = phys_add_body(w, 0.05, I, &p, i == 0);
  }
  BeamElement e[N];
  int g[N];
  for (int i = 0; i < N; i++) {
    const double EA = pow(10.0, 6.0 + 3.0 * i / (N - 1)) ; /* k = EA/L = 1e8 .. 1e11 */
    BeamProps p = {EA, 0.05 * EA * L * L, 0.1 * EA * L * L, 0.1 * EA * L * L, 0.4 * EA, 0.4 * EA, 0};
    memset(&e[i], 0, sizeof e[i]);
    beam_init(&e[i], &p, L);
    pose_identity(&e[i].frame_a);
    pose_identity(&e[i].frame_b);
    e[i].body_a = body[i];
    e[i].body_b = body[i + 1];
    e[i].beta = explicit_forces ? 0.0 : 1e-4;
    g[i] = phys_add_row_group(w, body[i], body[i + 1], 6);
  }
  char err[256] = "";
  int ok = 1;
  *vlate = 0;
  Pose pose[N + 1];
  PhysRow all[6 * N];
  for (int it = 0; it < steps && ok; it++) {
    for (int i = 0; i <= N; i++) phys_get_pose(w, body[i], &pose[i]);
    for (int i = 0; i < N; i++) {
      beam_rows(&e[i], &pose[i], &pose[i + 1], &all[6 * i]);
      if (rows == CHAIN_COPY) phys_set_rows(w, g[i], &all[6 * i]);
    }
    if (rows != CHAIN_COPY && phys_use_rows(w, all, 6 * N)) ok = 0, snprintf(err, sizeof err, "phys_use_rows refused");
    if (rows == CHAIN_MIXED && it % 3 == 2) phys_set_rows(w, g[0], &all[0]);
    const double f[3] = {1000.0, 0, 0}, t[3] = {0, 0, 0};
    phys_set_external(w, body[N], f, t);
    ok = phys_step(w, err, sizeof err) == 0;
    if (it > steps * 9 / 10) {
      double v[3], om[3];
      phys_get_velocity(w, body[N], v, om);
      *vlate = fmax(*vlate, v3_norm(v));
    }
  }
  if (!ok) fprintf(stderr, "chain: %s\n", err);
  Pose tip;
  phys_get_pose(w, body[N], &tip);
  phys_destroy(w);
  return ok ? tip.p[0] - N * L : NAN;
}

static double chain_tip(int explicit_forces, double h, int steps, double *vlate) {
  return chain_tip_rows(explicit_forces, h, steps, vlate, CHAIN_COPY);
}

/* The rows read in place (phys_use_rows) give the same bits as copied group by group, and so
 * does a step whose group 0 came by phys_set_rows in between (the other groups then read the
 * caller's rows as copied back into the world); a wrong count is refused. */
static void test_rows_in_place(void) {
  double v0, v1, v2;
  const double copy = chain_tip_rows(0, 1e-3, 300, &v0, CHAIN_COPY);
  const double in_place = chain_tip_rows(0, 1e-3, 300, &v1, CHAIN_IN_PLACE);
  const double mixed = chain_tip_rows(0, 1e-3, 300, &v2, CHAIN_MIXED);
  printf("rows in place: tip %.12e m copied, %.12e in place, %.12e mixed\n", copy, in_place, mixed);
  CHECK(isfinite(copy) && copy == in_place && copy == mixed);
  PhysSettings s = {1e-3, {0, 0, 0}, 0};
  PhysWorld *w = phys_create(&s);
  Pose p;
  pose_identity(&p);
  const double I[3] = {1e-3, 1e-3, 1e-3};
  const int a = phys_add_body(w, 0, I, &p, 1), b = phys_add_body(w, 1.0, I, &p, 0);
  phys_add_row_group(w, a, b, 2);
  PhysRow r[3] = {{0}};
  CHECK(phys_use_rows(w, r, 3) == -1);
  CHECK(phys_use_rows(w, r, 2) == 0);
  phys_destroy(w);
}

static void test_stiff_chain(void) {
  double want = 0;
  for (int i = 0; i < 6; i++) want += 1000.0 / (pow(10.0, 6.0 + 3.0 * i / 5.0) / 0.01);
  double vlate;
  const double got = chain_tip(0, 1e-3, 2000, &vlate);
  printf("stiff chain, implicit h = 1 ms: %.9e m (series springs %.9e m), late speed %.2e m/s\n",
         got, want, vlate);
  CHECK_REL(got, want, 1e-6);
  CHECK_NEAR(vlate, 0.0, 1e-9);
}

/* Six rows of stiffness k holding `body` at its start, world axes, at its origin. */
static void hold_rows(PhysWorld *w, int ground, int body, const Pose *start, double k, PhysRow r[6]) {
  Pose p;
  phys_get_pose(w, body, &p);
  double qi[4], qr[4], rv[3];
  q_conj(qi, start->q);
  q_mul(qr, p.q, qi);
  q_to_rotvec(rv, qr);
  for (int i = 0; i < 6; i++) {
    memset(&r[i], 0, sizeof r[i]);
    r[i].body_a = ground;
    r[i].body_b = body;
    v3_copy(r[i].point, p.p);
    r[i].k = k;
    r[i].c = 1e-3 * k;
    if (i < 3) {
      r[i].lin[i] = 1.0;
      r[i].C = p.p[i] - start->p[i];
    } else {
      r[i].ang[i - 3] = 1.0;
      r[i].C = rv[i - 3];
    }
  }
}

/* Root P (2 kg) at the origin, Q (1 kg) welded at x = 0.3 m, turned 90 deg about z. */
static PhysWorld *welded_pair(int *ground, int *P, int *Q, Pose *pq) {
  PhysSettings s = {1e-3, {0, 0, 0}, 0};
  PhysWorld *w = phys_create(&s);
  Pose p0;
  pose_identity(&p0);
  pose_identity(pq);
  pq->p[0] = 0.3;
  const double z[3] = {0, 0, M_PI / 2};
  q_from_rotvec(pq->q, z);
  const double I[3] = {0.01, 0.02, 0.03};
  *ground = phys_add_body(w, 0, I, &p0, 1);
  *P = phys_add_body(w, 2.0, I, &p0, 0);
  *Q = phys_add_body(w, 1.0, I, pq, 0);
  CHECK(phys_weld(w, *Q, *P) == 0);
  CHECK(phys_weld(w, *P, *Q) == -1); /* a loop */
  return w;
}

static void test_weld_momentum(void) {
  int G, P, Q;
  Pose pq;
  PhysWorld *w = welded_pair(&G, &P, &Q, &pq);
  const double F[3] = {0, 0, 30}, T0[3] = {0, 0, 0};
  phys_set_external(w, Q, F, T0);
  char err[256];
  CHECK(phys_step(w, err, sizeof err) == 0);
  double vp[3], op[3], vq[3], oq[3];
  phys_get_velocity(w, P, vp, op);
  phys_get_velocity(w, Q, vq, oq);
  /* the pair's momentum is F h whatever it turns; both parts turn together */
  CHECK_REL((2.0 * vp[2] + 1.0 * vq[2]), 30.0 * 1e-3, 1e-6);
  CHECK_NEAR(v3_dist(op, oq), 0.0, 1e-15);
  CHECK(op[1] < 0.0); /* an upward force at +x turns it about -y */
  Pose a, b;
  phys_get_pose(w, P, &a);
  phys_get_pose(w, Q, &b);
  double rel[3];
  v3_sub(rel, b.p, a.p);
  CHECK_NEAR(v3_norm(rel), 0.3, 1e-12); /* rigid */
  phys_destroy(w);
}

/* The pair held at one part, loaded at the other, settles to the lever-arm answer; also with
 * an internal row between the two parts and a bias row. */
static void test_weld_statics(int hold_link) {
  int G, P, Q;
  Pose pq, p0;
  PhysWorld *w = welded_pair(&G, &P, &Q, &pq);
  pose_identity(&p0);
  const int held = hold_link ? Q : P, loaded = hold_link ? P : Q;
  const Pose start = hold_link ? pq : p0;
  const int g = phys_add_row_group(w, G, held, 6);
  const int internal = phys_add_row_group(w, P, Q, 1);
  const int pull = phys_add_row_group(w, G, held, 1);
  const double k = 1e6, F[3] = {0, 0, -100}, T0[3] = {0, 0, 0};
  char err[256] = "";
  int ok = 1;
  for (int it = 0; it < 3000 && ok; it++) {
    PhysRow r[6], ri, rp;
    hold_rows(w, G, held, &start, k, r);
    phys_set_rows(w, g, r);
    memset(&ri, 0, sizeof ri);
    ri.body_a = P, ri.body_b = Q, ri.lin[1] = 1.0, ri.C = 0.01, ri.k = 1e5, ri.c = 10;
    v3_copy(ri.point, pq.p);
    phys_set_rows(w, internal, &ri);
    memset(&rp, 0, sizeof rp); /* a plain 20 N up at the held point: k = c = 0 */
    rp.body_a = G, rp.body_b = held, rp.lin[2] = 1.0, rp.bias = 20.0;
    v3_copy(rp.point, r[0].point);
    phys_set_rows(w, pull, &rp);
    phys_set_external(w, loaded, F, T0);
    ok = phys_step(w, err, sizeof err) == 0;
  }
  CHECK(ok);
  double rf[6], fi, fp;
  phys_row_forces(w, g, rf);
  phys_row_forces(w, internal, &fi);
  phys_row_forces(w, pull, &fp);
  const double arm = hold_link ? -0.3 : 0.3; /* x of the loaded part from the held one */
  CHECK_REL(rf[2], 80.0, 1e-6);   /* 100 N down minus the 20 N pull */
  CHECK_REL(rf[4], -(arm * 100.0), 1e-6); /* F's moment about y at the held point is 100 N x arm; the rows oppose it */
  CHECK_NEAR(rf[0], 0.0, 1e-6);
  CHECK_REL(fi, -1e5 * 0.01, 1e-9); /* internal: exactly -k C, and nothing moves for it */
  CHECK_REL(fp, 20.0, 1e-12);
  Pose ph;
  phys_get_pose(w, held, &ph);
  CHECK_REL(ph.p[2] - start.p[2], -80.0 / k, 1e-5);
  printf("welded pair held at %s: row forces z %.9g N, about y %.9g N m, internal %.9g N\n",
         hold_link ? "the link" : "the base", rf[2], rf[4], fi);
  phys_destroy(w);
}

/* A 1 kg bob 0.5 m below a hinge about y, let go at 5 deg: T = 2 pi sqrt(I_pivot / (m g L))
 * (1 + theta0^2 / 16). */
static void test_hinge_pendulum(void) {
  PhysSettings s = {1e-3, {0, 0, -9.81}, 0};
  PhysWorld *w = phys_create(&s);
  Pose g, b;
  pose_identity(&g);
  pose_identity(&b);
  const double L = 0.5, th0 = 5.0 * M_PI / 180.0, I[3] = {1e-3, 1e-3, 1e-3};
  b.p[0] = L * sin(th0), b.p[2] = -L * cos(th0);
  const double turn[3] = {0, th0, 0}; /* the bob's frame turned with it */
  q_from_rotvec(b.q, turn);
  const int G = phys_add_body(w, 0, I, &g, 1), B = phys_add_body(w, 1.0, I, &b, 0);
  const double pivot[3] = {0, 0, 0}, axis[3] = {0, 1, 0}, zero[3] = {0, 0, 0};
  CHECK(phys_hinge(w, B, G, pivot, zero) == -1); /* no axis */
  CHECK(phys_hinge(w, B, G, pivot, axis) == 0);
  char err[256];
  double last_x = 0.0, t_cross[3] = {0, 0, 0}, max_r = 0.0, min_r = 1.0;
  int ncross = 0, ok = 1;
  for (int k = 1; k <= 5000 && ncross < 3 && ok; k++) {
    ok = phys_step(w, err, sizeof err) == 0;
    Pose p;
    phys_get_pose(w, B, &p);
    const double r = v3_norm(p.p);
    max_r = fmax(max_r, r), min_r = fmin(min_r, r);
    if (k > 1 && (last_x > 0) != (p.p[0] > 0)) /* a zero crossing, interpolated */
      t_cross[ncross++] = 1e-3 * (k - 1 + last_x / (last_x - p.p[0]));
    last_x = p.p[0];
  }
  const double Ip = 1e-3 + L * L, T = 2 * M_PI * sqrt(Ip / (9.81 * L)) * (1 + th0 * th0 / 16);
  CHECK(ok && ncross == 3);
  const double period = t_cross[2] - t_cross[0];
  printf("hinged pendulum: period %.6f s (closed form %.6f s), bob on a circle of %.9f..%.9f m\n", period, T, min_r, max_r);
  CHECK_REL(period, T, 2e-3);
  CHECK_NEAR(max_r - min_r, 0.0, 1e-9); /* the joint keeps the bob at L */
  phys_destroy(w);
}

/* Velocities read back (phys_get_velocity) against the poses' own differences: after a step,
 * p_k = p_k-1 + h v_k for a base, and a joint angle moves by h times its rate, so a point on a
 * link moves along the chord of its circle: v_k against (p_k - p_k-1) / h to within the chord's
 * turn, h omega / 2 of the speed; omega against the rotation vector of q_k-1^-1 q_k over h. The
 * bodies are declared so that multibodies and bodies are numbered differently: a free body, a
 * pendulum on a fixed base, a free base with a welded link and a link hinged to that one. */
static void test_velocity_readback(void) {
  const double h = 1e-3;
  PhysSettings s = {h, {0, 0, -9.81}, 0};
  PhysWorld *w = phys_create(&s);
  const double I[3] = {2e-3, 3e-3, 4e-3};
  Pose pf, pg, pb, p2, pw, ph;
  pose_identity(&pf), pose_identity(&pg), pose_identity(&pb), pose_identity(&p2), pose_identity(&pw),
      pose_identity(&ph);
  v3_set(pf.p, 1.0, 0.0, 0.0);
  v3_set(pb.p, 0.3, 0.0, -0.4);
  v3_set(p2.p, -1.0, 0.0, 0.0);
  v3_set(pw.p, -1.0, 0.2, 0.0);
  v3_set(ph.p, -0.7, 0.2, -0.1);
  const int F = phys_add_body(w, 1.0, I, &pf, 0);
  const int H2 = phys_add_body(w, 0.5, I, &ph, 0); /* hinged to W, declared before it */
  const int G = phys_add_body(w, 0, I, &pg, 1), B = phys_add_body(w, 1.0, I, &pb, 0);
  const int P2 = phys_add_body(w, 2.0, I, &p2, 0), W = phys_add_body(w, 0.3, I, &pw, 0);
  const double pivot1[3] = {0, 0, 0}, axis1[3] = {0, 1, 0}, pivot2[3] = {-1.0, 0.2, 0.0}, axis2[3] = {0.2, 1, 0.1};
  CHECK(phys_hinge(w, B, G, pivot1, axis1) == 0);
  CHECK(phys_weld(w, W, P2) == 0);
  CHECK(phys_hinge(w, H2, W, pivot2, axis2) == 0);
  const int body[5] = {F, B, P2, W, H2};
  const char *name[5] = {"free body", "pendulum", "free base", "welded link", "hinged link"};
  Pose last[5];
  for (int i = 0; i < 5; i++) phys_get_pose(w, body[i], &last[i]);
  char err[256];
  double worst_v[5] = {0}, worst_w[5] = {0}, top_v[5] = {0}, top_w[5] = {0};
  int ok = 1;
  for (int k = 0; k < 300 && ok; k++) {
    const double push[3] = {0.0, 0.0, 3.0}, twist[3] = {0.0, 0.0, 0.0};
    phys_set_external(w, P2, push, twist); /* the free base is lifted a little: not a free fall */
    ok = phys_step(w, err, sizeof err) == 0;
    for (int i = 0; i < 5; i++) {
      Pose p;
      double v[3], om[3], dp[3], th[3];
      phys_get_pose(w, body[i], &p);
      phys_get_velocity(w, body[i], v, om);
      v3_sub(dp, p.p, last[i].p);
      v3_scale(dp, dp, 1.0 / h);
      so3_relative_rotvec(last[i].q, p.q, th); /* in the body's frame at k - 1 */
      q_rotate(th, last[i].q, th);
      v3_scale(th, th, 1.0 / h);
      worst_v[i] = fmax(worst_v[i], v3_dist(v, dp)), top_v[i] = fmax(top_v[i], v3_norm(v));
      worst_w[i] = fmax(worst_w[i], v3_dist(om, th)), top_w[i] = fmax(top_w[i], v3_norm(om));
      last[i] = p;
    }
  }
  CHECK(ok);
  for (int i = 0; i < 5; i++) {
    printf("velocity read-back, %-11s: |v - dp/h| %.3g of %.4g m/s, |omega - dtheta/h| %.3g of %.4g rad/s\n", name[i],
           worst_v[i], top_v[i], worst_w[i], top_w[i]);
    CHECK(top_v[i] > 0.05); /* every body moved */
    CHECK(worst_v[i] < 2e-3 * top_v[i]);
    CHECK(worst_w[i] < 2e-3 * fmax(top_w[i], 1e-3) + 1e-9);
  }
  CHECK(top_w[1] > 0.1 && top_w[4] > 0.1); /* the pendulum and the hinged link swing */
  phys_destroy(w);
}

/* A torsion row of k = 100 N m/rad on a hinged link and 5 N m about the axis: 0.05 rad. */
static void test_hinge_row(void) {
  PhysSettings s = {1e-3, {0, 0, 0}, 0};
  PhysWorld *w = phys_create(&s);
  Pose g, b;
  pose_identity(&g);
  pose_identity(&b);
  b.p[0] = 0.3;
  const double I[3] = {1e-2, 1e-2, 1e-2}, pivot[3] = {0, 0, 0}, axis[3] = {0, 0, 1};
  const int G = phys_add_body(w, 0, I, &g, 1), B = phys_add_body(w, 2.0, I, &b, 0);
  CHECK(phys_hinge(w, B, G, pivot, axis) == 0);
  const int grp = phys_add_row_group(w, G, B, 1);
  char err[256];
  int ok = 1;
  for (int k = 0; k < 3000 && ok; k++) {
    Pose p;
    phys_get_pose(w, B, &p);
    double rv[3];
    q_to_rotvec(rv, p.q);
    PhysRow r;
    memset(&r, 0, sizeof r);
    r.body_a = G, r.body_b = B, r.ang[2] = 1.0, r.C = rv[2], r.k = 100.0, r.c = 5.0;
    v3_copy(r.point, p.p);
    phys_set_rows(w, grp, &r);
    const double f[3] = {0, 0, 0}, t[3] = {0, 0, 5.0};
    phys_set_external(w, B, f, t);
    ok = phys_step(w, err, sizeof err) == 0;
  }
  CHECK(ok);
  Pose p;
  phys_get_pose(w, B, &p);
  double rv[3], v[3], om[3];
  q_to_rotvec(rv, p.q);
  phys_get_velocity(w, B, v, om);
  printf("hinged link on a torsion row: %.9f rad (T / k = 0.05), at %.6f, %.6f m\n", rv[2], p.p[0], p.p[1]);
  CHECK_REL(rv[2], 0.05, 1e-6);
  CHECK_REL(p.p[0], 0.3 * cos(0.05), 1e-6);
  CHECK_REL(p.p[1], 0.3 * sin(0.05), 1e-6);
  CHECK_NEAR(v3_norm(om), 0.0, 1e-9);
  phys_destroy(w);
}

/* A 2 kg body, turned, on one spring-damper row along z through its centre of mass, released
 * 10 mm above the rest length under a 5 N load. */
static void test_implicit_recurrence(void) {
  const double h = 1e-3, m = 2.0, k = 4e4, c = 30.0, F = -5.0;
  PhysSettings s = {h, {0, 0, 0}, 0};
  PhysWorld *w = phys_create(&s);
  Pose p0, p1;
  pose_identity(&p0);
  pose_identity(&p1);
  const double turn[3] = {0.3, -0.2, 0.5};
  q_from_rotvec(p1.q, turn);
  p1.p[2] = 0.01;
  const double I[3] = {1e3, 1e3, 1e3};
  const int a = phys_add_body(w, 0, I, &p0, 1), b = phys_add_body(w, m, I, &p1, 0);
  const int g = phys_add_row_group(w, a, b, 1);
  double x = 0.01, v = 0.0, worst = 0.0;
  char err[256] = "";
  int ok = 1;
  for (int it = 0; it < 300 && ok; it++) {
    Pose pb;
    phys_get_pose(w, b, &pb);
    PhysRow r = {0};
    r.body_a = a, r.body_b = b;
    v3_copy(r.point, pb.p);
    r.lin[2] = 1.0;
    r.C = pb.p[2];
    r.k = k, r.c = c;
    phys_set_rows(w, g, &r);
    const double f[3] = {0, 0, F}, t[3] = {0, 0, 0};
    phys_set_external(w, b, f, t);
    ok = phys_step(w, err, sizeof err) == 0;
    v = (v - h * (k * x - F) / m) / (1.0 + h * (h * k + c) / m);
    x += h * v;
    phys_get_pose(w, b, &pb);
    worst = fmax(worst, fabs(pb.p[2] - x));
  }
  CHECK(ok);
  Pose pb;
  phys_get_pose(w, b, &pb);
  printf("spring-damper row in motion: z %.9f mm after 300 steps, recurrence %.9f mm, worst gap %.2e m\n",
         1e3 * pb.p[2], 1e3 * x, worst);
  CHECK_NEAR(worst, 0.0, 1e-12);
  CHECK(fabs(x - F / k) > 1e-5); /* still moving: the check is on the dynamics, not the rest state */
  phys_destroy(w);
}

/* The chain for test_refined_solve at step `it` (jump: everything turned 0.2 rad more): a fixed
 * ground, four free bodies along x, a link hinged to the last about z; rows between neighbours
 * (and the link back to the first body: a group across trees, through Jacobians). */
#define RC_BODIES 6
#define RC_GROUPS 6
static void refined_chain_state(int it, double drift, int jump, Pose *pose, double *u, double (*ext)[6], PhysRow *rows,
                                const int (*gb)[2]) {
  for (int i = 0; i < RC_BODIES; i++) {
    const double turn[3] = {0.01 * i + drift * it * 1e-2 * sin(i + 1.0), (jump ? 0.2 : 0.0) + drift * it * 1e-2 * cos(i),
                            0.02 * i + drift * it * 2e-2};
    q_from_rotvec(pose[i].q, turn);
    v3_set(pose[i].p, 0.1 * i + drift * it * 1e-4 * cos(3.0 * i), drift * it * 2e-4 * sin(i), drift * it * 1e-4);
    if (i == 0) pose_identity(&pose[i]);
    for (int k = 0; k < 6; k++) ext[i][k] = k == 2 ? -9.81 * (0.2 + 0.1 * i) : 0.0;
  }
  for (int j = 0; j < 4 * 6 + 1; j++) u[j] = 1e-3 * sin(0.7 * j + 0.1 * it);
  for (int g = 0; g < RC_GROUPS; g++)
    for (int r = 0; r < 6; r++) {
      PhysRow *x = &rows[6 * g + r];
      memset(x, 0, sizeof *x);
      x->body_a = gb[g][0], x->body_b = gb[g][1];
      for (int k = 0; k < 3; k++) x->point[k] = 0.5 * (pose[gb[g][0]].p[k] + pose[gb[g][1]].p[k]) + 0.01 * (k == r % 3);
      if (r < 3) x->lin[r] = 1.0, x->k = 1e8 * (1.0 + g);
      else x->ang[r - 3] = 1.0, x->k = 1e5 * (1.0 + r);
      x->c = 1e-3 * x->k;
      x->C = 1e-5 * sin(g + 2.0 * r + 0.05 * it);
    }
}

static void test_refined_solve(void) {
  const double h = 1e-3;
  RsBody body[RC_BODIES];
  RsTree tree[5];
  memset(body, 0, sizeof body);
  for (int i = 0; i < RC_BODIES; i++) {
    body[i].tree = i < 5 ? i : 4, body[i].parent = i < 5 ? -1 : 4, body[i].dof = i < 5 ? -1 : 6;
    body[i].mass = 0.2 + 0.1 * i;
    v3_set(body[i].inertia, 1e-3 * (1 + i), 2e-3, 3e-3);
  }
  v3_set(body[5].axis, 0, 0, 1);
  v3_set(body[5].pivot, -0.05, 0, 0);
  for (int t = 0; t < 5; t++) tree[t].ndof = t == 0 ? 0 : t == 4 ? 7 : 6, tree[t].free_base = t > 0;
  const int gb[RC_GROUPS][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 4}, {4, 5}, {5, 1}};
  int row0[RC_GROUPS + 1];
  for (int g = 0; g <= RC_GROUPS; g++) row0[g] = 6 * g;
  RowSolve *A = rs_create(RC_BODIES, body, 5, tree, RC_GROUPS, row0, gb);
  RowSolve *B = rs_create(RC_BODIES, body, 5, tree, RC_GROUPS, row0, gb);
  CHECK(A && B);
  if (!A || !B) return;
  rs_set_factor_reuse(B, 0);
  Pose pose[RC_BODIES];
  double u[25], ext[RC_BODIES][6], fa[6 * RC_GROUPS], fb[6 * RC_GROUPS], la[RC_BODIES][6], lb[RC_BODIES][6];
  PhysRow rows[6 * RC_GROUPS];
  double worst_f = 0.0, worst_l = 0.0;
  long steps, fact, corr, fact_drift = 0, corr_drift = 0, fact_jump = 0, fact_b = 0;
  int ok = 1;
  for (int it = 0; it < 60 && ok; it++) {
    const int jump = it >= 50; /* from step 50 on, everything turned 0.2 rad more */
    refined_chain_state(it, 1e-6, jump, pose, u, ext, rows, gb);
    ok = rs_solve(A, h, 0, pose, u, (const double(*)[6])ext, rows, fa, la) == 0 &&
         rs_solve(B, h, 0, pose, u, (const double(*)[6])ext, rows, fb, lb) == 0;
    double top_f = 0.0, top_l = 0.0, df = 0.0, dl = 0.0;
    for (int r = 0; r < 6 * RC_GROUPS; r++) top_f = fmax(top_f, fabs(fb[r])), df = fmax(df, fabs(fa[r] - fb[r]));
    for (int i = 0; i < RC_BODIES; i++)
      for (int k = 0; k < 6; k++) top_l = fmax(top_l, fabs(lb[i][k])), dl = fmax(dl, fabs(la[i][k] - lb[i][k]));
    worst_f = fmax(worst_f, df / top_f), worst_l = fmax(worst_l, dl / top_l);
    rs_step_counts(A, &steps, &fact, &corr);
    if (it == 49) fact_drift = fact, corr_drift = corr;
    if (it == 50) fact_jump = fact;
  }
  CHECK(ok);
  rs_step_counts(B, &steps, &fact_b, &corr);
  printf("refined row solve: %d coordinates, kd %d; 50 drifting steps: %ld factorisations, %ld corrections; the jump "
         "factorised again: %s; worst |f - f_direct| %.2e, loads %.2e (of the largest); direct: %ld of %ld steps factorised\n",
         rs_coordinates(A), rs_bandwidth(A), fact_drift, corr_drift, fact_jump > fact_drift ? "yes" : "no", worst_f, worst_l,
         fact_b, steps);
  CHECK(fact_drift < 10 && corr_drift > 0); /* the past factor was used, and corrected */
  CHECK(fact_jump == fact_drift + 1);        /* 0.2 rad: too far for the old factor */
  CHECK(fact_b == steps && steps == 60);
  CHECK_NEAR(worst_f, 0.0, 1e-12);
  CHECK_NEAR(worst_l, 0.0, 1e-12);
  rs_free(A);
  rs_free(B);
}

int main(void) {
  test_refined_solve();
  test_single_stiff_row();
  test_implicit_recurrence();
  test_stiff_chain();
  test_rows_in_place();
  test_weld_momentum();
  test_weld_statics(0);
  test_weld_statics(1);
  test_hinge_pendulum();
  test_hinge_row();
  test_velocity_readback();
  return check_report("test_physics");
}
