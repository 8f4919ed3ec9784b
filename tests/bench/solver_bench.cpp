// Sensei's soft-body simulation beside Bullet's own deformable world, on the same cube6 pushes.
// BM_Sensei/<scenario>: engine::SoftBodySimulation through its public API, cube6's default
// settings; each path also goes through simulate_path, which must give the same state hash, axis
// depth and features (matches_simulate_path). BM_BulletDeformable/<scenario>: Bullet 3.24's
// btDeformableMultiBodyDynamicsWorld + btDeformableBodySolver on Sensei's rest tetrahedra
// (SoftBodySimulation::rest_mesh; pinned nodes mass 0, lumped masses, links on the tet edges,
// which Bullet needs for its node tree), no gravity (Sensei has none), the probe a kinematic
// capsule (r 1 cm, 0.6 m, apex of its rounded end on the tip, as Sensei's) at the same step poses,
// interpolated over Bullet's steps. To keep it affordable its world holds only the objects the
// probe's box meets (face push, sweep: L1; seam push, samples: L1 and M1, touching, VF_DD), and
// its paths run in two processes at a time after Sensei's (bullet_results).
//
// ONE Bullet setting is measured: the research runs' best at keeping the axis out (0.4 x 0.4 x
// 0.1 m slab, 243 nodes, pushed 2 s at 0.1 m/s): linear elasticity, E 50 kPa, nu 0.45, damping
// 0.05 and 0.05, implicit with projection, 4 Bullet steps per 1/60 s, 10 contact iterations, ERP
// 0.1, soft margin 2 mm, SDF_RD | SDF_RDF contact; here with kCgTolerance and scrub_stack. Its
// material is not Sensei's (links with a stiffness): compare pass-throughs, blow-ups, node speeds
// and CPU, not volumes. The research's other runs (deepest axis point in material, > 1 cm =
// through; "side": probe lying across the slab): linear, 1 step/frame: face 4.8 ms/frame, 15 mm
// (through at 1.77 s), side 6.7 ms, 14 mm (0.82 s), with 50 iterations and ERP 0.3 face 14 mm;
// linear, 4 steps (this one): face 16 ms, 14 mm only at 1.95 s (19 cm pushed), side 20 ms, 0 mm;
// Neo-Hookean implicit, 4 steps: face 14 ms, 0 mm, side blew up (4e5 m/s); Neo-Hookean
// explicit, 10 / 20 steps: face 25 / 33 ms, side 47 ms, all 0 mm; linear, 1 step, 2.5 cm lattice
// (1,445 nodes): 79 ms/frame, 22 mm (1.13 s).
//
// Counters (report(); over the benchmark's paths): max_depth_m, the deepest axis point inside
// deformed material (distance to that body's nearest boundary face, axis sampled every r/4);
// pass_throughs (paths deeper than r); blow_ups (a node not finite or 1 m outside its body's rest
// box; Bullet stops there); fastest_node_m_per_s (displacement per 1/60 s step / the step);
// cpu_ms_per_step (the step alone: Sensei process CPU, as it steps bodies on TBB's threads,
// Bullet thread CPU); deformation_<object> (sum over tets of |volume - rest volume|, m^3) and
// Sensei's feature_<object> (displaced volume, m^3), means at the end. stderr: a line per path.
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
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iterator>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "sensei/engine/feature_extractor.hpp"
#include "sensei/engine/path.hpp"
#include "sensei/engine/scene_loader.hpp"
#include "sensei/engine/soft_body_simulation.hpp"
#include "sensei/engine/task.hpp"
#include "sensei/engine/voxel_model.hpp"
#include "sensei/learning/demonstration_samples.hpp"
#include "sensei/learning/path_sampler.hpp"

static_assert(sizeof(btScalar) == sizeof(double), "Bullet must be the double-precision build");

namespace sensei::bench {
namespace {

using engine::Pose;
using Positions = std::vector<Eigen::Vector3d>;

// Bullet's setting (the file comment).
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
// cheaper there and 2x at the seam. It is not neutral (measured with this program, scrub_stack
// on): the face push is unchanged (deformation_L1 915.61e-6 against 915.59e-6 m^3, same depth and
// node speed), but the seam push went 17.9 mm deep (from step 302) against 10.1 mm (from step
// 315), fastest node 17.7 against 4.9 m/s, deformation_L1 0.042 against 0.0029 m^3: both let the
// axis through there. The research's runs had Bullet's value.
constexpr double kCgTolerance = 1.1920929e-7;
// The sample paths: Sensei runs the first 12 of BM_SimFeatures1200's paths; Bullet only the
// first 2 (L1 and M1, about 300 steps: some 130-150 s of CPU each; 12 would take half an hour).
constexpr int kSamplePaths = 12;
constexpr int kBulletSamplePaths = 2;

const engine::VoxelModel& cube6() {
  static const engine::VoxelModel model(
      engine::load_scene(std::string(SENSEI_ASSETS_DIR) + "/scenes/cube6.json"));
  return model;
}
const engine::Scene& scene() {
  return cube6().scene();
}
const double kRadius = 0.01, kHalfLength = 0.3;  // cube6's probe (checked in sim_model)

const std::shared_ptr<const engine::SoftBodyModel>& sim_model() {
  static const std::shared_ptr<const engine::SoftBodyModel> model = [] {
    const auto& probe = std::get<engine::CylinderProbe>(scene().probe);
    if (probe.radius != kRadius || probe.length != 2 * kHalfLength) std::abort();
    return engine::make_soft_body_model(scene());
  }();
  return model;
}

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

// CPU time of the whole process (Sensei steps its bodies on TBB's threads) or of this thread
// (Bullet's world steps on the calling thread).
double cpu_seconds(clockid_t clock) {
  timespec t;
  clock_gettime(clock, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

// The poses simulate_path steps through (first: the start pose), as it cuts each segment.
std::vector<Pose> step_poses(const std::vector<Pose>& path) {
  const double step_length = scene().simulation.probe_speed * scene().simulation.time_step;
  std::vector<Pose> out{path.front()};
  for (std::size_t k = 1; k < path.size(); ++k) {
    const Pose& a = path[k - 1];
    const Pose& b = path[k];
    const double travel = (b.position - a.position).norm() +
                          kHalfLength * engine::rotation_distance(a.rotation, b.rotation);
    const int steps = std::max(1, int(std::ceil(travel / step_length)));
    for (int i = 1; i <= steps; ++i)
      out.push_back(i == steps ? b : engine::interpolate(a, b, double(i) / steps));
  }
  return out;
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

double fastest_node(const Positions& before, const Positions& after) {
  double fastest = 0;
  for (std::size_t n = 0; n < before.size(); ++n)
    fastest = std::max(fastest, (after[n] - before[n]).norm());
  return fastest / scene().simulation.time_step;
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

// ---- one path's outcome ----

struct PathResult {
  double max_depth = 0, fastest = 0, cpu = 0, cpu_max = 0, wall = 0;  // s
  int steps = 0, first_through = -1;  // the first step deeper than the probe radius
  bool blow_up = false, matches = true;
  std::uint64_t hash = 1469598103934665603ull;  // FNV-1a of the final node positions' bits
  std::vector<double> features;                 // per scene object (Sensei only)
  std::vector<double> deformation;              // per scene object; 0: not simulated
  std::vector<int> bodies;                      // objects simulated (Bullet)
  void add_step(double cpu_s) {
    ++steps;
    cpu += cpu_s;
    cpu_max = std::max(cpu_max, cpu_s);
  }
  void add_depth(double depth) {
    max_depth = std::max(max_depth, depth);
    if (depth > kRadius && first_through < 0) first_through = steps;
  }
  void add_to_hash(const Positions& x) {
    const auto* bytes = reinterpret_cast<const unsigned char*>(x.data());
    for (std::size_t i = 0; i < x.size() * sizeof(x[0]); ++i)
      hash = (hash ^ bytes[i]) * 1099511628211ull;
  }
};

PathResult run_sensei(engine::SoftBodySimulation& sim, const std::vector<Pose>& path) {
  const auto start = std::chrono::steady_clock::now();
  const std::vector<Pose> poses = step_poses(path);
  const std::size_t objects = scene().objects.size();
  auto all_nodes = [&] {
    Positions x;
    for (std::size_t i = 0; i < objects; ++i) {
      const Positions xi = sim.node_positions(int(i));
      x.insert(x.end(), xi.begin(), xi.end());
    }
    return x;
  };
  PathResult r;
  sim.reset(poses.front());
  Positions before = all_nodes();
  for (std::size_t k = 1; k < poses.size(); ++k) {
    const double c0 = cpu_seconds(CLOCK_PROCESS_CPUTIME_ID);
    const engine::StepReport report = sim.step(poses[k]);
    r.add_step(cpu_seconds(CLOCK_PROCESS_CPUTIME_ID) - c0);
    if (report.problem.find("blow-up") != std::string::npos) r.blow_up = true;
    Positions now = all_nodes();
    r.fastest = std::max(r.fastest, fastest_node(before, now));
    before.swap(now);
    r.add_depth(sim.axis_depth(poses[k]));
  }
  r.features = sim.displaced_volumes();
  r.deformation = sim.deformation_volumes();
  r.hash = sim.state_hash();
  // The same path through simulate_path: the same physics, its warnings and axis depth.
  const engine::SimulatedPath check = engine::simulate_path(sim, path);
  for (const std::string& w : check.warnings)
    if (w.find("blow-up") != std::string::npos) r.blow_up = true;
  r.matches = check.state_hash == r.hash && check.max_axis_depth == r.max_depth &&
              check.steps == r.steps && check.features == r.features;
  r.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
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

// ---- scenarios ----

struct Scenario {
  std::string name;
  std::vector<std::vector<Pose>> paths;  // waypoints, as a path file or the sampler gives them
};
// The objects whose features and deformation are reported: every path's pair.
const char* const kPair[] = {"L1", "M1"};

Scenario path_file(const std::string& name) {
  const std::string file = std::string(SENSEI_ASSETS_DIR) + "/paths/" + name + ".csv";
  const engine::ProbePath path = engine::read_path(file);
  engine::check_path_fits_scene(path, file, scene());
  return Scenario{name, {path.poses}};
}

// learn_bench's cube6 demonstrations: the three bundled tasks as straight pushes from the start
// until the tip is on the target, each `copies` times (BM_SimFeatures1200: 4 copies).
std::vector<learning::DemonstrationPath> cube6_demos(int copies, int waypoints) {
  std::vector<learning::DemonstrationPath> out;
  for (int c = 0; c < copies; ++c) {
    for (const char* name : {"cube6-L1-M1", "cube6-M1-H1", "cube6-L1-H1"}) {
      const engine::DemonstrationTask task =
          engine::read_task(std::string(SENSEI_ASSETS_DIR) + "/tasks/" + name + ".json", scene());
      const Eigen::Vector3d axis = task.start.rotation * Eigen::Vector3d::UnitZ();
      const Pose end = engine::pose_from_axis(task.target - kHalfLength * axis, axis);
      learning::DemonstrationPath d;
      d.name = name;
      d.waypoints = learning::resample_path({task.start, end}, waypoints, kHalfLength);
      d.planes = task.planes;
      out.push_back(d);
    }
  }
  return out;
}

// The first `count` of BM_SimFeatures1200's 1,212 paths, in its order: demonstration k, then its
// samples. A sample's noise depends only on (seed, demonstration, round, sample), so sampling just
// the demonstrations those paths come from (count <= 101: demonstration 0, cube6-L1-M1) gives the
// same paths as sampling all 12.
Scenario sample_paths(int count) {
  learning::SamplerSettings settings;
  settings.samples = 100;
  const learning::PathSampler sampler(scene(), settings, &cube6());
  std::vector<learning::DemonstrationPath> demos = cube6_demos(4, settings.waypoints);
  demos.resize(std::size_t((count + settings.samples) / (settings.samples + 1)));
  const auto voxel = engine::make_feature_extractor("voxel", cube6());
  learning::SamplingOptions options;
  options.optimizer_rounds = 0;
  const learning::SamplingReport report =
      learning::sample_demonstrations(demos, sampler, *voxel, options);
  Scenario s{"sample_paths", {}};
  for (const auto& demo : report.demos) {
    if (int(s.paths.size()) < count) s.paths.push_back(demo.waypoints);
    for (const auto& sample : demo.samples)
      if (int(s.paths.size()) < count && !sample.failed) s.paths.push_back(sample.poses);
  }
  return s;
}

// The scenario of a path file ("cube6-face-push") or "sample_paths", made once.
const Scenario& scenario(const std::string& name) {
  static std::map<std::string, Scenario> made;  // the benchmarks run on the main thread
  if (made.count(name) == 0)
    made[name] = name == "sample_paths" ? sample_paths(kSamplePaths) : path_file(name);
  return made[name];
}

// How many paths of each scenario Bullet runs.
const std::map<std::string, std::size_t> kBulletRuns = {{"cube6-face-push", 1},
                                                        {"cube6-seam-push", 1},
                                                        {"cube6-side-sweep", 1},
                                                        {"sample_paths", kBulletSamplePaths}};

// A Bullet result through a pipe: text, floating-point numbers in hexadecimal (exact).
std::string encode(const PathResult& r) {
  std::ostringstream s;
  s << std::hexfloat << r.max_depth << ' ' << r.fastest << ' ' << r.cpu << ' ' << r.cpu_max << ' '
    << r.wall << ' ' << r.steps << ' ' << r.first_through << ' ' << r.blow_up << ' ' << r.hash;
  for (double d : r.deformation) s << ' ' << d;
  for (int b : r.bodies) s << ' ' << b;
  return s.str();
}

PathResult decode(const std::string& text) {
  std::istringstream s(text);
  std::vector<std::string> f{std::istream_iterator<std::string>(s), {}};
  auto number = [&](std::size_t i) { return std::strtod(f.at(i).c_str(), nullptr); };
  PathResult r;
  r.max_depth = number(0), r.fastest = number(1), r.cpu = number(2), r.cpu_max = number(3);
  r.wall = number(4), r.steps = std::stoi(f.at(5)), r.first_through = std::stoi(f.at(6));
  r.blow_up = f.at(7) == "1", r.hash = std::stoull(f.at(8));
  for (std::size_t i = 0; i < scene().objects.size(); ++i) r.deformation.push_back(number(9 + i));
  for (std::size_t i = 9 + scene().objects.size(); i < f.size(); ++i)
    r.bodies.push_back(std::stoi(f[i]));
  return r;
}

// Every Bullet path of kBulletRuns, the costliest (steps x bodies) first, each in a process of its
// own, as many at once as there are cores, all when the first Bullet benchmark asks: after every
// Sensei benchmark, so that they never share the cores. Not threads, nor one after the other in
// one process: Bullet keeps something from one world to the next (a two-body path gave another
// result after the seam push in the same process than alone) and two two-body worlds on two
// threads changed each other's results (one-body worlds did not). A fresh process each is
// reproducible (tested: identical state hashes run after run).
const std::map<std::string, std::vector<PathResult>>& bullet_results() {
  static const auto results = [] {
    std::vector<std::pair<std::size_t, std::pair<std::string, std::size_t>>> jobs;  // cost, job
    std::map<std::string, std::vector<PathResult>> out;
    for (const auto& [name, count] : kBulletRuns) {
      const Scenario& s = scenario(name);  // made before any fork
      out[name].resize(std::min(count, s.paths.size()));
      for (std::size_t k = 0; k < out[name].size(); ++k) {
        const auto poses = step_poses(s.paths[k]);
        jobs.push_back({poses.size() * reached_objects(poses).size(), {name, k}});
      }
    }
    std::stable_sort(jobs.begin(), jobs.end(), [](auto& a, auto& b) { return a.first > b.first; });
    std::map<pid_t, std::pair<int, std::size_t>> running;  // pid -> (pipe, job)
    const std::size_t cores = std::max(1u, std::thread::hardware_concurrency());
    for (std::size_t next = 0; next < jobs.size() || !running.empty();) {
      if (next < jobs.size() && running.size() < cores) {
        int pipe_fds[2];
        if (pipe(pipe_fds) != 0) std::abort();
        const pid_t pid = fork();
        if (pid < 0) std::abort();
        if (pid == 0) {  // the child: one path, its result to the pipe
          const auto& [name, k] = jobs[next].second;
          const std::string text = encode(run_bullet(scenario(name).paths[k]));
          _exit(write(pipe_fds[1], text.data(), text.size()) == ssize_t(text.size()) ? 0 : 1);
        }
        close(pipe_fds[1]);
        running[pid] = {pipe_fds[0], next++};
        continue;
      }
      int status = 0;
      const pid_t pid = wait(&status);
      const auto [fd, job] = running.at(pid);  // the result is far below a pipe's buffer
      std::string text;
      char buffer[4096];
      for (ssize_t n; (n = read(fd, buffer, sizeof buffer)) > 0;) text.append(buffer, n);
      close(fd);
      running.erase(pid);
      if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) std::abort();
      out.at(jobs[job].second.first)[jobs[job].second.second] = decode(text);
    }
    return out;
  }();
  return results;
}

// ---- benchmarks ----

void report(benchmark::State& state, const std::vector<PathResult>& results, bool sensei) {
  double depth = 0, fastest = 0, cpu = 0, cpu_max = 0, steps = 0, through = 0, blown = 0;
  double bodies = 0, matches = 0, wall = 0;
  for (const PathResult& r : results) {
    wall += r.wall;
    depth = std::max(depth, r.max_depth);
    fastest = std::max(fastest, r.fastest);
    cpu += r.cpu;
    cpu_max = std::max(cpu_max, r.cpu_max);
    steps += r.steps;
    through += r.max_depth > kRadius ? 1 : 0;
    blown += r.blow_up ? 1 : 0;
    bodies += double(r.bodies.size()) / results.size();
    matches += r.matches ? 1 : 0;
  }
  auto& c = state.counters;
  c.insert({{"max_depth_m", depth},
            {"pass_throughs", through},
            {"blow_ups", blown},
            {"fastest_node_m_per_s", fastest},
            {"cpu_ms_per_step", 1e3 * cpu / std::max(1.0, steps)},
            {"cpu_ms_max_step", 1e3 * cpu_max},
            {"steps", steps},
            {"paths", double(results.size())},
            {"wall_s", wall}});
  for (const std::string name : kPair) {
    const int i = scene().object_index(name);
    double feature = 0, deformation = 0;
    for (const PathResult& r : results) {
      if (sensei) feature += r.features[i] / results.size();
      deformation += r.deformation[i] / results.size();
    }
    if (sensei) c["feature_" + name] = feature;
    c["deformation_" + name] = deformation;
  }
  c[sensei ? "matches_simulate_path" : "bodies"] = sensei ? matches : bodies;
}

void print_path(const char* solver, const Scenario& s, std::size_t k, const PathResult& r) {
  std::string bodies, values;
  auto add = [&](const std::string& label, double v) {
    char number[32];
    std::snprintf(number, sizeof number, " %.4g", v);
    values += " " + label + number;
  };
  for (int b : r.bodies) bodies += (bodies.empty() ? " bodies " : "+") + scene().objects[b].name;
  for (const std::string name : kPair) {
    const int i = scene().object_index(name);
    if (!r.features.empty()) add("feature_" + name, r.features[i]);
    add("deformation_" + name, r.deformation[i]);
  }
  std::fprintf(stderr,
               "%s/%s path %zu: %d steps, depth %.4f m (first > r: step %d), fastest node %.3f "
               "m/s, %s, %.2f ms CPU/step,%s%s, hash %016llx\n",
               solver, s.name.c_str(), k, r.steps, r.max_depth, r.first_through, r.fastest,
               r.blow_up ? "BLOW-UP" : "no blow-up", r.steps > 0 ? 1e3 * r.cpu / r.steps : 0.0,
               bodies.c_str(), values.c_str(), static_cast<unsigned long long>(r.hash));
}

void BM_Sensei(benchmark::State& state, const std::string& name) {
  const Scenario& s = scenario(name);
  std::vector<PathResult> results;
  for (auto _ : state) {
    engine::SoftBodySimulation sim(sim_model());
    for (const auto& path : s.paths) results.push_back(run_sensei(sim, path));
  }
  for (std::size_t k = 0; k < results.size(); ++k) print_path("BM_Sensei", s, k, results[k]);
  report(state, results, true);
}

// Its time is that of every Bullet path for the first one to run, ~0 for the others: see the
// counters wall_s (its paths' wall time) and cpu_ms_per_step.
void BM_BulletDeformable(benchmark::State& state, const std::string& name) {
  const Scenario& s = scenario(name);
  std::vector<PathResult> results;
  for (auto _ : state) results = bullet_results().at(name);
  for (std::size_t k = 0; k < results.size(); ++k)
    print_path("BM_BulletDeformable", s, k, results[k]);
  report(state, results, false);
}

#define SOLVER_BENCH(function, ...) \
  BENCHMARK_CAPTURE(function, __VA_ARGS__)->Iterations(1)->UseRealTime()->Unit(benchmark::kSecond)

// Every Sensei benchmark first (bullet_results).
SOLVER_BENCH(BM_Sensei, face_push, "cube6-face-push");
SOLVER_BENCH(BM_Sensei, seam_push, "cube6-seam-push");
SOLVER_BENCH(BM_Sensei, side_sweep, "cube6-side-sweep");
SOLVER_BENCH(BM_Sensei, sample_paths, "sample_paths");
SOLVER_BENCH(BM_BulletDeformable, face_push, "cube6-face-push");
SOLVER_BENCH(BM_BulletDeformable, seam_push, "cube6-seam-push");
SOLVER_BENCH(BM_BulletDeformable, side_sweep, "cube6-side-sweep");
SOLVER_BENCH(BM_BulletDeformable, sample_paths, "sample_paths");

}  // namespace
}  // namespace sensei::bench

BENCHMARK_MAIN();
