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
  EXPECT_EQ(t.holes, 0);
  EXPECT_EQ(t.voids, 0);
  EXPECT_EQ(t.euler, 1);  // a ball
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
  EXPECT_EQ(t.euler, 2);  // a hollow ball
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

// Cells meeting only along an edge or at a corner do not touch (6-connected material), and the
// complement passes between them (26-connected): no spurious holes or voids.
TEST(Topology, EdgeAndCornerContactsMakeNoHole) {
  Block b({4, 4, 4});
  // Five cells that all share the lattice point (1, 1, 1): a chain of face contacts and no hole
  // (a surface-genus formula reports one).
  for (const auto& p :
       {Eigen::Vector3i(0, 0, 0), Eigen::Vector3i(0, 1, 0), Eigen::Vector3i(1, 0, 1),
        Eigen::Vector3i(0, 1, 1), Eigen::Vector3i(1, 1, 1)}) {
    b.fill(p, p, 1);
  }
  auto t = b.count();
  EXPECT_EQ(t.components, 1);
  EXPECT_EQ(t.holes, 0);
  EXPECT_EQ(t.voids, 0);
  // Two cubes meeting at a corner only: two components, no hole.
  Block c({4, 4, 4});
  c.fill({0, 0, 0}, {0, 0, 0}, 1);
  c.fill({1, 1, 1}, {1, 1, 1}, 1);
  t = c.count();
  EXPECT_EQ(t.components, 2);
  EXPECT_EQ(t.holes, 0);
  // A ring of 8 cells around an empty centre in a plane has one hole; the same ring closed only
  // through corner contacts (a diamond) is 4 components and no hole.
  Block ring({5, 5, 3});
  ring.fill({1, 1, 1}, {3, 3, 1}, 1);
  ring.fill({2, 2, 1}, {2, 2, 1}, 0);
  EXPECT_EQ(ring.count().holes, 1);
  Block diamond({5, 5, 3});
  for (const auto& p : {Eigen::Vector3i(2, 1, 1), Eigen::Vector3i(3, 2, 1),
                        Eigen::Vector3i(2, 3, 1), Eigen::Vector3i(1, 2, 1)}) {
    diamond.fill(p, p, 1);
  }
  t = diamond.count();
  EXPECT_EQ(t.components, 4);
  EXPECT_EQ(t.holes, 0);
  // A hollow whose only opening is a corner contact encloses nothing: the 26-connected
  // complement leaks through the corner.
  Block shell({5, 5, 5});
  shell.fill({1, 1, 1}, {3, 3, 3}, 1);
  shell.fill({2, 2, 2}, {2, 2, 2}, 0);
  EXPECT_EQ(shell.count().voids, 1);
  shell.fill({1, 1, 1}, {1, 1, 1}, 0);  // the corner cell diagonal to the hollow
  t = shell.count();
  EXPECT_EQ(t.voids, 0);
  EXPECT_EQ(t.holes, 0);
  EXPECT_EQ(t.components, 1);
}

// The counts cell by cell, as the seed's definitions read (flood fills, no runs): the reference
// the run-based count_topology() must match.
TopologyCounts reference_count(const Eigen::Vector3i& dims, const std::vector<std::uint8_t>& occ) {
  const int nx = dims.x(), ny = dims.y(), nz = dims.z();
  auto inside = [&](int x, int y, int z) {
    return x >= 0 && y >= 0 && z >= 0 && x < nx && y < ny && z < nz;
  };
  auto at = [&](int x, int y, int z) {
    return inside(x, y, z) && occ[x + nx * (y + ny * static_cast<std::size_t>(z))] != 0;
  };
  TopologyCounts out;
  for (int z = 0; z < nz; ++z)
    for (int y = 0; y < ny; ++y)
      for (int x = 0; x < nx; ++x) {
        if (!at(x, y, z)) continue;
        const bool px = at(x + 1, y, z), py = at(x, y + 1, z), pz = at(x, y, z + 1);
        out.euler += 1 - px - py - pz;
        out.euler += (px && py && at(x + 1, y + 1, z)) + (px && pz && at(x + 1, y, z + 1)) +
                     (py && pz && at(x, y + 1, z + 1));
        out.euler -= px && py && pz && at(x + 1, y + 1, z) && at(x + 1, y, z + 1) &&
                     at(x, y + 1, z + 1) && at(x + 1, y + 1, z + 1);
      }
  // Flood fills: the object's 6-components, then the complement's 26-components from a padded
  // border (the outside), the rest of the complement's components being voids.
  std::vector<int> seen(occ.size(), 0);
  auto flood = [&](int x0, int y0, int z0, bool object) {
    std::vector<Eigen::Vector3i> stack{{x0, y0, z0}};
    seen[x0 + nx * (y0 + ny * static_cast<std::size_t>(z0))] = 1;
    bool reaches_outside = false;
    while (!stack.empty()) {
      const Eigen::Vector3i c = stack.back();
      stack.pop_back();
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            if (object && std::abs(dx) + std::abs(dy) + std::abs(dz) != 1) continue;
            const int x = c.x() + dx, y = c.y() + dy, z = c.z() + dz;
            if (!inside(x, y, z)) {
              reaches_outside = true;
              continue;
            }
            const std::size_t i = x + nx * (y + ny * static_cast<std::size_t>(z));
            if (seen[i] || (occ[i] != 0) != object) continue;
            seen[i] = 1;
            stack.push_back({x, y, z});
          }
    }
    return reaches_outside;
  };
  for (int z = 0; z < nz; ++z)
    for (int y = 0; y < ny; ++y)
      for (int x = 0; x < nx; ++x) {
        const std::size_t i = x + nx * (y + ny * static_cast<std::size_t>(z));
        if (seen[i]) continue;
        if (occ[i] != 0) {
          flood(x, y, z, true);
          ++out.components;
        } else if (!flood(x, y, z, false)) {
          ++out.voids;
        }
      }
  out.holes = static_cast<int>(out.components + out.voids - out.euler);
  return out;
}

// Random grids of several shapes and densities, with shells, tunnels, cavities and edge contacts
// among them: every count equals the cell-by-cell reference's.
TEST(Topology, RunBasedCountsEqualTheCellByCellReference) {
  std::mt19937 rng(11);
  const Eigen::Vector3i shapes[] = {{1, 1, 1}, {7, 1, 1},   {1, 6, 5},  {5, 5, 5},
                                    {9, 4, 6}, {12, 12, 3}, {3, 11, 10}};
  int with_voids = 0, with_holes = 0;
  for (const Eigen::Vector3i& dims : shapes) {
    for (int density = 1; density <= 9; ++density) {
      for (int trial = 0; trial < 12; ++trial) {
        std::vector<std::uint8_t> occ(static_cast<std::size_t>(dims.prod()));
        for (auto& v : occ) v = static_cast<int>(rng() % 10) < density ? 1 : 0;
        const TopologyCounts want = reference_count(dims, occ), got = count_topology(dims, occ);
        ASSERT_EQ(got.euler, want.euler) << dims.transpose() << " density " << density;
        ASSERT_EQ(got.components, want.components) << dims.transpose() << " density " << density;
        ASSERT_EQ(got.voids, want.voids) << dims.transpose() << " density " << density;
        ASSERT_EQ(got.holes, want.holes) << dims.transpose() << " density " << density;
        with_voids += want.voids > 0;
        with_holes += want.holes > 0;
      }
    }
  }
  EXPECT_GT(with_voids, 20);  // the grids exercise every count
  EXPECT_GT(with_holes, 20);
}

// Removing one cell changes chi by what euler_change_on_removal says, on random 3^3 patterns.
TEST(Topology, EulerChangeOnRemovalMatchesTheRecount) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 500; ++trial) {
    Block b({5, 5, 5});
    bool around[3][3][3];
    for (int z = 0; z < 3; ++z)
      for (int y = 0; y < 3; ++y)
        for (int x = 0; x < 3; ++x) {
          around[z][y][x] = (x == 1 && y == 1 && z == 1) || rng() % 2 == 0;
          b.fill({x + 1, y + 1, z + 1}, {x + 1, y + 1, z + 1}, around[z][y][x]);
        }
    const long before = b.count().euler;
    b.fill({2, 2, 2}, {2, 2, 2}, 0);
    ASSERT_EQ(b.count().euler - before, euler_change_on_removal(around)) << trial;
  }
}

}  // namespace
}  // namespace sensei::planning
