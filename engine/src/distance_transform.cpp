#include "sensei/engine/distance_transform.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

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

// Applies the 1D transform along `axis` to every line of `values` in place.
void transform_axis(std::vector<float>& values, const Eigen::Vector3i& dims, int axis) {
  const int n = dims[axis];
  const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
  const std::size_t stride[3] = {1, static_cast<std::size_t>(dims.x()),
                                 static_cast<std::size_t>(dims.x()) * dims.y()};
  const std::size_t lines = static_cast<std::size_t>(dims[a1]) * dims[a2];
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, lines, 64),
                    [&](const tbb::blocked_range<std::size_t>& range) {
                      std::vector<double> f(n), d(n), z(n + 1);
                      std::vector<int> v(n);
                      for (std::size_t line = range.begin(); line != range.end(); ++line) {
                        const std::size_t i1 = line % dims[a1], i2 = line / dims[a1];
                        const std::size_t base = i1 * stride[a1] + i2 * stride[a2];
                        for (int q = 0; q < n; ++q) f[q] = values[base + q * stride[axis]];
                        transform_line(f.data(), d.data(), n, v.data(), z.data());
                        for (int q = 0; q < n; ++q)
                          values[base + q * stride[axis]] = static_cast<float>(d[q]);
                      }
                    });
}

}  // namespace

std::vector<float> squared_distance_transform(const Eigen::Vector3i& dims,
                                              const std::vector<std::uint8_t>& seeds) {
  // Squared distances are integers below 2^24 for any grid that fits in memory, so float storage
  // is exact; each line is transformed in double.
  std::vector<float> values(seeds.size());
  for (std::size_t i = 0; i < seeds.size(); ++i) values[i] = seeds[i] ? 0.0f : kNoSeedDistance;
  for (int axis = 0; axis < 3; ++axis) transform_axis(values, dims, axis);
  for (float& v : values) {
    if (v >= 0.5f * kNoSeedDistance) v = kNoSeedDistance;
  }
  return values;
}

Grid3<float> signed_distance_field(const GridGeometry& geometry,
                                   const std::vector<std::uint8_t>& filled) {
  std::vector<std::uint8_t> free_cells(filled.size());
  for (std::size_t i = 0; i < filled.size(); ++i) free_cells[i] = filled[i] ? 0 : 1;
  const std::vector<float> to_filled = squared_distance_transform(geometry.dims(), filled);
  const std::vector<float> to_free = squared_distance_transform(geometry.dims(), free_cells);
  Grid3<float> sdf(geometry, 0.0f);
  const float r = static_cast<float>(geometry.resolution());
  const float inf = std::numeric_limits<float>::infinity();
  for (std::size_t i = 0; i < filled.size(); ++i) {
    if (filled[i]) {
      sdf[i] = to_free[i] >= kNoSeedDistance ? -inf : -(std::sqrt(to_free[i]) - 0.5f) * r;
    } else {
      sdf[i] = to_filled[i] >= kNoSeedDistance ? inf : (std::sqrt(to_filled[i]) - 0.5f) * r;
    }
  }
  return sdf;
}

}  // namespace sensei::engine
