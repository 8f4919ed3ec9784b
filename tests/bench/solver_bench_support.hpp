#pragma once
// What solver_bench.cpp and bullet_deformable_world.cpp share: cube6 and its soft-body model, the
// 1/60 s step poses a path is cut into, CPU clocks, node speeds and one path's outcome
// (PathResult). Everything is in metres, seconds and m^3.

#include <time.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "sensei/engine/geometry.hpp"
#include "sensei/engine/scene_loader.hpp"
#include "sensei/engine/soft_body_simulation.hpp"
#include "sensei/engine/voxel_model.hpp"

namespace sensei::bench {

/// Node positions of one body (m), in its rest mesh's node order.
using Positions = std::vector<Eigen::Vector3d>;

/// cube6's probe: radius and half length (m); sim_model() checks them against the scene.
inline constexpr double kRadius = 0.01, kHalfLength = 0.3;

/// The cube6 scene's voxel model (assets/scenes/cube6.json), loaded once.
inline const engine::VoxelModel& cube6() {
  static const engine::VoxelModel model(
      engine::load_scene(std::string(SENSEI_ASSETS_DIR) + "/scenes/cube6.json"));
  return model;
}
/// The cube6 scene.
inline const engine::Scene& scene() {
  return cube6().scene();
}

/// cube6's soft-body model, built once; aborts if the scene's probe is not kRadius x 2 kHalfLength.
inline const std::shared_ptr<const engine::SoftBodyModel>& sim_model() {
  static const std::shared_ptr<const engine::SoftBodyModel> model = [] {
    const auto& probe = std::get<engine::CylinderProbe>(scene().probe);
    if (probe.radius != kRadius || probe.length != 2 * kHalfLength) std::abort();
    return engine::make_soft_body_model(scene());
  }();
  return model;
}

/// CPU time (s) of the whole process (CLOCK_PROCESS_CPUTIME_ID: Sensei steps its bodies on TBB's
/// threads) or of this thread (CLOCK_THREAD_CPUTIME_ID: Bullet's world steps on the calling
/// thread).
inline double cpu_seconds(clockid_t clock) {
  timespec t;
  clock_gettime(clock, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

/// The poses simulate_path steps through (first: the start pose), as it cuts each segment of the
/// waypoints `path` into steps of at most probe_speed x time_step.
inline std::vector<engine::Pose> step_poses(const std::vector<engine::Pose>& path) {
  const double step_length = scene().simulation.probe_speed * scene().simulation.time_step;
  std::vector<engine::Pose> out{path.front()};
  for (std::size_t k = 1; k < path.size(); ++k) {
    const engine::Pose& a = path[k - 1];
    const engine::Pose& b = path[k];
    const double travel = (b.position - a.position).norm() +
                          kHalfLength * engine::rotation_distance(a.rotation, b.rotation);
    const int steps = std::max(1, int(std::ceil(travel / step_length)));
    for (int i = 1; i <= steps; ++i)
      out.push_back(i == steps ? b : engine::interpolate(a, b, double(i) / steps));
  }
  return out;
}

/// The fastest node between two states one step apart (m/s): its displacement / time_step.
inline double fastest_node(const Positions& before, const Positions& after) {
  double fastest = 0;
  for (std::size_t n = 0; n < before.size(); ++n)
    fastest = std::max(fastest, (after[n] - before[n]).norm());
  return fastest / scene().simulation.time_step;
}

/// One path's outcome, Sensei's or Bullet's.
struct PathResult {
  double max_depth = 0, fastest = 0;      // m (deepest axis point in material), m/s (fastest node)
  double cpu = 0, cpu_max = 0, wall = 0;  // s: all steps' CPU, the costliest step's, wall time
  int steps = 0, first_through = -1;      // the first step deeper than the probe radius
  int refused = 0;                        // steps whose motion was refused (Sensei only)
  bool blow_up = false, matches = true;
  std::uint64_t hash = 1469598103934665603ull;  // FNV-1a of the final node positions' bits
  std::vector<double> features;                 // per scene object, m^3 (Sensei only)
  std::vector<double> deformation;              // per scene object, m^3; 0: not simulated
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

}  // namespace sensei::bench
