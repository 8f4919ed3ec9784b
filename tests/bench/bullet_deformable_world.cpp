// Bullet's deformable world on cube6 (bullet_deformable_world.hpp): the world, its setting, and the
// axis-depth measure of Sensei redone on Bullet's nodes.
#include "bullet_deformable_world.hpp"

#include <benchmark/benchmark.h>
// Bullet's deformable headers trip GCC's -Wmaybe-uninitialized in their own templates.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <BulletSoftBody/btDeformableBodySolver.h>
#include <BulletSoftBody/btDeformableLinearElasticityForce.h>
#include <BulletSoftBody/btDeformableMultiBodyConstraintSolver.h>
#include <BulletSoftBody/btDeformableMultiBodyDynamicsWorld.h>
#include <BulletSoftBody/btSoftBody.h>
#include <BulletSoftBody/btSoftBodyHelpers.h>
#include <BulletSoftBody/btSoftBodyRigidBodyCollisionConfiguration.h>
#include <btBulletDynamicsCommon.h>
#pragma GCC diagnostic pop
#include <time.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <memory>
#include <utility>
#include <vector>

#include "sensei/engine/soft_body_simulation.hpp"
#include "sensei/engine/tet_mesh.hpp"

static_assert(sizeof(btScalar) == sizeof(double), "Bullet must be the double-precision build");

namespace sensei::bench {
namespace {

using engine::Pose;

// Bullet's setting (bullet_deformable_world.hpp).
constexpr double kYoungsModulus = 50e3;  // Pa
constexpr double kPoissonRatio = 0.45;
constexpr double kDamping = 0.05;  // btDeformableLinearElasticityForce's two damping coefficients
constexpr int kBulletSteps = 4;    // Bullet steps per 1/60 s step
constexpr int kContactIterations = 10;
constexpr double kContactErp = 0.1;
constexpr double kSoftMargin = 0.002;  // m; Bullet's default (0.25 m) would reach across cube6
// Where Bullet's CG (300 iterations at most) stops: a residual below this times the first one.
// Bullet's own value, SIMD_EPSILON, is DBL_EPSILON (2.2e-16) in the double build, so CG runs to
// or near its cap every step, even with nothing moving: 360 ms per step on the face push, 868 on
// the seam push (6 minutes for it alone). FLT_EPSILON, the single-precision build's value, is 3x
// cheaper there and 2x at the seam. It is not neutral (measured with solver_bench, scrub_stack
// on): the face push is unchanged (deformation_L1 915.61e-6 against 915.59e-6 m^3, same depth and
// node speed), but the seam push went 17.9 mm deep (from step 302) against 10.1 mm (from step
// 315), fastest node 17.7 against 4.9 m/s, deformation_L1 0.042 against 0.0029 m^3: both let the
// axis through there. The research's runs had Bullet's value.
constexpr double kCgTolerance = 1.1920929e-7;

// Every object's rest mesh, as Sensei meshes it (node order = Bullet node order).
const std::vector<engine::TetMesh>& rest_meshes() {
  static const std::vector<engine::TetMesh> meshes = [] {
    const engine::SoftBodySimulation sim(sim_model());
    std::vector<engine::TetMesh> out;
    for (std::size_t i = 0; i < scene().objects.size(); ++i) out.push_back(sim.rest_mesh(int(i)));
    return out;
  }();
  return meshes;
}

// ---- geometry of the axis-depth measure (Sensei's measure, redone on Bullet's nodes) ----

double volume6(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
               const Eigen::Vector3d& d) {
  return (b - a).dot((c - a).cross(d - a));
}

bool tet_contains(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                  const Eigen::Vector3d& c, const Eigen::Vector3d& d) {
  const double v = volume6(a, b, c, d);
  if (v == 0.0) return false;
  const double s = v > 0 ? 1.0 : -1.0, eps = -1e-12 * std::abs(v);
  return s * volume6(p, b, c, d) >= eps && s * volume6(a, p, c, d) >= eps &&
         s * volume6(a, b, p, d) >= eps && s * volume6(a, b, c, p) >= eps;
}

// Distance from p to triangle abc (closest point by Voronoi regions, Ericson 5.1.5).
double point_triangle_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                               const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return ap.norm();
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return bp.norm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + d1 / (d1 - d3) * ab)).norm();
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return cp.norm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + d2 / (d2 - d6) * ac)).norm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0)
    return (p - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b))).norm();
  const double w = 1.0 / (va + vb + vc);
  return (p - (a + ab * (vb * w) + ac * (vc * w))).norm();
}

Eigen::AlignedBox3d box_of(const Positions& x) {
  Eigen::AlignedBox3d box;
  for (const auto& p : x) box.extend(p);
  return box;
}

// The deepest point of the probe's axis (at `pose`) inside `mesh` with nodes at `x`: its distance
// to the nearest boundary face; 0 when no sample lies inside. Samples every r/4, tail to tip.
double axis_depth(const engine::TetMesh& mesh, const Positions& x, const Pose& pose) {
  const Eigen::Vector3d d = pose.rotation * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d a = pose.position - kHalfLength * d, b = pose.position + kHalfLength * d;
  const Eigen::AlignedBox3d axis_box(a.cwiseMin(b), a.cwiseMax(b));
  std::vector<int> candidates;
  for (std::size_t t = 0; t < mesh.tets.size(); ++t) {
    Eigen::AlignedBox3d tb;
    for (int n : mesh.tets[t]) tb.extend(x[n]);
    if (tb.intersects(axis_box)) candidates.push_back(int(t));
  }
  const int samples = std::max(2, int(std::ceil(2 * kHalfLength / (0.25 * kRadius))));
  double deepest = 0.0;
  for (int s = 0; !candidates.empty() && s < samples; ++s) {
    const Eigen::Vector3d p = a + (b - a) * (double(s) / (samples - 1));
    const bool inside = std::any_of(candidates.begin(), candidates.end(), [&](int t) {
      const auto& q = mesh.tets[t];
      return tet_contains(p, x[q[0]], x[q[1]], x[q[2]], x[q[3]]);
    });
    if (!inside) continue;
    double depth = 1e300;
    for (const auto& f : mesh.boundary_faces)
      depth = std::min(depth, point_triangle_distance(p, x[f[0]], x[f[1]], x[f[2]]));
    deepest = std::max(deepest, depth);
  }
  return deepest;
}

double deformation_volume(const engine::TetMesh& mesh, const Positions& x) {
  double total = 0;
  for (std::size_t t = 0; t < mesh.tets.size(); ++t)
    total += std::abs(mesh.tet_volume(t, x) - mesh.tet_volume(t, mesh.nodes));
  return total;
}

// A non-finite node, or one more than 1 m outside its body's rest box.
bool blown_up(const engine::TetMesh& mesh, const Positions& x) {
  Eigen::AlignedBox3d allowed = box_of(mesh.nodes);
  allowed.min().array() -= 1.0;
  allowed.max().array() += 1.0;
  return std::any_of(x.begin(), x.end(), [&](const Eigen::Vector3d& p) {
    return !p.allFinite() || !allowed.contains(p);
  });
}

// ---- Bullet's deformable world ----

btVector3 to_bt(const Eigen::Vector3d& v) {
  return btVector3(v.x(), v.y(), v.z());
}

btTransform to_bt(const Pose& pose) {
  const Eigen::Quaterniond& q = pose.rotation;
  return btTransform(btQuaternion(q.x(), q.y(), q.z(), q.w()), to_bt(pose.position));
}

// Bullet 3.24's face contact reads stack memory it never wrote (valgrind: uninitialised values
// created by a stack allocation in CollideSDF_RDF::DoNode, through btGjkEpaSolver2): the face
// push blew up at its first contact or not with the size of the environment variables. Zeroing
// the stack below before every Bullet step makes what it reads the same in every run (tested:
// identical results); it is still not a value Bullet computed.
[[gnu::noinline]] void scrub_stack() {
  unsigned char buffer[256 * 1024];
  std::memset(buffer, 0, sizeof buffer);
  benchmark::DoNotOptimize(buffer);
  benchmark::ClobberMemory();
}

// Bullet's deformable solver with its Krylov solvers' stopping tolerance set (kCgTolerance).
class DeformableSolver : public btDeformableBodySolver {
 public:
  DeformableSolver() {
    m_cg.setTolerance(kCgTolerance);
    m_cr.setTolerance(kCgTolerance);
  }
};

class BulletWorld {
 public:
  BulletWorld(const std::vector<int>& objects, const Pose& probe);
  ~BulletWorld();
  // One 1/60 s step: kBulletSteps Bullet steps, the probe moving from `from` to `to`.
  void step(const Pose& from, const Pose& to);
  Positions positions(std::size_t body) const {
    Positions x;
    for (int n = 0; n < bodies_[body]->m_nodes.size(); ++n) {
      const btVector3& p = bodies_[body]->m_nodes[n].m_x;
      x.emplace_back(p.x(), p.y(), p.z());
    }
    return x;
  }
  std::size_t bodies() const { return bodies_.size(); }

 private:
  void add_body(const engine::TetMesh& mesh, bool touching_others);

  btSoftBodyRigidBodyCollisionConfiguration config_;
  btCollisionDispatcher dispatcher_{&config_};
  btDbvtBroadphase broadphase_;
  DeformableSolver body_solver_;
  btDeformableMultiBodyConstraintSolver constraint_solver_;
  // One force for all bodies: addForce hands a body to the world's force of the same type.
  btDeformableLinearElasticityForce elasticity_;
  btDeformableMultiBodyDynamicsWorld world_{&dispatcher_, &broadphase_, &constraint_solver_,
                                            &config_, &body_solver_};
  btCapsuleShapeZ probe_shape_{kRadius, 2 * kHalfLength - 2 * kRadius};
  btDefaultMotionState probe_motion_;
  std::unique_ptr<btRigidBody> probe_;
  std::vector<std::unique_ptr<btSoftBody>> bodies_;
};

BulletWorld::BulletWorld(const std::vector<int>& objects, const Pose& probe)
    : probe_motion_(to_bt(probe)) {
  constraint_solver_.setDeformableSolver(&body_solver_);
  world_.setGravity(btVector3(0, 0, 0));
  world_.getWorldInfo().m_gravity.setZero();
  world_.getWorldInfo().m_sparsesdf.setDefaultVoxelsz(0.0025);
  world_.getWorldInfo().m_sparsesdf.Reset();
  world_.setImplicit(true);
  world_.setLineSearch(false);
  world_.setUseProjection(true);
  world_.getSolverInfo().m_numIterations = kContactIterations;
  world_.getSolverInfo().m_deformable_erp = kContactErp;
  elasticity_.setPoissonRatio(kPoissonRatio);
  elasticity_.setYoungsModulus(kYoungsModulus);
  elasticity_.setDamping(kDamping, kDamping);
  for (int i : objects) add_body(rest_meshes()[i], objects.size() > 1);
  btRigidBody::btRigidBodyConstructionInfo info(0.0, &probe_motion_, &probe_shape_,
                                                btVector3(0, 0, 0));
  probe_ = std::make_unique<btRigidBody>(info);
  probe_->setCollisionFlags(probe_->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
  probe_->setActivationState(DISABLE_DEACTIVATION);
  probe_->setFriction(0.0);
  world_.addRigidBody(probe_.get());
}

BulletWorld::~BulletWorld() {
  world_.removeRigidBody(probe_.get());
  for (auto& body : bodies_) world_.removeSoftBody(body.get());
}

void BulletWorld::add_body(const engine::TetMesh& mesh, bool touching_others) {
  std::vector<btVector3> x;
  for (const auto& p : mesh.nodes) x.push_back(to_bt(p));
  std::vector<btScalar> mass(x.size(), 0.0);
  for (std::size_t t = 0; t < mesh.tets.size(); ++t)
    for (int n : mesh.tets[t])
      mass[n] += scene().simulation.density * std::abs(mesh.tet_volume(t, mesh.nodes)) / 4;
  for (std::size_t n = 0; n < x.size(); ++n)
    if (mesh.fixed[n]) mass[n] = 0.0;
  auto body =
      std::make_unique<btSoftBody>(&world_.getWorldInfo(), int(x.size()), x.data(), mass.data());
  std::vector<std::pair<int, int>> edges;
  for (auto t : mesh.tets) {
    // Bullet weighs each tet by its signed rest volume: a negative one gets negative stiffness.
    if (volume6(mesh.nodes[t[0]], mesh.nodes[t[1]], mesh.nodes[t[2]], mesh.nodes[t[3]]) < 0)
      std::swap(t[2], t[3]);
    body->appendTetra(t[0], t[1], t[2], t[3]);
    for (int a = 0; a < 4; ++a)
      for (int b = a + 1; b < 4; ++b)
        edges.emplace_back(std::min(t[a], t[b]), std::max(t[a], t[b]));
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  // Without links btSoftBody's node tree is never built (its bottom-up build never ends).
  for (const auto& [a, b] : edges) body->appendLink(a, b, nullptr, false);
  btSoftBodyHelpers::generateBoundaryFaces(body.get());
  body->initializeDmInverse();
  const btSoftBody::TetraScratch scratch{};  // the forces' per-tet scratch: Bullet does not size it
  body->m_tetraScratches.resize(body->m_tetras.size(), scratch);
  body->m_tetraScratchesTn.resize(body->m_tetras.size(), scratch);
  body->getCollisionShape()->setMargin(kSoftMargin);
  body->m_cfg.collisions = btSoftBody::fCollision::SDF_RD | btSoftBody::fCollision::SDF_RDF;
  if (touching_others) {
    body->m_cfg.collisions |= btSoftBody::fCollision::VF_DD;
    body->m_softSoftCollision = true;
  }
  body->m_cfg.kKHR = 1;  // contact hardness against the kinematic probe
  body->m_cfg.kCHR = 1;
  body->m_cfg.kDF = 0.0;  // no friction, as Sensei's probe contact
  body->setActivationState(DISABLE_DEACTIVATION);
  world_.addSoftBody(body.get());
  world_.addForce(body.get(), &elasticity_);
  bodies_.push_back(std::move(body));
}

void BulletWorld::step(const Pose& from, const Pose& to) {
  const double dt = scene().simulation.time_step / kBulletSteps;
  for (int k = 1; k <= kBulletSteps; ++k) {
    // The kinematic body's velocity is taken from the motion state's change over the step.
    probe_motion_.setWorldTransform(to_bt(engine::interpolate(from, to, double(k) / kBulletSteps)));
    scrub_stack();
    world_.stepSimulation(dt, 0);  // 0: exactly one Bullet step of dt
  }
}

}  // namespace

// Objects whose rest box the probe's box (axis segment grown by the radius) meets on `poses`.
std::vector<int> reached_objects(const std::vector<Pose>& poses) {
  std::vector<int> out;
  for (std::size_t i = 0; i < rest_meshes().size(); ++i) {
    const Eigen::AlignedBox3d body = box_of(rest_meshes()[i].nodes);
    for (const Pose& pose : poses) {
      const Eigen::Vector3d d = kHalfLength * (pose.rotation * Eigen::Vector3d::UnitZ());
      Eigen::AlignedBox3d probe((pose.position - d).cwiseMin(pose.position + d),
                                (pose.position - d).cwiseMax(pose.position + d));
      probe.min().array() -= kRadius;
      probe.max().array() += kRadius;
      if (probe.intersects(body)) {
        out.push_back(int(i));
        break;
      }
    }
  }
  return out;
}

PathResult run_bullet(const std::vector<Pose>& path) {
  const auto start = std::chrono::steady_clock::now();
  const std::vector<Pose> poses = step_poses(path);
  PathResult r;
  r.bodies = reached_objects(poses);
  r.deformation.assign(scene().objects.size(), 0.0);
  BulletWorld world(r.bodies, poses.front());
  std::vector<Positions> before;
  for (std::size_t b = 0; b < world.bodies(); ++b) before.push_back(world.positions(b));
  for (std::size_t k = 1; k < poses.size() && !r.blow_up; ++k) {
    const double c0 = cpu_seconds(CLOCK_THREAD_CPUTIME_ID);
    world.step(poses[k - 1], poses[k]);
    r.add_step(cpu_seconds(CLOCK_THREAD_CPUTIME_ID) - c0);
    for (std::size_t b = 0; b < world.bodies(); ++b) {
      Positions now = world.positions(b);
      const engine::TetMesh& mesh = rest_meshes()[r.bodies[b]];
      if (blown_up(mesh, now)) r.blow_up = true;  // the path stops after this step
      r.fastest = std::max(r.fastest, fastest_node(before[b], now));
      if (!r.blow_up) r.add_depth(axis_depth(mesh, now, poses[k]));
      before[b].swap(now);
    }
  }
  for (std::size_t b = 0; b < world.bodies(); ++b) {
    r.deformation[r.bodies[b]] = deformation_volume(rest_meshes()[r.bodies[b]], before[b]);
    r.add_to_hash(before[b]);
  }
  r.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace sensei::bench
