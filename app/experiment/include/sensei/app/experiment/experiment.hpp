#pragma once
/// \file
/// \brief The seed's experiments behind `sensei experiment` (seed Sec. 5; docs/experiments.md):
/// their options, run_experiment and merge_directories, shards and trial seeds. Formats:
/// docs/formats.md, "Experiment directory". The tables built from a run's rows are in
/// experiment_tables.hpp, the registry of experiments in experiment_registry.hpp.

#include <cstdint>
#include <string>
#include <vector>

namespace sensei::app::experiment {

/// \brief The options of `sensei experiment NAME` (experiment_command.cpp checks them).
struct ExperimentOptions {
  std::string name;
  int trials = 5;
  double time = 10.0;
  unsigned iterations = 0;
  std::uint32_t seed = 1;
  std::string shard = "0/1";
  std::string out;
  std::string sensitivities;
  std::string from_active;
  std::string scene;  // empty: cube6 (planar: planar5)
  std::vector<std::string> tasks;
  int samples = 100;
  bool videos = false;
  bool pictures = true;
  bool conservative = false;           // active: ask every adjacent pair once
  double offset = 0.01;                // generalize: target offset (m)
  double plan_margin = 0.0;            // plans: probe margin (m; < 0 one voxel; 0: the true probe)
  unsigned refine = 0;                 // plans and the oracle: refinement moves (0: off)
  int plan_rounds = 0;                 // learning: plan rounds (LearnOptions::plan_rounds)
  std::vector<std::string> scenarios;  // generalize: the scenarios to plan (empty: all)
  bool time_given = false;             // --time on the command line (active's default differs)
  int environments = 200;              // selectors: random environments per graph family
  int problems = 200;                  // coverage: synthetic problems per configuration
  int draws = 200;                     // coverage: bootstrap draws per problem
  double level = 0.9;                  // coverage: the intervals' coverage
  int planned_draws = 10;              // uncertainty: bootstrap draws planned per task
  double quantile = 0.95;              // uncertainty: the cautious plan's quantile
};

/// Runs the registered experiment `options.name` (experiment_registry.hpp) into `options.out`,
/// or the part of it that `options.shard` names, and writes its tables, plots and report
/// (docs/formats.md, "Experiment directory"). The options are those `sensei experiment` has
/// checked (experiment_command.cpp). Returns kExitOk, or kExitInvalidResult when a table could not
/// be filled; throws InputError for bad scenes, tasks or sensitivities, std::invalid_argument
/// for an unregistered name.
int run_experiment(const ExperimentOptions& options);

/// \brief Which trials a run makes: every `count`-th trial starting at `index` (`--shard I/N`).
struct Shard {
  int index = 0, count = 1;
};

/// "I/N" -> Shard; throws std::invalid_argument otherwise.
Shard parse_shard(const std::string& text);
/// The seed of one plan: splitmix64 of the run seed, variant, task and trial, never 0, so a
/// trial plans the same in whichever shard it runs.
std::uint32_t trial_seed(std::uint32_t seed, int variant, int task, int trial);
/// `sensei experiment merge`: combines shard directories into `out` (experiment_outputs.cpp).
/// Throws std::invalid_argument when `dirs` is empty, InputError for a directory that is not a
/// shard of the same run.
int merge_directories(const std::vector<std::string>& dirs, const std::string& out);

}  // namespace sensei::app::experiment
