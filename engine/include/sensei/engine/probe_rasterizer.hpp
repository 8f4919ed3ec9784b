#pragma once
/// \file
/// \brief Exact rasterisation of the probe into voxel cells: the cells whose centres lie inside the
/// probe at a pose. The deformation cost and (later) the puncture checks are built on it.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "sensei/engine/geometry.hpp"
#include "sensei/engine/scene.hpp"
#include "sensei/engine/voxel_grid.hpp"

namespace sensei::engine {

/// \brief Visits the cells of a grid whose centres lie inside the probe placed at a pose.
///
/// Cylinder: the probe is split along its axis into segments about one diameter long; each
/// segment's cells are found row by row (grid x-rows), solving the row-cylinder intersection in
/// closed form and confirming the two end cells of each row with the exact membership test, so
/// every cell is visited exactly once and exactly the cells with centre inside are visited.
/// Polygon (SE(2)): the polygon's scanline intervals per y-row, repeated on every z layer.
///
/// With a `clearance` SDF (from signed_distance_field on the same grid), parts of the probe that
/// the SDF proves are more than their bounding radius away from every filled cell are skipped:
/// then only the cells that could be filled are guaranteed to be visited.
class ProbeRasterizer {
 public:
  /// \param probe the probe's shape; \param grid the grid whose cells are visited
  ProbeRasterizer(const ProbeShape& probe, const GridGeometry& grid);

  /// Calls `visit(std::size_t cell)` once per cell inside the probe at `pose`. A cylinder's
  /// pose may be any 3D pose; a polygon probe's pose must rotate about +z only.
  template <class Visit>
  void rasterize(const Pose& pose, const Grid3<float>* clearance, Visit&& visit) const;

  /// All cells inside the probe at `pose`, ascending (no culling).
  std::vector<std::size_t> cells(const Pose& pose) const;

  /// Radius (m) of a sphere about the pose's position (for a polygon probe: at the grid's middle
  /// height) that contains the probe. Also bounds how far a rotation by one radian moves any
  /// point of the probe.
  double bounding_radius() const { return bounding_radius_; }

 private:
  // True when the sphere (centre, radius) provably holds no filled cell centre.
  bool clear(const Grid3<float>* clearance, const Eigen::Vector3d& centre, double radius) const;
  template <class Visit>
  void rasterize_cylinder(const Pose& pose, const Grid3<float>* clearance, Visit& visit) const;
  template <class Visit>
  void rasterize_polygon(const Pose& pose, Visit& visit) const;

  bool is_cylinder_ = true;
  double radius_ = 0.0, length_ = 0.0;
  int segments_ = 1;
  std::vector<Eigen::Vector2d> polygon_;
  GridGeometry grid_;
  double bounding_radius_ = 0.0;
};

// ---- implementation ---------------------------------------------------------------------------

inline bool ProbeRasterizer::clear(const Grid3<float>* clearance, const Eigen::Vector3d& centre,
                                   double radius) const {
  if (clearance == nullptr) return false;
  const double res = grid_.resolution();
  const Eigen::Vector3i c = grid_.cell_of(centre);
  if (!grid_.in_bounds(c)) {
    // Every filled centre lies inside the grid box, so a sphere that misses the box is clear.
    return grid_.bounds().exteriorDistance(centre) > radius;
  }
  // sdf + res/2 is the distance from the centre of cell c to the nearest filled cell centre, and
  // `centre` is within res*sqrt(3)/2 of cell c's centre.
  return (*clearance)[grid_.index(c)] + 0.5 * res > radius + 0.8660254037844386 * res;
}

template <class Visit>
void ProbeRasterizer::rasterize(const Pose& pose, const Grid3<float>* clearance,
                                Visit&& visit) const {
  Eigen::Vector3d centre = pose.position;
  if (!is_cylinder_) centre.z() = grid_.bounds().center().z();
  if (clear(clearance, centre, bounding_radius_)) return;
  if (is_cylinder_) {
    rasterize_cylinder(pose, clearance, visit);
  } else {
    rasterize_polygon(pose, visit);
  }
}

template <class Visit>
void ProbeRasterizer::rasterize_cylinder(const Pose& pose, const Grid3<float>* clearance,
                                         Visit& visit) const {
  const Eigen::Vector3d d = pose.rotation * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d& p = pose.position;
  const double r2 = radius_ * radius_;
  const double res = grid_.resolution();
  const Eigen::Vector3d& origin = grid_.origin();
  const int nx = grid_.dims().x();
  const double seg_len = length_ / segments_;
  const double half_seg = 0.5 * seg_len;
  const double seg_radius = std::sqrt(r2 + half_seg * half_seg);
  // Per-axis half-extent of a disc of the cylinder: r * sqrt(1 - d_a^2).
  const Eigen::Vector3d disc =
      (radius_ * (1.0 - d.array().square()).max(0.0).sqrt()).matrix();
  const double a_coef = 1.0 - d.x() * d.x();

  for (int s = 0; s < segments_; ++s) {
    const double t0 = -0.5 * length_ + s * seg_len;
    const double t1 = (s + 1 == segments_) ? 0.5 * length_ : t0 + seg_len;
    const bool last = s + 1 == segments_;
    if (clear(clearance, p + d * (t0 + half_seg), seg_radius)) continue;

    // Exact membership of a cell centre in this segment: axial t in [t0, t1) ([t0, t1] for the
    // last segment) and radial distance <= r.
    auto inside = [&](const Eigen::Vector3d& centre) {
      const Eigen::Vector3d w = centre - p;
      const double t = w.dot(d);
      if (t < t0 || (last ? t > t1 : t >= t1)) return false;
      return w.squaredNorm() - t * t <= r2;
    };

    const Eigen::Vector3d e0 = p + d * t0, e1 = p + d * t1;
    const Eigen::AlignedBox3d box(e0.cwiseMin(e1) - disc, e0.cwiseMax(e1) + disc);
    const CellBox cells = CellBox::covering(grid_, box);
    if (cells.empty()) continue;
    for (int k = cells.min.z(); k <= cells.max.z(); ++k) {
      const double bz = origin.z() + (k + 0.5) * res - p.z();
      for (int j = cells.min.y(); j <= cells.max.y(); ++j) {
        const double by = origin.y() + (j + 0.5) * res - p.y();
        const double bd = by * d.y() + bz * d.z();
        const double c_coef = by * by + bz * bz - bd * bd - r2;
        // Row x-range (as u = x - p.x) from the radial quadratic A u^2 + B u + C <= 0.
        double u_lo = -1e300, u_hi = 1e300;
        if (a_coef < 1e-12) {
          if (c_coef > 0) continue;
        } else {
          const double b_coef = -2.0 * d.x() * bd;
          const double disc2 = b_coef * b_coef - 4.0 * a_coef * c_coef;
          if (disc2 < 0) continue;
          const double root = std::sqrt(disc2);
          u_lo = (-b_coef - root) / (2.0 * a_coef);
          u_hi = (-b_coef + root) / (2.0 * a_coef);
        }
        // Axial range t = u d.x + bd in [t0, t1].
        if (std::abs(d.x()) < 1e-12) {
          if (bd < t0 || bd > t1) continue;
        } else {
          double v0 = (t0 - bd) / d.x(), v1 = (t1 - bd) / d.x();
          if (v0 > v1) std::swap(v0, v1);
          u_lo = std::max(u_lo, v0);
          u_hi = std::min(u_hi, v1);
        }
        if (u_lo > u_hi) continue;
        // Candidate cells one wider than the interval, then trimmed with the exact test; by
        // convexity every cell between two inside cells is inside.
        const double base = (p.x() - origin.x()) / res - 0.5;
        int i0 = static_cast<int>(std::max(-1.0, std::ceil(base + u_lo / res))) - 1;
        int i1 = static_cast<int>(std::min(double(nx), std::floor(base + u_hi / res))) + 1;
        i0 = std::max(i0, cells.min.x());
        i1 = std::min(i1, cells.max.x());
        auto centre_of = [&](int i) {
          return Eigen::Vector3d(origin.x() + (i + 0.5) * res, by + p.y(), bz + p.z());
        };
        while (i0 <= i1 && !inside(centre_of(i0))) ++i0;
        while (i1 >= i0 && !inside(centre_of(i1))) --i1;
        if (i0 > i1) continue;
        const std::size_t row = grid_.index(0, j, k);
        for (int i = i0; i <= i1; ++i) visit(row + static_cast<std::size_t>(i));
      }
    }
  }
}

template <class Visit>
void ProbeRasterizer::rasterize_polygon(const Pose& pose, Visit& visit) const {
  const double theta = planar_angle(pose);
  const double c = std::cos(theta), s = std::sin(theta);
  const double res = grid_.resolution();
  const Eigen::Vector3d& origin = grid_.origin();
  const Eigen::Vector3i& dims = grid_.dims();
  // The polygon in world xy.
  double x_min = 1e300, x_max = -1e300, y_min = 1e300, y_max = -1e300;
  Eigen::Vector2d world[64];
  std::vector<Eigen::Vector2d> heap;
  Eigen::Vector2d* w = world;
  if (polygon_.size() > 64) {
    heap.resize(polygon_.size());
    w = heap.data();
  }
  const std::size_t n = polygon_.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& v = polygon_[i];
    w[i] = {c * v.x() - s * v.y() + pose.position.x(), s * v.x() + c * v.y() + pose.position.y()};
    x_min = std::min(x_min, w[i].x());
    x_max = std::max(x_max, w[i].x());
    y_min = std::min(y_min, w[i].y());
    y_max = std::max(y_max, w[i].y());
  }
  const int j0 = std::max(0, static_cast<int>(std::ceil((y_min - origin.y()) / res - 0.5)));
  const int j1 = std::min(dims.y() - 1, static_cast<int>(std::floor((y_max - origin.y()) / res - 0.5)));
  double xs[64];
  std::vector<double> xs_heap;
  for (int j = j0; j <= j1; ++j) {
    const double y = origin.y() + (j + 0.5) * res;
    std::size_t count = 0;
    double* x = xs;
    if (n > 64) {
      xs_heap.resize(n);
      x = xs_heap.data();
    }
    for (std::size_t a = 0, b = n - 1; a < n; b = a++) {
      if ((w[a].y() > y) != (w[b].y() > y)) {
        x[count++] = w[b].x() + (y - w[b].y()) * (w[a].x() - w[b].x()) / (w[a].y() - w[b].y());
      }
    }
    std::sort(x, x + count);
    for (std::size_t h = 0; h + 1 < count; h += 2) {
      const int i0 = std::max(0, static_cast<int>(std::ceil((x[h] - origin.x()) / res - 0.5)));
      const int i1 =
          std::min(dims.x() - 1, static_cast<int>(std::floor((x[h + 1] - origin.x()) / res - 0.5)));
      for (int k = 0; k < dims.z(); ++k) {
        const std::size_t row = grid_.index(0, j, k);
        for (int i = i0; i <= i1; ++i) visit(row + static_cast<std::size_t>(i));
      }
    }
  }
}

}  // namespace sensei::engine
