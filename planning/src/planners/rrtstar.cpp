// RRT* (seed Sec. 4.4), the default planner: OMPL's k-nearest RRT* with lazy edge costs
// (lazy_rrtstar.hpp).

#include <memory>

#include "../lazy_rrtstar.hpp"
#include "planner_entry.hpp"

namespace sensei::planning::detail {

// The RRT* family's planner: LazyRRTstar with the query's goal bias, rewire factor and range.
QueryPlanner make_lazy_rrtstar(const PlannerBuild& b, bool informed) {
  const PlanSettings& settings = b.settings;
  auto rrt = std::make_shared<LazyRRTstar>(b.si, settings.seed * 4 + 3, settings.lazy_edge_costs,
                                           informed);
  rrt->setGoalBias(settings.goal_bias);
  rrt->setRewireFactor(settings.rewire_factor);
  rrt->setRange(b.range);
  const LazyRRTstar* r = rrt.get();
  QueryPlanner q;
  q.progress = {[r] { return r->bestCost().value(); }, [r] { return r->numIterations(); }};
  q.counters = [r](PlanResult& result) {
    result.edge_costs = r->costed();
    result.edge_costs_skipped = r->skipped();
    result.informed_rejections = r->informed_rejections();
  };
  q.planner = rrt;
  return q;
}

void register_planner_rrtstar(PlannerRegistry& registry) {
  PlannerEntry e;
  e.info.name = "rrtstar";
  e.info.help = "RRT* (the seed's), with lazy edge costs";
  e.info.benchmark_name = "sensei_RRTstar";
  e.info.rewire_factor = true;
  e.make = [](const PlannerBuild& b) { return make_lazy_rrtstar(b, false); };
  registry.add(std::move(e));
}

}  // namespace sensei::planning::detail
