#pragma once
/// \file
/// \brief Voxelisation of shapes: which grid cells a placed shape fills.

#include <cstdint>
#include <vector>

#include "sensei/engine/scene.hpp"
#include "sensei/engine/voxel_grid.hpp"

namespace sensei::engine {

/// The linear indices (ascending) of the cells of `geometry` whose centres lie inside `shape`
/// placed at `pose`. Cells outside the grid are ignored. Boxes and extruded polygons are tested
/// analytically per cell; meshes by even-odd crossing counts along grid columns (z), with the
/// columns nudged by 1e-6 cell so rays do not graze grid-aligned vertices.
std::vector<std::uint32_t> voxelize(const Shape& shape, const Pose& pose,
                                    const GridGeometry& geometry);

}  // namespace sensei::engine
