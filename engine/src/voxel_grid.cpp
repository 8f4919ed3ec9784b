#include "sensei/engine/voxel_grid.hpp"

#include <algorithm>
#include <cassert>

namespace sensei::engine {

GridGeometry::GridGeometry(const Eigen::Vector3d& origin, double resolution,
                           const Eigen::Vector3i& dims)
    : origin_(origin), resolution_(resolution), dims_(dims) {
  assert(resolution > 0 && (dims.array() >= 1).all());
}

Eigen::Vector3i GridGeometry::coordinates(std::size_t index) const {
  const std::size_t nx = dims_.x(), ny = dims_.y();
  return Eigen::Vector3i(static_cast<int>(index % nx), static_cast<int>((index / nx) % ny),
                         static_cast<int>(index / (nx * ny)));
}

Eigen::AlignedBox3d GridGeometry::bounds() const {
  return Eigen::AlignedBox3d(origin_, origin_ + dims_.cast<double>() * resolution_);
}

CellBox CellBox::covering(const GridGeometry& geometry, const Eigen::AlignedBox3d& box) {
  CellBox out;
  const double r = geometry.resolution();
  // Cell i's centre is origin + (i + 0.5) r; it lies in [lo, hi] for i in [ceil(lo/r - 0.5),
  // floor(hi/r - 0.5)].
  const Eigen::Vector3d lo = (box.min() - geometry.origin()) / r;
  const Eigen::Vector3d hi = (box.max() - geometry.origin()) / r;
  for (int a = 0; a < 3; ++a) {
    // Clamp in floating point first so that far-away boxes cannot overflow int; a box that
    // misses the grid on an axis comes out empty (min > max).
    const double n = geometry.dims()[a];
    out.min[a] = static_cast<int>(std::clamp(std::ceil(lo[a] - 0.5), 0.0, n));
    out.max[a] = static_cast<int>(std::clamp(std::floor(hi[a] - 0.5), -1.0, n - 1.0));
  }
  return out;
}

CellBox CellBox::grown(int cells, const GridGeometry& geometry) const {
  CellBox out;
  out.min = (min.array() - cells).max(0);
  out.max = (max.array() + cells).min(geometry.dims().array() - 1);
  return out;
}

}  // namespace sensei::engine
