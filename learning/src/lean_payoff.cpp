// The lean payoff check of Algorithm 2's tasks: whether the cheapest straight insertions a
// planner may take through a task's funnel deform the object taken as the less sensitive more,
// whichever of the pair it is.
#include <algorithm>
#include <cmath>
#include <limits>
#include <variant>
#include <vector>

#include "sensei/engine/collision_planes.hpp"
#include "sensei/engine/deformation_cost.hpp"
#include "sensei/engine/error.hpp"
#include "sensei/engine/geometry.hpp"
#include "sensei/learning/task_generation.hpp"

namespace sensei::learning {

using engine::Pose;

namespace {

constexpr int kShiftSteps = 6;  // parallel shifts up to 6 quarter radii each way

}  // namespace

CheapestInsertions cheapest_insertions(const engine::VoxelModel& model,
                                       const GeneratedTask& generated,
                                       const TaskGenerationSettings& s, double ratio,
                                       const InsertionFilter& filter) {
  const engine::Scene& scene = model.scene();
  const auto* probe = std::get_if<engine::CylinderProbe>(&scene.probe);
  if (!probe) {
    throw engine::InputError(scene.source_file.empty() ? scene.name : scene.source_file, "probe",
                             "the lean payoff check needs a cylinder probe (5DoF scene)");
  }
  const auto& task = generated.task;
  const int o1 = scene.object_index(task.pair.first), o2 = scene.object_index(task.pair.second);
  const engine::DeformationCost cost(model);
  const Eigen::Vector3d axis = generated.direction;
  const double depth = (task.target - engine::probe_tip(scene, task.start)).norm();

  CheapestInsertions out;
  double best_first = std::numeric_limits<double>::infinity(), best_second = best_first;
  auto weigh = [&](const Pose& start, const Pose& end) {
    if (!insertion_respects_planes(scene, task, start, end)) return;
    const engine::CostEvaluation r = cost.path({start, end});
    if (!r.valid || (filter && !filter(start, end))) return;
    ++out.evaluated;
    double others = 0;
    for (int i = 0; i < static_cast<int>(r.features.size()); ++i) {
      if (i != o1 && i != o2) others += r.features[i];
    }
    const double first = others + r.features[o1] + ratio * r.features[o2];
    const double second = others + ratio * r.features[o1] + r.features[o2];
    if (first < best_first) best_first = first, out.first = r.features;
    if (second < best_second) best_second = second, out.second = r.features;
  };

  // Parallel to the straight insertion, its end shifted on a square lattice of quarter probe
  // radii around the target (within the tolerance).
  const Eigen::Vector3d u = axis.unitOrthogonal(), v = axis.cross(u);
  const double step = 0.25 * probe->radius;
  for (int i = -kShiftSteps; i <= kShiftSteps; ++i) {
    for (int j = -kShiftSteps; j <= kShiftSteps; ++j) {
      const Eigen::Vector3d offset = (i * u + j * v) * step;
      if (offset.norm() > task.tolerance) continue;
      Pose start = task.start, end = task.start;
      start.position += offset;
      end.position += task.target + offset - engine::probe_tip(scene, task.start);
      weigh(start, end);
    }
  }
  // Tilted about the target by half and all of the funnel's half-angle.
  const double half_angle = s.funnel_half_angle_deg * M_PI / 180.0;
  const int directions = 4 * s.funnel_sides;
  for (int k = 0; k < directions; ++k) {
    const double angle = 2 * M_PI * k / directions;
    const Eigen::Vector3d e = std::cos(angle) * u + std::sin(angle) * v;
    for (double share : {0.5, 1.0}) {
      const double tilt = share * half_angle;
      const Eigen::Vector3d tilted = (std::cos(tilt) * axis + std::sin(tilt) * e).normalized();
      const Pose end = engine::pose_from_axis(task.target - tilted * (probe->length / 2), tilted);
      Pose start = end;
      start.position -= tilted * depth;
      weigh(start, end);
    }
  }
  return out;
}

bool lean_pays_off(const CheapestInsertions& cheapest, int o1, int o2) {
  if (cheapest.first.empty() || cheapest.second.empty()) return false;
  return cheapest.first[o1] > 0 && cheapest.first[o1] >= 2 * cheapest.first[o2] &&
         cheapest.second[o2] > 0 && cheapest.second[o2] >= 2 * cheapest.second[o1];
}

}  // namespace sensei::learning
