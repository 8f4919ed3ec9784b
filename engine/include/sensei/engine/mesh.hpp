#pragma once
/// \file
/// \brief Closed triangle meshes loaded through assimp (OBJ, STL, PLY, glTF and the other formats
/// assimp reads).

#include <Eigen/Geometry>
#include <optional>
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

/// The mesh file formats Sensei reads (assimp's importers for them), by file extension, lower
/// case: obj, stl, ply, off, gltf, glb, dae. Other formats are refused: their headers' declared
/// counts are not checked before assimp allocates.
const std::vector<std::string>& mesh_file_extensions();

/// The length units a mesh file's coordinates may be in: "m", "cm", "mm", "um".
const std::vector<std::string>& mesh_units();
/// Metres per `unit` (one of mesh_units()), or nullopt for any other string.
std::optional<double> metres_per_unit(const std::string& unit);

/// At most this many triangles in one mesh file (after triangulation).
inline constexpr std::size_t kMaxMeshTriangles = 4000000;

/// \brief What load_mesh learnt about a file besides its geometry.
struct MeshFileFacts {
  std::string format;  ///< the file's extension, lower case (one of mesh_file_extensions())
  /// Metres per file unit as the file itself states it (Collada's `<unit meter=...>`); load_mesh
  /// does not apply it. Nullopt when the format states none.
  std::optional<double> declared_unit;
};

/// Loads every mesh in `file` into one TriangleMesh (vertices welded, faces triangulated, node
/// transforms of the file applied), coordinates multiplied per axis by `scale`. Nothing else
/// rescales or rotates them: Collada's unit and up axis are ignored (`facts->declared_unit`
/// reports the unit). Before assimp reads the file, it must be a regular file of at most
/// kMaxMeshFileBytes with one of mesh_file_extensions(), and the element counts its header
/// declares (OFF, PLY, binary STL, Collada) must fit in its size and below 2^28.
///
/// Throws InputError naming the file (and the header field) when any of that fails, when assimp
/// cannot read it, when it holds no triangles or more than `max_triangles` faces (counted before
/// they are copied), or when it is not closed (voxelisation needs an inside). Fills `facts` when
/// given.
TriangleMesh load_mesh(const std::string& file, const Eigen::Vector3d& scale,
                       MeshFileFacts* facts = nullptr,
                       std::size_t max_triangles = kMaxMeshTriangles);

}  // namespace sensei::engine
