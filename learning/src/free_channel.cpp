// The free rule's channel check of Algorithm 2's tasks (straight insertions of the funnel that
// would pass beside the contact), and the probe reachability that tells a cavity from the outside.
#include "sensei/learning/task_generation.hpp"

#include <cmath>
#include <cstdint>
#include <functional>
#include <variant>
#include <vector>

#include "sensei/engine/collision_planes.hpp"
#include "sensei/engine/deformation_cost.hpp"

namespace sensei::learning {

using engine::Pose;

bool insertion_respects_planes(const engine::Scene& scene, const engine::DemonstrationTask& task,
                               const Pose& start, const Pose& end) {
  constexpr int kSteps = 64;  // poses checked along the insertion
  for (int i = 0; i <= kSteps; ++i) {
    const Pose pose = engine::interpolate(start, end, static_cast<double>(i) / kSteps);
    if (!engine::probe_respects_planes(scene.probe, pose, task.planes)) return false;
  }
  return true;
}

void for_each_funnel_insertion(const engine::Scene& scene, const engine::DemonstrationTask& task,
                               const Eigen::Vector3d& axis, const TaskGenerationSettings& s,
                               const std::function<bool(const Pose&, const Pose&)>& visit) {
  const auto* probe = std::get_if<engine::CylinderProbe>(&scene.probe);
  if (!probe) return;
  const double depth = (task.target - engine::probe_tip(scene, task.start)).norm();
  const Eigen::Vector3d u = axis.unitOrthogonal(), v = axis.cross(u);
  const double step = 0.5 * probe->radius;
  const int steps = static_cast<int>(std::floor(task.tolerance / step));
  const double half_angle = s.funnel_half_angle_deg * M_PI / 180.0;
  const int directions = 4 * s.funnel_sides;
  constexpr int kTilts = 4;  // tilts in quarters of the half-angle
  for (int i = -steps; i <= steps; ++i) {
    for (int j = -steps; j <= steps; ++j) {
      const Eigen::Vector3d offset = (i * u + j * v) * step;
      if (offset.norm() > task.tolerance) continue;
      for (int t = 0; t <= kTilts; ++t) {
        const double tilt = half_angle * t / kTilts;
        for (int k = 0; k < (t == 0 ? 1 : directions); ++k) {
          const double angle = 2 * M_PI * k / directions;
          const Eigen::Vector3d e = std::cos(angle) * u + std::sin(angle) * v;
          const Eigen::Vector3d tilted = (std::cos(tilt) * axis + std::sin(tilt) * e).normalized();
          const Pose end =
              engine::pose_from_axis(task.target + offset - tilted * (probe->length / 2), tilted);
          Pose start = end;
          start.position -= tilted * depth;
          if (!insertion_respects_planes(scene, task, start, end)) continue;
          if (!visit(start, end)) return;
        }
      }
    }
  }
}

bool free_channel_closed(const engine::VoxelModel& model, const GeneratedTask& generated,
                         const TaskGenerationSettings& s) {
  if (s.free_channel_fraction <= 0) return true;
  const engine::Scene& scene = model.scene();
  const auto* cylinder = std::get_if<engine::CylinderProbe>(&scene.probe);
  if (!cylinder) return true;
  const auto& probe = *cylinder;
  const auto& task = generated.task;
  const int o1 = scene.object_index(task.pair.first), o2 = scene.object_index(task.pair.second);
  const engine::DeformationCost cost(model);
  const Eigen::Vector3d axis = generated.direction;
  const Pose end = insertion_end(scene, task.start, task.target);
  const auto straight = cost.path({task.start, end});
  const double need = s.free_channel_fraction * (straight.features[o1] + straight.features[o2]);
  const double depth = (task.target - engine::probe_tip(scene, task.start)).norm();
  const Eigen::Vector3d u = axis.unitOrthogonal(), v = axis.cross(u);
  const double tilt = s.funnel_half_angle_deg * M_PI / 180.0;
  const int directions = 2 * s.funnel_sides;
  for (int k = 0; k < directions; ++k) {
    const double angle = 2 * M_PI * k / directions;
    const Eigen::Vector3d e = std::cos(angle) * u + std::sin(angle) * v;
    const Eigen::Vector3d shift = e * std::max(0.0, s.funnel_half_width - probe.radius);
    const Eigen::Vector3d tilted = (std::cos(tilt) * axis + std::sin(tilt) * e).normalized();
    const Pose tilted_end =
        engine::pose_from_axis(task.target - tilted * (probe.length / 2), tilted);
    Pose tilted_start = tilted_end;
    tilted_start.position -= tilted * depth;
    Pose a = task.start, b = end;
    a.position += shift;
    b.position += shift;
    for (const auto& r : {cost.path({a, b}), cost.path({tilted_start, tilted_end})}) {
      if (r.valid && r.features[o1] + r.features[o2] < need) return false;
    }
  }
  // Every straight insertion of the funnel that ends within the tolerance: a path need not end
  // on the target, and with the tip off it a tilted insertion can pass beside a rounded contact
  // that the insertions about the target all cross.
  bool closed = true;
  for_each_funnel_insertion(scene, task, axis, s, [&](const Pose& from, const Pose& to) {
    const auto r = cost.path({from, to});
    if (r.valid && r.features[o1] + r.features[o2] < need) closed = false;
    return closed;
  });
  return closed;
}

std::vector<std::uint8_t> probe_reachable(const engine::Grid3<float>& sdf, double radius) {
  const auto& g = sdf.geometry();
  const Eigen::Vector3i d = g.dims();
  std::vector<std::uint8_t> reached(g.cell_count(), 0);
  std::vector<std::size_t> stack;
  auto visit = [&](int x, int y, int z) {
    if (x < 0 || y < 0 || z < 0 || x >= d.x() || y >= d.y() || z >= d.z()) return;
    const std::size_t i = g.index(x, y, z);
    if (reached[i] || !(sdf[i] >= radius)) return;
    reached[i] = 1;
    stack.push_back(i);
  };
  for (int z = 0; z < d.z(); ++z) {
    for (int y = 0; y < d.y(); ++y) {
      for (int x = 0; x < d.x(); ++x) {
        const bool border =
            x == 0 || y == 0 || z == 0 || x == d.x() - 1 || y == d.y() - 1 || z == d.z() - 1;
        if (border) visit(x, y, z);
      }
    }
  }
  while (!stack.empty()) {
    const Eigen::Vector3i c = g.coordinates(stack.back());
    stack.pop_back();
    visit(c.x() - 1, c.y(), c.z());
    visit(c.x() + 1, c.y(), c.z());
    visit(c.x(), c.y() - 1, c.z());
    visit(c.x(), c.y() + 1, c.z());
    visit(c.x(), c.y(), c.z() - 1);
    visit(c.x(), c.y(), c.z() + 1);
  }
  return reached;
}

}  // namespace sensei::learning
