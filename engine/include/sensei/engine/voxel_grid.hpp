#pragma once
/// \file
/// \brief Regular voxel grids: geometry (where cells are) and dense values over them.

#include <Eigen/Geometry>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

namespace sensei::engine {

/// \brief Geometry of a regular grid of cubic cells: `dims` cells of edge `resolution` (m) with
/// the grid's minimum corner at `origin`. Cell (i, j, k) spans
/// `origin + [i, i+1) * resolution` on x (likewise y, z); its centre is `origin + (i + 0.5) * res`.
/// Linear indices run x fastest: `i + nx * (j + ny * k)`.
class GridGeometry {
 public:
  GridGeometry() = default;
  /// \param dims cells per axis, each >= 1
  GridGeometry(const Eigen::Vector3d& origin, double resolution, const Eigen::Vector3i& dims);

  const Eigen::Vector3d& origin() const { return origin_; }
  double resolution() const { return resolution_; }
  const Eigen::Vector3i& dims() const { return dims_; }
  std::size_t cell_count() const {
    return static_cast<std::size_t>(dims_.x()) * dims_.y() * dims_.z();
  }
  double cell_volume() const { return resolution_ * resolution_ * resolution_; }

  std::size_t index(int x, int y, int z) const {
    return static_cast<std::size_t>(x) +
           static_cast<std::size_t>(dims_.x()) *
               (static_cast<std::size_t>(y) + static_cast<std::size_t>(dims_.y()) * z);
  }
  std::size_t index(const Eigen::Vector3i& c) const { return index(c.x(), c.y(), c.z()); }
  /// Cell coordinates of a linear index.
  Eigen::Vector3i coordinates(std::size_t index) const;
  /// The cell containing world point `p` (may lie outside the grid; check with `in_bounds`).
  Eigen::Vector3i cell_of(const Eigen::Vector3d& p) const {
    return ((p - origin_) / resolution_).array().floor().cast<int>();
  }
  bool in_bounds(const Eigen::Vector3i& c) const {
    return (c.array() >= 0).all() && (c.array() < dims_.array()).all();
  }
  /// World position of a cell's centre.
  Eigen::Vector3d centre(const Eigen::Vector3i& c) const {
    return origin_ + (c.cast<double>().array() + 0.5).matrix() * resolution_;
  }
  /// World box covered by the whole grid.
  Eigen::AlignedBox3d bounds() const;

 private:
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  double resolution_ = 1.0;
  Eigen::Vector3i dims_ = Eigen::Vector3i::Ones();
};

/// \brief Dense values of type T, one per cell of a GridGeometry.
template <class T>
class Grid3 {
 public:
  Grid3() = default;
  Grid3(const GridGeometry& geometry, T fill)
      : geometry_(geometry), values_(geometry.cell_count(), fill) {}
  /// Takes `values` (one per cell, x fastest; geometry.cell_count() of them) as its storage.
  Grid3(const GridGeometry& geometry, std::vector<T>&& values)
      : geometry_(geometry), values_(std::move(values)) {
    assert(values_.size() == geometry_.cell_count());
  }

  const GridGeometry& geometry() const { return geometry_; }
  const std::vector<T>& values() const { return values_; }
  std::vector<T>& values() { return values_; }
  const T& operator[](std::size_t index) const { return values_[index]; }
  T& operator[](std::size_t index) { return values_[index]; }
  const T& at(const Eigen::Vector3i& c) const { return values_[geometry_.index(c)]; }

 private:
  GridGeometry geometry_;
  std::vector<T> values_;
};

/// Inclusive box of cell coordinates [min, max]; empty when any min > max.
struct CellBox {
  Eigen::Vector3i min = Eigen::Vector3i::Zero();
  Eigen::Vector3i max = Eigen::Vector3i::Constant(-1);

  bool empty() const { return (min.array() > max.array()).any(); }
  Eigen::Vector3i sizes() const { return (max - min).array() + 1; }
  /// The cells of `geometry` whose centres may lie in world box `box`, clipped to the grid.
  static CellBox covering(const GridGeometry& geometry, const Eigen::AlignedBox3d& box);
  /// This box grown by `cells` on every side and clipped to the grid.
  CellBox grown(int cells, const GridGeometry& geometry) const;
};

}  // namespace sensei::engine
