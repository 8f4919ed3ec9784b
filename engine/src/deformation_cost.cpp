#include "sensei/engine/deformation_cost.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace sensei::engine {

double weighted_cost(const Features& features, const std::vector<double>& sensitivities) {
  assert(features.size() == sensitivities.size());
  double cost = 0.0;
  for (std::size_t i = 0; i < features.size(); ++i) cost += sensitivities[i] * features[i];
  return cost;
}

DisplacedVoxels::DisplacedVoxels(const GridGeometry& grid)
    : bits_((grid.cell_count() + 63) / 64, 0) {}

void DisplacedVoxels::clear() {
  for (std::uint32_t c : order_) bits_[c >> 6] = 0;
  order_.clear();
}

DeformationCost::DeformationCost(const VoxelModel& model, Culling culling)
    : model_(model),
      clearance_(culling == Culling::kEnvironmentSdf ? Clearance(model.environment_sdf())
                                                     : Clearance()),
      cull_(culling == Culling::kEnvironmentSdf),
      rasterizer_(model.scene().probe, model.grid()) {}

// Visits the material cells inside the probe at `pose`, calling count(cell, owner) for deformable
// ones. Returns false (and names the obstacle) at the first rigid cell.
template <class Count>
bool DeformationCost::accumulate(const Pose& pose, int& rigid_obstacle, Count&& count) const {
  const std::uint8_t* owners = model_.owners().values().data();
  const std::uint8_t first_rigid = static_cast<std::uint8_t>(model_.object_count() + 1);
  bool valid = true;
  rasterizer_.rasterize(pose, cull_ ? &clearance_ : nullptr, [&](std::size_t cell) {
    const std::uint8_t owner = owners[cell];
    if (owner == 0) return;
    if (owner >= first_rigid) {
      if (valid) rigid_obstacle = owner - first_rigid;
      valid = false;
      return;
    }
    count(cell, owner);
  });
  return valid;
}

Features DeformationCost::to_features(const CellCounts& counts) const {
  const double volume = model_.grid().cell_volume();
  const auto& d = model_.owner_deformability();
  Features features(model_.object_count(), 0.0);
  for (std::size_t i = 0; i < features.size(); ++i) features[i] = counts[i + 1] * d[i + 1] * volume;
  return features;
}

CostEvaluation DeformationCost::configuration(const Pose& pose) const {
  CellCounts counts;  // only owner ids 0..n are touched (rigid ids end the count)
  std::fill_n(counts.begin(), model_.object_count() + 1, 0u);
  CostEvaluation out;
  out.valid = accumulate(pose, out.rigid_obstacle,
                         [&](std::size_t, std::uint8_t owner) { ++counts[owner]; });
  out.features = to_features(counts);
  return out;
}

CostEvaluation DeformationCost::displace(const Pose& pose, DisplacedVoxels& displaced) const {
  CellCounts counts;  // only owner ids 0..n are touched (rigid ids end the count)
  std::fill_n(counts.begin(), model_.object_count() + 1, 0u);
  CostEvaluation out;
  out.valid = accumulate(pose, out.rigid_obstacle, [&](std::size_t cell, std::uint8_t owner) {
    if (displaced.mark(cell)) ++counts[owner];
  });
  out.features = to_features(counts);
  return out;
}

int DeformationCost::steps_between(const Pose& a, const Pose& b) const {
  const double travel = (b.position - a.position).norm() +
                        rasterizer_.bounding_radius() * rotation_distance(a.rotation, b.rotation);
  const double step = 0.5 * model_.grid().resolution();
  return std::max(1, static_cast<int>(std::ceil(travel / step)));
}

CostEvaluation DeformationCost::motion(const Pose& a, const Pose& b,
                                       DisplacedVoxels& displaced) const {
  CellCounts counts;  // only owner ids 0..n are touched (rigid ids end the count)
  std::fill_n(counts.begin(), model_.object_count() + 1, 0u);
  CostEvaluation out;
  const int steps = steps_between(a, b);
  for (int i = 1; i <= steps && out.valid; ++i) {
    const Pose pose = i == steps ? b : interpolate(a, b, static_cast<double>(i) / steps);
    out.valid = accumulate(pose, out.rigid_obstacle, [&](std::size_t cell, std::uint8_t owner) {
      if (displaced.mark(cell)) ++counts[owner];
    });
  }
  out.features = to_features(counts);
  return out;
}

CostEvaluation DeformationCost::path(const std::vector<Pose>& poses) const {
  CostEvaluation total;
  total.features.assign(model_.object_count(), 0.0);
  if (poses.empty()) return total;
  DisplacedVoxels displaced(model_.grid());
  auto add = [&](const CostEvaluation& part) {
    for (std::size_t i = 0; i < part.features.size(); ++i) total.features[i] += part.features[i];
    if (!part.valid && total.valid) {
      total.valid = false;
      total.rigid_obstacle = part.rigid_obstacle;
    }
  };
  add(displace(poses.front(), displaced));
  for (std::size_t k = 1; k < poses.size() && total.valid; ++k) {
    add(motion(poses[k - 1], poses[k], displaced));
  }
  return total;
}

}  // namespace sensei::engine
