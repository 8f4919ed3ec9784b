#pragma once
/// \file
/// \brief Planner benchmarks: planner configurations x tasks x seeds on one voxel model, each
/// run with the same objective, validity, puncture and cut checks as plan(), and the results
/// written in OMPL's benchmark log format (one log per task, read by OMPL's
/// ompl_benchmark_statistics.py and Planner Arena).

#include <cstdint>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include "sensei/engine/task.hpp"
#include "sensei/planning/planner.hpp"
#include "sensei/planning/planning_model.hpp"

namespace sensei::planning {

/// \brief One planner configuration: a name (no whitespace, e.g. "RRTstar_s1.1") and the
/// settings of every run (the seed is replaced per run).
struct PlannerConfig {
  std::string name;
  PlanSettings settings;
};

/// \brief One run: configuration `planner` on task `task` with `seed`.
struct BenchmarkRun {
  std::size_t planner = 0;  ///< index into the configurations
  std::size_t task = 0;     ///< index into the tasks
  std::uint32_t seed = 0;
  PlanResult result;
  double wall_s = 0.0;  ///< the whole plan() call, setup and recheck included (s)
};

/// Runs every configuration on every task with every seed (configurations innermost, so a slow
/// machine phase hits all alike), calling `progress(run, total)` after each. Deterministic for
/// iteration-capped settings. Throws std::invalid_argument when a list is empty or a
/// configuration name is empty or holds whitespace.
std::vector<BenchmarkRun> run_planner_benchmark(
    const PlanningModel& model, const std::vector<engine::DemonstrationTask>& tasks,
    const std::vector<PlannerConfig>& planners, const std::vector<std::uint32_t>& seeds,
    const std::vector<double>& sensitivities,
    const std::function<void(const BenchmarkRun&, std::size_t total)>& progress = {});

/// \brief What the log's preamble states besides the runs.
struct BenchmarkLogInfo {
  std::string experiment;  ///< experiment name (a task's name, say)
  std::string version;     ///< "sensei 0.1.0"-style library and version, split at " version "
  std::string host;
  std::string date;   ///< start of the experiment, e.g. ISO 8601
  std::string setup;  ///< free text (scene, task, sensitivities); lines kept as they are
  std::uint32_t first_seed = 0;
  double time_limit = 0.0;    ///< s per run
  double memory_limit = 0.0;  ///< MB per run (not enforced: 0 when none)
  double total_time = 0.0;    ///< s spent on the experiment's runs
};

/// Writes OMPL's benchmark log for the runs of task `task` (every configuration, in
/// configuration order). Per run: time REAL (RRT* seconds), solved BOOLEAN, cost REAL (path cost
/// under the planning sensitivities, S x m^3), true cost REAL (under the scene's truth, empty
/// without one), iterations INTEGER, graph states INTEGER, sweeps INTEGER, edges checked INTEGER,
/// solution length REAL (m), seed INTEGER; progress: time REAL and best cost REAL (RRT*'s
/// objective each time it improved, samples "t,c," each ended by ';'). Unsolved runs leave the
/// cost fields empty.
void write_ompl_benchmark_log(std::ostream& out, const BenchmarkLogInfo& info,
                              const std::vector<PlannerConfig>& planners,
                              const std::vector<BenchmarkRun>& runs, std::size_t task);

}  // namespace sensei::planning
