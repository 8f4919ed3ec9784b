#pragma once
// A registered planner's entry (internal to planning/): its facts (PlannerInfo) and the factory
// that builds its OMPL planner for a query. Every planner file under src/planners/ defines
// `void register_planner_<name>(PlannerRegistry&)`; the generated planner_list.cpp calls each one
// listed in SENSEI_PLANNERS (planning/CMakeLists.txt), in that order.

#include <ompl/base/Planner.h>
#include <ompl/base/SpaceInformation.h>

#include <functional>
#include <vector>

#include "sensei/planning/planner.hpp"
#include "sensei/planning/planner_registry.hpp"

namespace sensei::planning::detail {

// The running planner as plan()'s stop condition sees it.
struct PlannerProgress {
  std::function<double()> best_cost;     // the objective of the best path so far (inf: none)
  std::function<unsigned()> iterations;  // iterations so far
};

// A query's planner, set up but for its problem.
struct QueryPlanner {
  ompl::base::PlannerPtr planner;
  PlannerProgress progress;
  // Fills the planner's own counters of a finished query (edge costs, informed rejections);
  // empty when it has none.
  std::function<void(PlanResult&)> counters;
};

// What a factory builds a planner from: the query's space, its settings and the edge range
// (state-space distance, > 0).
struct PlannerBuild {
  const ompl::base::SpaceInformationPtr& si;
  const PlanSettings& settings;
  double range;
};

struct PlannerEntry {
  PlannerInfo info;
  std::function<QueryPlanner(const PlannerBuild&)> make;
};

class PlannerRegistry {
 public:
  // Throws std::logic_error on an empty or repeated name or an empty help.
  void add(PlannerEntry entry);
  const std::vector<PlannerEntry>& entries() const { return entries_; }

 private:
  std::vector<PlannerEntry> entries_;
};

// The registry, filled on first use from the build file's list.
const PlannerRegistry& planner_registry();

// The entry called `name`; throws as planner_info does.
const PlannerEntry& planner_entry(const std::string& name);

// Defined in the generated planner_list.cpp: calls every planner's register function.
void register_all_planners(PlannerRegistry& registry);

}  // namespace sensei::planning::detail
