// BIT*: OMPL's batch informed trees (k-nearest), searched in order of heuristic cost; a batch
// planner (its goal region draws the goal states up front, its objective has no edge cap).

#include <ompl/geometric/planners/informedtrees/BITstar.h>

#include <memory>

#include "planner_entry.hpp"

namespace sensei::planning::detail {

void register_planner_bitstar(PlannerRegistry& registry) {
  PlannerEntry e;
  e.info.name = "bitstar";
  e.info.help = "OMPL's BIT*: batches of samples searched in order of heuristic cost";
  e.info.benchmark_name = "sensei_BITstar";
  e.info.batch = true;
  e.make = [](const PlannerBuild& b) {
    auto bit = std::make_shared<ompl::geometric::BITstar>(b.si, "kBITstar");  // k-nearest BIT*
    bit->setSamplesPerBatch(b.settings.batch_samples);
    // OMPL 1.5.2's BIT* can prune the start and goal of a direct start-to-goal solution and then
    // dereference them when publishing it (fixed upstream in OMPL 1.7): no graph pruning.
    bit->setPruning(false);
    const ompl::geometric::BITstar* p = bit.get();
    QueryPlanner q;
    q.progress = {[p] { return p->bestCost().value(); }, [p] { return p->numIterations(); }};
    q.planner = bit;
    return q;
  };
  registry.add(std::move(e));
}

}  // namespace sensei::planning::detail
