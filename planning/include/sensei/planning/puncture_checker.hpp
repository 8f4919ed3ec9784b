#pragma once
/// \file
/// \brief Puncture, cut and void checks along planner edges (seed Sec. 4.4, Fig. 4), with per-edge
/// state that stores only what the edge changed.
///
/// Every checked edge becomes an EdgeRecord: its parent record, the deformable cells it removed
/// first along its chain of records (the probe's swept volume, seed Sec. 4.4), the counts of the
/// objects it changed and its end pose. The removed set at a record is the union of the cells up
/// its chain, rebuilt in O(path's removed cells) when the parent differs from the last check's.
/// The topology of the new cells is then updated with TopologyTracker in time proportional to the
/// edge's cells (local tests; exact recount of an object only when they are inconclusive).

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "sensei/engine/deformation_cost.hpp"
#include "sensei/engine/geometry.hpp"
#include "sensei/planning/incremental_topology.hpp"

namespace sensei::planning {

/// \brief What one checked edge changed. Index 0 is the root (the start configuration).
struct EdgeRecord {
  std::int32_t parent = -1;          ///< record of the edge's start state; -1 for the root
  std::vector<std::uint32_t> cells;  ///< grid cells this edge removed (not removed up the chain)
  std::vector<std::pair<std::int32_t, TopologyCounts>> counts;  ///< (object, counts) it changed
  engine::Pose end;                                             ///< the edge's end pose
};

/// \brief Why an edge or path failed the check.
enum class TopologyFailure { kNone, kRigid, kPuncture, kCut, kVoid };
const char* to_string(TopologyFailure failure);

/// \brief The outcome of extending a record by one motion.
struct Extension {
  TopologyFailure failure = TopologyFailure::kNone;
  int object = -1;  ///< the object punctured, cut or hollowed (or the rigid obstacle), else -1
  int record = -1;  ///< the new record when valid
  bool valid() const { return failure == TopologyFailure::kNone; }
};

/// \brief The outcome of rechecking a whole path from the untouched objects.
struct PathCheck {
  TopologyFailure failure = TopologyFailure::kNone;
  int object = -1;
  int segment = -1;  ///< the first failing motion (poses[segment] -> poses[segment + 1])
  bool matches_from_scratch = true;    ///< incremental counts == count_topology() at the path's end
  std::vector<TopologyCounts> counts;  ///< every object's counts at the end of the path
  bool valid() const { return failure == TopologyFailure::kNone && matches_from_scratch; }
};

/// \brief Incremental puncture/cut/void checking for one planning query. Not thread-safe.
class PunctureChecker {
 public:
  /// \param cost must outlive the checker. Builds the tracker (from-scratch counts of every
  /// object: O(grid)).
  explicit PunctureChecker(const engine::DeformationCost& cost);
  /// The same on a baseline already computed for `cost`'s model (PlanningModel): no recount.
  PunctureChecker(const engine::DeformationCost& cost,
                  std::shared_ptr<const TopologyBaseline> baseline);

  /// Drops all records and makes record 0 from the start configuration; returns 0.
  int reset(const engine::Pose& start);

  /// Checks the motion from `a` (the end of record `parent`) to `b` against the removed set of
  /// `parent`'s chain: the cells it sweeps (DeformationCost::motion) must hit no rigid cell and
  /// add no hole, void or component to any object. On success stores a new record.
  Extension extend(int parent, const engine::Pose& a, const engine::Pose& b);

  /// The same with the motion's swept deformable cells already known (those it displaces beyond
  /// its start configuration, e.g. from DeformationCost::motion after displace(a)), ending at `b`.
  Extension extend(int parent, const engine::Pose& b, const std::vector<std::uint32_t>& swept);

  /// Rechecks `poses` as a whole from the untouched objects (no records used or made). With
  /// `verify_from_scratch`, also recounts every object the path touched with count_topology().
  PathCheck check_path(const std::vector<engine::Pose>& poses, bool verify_from_scratch);

  /// Poses from the root to record `r` along its chain of records (the path actually checked).
  std::vector<engine::Pose> chain_poses(int r) const;

  const std::vector<EdgeRecord>& records() const { return records_; }
  /// Bytes held by the records (struct, cell lists, counts; vector capacity counted).
  std::size_t record_bytes() const;
  long extensions() const { return extensions_; }
  long rejected() const { return rejected_; }
  const TopologyTracker& tracker() const { return tracker_; }

 private:
  void materialise(int r);
  // Splits newly swept cells by object and updates counts; false on the first violation.
  bool apply(const std::vector<std::uint32_t>& swept, std::vector<TopologyCounts>& counts,
             std::vector<std::pair<std::int32_t, TopologyCounts>>* changed,
             std::vector<std::uint32_t>* removed, Extension& out);

  const engine::DeformationCost& cost_;
  TopologyTracker tracker_;
  std::vector<EdgeRecord> records_;
  int materialised_ = -1;                    // record whose chain the tracker holds, -1 none
  std::vector<TopologyCounts> base_counts_;  // per object, at materialised_
  engine::DisplacedVoxels displaced_;
  std::vector<std::vector<std::uint32_t>> buckets_;  // per-object scratch
  long extensions_ = 0, rejected_ = 0;
};

/// A check of straight motions from the start configuration, for the lean payoff check of task
/// generation (learning::InsertionFilter): true when the motion from `start` to `end` hits no
/// rigid cell and punctures, cuts or hollows no object (PunctureChecker::check_path without the
/// recount), i.e. when a planner may take it. Holds its own checker on `cost`, which must outlive
/// the returned function; not thread-safe.
std::function<bool(const engine::Pose& start, const engine::Pose& end)> straight_motion_check(
    const engine::DeformationCost& cost);

}  // namespace sensei::planning
