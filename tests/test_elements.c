/* test_elements.c: the force elements (tables, laws, spring, damper, bump stop, bush), each
 * against hand-computed values, and a spring and a bush in the physics world settling to
 * their static answers; and a beam element past torsional buckling (its twist row's exact
 * tangent against the closed form, and a run that rests there is not settled). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "elements/bumpstop.h"
#include "elements/bush.h"
#include "elements/damper.h"
#include "elements/spring.h"
#include "elements/table.h"
#include "elements/beam.h"
#include "physics/physics.h"
#include "rig_run.h"

static Table table3(double x0, double y0, double x1, double y1, double x2, double y2) {
  Table t;
  memset(&t, 0, sizeof t);
  t.n = 3;
  t.x[0] = x0, t.y[0] = y0, t.x[1] = x1, t.y[1] = y1, t.x[2] = x2, t.y[2] = y2;
  return t;
}

static void test_table(void) {
  const Table t = table3(-1.0, -2.0, 0.0, 0.0, 2.0, 1.0);
  double s;
  int ex;
  CHECK_NEAR(table_eval(&t, -0.5, &s, &ex), -1.0, 1e-15);
  CHECK_NEAR(s, 2.0, 1e-15);
  CHECK(!ex);
  CHECK_NEAR(table_eval(&t, 1.0, &s, &ex), 0.5, 1e-15);
  CHECK_NEAR(s, 0.5, 1e-15);
  CHECK_NEAR(table_eval(&t, 2.0, &s, &ex), 1.0, 1e-15); /* the last row itself */
  CHECK(!ex);
  /* beyond the ends: linear extrapolation with the end segments' slopes, flagged */
  CHECK_NEAR(table_eval(&t, 4.0, &s, &ex), 2.0, 1e-15);
  CHECK(ex);
  CHECK_NEAR(s, 0.5, 1e-15);
  CHECK_NEAR(table_eval(&t, -3.0, &s, &ex), -6.0, 1e-15);
  CHECK(ex);
  CHECK_NEAR(s, 2.0, 1e-15);
  double x;
  CHECK(table_invert(&t, 0.75, &x) == 0);
  CHECK_NEAR(x, 1.5, 1e-15);
  const Table flat = table3(0, 0, 1, 1, 2, 1);
  CHECK(table_invert(&flat, 0.5, &x) == -1);
  Law l = {0, 25e3, t};
  CHECK_NEAR(law_eval(&l, 0.01, &s, &ex), 250.0, 1e-12);
  CHECK_NEAR(s, 25e3, 1e-12);
}

static void two_poses(Pose *a, Pose *b, double dz) {
  pose_identity(a);
  pose_identity(b);
  b->p[2] = dz;
}

static void test_spring(void) {
  Spring sp;
  memset(&sp, 0, sizeof sp);
  sp.ends.body_a = 0, sp.ends.body_b = 1;
  sp.law.k = 25e3; /* 25 N/mm */
  sp.free_length = 0.300;
  Pose a, b;
  two_poses(&a, &b, 0.250);
  const double v0[6] = {0};
  PhysRow r;
  SpringOut o;
  spring_row(&sp, &a, &b, v0, v0, &r, &o);
  CHECK_NEAR(o.length, 0.250, 1e-15);
  CHECK_REL(o.force, 1250.0, 1e-12); /* 25 N/mm x 50 mm */
  CHECK_REL(r.bias, 1250.0, 1e-12);  /* pushes b away from a, along +z */
  CHECK_NEAR(r.lin[2], 1.0, 1e-15);
  CHECK_REL(r.k, 25e3, 1e-12);
  CHECK_NEAR(r.C, 0.0, 0.0);
  /* a table spring (progressive), beyond its table: extrapolated and said so */
  sp.law.tabular = 1;
  sp.law.table = table3(0.0, 0.0, 0.02, 400.0, 0.04, 1000.0);
  spring_row(&sp, &a, &b, v0, v0, &r, &o); /* 50 mm: 1000 + 30000 N/m x 10 mm */
  CHECK_REL(o.force, 1300.0, 1e-12);
  CHECK(o.extrapolated);
  CHECK_REL(r.k, 30e3, 1e-12);
}

static void test_damper(void) {
  Damper d;
  memset(&d, 0, sizeof d);
  d.ends.body_a = 0, d.ends.body_b = 1;
  d.force_velocity = table3(-1.0, -1500.0, 0.0, 0.0, 1.0, 1000.0);
  Pose a, b;
  two_poses(&a, &b, 0.4);
  const double va[6] = {0}, vb[6] = {0, 0, 0.5, 0, 0, 0};
  PhysRow r;
  DamperOut o;
  damper_row(&d, &a, &b, va, vb, &r, &o);
  CHECK_NEAR(o.velocity, 0.5, 1e-15);
  CHECK_REL(o.force, 500.0, 1e-12);
  CHECK_REL(r.c, 1000.0, 1e-12);
  CHECK_NEAR(r.k, 0.0, 0.0);
  /* the linearised row gives -F(v) at the current velocity: bias - c v = -500 N */
  CHECK_NEAR(r.bias - r.c * 0.5, -500.0, 1e-9);
  const double vc[6] = {0, 0, -0.5, 0, 0, 0}; /* compression: the other slope */
  damper_row(&d, &a, &b, va, vc, &r, &o);
  CHECK_REL(o.force, -750.0, 1e-12);
  CHECK_REL(r.c, 1500.0, 1e-12);
  CHECK_NEAR(r.bias - r.c * -0.5, 750.0, 1e-9);
}

static void test_bumpstop(void) {
  BumpStop s;
  memset(&s, 0, sizeof s);
  s.ends.body_a = 0, s.ends.body_b = 1;
  s.design_length = 0.40;
  s.clearance = 0.05;
  s.force_displacement = table3(0.0, 0.0, 0.01, 500.0, 0.02, 2000.0);
  Pose a, b;
  const double v0[6] = {0};
  PhysRow r;
  BumpStopOut o;
  for (double L = 0.45; L > 0.3505; L -= 0.01) { /* extended, then closing the gap */
    two_poses(&a, &b, L);
    bumpstop_row(&s, &a, &b, v0, v0, &r, &o);
    CHECK_NEAR(o.force, 0.0, 0.0);
    CHECK_NEAR(r.bias, 0.0, 0.0);
    CHECK_NEAR(r.k, 0.0, 0.0);
  }
  two_poses(&a, &b, 0.335); /* 15 mm beyond contact */
  bumpstop_row(&s, &a, &b, v0, v0, &r, &o);
  CHECK_NEAR(o.penetration, 0.015, 1e-12);
  CHECK_REL(o.force, 1250.0, 1e-9);
  CHECK_REL(r.k, 150e3, 1e-9);
  CHECK_REL(r.bias, 1250.0, 1e-9);
}

static void test_bush_rows(void) {
  Bush bu;
  memset(&bu, 0, sizeof bu);
  bu.body_a = 0, bu.body_b = 1;
  const double turn[3] = {0, 0, 0.5}; /* the bush frame turned 0.5 rad about z */
  pose_identity(&bu.frame_a);
  q_from_rotvec(bu.frame_a.q, turn);
  bu.frame_b = bu.frame_a;
  const double k[6] = {1e6, 2e6, 3e6, 1e3, 2e3, 3e3};
  for (int i = 0; i < 6; i++) bu.law[i].k = k[i], bu.c[i] = 10.0 * (i + 1);
  /* move b by 1 mm along the bush's x axis and turn it 0.01 rad about the bush's z */
  Pose a, b;
  pose_identity(&a);
  pose_identity(&b);
  double ex[3];
  q_axis(ex, bu.frame_a.q, 0);
  v3_scale(b.p, ex, 1e-3);
  const double dz[3] = {0, 0, 0.01};
  q_from_rotvec(b.q, dz);
  PhysRow r[6];
  BushOut o;
  bush_rows(&bu, &a, &b, r, &o);
  CHECK_NEAR(o.deflection[0], 1e-3, 1e-12);
  CHECK_NEAR(o.deflection[1], 0.0, 1e-12);
  CHECK_NEAR(o.deflection[5], 0.01, 1e-12);
  CHECK_REL(r[0].bias, -1e3, 1e-9);
  CHECK_REL(r[5].bias, -30.0, 1e-9);
  CHECK_NEAR(r[1].bias, 0.0, 1e-9);
  CHECK_REL(r[0].lin[0], cos(0.5), 1e-12);
  CHECK_REL(r[2].c, 30.0, 1e-12);
  CHECK(!o.extrapolated);
  /* a table direction beyond its range is flagged */
  bu.law[0].tabular = 1;
  bu.law[0].table = table3(-5e-4, -500.0, 0.0, 0.0, 5e-4, 500.0);
  bush_rows(&bu, &a, &b, r, &o);
  CHECK(o.extrapolated);
  CHECK_REL(r[0].bias, -1e3, 1e-9);
}

/* A 10 kg body hanging on a spring (and damper) settles at m g / k (spring = 1); on a bush
 * turned about z, a force along world x settles to the bush-axes answer (spring = 0; with
 * the spring as well, its preload would tilt with the body and add its geometric stiffness). */
static void test_in_world(int spring) {
  PhysSettings ps = {1e-3, {0, 0, spring ? -9.81 : 0.0}, 0};
  PhysWorld *w = phys_create(&ps);
  Pose p0, p1;
  pose_identity(&p0);
  pose_identity(&p1);
  p1.p[2] = -0.3;
  const double I[3] = {0.1, 0.1, 0.1};
  const int g = phys_add_body(w, 0, I, &p0, 1), body = phys_add_body(w, 10.0, I, &p1, 0);
  const int gs = phys_add_row_group(w, g, body, 1), gd = phys_add_row_group(w, g, body, 1);
  const int gb = phys_add_row_group(w, g, body, 6);
  Spring sp;
  memset(&sp, 0, sizeof sp);
  sp.ends.body_a = g, sp.ends.body_b = body;
  sp.law.k = 1e4;
  sp.free_length = 0.3;
  Damper dm;
  memset(&dm, 0, sizeof dm);
  dm.ends = sp.ends;
  dm.force_velocity = table3(-1, -200, 0, 0, 1, 200);
  Bush bu; /* holds x, y and the rotations; nothing along z */
  memset(&bu, 0, sizeof bu);
  bu.body_a = g, bu.body_b = body;
  pose_identity(&bu.frame_a);
  const double turn[3] = {0, 0, 0.3};
  q_from_rotvec(bu.frame_a.q, turn);
  bu.frame_a.p[2] = -0.3;
  bu.frame_b = bu.frame_a;
  bu.frame_b.p[2] = 0.0;
  const double kb[6] = {spring ? 0.0 : 2e5, spring ? 0.0 : 5e5, spring ? 0.0 : 1e5, 1e3, 1e3, 1e3};
  for (int i = 0; i < 6; i++) bu.law[i].k = kb[i], bu.c[i] = 1e-2 * kb[i];
  char err[256] = "";
  int ok = 1;
  for (int it = 0; it < 4000 && ok; it++) {
    Pose pa, pb;
    double va[6] = {0}, vb[6];
    phys_get_pose(w, g, &pa);
    phys_get_pose(w, body, &pb);
    phys_get_velocity(w, body, vb, vb + 3);
    PhysRow rs, rd, rb[6];
    SpringOut so;
    DamperOut dout;
    BushOut bo;
    spring_row(&sp, &pa, &pb, va, vb, &rs, &so);
    damper_row(&dm, &pa, &pb, va, vb, &rd, &dout);
    bush_rows(&bu, &pa, &pb, rb, &bo);
    if (!spring) memset(&rs, 0, sizeof rs), memset(&rd, 0, sizeof rd); /* k = c = bias = 0: no force */
    phys_set_rows(w, gs, &rs);
    phys_set_rows(w, gd, &rd);
    phys_set_rows(w, gb, rb);
    const double F[3] = {spring ? 0.0 : 100.0, 0, 0}, T[3] = {0, 0, 0};
    phys_set_external(w, body, F, T);
    ok = phys_step(w, err, sizeof err) == 0;
  }
  CHECK(ok);
  Pose pb;
  phys_get_pose(w, body, &pb);
  if (spring) { /* m g / k below the spring's free length */
    CHECK_REL(pb.p[2] - -0.3, -10.0 * 9.81 / 1e4, 1e-9);
    printf("body on a spring: %.9f m below free length (m g / k = %.9f)\n", pb.p[2] + 0.3, -10.0 * 9.81 / 1e4);
  } else { /* 100 N along world x = 100 cos 0.3 along bush x and -100 sin 0.3 along bush y */
    const double ux = 100.0 * cos(0.3) / 2e5, uy = -100.0 * sin(0.3) / 5e5;
    CHECK_REL(pb.p[0], ux * cos(0.3) - uy * sin(0.3), 1e-9);
    CHECK_REL(pb.p[1], ux * sin(0.3) + uy * cos(0.3), 1e-9);
    CHECK_NEAR(pb.p[2] + 0.3, 0.0, 1e-12);
  }
  phys_destroy(w);
}

/* Torsional buckling of one element (beam.h beam_twist_tangent): compressed by d along its axis,
 * untwisted, the twist row's tangent is k3 - N r0^2 / L with N = k0 d (the trapeze term); past
 * N = k3 L / r0^2 it is negative while the row itself stays at 1 % of k3. */
static void test_twist_buckling_element(void) {
  const BeamProps p = {210e9 * 360e-6, 80.77e9 * 1080e-12, 1.7e4, 2.3e4, 5e7, 5e7, 0};
  const double L = 0.025, r0sq = 1.2e-3;
  BeamElement e;
  memset(&e, 0, sizeof e);
  beam_init(&e, &p, L);
  pose_identity(&e.frame_a);
  pose_identity(&e.frame_b);
  e.wagner_r0sq = r0sq;
  const double dcr = e.k[3] * L / (e.k[0] * r0sq); /* the shortening at N = GJ / r0^2 */
  for (int i = 0; i < 2; i++) {
    const double d = (i == 0 ? 0.5 : 2.0) * dcr;
    Pose Ta, Tb;
    pose_identity(&Ta);
    pose_identity(&Tb);
    Tb.p[0] = L - d;
    const double want = e.k[3] - e.k[0] * d * r0sq / L, got = beam_twist_tangent(&e, &Ta, &Tb);
    PhysRow rows[6];
    beam_rows(&e, &Ta, &Tb, rows);
    printf("element compressed to %.1f x GJ / r0^2: twist tangent %.6g N m/rad (closed form %.6g), the row's %.6g\n",
           i == 0 ? 0.5 : 2.0, got, want, rows[3].k);
    CHECK_REL(got, want, 1e-9);
    CHECK(i == 0 ? got > 0.0 : got < 0.0);
    CHECK_REL(rows[3].k, i == 0 ? want : 0.01 * e.k[3], 1e-9);
  }
}

/* A short V beam (60 mm legs at 60 deg, 3 mm, 100 mm, both ends restrained) compressed along its
 * centroid line (the force at the node, the moment that takes it to the centroid): untwisted, by
 * symmetry, it is an equilibrium at any load, stable below GJ_e / r0^2 of its middle elements
 * (137.2 N m^2 / 1200 mm^2 = 114 kN, `ctbarig section`) and unstable above. Both solvers: at half
 * that load the run settles with no element buckled; at 1.5 x the static solver finds the
 * untwisted state and the run is not settled, the point saying why (its two middle elements past
 * torsional buckling); in time the beam leaves it and settles twisted (0.02 rad), stable there. */
static void test_twist_buckling_run(void) {
  for (int solver = 0; solver < 2; solver++)
    for (int i = 0; i < 2; i++) {
      const double N = (i == 0 ? 0.5 : 1.5) * 137.187 / 1.2e-3, zc = 25.98; /* N, mm */
      char load[200], sol[64];
      snprintf(load, sizeof load, "test.loads=[{node: tb.end, force: [0, %.10g, 0], moment: [%.10g, 0, 0]}]", N, -zc * N);
      snprintf(sol, sizeof sol, "test.solver=%s", solver == 0 ? "static" : "dynamic");
      const char *sets[] = {"model.profiles=[{name: p, shape: v, leg: 60, angle: 60, thickness: 3}]",
                            "model.torsion_beams.tb.to=[0, 450, 0]",
                            "model.torsion_beams.tb.regions=[{type: constant, length: 100, elements: 4, stations: [p]}]",
                            "model.torsion_beams.tb.warping=restrained", load, sol};
      Model *m = rig_compile(CTBARIG_SOURCE_DIR "/rigs/torsion_beam_torsion.yaml", sets, 6);
      CHECK(m != NULL);
      if (!m) continue;
      char err[512] = "";
      Channels ch;
      KpiSet kpi;
      ScenarioResult res;
      channels_init(&ch);
      memset(&kpi, 0, sizeof kpi);
      SimData *d = sim_create(m, err, sizeof err);
      const int rc = d ? scenario_run(m, d, NULL, &ch, &kpi, &res, err, sizeof err) : -1;
      CHECK(rc == 0);
      if (rc == 0 && res.npoint > 0) {
        const SimPoint *p = &res.point[res.npoint - 1];
        const double twist = rig_channel(&ch, ch.rows - 1, "tip_rotation");
        printf("V compressed to %.1f x its middle's GJ / r0^2, %s solver: %s, %d elements past torsional buckling "
               "(the first %d), tip rotation %.3g rad\n", i == 0 ? 0.5 : 1.5, solver == 0 ? "static" : "dynamic",
               res.settled ? "settled" : "NOT settled", p->twist_buckled, p->twist_buckled ? p->buckled_element : -1, twist);
        CHECK(res.settled == (p->twist_buckled == 0));
        if (solver == 0 || i == 0) {
          CHECK(res.settled == (i == 0));
          CHECK(p->twist_buckled == (i == 0 ? 0 : 2));
          CHECK(i == 0 || p->buckled_element == m->beam[0].first_elem + 1);
          CHECK(fabs(twist) < 1e-6);
        } else { /* in time it leaves the unstable state for the twisted one, where it is stable */
          CHECK(fabs(twist) > 1e-3);
        }
      }
      sim_free(d);
      model_free(m);
      channels_free(&ch);
    }
}

int main(void) {
  test_twist_buckling_element();
  test_twist_buckling_run();
  test_table();
  test_spring();
  test_damper();
  test_bumpstop();
  test_bush_rows();
  test_in_world(1);
  test_in_world(0);
  return check_report("test_elements");
}
