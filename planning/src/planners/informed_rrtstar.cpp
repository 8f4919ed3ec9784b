// Informed RRT*: the default RRT* with informed (rejection) sampling once a path exists
// (lazy_rrtstar.hpp).

#include <memory>

#include "planner_entry.hpp"

namespace sensei::planning::detail {

QueryPlanner make_lazy_rrtstar(const PlannerBuild& b, bool informed);  // rrtstar.cpp

void register_planner_informed_rrtstar(PlannerRegistry& registry) {
  PlannerEntry e;
  e.info.name = "informed-rrtstar";
  e.info.help = "RRT* with informed (rejection) sampling once a path exists";
  e.info.benchmark_name = "sensei_InformedRRTstar";
  e.info.rewire_factor = true;
  e.make = [](const PlannerBuild& b) { return make_lazy_rrtstar(b, true); };
  registry.add(std::move(e));
}

}  // namespace sensei::planning::detail
