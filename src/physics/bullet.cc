/* bullet.cc: the one C++ file. It owns the btMultiBodyDynamicsWorld behind physics.h.
 *
 * Bodies are declared first and built into multibodies at the first row group or step: a
 * body that is not welded is the base of its own btMultiBody (free or fixed), and the bodies
 * welded or hinged to it (directly or through others) are its links, parents before children:
 * fixed links (welds) or revolute joints (hinges). A welded link's pose is its root's pose times
 * the fixed relative pose it had when built; behind a hinge, poses and velocities come from the
 * multibody's joint state.
 *
 * Nothing collides: the bodies have no collision objects at all (a multibody needs none to be
 * integrated), so Bullet's collision pass in the step (bounding boxes, broadphase, islands) has
 * nothing to visit, and its collision configuration is made with pools of one entry (the
 * defaults preallocate 4096 manifolds and algorithms, most of the cost of making a world).
 *
 * The rows do not go through Bullet's constraint solvers (see src/README.md, "Physics facts": the
 * sequential-impulse solver does not converge for these mass ratios, and the MLCP solver's
 * per-row set-up costs more than the rest of the step). Each step the bridge describes its
 * multibodies to rowsolve.c as trees (poses, coordinates, loads), which solves every row
 * implicitly at once and returns each body's load; the loads go to Bullet as link forces, and
 * Bullet's Featherstone step integrates them with the same mass matrix. */
#include <cmath>
#include <cstdio>
#include <cstring>
#include <new>
#include <array>
#include <vector>

#include <btBulletDynamicsCommon.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>

extern "C" {
#include "physics/physics.h"
#include "physics/rowsolve.h"
}

static_assert(sizeof(btScalar) == 8, "ctbarig needs Bullet built with double precision (bullet-float64)");

namespace {

btVector3 to_bt(const double v[3]) { return btVector3(v[0], v[1], v[2]); }

struct Body {
  /* as declared */
  double mass;
  btVector3 inertia;
  btTransform pose0; /* world, at build */
  bool fixed;
  int weld; /* the body it is welded to (or hinged to), or -1 */
  bool hinge = false;       /* a revolute joint to `weld` instead of a weld ... */
  btVector3 pivot{0, 0, 0}, axis{0, 0, 1}; /* ... through this world point, about this world axis */
  /* as built */
  bool moves = false;       /* this link or one between it and the root is hinged: its pose comes
                             * from Bullet's joint state, not from a fixed offset */
  int root = -1;      /* the body that is the base of this body's multibody */
  int link = -1;      /* link index in that multibody, -1 for the base */
  btQuaternion in_root_q{0, 0, 0, 1}; /* pose in the root's frame (identity for the root) */
  btVector3 in_root_p{0, 0, 0};
  btMultiBody *mb = nullptr;
  int tree = -1;      /* index of its multibody in PhysWorld::multibodies */
  btVector3 v_cache{0, 0, 0}, omega_cache{0, 0, 0}; /* world velocities of a link behind a hinge */
};

/* The collision configuration's pools at their smallest (Bullet allocates from the heap past
 * them; the world never asks, as there are no collision objects). */
btDefaultCollisionConstructionInfo small_pools() {
  btDefaultCollisionConstructionInfo info;
  info.m_defaultMaxPersistentManifoldPoolSize = 1;
  info.m_defaultMaxCollisionAlgorithmPoolSize = 1;
  return info;
}

/* A multibody with links behind hinges: the bodies whose velocities come from its joint state. */
struct MovingTree {
  btMultiBody *mb;
  std::vector<int> bodies;
};

}  // namespace

struct PhysWorld {
  PhysSettings settings;
  btDefaultCollisionConfiguration config{small_pools()};
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btMultiBodyConstraintSolver solver; /* idle: the world has no Bullet constraints */
  btMultiBodyDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
  std::vector<Body> bodies;
  std::vector<btMultiBody *> multibodies;
  std::vector<MovingTree> moving;     /* the multibodies with hinged links (cache_link_velocities) */
  std::vector<btVector3> scratch_omega, scratch_vel; /* their tree velocities, one per link + 1 */
  bool built = false;
  /* the rows: group g is rows[row0[g] .. row0[g + 1]) between group_body[g][0] and [1] */
  std::vector<int> row0{0};
  std::vector<std::array<int, 2>> group_body;
  std::vector<PhysRow> rows;
  const PhysRow *shared_rows = nullptr; /* phys_use_rows: the caller's rows, read in place */
  std::vector<double> force; /* N or N m: the rows' forces in the last step */
  RowSolve *rs = nullptr;     /* made at the first step after the last group */
  std::vector<double> u, ext, load; /* coordinates; 6 per body: external and total loads */
  std::vector<double> static_ext;   /* 6 per body: the loads of phys_static_forces */
  bool static_fresh = false; /* the row solver's kinematics and Jacobians are those of the last
                              * phys_static_forces, at the poses now (no displace, restore, step since) */
  std::vector<Pose> pose;     /* every body's pose now */
};

/* World pose of body i, composed with quaternions (no matrix round trip). */
static void body_pose(const PhysWorld *w, int i, btQuaternion &q, btVector3 &p) {
  const Body &b = w->bodies[i];
  if (b.moves) { /* behind a hinge: the link's frame from the multibody's joint state */
    p = b.mb->localPosToWorld(b.link, btVector3(0, 0, 0));
    b.mb->localFrameToWorld(b.link, btMatrix3x3::getIdentity()).getRotation(q);
    return;
  }
  const btQuaternion qr = b.mb->getWorldToBaseRot().inverse();
  q = qr * b.in_root_q;
  p = b.mb->getBasePos() + quatRotate(qr, b.in_root_p);
}

static void body_velocity(const PhysWorld *w, int i, btVector3 &v, btVector3 &omega) {
  const Body &b = w->bodies[i];
  const btMultiBody *mb = b.mb;
  if (b.moves) { /* kept by cache_link_velocities after every step */
    omega = b.omega_cache;
    v = b.v_cache;
    return;
  }
  omega = mb->getBaseOmega();
  v = mb->getBaseVel();
  if (b.link >= 0) v += omega.cross(to_bt(w->pose[(size_t)i].p) - mb->getBasePos()); /* poses: cache_poses */
}

/* One multibody: the root as its base, the bodies welded to it as fixed links. */
static void build_multibody(PhysWorld *w, int root) {
  std::vector<int> members{root}; /* breadth first: parents before children */
  for (size_t k = 0; k < members.size(); k++)
    for (size_t j = 0; j < w->bodies.size(); j++)
      if (w->bodies[j].weld == members[k]) members.push_back((int)j);
  Body &r = w->bodies[root];
  const int nlinks = (int)members.size() - 1;
  btMultiBody *mb = new btMultiBody(nlinks, r.fixed ? 0.0 : r.mass, r.fixed ? btVector3(0, 0, 0) : r.inertia, r.fixed, false);
  mb->setBasePos(r.pose0.getOrigin());
  mb->setWorldToBaseRot(r.pose0.getRotation().inverse());
  for (int k = 1; k <= nlinks; k++) {
    Body &b = w->bodies[members[k]];
    const Body &parent = w->bodies[b.weld];
    b.link = k - 1;
    b.root = root;
    const btTransform in_root = r.pose0.inverse() * b.pose0;
    b.in_root_q = r.pose0.getRotation().inverse() * b.pose0.getRotation();
    b.in_root_p = in_root.getOrigin();
    const btTransform rel = parent.pose0.inverse() * b.pose0; /* this body in its parent's frame */
    b.moves = b.hinge || parent.moves;
    if (b.hinge) {
      const btQuaternion qp = parent.pose0.getRotation(), qb = b.pose0.getRotation();
      mb->setupRevolute(b.link, b.mass, b.inertia, parent.link, rel.getRotation().inverse(),
                        quatRotate(qb.inverse(), b.axis).normalized(), quatRotate(qp.inverse(), b.pivot - parent.pose0.getOrigin()),
                        quatRotate(qb.inverse(), b.pose0.getOrigin() - b.pivot), false);
    } else {
      mb->setupFixed(b.link, b.mass, b.inertia, parent.link, rel.getRotation().inverse(), rel.getOrigin(),
                     btVector3(0, 0, 0));
    }
  }
  r.root = root;
  r.link = -1;
  mb->setLinearDamping(0.0);
  mb->setAngularDamping(0.0);
  mb->setMaxCoordinateVelocity(1e30);
  mb->setCanSleep(false);
  mb->setHasSelfCollision(false);
  mb->finalizeMultiDof();
  w->world.addMultiBody(mb, 0, 0);
  MovingTree moving{mb, {}};
  for (int body : members) {
    Body &b = w->bodies[body];
    b.mb = mb;
    b.tree = (int)w->multibodies.size();
    if (b.moves) moving.bodies.push_back(body);
  }
  if (!moving.bodies.empty()) {
    w->moving.push_back(moving);
    if ((size_t)nlinks + 1 > w->scratch_omega.size()) {
      w->scratch_omega.resize((size_t)nlinks + 1);
      w->scratch_vel.resize((size_t)nlinks + 1);
    }
  }
  w->multibodies.push_back(mb);
}

static void cache_poses(PhysWorld *w);

static void build(PhysWorld *w) {
  if (w->built) return;
  w->built = true;
  for (size_t i = 0; i < w->bodies.size(); i++)
    if (w->bodies[i].weld < 0) build_multibody(w, (int)i);
  w->ext.assign(6 * w->bodies.size(), 0.0);
  w->load.assign(6 * w->bodies.size(), 0.0);
  cache_poses(w);
}

/* The world velocities of the links behind hinges, from each multibody's tree velocities (in
 * the links' frames) once per step, so that reading them costs nothing: only the multibodies
 * with such links, only those links (linear in the bodies). */
static void cache_link_velocities(PhysWorld *w) {
  btVector3 *om = w->scratch_omega.data(), *ve = w->scratch_vel.data();
  for (const MovingTree &t : w->moving) {
    t.mb->compTreeLinkVelocities(om, ve);
    for (int i : t.bodies) {
      Body &b = w->bodies[(size_t)i];
      const btMatrix3x3 R = t.mb->localFrameToWorld(b.link, btMatrix3x3::getIdentity());
      b.omega_cache = R * om[(size_t)b.link + 1];
      b.v_cache = R * ve[(size_t)b.link + 1];
    }
  }
}

/* Every body's pose into w->pose (after the build and after every step). */
static void cache_poses(PhysWorld *w) {
  w->pose.resize(w->bodies.size());
  for (size_t i = 0; i < w->bodies.size(); i++) {
    btQuaternion q;
    btVector3 p;
    body_pose(w, (int)i, q, p);
    Pose &x = w->pose[i];
    x.p[0] = p.x(), x.p[1] = p.y(), x.p[2] = p.z();
    x.q[0] = q.x(), x.q[1] = q.y(), x.q[2] = q.z(), x.q[3] = q.w();
  }
}

/* The multibodies as rowsolve's trees, and the row solver for the groups declared so far. */
static bool make_row_solve(PhysWorld *w) {
  const int nb = (int)w->bodies.size(), nt = (int)w->multibodies.size();
  std::vector<RsBody> rb((size_t)nb);
  std::vector<RsTree> rt((size_t)nt);
  for (int t = 0; t < nt; t++) {
    const btMultiBody *mb = w->multibodies[(size_t)t];
    rt[(size_t)t].free_base = !mb->hasFixedBase();
    rt[(size_t)t].ndof = (rt[(size_t)t].free_base ? 6 : 0) + mb->getNumDofs();
  }
  for (int i = 0; i < nb; i++) {
    const Body &b = w->bodies[(size_t)i];
    RsBody &r = rb[(size_t)i];
    r.tree = b.tree;
    r.parent = b.weld;
    r.dof = b.hinge ? (rt[(size_t)b.tree].free_base ? 6 : 0) + b.mb->getLink(b.link).m_dofOffset : -1;
    const btQuaternion qi = b.pose0.getRotation().inverse();
    const btVector3 axis = quatRotate(qi, b.axis), pivot = quatRotate(qi, b.pivot - b.pose0.getOrigin());
    for (int k = 0; k < 3; k++) r.axis[k] = axis[k], r.pivot[k] = pivot[k], r.inertia[k] = b.inertia[k];
    r.mass = b.mass;
  }
  rs_free(w->rs);
  w->rs = rs_create(nb, rb.data(), nt, rt.data(), (int)w->group_body.size(), w->row0.data(),
                    reinterpret_cast<const int(*)[2]>(w->group_body.data()));
  w->u.assign(w->rs ? (size_t)rs_coordinates(w->rs) : 0, 0.0);
  return w->rs != nullptr;
}

/* The trees' coordinates now, tree after tree: a free base's angular and linear velocity, then
 * the joint rates. */
static void gather_coordinates(PhysWorld *w) {
  double *u = w->u.data();
  for (const btMultiBody *mb : w->multibodies) {
    if (!mb->hasFixedBase()) {
      const btVector3 o = mb->getBaseOmega(), v = mb->getBaseVel();
      for (int k = 0; k < 3; k++) u[k] = o[k], u[3 + k] = v[k];
      u += 6;
    }
    for (int l = 0; l < mb->getNumLinks(); l++)
      if (mb->getLink(l).m_dofCount == 1) u[mb->getLink(l).m_dofOffset] = mb->getJointVel(l);
    u += mb->getNumDofs();
  }
}

/* The bodies' loads (external plus rows) onto the multibodies that move. */
static void apply_loads(PhysWorld *w) {
  for (size_t i = 0; i < w->bodies.size(); i++) {
    Body &b = w->bodies[i];
    const double *L = &w->load[6 * i];
    if (w->bodies[(size_t)b.root].fixed && !b.moves) continue; /* a hinged link of a fixed base moves */
    const btVector3 f(L[0], L[1], L[2]), m(L[3], L[4], L[5]);
    if (b.link < 0) {
      b.mb->addBaseForce(f);
      b.mb->addBaseTorque(m);
    } else {
      b.mb->addLinkForce(b.link, f);
      b.mb->addLinkTorque(b.link, m);
    }
  }
}

extern "C" {

PhysWorld *phys_create(const PhysSettings *settings) {
  PhysWorld *w = new (std::nothrow) PhysWorld();
  if (!w) return NULL;
  w->settings = *settings;
  /* gravity is a load like the others (phys_step), so that the row solve sees it */
  w->world.setGravity(btVector3(0, 0, 0));
  btContactSolverInfo &info = w->world.getSolverInfo();
  info.m_solverMode &= ~SOLVER_USE_WARMSTARTING;
  info.m_globalCfm = 0.0;
  info.m_splitImpulse = 0;
  info.m_timeStep = settings->step;
  return w;
}

void phys_destroy(PhysWorld *w) {
  if (!w) return;
  rs_free(w->rs);
  for (btMultiBody *mb : w->multibodies) {
    w->world.removeMultiBody(mb);
    delete mb;
  }
  delete w;
}

int phys_add_body(PhysWorld *w, double mass, const double inertia[3], const Pose *pose, int fixed) {
  Body b;
  b.mass = mass;
  b.inertia = to_bt(inertia);
  b.pose0 = btTransform(btQuaternion(pose->q[0], pose->q[1], pose->q[2], pose->q[3]), to_bt(pose->p));
  b.fixed = fixed != 0;
  b.weld = -1;
  w->bodies.push_back(b);
  return (int)w->bodies.size() - 1;
}

int phys_weld(PhysWorld *w, int body, int to) {
  if (w->built || body == to || body < 0 || to < 0 || (size_t)body >= w->bodies.size() ||
      (size_t)to >= w->bodies.size() || w->bodies[body].weld >= 0)
    return -1;
  for (int r = to; r >= 0; r = w->bodies[r].weld)
    if (r == body) return -1; /* a loop of welds */
  w->bodies[body].weld = to;
  return 0;
}

int phys_hinge(PhysWorld *w, int body, int to, const double pivot[3], const double axis[3]) {
  const double n = std::sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
  if (!(n > 0.0) || phys_weld(w, body, to)) return -1;
  Body &b = w->bodies[body];
  b.hinge = true;
  b.pivot = to_bt(pivot);
  b.axis = to_bt(axis) / n;
  return 0;
}

int phys_add_row_group(PhysWorld *w, int body_a, int body_b, int nrows) {
  build(w);
  PhysRow blank;
  std::memset(&blank, 0, sizeof blank);
  blank.body_a = body_a;
  blank.body_b = body_b;
  blank.k = 1.0;
  w->rows.insert(w->rows.end(), (size_t)nrows, blank);
  w->force.resize(w->rows.size(), 0.0);
  w->row0.push_back((int)w->rows.size());
  w->group_body.push_back({body_a, body_b});
  rs_free(w->rs); /* made again, with this group, at the next step */
  w->rs = nullptr;
  w->shared_rows = nullptr; /* the caller's rows no longer hold every group's */
  return (int)w->group_body.size() - 1;
}

void phys_set_rows(PhysWorld *w, int group, const PhysRow *rows) {
  if (w->shared_rows) /* back to the world's own rows: every group's as the caller's were */
    std::memcpy(w->rows.data(), w->shared_rows, w->rows.size() * sizeof *w->shared_rows);
  w->shared_rows = nullptr;
  std::memcpy(&w->rows[(size_t)w->row0[(size_t)group]], rows,
              (size_t)(w->row0[(size_t)group + 1] - w->row0[(size_t)group]) * sizeof *rows);
}

int phys_use_rows(PhysWorld *w, const PhysRow *rows, int nrows) {
  if (rows && nrows != w->row0.back()) return -1;
  w->shared_rows = rows;
  return 0;
}

void phys_set_external(PhysWorld *w, int body, const double force[3], const double torque[3]) {
  build(w);
  double *e = &w->ext[6 * (size_t)body];
  for (int k = 0; k < 3; k++) e[k] = force[k], e[3 + k] = torque[k];
}

/* The world built and its row solver made (both once). */
static bool ready(PhysWorld *w) {
  build(w);
  return w->rs || make_row_solve(w);
}

int phys_coordinates(PhysWorld *w, unsigned char *rotation) {
  if (!ready(w)) return -1;
  if (rotation) rs_coordinate_kinds(w->rs, rotation);
  return rs_coordinates(w->rs);
}

void phys_static_forces(PhysWorld *w, const PhysRow *rows, const double (*ext)[6], double *r, double *ref,
                        double *kdiag) {
  if (!ready(w)) return;
  std::vector<double> &e = w->static_ext;
  e.resize(6 * w->bodies.size());
  for (size_t i = 0; i < w->bodies.size(); i++)
    for (int k = 0; k < 6; k++) e[6 * i + k] = ext[i][k] + (k < 3 ? w->bodies[i].mass * w->settings.gravity[k] : 0.0);
  rs_static_forces(w->rs, w->pose.data(), reinterpret_cast<const double(*)[6]>(e.data()), rows, r, ref, kdiag);
  w->static_fresh = true;
}

/* The loads plus the world's gravity, a dead load at each body's origin. */
static std::vector<PhysLoad> with_gravity(const PhysWorld *w, const PhysLoad *loads, int nload) {
  std::vector<PhysLoad> all(loads, loads + nload);
  const double *g = w->settings.gravity;
  if (g[0] == 0.0 && g[1] == 0.0 && g[2] == 0.0) return all;
  for (size_t i = 0; i < w->bodies.size(); i++) {
    PhysLoad l;
    std::memset(&l, 0, sizeof l);
    l.body = (int)i;
    for (int k = 0; k < 3; k++) l.point[k] = w->pose[i].p[k], l.force[k] = w->bodies[i].mass * g[k];
    all.push_back(l);
  }
  return all;
}

int phys_static_correction(PhysWorld *w, const PhysRow *rows, const PhysLoad *loads, int nload, int geometric,
                           double length, const double *r, double *dq, int *held) {
  if (!ready(w)) return -1;
  const std::vector<PhysLoad> all = with_gravity(w, loads, nload);
  const int rc = rs_static_correction(w->rs, w->pose.data(), rows, all.data(), (int)all.size(), geometric, w->static_fresh,
                                      length, r, dq, held);
  w->static_fresh = true; /* both leave the kinematics and Jacobians of these poses and rows */
  return rc;
}

int phys_static_tangent(PhysWorld *w, const PhysRow *rows, const PhysLoad *loads, int nload, int geometric, double *K) {
  if (!ready(w)) return -1;
  const std::vector<PhysLoad> all = with_gravity(w, loads, nload);
  const int n = rs_static_tangent(w->rs, w->pose.data(), rows, all.data(), (int)all.size(), geometric, 0, K);
  w->static_fresh = true;
  return n;
}

int phys_static_resolve(PhysWorld *w, const double *r, double *dq) {
  return w->rs ? rs_static_resolve(w->rs, r, dq) : -1;
}

void phys_displace(PhysWorld *w, const double *dq) {
  if (!ready(w)) return;
  w->static_fresh = false;
  for (btMultiBody *mb : w->multibodies) {
    if (!mb->hasFixedBase()) {
      const btVector3 phi(dq[0], dq[1], dq[2]), dp(dq[3], dq[4], dq[5]);
      const double a = phi.length();
      const btQuaternion turn = a > 0.0 ? btQuaternion(phi / a, a) : btQuaternion(0, 0, 0, 1);
      btQuaternion q = turn * mb->getWorldToBaseRot().inverse(); /* the base's frame in the world, turned */
      q.normalize();
      mb->setWorldToBaseRot(q.inverse());
      mb->setBasePos(mb->getBasePos() + dp);
      mb->setBaseVel(btVector3(0, 0, 0));
      mb->setBaseOmega(btVector3(0, 0, 0));
      dq += 6;
    }
    for (int l = 0; l < mb->getNumLinks(); l++)
      if (mb->getLink(l).m_dofCount == 1) {
        mb->setJointPos(l, mb->getJointPos(l) + dq[mb->getLink(l).m_dofOffset]);
        mb->setJointVel(l, 0.0);
      }
    dq += mb->getNumDofs();
  }
  cache_link_velocities(w);
  cache_poses(w);
}

int phys_state_size(PhysWorld *w) {
  build(w);
  int n = 0;
  for (const btMultiBody *mb : w->multibodies) n += 13 + 2 * mb->getNumLinks();
  return n;
}

void phys_save_state(PhysWorld *w, double *x) {
  build(w);
  for (const btMultiBody *mb : w->multibodies) {
    const btVector3 p = mb->getBasePos(), v = mb->getBaseVel(), o = mb->getBaseOmega();
    const btQuaternion q = mb->getWorldToBaseRot();
    for (int k = 0; k < 3; k++) x[k] = p[k], x[3 + k] = v[k], x[6 + k] = o[k];
    x[9] = q.x(), x[10] = q.y(), x[11] = q.z(), x[12] = q.w();
    x += 13;
    for (int l = 0; l < mb->getNumLinks(); l++) {
      const bool joint = mb->getLink(l).m_dofCount == 1;
      *x++ = joint ? mb->getJointPos(l) : 0.0;
      *x++ = joint ? mb->getJointVel(l) : 0.0;
    }
  }
}

void phys_restore_state(PhysWorld *w, const double *x) {
  build(w);
  w->static_fresh = false;
  for (btMultiBody *mb : w->multibodies) {
    mb->setBasePos(btVector3(x[0], x[1], x[2]));
    mb->setBaseVel(btVector3(x[3], x[4], x[5]));
    mb->setBaseOmega(btVector3(x[6], x[7], x[8]));
    mb->setWorldToBaseRot(btQuaternion(x[9], x[10], x[11], x[12]));
    x += 13;
    for (int l = 0; l < mb->getNumLinks(); l++, x += 2)
      if (mb->getLink(l).m_dofCount == 1) {
        mb->setJointPos(l, x[0]);
        mb->setJointVel(l, x[1]);
      }
  }
  cache_link_velocities(w);
  cache_poses(w);
}

int phys_step(PhysWorld *w, char *err, size_t errlen) {
  w->static_fresh = false;
  if (!ready(w)) {
    std::snprintf(err, errlen, "cannot make the row solver (out of memory, or a body tree it cannot order)");
    return -1;
  }
  gather_coordinates(w);
  for (size_t i = 0; i < w->bodies.size(); i++)
    for (int k = 0; k < 3; k++) w->ext[6 * i + k] += w->bodies[i].mass * w->settings.gravity[k];
  const int solved = rs_solve(w->rs, w->settings.step, w->settings.explicit_forces, w->pose.data(), w->u.data(),
                              reinterpret_cast<const double(*)[6]>(w->ext.data()),
                              w->shared_rows ? w->shared_rows : w->rows.data(), w->force.data(),
                              reinterpret_cast<double(*)[6]>(w->load.data()));
  std::fill(w->ext.begin(), w->ext.end(), 0.0); /* the external loads are for this step only */
  if (solved) {
    std::snprintf(err, errlen, "the direct row solve failed: the %d-row system is not positive definite "
                  "or gave a non-finite force", rs_rows(w->rs));
    return -1;
  }
  apply_loads(w);
  w->world.stepSimulation(w->settings.step, 0, w->settings.step);
  cache_link_velocities(w);
  cache_poses(w);
  for (size_t i = 0; i < w->multibodies.size(); i++) {
    const btMultiBody *mb = w->multibodies[i];
    const btVector3 p = mb->getBasePos(), v = mb->getBaseVel(), o = mb->getBaseOmega();
    if (!std::isfinite(p.x() + p.y() + p.z() + v.x() + v.y() + v.z() + o.x() + o.y() + o.z())) {
      std::snprintf(err, errlen, "the state of multibody %zu is not finite", i);
      return -1;
    }
  }
  return 0;
}

void phys_get_pose(PhysWorld *w, int body, Pose *pose) {
  build(w);
  *pose = w->pose[(size_t)body];
}

void phys_get_velocity(PhysWorld *w, int body, double v[3], double omega[3]) {
  build(w);
  btVector3 a, o;
  body_velocity(w, body, a, o);
  v[0] = a.x(); v[1] = a.y(); v[2] = a.z();
  omega[0] = o.x(); omega[1] = o.y(); omega[2] = o.z();
}

void phys_row_forces(const PhysWorld *w, int group, double *force) {
  for (int r = w->row0[(size_t)group]; r < w->row0[(size_t)group + 1]; r++) *force++ = w->force[(size_t)r];
}

int phys_last_row_count(const PhysWorld *w) { return w->rs ? rs_rows(w->rs) : 0; }

void phys_step_counts(const PhysWorld *w, long *steps, long *factorisations, long *corrections) {
  *steps = *factorisations = *corrections = 0;
  if (w->rs) rs_step_counts(w->rs, steps, factorisations, corrections);
}

void phys_solve_shape(const PhysWorld *w, int *coordinates, int *bandwidth) {
  *coordinates = w->rs ? rs_coordinates(w->rs) : 0;
  *bandwidth = w->rs ? rs_bandwidth(w->rs) : 0;
}

}  /* extern "C" */
