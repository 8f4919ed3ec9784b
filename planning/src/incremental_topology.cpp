#include "sensei/planning/incremental_topology.hpp"

#include <algorithm>
#include <cassert>
#include <memory>
#include <utility>

namespace sensei::planning {
namespace {

constexpr int kNeighbours[6][3] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                   {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};

// b1 = b0 + b2 - chi (topology.hpp).
void finish_counts(TopologyCounts& t) {
  t.holes = static_cast<int>(t.components + t.voids - t.euler);
}

// The 26 neighbour offsets (the complement is 26-connected).
struct Offsets26 {
  int d[26][3];
  Offsets26() {
    int k = 0;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          if (dx == 0 && dy == 0 && dz == 0) continue;
          d[k][0] = dx;
          d[k][1] = dy;
          d[k][2] = dz;
          ++k;
        }
  }
};
const Offsets26 kNeighbours26;

}  // namespace

TopologyBaseline::TopologyBaseline(const Eigen::Vector3i& dims, const std::uint8_t* labels,
                                   int object_count)
    : dims_(dims), labels_(labels) {
  boxes_.assign(object_count,
                Box{Eigen::Vector3i::Constant(1 << 30), Eigen::Vector3i::Constant(-(1 << 30))});
  for (int z = 0; z < dims.z(); ++z) {
    for (int y = 0; y < dims.y(); ++y) {
      const std::size_t row =
          static_cast<std::size_t>(dims.x()) * (y + static_cast<std::size_t>(dims.y()) * z);
      for (int x = 0; x < dims.x(); ++x) {
        const int label = labels[row + x];
        if (label == 0 || label > object_count) continue;
        Box& b = boxes_[label - 1];
        b.min = b.min.cwiseMin(Eigen::Vector3i(x, y, z));
        b.max = b.max.cwiseMax(Eigen::Vector3i(x, y, z));
      }
    }
  }
  for (Box& b : boxes_) {
    if ((b.min.array() > b.max.array()).any()) {
      b.min = b.max = Eigen::Vector3i::Zero();  // empty object: a 3^3 box of background
    }
    b.min -= Eigen::Vector3i::Ones();
    b.max += Eigen::Vector3i::Ones();
  }
  original_.resize(object_count);
  for (int o = 0; o < object_count; ++o) {
    const Box& b = boxes_[o];
    const Eigen::Vector3i ext = b.max - b.min + Eigen::Vector3i::Ones();
    std::vector<std::uint8_t> occupancy(static_cast<std::size_t>(ext.prod()), 0);
    std::size_t i = 0;
    for (int z = b.min.z(); z <= b.max.z(); ++z)
      for (int y = b.min.y(); y <= b.max.y(); ++y)
        for (int x = b.min.x(); x <= b.max.x(); ++x, ++i) {
          const bool in_grid =
              x >= 0 && y >= 0 && z >= 0 && x < dims.x() && y < dims.y() && z < dims.z();
          occupancy[i] =
              in_grid && labels[static_cast<std::size_t>(x) +
                                static_cast<std::size_t>(dims.x()) *
                                    (y + static_cast<std::size_t>(dims.y()) * z)] == o + 1;
        }
    original_[o] = count_topology(ext, occupancy);
  }
}

TopologyTracker::TopologyTracker(const Eigen::Vector3i& dims, const std::uint8_t* labels,
                                 int object_count)
    : TopologyTracker(std::make_shared<const TopologyBaseline>(dims, labels, object_count)) {}

TopologyTracker::TopologyTracker(std::shared_ptr<const TopologyBaseline> baseline)
    : baseline_(std::move(baseline)), dims_(baseline_->dims()), labels_(baseline_->labels()) {
  const std::size_t n = static_cast<std::size_t>(dims_.prod());
  removed_ = CellSet(n);
  edge_ = CellSet(n);
  rim_ = CellSet(n);
  band_ = CellSet(n);
  cluster_ = CellSet(n);
  visited_ = CellSet(n);
  other_ = CellSet(n);
}

Eigen::Vector3i TopologyTracker::coordinates(std::size_t c) const {
  const std::size_t nx = dims_.x(), nxy = nx * dims_.y();
  return {static_cast<int>(c % nx), static_cast<int>((c / nx) % dims_.y()),
          static_cast<int>(c / nxy)};
}

long TopologyTracker::euler_change(int o, const Eigen::Vector3i& p) const {
  bool around[3][3][3];
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        around[dz + 1][dy + 1][dx + 1] = occupied_at(o, p.x() + dx, p.y() + dy, p.z() + dz);
      }
  return euler_change_on_removal(around);
}

TopologyCounts TopologyTracker::remove(int o, const std::vector<std::uint32_t>& cells,
                                       const TopologyCounts& base, bool stop_at_cut) {
  TopologyCounts out = base;
  // The cells actually removed now, in order; the Euler characteristic cell by cell.
  edge_.clear();
  std::vector<std::uint32_t> removed_now;
  removed_now.reserve(cells.size());
  for (std::uint32_t c : cells) {
    if (!occupied(o, c)) continue;
    out.euler += euler_change(o, coordinates(c));
    removed_.mark(c);
    edge_.mark(c);
    removed_now.push_back(c);
  }
  if (removed_now.empty()) return base;

  // Components: when the object was one piece, a bounded test per 26-connected cluster of the
  // removed cells (as if the clusters were removed one after another; a connection found with
  // all of them removed also holds with fewer removed), else an exact recount.
  bool one_piece = base.components == 1;
  int emptied = 0;
  if (one_piece) {
    const std::vector<std::vector<std::uint32_t>> clusters = clusters_of(removed_now);
    for (const auto& cluster : clusters) {
      bool empty = false;
      if (!local_components_unchanged(o, cluster, empty)) {
        if (stop_at_cut) {  // proven apart: at least two pieces; the rest is not needed
          out.components = base.components + 1;
          finish_counts(out);
          return out;
        }
        one_piece = false;
        break;
      }
      emptied += empty;
    }
    // A cluster with no material left beside it was the whole object.
    if (emptied > 0 && clusters.size() > 1) one_piece = false;
  }
  if (one_piece) {
    out.components = emptied > 0 ? 0 : 1;
  } else {
    ++global_components_;
    out.components = count_components(o);
  }
  // Voids: removed cells reaching old background through removed cells make none.
  if (base.voids == 0 && local_no_void(o, removed_now)) {
    out.voids = 0;
  } else {
    ++global_voids_;
    out.voids = count_voids(o);
  }
  finish_counts(out);
  return out;
}

// The removed cells (all in edge_) grouped into 26-connected clusters.
std::vector<std::vector<std::uint32_t>> TopologyTracker::clusters_of(
    const std::vector<std::uint32_t>& cells) {
  std::vector<std::vector<std::uint32_t>> clusters;
  cluster_.clear();
  for (std::uint32_t seed : cells) {
    if (!cluster_.mark(seed)) continue;
    std::vector<std::uint32_t> cluster{seed};
    for (std::size_t head = 0; head < cluster.size(); ++head) {
      const Eigen::Vector3i p = coordinates(cluster[head]);
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const int x = p.x() + dx, y = p.y() + dy, z = p.z() + dz;
            if (x < 0 || y < 0 || z < 0 || x >= dims_.x() || y >= dims_.y() || z >= dims_.z())
              continue;
            const std::size_t q = index(x, y, z);
            if (edge_.contains(q) && cluster_.mark(q))
              cluster.push_back(static_cast<std::uint32_t>(q));
          }
    }
    clusters.push_back(std::move(cluster));
  }
  return clusters;
}

// True when the material left 6-adjacent to the removed cells (the rim) is connected: first
// searched within the band of cells at most 2 away from them, then through any material until
// every rim cell is reached. Then a one-piece object stays one piece (any piece of it contains a
// rim cell). Sets `empty` when no rim is left (the object is gone).
bool TopologyTracker::local_components_unchanged(int o, const std::vector<std::uint32_t>& cells,
                                                 bool& empty) {
  rim_.clear();
  band_.clear();
  std::vector<std::uint32_t> rim;
  for (std::uint32_t c : cells) {
    const Eigen::Vector3i p = coordinates(c);
    for (const auto& d : kNeighbours) {
      const int x = p.x() + d[0], y = p.y() + d[1], z = p.z() + d[2];
      if (!occupied_at(o, x, y, z)) continue;
      const std::size_t q = index(x, y, z);
      if (rim_.mark(q)) rim.push_back(static_cast<std::uint32_t>(q));
    }
  }
  empty = rim.empty();
  if (empty) return true;
  for (std::uint32_t c : cells) {
    const Eigen::Vector3i p = coordinates(c);
    for (int dz = -2; dz <= 2; ++dz)
      for (int dy = -2; dy <= 2; ++dy)
        for (int dx = -2; dx <= 2; ++dx) {
          const int x = p.x() + dx, y = p.y() + dy, z = p.z() + dz;
          if (occupied_at(o, x, y, z)) band_.mark(index(x, y, z));
        }
  }
  // Breadth-first search from the first rim cell through band material; band_ bits are cleared
  // as cells are visited.
  std::vector<std::uint32_t> queue{rim[0]};
  band_.unmark(rim[0]);
  std::size_t reached = 0;
  for (std::size_t head = 0; head < queue.size() && reached < rim.size(); ++head) {
    const std::uint32_t c = queue[head];
    if (rim_.contains(c)) ++reached;
    const Eigen::Vector3i p = coordinates(c);
    for (const auto& d : kNeighbours) {
      const int x = p.x() + d[0], y = p.y() + d[1], z = p.z() + d[2];
      if (x < 0 || y < 0 || z < 0 || x >= dims_.x() || y >= dims_.y() || z >= dims_.z()) continue;
      const std::size_t q = index(x, y, z);
      if (!band_.contains(q)) continue;
      band_.unmark(q);
      queue.push_back(static_cast<std::uint32_t>(q));
    }
  }
  if (reached == rim.size()) return true;
  ++wide_component_searches_;
  return rim_connected(o, rim, queue, reached);
}

// The rim's connection beyond the band: `queue` holds the material the band search reached from
// rim[0], `reached` the rim cells among it. The region grown from there (A) and one grown from a
// rim cell it has not reached (B) take turns, one cell each, until they meet (B joins A) or one
// runs out (the object fell apart). So a connection costs about the area between the two and a
// cut about the smaller piece, not the whole object.
bool TopologyTracker::rim_connected(int o, const std::vector<std::uint32_t>& rim,
                                    std::vector<std::uint32_t>& queue, std::size_t reached) {
  visited_.clear();
  for (std::uint32_t c : queue) visited_.mark(c);
  std::vector<std::uint32_t> other;
  std::size_t head_a = 0;  // the band search expanded its cells within the band only: again
  auto grow = [&](std::vector<std::uint32_t>& region, std::size_t& head, CellSet& own,
                  const CellSet& theirs, bool is_a) {
    const Eigen::Vector3i p = coordinates(region[head++]);
    bool met = false;
    for (const auto& d : kNeighbours) {
      const int x = p.x() + d[0], y = p.y() + d[1], z = p.z() + d[2];
      if (!occupied_at(o, x, y, z)) continue;
      const std::size_t q = index(x, y, z);
      if (theirs.contains(q)) met = true;
      if (!own.mark(q)) continue;
      if (is_a && rim_.contains(q)) ++reached;
      region.push_back(static_cast<std::uint32_t>(q));
    }
    return met;
  };
  while (reached < rim.size()) {
    std::uint32_t start = 0;
    for (std::uint32_t r : rim) {
      if (!visited_.contains(r)) {
        start = r;
        break;
      }
    }
    other.assign(1, start);
    other_.clear();
    other_.mark(start);
    std::size_t head_b = 0;
    bool met = false;
    while (!met) {
      if (head_a == queue.size() || head_b == other.size()) {
        return false;  // one side is a whole piece the other never reached
      }
      met = grow(queue, head_a, visited_, other_, true);
      if (!met) met = grow(other, head_b, other_, visited_, false);
    }
    for (std::uint32_t c : other) {  // B is connected to A: it becomes part of A
      if (!visited_.mark(c)) continue;
      if (rim_.contains(c)) ++reached;
      queue.push_back(c);
    }
  }
  return true;
}
// True when every cell removed now reaches, through cells removed now (26-adjacent, like all of
// the complement), a cell that was background
// before (not the object's, removed earlier, or outside the grid). With no void before, that
// background all reaches the outside, so no void is made; a removed cell that does not reach it
// lies in a new enclosed cavity.
bool TopologyTracker::local_no_void(int o, const std::vector<std::uint32_t>& cells) {
  auto old_background = [&](int x, int y, int z) {
    if (x < 0 || y < 0 || z < 0 || x >= dims_.x() || y >= dims_.y() || z >= dims_.z()) return true;
    const std::size_t q = index(x, y, z);
    return labels_[q] != o + 1 || (removed_.contains(q) && !edge_.contains(q));
  };
  // rim_ is reused as the "reached" set here.
  rim_.clear();
  std::vector<std::uint32_t> queue;
  for (std::uint32_t c : cells) {
    const Eigen::Vector3i p = coordinates(c);
    for (const auto& d : kNeighbours26.d) {
      if (old_background(p.x() + d[0], p.y() + d[1], p.z() + d[2])) {
        if (rim_.mark(c)) queue.push_back(c);
        break;
      }
    }
  }
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const Eigen::Vector3i p = coordinates(queue[head]);
    for (const auto& d : kNeighbours26.d) {
      const int x = p.x() + d[0], y = p.y() + d[1], z = p.z() + d[2];
      if (x < 0 || y < 0 || z < 0 || x >= dims_.x() || y >= dims_.y() || z >= dims_.z()) continue;
      const std::size_t q = index(x, y, z);
      if (edge_.contains(q) && rim_.mark(q)) queue.push_back(static_cast<std::uint32_t>(q));
    }
  }
  return queue.size() == cells.size();
}

int TopologyTracker::count_components(int o) const {
  const Box& b = baseline_->box(o);
  const Eigen::Vector3i ext = b.max - b.min + Eigen::Vector3i::Ones();
  std::vector<std::uint8_t> seen(static_cast<std::size_t>(ext.prod()), 0);
  auto local = [&](int x, int y, int z) {
    return (x - b.min.x()) +
           static_cast<std::size_t>(ext.x()) *
               ((y - b.min.y()) + static_cast<std::size_t>(ext.y()) * (z - b.min.z()));
  };
  int components = 0;
  std::vector<Eigen::Vector3i> stack;
  for (int z = b.min.z(); z <= b.max.z(); ++z)
    for (int y = b.min.y(); y <= b.max.y(); ++y)
      for (int x = b.min.x(); x <= b.max.x(); ++x) {
        if (seen[local(x, y, z)] || !occupied_at(o, x, y, z)) continue;
        ++components;
        seen[local(x, y, z)] = 1;
        stack.assign(1, Eigen::Vector3i(x, y, z));
        while (!stack.empty()) {
          const Eigen::Vector3i p = stack.back();
          stack.pop_back();
          for (const auto& d : kNeighbours) {
            const Eigen::Vector3i q(p.x() + d[0], p.y() + d[1], p.z() + d[2]);
            if (!occupied_at(o, q.x(), q.y(), q.z()) || seen[local(q.x(), q.y(), q.z())]) continue;
            seen[local(q.x(), q.y(), q.z())] = 1;
            stack.push_back(q);
          }
        }
      }
  return components;
}

// Enclosed 26-connected components of the complement inside the object's box: the box border is
// all background and reaches the outside.
int TopologyTracker::count_voids(int o) const {
  const Box& b = baseline_->box(o);
  const Eigen::Vector3i ext = b.max - b.min + Eigen::Vector3i::Ones();
  std::vector<std::uint8_t> seen(static_cast<std::size_t>(ext.prod()), 0);
  auto local = [&](const Eigen::Vector3i& p) {
    const Eigen::Vector3i l = p - b.min;
    return l.x() +
           static_cast<std::size_t>(ext.x()) * (l.y() + static_cast<std::size_t>(ext.y()) * l.z());
  };
  auto inside = [&](const Eigen::Vector3i& p) {
    return (p.array() >= b.min.array()).all() && (p.array() <= b.max.array()).all();
  };
  std::vector<Eigen::Vector3i> stack;
  auto flood = [&](const Eigen::Vector3i& start) {
    seen[local(start)] = 1;
    stack.assign(1, start);
    while (!stack.empty()) {
      const Eigen::Vector3i p = stack.back();
      stack.pop_back();
      for (const auto& d : kNeighbours26.d) {
        const Eigen::Vector3i q(p.x() + d[0], p.y() + d[1], p.z() + d[2]);
        if (!inside(q) || seen[local(q)] || occupied_at(o, q.x(), q.y(), q.z())) continue;
        seen[local(q)] = 1;
        stack.push_back(q);
      }
    }
  };
  flood(b.min);  // a corner of the box: background by construction, connected to the whole border
  int voids = 0;
  for (int z = b.min.z(); z <= b.max.z(); ++z)
    for (int y = b.min.y(); y <= b.max.y(); ++y)
      for (int x = b.min.x(); x <= b.max.x(); ++x) {
        const Eigen::Vector3i p(x, y, z);
        if (seen[local(p)] || occupied_at(o, x, y, z)) continue;
        ++voids;
        flood(p);
      }
  return voids;
}

TopologyCounts TopologyTracker::recount(int o) const {
  const Box& b = baseline_->box(o);
  const Eigen::Vector3i ext = b.max - b.min + Eigen::Vector3i::Ones();
  std::vector<std::uint8_t> occupancy(static_cast<std::size_t>(ext.prod()), 0);
  std::size_t i = 0;
  for (int z = b.min.z(); z <= b.max.z(); ++z)
    for (int y = b.min.y(); y <= b.max.y(); ++y)
      for (int x = b.min.x(); x <= b.max.x(); ++x, ++i) occupancy[i] = occupied_at(o, x, y, z);
  return count_topology(ext, occupancy);
}

}  // namespace sensei::planning
