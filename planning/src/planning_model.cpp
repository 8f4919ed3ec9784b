#include "sensei/planning/planning_model.hpp"

namespace sensei::planning {

PlanningModel::PlanningModel(const engine::DeformationCost& cost)
    : cost_(cost),
      topology_(std::make_shared<const TopologyBaseline>(
          cost.model().grid().dims(), cost.model().owners().values().data(),
          static_cast<int>(cost.model().object_count()))) {}

}  // namespace sensei::planning
