#pragma once
/// \file
/// \brief The voxel deformation cost (seed Sec. 3 on the DVXL model of its ref. [16]):
/// configuration cost, motion cost that counts each displaced voxel once, path cost and the
/// per-object feature vector V_i(path).
///
/// A cell is displaced by the probe when its centre lies inside the probe (ProbeRasterizer).
/// Feature V_i = sum over displaced cells of object i of D(cell) * cell volume (m^3); the cost
/// under sensitivities S is sum_i S_i * V_i (the seed's C = sum D_i S_i V_i). Overlapping a rigid
/// cell makes a configuration or motion invalid, not expensive.

#include <array>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "sensei/engine/geometry.hpp"
#include "sensei/engine/probe_rasterizer.hpp"
#include "sensei/engine/voxel_model.hpp"

namespace sensei::engine {

/// Per-object features V_i (m^3), indexed like Scene::objects.
using Features = std::vector<double>;

/// \brief The outcome of a cost evaluation.
struct CostEvaluation {
  bool valid = true;        ///< false when the probe overlapped rigid material
  int rigid_obstacle = -1;  ///< index of the obstacle hit when invalid, else -1
  Features features;        ///< V_i (m^3); for invalid results, what was counted up to the hit
};

/// sum_i S_i V_i. `sensitivities` has one entry per object (same order as the features).
double weighted_cost(const Features& features, const std::vector<double>& sensitivities);

/// \brief The set of cells a motion has displaced so far, so that each is counted once.
/// Memory: one bit per grid cell plus 4 bytes per displaced cell; clear() costs O(displaced).
/// DeformationCost::motion() also keeps here, per grid row of the axis it sweeps along, the span
/// of cells it has visited (12 bytes per row of the two other axes' plane, allocated on first
/// use), so that consecutive steps of a motion visit only the cells they add.
class DisplacedVoxels {
 public:
  explicit DisplacedVoxels(const GridGeometry& grid);

  /// Cells [lo, hi] of one grid row visited during the motion with stamp `stamp`.
  struct RowSpan {
    std::uint32_t stamp = 0;
    std::int32_t lo = 0, hi = -1;
  };
  /// The row spans for rows along `axis` (0, 1, 2), indexed j + dims[(axis+1)%3] * k, and a new
  /// stamp that marks every span stale.
  std::pair<RowSpan*, std::uint32_t> fresh_row_spans(int axis);
  /// Marks `cell`; true when it was not displaced before.
  bool mark(std::size_t cell) {
    std::uint64_t& word = bits_[cell >> 6];
    const std::uint64_t bit = std::uint64_t{1} << (cell & 63);
    if (word & bit) return false;
    word |= bit;
    order_.push_back(static_cast<std::uint32_t>(cell));
    return true;
  }
  bool contains(std::size_t cell) const { return (bits_[cell >> 6] >> (cell & 63)) & 1; }
  /// Displaced cells in the order they were first displaced.
  const std::vector<std::uint32_t>& cells() const { return order_; }
  /// Unmarks every cell (time proportional to the marked cells, not to the grid).
  void clear();
  /// The grid's cells per axis.
  const Eigen::Vector3i& dims() const { return dims_; }

 private:
  Eigen::Vector3i dims_;
  std::vector<std::uint64_t> bits_;
  std::vector<std::uint32_t> order_;
  std::vector<RowSpan> spans_[3];
  std::uint32_t stamp_ = 0;
};

/// \brief Evaluates the deformation cost of probe configurations, motions and paths on a voxel
/// model. Thread-safe for concurrent const use (each thread brings its own DisplacedVoxels).
class DeformationCost {
 public:
  /// How free space is skipped. kEnvironmentSdf uses the model's environment clearance (bounds
  /// from one distance transform of its material), which the model builds on first use (a few
  /// tenths of a second of CPU on cube6's 18.8 M cells) and shares between all its
  /// DeformationCosts; it pays off over many evaluations (planning, sampling);
  /// kNone rasterises every probe cell and suits a single path (a replay's features). Both give
  /// identical results.
  enum class Culling { kEnvironmentSdf, kNone };

  /// \param model must outlive this object
  explicit DeformationCost(const VoxelModel& model, Culling culling = Culling::kEnvironmentSdf);

  const VoxelModel& model() const { return model_; }
  const ProbeRasterizer& rasterizer() const { return rasterizer_; }

  /// Configuration cost features: the material inside the probe at `pose`.
  CostEvaluation configuration(const Pose& pose) const;

  /// Adds the cells inside the probe at `pose` to `displaced`; returns the features of the
  /// newly displaced ones.
  CostEvaluation displace(const Pose& pose, DisplacedVoxels& displaced) const;

  /// Motion cost from `a` to `b`: walks the motion in steps_between(a, b) equal steps
  /// (interpolate()), each moving no probe point more than half a voxel, and returns the features
  /// of cells newly displaced at the poses after `a` (the caller has displaced `a` already).
  /// Stops at the first rigid overlap (valid = false).
  CostEvaluation motion(const Pose& a, const Pose& b, DisplacedVoxels& displaced) const;

  /// Path cost: displace(poses[0]), then motion() along each segment, one displaced set for the
  /// whole path. An empty path costs nothing. The displaced set is one per thread, kept between
  /// calls on grids of the same dimensions (allocating and zeroing it for each call dominated the
  /// checks that weigh hundreds of short insertions).
  CostEvaluation path(const std::vector<Pose>& poses) const;

  /// Number of interpolation steps (>= 1) motion() takes from `a` to `b`.
  int steps_between(const Pose& a, const Pose& b) const;

 private:
  template <class Count>
  bool accumulate(const Pose& pose, int& rigid_obstacle, Count&& count) const;
  // The grid axis rows of a cylinder's motion from a to b run along (the one most aligned with
  // the probe at both ends, same sign), or -1 when no axis stays aligned enough.
  int sweep_axis(const Pose& a, const Pose& b) const;
  using CellCounts = std::array<std::uint32_t, 256>;  // displaced cells per owner id
  Features to_features(const CellCounts& counts) const;

  const VoxelModel& model_;
  const Clearance* clearance_;  // the model's, for culling (kEnvironmentSdf); null for kNone
  ProbeRasterizer rasterizer_;
};

/// \brief The path cost of a path that grows one pose at a time (a live take): after start(p0)
/// and add(p1) ... add(pk), features() equals DeformationCost::path({p0, ..., pk}).features bit
/// for bit (path() is computed with this class). Memory: one DisplacedVoxels of the model's grid.
class PathFeatureTracker {
 public:
  /// `cost` must outlive the tracker.
  explicit PathFeatureTracker(const DeformationCost& cost);
  /// The same, marking cells in `scratch` (of the cost's grid; must outlive the tracker) instead of
  /// a displaced set of its own.
  PathFeatureTracker(const DeformationCost& cost, DisplacedVoxels& scratch);
  /// Starts a new path at `pose` (forgets the previous one).
  void start(const Pose& pose);
  /// Extends the path to `pose` (start() must have been called). After the first rigid overlap
  /// the features stop growing and valid() is false, as in DeformationCost::path.
  void add(const Pose& pose);
  /// V_i (m^3) of the path so far, indexed like Scene::objects.
  const Features& features() const { return total_.features; }
  /// The whole evaluation so far (valid, rigid_obstacle, features).
  const CostEvaluation& evaluation() const { return total_; }

 private:
  void accumulate(const CostEvaluation& part);
  const DeformationCost& cost_;
  std::unique_ptr<DisplacedVoxels> own_;  // when no scratch set was given
  DisplacedVoxels& displaced_;
  CostEvaluation total_;
  Pose last_;
  bool started_ = false;
};

}  // namespace sensei::engine
