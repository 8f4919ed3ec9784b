#pragma once
// Checks of a mesh file made before assimp reads it: the declared element counts in its header
// against what its size can hold, so that a malformed header is refused before any allocation.

#include <cstdint>
#include <string>

namespace sensei::engine::detail {

/// The largest element count any header may declare (vertices, faces, triangles, array values):
/// more would not be a mesh Sensei can voxelise (load_mesh caps triangles at kMaxMeshTriangles).
inline constexpr std::uint64_t kMaxDeclaredCount = 1ull << 28;

/// Throws InputError naming `file` and the header field (e.g. "header: element vertex") when the
/// header of a file in `format` ("off", "ply", "stl", "dae"; OBJ, glTF and GLB have no declared
/// counts that assimp trusts) declares more elements than its `size` bytes can hold, a count
/// above `max_count`, or cannot be read; and when a glTF file's external buffer (`buffers[i].uri`)
/// is not a regular file within kMaxMeshFileBytes. Reads at most the header (OFF, PLY, STL) or
/// the file once (Collada, glTF).
void check_declared_counts(const std::string& file, const std::string& format, std::uintmax_t size,
                           std::uint64_t max_count);

}  // namespace sensei::engine::detail
