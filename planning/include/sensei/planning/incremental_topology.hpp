#pragma once
/// \file
/// \brief Incremental topological invariants of voxel objects while material is removed (seed
/// Sec. 4.4, docs/design.md "Incremental puncture, cut and void checks"): the planner's puncture
/// (new hole), cut (new component) and void checks, updated per removed cell instead of recounted
/// per object.
///
/// - The Euler characteristic is exact and local: removing a cell changes it by an amount that
///   depends only on the 3 x 3 x 3 cells around it (O(1) per cell, topology.hpp).
/// - Components and voids are global. They are settled by bounded local tests where those are
///   conclusive (the usual case in planning): the material left next to the removed cells is
///   connected within 2 cells of them (else, through any material, searched only until every
///   such cell is reached), and every removed cell reaches old background through removed
///   cells. Otherwise the object is recounted inside its box (exact, O(box)).
/// - holes = components + voids - euler, as in count_topology().
///
/// Components are 6-connected; voids are enclosed 26-connected components of the object's
/// complement (topology.hpp's convention). Every count equals count_topology()'s on every voxel
/// set, well-composed or not; the tests check that on random removal sequences.

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "sensei/planning/topology.hpp"

namespace sensei::planning {

/// \brief A set of cell indices below a fixed bound: one bit per possible cell plus the list of
/// marked cells, so clear() costs O(marked) rather than O(bound).
class CellSet {
 public:
  CellSet() = default;
  explicit CellSet(std::size_t cell_count) : bits_((cell_count + 63) / 64, 0) {}
  /// Marks `cell`; true when it was not marked before.
  bool mark(std::size_t cell) {
    std::uint64_t& word = bits_[cell >> 6];
    const std::uint64_t bit = std::uint64_t{1} << (cell & 63);
    if (word & bit) return false;
    word |= bit;
    list_.push_back(static_cast<std::uint32_t>(cell));
    return true;
  }
  /// Unmarks `cell` (the list keeps a stale entry until clear()).
  void unmark(std::size_t cell) { bits_[cell >> 6] &= ~(std::uint64_t{1} << (cell & 63)); }
  bool contains(std::size_t cell) const { return (bits_[cell >> 6] >> (cell & 63)) & 1; }
  void clear() {
    for (std::uint32_t c : list_) bits_[c >> 6] = 0;
    list_.clear();
  }
  /// Cells marked since the last clear() (may include unmarked ones).
  const std::vector<std::uint32_t>& marked() const { return list_; }

 private:
  std::vector<std::uint64_t> bits_;
  std::vector<std::uint32_t> list_;
};

/// \brief What every TopologyTracker on one labelled grid shares: each object's box and its
/// from-scratch counts with nothing removed. Building it is O(grid) plus count_topology() over
/// every object's box (about 0.6 s for cube6's 18.8 M cells at 5 mm), so planning builds it once
/// per voxel model (PlanningModel) rather than once per plan. Immutable, so thread-safe.
class TopologyBaseline {
 public:
  /// Object o's cells grown by one cell on every side, inclusive (may leave the grid).
  struct Box {
    Eigen::Vector3i min, max;
  };
  /// \param dims cells per axis (x fastest); \param labels one byte per cell, must outlive the
  /// baseline; \param object_count labels 1..object_count are objects (others background).
  TopologyBaseline(const Eigen::Vector3i& dims, const std::uint8_t* labels, int object_count);

  const Eigen::Vector3i& dims() const { return dims_; }
  const std::uint8_t* labels() const { return labels_; }
  int object_count() const { return static_cast<int>(original_.size()); }
  const Box& box(int o) const { return boxes_[o]; }
  /// From-scratch counts of object `o` with nothing removed.
  const TopologyCounts& original(int o) const { return original_[o]; }

 private:
  Eigen::Vector3i dims_;
  const std::uint8_t* labels_;
  std::vector<Box> boxes_;
  std::vector<TopologyCounts> original_;
};

/// \brief Tracks the topology of the objects of a labelled grid as cells are removed.
///
/// The grid has `dims` cells (x fastest); object o (0-based) is the cells with label o + 1.
/// The tracker holds one removed-cell set shared by all objects (the "current state"); the caller
/// brings it to a base state with mark_removed(), then removes more with remove(), which returns
/// the new counts from the base counts. Memory: 1 bit per grid cell for each of 7 cell sets
/// (removed and 6 scratch sets) plus their lists. Not thread-safe (one tracker per thread).
class TopologyTracker {
 public:
  /// \param labels one byte per cell, must outlive the tracker; \param object_count objects
  /// 1..object_count are tracked (other labels count as background). Builds its own baseline
  /// (each object's from-scratch counts: count_topology over the object's box), O(grid).
  TopologyTracker(const Eigen::Vector3i& dims, const std::uint8_t* labels, int object_count);
  /// A tracker on a shared baseline: O(grid / 64) for its cell sets, no recount.
  explicit TopologyTracker(std::shared_ptr<const TopologyBaseline> baseline);

  int object_count() const { return baseline_->object_count(); }
  /// From-scratch counts of object `o` with nothing removed.
  const TopologyCounts& original(int o) const { return baseline_->original(o); }
  const std::shared_ptr<const TopologyBaseline>& baseline() const { return baseline_; }

  /// Forgets every removed cell, O(removed).
  void reset() { removed_.clear(); }
  /// Marks `cell` removed without updating any count (to rebuild a base state).
  void mark_removed(std::size_t cell) { removed_.mark(cell); }
  /// Puts a removed cell back without updating any count (to undo a remove()).
  void unmark_removed(std::size_t cell) { removed_.unmark(cell); }
  bool removed(std::size_t cell) const { return removed_.contains(cell); }
  /// True when the cell belongs to object `o` and is not removed.
  bool occupied(int o, std::size_t cell) const {
    return labels_[cell] == o + 1 && !removed_.contains(cell);
  }

  /// Removes `cells` of object `o` (cells of other objects or already removed are skipped) from
  /// the current state, whose counts for `o` are `base`, and returns the counts afterwards.
  /// Time O(|cells|) when the local tests settle components and voids, else O(object box).
  /// With `stop_at_cut`, a one-piece object proven to fall apart returns at once with
  /// components = base.components + 1 (a cut; the other counts are then not exact), for a
  /// caller that rejects the removal at its first violation anyway.
  TopologyCounts remove(int o, const std::vector<std::uint32_t>& cells, const TopologyCounts& base,
                        bool stop_at_cut = false);

  /// From-scratch counts of object `o` in the current state (count_topology over its box).
  TopologyCounts recount(int o) const;

  /// How often remove() had to recount globally (components, voids) since construction.
  long global_component_counts() const { return global_components_; }
  long global_void_counts() const { return global_voids_; }
  /// How often the component test had to follow the material beyond the 2-cell band.
  long wide_component_searches() const { return wide_component_searches_; }

 private:
  using Box = TopologyBaseline::Box;
  bool occupied_at(int o, int x, int y, int z) const {
    if (x < 0 || y < 0 || z < 0 || x >= dims_.x() || y >= dims_.y() || z >= dims_.z()) return false;
    return occupied(o, index(x, y, z));
  }
  std::size_t index(int x, int y, int z) const {
    return static_cast<std::size_t>(x) +
           static_cast<std::size_t>(dims_.x()) *
               (static_cast<std::size_t>(y) + static_cast<std::size_t>(dims_.y()) * z);
  }
  Eigen::Vector3i coordinates(std::size_t c) const;
  long euler_change(int o, const Eigen::Vector3i& p) const;  // removing cell p of object o
  int count_components(int o) const;
  int count_voids(int o) const;
  std::vector<std::vector<std::uint32_t>> clusters_of(const std::vector<std::uint32_t>& cells);
  bool local_components_unchanged(int o, const std::vector<std::uint32_t>& cells, bool& empty);
  bool rim_connected(int o, const std::vector<std::uint32_t>& rim,
                     std::vector<std::uint32_t>& queue, std::size_t reached);
  bool local_no_void(int o, const std::vector<std::uint32_t>& cells);

  std::shared_ptr<const TopologyBaseline> baseline_;
  Eigen::Vector3i dims_;
  const std::uint8_t* labels_;
  CellSet removed_, edge_, rim_, band_, cluster_, visited_, other_;
  long global_components_ = 0, global_voids_ = 0, wide_component_searches_ = 0;
};

/// True when going from `before` to `after` adds a hole, a void or a component (a puncture, an
/// enclosed cavity or a cut).
inline bool topology_violated(const TopologyCounts& before, const TopologyCounts& after) {
  return after.holes > before.holes || after.voids > before.voids ||
         after.components > before.components;
}

}  // namespace sensei::planning
