#include "sensei/planning/topology.hpp"

#include <cassert>
#include <numeric>

namespace sensei::planning {
namespace {

// Union-find with path halving.
struct DisjointSets {
  explicit DisjointSets(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  std::size_t find(std::size_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(std::size_t a, std::size_t b) { parent[find(a)] = find(b); }
  std::vector<std::size_t> parent;
};

}  // namespace

long euler_change_on_removal(const bool (&around)[3][3][3]) {
  auto at = [&](int x, int y, int z) { return around[z + 1][y + 1][x + 1]; };
  long edges = 0, squares = 0, cubes = 0;
  edges = at(1, 0, 0) + at(-1, 0, 0) + at(0, 1, 0) + at(0, -1, 0) + at(0, 0, 1) + at(0, 0, -1);
  for (int a = -1; a <= 1; a += 2) {
    for (int b = -1; b <= 1; b += 2) {
      squares += at(a, 0, 0) && at(0, b, 0) && at(a, b, 0);  // xy plane
      squares += at(a, 0, 0) && at(0, 0, b) && at(a, 0, b);  // xz plane
      squares += at(0, a, 0) && at(0, 0, b) && at(0, a, b);  // yz plane
      for (int c = -1; c <= 1; c += 2) {
        cubes += at(a, 0, 0) && at(0, b, 0) && at(0, 0, c) && at(a, b, 0) && at(a, 0, c) &&
                 at(0, b, c) && at(a, b, c);
      }
    }
  }
  return -1 + edges - squares + cubes;
}

TopologyCounts count_topology(const Eigen::Vector3i& dims,
                              const std::vector<std::uint8_t>& occupied) {
  assert(occupied.size() == static_cast<std::size_t>(dims.prod()));
  const int nx = dims.x(), ny = dims.y(), nz = dims.z();
  const std::size_t n = occupied.size();
  auto index = [&](int x, int y, int z) {
    return x + static_cast<std::size_t>(nx) * (y + static_cast<std::size_t>(ny) * z);
  };
  auto cell = [&](int x, int y, int z) -> bool {
    if (x < 0 || y < 0 || z < 0 || x >= nx || y >= ny || z >= nz) return false;
    return occupied[index(x, y, z)] != 0;
  };

  TopologyCounts out;
  // Euler characteristic: each cell, edge, square and cube counted once from its lowest corner.
  for (int z = 0; z < nz; ++z) {
    for (int y = 0; y < ny; ++y) {
      for (int x = 0; x < nx; ++x) {
        if (!cell(x, y, z)) continue;
        const bool px = cell(x + 1, y, z), py = cell(x, y + 1, z), pz = cell(x, y, z + 1);
        const bool pxy = cell(x + 1, y + 1, z), pxz = cell(x + 1, y, z + 1);
        const bool pyz = cell(x, y + 1, z + 1), pxyz = cell(x + 1, y + 1, z + 1);
        out.euler += 1;
        out.euler -= px + py + pz;
        out.euler += (px && py && pxy) + (px && pz && pxz) + (py && pz && pyz);
        out.euler -= px && py && pz && pxy && pxz && pyz && pxyz;
      }
    }
  }
  // 6-connected components of the object.
  DisjointSets cells(n + 1);  // n: the outside, for the complement below
  for (int z = 0; z < nz; ++z) {
    for (int y = 0; y < ny; ++y) {
      for (int x = 0; x < nx; ++x) {
        if (!cell(x, y, z)) continue;
        const std::size_t c = index(x, y, z);
        if (cell(x + 1, y, z)) cells.unite(c, index(x + 1, y, z));
        if (cell(x, y + 1, z)) cells.unite(c, index(x, y + 1, z));
        if (cell(x, y, z + 1)) cells.unite(c, index(x, y, z + 1));
      }
    }
  }
  // 26-connected components of the complement; cells on the grid border reach the outside.
  for (int z = 0; z < nz; ++z) {
    for (int y = 0; y < ny; ++y) {
      for (int x = 0; x < nx; ++x) {
        if (cell(x, y, z)) continue;
        const std::size_t c = index(x, y, z);
        if (x == 0 || y == 0 || z == 0 || x == nx - 1 || y == ny - 1 || z == nz - 1) {
          cells.unite(c, n);
        }
        // Half of the 26 neighbours (those after c in index order); the rest unite from theirs.
        for (int dz = 0; dz <= 1; ++dz) {
          for (int dy = -1; dy <= 1; ++dy) {
            for (int dx = -1; dx <= 1; ++dx) {
              if (dz == 0 && (dy < 0 || (dy == 0 && dx <= 0))) continue;
              const int qx = x + dx, qy = y + dy, qz = z + dz;
              if (qx < 0 || qy < 0 || qx >= nx || qy >= ny || qz >= nz) continue;
              if (!cell(qx, qy, qz)) cells.unite(c, index(qx, qy, qz));
            }
          }
        }
      }
    }
  }
  const std::size_t outside = cells.find(n);
  for (std::size_t c = 0; c < n; ++c) {
    if (cells.find(c) != c) continue;
    if (occupied[c]) {
      ++out.components;
    } else if (c != outside) {
      ++out.voids;
    }
  }
  out.holes = static_cast<int>(out.components + out.voids - out.euler);
  return out;
}

}  // namespace sensei::planning
