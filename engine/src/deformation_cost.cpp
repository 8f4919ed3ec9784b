#include "sensei/engine/deformation_cost.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <tuple>

namespace sensei::engine {

double weighted_cost(const Features& features, const std::vector<double>& sensitivities) {
  assert(features.size() == sensitivities.size());
  double cost = 0.0;
  for (std::size_t i = 0; i < features.size(); ++i) cost += sensitivities[i] * features[i];
  return cost;
}

DisplacedVoxels::DisplacedVoxels(const GridGeometry& grid)
    : dims_(grid.dims()), bits_((grid.cell_count() + 63) / 64, 0) {}

std::pair<DisplacedVoxels::RowSpan*, std::uint32_t> DisplacedVoxels::fresh_row_spans(int axis) {
  std::vector<RowSpan>& spans = spans_[axis];
  if (spans.empty()) {
    spans.resize(static_cast<std::size_t>(dims_[(axis + 1) % 3]) * dims_[(axis + 2) % 3]);
  }
  if (++stamp_ == 0) {  // wrapped: make every span of every axis stale again
    for (auto& table : spans_) std::fill(table.begin(), table.end(), RowSpan{});
    stamp_ = 1;
  }
  return {spans.data(), stamp_};
}

void DisplacedVoxels::clear() {
  for (std::uint32_t c : order_) bits_[c >> 6] = 0;
  order_.clear();
}

DeformationCost::DeformationCost(const VoxelModel& model, Culling culling)
    : model_(model),
      clearance_(culling == Culling::kEnvironmentSdf ? &model.environment_clearance() : nullptr),
      rasterizer_(model.scene().probe, model.grid()) {}

namespace {

// One cell's visit: background is skipped, the first rigid cell is named and makes the result
// invalid, and deformable cells go to count(cell, owner).
template <class Count>
auto material_visitor(const std::uint8_t* owners, std::uint8_t first_rigid, bool& valid,
                      int& rigid_obstacle, Count& count) {
  return [owners, first_rigid, &valid, &rigid_obstacle, &count](std::size_t cell) {
    const std::uint8_t owner = owners[cell];
    if (owner == 0) return;
    if (owner >= first_rigid) {
      if (valid) rigid_obstacle = owner - first_rigid;
      valid = false;
      return;
    }
    count(cell, owner);
  };
}

}  // namespace

// Visits the material cells inside the probe at `pose`, calling count(cell, owner) for deformable
// ones. Returns false (and names the obstacle) at the first rigid cell.
template <class Count>
bool DeformationCost::accumulate(const Pose& pose, int& rigid_obstacle, Count&& count) const {
  bool valid = true;
  rasterizer_.rasterize(pose, clearance_,
                        material_visitor(model_.owners().values().data(),
                                         static_cast<std::uint8_t>(model_.object_count() + 1),
                                         valid, rigid_obstacle, count));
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

int DeformationCost::sweep_axis(const Pose& a, const Pose& b) const {
  if (!rasterizer_.is_cylinder()) return -1;
  const Eigen::Vector3d da = a.rotation * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d db = b.rotation * Eigen::Vector3d::UnitZ();
  int best = -1;
  double best_alignment = 0.3;  // below this the rows get short and many: not worth it
  for (int axis = 0; axis < 3; ++axis) {
    // Along the rotation's great-circle arc (shorter than pi) the component keeps the sign of
    // both ends and stays at least the smaller of them.
    if (da[axis] * db[axis] <= 0) continue;
    const double alignment = std::min(std::abs(da[axis]), std::abs(db[axis]));
    if (alignment > best_alignment) {
      best_alignment = alignment;
      best = axis;
    }
  }
  return best;
}

CostEvaluation DeformationCost::motion(const Pose& a, const Pose& b,
                                       DisplacedVoxels& displaced) const {
  CellCounts counts;  // only owner ids 0..n are touched (rigid ids end the count)
  std::fill_n(counts.begin(), model_.object_count() + 1, 0u);
  CostEvaluation out;
  const int steps = steps_between(a, b);
  auto count_new = [&](std::size_t cell, std::uint8_t owner) {
    if (displaced.mark(cell)) ++counts[owner];
  };
  auto visit_cell = material_visitor(model_.owners().values().data(),
                                     static_cast<std::uint8_t>(model_.object_count() + 1),
                                     out.valid, out.rigid_obstacle, count_new);
  // Consecutive steps overlap almost entirely. Rows along one grid axis keep the span of cells
  // already visited in this motion, so a step visits only the cells it adds to its row's span
  // (a step's cells outside the span, or all of them when they do not touch it). Every cell
  // inside the probe at some step is still visited, so the result is the same as visiting each
  // step's cells in full.
  const int axis = sweep_axis(a, b);
  DisplacedVoxels::RowSpan* spans = nullptr;
  std::uint32_t stamp = 0;
  if (axis >= 0) std::tie(spans, stamp) = displaced.fresh_row_spans(axis);
  const std::size_t row_count =
      axis < 0 ? 0 : static_cast<std::size_t>(model_.grid().dims()[(axis + 1) % 3]);
  auto visit_row = [&](std::size_t first, std::size_t stride, int j, int k, int i0, int i1) {
    auto cells = [&](int from, int to) {
      for (std::size_t c = first + static_cast<std::size_t>(from) * stride,
                       last = first + static_cast<std::size_t>(to) * stride;
           c <= last; c += stride) {
        visit_cell(c);
      }
    };
    DisplacedVoxels::RowSpan& span = spans[static_cast<std::size_t>(j) + row_count * k];
    if (span.stamp != stamp || i1 + 1 < span.lo || i0 > span.hi + 1) {
      cells(i0, i1);
      span = {stamp, i0, i1};
      return;
    }
    if (i0 < span.lo) cells(i0, span.lo - 1);
    if (i1 > span.hi) cells(span.hi + 1, i1);
    span.lo = std::min(span.lo, i0);
    span.hi = std::max(span.hi, i1);
  };
  for (int i = 1; i <= steps && out.valid; ++i) {
    const Pose pose = i == steps ? b : interpolate(a, b, static_cast<double>(i) / steps);
    if (axis >= 0 && rasterizer_.rasterize_rows(pose, clearance_, axis, visit_row)) continue;
    rasterizer_.rasterize(pose, clearance_, visit_cell);
  }
  out.features = to_features(counts);
  return out;
}

CostEvaluation DeformationCost::path(const std::vector<Pose>& poses) const {
  thread_local std::unique_ptr<DisplacedVoxels> scratch;
  if (!scratch || scratch->dims() != model_.grid().dims()) {
    scratch = std::make_unique<DisplacedVoxels>(model_.grid());
  }
  PathFeatureTracker tracker(*this, *scratch);
  if (poses.empty()) {
    CostEvaluation empty;
    empty.features.assign(model_.object_count(), 0.0);
    return empty;
  }
  tracker.start(poses.front());
  for (std::size_t k = 1; k < poses.size() && tracker.evaluation().valid; ++k)
    tracker.add(poses[k]);
  return tracker.evaluation();
}

PathFeatureTracker::PathFeatureTracker(const DeformationCost& cost)
    : cost_(cost), own_(std::make_unique<DisplacedVoxels>(cost.model().grid())), displaced_(*own_) {
  total_.features.assign(cost.model().object_count(), 0.0);
}

PathFeatureTracker::PathFeatureTracker(const DeformationCost& cost, DisplacedVoxels& scratch)
    : cost_(cost), displaced_(scratch) {
  total_.features.assign(cost.model().object_count(), 0.0);
}

void PathFeatureTracker::start(const Pose& pose) {
  displaced_.clear();
  total_ = CostEvaluation{};
  total_.features.assign(cost_.model().object_count(), 0.0);
  accumulate(cost_.displace(pose, displaced_));
  last_ = pose;
  started_ = true;
}

void PathFeatureTracker::add(const Pose& pose) {
  if (!started_ || !total_.valid) return;
  accumulate(cost_.motion(last_, pose, displaced_));
  last_ = pose;
}

void PathFeatureTracker::accumulate(const CostEvaluation& part) {
  for (std::size_t i = 0; i < part.features.size(); ++i) total_.features[i] += part.features[i];
  if (!part.valid && total_.valid) {
    total_.valid = false;
    total_.rigid_obstacle = part.rigid_obstacle;
  }
}

}  // namespace sensei::engine
