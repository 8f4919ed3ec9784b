#pragma once
/// \file
/// \brief The planners plan() can run (PlanSettings::planner), by name. Each planner lives in its
/// own file under planning/src/planners/ and registers an entry there; commands take their
/// choices and help text from this list, so adding a planner touches only its file and the
/// build file (planning/CMakeLists.txt, SENSEI_PLANNERS).

#include <string>
#include <vector>

namespace sensei::planning {

/// \brief What the code asks of a planner besides building it.
struct PlannerInfo {
  std::string name;  ///< as PlanSettings::planner and `--planner` take it, e.g. "rrtstar"
  std::string help;  ///< one line for a command's help
  /// Prefix of its benchmark configuration names (OMPL's logs), e.g. "sensei_RRTstar".
  std::string benchmark_name;
  /// Batch planner (BIT*-style): its goal region draws PlanSettings::goal_samples states up
  /// front, and its objective has no edge-length cap and a whole-path heuristic.
  bool batch = false;
  /// Takes PlanSettings::rewire_factor (RRT*'s k-nearest neighbour factor).
  bool rewire_factor = false;
};

/// Every registered planner, in the build file's order (the first is the default, "rrtstar").
const std::vector<PlannerInfo>& registered_planners();

/// The planners' names in registry order.
std::vector<std::string> planner_names();

/// The names joined by ", " (for help texts and errors).
std::string planner_name_list();

/// The planner called `name`, or nullptr.
const PlannerInfo* find_planner(const std::string& name);

/// The planner called `name`. Throws std::invalid_argument "unknown planner 'x' (known: ...)"
/// naming every registered planner when there is none.
const PlannerInfo& planner_info(const std::string& name);

}  // namespace sensei::planning
