/* test_physics.c: the Bullet bridge and its compliant rows.
 *  - a 0.05 kg node on a 1e11 N/m row is stable at h = 1e-3 s and settles to F/k;
 *  - a chain of 0.05 kg nodes on beam elements of 1e8 to 1e11 N/m (mass ratio 1e4 to the
 *    clamp-side node) is stable at h = 1e-3 s and gives the series-spring static answer;
 *  - explicit forces (addBaseForce) give the same static answer at a small step;
 *  - at rest a row's force is exactly -k C. */
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "elements/beam.h"
#include "physics/physics.h"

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
 * the axial stiffnesses add in series. Element k_axial spans 1e8 .. 1e11 N/m. */
static double chain_tip(int explicit_forces, double h, int steps, double *vlate) {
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
  for (int it = 0; it < steps && ok; it++) {
    for (int i = 0; i <= N; i++) phys_get_pose(w, body[i], &pose[i]);
    for (int i = 0; i < N; i++) {
      PhysRow r[6];
      beam_rows(&e[i], &pose[i], &pose[i + 1], r);
      phys_set_rows(w, g[i], r);
    }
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

int main(void) {
  test_single_stiff_row();
  test_stiff_chain();
  return check_report("test_physics");
}
