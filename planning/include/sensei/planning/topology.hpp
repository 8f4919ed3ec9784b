#pragma once
/// \file
/// \brief Topological invariants of a voxel object (seed Sec. 4.4): the counts behind the
/// planner's puncture (new hole), cut (new component) and void checks, exact on every voxel set.
///
/// Convention: the object's cells are 6-connected (cells sharing a face touch; cells meeting only
/// along an edge or at a corner do not), and its complement is 26-connected, the pairing under
/// which a digital object has a well-defined topology. The object is then the cubical complex
/// whose vertices are its cells, whose edges join 6-adjacent cells, whose squares are 2 x 2
/// blocks of cells in a plane and whose cubes are 2 x 2 x 2 blocks. Its Euler characteristic
/// chi = vertices - edges + squares - cubes equals b0 - b1 + b2 (components - holes + voids).
/// Components and voids are counted directly, so holes = components + voids - chi. Unlike a
/// surface-genus formula, this holds on sets that are not well-composed (edge and corner
/// contacts), and chi changes locally (O(1) per removed cell, incremental_topology.hpp).
///
/// This is the from-scratch count; the planner's incremental form must agree with it.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace sensei::planning {

/// \brief Invariants of the voxels marked in an occupancy grid.
struct TopologyCounts {
  int components = 0;  ///< 6-connected components of the object's voxels (b0)
  int holes = 0;       ///< independent tunnels through the object (b1): components + voids - euler
  int voids = 0;       ///< enclosed cavities: 26-connected components of the complement that do
                       ///< not reach the outside (b2)
  long euler = 0;      ///< chi of the object's cubical complex (see the file comment)
};

/// The change of the Euler characteristic when one cell is removed from the object, given the
/// occupancy of its 3 x 3 x 3 neighbourhood (`around[dz + 1][dy + 1][dx + 1]`, the centre
/// occupied): -1 + (6-neighbours) - (2 x 2 squares through the cell) + (2 x 2 x 2 blocks).
long euler_change_on_removal(const bool (&around)[3][3][3]);

/// Counts the invariants of the cells with `occupied[index] != 0` in a grid of `dims` cells
/// (x fastest). Cells outside the grid count as empty and reach the outside. Time and memory
/// linear in the cell count.
TopologyCounts count_topology(const Eigen::Vector3i& dims,
                              const std::vector<std::uint8_t>& occupied);

}  // namespace sensei::planning
