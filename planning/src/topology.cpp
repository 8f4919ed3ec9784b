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

namespace {

// A maximal stretch [x0, x1] of one grid row (fixed y, z) whose cells are all occupied or all
// empty, and its element in the union-find over stretches.
struct Run {
  int x0, x1;
  std::size_t id;
};

// The runs of every row, one list for the occupied stretches and one for the empty ones; row r
// (r = y + ny * z) holds runs [first[r], first[r + 1]) of its list, ascending in x.
struct RowRuns {
  std::vector<Run> runs;
  std::vector<std::size_t> first;
};

// Unites every run of row `a` with every run of row `b` whose x-range overlaps it once each is
// grown by `grow` cells at its upper end (0: sharing a face column, 6-connectivity; 1: also edge
// and corner neighbours, 26-connectivity). Both lists ascend and do not overlap, so one merge-like
// pass finds every overlapping pair.
void unite_rows(const RowRuns& rows, std::size_t a, std::size_t b, int grow, DisjointSets& sets) {
  std::size_t i = rows.first[a], j = rows.first[b];
  const std::size_t i_end = rows.first[a + 1], j_end = rows.first[b + 1];
  while (i < i_end && j < j_end) {
    const Run& p = rows.runs[i];
    const Run& q = rows.runs[j];
    if (p.x0 <= q.x1 + grow && q.x0 <= p.x1 + grow) sets.unite(p.id, q.id);
    if (p.x1 < q.x1) {
      ++i;
    } else {
      ++j;
    }
  }
}

}  // namespace

TopologyCounts count_topology(const Eigen::Vector3i& dims,
                              const std::vector<std::uint8_t>& occupied) {
  assert(occupied.size() == static_cast<std::size_t>(dims.prod()));
  const int nx = dims.x(), ny = dims.y(), nz = dims.z();
  TopologyCounts out;
  if (occupied.empty()) return out;
  auto index = [&](int x, int y, int z) {
    return x + static_cast<std::size_t>(nx) * (y + static_cast<std::size_t>(ny) * z);
  };
  auto cell = [&](int x, int y, int z) -> bool {
    if (x < 0 || y < 0 || z < 0 || x >= nx || y >= ny || z >= nz) return false;
    return occupied[index(x, y, z)] != 0;
  };

  // Every row cut into runs of equal occupancy. Union-find elements: the runs, and one more for
  // the outside (everything beyond the grid), which every empty run on the grid border joins.
  const std::size_t row_count = static_cast<std::size_t>(ny) * nz;
  RowRuns full, empty;
  full.first.reserve(row_count + 1);
  empty.first.reserve(row_count + 1);
  std::size_t ids = 0;
  for (int z = 0; z < nz; ++z) {
    for (int y = 0; y < ny; ++y) {
      full.first.push_back(full.runs.size());
      empty.first.push_back(empty.runs.size());
      const std::uint8_t* row = occupied.data() + index(0, y, z);
      for (int x = 0; x < nx;) {
        const bool on = row[x] != 0;
        int end = x;
        while (end + 1 < nx && (row[end + 1] != 0) == on) ++end;
        (on ? full : empty).runs.push_back({x, end, ids++});
        x = end + 1;
      }
    }
  }
  full.first.push_back(full.runs.size());
  empty.first.push_back(empty.runs.size());
  const std::size_t outside = ids;
  DisjointSets sets(ids + 1);

  auto row_of = [&](int y, int z) {
    return static_cast<std::size_t>(y) + static_cast<std::size_t>(ny) * z;
  };
  // Euler characteristic: each cell, edge, square and cube counted once from its lowest corner,
  // visiting the occupied runs' cells only.
  for (int z = 0; z < nz; ++z) {
    for (int y = 0; y < ny; ++y) {
      const std::size_t r = row_of(y, z);
      for (std::size_t k = full.first[r]; k < full.first[r + 1]; ++k) {
        for (int x = full.runs[k].x0; x <= full.runs[k].x1; ++x) {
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
  }
  // 6-connected components of the object: a run touches the runs of the rows above it in y and
  // in z that share an x column. 26-connected components of the complement: a run touches the
  // runs of the 8 rows around its own (the 4 after it in row order here, the others from theirs)
  // that share a column or meet it diagonally.
  for (int z = 0; z < nz; ++z) {
    for (int y = 0; y < ny; ++y) {
      const std::size_t r = row_of(y, z);
      if (y + 1 < ny) unite_rows(full, r, row_of(y + 1, z), 0, sets);
      if (z + 1 < nz) unite_rows(full, r, row_of(y, z + 1), 0, sets);
      const bool border_row = y == 0 || z == 0 || y == ny - 1 || z == nz - 1;
      for (std::size_t k = empty.first[r]; k < empty.first[r + 1]; ++k) {
        const Run& run = empty.runs[k];
        if (border_row || run.x0 == 0 || run.x1 == nx - 1) sets.unite(run.id, outside);
      }
      if (y + 1 < ny) unite_rows(empty, r, row_of(y + 1, z), 1, sets);
      if (z + 1 >= nz) continue;
      for (int dy = -1; dy <= 1; ++dy) {
        if (y + dy >= 0 && y + dy < ny) unite_rows(empty, r, row_of(y + dy, z + 1), 1, sets);
      }
    }
  }
  const std::size_t outside_root = sets.find(outside);
  for (const Run& run : full.runs) out.components += sets.find(run.id) == run.id;
  for (const Run& run : empty.runs) {
    const std::size_t root = sets.find(run.id);
    out.voids += root == run.id && root != outside_root;
  }
  // The outside's own element may be a root that no run names; it is not a void either way.
  out.holes = static_cast<int>(out.components + out.voids - out.euler);
  return out;
}

}  // namespace sensei::planning
