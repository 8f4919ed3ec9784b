#pragma once
/// \file
/// \brief The part of planning that depends only on the voxel model, built once and shared by
/// every plan, refinement and path check on it.

#include <memory>

#include "sensei/engine/deformation_cost.hpp"
#include "sensei/planning/incremental_topology.hpp"

namespace sensei::planning {

/// \brief A deformation cost together with the rest topology of its model's objects (each
/// object's box and from-scratch hole, void and component counts, TopologyBaseline). Building
/// one costs O(grid) plus a count over every object's box (about 0.6 s on cube6 at 5 mm); every
/// plan() on it then starts its puncture checker without recounting. Immutable after
/// construction, so one model may serve plans on several threads.
class PlanningModel {
 public:
  /// \param cost must outlive this object (and so must its voxel model)
  explicit PlanningModel(const engine::DeformationCost& cost);

  const engine::DeformationCost& cost() const { return cost_; }
  const std::shared_ptr<const TopologyBaseline>& topology() const { return topology_; }

 private:
  const engine::DeformationCost& cost_;
  std::shared_ptr<const TopologyBaseline> topology_;
};

}  // namespace sensei::planning
