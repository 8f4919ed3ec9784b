#pragma once
/// \file
/// \brief Topological invariants of a voxel object (Chen & Rong, "Linear time recognition
/// algorithms for topological invariants in 3D", ICPR 2008; seed Sec. 4.4): the
/// counts behind the planner's puncture (new hole), cut (new component) and void checks.
///
/// This is the from-scratch count; the planner's incremental form must agree with it.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace sensei::planning {

/// \brief Invariants of the voxels marked in an occupancy grid.
struct TopologyCounts {
  int components = 0;  ///< 6-connected components of the object's voxels
  int surfaces = 0;    ///< connected components of the surface graph (outer surfaces + cavities)
  int holes = 0;       ///< total genus of all surfaces (tunnels through the object)
  int voids = 0;       ///< enclosed cavities: surfaces - components
  long m3 = 0, m5 = 0, m6 = 0;  ///< surface points of degree 3, 5 and 6
};

/// Counts the invariants of the cells with `occupied[index] != 0` in a grid of `dims` cells
/// (x fastest). Surface points are cell-corner lattice points; a lattice edge is a surface edge
/// when the 4 cells around it are neither all occupied nor all empty; a point's degree is its
/// number of surface edges. Per closed surface, genus = 1 + (M5 + 2 M6 - M3) / 8; summed over
/// `surfaces` surfaces the formula gives holes - (surfaces - 1), which is corrected here.
/// Cells outside the grid count as empty. Time and memory linear in the cell count.
TopologyCounts count_topology(const Eigen::Vector3i& dims,
                              const std::vector<std::uint8_t>& occupied);

}  // namespace sensei::planning
