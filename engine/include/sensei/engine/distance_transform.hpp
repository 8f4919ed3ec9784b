#pragma once
/// \file
/// \brief Exact Euclidean distance transforms and signed distance fields on voxel grids
/// (Felzenszwalb & Huttenlocher's separable lower-envelope algorithm, linear in the cell count).

#include <cstdint>
#include <vector>

#include "sensei/engine/voxel_grid.hpp"

namespace sensei::engine {

/// Value that stands for "no seed anywhere" in squared distance transforms (cells^2).
constexpr float kNoSeedDistance = 1e20f;

/// For every cell of a grid of `dims`, the exact squared Euclidean distance (in cells^2, between
/// cell centres) to the nearest cell with `seeds[index] != 0`; kNoSeedDistance when there is none.
/// `seeds` has one entry per cell (x fastest). Deterministic; runs in parallel over grid lines.
std::vector<float> squared_distance_transform(const Eigen::Vector3i& dims,
                                              const std::vector<std::uint8_t>& seeds);

/// \brief Signed distance field (m) of the cells with `filled[index] != 0`, positive in free
/// space: a free cell holds (distance to the nearest filled cell centre - half a cell), a filled
/// cell -(distance to the nearest free cell centre - half a cell). So the zero level lies on the
/// voxelised boundary, and |value| is within sqrt(3)/2 cell of the distance from the cell centre to
/// that boundary. With nothing filled every cell holds +infinity; with everything filled,
/// -infinity.
Grid3<float> signed_distance_field(const GridGeometry& geometry,
                                   const std::vector<std::uint8_t>& filled);

}  // namespace sensei::engine
