#pragma once
/// \file
/// \brief Closed triangle meshes loaded through assimp (OBJ, STL, PLY, glTF and the other formats
/// assimp reads).

#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace sensei::engine {

/// \brief An indexed triangle mesh; coordinates in metres in the mesh's own frame.
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;  ///< indices into `vertices`, counter-clockwise outward

  /// Signed enclosed volume (m^3); positive for outward-facing triangles.
  double signed_volume() const;
  /// Number of edges not shared by exactly two triangles (0 for a closed, manifold surface).
  std::size_t open_edge_count() const;
};

/// Loads every mesh in `file` into one TriangleMesh (vertices welded, faces triangulated), scaled
/// per axis by `scale`. Throws InputError naming the file when it cannot be read, holds no
/// triangles, or is not closed (voxelisation needs an inside).
TriangleMesh load_mesh(const std::string& file, const Eigen::Vector3d& scale);

}  // namespace sensei::engine
