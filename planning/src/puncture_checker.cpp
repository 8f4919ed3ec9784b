#include "sensei/planning/puncture_checker.hpp"

#include <stdexcept>
#include <utility>

namespace sensei::planning {

const char* to_string(TopologyFailure failure) {
  switch (failure) {
    case TopologyFailure::kNone:
      return "none";
    case TopologyFailure::kRigid:
      return "rigid";
    case TopologyFailure::kPuncture:
      return "puncture";
    case TopologyFailure::kCut:
      return "cut";
    case TopologyFailure::kVoid:
      return "void";
  }
  return "?";
}

PunctureChecker::PunctureChecker(const engine::DeformationCost& cost)
    : PunctureChecker(cost, std::make_shared<const TopologyBaseline>(
                                cost.model().grid().dims(), cost.model().owners().values().data(),
                                static_cast<int>(cost.model().object_count()))) {}

PunctureChecker::PunctureChecker(const engine::DeformationCost& cost,
                                 std::shared_ptr<const TopologyBaseline> baseline)
    : cost_(cost),
      tracker_(std::move(baseline)),
      displaced_(cost.model().grid()),
      buckets_(cost.model().object_count()) {
  if (tracker_.baseline()->labels() != cost.model().owners().values().data() ||
      tracker_.object_count() != static_cast<int>(cost.model().object_count())) {
    throw std::invalid_argument("PunctureChecker: the topology baseline is of another model");
  }
}

int PunctureChecker::reset(const engine::Pose& start) {
  records_.clear();
  tracker_.reset();
  base_counts_.clear();
  for (int o = 0; o < tracker_.object_count(); ++o) base_counts_.push_back(tracker_.original(o));
  displaced_.clear();
  cost_.displace(start, displaced_);
  EdgeRecord root;
  root.end = start;
  Extension ignored;
  apply(displaced_.cells(), base_counts_, &root.counts, &root.cells, ignored);
  records_.push_back(std::move(root));
  materialised_ = 0;  // the tracker holds the root's removed set and base_counts_ its counts
  return 0;
}

void PunctureChecker::materialise(int r) {
  tracker_.reset();
  base_counts_.clear();
  for (int o = 0; o < tracker_.object_count(); ++o) base_counts_.push_back(tracker_.original(o));
  std::vector<char> seen(base_counts_.size(), 0);
  for (int k = r; k >= 0; k = records_[k].parent) {
    const EdgeRecord& rec = records_[k];
    for (std::uint32_t c : rec.cells) tracker_.mark_removed(c);
    // The latest counts of an object are those of the deepest record that changed it.
    for (const auto& [o, counts] : rec.counts) {
      if (seen[o]) continue;
      seen[o] = 1;
      base_counts_[o] = counts;
    }
  }
  materialised_ = r;
}

bool PunctureChecker::apply(const std::vector<std::uint32_t>& swept,
                            std::vector<TopologyCounts>& counts,
                            std::vector<std::pair<std::int32_t, TopologyCounts>>* changed,
                            std::vector<std::uint32_t>* removed, Extension& out) {
  const std::uint8_t* owners = cost_.model().owners().values().data();
  const int n = tracker_.object_count();
  for (auto& b : buckets_) b.clear();
  for (std::uint32_t c : swept) {
    const int o = owners[c] - 1;
    if (o < 0 || o >= n || tracker_.removed(c)) continue;
    buckets_[o].push_back(c);
  }
  for (int o = 0; o < n; ++o) {
    if (buckets_[o].empty()) continue;
    // Edge checks and path checks stop at the first violation, so a proven cut need not be
    // counted exactly.
    const TopologyCounts after = tracker_.remove(o, buckets_[o], counts[o], changed != nullptr);
    if (topology_violated(counts[o], after) && out.failure == TopologyFailure::kNone) {
      out.object = o;
      out.failure = after.components > counts[o].components ? TopologyFailure::kCut
                    : after.voids > counts[o].voids         ? TopologyFailure::kVoid
                                                            : TopologyFailure::kPuncture;
      if (changed != nullptr) return false;  // an edge check stops at the first violation
    }
    counts[o] = after;
    if (changed != nullptr) changed->emplace_back(o, after);
    if (removed != nullptr) removed->insert(removed->end(), buckets_[o].begin(), buckets_[o].end());
  }
  return out.failure == TopologyFailure::kNone;
}

Extension PunctureChecker::extend(int parent, const engine::Pose& a, const engine::Pose& b) {
  ++extensions_;
  Extension out;
  if (parent != materialised_) materialise(parent);
  displaced_.clear();
  const engine::CostEvaluation swept = cost_.motion(a, b, displaced_);
  if (!swept.valid) {
    out.failure = TopologyFailure::kRigid;
    out.object = swept.rigid_obstacle;
    ++rejected_;
    return out;
  }
  --extensions_;
  return extend(parent, b, displaced_.cells());
}

Extension PunctureChecker::extend(int parent, const engine::Pose& b,
                                  const std::vector<std::uint32_t>& swept) {
  ++extensions_;
  Extension out;
  if (parent != materialised_) materialise(parent);
  std::vector<TopologyCounts> counts = base_counts_;
  EdgeRecord rec;
  rec.parent = parent;
  rec.end = b;
  const bool ok = apply(swept, counts, &rec.counts, &rec.cells, out);
  // Back to the parent's removed set: undo every cell this edge marked.
  for (const auto& bucket : buckets_) {
    for (std::uint32_t c : bucket) tracker_.unmark_removed(c);
  }
  if (!ok) {
    ++rejected_;
    return out;
  }
  rec.cells.shrink_to_fit();
  rec.counts.shrink_to_fit();
  out.record = static_cast<int>(records_.size());
  records_.push_back(std::move(rec));
  return out;
}

PathCheck PunctureChecker::check_path(const std::vector<engine::Pose>& poses,
                                      bool verify_from_scratch) {
  PathCheck out;
  materialised_ = -1;
  tracker_.reset();
  for (int o = 0; o < tracker_.object_count(); ++o) out.counts.push_back(tracker_.original(o));
  if (poses.empty()) return out;
  std::vector<char> touched(out.counts.size(), 0);
  std::vector<std::pair<std::int32_t, TopologyCounts>> changed;
  Extension ignored;
  displaced_.clear();
  cost_.displace(poses.front(), displaced_);
  apply(displaced_.cells(), out.counts, &changed, nullptr, ignored);  // the start is the base
  for (std::size_t k = 1; k < poses.size() && out.failure == TopologyFailure::kNone; ++k) {
    displaced_.clear();
    const engine::CostEvaluation swept = cost_.motion(poses[k - 1], poses[k], displaced_);
    Extension e;
    if (!swept.valid) {
      e.failure = TopologyFailure::kRigid;
      e.object = swept.rigid_obstacle;
    } else {
      apply(displaced_.cells(), out.counts, &changed, nullptr, e);
    }
    if (!e.valid()) {
      out.failure = e.failure;
      out.object = e.object;
      out.segment = static_cast<int>(k - 1);
    }
  }
  for (const auto& [o, c] : changed) touched[o] = 1;
  if (verify_from_scratch) {
    for (int o = 0; o < tracker_.object_count(); ++o) {
      if (!touched[o]) continue;
      const TopologyCounts s = tracker_.recount(o);
      const TopologyCounts& c = out.counts[o];
      if (s.components != c.components || s.euler != c.euler || s.voids != c.voids ||
          s.holes != c.holes) {
        out.matches_from_scratch = false;
      }
    }
  }
  return out;
}

std::vector<engine::Pose> PunctureChecker::chain_poses(int r) const {
  std::vector<engine::Pose> out;
  for (int k = r; k >= 0; k = records_[k].parent) out.push_back(records_[k].end);
  return {out.rbegin(), out.rend()};
}

std::size_t PunctureChecker::record_bytes() const {
  std::size_t bytes = records_.capacity() * sizeof(EdgeRecord);
  for (const EdgeRecord& r : records_) {
    bytes += r.cells.capacity() * sizeof(std::uint32_t) +
             r.counts.capacity() * sizeof(std::pair<std::int32_t, TopologyCounts>);
  }
  return bytes;
}

std::function<bool(const engine::Pose& start, const engine::Pose& end)> straight_motion_check(
    const engine::DeformationCost& cost) {
  auto checker = std::make_shared<PunctureChecker>(cost);
  return [checker](const engine::Pose& start, const engine::Pose& end) {
    return checker->check_path({start, end}, false).valid();
  };
}

}  // namespace sensei::planning
