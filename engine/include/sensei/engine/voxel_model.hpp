#pragma once
/// \file
/// \brief The voxel model of a scene (the DVXL representation of the seed's ref. [16]):
/// which object owns each cell, its deformability D and sensitivity S, signed distance fields of
/// the environment and of each object, and the object adjacency graph.

#include <array>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#include "sensei/engine/probe_rasterizer.hpp"
#include "sensei/engine/scene.hpp"
#include "sensei/engine/voxel_grid.hpp"

namespace sensei::engine {

/// What a cell of the model holds.
enum class Material : std::uint8_t { kFree, kDeformable, kRigid };

/// \brief The voxels of one object or obstacle in the scene grid.
struct BodyVoxels {
  std::vector<std::uint32_t> cells;  ///< ascending linear indices into the scene grid
  CellBox box;                       ///< tight box of those cells
  double cell_volume = 0.0;          ///< m^3 per cell
  double volume() const { return cell_volume * static_cast<double>(cells.size()); }
};

/// \brief Two deformable objects whose voxels come within the scene's adjacency gap.
struct AdjacentPair {
  int a = 0, b = 0;  ///< object indices, a < b
  double gap = 0.0;  ///< smallest distance between their voxel centres (m)
};

/// The grid a VoxelModel of `scene` uses: cells of `voxel_size` covering all material plus the
/// scene's `grid_margin` (planar scenes: exactly the workspace's z range), without voxelising.
/// Throws InputError (naming the scene file and `voxel_size`) when it would exceed the cell limit
/// (4e8 cells) or when its distance fields would need more than 8 GiB (15 bytes per cell plus 4
/// per object), before anything is allocated.
GridGeometry voxel_grid_geometry(const Scene& scene);

/// \brief A scene voxelised at its `voxel_size`. Immutable once built; safe to share between
/// threads (the SDFs are computed on first use under a lock).
///
/// Owner ids, one byte per cell: 0 = free space, 1..n = deformable object (index + 1),
/// n+1..n+m = rigid obstacle (index + n + 1).
class VoxelModel {
 public:
  /// Voxelises every object and obstacle of `scene` into one grid covering all material plus the
  /// scene's `grid_margin` (planar scenes: exactly the workspace's z range), then computes the
  /// adjacency graph.
  /// Throws InputError (naming the scene file and the object) when bodies overlap, a body fills
  /// no voxel, or the grid would be too large for memory.
  explicit VoxelModel(const Scene& scene);
  VoxelModel(const VoxelModel&) = delete;
  VoxelModel& operator=(const VoxelModel&) = delete;

  const Scene& scene() const { return scene_; }
  const GridGeometry& grid() const { return owners_.geometry(); }
  /// Owner id of every cell (see class comment).
  const Grid3<std::uint8_t>& owners() const { return owners_; }
  std::size_t object_count() const { return scene_.objects.size(); }

  Material material_of_owner(std::uint8_t owner) const {
    if (owner == 0) return Material::kFree;
    return owner <= scene_.objects.size() ? Material::kDeformable : Material::kRigid;
  }
  /// Object index of a deformable owner id (owner - 1); -1 for free or rigid.
  int object_of_owner(std::uint8_t owner) const {
    return material_of_owner(owner) == Material::kDeformable ? owner - 1 : -1;
  }
  /// D of the material of each owner id: 1 for free space (DVXL), the object's D, 0 rigid.
  const std::array<double, 256>& owner_deformability() const { return owner_deformability_; }

  /// D at a cell (1 in free space, 0 in rigid material).
  double deformability_at(std::size_t cell) const { return owner_deformability_[owners_[cell]]; }
  /// Ground-truth S at a cell: 0 in free space; the owning object's S when the scene gives one.
  std::optional<double> sensitivity_at(std::size_t cell) const;

  /// Voxels of deformable object `i` / rigid obstacle `j`.
  const BodyVoxels& object_voxels(int i) const { return bodies_[i]; }
  const BodyVoxels& obstacle_voxels(int j) const { return bodies_[scene_.objects.size() + j]; }

  /// SDF (m, positive in free space) of all material, deformable and rigid. See
  /// signed_distance_field() for the exact definition. Computed on first use, then cached.
  const Grid3<float>& environment_sdf() const;
  /// The distances to all material as the probe rasteriser's culling bounds (Clearance: one byte
  /// a cell and a coarse 8^3-block level); computed on first use from the squared distance
  /// transform of the material cells (not from environment_sdf(), whose inside it does not need),
  /// then cached, so every DeformationCost of this model shares one. Thread-safe.
  const Clearance& environment_clearance() const;
  /// SDF (m, negative inside) of deformable object `i` alone, on the cells of its box grown by
  /// object_sdf_margin() cells (clipped to the grid): a grid of its own, cells aligned with
  /// grid()'s, whose geometry() says where it lies. On those cells it equals the SDF over the
  /// whole grid bit for bit (every cell of the object and a layer of cells around it are inside,
  /// so no nearest cell lies outside). Computed on first use, then cached. Thread-safe.
  const Grid3<float>& object_sdf(int i) const;
  /// The cells object_sdf() reaches beyond its object's box: the scene's adjacency gap in cells
  /// (at least one) plus 3, so that a point within the adjacency gap of two objects lies in both
  /// fields with a neighbour cell on every side.
  int object_sdf_margin() const;

  /// Adjacent object pairs, sorted by (a, b); computed on first use (local distance transforms
  /// around each object, a fraction of a second on cube6), then cached. Thread-safe.
  const std::vector<AdjacentPair>& adjacency() const;

 private:
  void compute_adjacency() const;

  Scene scene_;
  Grid3<std::uint8_t> owners_;
  std::array<double, 256> owner_deformability_{};
  std::vector<BodyVoxels> bodies_;  // objects, then obstacles
  mutable std::once_flag environment_sdf_once_;
  mutable Grid3<float> environment_sdf_;
  mutable std::once_flag environment_clearance_once_;
  mutable Clearance environment_clearance_;
  mutable std::once_flag adjacency_once_;
  mutable std::vector<AdjacentPair> adjacency_;
  mutable std::mutex object_sdf_mutex_;
  mutable std::vector<std::unique_ptr<Grid3<float>>> object_sdfs_;
};

}  // namespace sensei::engine
