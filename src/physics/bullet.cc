/* bullet.cc: the one C++ file. It owns the btMultiBodyDynamicsWorld behind physics.h.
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
  RowConstraint(btMultiBody *a, btMultiBody *b, int nrows, int group)
      : btMultiBodyConstraint(a, b, -1, -1, nrows, false, MULTIBODY_CONSTRAINT_FIXED),
        rows(nrows), impulse(nrows, 0.0), id(group) {
    setMaxAppliedImpulse(BT_INFINITY);
    finalizeMultiDof();
  }

  void finalizeMultiDof() override { allocateJacobiansMultiDof(); m_numDofsFinalized = m_jacSizeBoth; }
  int getIslandIdA() const override { return island(m_bodyA); }
  int getIslandIdB() const override { return island(m_bodyB); }
  void debugDraw(btIDebugDraw *) override {}

  void createConstraintRows(btMultiBodyConstraintArray &out, btMultiBodyJacobianData &data,
                            const btContactSolverInfo &info) override {
    const btScalar h = info.m_timeStep;
    for (int i = 0; i < m_numRows; i++) {
      const PhysRow &r = rows[i];
      btMultiBodySolverConstraint &c = out.expandNonInitializing();
      c.m_orgConstraint = this;
      c.m_orgDofIndex = i;
      const btVector3 p = to_bt(r.point);
      /* Bullet's row rate is n.(v_a - v_b); ours is dC/dt = lin.(v_b - v_a) + ...: negate. */
      const btVector3 lin = -to_bt(r.lin), ang = -to_bt(r.ang);
      const bool angular = lin.length2() == 0.0;
      const btScalar rel_vel = fillMultiBodyConstraint(c, data, 0, 0, ang, lin, p, p, 0.0, info,
                                                       -BT_INFINITY, BT_INFINITY, angular);
      const btScalar hk_c = h * r.k + r.c;
      const btScalar erp = h * r.k / hk_c;
      /* Velocity target of the row: -ERP C / h - J v*, scaled as Bullet scales rhs. */
      c.m_rhs = (-erp * r.C / h - rel_vel) * c.m_jacDiagABInv;
      c.m_cfm = 1.0 / (h * hk_c); /* raw CFM; only DirectSolver reads it */
      c.m_rhsPenetration = 0.0;
    }
  }

  std::vector<PhysRow> rows;
  std::vector<double> impulse; /* N s, written by DirectSolver after each solve */
  int id;                      /* creation order: rows are solved in this order */

 private:
  static int island(const btMultiBody *mb) {
    const btMultiBodyLinkCollider *col = mb->getBaseCollider();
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
      RowConstraint *rc = dynamic_cast<RowConstraint *>(c.m_orgConstraint);
      if (rc) rc->impulse[c.m_orgDofIndex] = m_multiBodyX[i];
    }
    return true;
  }

 private:
  struct End {
    int row, jac; /* row index; where its Jacobian on this multibody starts */
  };

  /* Right-hand side, limits, the rows' ends per multibody and the model order. */
  void collect(int n) {
    m_multiBodyB.resize(n);
    m_multiBodyLo.resize(n);
    m_multiBodyHi.resize(n);
    m_multiBodyX.resize(n);
    ends.clear();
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
      if (c.m_multiBodyA) ends[c.m_multiBodyA].push_back({i, c.m_jacAindex});
      if (c.m_multiBodyB) ends[c.m_multiBodyB].push_back({i, c.m_jacBindex});
      const RowConstraint *rc = dynamic_cast<const RowConstraint *>(c.m_orgConstraint);
      keys[i] = rc ? (long)rc->id * 64 + c.m_orgDofIndex : (1L << 40) + i;
      order[i] = i;
    }
    std::sort(order.begin(), order.end(), [this](int a, int b) { return keys[a] < keys[b]; });
    for (int k = 0; k < n; k++) pos[order[k]] = k;
  }

  /* Calls f(i, j, value) for every coupling J_i M^-1 J_j^T with i <= j (model order). */
  template <class F>
  void couplings(F f) const {
    for (const auto &body : ends) {
      const int ndof = body.first->getNumDofs() + 6;
      const std::vector<End> &list = body.second;
      for (const End &ei : list) {
        const btScalar *delta = &m_data.m_deltaVelocitiesUnitImpulse[ei.jac];
        for (const End &ej : list) {
          if (pos[ej.row] < pos[ei.row]) continue; /* the pair's other order gives the same value */
          const btScalar *jac = &m_data.m_jacobians[ej.jac];
          double sum = 0.0;
          for (int k = 0; k < ndof; k++) sum += delta[k] * jac[k];
          f(pos[ei.row], pos[ej.row], sum);
        }
      }
    }
  }

  void build_band(int n) {
    int kd = 0;
    couplings([&](int i, int j, double) { kd = std::max(kd, j - i); });
    last_bandwidth = kd;
    dense = 4 * kd >= n;
    const int ld = dense ? n : kd + 1;
    band.assign((size_t)ld * n, 0.0);
    /* column major: dense A(i, j) at i + j n; band (upper) at kd + i - j + j (kd + 1) */
    auto at = [&](int i, int j) -> double & { return dense ? band[(size_t)i + (size_t)j * n] : band[(size_t)(kd + i - j) + (size_t)j * ld]; };
    couplings([&](int i, int j, double v) { at(i, j) += v; });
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
    couplings([&](int i, int j, double v) {
      A[(size_t)order[i] * n + order[j]] += v;
      if (i != j) A[(size_t)order[j] * n + order[i]] += v;
    });
    for (int i = 0; i < n; i++) A[(size_t)i * n + i] += m_multiBodyAllConstraintPtrArray[i]->m_cfm;
  }

  btDantzigSolver dantzig;
  std::map<const btMultiBody *, std::vector<End>> ends;
  std::vector<long> keys; /* model order of each row */
  std::vector<int> order, pos; /* order[k]: the row solved k-th; pos[row] = k */
  std::vector<double> band, rhs;
  bool bilateral = true, dense = false;
};

struct Body {
  btMultiBody *mb;
  btMultiBodyLinkCollider *collider;
  bool fixed;
  btVector3 force, torque;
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
  std::vector<RowConstraint *> groups;
};

static void apply_explicit_rows(PhysWorld *w) {
  for (RowConstraint *rc : w->groups) {
    for (size_t i = 0; i < rc->rows.size(); i++) {
      const PhysRow &r = rc->rows[i];
      Body &a = w->bodies[r.body_a], &b = w->bodies[r.body_b];
      const btVector3 p = to_bt(r.point), lin = to_bt(r.lin), ang = to_bt(r.ang);
      const btVector3 ra = p - a.mb->getBasePos(), rb = p - b.mb->getBasePos();
      const btVector3 va = a.mb->getBaseVel() + a.mb->getBaseOmega().cross(ra);
      const btVector3 vb = b.mb->getBaseVel() + b.mb->getBaseOmega().cross(rb);
      const double rate = lin.dot(vb - va) + ang.dot(b.mb->getBaseOmega() - a.mb->getBaseOmega());
      const double f = -r.k * r.C - r.c * rate;
      rc->impulse[i] = f * w->settings.step;
      b.force += f * lin;
      b.torque += rb.cross(f * lin) + f * ang;
      a.force -= f * lin;
      a.torque -= ra.cross(f * lin) + f * ang;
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
    w->world.removeCollisionObject(b.collider);
    w->world.removeMultiBody(b.mb);
    delete b.collider;
    delete b.mb;
  }
  delete w;
}

int phys_add_body(PhysWorld *w, double mass, const double inertia[3], const Pose *pose, int fixed) {
  const btVector3 I = fixed ? btVector3(0, 0, 0) : to_bt(inertia);
  btMultiBody *mb = new btMultiBody(0, fixed ? 0.0 : mass, I, fixed != 0, false);
  mb->setBasePos(to_bt(pose->p));
  const btQuaternion q(pose->q[0], pose->q[1], pose->q[2], pose->q[3]);
  mb->setWorldToBaseRot(q.inverse());
  mb->setLinearDamping(0.0);
  mb->setAngularDamping(0.0);
  mb->setMaxCoordinateVelocity(1e30);
  mb->setCanSleep(false);
  mb->setHasSelfCollision(false);
  mb->finalizeMultiDof();

  btMultiBodyLinkCollider *col = new btMultiBodyLinkCollider(mb, -1);
  col->setCollisionShape(&w->marker);
  btTransform tr;
  tr.setIdentity();
  tr.setOrigin(mb->getBasePos());
  tr.setRotation(q);
  col->setWorldTransform(tr);
  col->setActivationState(DISABLE_DEACTIVATION);
  mb->setBaseCollider(col);
  w->world.addMultiBody(mb, 0, 0);
  w->world.addCollisionObject(col, 0, 0); /* no contacts: group and mask 0 */

  w->bodies.push_back(Body{mb, col, fixed != 0, btVector3(0, 0, 0), btVector3(0, 0, 0)});
  return (int)w->bodies.size() - 1;
}

int phys_add_row_group(PhysWorld *w, int body_a, int body_b, int nrows) {
  RowConstraint *rc = new RowConstraint(w->bodies[body_a].mb, w->bodies[body_b].mb, nrows, (int)w->groups.size());
  for (PhysRow &r : rc->rows) {
    std::memset(&r, 0, sizeof r);
    r.body_a = body_a;
    r.body_b = body_b;
    r.k = 1.0;
  }
  w->groups.push_back(rc);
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
  if (w->settings.explicit_forces) apply_explicit_rows(w);
  for (Body &b : w->bodies) {
    if (b.fixed) continue;
    b.mb->addBaseForce(b.force);
    b.mb->addBaseTorque(b.torque);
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
  for (size_t i = 0; i < w->bodies.size(); i++) {
    const btMultiBody *mb = w->bodies[i].mb;
    const btVector3 p = mb->getBasePos(), v = mb->getBaseVel(), o = mb->getBaseOmega();
    if (!std::isfinite(p.x() + p.y() + p.z() + v.x() + v.y() + v.z() + o.x() + o.y() + o.z())) {
      std::snprintf(err, errlen, "the state of body %zu is not finite", i);
      return -1;
    }
  }
  return 0;
}

void phys_get_pose(const PhysWorld *w, int body, Pose *pose) {
  const btMultiBody *mb = w->bodies[body].mb;
  const btVector3 p = mb->getBasePos();
  const btQuaternion q = mb->getWorldToBaseRot().inverse();
  pose->p[0] = p.x(); pose->p[1] = p.y(); pose->p[2] = p.z();
  pose->q[0] = q.x(); pose->q[1] = q.y(); pose->q[2] = q.z(); pose->q[3] = q.w();
}

void phys_get_velocity(const PhysWorld *w, int body, double v[3], double omega[3]) {
  const btMultiBody *mb = w->bodies[body].mb;
  const btVector3 a = mb->getBaseVel(), o = mb->getBaseOmega();
  v[0] = a.x(); v[1] = a.y(); v[2] = a.z();
  omega[0] = o.x(); omega[1] = o.y(); omega[2] = o.z();
}

void phys_row_forces(const PhysWorld *w, int group, double *force) {
  const RowConstraint *rc = w->groups[group];
  for (size_t i = 0; i < rc->impulse.size(); i++) force[i] = rc->impulse[i] / w->settings.step;
}

int phys_last_row_count(const PhysWorld *w) { return w->solver.last_rows; }

}  /* extern "C" */
