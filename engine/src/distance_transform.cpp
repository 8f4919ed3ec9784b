#include "sensei/engine/distance_transform.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace sensei::engine {
namespace {

// One-dimensional squared distance transform of f (length n) into d (Felzenszwalb & Huttenlocher,
// "Distance Transforms of Sampled Functions", 2012). v, z are scratch of length n and n + 1.
void transform_line(const double* f, double* d, int n, int* v, double* z) {
  int k = 0;
  v[0] = 0;
  z[0] = -std::numeric_limits<double>::infinity();
  z[1] = std::numeric_limits<double>::infinity();
  for (int q = 1; q < n; ++q) {
    // f values are finite (kNoSeedDistance stands for infinity), so z[0] = -inf stops the loop.
    auto intersection = [&](int p) {
      return ((f[q] + double(q) * q) - (f[p] + double(p) * p)) / (2.0 * (q - p));
    };
    double s = intersection(v[k]);
    while (s <= z[k]) {
      --k;
      s = intersection(v[k]);
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = std::numeric_limits<double>::infinity();
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const double dq = q - v[k];
    d[q] = dq * dq + f[v[k]];
  }
}

// Applies the 1D transform along `axis` (1 or 2: y or z) to every line of `values` in place.
// Lines along y and z are strided in memory, so they are read and written kTile x-neighbours at
// a time (a cache line of floats per step along the line), then transformed one by one.
void transform_axis(std::vector<float>& values, const Eigen::Vector3i& dims, int axis) {
  constexpr int kTile = 16;
  const int n = dims[axis];
  const int nx = dims.x();
  if (n <= 0 || nx <= 0) return;  // no lines
  const int other = axis == 1 ? 2 : 1;
  const std::size_t stride[3] = {1, static_cast<std::size_t>(nx),
                                 static_cast<std::size_t>(nx) * dims.y()};
  const std::size_t tiles_x = static_cast<std::size_t>((nx + kTile - 1) / kTile);
  const std::size_t tiles = tiles_x * static_cast<std::size_t>(dims[other]);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, tiles, 4),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      std::vector<float> tile(static_cast<std::size_t>(n) * kTile);
                      std::vector<double> f(n), d(n), z(n + 1);
                      std::vector<int> v(n);
                      for (std::size_t t = range.begin(); t != range.end(); ++t) {
                        const int x0 = static_cast<int>(t % tiles_x) * kTile;
                        const int width = std::min(kTile, nx - x0);
                        const std::size_t base = x0 + (t / tiles_x) * stride[other];
                        for (int q = 0; q < n; ++q) {
                          const float* from = values.data() + base + q * stride[axis];
                          float* to = tile.data() + static_cast<std::size_t>(q) * kTile;
                          for (int k = 0; k < width; ++k) to[k] = from[k];
                        }
                        for (int k = 0; k < width; ++k) {
                          for (int q = 0; q < n; ++q) f[q] = tile[q * kTile + k];
                          transform_line(f.data(), d.data(), n, v.data(), z.data());
                          for (int q = 0; q < n; ++q)
                            tile[q * kTile + k] = static_cast<float>(d[q]);
                        }
                        for (int q = 0; q < n; ++q) {
                          const float* from = tile.data() + static_cast<std::size_t>(q) * kTile;
                          float* to = values.data() + base + q * stride[axis];
                          for (int k = 0; k < width; ++k) to[k] = from[k];
                        }
                      }
                    });
}

// The transform along x of binary seeds, the first of the three passes: on a 0 / infinity
// input the lower envelope is the distance to the nearest seed of the line, found by one scan
// each way (the same integers as the envelope). Lines are appended in memory order, so the
// output is written once, without zero-filling it first.
std::vector<float> transform_seed_rows(const Eigen::Vector3i& dims,
                                       const std::vector<std::uint8_t>& seeds, bool zero_seeds) {
  const int n = dims.x();
  std::vector<float> values;
  if (n <= 0) return values;
  values.reserve(seeds.size());
  std::vector<int> ahead(static_cast<std::size_t>(n));
  std::vector<float> line(static_cast<std::size_t>(n));
  constexpr int kNone = std::numeric_limits<int>::max();
  for (std::size_t base = 0; base < seeds.size(); base += static_cast<std::size_t>(n)) {
    const std::uint8_t* row = seeds.data() + base;
    int next = kNone;  // distance to the nearest seed at or after q
    for (int q = n - 1; q >= 0; --q) {
      next = (row[q] != 0) != zero_seeds ? 0 : (next == kNone ? kNone : next + 1);
      ahead[q] = next;
    }
    int previous = kNone;  // distance to the nearest seed at or before q
    for (int q = 0; q < n; ++q) {
      previous = (row[q] != 0) != zero_seeds ? 0 : (previous == kNone ? kNone : previous + 1);
      const int d = std::min(previous, ahead[q]);
      line[q] = d == kNone ? kNoSeedDistance : static_cast<float>(double(d) * d);
    }
    values.insert(values.end(), line.begin(), line.end());
  }
  return values;
}

// The squared transform of the cells with seeds[i] != 0, or with seeds[i] == 0 (`zero_seeds`).
std::vector<float> squared_transform(const Eigen::Vector3i& dims,
                                     const std::vector<std::uint8_t>& seeds, bool zero_seeds) {
  // Squared distances are integers below 2^24 for any grid that fits in memory, so float storage
  // is exact; each line of the later passes is transformed in double.
  std::vector<float> values = transform_seed_rows(dims, seeds, zero_seeds);
  for (int axis = 1; axis < 3; ++axis) transform_axis(values, dims, axis);
  for (float& v : values) {
    if (v >= 0.5f * kNoSeedDistance) v = kNoSeedDistance;
  }
  return values;
}

}  // namespace

std::vector<float> squared_distance_transform(const Eigen::Vector3i& dims,
                                              const std::vector<std::uint8_t>& seeds) {
  return squared_transform(dims, seeds, false);
}

Grid3<float> signed_distance_field(const GridGeometry& geometry,
                                   const std::vector<std::uint8_t>& filled) {
  // The field is written over the distances to filled cells, which then become its storage.
  std::vector<float> field = squared_transform(geometry.dims(), filled, false);
  const std::vector<float> to_free = squared_transform(geometry.dims(), filled, true);
  const float r = static_cast<float>(geometry.resolution());
  const float inf = std::numeric_limits<float>::infinity();
  for (std::size_t i = 0; i < filled.size(); ++i) {
    if (filled[i]) {
      field[i] = to_free[i] >= kNoSeedDistance ? -inf : -(std::sqrt(to_free[i]) - 0.5f) * r;
    } else {
      field[i] = field[i] >= kNoSeedDistance ? inf : (std::sqrt(field[i]) - 0.5f) * r;
    }
  }
  return Grid3<float>(geometry, std::move(field));
}

}  // namespace sensei::engine
