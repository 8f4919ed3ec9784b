#include "sensei/engine/voxelizer.hpp"

#include <algorithm>
#include <cmath>

namespace sensei::engine {
namespace {

// Cells of the box's AABB whose centres pass `inside(local_point)`.
template <class Inside>
std::vector<std::uint32_t> voxelize_analytic(const Shape& shape, const Pose& pose,
                                             const GridGeometry& geometry, Inside inside) {
  std::vector<std::uint32_t> cells;
  const CellBox box = CellBox::covering(geometry, shape_bounds(shape, pose));
  if (box.empty()) return cells;
  for (int k = box.min.z(); k <= box.max.z(); ++k) {
    for (int j = box.min.y(); j <= box.max.y(); ++j) {
      for (int i = box.min.x(); i <= box.max.x(); ++i) {
        const Eigen::Vector3d local = pose.inverse_apply(geometry.centre({i, j, k}));
        if (inside(local)) cells.push_back(static_cast<std::uint32_t>(geometry.index(i, j, k)));
      }
    }
  }
  return cells;
}

std::vector<std::uint32_t> voxelize_mesh(const TriangleMesh& mesh, const Pose& pose,
                                         const GridGeometry& geometry) {
  std::vector<Eigen::Vector3d> world(mesh.vertices.size());
  Eigen::AlignedBox3d bounds;
  for (std::size_t i = 0; i < world.size(); ++i) {
    world[i] = pose.apply(mesh.vertices[i]);
    bounds.extend(world[i]);
  }
  std::vector<std::uint32_t> cells;
  const CellBox box = CellBox::covering(geometry, bounds);
  if (box.empty()) return cells;
  const int nx = box.sizes().x(), ny = box.sizes().y();
  const double r = geometry.resolution();
  const double nudge_x = 1e-6 * r, nudge_y = 1.3e-6 * r;

  // Bin triangles by the columns their xy-bounds cover.
  std::vector<std::vector<int>> bins(static_cast<std::size_t>(nx) * ny);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    Eigen::AlignedBox3d tb;
    for (int c = 0; c < 3; ++c) tb.extend(world[mesh.triangles[t][c]]);
    tb.min().z() = bounds.min().z();
    tb.max().z() = bounds.max().z();
    const CellBox cover = CellBox::covering(geometry, tb);
    for (int j = std::max(cover.min.y(), box.min.y()); j <= std::min(cover.max.y(), box.max.y());
         ++j) {
      for (int i = std::max(cover.min.x(), box.min.x()); i <= std::min(cover.max.x(), box.max.x());
           ++i) {
        bins[(j - box.min.y()) * nx + (i - box.min.x())].push_back(static_cast<int>(t));
      }
    }
  }

  std::vector<double> hits;
  for (int j = box.min.y(); j <= box.max.y(); ++j) {
    for (int i = box.min.x(); i <= box.max.x(); ++i) {
      const Eigen::Vector3d c = geometry.centre({i, j, 0});
      const double px = c.x() + nudge_x, py = c.y() + nudge_y;
      hits.clear();
      for (int t : bins[(j - box.min.y()) * nx + (i - box.min.x())]) {
        const Eigen::Vector3d& a = world[mesh.triangles[t][0]];
        const Eigen::Vector3d& b = world[mesh.triangles[t][1]];
        const Eigen::Vector3d& d = world[mesh.triangles[t][2]];
        const double det = (b.x() - a.x()) * (d.y() - a.y()) - (d.x() - a.x()) * (b.y() - a.y());
        if (det == 0) continue;
        const double u = ((px - a.x()) * (d.y() - a.y()) - (d.x() - a.x()) * (py - a.y())) / det;
        const double v = ((b.x() - a.x()) * (py - a.y()) - (px - a.x()) * (b.y() - a.y())) / det;
        if (u < 0 || v < 0 || u + v > 1) continue;
        hits.push_back(a.z() + u * (b.z() - a.z()) + v * (d.z() - a.z()));
      }
      std::sort(hits.begin(), hits.end());
      // Even-odd: centres between hits 2m and 2m+1 are inside.
      for (std::size_t h = 0; h + 1 < hits.size(); h += 2) {
        const double lo = (hits[h] - geometry.origin().z()) / r - 0.5;
        const double hi = (hits[h + 1] - geometry.origin().z()) / r - 0.5;
        const int k0 = std::max(box.min.z(), static_cast<int>(std::ceil(lo)));
        const int k1 = std::min(box.max.z(), static_cast<int>(std::floor(hi)));
        for (int k = k0; k <= k1; ++k) {
          cells.push_back(static_cast<std::uint32_t>(geometry.index(i, j, k)));
        }
      }
    }
  }
  std::sort(cells.begin(), cells.end());
  return cells;
}

}  // namespace

std::vector<std::uint32_t> voxelize(const Shape& shape, const Pose& pose,
                                    const GridGeometry& geometry) {
  if (const auto* mesh = std::get_if<MeshShape>(&shape)) {
    return voxelize_mesh(mesh->mesh, pose, geometry);
  }
  return voxelize_analytic(shape, pose, geometry, [&](const Eigen::Vector3d& local) {
    return shape_contains(shape, local);
  });
}

}  // namespace sensei::engine
