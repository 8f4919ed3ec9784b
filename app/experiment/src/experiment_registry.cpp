#include "sensei/app/experiment/experiment_registry.hpp"

#include "experiment_internal.hpp"

namespace sensei::app::experiment {

const std::vector<ExperimentEntry>& registered_experiments() {
  static const std::vector<ExperimentEntry> entries = {
      {"table1", "the seed's Table 1: plans at two budgets against the demonstrations on cube6",
       run_planning_experiment},
      {"active", "active learning over trials: demonstrations asked until the order is known",
       [](const ExperimentOptions& o) { return run_active_experiment(o, parse_shard(o.shard)); }},
      {"generalize",
       "plans for moved targets and an added obstacle keep the demonstrated behaviour",
       run_planning_experiment},
      {"planar", "the seed's Table 2 on planar5: uniform and recovered plans per object",
       run_planning_experiment},
      {"selectors", "beyond the seed: question selectors over random preference graphs",
       run_selectors},
      {"coverage", "beyond the seed: coverage of the bootstrap intervals on synthetic problems",
       run_coverage},
      {"uncertainty", "beyond the seed: plans across bootstrap draws and a cautious plan",
       run_plans_across_draws},
  };
  return entries;
}

std::vector<std::string> experiment_names() {
  std::vector<std::string> out;
  for (const ExperimentEntry& e : registered_experiments()) out.push_back(e.name);
  return out;
}

std::string experiment_name_list() {
  std::string out;
  for (const ExperimentEntry& e : registered_experiments()) {
    if (!out.empty()) out += ", ";
    out += e.name;
  }
  return out;
}

const ExperimentEntry* find_experiment(const std::string& name) {
  for (const ExperimentEntry& e : registered_experiments()) {
    if (e.name == name) return &e;
  }
  return nullptr;
}

}  // namespace sensei::app::experiment
