/* bullet.cc: the one C++ file. It owns the btMultiBodyDynamicsWorld behind physics.h.
 *
 * Bodies are declared first and built into multibodies at the first row group or step: a
 * body that is not welded is the base of its own btMultiBody (free or fixed), and the bodies
 * welded or hinged to it (directly or through others) are its links, parents before children:
 * fixed links (welds) or revolute joints (hinges). A welded link's pose is its root's pose times
 * the fixed relative pose it had when built; behind a hinge, poses and velocities come from the
 * multibody's joint state.
 *
 * What it adds to stock Bullet 3.24 (see DESIGN.md, "Physics facts"):
 *  - RowConstraint, a btMultiBodyConstraint whose rows are the caller's PhysRows turned into
 *    compliant rows: ERP = h k / (h k + c), CFM = 1 / (h (h k + c)).
 *  - DirectSolver, a btMultiBodyMLCPConstraintSolver whose MLCP matrix A = J M^-1 J^T + CFM
 *    carries each row's own CFM on the diagonal (the stock class adds only the global CFM) and
 *    the cross terms of rows whose two ends lie on the same multibody (the stock class drops
 *    them). A is assembled only where two rows share a multibody, and solved by
 *    BilateralSolver: every row here is bilateral, so A is symmetric positive definite and a
 *    Cholesky factorisation (LAPACK; banded when the rows' order makes A banded, as along a
 *    beam) solves it directly. Rows with limits go to Dantzig. A failed factorisation counts
 *    as a solver fallback, which stops the run.
 *  - An explicit mode that applies the same rows as forces with addBaseForce/addBaseTorque,
 *    for the benchmark that shows why the implicit rows are needed. */
#include <cmath>
#include <cstdio>
#include <cstring>
#include <new>
#include <vector>

#include <btBulletDynamicsCommon.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <BulletDynamics/Featherstone/btMultiBodyMLCPConstraintSolver.h>
#include <BulletDynamics/MLCPSolvers/btDantzigSolver.h>
#include <lapacke.h>
#include <algorithm>
#include <map>

extern "C" {
#include "physics/physics.h"
}

static_assert(sizeof(btScalar) == 8, "ctbarig needs Bullet built with double precision (bullet-float64)");

namespace {

btVector3 to_bt(const double v[3]) { return btVector3(v[0], v[1], v[2]); }

/* A group of compliant rows between two multibody bases. */
class RowConstraint : public btMultiBodyConstraint {
 public:
  RowConstraint(btMultiBody *a, int link_a, btMultiBody *b, int link_b, int nrows, int group)
      : btMultiBodyConstraint(a, b, link_a, link_b, nrows, false, MULTIBODY_CONSTRAINT_FIXED),
        rows(nrows), impulse(nrows, 0.0), id(group) {
    setMaxAppliedImpulse(BT_INFINITY);
    finalizeMultiDof();
  }

  void finalizeMultiDof() override { allocateJacobiansMultiDof(); m_numDofsFinalized = m_jacSizeBoth; }
  int getIslandIdA() const override { return island(m_bodyA, m_linkA); }
  int getIslandIdB() const override { return island(m_bodyB, m_linkB); }
  void debugDraw(btIDebugDraw *) override {}

  void createConstraintRows(btMultiBodyConstraintArray &out, btMultiBodyJacobianData &data,
                            const btContactSolverInfo &info) override {
    const btScalar h = info.m_timeStep;
    for (int i = 0; i < m_numRows; i++) {
      const PhysRow &r = rows[i];
      const btScalar hk_c = h * r.k + r.c;
      if (!(hk_c > 0.0)) { /* no stiffness, no damping: the bias is a plain force */
        impulse[i] = r.bias * h;
        continue;
      }
      btMultiBodySolverConstraint &c = out.expandNonInitializing();
      c.m_orgConstraint = this;
      c.m_orgDofIndex = i;
      const btVector3 p = to_bt(r.point);
      /* Bullet's row rate is n.(v_a - v_b); ours is dC/dt = lin.(v_b - v_a) + ...: negate. */
      const btVector3 lin = -to_bt(r.lin), ang = -to_bt(r.ang);
      const bool angular = lin.length2() == 0.0;
      const btScalar rel_vel = fillMultiBodyConstraint(c, data, 0, 0, ang, lin, p, p, 0.0, info,
                                                       -BT_INFINITY, BT_INFINITY, angular);
      /* Velocity target of the row, (bias - k C) / (h k + c) - J v*, scaled as Bullet
       * scales rhs (for bias = 0 this is -ERP C / h with ERP = h k / (h k + c)). */
      c.m_rhs = ((r.bias - r.k * r.C) / hk_c - rel_vel) * c.m_jacDiagABInv;
      c.m_cfm = 1.0 / (h * hk_c); /* raw CFM; only DirectSolver reads it */
      c.m_rhsPenetration = 0.0;
    }
  }

  std::vector<PhysRow> rows;
  std::vector<double> impulse; /* N s, written by DirectSolver after each solve */
  int id;                      /* solve order (see order_groups): rows are solved in this order */

 private:
  static int island(const btMultiBody *mb, int link) {
    const btMultiBodyLinkCollider *col = link < 0 ? mb->getBaseCollider() : mb->getLink(link).m_collider;
    return col ? col->getIslandTag() : -1;
  }
};

/* Direct MLCP solve of all multibody rows with per-row CFM and same-body cross terms.
 *
 * A = J M^-1 J^T + diag(CFM) couples only rows that share a multibody; a row whose two ends lie
 * on the same multibody couples with itself through both. When every row is bilateral
 * (lo = -inf, hi = +inf), A is symmetric positive definite: it is assembled straight into
 * LAPACK's band storage, in the order the model made the rows (a beam's elements one after the
 * other, whatever order Bullet's islands gave), and factorised by Cholesky (dpbsv; dense dposv
 * when the band is wide). Otherwise the dense A goes to Dantzig. */
class DirectSolver : public btMultiBodyMLCPConstraintSolver {
 public:
  DirectSolver() : btMultiBodyMLCPConstraintSolver(&dantzig) {}
  int last_rows = 0;
  int last_bandwidth = 0;

 protected:
  void createMLCPFast(const btContactSolverInfo &info) override {
    createMLCPFastRigidBody(info);
    const int n = m_multiBodyAllConstraintPtrArray.size();
    last_rows = n;
    if (n == 0) return;
    collect(n);
    if (bilateral) build_band(n);
    else build_dense(n);
  }

  bool solveMLCP(const btContactSolverInfo &info) override {
    const int n = m_multiBodyAllConstraintPtrArray.size();
    bool ok = (n > 0 && bilateral) ? solve_band(n) : btMultiBodyMLCPConstraintSolver::solveMLCP(info);
    if (!ok) return false;
    for (int i = 0; i < n; i++) {
      const btMultiBodySolverConstraint &c = *m_multiBodyAllConstraintPtrArray[i];
      if (!std::isfinite(m_multiBodyX[i])) return false;
      /* every multibody constraint in this world is a RowConstraint */
      static_cast<RowConstraint *>(c.m_orgConstraint)->impulse[c.m_orgDofIndex] = m_multiBodyX[i];
    }
    return true;
  }

 private:
  struct End {
    int row, jac; /* row index; where its Jacobian on this multibody starts */
  };

  static bool movable(const btMultiBody *mb) { return !mb->hasFixedBase() || mb->getNumDofs() > 0; }

  /* Right-hand side, limits, the rows' ends per multibody and the model order. */
  void collect(int n) {
    m_multiBodyB.resize(n);
    m_multiBodyLo.resize(n);
    m_multiBodyHi.resize(n);
    m_multiBodyX.resize(n);
    for (auto &e : ends) e.second.clear(); /* keep the allocations */
    keys.resize(n);
    order.resize(n);
    pos.resize(n);
    bilateral = true;
    for (int i = 0; i < n; i++) {
      const btMultiBodySolverConstraint &c = *m_multiBodyAllConstraintPtrArray[i];
      m_multiBodyB[i] = btFuzzyZero(c.m_jacDiagABInv) ? 0.0 : c.m_rhs / c.m_jacDiagABInv;
      m_multiBodyLo[i] = c.m_lowerLimit;
      m_multiBodyHi[i] = c.m_upperLimit;
      m_multiBodyX[i] = 0.0;
      bilateral = bilateral && c.m_lowerLimit == -BT_INFINITY && c.m_upperLimit == BT_INFINITY &&
                  m_multiBodyLimitDependencies[i] < 0;
      /* a fixed multibody without joints does not move: no coupling through it */
      if (c.m_multiBodyA && movable(c.m_multiBodyA)) ends[c.m_multiBodyA].push_back({i, c.m_jacAindex});
      if (c.m_multiBodyB && movable(c.m_multiBodyB)) ends[c.m_multiBodyB].push_back({i, c.m_jacBindex});
      const RowConstraint *rc = static_cast<const RowConstraint *>(c.m_orgConstraint);
      keys[i] = (long)rc->id * 64 + c.m_orgDofIndex;
      order[i] = i;
    }
    std::sort(order.begin(), order.end(), [this](int a, int b) { return keys[a] < keys[b]; });
    for (int k = 0; k < n; k++) pos[order[k]] = k;
  }

  /* Every coupling J_i M^-1 J_j^T with i <= j (model order) into pairs, and the band. */
  void couplings() {
    pairs.clear();
    kd_now = 0;
    for (const auto &body : ends) {
      const int ndof = body.first->getNumDofs() + 6;
      const std::vector<End> &list = body.second;
      for (const End &ei : list) {
        const btScalar *delta = &m_data.m_deltaVelocitiesUnitImpulse[ei.jac];
        const int pi = pos[ei.row];
        for (const End &ej : list) {
          const int pj = pos[ej.row];
          if (pj < pi) continue; /* the pair's other order gives the same value */
          const btScalar *jac = &m_data.m_jacobians[ej.jac];
          double sum = 0.0;
          for (int k = 0; k < ndof; k++) sum += delta[k] * jac[k];
          pairs.push_back({pi, pj, sum});
          kd_now = std::max(kd_now, pj - pi);
        }
      }
    }
  }

  void build_band(int n) {
    couplings();
    const int kd = kd_now;
    last_bandwidth = kd;
    dense = 4 * kd >= n;
    const int ld = dense ? n : kd + 1;
    band.assign((size_t)ld * n, 0.0);
    /* column major: dense A(i, j) at i + j n; band (upper) at kd + i - j + j (kd + 1) */
    auto at = [&](int i, int j) -> double & { return dense ? band[(size_t)i + (size_t)j * n] : band[(size_t)(kd + i - j) + (size_t)j * ld]; };
    for (const Pair &p : pairs) at(p.i, p.j) += p.v;
    for (int i = 0; i < n; i++) at(pos[i], pos[i]) += m_multiBodyAllConstraintPtrArray[i]->m_cfm;
  }

  bool solve_band(int n) {
    rhs.resize(n);
    for (int k = 0; k < n; k++) rhs[k] = m_multiBodyB[order[k]];
    const int kd = last_bandwidth;
    const lapack_int info = dense ? LAPACKE_dposv_work(LAPACK_COL_MAJOR, 'U', n, 1, band.data(), n, rhs.data(), n)
                                  : LAPACKE_dpbsv_work(LAPACK_COL_MAJOR, 'U', n, kd, 1, band.data(), kd + 1, rhs.data(), n);
    if (info != 0) return false;
    for (int k = 0; k < n; k++) m_multiBodyX[order[k]] = rhs[k];
    return true;
  }

  void build_dense(int n) {
    m_multiBodyA.resize(n, n);
    m_multiBodyA.setZero();
    btScalar *A = m_multiBodyA.getBufferPointerWritable();
    couplings();
    for (const Pair &p : pairs) {
      A[(size_t)order[p.i] * n + order[p.j]] += p.v;
      if (p.i != p.j) A[(size_t)order[p.j] * n + order[p.i]] += p.v;
    }
    for (int i = 0; i < n; i++) A[(size_t)i * n + i] += m_multiBodyAllConstraintPtrArray[i]->m_cfm;
  }

  struct Pair {
    int i, j; /* model-order positions, i <= j */
    double v;
  };
  btDantzigSolver dantzig;
  std::map<const btMultiBody *, std::vector<End>> ends;
  std::vector<long> keys; /* model order of each row */
  std::vector<int> order, pos; /* order[k]: the row solved k-th; pos[row] = k */
  std::vector<double> band, rhs;
  std::vector<Pair> pairs;
  int kd_now = 0;
  bool bilateral = true, dense = false;
};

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
  btMultiBodyLinkCollider *collider = nullptr;
  btVector3 force{0, 0, 0}, torque{0, 0, 0};
  btVector3 v_cache{0, 0, 0}, omega_cache{0, 0, 0}; /* world velocities of a link behind a hinge */
};

}  // namespace

struct PhysWorld {
  PhysSettings settings;
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  DirectSolver solver;
  btMultiBodyDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
  btSphereShape marker{0.001};
  std::vector<Body> bodies;
  std::vector<btMultiBody *> multibodies;
  std::vector<RowConstraint *> groups;
  bool built = false;
  bool ordered = false;
};

/* The order the direct solve takes the row groups in: reverse Cuthill-McKee on the graph of
 * groups that share a movable multibody, so that A is banded whatever order the model made
 * them in (a CTBA's arm couples its bush, spring, actuator and the beam's end element). */
static void order_groups(PhysWorld *w) {
  const int n = (int)w->groups.size();
  std::map<const btMultiBody *, std::vector<int>> on;
  for (int g = 0; g < n; g++) {
    RowConstraint *rc = w->groups[g];
    const btMultiBody *ends[2] = {rc->getMultiBodyA(), rc->getMultiBodyB()};
    for (int k = 0; k < 2; k++)
      if (ends[k] && (!ends[k]->hasFixedBase() || ends[k]->getNumDofs() > 0) && (k == 0 || ends[1] != ends[0]))
        on[ends[k]].push_back(g);
  }
  std::vector<std::vector<int>> adj(n);
  for (const auto &mb : on)
    for (int a : mb.second)
      for (int b : mb.second)
        if (a != b) adj[a].push_back(b);
  for (auto &list : adj) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
  }
  std::vector<int> order, seen(n, 0);
  for (int start = 0; (int)order.size() < n;) {
    int best = -1; /* an unvisited group of least degree starts the next component */
    for (int g = 0; g < n; g++)
      if (!seen[g] && (best < 0 || adj[g].size() < adj[best].size())) best = g;
    start = best;
    seen[start] = 1;
    for (size_t head = order.size(), k = (order.push_back(start), head); k < order.size(); k++) {
      std::vector<int> next;
      for (int b : adj[order[k]])
        if (!seen[b]) next.push_back(b), seen[b] = 1;
      std::stable_sort(next.begin(), next.end(), [&](int a, int b) { return adj[a].size() < adj[b].size(); });
      order.insert(order.end(), next.begin(), next.end());
    }
  }
  for (int k = 0; k < n; k++) w->groups[order[n - 1 - k]]->id = k;
  w->ordered = true;
}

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

static btVector3 body_origin(const PhysWorld *w, int i) {
  btQuaternion q;
  btVector3 p;
  body_pose(w, i, q, p);
  return p;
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
  if (b.link >= 0) v += omega.cross(body_origin(w, i) - mb->getBasePos());
}

static btMultiBodyLinkCollider *make_collider(PhysWorld *w, btMultiBody *mb, int link, const btTransform &tr) {
  btMultiBodyLinkCollider *col = new btMultiBodyLinkCollider(mb, link);
  col->setCollisionShape(&w->marker);
  col->setWorldTransform(tr);
  col->setActivationState(DISABLE_DEACTIVATION);
  w->world.addCollisionObject(col, 0, 0); /* no contacts: group and mask 0 */
  return col;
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
  for (int body : members) {
    Body &b = w->bodies[body];
    b.mb = mb;
    b.collider = make_collider(w, mb, b.link, b.pose0);

    if (b.link < 0) mb->setBaseCollider(b.collider);
    else mb->getLink(b.link).m_collider = b.collider;
  }
  w->multibodies.push_back(mb);
}

static void build(PhysWorld *w) {
  if (w->built) return;
  w->built = true;
  for (size_t i = 0; i < w->bodies.size(); i++)
    if (w->bodies[i].weld < 0) build_multibody(w, (int)i);
}

static void apply_explicit_rows(PhysWorld *w) {
  for (RowConstraint *rc : w->groups) {
    for (size_t i = 0; i < rc->rows.size(); i++) {
      const PhysRow &r = rc->rows[i];
      Body &a = w->bodies[r.body_a], &b = w->bodies[r.body_b];
      const btVector3 p = to_bt(r.point), lin = to_bt(r.lin), ang = to_bt(r.ang);
      const btVector3 ra = p - body_origin(w, r.body_a), rb = p - body_origin(w, r.body_b);
      btVector3 va, oa, vb, ob;
      body_velocity(w, r.body_a, va, oa);
      body_velocity(w, r.body_b, vb, ob);
      const double rate = lin.dot(vb + ob.cross(rb) - va - oa.cross(ra)) + ang.dot(ob - oa);
      const double f = r.bias - r.k * r.C - r.c * rate;
      rc->impulse[i] = f * w->settings.step;
      b.force += f * lin;
      b.torque += rb.cross(f * lin) + f * ang;
      a.force -= f * lin;
      a.torque -= ra.cross(f * lin) + f * ang;
    }
  }
}

/* Rows the implicit solve leaves out (no stiffness and no damping) act as plain forces. */
static void apply_bias_rows(PhysWorld *w) {
  const double h = w->settings.step;
  for (RowConstraint *rc : w->groups) {
    for (size_t i = 0; i < rc->rows.size(); i++) {
      const PhysRow &r = rc->rows[i];
      if (h * r.k + r.c > 0.0 || r.bias == 0.0) continue;
      Body &a = w->bodies[r.body_a], &b = w->bodies[r.body_b];
      const btVector3 p = to_bt(r.point), lin = to_bt(r.lin), ang = to_bt(r.ang);
      const btVector3 ra = p - body_origin(w, r.body_a), rb = p - body_origin(w, r.body_b);
      b.force += r.bias * lin;
      b.torque += rb.cross(r.bias * lin) + r.bias * ang;
      a.force -= r.bias * lin;
      a.torque -= ra.cross(r.bias * lin) + r.bias * ang;
    }
  }
}

/* The world velocities of the links behind hinges, from each multibody's tree velocities (in
 * the links' frames) once per step, so that reading them costs nothing. */
static void cache_link_velocities(PhysWorld *w) {
  std::vector<btVector3> om, ve;
  for (const btMultiBody *mb : w->multibodies) {
    bool any = false;
    for (const Body &b : w->bodies) any |= b.mb == mb && b.moves;
    if (!any) continue;
    om.resize((size_t)mb->getNumLinks() + 1);
    ve.resize((size_t)mb->getNumLinks() + 1);
    mb->compTreeLinkVelocities(om.data(), ve.data());
    for (Body &b : w->bodies)
      if (b.mb == mb && b.moves) {
        const btMatrix3x3 R = mb->localFrameToWorld(b.link, btMatrix3x3::getIdentity());
        b.omega_cache = R * om[(size_t)b.link + 1];
        b.v_cache = R * ve[(size_t)b.link + 1];
      }
  }
}

extern "C" {

PhysWorld *phys_create(const PhysSettings *settings) {
  PhysWorld *w = new (std::nothrow) PhysWorld();
  if (!w) return NULL;
  w->settings = *settings;
  w->world.setGravity(to_bt(settings->gravity));
  btContactSolverInfo &info = w->world.getSolverInfo();
  info.m_solverMode &= ~SOLVER_USE_WARMSTARTING;
  info.m_globalCfm = 0.0;
  info.m_splitImpulse = 0;
  info.m_timeStep = settings->step;
  return w;
}

void phys_destroy(PhysWorld *w) {
  if (!w) return;
  for (RowConstraint *rc : w->groups) {
    w->world.removeMultiBodyConstraint(rc);
    delete rc;
  }
  for (Body &b : w->bodies) {
    if (!b.collider) continue;
    w->world.removeCollisionObject(b.collider);
    delete b.collider;
  }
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
  const Body &a = w->bodies[body_a], &b = w->bodies[body_b];
  RowConstraint *rc = new RowConstraint(a.mb, a.link, b.mb, b.link, nrows, (int)w->groups.size());
  for (PhysRow &r : rc->rows) {
    std::memset(&r, 0, sizeof r);
    r.body_a = body_a;
    r.body_b = body_b;
    r.k = 1.0;
  }
  w->groups.push_back(rc);
  w->ordered = false;
  if (!w->settings.explicit_forces) w->world.addMultiBodyConstraint(rc);
  return (int)w->groups.size() - 1;
}

void phys_set_rows(PhysWorld *w, int group, const PhysRow *rows) {
  RowConstraint *rc = w->groups[group];
  for (size_t i = 0; i < rc->rows.size(); i++) rc->rows[i] = rows[i];
}

void phys_set_external(PhysWorld *w, int body, const double force[3], const double torque[3]) {
  w->bodies[body].force = to_bt(force);
  w->bodies[body].torque = to_bt(torque);
}

int phys_step(PhysWorld *w, char *err, size_t errlen) {
  build(w);
  if (!w->ordered) order_groups(w);
  if (w->settings.explicit_forces) apply_explicit_rows(w);
  else apply_bias_rows(w);
  for (Body &b : w->bodies) {
    if (!w->bodies[b.root].fixed || b.moves) { /* a hinged link of a fixed base moves too */
      if (b.link < 0) {
        b.mb->addBaseForce(b.force);
        b.mb->addBaseTorque(b.torque);
      } else {
        b.mb->addLinkForce(b.link, b.force);
        b.mb->addLinkTorque(b.link, b.torque);
      }
    }
    b.force.setZero();
    b.torque.setZero();
  }
  const int fallbacks = w->solver.getNumFallbacks();
  w->world.stepSimulation(w->settings.step, 0, w->settings.step);
  if (w->solver.getNumFallbacks() != fallbacks) {
    std::snprintf(err, errlen, "the direct constraint solver failed (the factorisation of the %d-row system "
                  "failed and Bullet fell back to PGS)", w->solver.last_rows);
    return -1;
  }
  cache_link_velocities(w);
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
  btQuaternion q;
  btVector3 p;
  body_pose(w, body, q, p);
  pose->p[0] = p.x(); pose->p[1] = p.y(); pose->p[2] = p.z();
  pose->q[0] = q.x(); pose->q[1] = q.y(); pose->q[2] = q.z(); pose->q[3] = q.w();
}

void phys_get_velocity(PhysWorld *w, int body, double v[3], double omega[3]) {
  build(w);
  btVector3 a, o;
  body_velocity(w, body, a, o);
  v[0] = a.x(); v[1] = a.y(); v[2] = a.z();
  omega[0] = o.x(); omega[1] = o.y(); omega[2] = o.z();
}

void phys_row_forces(const PhysWorld *w, int group, double *force) {
  const RowConstraint *rc = w->groups[group];
  for (size_t i = 0; i < rc->impulse.size(); i++) force[i] = rc->impulse[i] / w->settings.step;
}

int phys_last_row_count(const PhysWorld *w) { return w->solver.last_rows; }

}  /* extern "C" */
