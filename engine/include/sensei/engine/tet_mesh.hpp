#pragma once
/// \file
/// \brief Tetrahedral meshes of deformable objects for the soft-body simulation: a regular lattice
/// in the object's own frame, every lattice cube whose centre is inside the shape cut into six
/// tetrahedra along its main diagonal (Kuhn / Freudenthal), which conform across cube faces.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "sensei/engine/scene.hpp"

namespace sensei::engine {

/// \brief A tetrahedral mesh in world coordinates (m).
struct TetMesh {
  std::vector<Eigen::Vector3d> nodes;
  std::vector<std::array<int, 4>> tets;  ///< node indices, positive orientation
  /// Faces used by exactly one tetrahedron, wound counter-clockwise seen from outside.
  std::vector<std::array<int, 3>> boundary_faces;
  std::vector<std::uint8_t> fixed;  ///< per node: 1 when the scene pins it

  /// Total volume of the tetrahedra (m^3).
  double volume() const;
  /// Signed volume of tetrahedron `t` (m^3) with nodes at `positions` (same indexing as nodes).
  double tet_volume(std::size_t t, const std::vector<Eigen::Vector3d>& positions) const;
};

/// Tetrahedralises `shape` placed at `pose`. The lattice spans the shape's local bounding box with
/// round(extent / spacing) cubes per axis (at least 1), so a box is meshed exactly; `spacing` > 0
/// is the target edge (m). Nodes whose position lies in one of `fixed` (inclusive boxes, each in
/// its frame: the shape's local one, or the world's after `pose`) are marked fixed. An empty mesh
/// means the shape holds no lattice cube centre. A frustum's lattice is squeezed onto it (x, y
/// scaled with the cross-section at each height), so its slanted faces are exact and every cube is
/// kept.
TetMesh tetrahedralize(const Shape& shape, const Pose& pose, double spacing,
                       const std::vector<FixedRegion>& fixed);

}  // namespace sensei::engine
