#include "sensei/planning/incremental_topology.hpp"

#include <gtest/gtest.h>

#include <random>

namespace sensei::planning {
namespace {

struct Labels {
  explicit Labels(Eigen::Vector3i d) : dims(d), cells(d.prod(), 0) {}
  std::uint32_t at(int x, int y, int z) const {
    return static_cast<std::uint32_t>(x + dims.x() * (y + dims.y() * z));
  }
  void fill(Eigen::Vector3i lo, Eigen::Vector3i hi, std::uint8_t v) {  // inclusive
    for (int z = lo.z(); z <= hi.z(); ++z)
      for (int y = lo.y(); y <= hi.y(); ++y)
        for (int x = lo.x(); x <= hi.x(); ++x) cells[at(x, y, z)] = v;
  }
  std::vector<std::uint32_t> box(Eigen::Vector3i lo, Eigen::Vector3i hi) const {
    std::vector<std::uint32_t> out;
    for (int z = lo.z(); z <= hi.z(); ++z)
      for (int y = lo.y(); y <= hi.y(); ++y)
        for (int x = lo.x(); x <= hi.x(); ++x) out.push_back(at(x, y, z));
    return out;
  }
  Eigen::Vector3i dims;
  std::vector<std::uint8_t> cells;
};

// The occupancy of object o in the tracker's current state, for count_topology.
std::vector<std::uint8_t> current(const TopologyTracker& t, const Labels& l, int o) {
  std::vector<std::uint8_t> occ(l.cells.size());
  for (std::size_t c = 0; c < occ.size(); ++c) occ[c] = t.occupied(o, c);
  return occ;
}

TEST(IncrementalTopology, OriginalCountsMatchFromScratch) {
  Labels l({12, 12, 12});
  l.fill({2, 2, 2}, {9, 9, 9}, 1);
  l.fill({5, 5, 5}, {6, 6, 6}, 0);  // a cavity
  TopologyTracker t(l.dims, l.cells.data(), 1);
  const TopologyCounts scratch = count_topology(l.dims, l.cells);
  EXPECT_EQ(t.original(0).components, 1);
  EXPECT_EQ(t.original(0).voids, 1);
  EXPECT_EQ(t.original(0).holes, 0);
  EXPECT_EQ(t.original(0).voids, scratch.voids);
  EXPECT_EQ(t.original(0).euler, scratch.euler);
}

TEST(IncrementalTopology, DrillingOneThenTwoTunnelsAddsHoles) {
  Labels l({12, 12, 12});
  l.fill({2, 2, 2}, {9, 9, 9}, 1);
  TopologyTracker t(l.dims, l.cells.data(), 1);
  TopologyCounts c = t.original(0);
  EXPECT_EQ(c.holes, 0);
  // Drill cell by cell along z; the hole appears only when the drill comes out.
  for (int z = 2; z <= 9; ++z) {
    const TopologyCounts next = t.remove(0, {l.at(5, 5, z)}, c);
    EXPECT_EQ(next.holes, z == 9 ? 1 : 0) << "z " << z;
    EXPECT_EQ(topology_violated(c, next), z == 9);
    c = next;
  }
  c = t.remove(0, l.box({2, 3, 7}, {9, 3, 7}), c);
  EXPECT_EQ(c.holes, 2);
  EXPECT_EQ(c.voids, 0);
  EXPECT_EQ(c.components, 1);
}

TEST(IncrementalTopology, BlindBoreAndGrooveAreNoHole) {
  Labels l({12, 12, 12});
  l.fill({2, 2, 2}, {9, 9, 9}, 1);
  TopologyTracker t(l.dims, l.cells.data(), 1);
  TopologyCounts c = t.remove(0, l.box({5, 5, 2}, {6, 6, 6}), t.original(0));
  EXPECT_FALSE(topology_violated(t.original(0), c));
  c = t.remove(0, l.box({2, 2, 4}, {9, 3, 5}), c);  // a groove along an edge, open on the side
  EXPECT_EQ(c.holes, 0);
  EXPECT_EQ(c.components, 1);
}

TEST(IncrementalTopology, EnclosedCavityIsAVoid) {
  Labels l({12, 12, 12});
  l.fill({2, 2, 2}, {9, 9, 9}, 1);
  TopologyTracker t(l.dims, l.cells.data(), 1);
  const TopologyCounts c = t.remove(0, l.box({5, 5, 5}, {6, 6, 6}), t.original(0));
  EXPECT_EQ(c.voids, 1);
  EXPECT_EQ(c.holes, 0);
  EXPECT_TRUE(topology_violated(t.original(0), c));
}

TEST(IncrementalTopology, SplitInTwoIsACut) {
  Labels l({12, 12, 12});
  l.fill({2, 2, 2}, {9, 9, 9}, 1);
  TopologyTracker t(l.dims, l.cells.data(), 1);
  const TopologyCounts c = t.remove(0, l.box({0, 0, 5}, {11, 11, 5}), t.original(0));
  EXPECT_EQ(c.components, 2);
  EXPECT_EQ(c.holes, 0);
  EXPECT_TRUE(topology_violated(t.original(0), c));
}

// Two slots through a plate, then the bridge between them: the material on the bridge's two
// sides meets only around the slots' far ends, beyond the 2-cell band, so the component test
// follows the material there (no recount). Then a sliver at the plate's corner is cut off: a cut
// the search proves without a recount, and exact counts still without stop_at_cut.
TEST(IncrementalTopology, ABridgeWhoseSidesMeetFarAwayIsNoCutAndASliverCutOffIs) {
  Labels l({40, 12, 6});
  l.fill({1, 1, 1}, {38, 10, 4}, 1);  // a plate 38 x 10 x 4
  TopologyTracker t(l.dims, l.cells.data(), 1);
  TopologyCounts c = t.remove(0, l.box({4, 5, 1}, {18, 6, 4}), t.original(0));
  c = t.remove(0, l.box({20, 5, 1}, {35, 6, 4}), c);
  EXPECT_EQ(c.holes, 2);
  EXPECT_EQ(t.wide_component_searches(), 0);
  c = t.remove(0, l.box({19, 5, 1}, {19, 6, 4}), c);  // the bridge: one long slot
  EXPECT_EQ(c.components, 1);
  EXPECT_EQ(c.holes, 1);
  EXPECT_EQ(t.wide_component_searches(), 1);
  EXPECT_EQ(t.global_component_counts(), 0);
  // A cut at x = 36 above the slot: still one piece (through x = 37..38 and below the slot).
  c = t.remove(0, l.box({36, 7, 1}, {36, 10, 4}), c);
  EXPECT_EQ(c.components, 1);
  EXPECT_EQ(c.holes, count_topology(l.dims, current(t, l, 0)).holes);
  // Open the slot to the plate's edge: the 2 x 4 x 4 corner above it falls off.
  const std::vector<std::uint32_t> open = l.box({36, 5, 1}, {38, 6, 4});
  TopologyTracker exact(l.dims, l.cells.data(), 1);
  for (std::uint32_t cell = 0; cell < l.cells.size(); ++cell) {
    if (t.removed(cell)) exact.mark_removed(cell);
  }
  const TopologyCounts cut = t.remove(0, open, c, /*stop_at_cut=*/true);
  EXPECT_EQ(cut.components, 2);
  EXPECT_TRUE(topology_violated(c, cut));
  EXPECT_EQ(t.global_component_counts(), 0);  // proven by the search, not recounted
  const TopologyCounts counted = exact.remove(0, open, c);
  EXPECT_EQ(counted.components, 2);
  const TopologyCounts scratch = count_topology(l.dims, current(exact, l, 0));
  EXPECT_EQ(counted.components, scratch.components);
  EXPECT_EQ(counted.holes, scratch.holes);
}

TEST(IncrementalTopology, ObjectsAreTrackedSeparately) {
  Labels l({16, 8, 8});
  l.fill({1, 1, 1}, {6, 6, 6}, 1);
  l.fill({8, 1, 1}, {13, 6, 6}, 2);
  TopologyTracker t(l.dims, l.cells.data(), 2);
  // A tunnel along x through both: cells of object 1 passed for object 0 are skipped.
  const auto tunnel = l.box({0, 3, 3}, {15, 3, 3});
  const TopologyCounts a = t.remove(0, tunnel, t.original(0));
  EXPECT_EQ(a.holes, 1);
  EXPECT_FALSE(t.removed(l.at(10, 3, 3)));
  const TopologyCounts b = t.remove(1, tunnel, t.original(1));
  EXPECT_EQ(b.holes, 1);
}

// The two states where the surface-genus formula went wrong: a false puncture at a corner
// contact, and a missed one when a diagonal contact's spurious hole vanished in the same call.
TEST(IncrementalTopology, CornerAndDiagonalContactsGiveNoFalseOrMissedPuncture) {
  Labels l({4, 4, 4});
  for (const auto& p :
       {Eigen::Vector3i(0, 0, 0), Eigen::Vector3i(0, 1, 0), Eigen::Vector3i(0, 0, 1),
        Eigen::Vector3i(1, 0, 1), Eigen::Vector3i(0, 1, 1), Eigen::Vector3i(1, 1, 1)}) {
    l.fill(p, p, 1);
  }
  TopologyTracker t(l.dims, l.cells.data(), 1);
  const TopologyCounts c = t.remove(0, {l.at(0, 0, 1)}, t.original(0));
  EXPECT_EQ(c.holes, 0);  // five cells sharing the point (1, 1, 1), no hole
  EXPECT_FALSE(topology_violated(t.original(0), c));

  Labels plate({6, 6, 1});
  plate.fill({0, 0, 0}, {3, 3, 0}, 1);
  plate.fill({4, 4, 0}, {4, 4, 0}, 1);  // touches the plate's corner cell (3, 3) diagonally
  TopologyTracker u(plate.dims, plate.cells.data(), 1);
  EXPECT_EQ(u.original(0).holes, 0);
  EXPECT_EQ(u.original(0).components, 2);
  const TopologyCounts d = u.remove(0, {plate.at(1, 1, 0), plate.at(3, 3, 0)}, u.original(0));
  EXPECT_EQ(d.holes, 1);  // (1, 1) opens a tunnel through the plate
  EXPECT_TRUE(topology_violated(u.original(0), d));
}

// Random removal sequences: the incremental counts equal the from-scratch counts after every
// step, on every state (many are not well-composed: edge and corner contacts).
TEST(IncrementalTopology, EqualsFromScratchOnRandomRemovalSequences) {
  std::mt19937 rng(12345);
  int compared_all = 0;
  for (int trial = 0; trial < 40; ++trial) {
    Labels l({12, 11, 10});
    l.fill({1, 1, 1}, {10, 9, 8}, 1);
    if (trial % 2 == 1) l.fill({4, 4, 4}, {5, 5, 5}, 0);  // start with a cavity half the time
    TopologyTracker t(l.dims, l.cells.data(), 1);
    TopologyTracker quick(l.dims, l.cells.data(), 1);  // the same removals with stop_at_cut
    TopologyCounts c = t.original(0);
    for (int step = 0; step < 25; ++step) {
      std::uniform_int_distribution<int> pos(0, 11), size(0, 2), kind(0, 2);
      const Eigen::Vector3i lo(pos(rng) % 12, pos(rng) % 11, pos(rng) % 10);
      std::vector<std::uint32_t> cells;
      if (kind(rng) == 0) {  // a probe-like line along a random axis
        const int axis = pos(rng) % 3;
        Eigen::Vector3i hi = lo;
        hi[axis] = std::min(l.dims[axis] - 1, lo[axis] + 2 + pos(rng) % 8);
        cells = l.box(lo, hi);
      } else {
        const Eigen::Vector3i hi = (lo + Eigen::Vector3i(size(rng), size(rng), size(rng)))
                                       .cwiseMin(l.dims - Eigen::Vector3i::Ones());
        cells = l.box(lo, hi);
      }
      const TopologyCounts base = c;
      const TopologyCounts q = quick.remove(0, cells, base, /*stop_at_cut=*/true);
      c = t.remove(0, cells, c);
      // Stopping at a cut never changes the verdict, and without a cut nothing else.
      ASSERT_EQ(topology_violated(base, q), topology_violated(base, c)) << trial << "/" << step;
      ASSERT_EQ(q.components > base.components, c.components > base.components);
      if (q.components <= base.components) {
        ASSERT_EQ(q.components, c.components);
        ASSERT_EQ(q.holes, c.holes);
        ASSERT_EQ(q.voids, c.voids);
      }
      const auto occ = current(t, l, 0);
      const TopologyCounts s = count_topology(l.dims, occ);
      ASSERT_EQ(c.euler, s.euler) << trial << "/" << step;
      ASSERT_EQ(c.components, s.components) << trial << "/" << step;
      ASSERT_EQ(c.voids, s.voids) << trial << "/" << step;
      ASSERT_EQ(c.holes, s.holes) << trial << "/" << step;
      ++compared_all;
      // The tracker's own recount agrees too.
      const TopologyCounts r = t.recount(0);
      ASSERT_EQ(r.components, c.components);
    }
  }
  EXPECT_EQ(compared_all, 40 * 25);
}

}  // namespace
}  // namespace sensei::planning
