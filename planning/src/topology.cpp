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

TopologyCounts count_topology(const Eigen::Vector3i& dims,
                              const std::vector<std::uint8_t>& occupied) {
  assert(occupied.size() == static_cast<std::size_t>(dims.prod()));
  const int nx = dims.x(), ny = dims.y(), nz = dims.z();
  auto cell = [&](int x, int y, int z) -> int {
    if (x < 0 || y < 0 || z < 0 || x >= nx || y >= ny || z >= nz) return 0;
    return occupied[x + static_cast<std::size_t>(nx) * (y + static_cast<std::size_t>(ny) * z)] ? 1
                                                                                               : 0;
  };
  // Lattice points (x, y, z) in [0, n] per axis; point index in the (n+1)^3 lattice.
  const int px = nx + 1, py = ny + 1, pz = nz + 1;
  auto point = [&](int x, int y, int z) {
    return x + static_cast<std::size_t>(px) * (y + static_cast<std::size_t>(py) * z);
  };
  const std::size_t points = static_cast<std::size_t>(px) * py * pz;
  std::vector<std::uint8_t> degree(points, 0);
  DisjointSets surface(points);

  // The edge from point (x, y, z) along +axis is surrounded by the 4 cells that share it.
  auto surface_edge = [&](int x, int y, int z, int axis) {
    int count = 0;
    for (int a = -1; a <= 0; ++a) {
      for (int b = -1; b <= 0; ++b) {
        if (axis == 0) count += cell(x, y + a, z + b);
        if (axis == 1) count += cell(x + a, y, z + b);
        if (axis == 2) count += cell(x + a, y + b, z);
      }
    }
    return count != 0 && count != 4;
  };
  for (int z = 0; z < pz; ++z) {
    for (int y = 0; y < py; ++y) {
      for (int x = 0; x < px; ++x) {
        const int next[3][3] = {{x + 1, y, z}, {x, y + 1, z}, {x, y, z + 1}};
        for (int axis = 0; axis < 3; ++axis) {
          const int limit[3] = {px, py, pz};
          if (next[axis][axis] >= limit[axis]) continue;
          if (!surface_edge(x, y, z, axis)) continue;
          const std::size_t p = point(x, y, z);
          const std::size_t q = point(next[axis][0], next[axis][1], next[axis][2]);
          ++degree[p];
          ++degree[q];
          surface.unite(p, q);
        }
      }
    }
  }

  TopologyCounts out;
  for (std::size_t p = 0; p < points; ++p) {
    if (degree[p] == 3) ++out.m3;
    if (degree[p] == 5) ++out.m5;
    if (degree[p] == 6) ++out.m6;
    if (degree[p] > 0 && surface.find(p) == p) ++out.surfaces;
  }

  // 6-connected components of the object.
  DisjointSets cells(occupied.size());
  for (int z = 0; z < nz; ++z) {
    for (int y = 0; y < ny; ++y) {
      for (int x = 0; x < nx; ++x) {
        if (!cell(x, y, z)) continue;
        const std::size_t c =
            x + static_cast<std::size_t>(nx) * (y + static_cast<std::size_t>(ny) * z);
        if (cell(x + 1, y, z)) cells.unite(c, c + 1);
        if (cell(x, y + 1, z)) cells.unite(c, c + nx);
        if (cell(x, y, z + 1)) cells.unite(c, c + static_cast<std::size_t>(nx) * ny);
      }
    }
  }
  for (std::size_t c = 0; c < occupied.size(); ++c) {
    if (occupied[c] && cells.find(c) == c) ++out.components;
  }

  // Per surface, genus = 1 + (M5 + 2 M6 - M3) / 8; summing over all surfaces double-counts the 1.
  const long raw8 = out.m5 + 2 * out.m6 - out.m3;  // = 8 * (holes - surfaces)
  out.holes = out.surfaces == 0 ? 0 : static_cast<int>(raw8 / 8) + out.surfaces;
  out.voids = out.surfaces - out.components;
  return out;
}

}  // namespace sensei::planning
