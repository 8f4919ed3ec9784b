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

/// \brief Lower bounds on the distance from any point to the nearest filled cell centre, kept
/// small so that culling stays in cache: one byte per cell (quarter cells, saturating at 255) and
/// a coarse float grid of 8^3-cell blocks (each block's minimum). Built from the squared distance
/// transform of the filled cells (squared_distance_transform()).
class Clearance {
 public:
  static constexpr int kBlock = 8;
  Clearance() = default;
  /// \param grid the cells; \param squared_cells per cell (x fastest), the squared distance in
  /// cells from its centre to the nearest filled cell's centre: 0 in filled cells,
  /// kNoSeedDistance (1e20) or more where nothing is filled.
  Clearance(const GridGeometry& grid, const std::vector<float>& squared_cells);

  /// A radius (m) about `p` that provably holds no filled cell centre; 0 near or in material.
  /// Uses the coarse level, and the fine one only when the coarse bound is below `wanted` (m).
  double free_radius(const Eigen::Vector3d& p, double wanted) const {
    const double res = fine_.resolution();
    const Eigen::Vector3i c = fine_.cell_of(p);
    if (!fine_.in_bounds(c)) return fine_.bounds().exteriorDistance(p);
    // p lies within res*sqrt(3)/2 of the centre of the fine cell c, and of some fine cell centre
    // of its block.
    const Eigen::Vector3i b = c / kBlock;
    const double coarse =
        blocks_[b.x() + block_dims_.x() * (b.y() + block_dims_.y() * b.z())] - kHalfDiagonal * res;
    if (coarse >= wanted) return coarse;
    return std::max(coarse, (0.25 * cells_[fine_.index(c)] - kHalfDiagonal) * res);
  }
  /// The fine bound only, for a point known to lie in cell `cell` (linear index) of the grid.
  double free_radius_in_cell(std::size_t cell) const {
    return (0.25 * cells_[cell] - kHalfDiagonal) * fine_.resolution();
  }
  const GridGeometry& grid() const { return fine_; }

 private:
  static constexpr double kHalfDiagonal = 0.8660254037844386;
  GridGeometry fine_;
  std::vector<std::uint8_t> cells_;  // floor(4 * distance to nearest filled centre / res), <= 255
  Eigen::Vector3i block_dims_ = Eigen::Vector3i::Zero();
  std::vector<float> blocks_;  // min over the block of the distance to the nearest filled centre
};

/// \brief Visits the cells of a grid whose centres lie inside the probe placed at a pose.
///
/// Cylinder: the probe is split along its axis into segments about one diameter long; each
/// segment's cells are found row by row (grid x-rows), solving the row-cylinder intersection in
/// closed form and confirming the two end cells of each row with the exact membership test, so
/// every cell is visited exactly once and exactly the cells with centre inside are visited.
/// Polygon (SE(2)): the polygon's scanline intervals per y-row, repeated on every z layer.
///
/// With a `clearance` (built on the same grid), parts of the probe that it proves are clear of
/// every filled cell are skipped: then only the cells that could be filled are guaranteed to be
/// visited.
class ProbeRasterizer {
 public:
  /// \param probe the probe's shape; \param grid the grid whose cells are visited
  ProbeRasterizer(const ProbeShape& probe, const GridGeometry& grid);

  /// Calls `visit(std::size_t cell)` once per cell inside the probe at `pose`. A cylinder's
  /// pose may be any 3D pose; a polygon probe's pose must rotate about +z only.
  template <class Visit>
  void rasterize(const Pose& pose, const Clearance* clearance, Visit&& visit) const;

  /// Cylinder probes only: the same cells as rasterize(), handed over a grid row at a time. Calls
  /// `visit_row(std::size_t first, std::size_t stride, int j, int k, int i0, int i1)` for cells
  /// first + i * stride, i in [i0, i1], of the row at (j, k) on the two other axes (axis
  /// (row_axis + 1) % 3 and (row_axis + 2) % 3), rows running along `row_axis` (0, 1 or 2).
  /// A row may be handed over in several pieces, never overlapping. The probe's axis must not be
  /// perpendicular to `row_axis` (|direction[row_axis]| >= 0.1), else nothing is visited and
  /// false is returned. With a `clearance`, stretches of the axis proven free are skipped as in
  /// rasterize(), but rows are handed over whole (a caller that visits few of a row's cells,
  /// such as a motion's later steps, saves the look-up).
  template <class VisitRow>
  bool rasterize_rows(const Pose& pose, const Clearance* clearance, int row_axis,
                      VisitRow&& visit_row) const;

  bool is_cylinder() const { return is_cylinder_; }

  /// All cells inside the probe at `pose`, ascending (no culling).
  std::vector<std::size_t> cells(const Pose& pose) const;

  /// Radius (m) of a sphere about the pose's position (for a polygon probe: at the grid's middle
  /// height) that contains the probe. Also bounds how far a rotation by one radian moves any
  /// point of the probe.
  double bounding_radius() const { return bounding_radius_; }

 private:
  // The cylinder at a pose in grid terms: its axis `d` and centre `p`, r^2, the grid's
  // resolution and strides, the row axis a0 (and a1, a2), and the row equations' constants.
  struct CylinderFrame {
    Eigen::Vector3d d, p, disc;
    double r2, res, inv_res;
    std::size_t strides[3];
    int a0, a1, a2;
    double d0, a_coef, inv_a, inv_d0, base, n0;
    bool parallel;
  };
  CylinderFrame cylinder_frame(const Pose& pose, int row_axis) const;
  // A stretch of the axis, t from its centre (m): [t0, t1), or [t0, t1] when `closed`.
  struct AxisStretch {
    double t0, t1;
    bool closed;
  };
  template <class VisitRow>
  void rasterize_stretch(const CylinderFrame& frame, const AxisStretch& stretch,
                         const Clearance* clearance, bool skip_clear_rows,
                         VisitRow& visit_row) const;
  template <class VisitRow>
  void rasterize_cylinder(const Pose& pose, const Clearance* clearance, int row_axis,
                          bool skip_clear_rows, VisitRow& visit_row) const;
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

template <class Visit>
void ProbeRasterizer::rasterize(const Pose& pose, const Clearance* clearance, Visit&& visit) const {
  Eigen::Vector3d centre = pose.position;
  if (!is_cylinder_) centre.z() = grid_.bounds().center().z();
  if (clearance != nullptr && clearance->free_radius(centre, bounding_radius_) > bounding_radius_) {
    return;
  }
  if (is_cylinder_) {
    auto visit_row = [&](std::size_t first, std::size_t stride, int, int, int i0, int i1) {
      for (std::size_t c = first + static_cast<std::size_t>(i0) * stride,
                       last = first + static_cast<std::size_t>(i1) * stride;
           c <= last; c += stride) {
        visit(c);
      }
    };
    rasterize_cylinder(pose, clearance, -1, true, visit_row);
  } else {
    rasterize_polygon(pose, visit);
  }
}

template <class VisitRow>
bool ProbeRasterizer::rasterize_rows(const Pose& pose, const Clearance* clearance, int row_axis,
                                     VisitRow&& visit_row) const {
  if (!is_cylinder_) return false;
  const Eigen::Vector3d d = pose.rotation * Eigen::Vector3d::UnitZ();
  if (!(std::abs(d[row_axis]) >= 0.1)) return false;
  if (clearance != nullptr &&
      clearance->free_radius(pose.position, bounding_radius_) > bounding_radius_) {
    return true;
  }
  rasterize_cylinder(pose, clearance, row_axis, false, visit_row);
  return true;
}

// The cylinder at `pose` in grid terms (row_axis < 0: rows along the grid axis most aligned with
// the probe).
inline ProbeRasterizer::CylinderFrame ProbeRasterizer::cylinder_frame(const Pose& pose,
                                                                      int row_axis) const {
  CylinderFrame f;
  const Eigen::Vector3d& d = f.d = pose.rotation * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d& p = f.p = pose.position;
  f.r2 = radius_ * radius_;
  f.res = grid_.resolution();
  f.inv_res = 1.0 / f.res;
  const Eigen::Vector3d& origin = grid_.origin();
  const Eigen::Vector3i& dims = grid_.dims();
  f.strides[0] = 1;
  f.strides[1] = static_cast<std::size_t>(dims.x());
  f.strides[2] = static_cast<std::size_t>(dims.x()) * dims.y();
  // Rows run along the grid axis most aligned with the probe (a0), so they are few and long,
  // unless the caller names the axis.
  int a0 = row_axis;
  if (a0 < 0) {
    a0 = 0;
    for (int a = 1; a < 3; ++a) {
      if (std::abs(d[a]) > std::abs(d[a0])) a0 = a;
    }
  }
  f.a0 = a0;
  f.a1 = (a0 + 1) % 3;
  f.a2 = (a0 + 2) % 3;
  f.d0 = d[a0];  // |d0| >= 1/sqrt(3) for the automatic axis, >= 0.1 when named
  f.a_coef = 1.0 - f.d0 * f.d0;
  f.parallel = f.a_coef < 1e-12;  // rows parallel to the axis: radial test is per row
  f.inv_a = f.parallel ? 0.0 : 1.0 / f.a_coef;
  f.inv_d0 = 1.0 / f.d0;
  f.base = (p[a0] - origin[a0]) * f.inv_res - 0.5;  // fractional cell index of u = 0
  f.n0 = dims[a0];
  // Per-axis half-extent of a disc of the cylinder: r * sqrt(1 - d_a^2).
  f.disc = (radius_ * (1.0 - d.array().square()).max(0.0).sqrt()).matrix();
  return f;
}

// Rasterises the stretch [t0, t1) of the axis ([t0, t1] when `closed`).
template <class VisitRow>
void ProbeRasterizer::rasterize_stretch(const CylinderFrame& f, const AxisStretch& stretch,
                                        const Clearance* clearance, bool skip_clear_rows,
                                        VisitRow& visit_row) const {
  const double t0 = stretch.t0, t1 = stretch.t1;
  const bool closed = stretch.closed;
  const Eigen::Vector3d& d = f.d;
  const Eigen::Vector3d& p = f.p;
  const double r2 = f.r2, res = f.res, inv_res = f.inv_res;
  const Eigen::Vector3d& origin = grid_.origin();
  const std::size_t* strides = f.strides;
  const int a0 = f.a0, a1 = f.a1, a2 = f.a2;
  const double d0 = f.d0, a_coef = f.a_coef, inv_a = f.inv_a, inv_d0 = f.inv_d0;
  const bool parallel = f.parallel;
  const double base = f.base, n0 = f.n0;
  const Eigen::Vector3d& disc = f.disc;
  // Exact membership of a cell centre: axial t in the stretch and radial distance <= r.
  auto inside = [&](const Eigen::Vector3d& centre) {
    const Eigen::Vector3d w = centre - p;
    const double t = w.dot(d);
    if (t < t0 || (closed ? t > t1 : t >= t1)) return false;
    return w.squaredNorm() - t * t <= r2;
  };
  const Eigen::Vector3d e0 = p + d * t0, e1 = p + d * t1;
  const CellBox cells =
      CellBox::covering(grid_, Eigen::AlignedBox3d(e0.cwiseMin(e1) - disc, e0.cwiseMax(e1) + disc));
  if (cells.empty()) return;
  for (int k = cells.min[a2]; k <= cells.max[a2]; ++k) {
    const double bz = origin[a2] + (k + 0.5) * res - p[a2];
    for (int j = cells.min[a1]; j <= cells.max[a1]; ++j) {
      const double by = origin[a1] + (j + 0.5) * res - p[a1];
      const double bd = by * d[a1] + bz * d[a2];
      const double c_coef = by * by + bz * bz - bd * bd - r2;
      // Row range (as u along a0 from p) from the radial quadratic A u^2 + 2 B' u + C <= 0,
      // then the axial range t = u d0 + bd in [t0, t1].
      double u_lo, u_hi;
      {
        double v0 = (t0 - bd) * inv_d0, v1 = (t1 - bd) * inv_d0;
        if (v0 > v1) std::swap(v0, v1);
        u_lo = v0;
        u_hi = v1;
      }
      if (parallel) {
        if (c_coef > 0) continue;
      } else {
        const double half_b = -d0 * bd;
        const double disc2 = half_b * half_b - a_coef * c_coef;
        if (disc2 < 0) continue;
        const double root = std::sqrt(disc2);
        u_lo = std::max(u_lo, (-half_b - root) * inv_a);
        u_hi = std::min(u_hi, (-half_b + root) * inv_a);
      }
      if (u_lo > u_hi) continue;
      // Cells whose centres lie in [u_lo, u_hi]; an end within rounding of a cell centre is
      // settled with the exact membership test.
      const double f_lo = base + std::max(-2.0 * n0, u_lo * inv_res);
      const double f_hi = base + std::min(2.0 * n0, u_hi * inv_res);
      int i0 = static_cast<int>(std::ceil(f_lo));
      int i1 = static_cast<int>(std::floor(f_hi));
      auto centre_of = [&](int i) {
        Eigen::Vector3d c;
        c[a0] = origin[a0] + (i + 0.5) * res;
        c[a1] = by + p[a1];
        c[a2] = bz + p[a2];
        return c;
      };
      // Near a cell centre when within 1e-7 cell of an integer. floor(f + 0.5) is the nearest
      // integer but at halves, where both roundings are 0.5 away: the same answer as
      // nearbyint, which saves and restores the floating-point environment on every call.
      auto near_integer = [](double f) { return std::abs(f - std::floor(f + 0.5)) < 1e-7; };
      if (near_integer(f_lo)) {
        if (i0 - 1 >= cells.min[a0] && inside(centre_of(i0 - 1))) --i0;
        if (!inside(centre_of(i0))) ++i0;
      }
      if (near_integer(f_hi)) {
        if (i1 + 1 <= cells.max[a0] && inside(centre_of(i1 + 1))) ++i1;
        if (i1 >= i0 && !inside(centre_of(i1))) --i1;
      }
      i0 = std::max(i0, cells.min[a0]);
      i1 = std::min(i1, cells.max[a0]);
      if (i0 > i1) continue;
      const std::size_t row = j * strides[a1] + k * strides[a2];
      const std::size_t step = strides[a0];
      // Skip a row whose middle cell's clearance covers the whole row.
      if (skip_clear_rows && clearance != nullptr &&
          clearance->free_radius_in_cell(row + static_cast<std::size_t>((i0 + i1) / 2) * step) >
              0.5 * (i1 - i0 + 1) * res) {
        continue;
      }
      visit_row(row, step, j, k, i0, i1);
    }
  }
}

// row_axis < 0: the grid axis most aligned with the probe.
template <class VisitRow>
void ProbeRasterizer::rasterize_cylinder(const Pose& pose, const Clearance* clearance, int row_axis,
                                         bool skip_clear_rows, VisitRow& visit_row) const {
  const CylinderFrame frame = cylinder_frame(pose, row_axis);
  const Eigen::Vector3d& d = frame.d;
  const Eigen::Vector3d& p = frame.p;
  const double r2 = frame.r2;
  const double seg_len = length_ / segments_;
  const double t_end = 0.5 * length_;
  auto stretch = [&](double t0, double t1, bool closed) {
    rasterize_stretch(frame, AxisStretch{t0, t1, closed}, clearance, skip_clear_rows, visit_row);
  };

  // Walk the axis in pieces of at most seg_len. Where the clearance proves a ball around a piece
  // free of material, jump past the whole stretch of probe inside that ball (sphere tracing), so a
  // probe in free space costs a few look-ups. Consecutive pieces that are not clear are merged
  // into one stretch before rasterising (fewer, longer rows). Stretches partition the axis into
  // half-open intervals (the last closed), so every cell is visited once.
  double t0 = -t_end;
  double pending = t0;  // start of the not-yet-rasterised stretch
  bool have_pending = false;
  while (t0 < t_end) {
    const bool last = t0 + seg_len >= t_end - 1e-12 * length_;
    const double t1 = last ? t_end : t0 + seg_len;
    if (clearance != nullptr) {
      const double tc = 0.5 * (t0 + t1);
      const double half = 0.5 * (t1 - t0);
      const double needed = std::sqrt(r2 + half * half);
      const double free_radius = clearance->free_radius(p + d * tc, needed);
      if (free_radius > needed) {
        if (have_pending) stretch(pending, t0, false);
        have_pending = false;
        // The ball of free_radius about the axis point tc holds the probe for |t - tc| < reach.
        const double reach = std::sqrt(free_radius * free_radius - r2) * (1.0 - 1e-9);
        t0 = std::max(t1, tc + reach);
        continue;
      }
    }
    if (!have_pending) pending = t0;
    have_pending = true;
    t0 = t1;
  }
  if (have_pending) stretch(pending, t_end, true);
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
  const int j1 =
      std::min(dims.y() - 1, static_cast<int>(std::floor((y_max - origin.y()) / res - 0.5)));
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
