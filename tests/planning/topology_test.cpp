#include <gtest/gtest.h>

#include <random>

#include "sensei/planning/topology.hpp"

namespace sensei::planning {
namespace {

struct Block {
  explicit Block(Eigen::Vector3i d) : dims(d), cells(d.prod(), 0) {}
  void fill(Eigen::Vector3i lo, Eigen::Vector3i hi, std::uint8_t v) {  // inclusive
    for (int z = lo.z(); z <= hi.z(); ++z)
      for (int y = lo.y(); y <= hi.y(); ++y)
        for (int x = lo.x(); x <= hi.x(); ++x) cells[x + dims.x() * (y + dims.y() * z)] = v;
  }
  TopologyCounts count() const { return count_topology(dims, cells); }
  Eigen::Vector3i dims;
  std::vector<std::uint8_t> cells;
};

TEST(Topology, SolidBoxHasNoHolesNoVoidsOneComponent) {
  Block b({10, 10, 10});
  b.fill({2, 2, 2}, {7, 6, 5}, 1);
  const auto t = b.count();
  EXPECT_EQ(t.components, 1);
  EXPECT_EQ(t.surfaces, 1);
  EXPECT_EQ(t.holes, 0);
  EXPECT_EQ(t.voids, 0);
  EXPECT_EQ(t.m3, 8);  // the 8 corners
}

TEST(Topology, BoxTouchingTheGridBorderIsStillClosed) {
  Block b({4, 4, 4});
  b.fill({0, 0, 0}, {3, 3, 3}, 1);
  EXPECT_EQ(b.count().holes, 0);
}

TEST(Topology, DrilledThroughHasOneHoleTwoTunnelsTwo) {
  Block b({12, 12, 12});
  b.fill({2, 2, 2}, {9, 9, 9}, 1);
  b.fill({5, 5, 0}, {5, 5, 11}, 0);  // one tunnel along z
  auto t = b.count();
  EXPECT_EQ(t.holes, 1);
  EXPECT_EQ(t.components, 1);
  EXPECT_EQ(t.voids, 0);
  b.fill({0, 3, 7}, {11, 3, 7}, 0);  // a second, separate tunnel along x
  t = b.count();
  EXPECT_EQ(t.holes, 2);
  EXPECT_EQ(t.voids, 0);
}

TEST(Topology, BlindBoreIsNotAHole) {
  Block b({12, 12, 12});
  b.fill({2, 2, 2}, {9, 9, 9}, 1);
  b.fill({5, 5, 0}, {6, 6, 6}, 0);  // drilled from below, stops inside
  const auto t = b.count();
  EXPECT_EQ(t.holes, 0);
  EXPECT_EQ(t.voids, 0);
}

TEST(Topology, EnclosedCavityIsAVoid) {
  Block b({12, 12, 12});
  b.fill({2, 2, 2}, {9, 9, 9}, 1);
  b.fill({5, 5, 5}, {6, 6, 6}, 0);
  const auto t = b.count();
  EXPECT_EQ(t.voids, 1);
  EXPECT_EQ(t.holes, 0);
  EXPECT_EQ(t.surfaces, 2);
}

TEST(Topology, SplitInTwoIsTwoComponents) {
  Block b({12, 12, 12});
  b.fill({2, 2, 2}, {9, 9, 9}, 1);
  b.fill({0, 0, 5}, {11, 11, 5}, 0);  // a cut right through
  const auto t = b.count();
  EXPECT_EQ(t.components, 2);
  EXPECT_EQ(t.holes, 0);
  EXPECT_EQ(t.voids, 0);
}

TEST(Topology, TorusHasOneHole) {
  Block b({9, 9, 3});
  b.fill({1, 1, 1}, {7, 7, 1}, 1);
  b.fill({3, 3, 1}, {5, 5, 1}, 0);
  EXPECT_EQ(b.count().holes, 1);
}

}  // namespace
}  // namespace sensei::planning
