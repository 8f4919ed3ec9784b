#include "sensei/engine/tet_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <unordered_map>

namespace sensei::engine {
namespace {

double signed_volume(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                     const Eigen::Vector3d& d) {
  return (b - a).dot((c - a).cross(d - a)) / 6.0;
}

}  // namespace

double TetMesh::tet_volume(std::size_t t, const std::vector<Eigen::Vector3d>& positions) const {
  const auto& q = tets[t];
  return signed_volume(positions[q[0]], positions[q[1]], positions[q[2]], positions[q[3]]);
}

double TetMesh::volume() const {
  double v = 0.0;
  for (std::size_t t = 0; t < tets.size(); ++t) v += tet_volume(t, nodes);
  return v;
}

TetMesh tetrahedralize(const Shape& shape, const Pose& pose, double spacing,
                       const std::vector<FixedRegion>& fixed) {
  // The shape's local bounding box.
  const Eigen::AlignedBox3d local = shape_bounds(shape, Pose{});
  const Eigen::Vector3d extent = local.sizes();
  Eigen::Vector3i cubes;
  Eigen::Vector3d step;
  for (int a = 0; a < 3; ++a) {
    cubes[a] = std::max(1, static_cast<int>(std::lround(extent[a] / spacing)));
    step[a] = extent[a] / cubes[a];
  }
  // A frustum's lattice is its bounding box's lattice squeezed onto the frustum (x and y scaled
  // by the cross-section's extents at each height), so its slanted sides are meshed exactly
  // rather than as a staircase; every lattice cube then lies inside.
  const auto* frustum = std::get_if<FrustumShape>(&shape);
  auto lattice_point = [&](const Eigen::Vector3i& p) {
    Eigen::Vector3d l = local.min() + p.cast<double>().cwiseProduct(step);
    if (frustum) {
      const Eigen::Vector2d scale = frustum->extents_at(l.z()).cwiseQuotient(extent.head<2>());
      l.head<2>() = l.head<2>().cwiseProduct(scale);
    }
    return l;
  };

  TetMesh mesh;
  std::unordered_map<long, int> node_of;  // lattice point key -> node index
  const long nx = cubes.x() + 1, ny = cubes.y() + 1;
  auto node = [&](const Eigen::Vector3i& p) {
    const long key = p.x() + nx * (p.y() + ny * static_cast<long>(p.z()));
    auto [it, inserted] = node_of.emplace(key, static_cast<int>(mesh.nodes.size()));
    if (inserted) {
      const Eigen::Vector3d l = lattice_point(p);
      mesh.nodes.push_back(pose.apply(l));
      bool pinned = false;
      for (const auto& f : fixed) {
        const Eigen::Vector3d& q = f.frame == RegionFrame::kWorld ? mesh.nodes.back() : l;
        pinned =
            pinned || ((q.array() >= f.min.array()).all() && (q.array() <= f.max.array()).all());
      }
      mesh.fixed.push_back(pinned ? 1 : 0);
    }
    return it->second;
  };

  // The six tetrahedra of a cube: paths from corner 000 to 111 through one axis at a time.
  static constexpr int kPermutations[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2},
                                              {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (int k = 0; k < cubes.z(); ++k) {
    for (int j = 0; j < cubes.y(); ++j) {
      for (int i = 0; i < cubes.x(); ++i) {
        const Eigen::Vector3i corner(i, j, k);
        const Eigen::Vector3d centre = lattice_point(corner) + 0.5 * step;
        if (!frustum && !shape_contains(shape, centre)) continue;
        for (const auto& perm : kPermutations) {
          Eigen::Vector3i p = corner;
          std::array<int, 4> tet;
          tet[0] = node(p);
          for (int s = 0; s < 3; ++s) {
            p[perm[s]] += 1;
            tet[s + 1] = node(p);
          }
          if (signed_volume(mesh.nodes[tet[0]], mesh.nodes[tet[1]], mesh.nodes[tet[2]],
                            mesh.nodes[tet[3]]) < 0) {
            std::swap(tet[2], tet[3]);
          }
          mesh.tets.push_back(tet);
        }
      }
    }
  }

  // Boundary faces: used by one tetrahedron only; wound so the normal points away from the
  // tetrahedron's fourth node.
  std::map<std::array<int, 3>, std::pair<int, std::array<int, 4>>> faces;
  for (const auto& tet : mesh.tets) {
    static constexpr int kFace[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
    for (int f = 0; f < 4; ++f) {
      std::array<int, 3> face = {tet[kFace[f][0]], tet[kFace[f][1]], tet[kFace[f][2]]};
      std::array<int, 3> key = face;
      std::sort(key.begin(), key.end());
      auto& entry = faces[key];
      ++entry.first;
      entry.second = {face[0], face[1], face[2], tet[f]};
    }
  }
  for (const auto& [key, entry] : faces) {
    if (entry.first != 1) continue;
    const auto& f = entry.second;
    std::array<int, 3> face = {f[0], f[1], f[2]};
    const Eigen::Vector3d n = (mesh.nodes[face[1]] - mesh.nodes[face[0]])
                                  .cross(mesh.nodes[face[2]] - mesh.nodes[face[0]]);
    if (n.dot(mesh.nodes[f[3]] - mesh.nodes[face[0]]) > 0) std::swap(face[1], face[2]);
    mesh.boundary_faces.push_back(face);
  }
  return mesh;
}

}  // namespace sensei::engine
