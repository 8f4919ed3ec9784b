#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli.hpp"
#include "commands.hpp"
#include "flag_checks.hpp"
#include "sensei/app/experiment/experiment.hpp"
#include "sensei/app/experiment/experiment_registry.hpp"

namespace sensei::app::cli {

using experiment::ExperimentOptions;
using experiment::merge_directories;
using experiment::run_experiment;

namespace {

// Checks the options every experiment but `active` shares (CLI::ValidationError naming the flag).
void check_experiment_flags(const ExperimentOptions& o) {
  if (!experiment::find_experiment(o.name)) {
    throw CLI::ValidationError("NAME", "expected " + experiment::experiment_name_list() +
                                           " or merge, got \"" + o.name + "\"");
  }
  if (o.environments < 1) throw CLI::ValidationError("--environments", "expected at least 1");
  if (o.problems < 1) throw CLI::ValidationError("--problems", "expected at least 1");
  if (o.draws < 2) throw CLI::ValidationError("--draws", "expected at least 2");
  if (!(o.level > 0.0 && o.level < 1.0))
    throw CLI::ValidationError("--level", "expected a number in (0, 1)");
  if (o.planned_draws < 1) throw CLI::ValidationError("--planned-draws", "expected at least 1");
  if (!(o.quantile >= 0.0 && o.quantile <= 1.0))
    throw CLI::ValidationError("--quantile", "expected a number in [0, 1]");
  if (o.out.empty()) throw CLI::RequiredError("--out");
  if (o.trials < 1) throw CLI::ValidationError("--trials", "expected at least 1");
  if (!(o.time > 0.0)) throw CLI::ValidationError("--time", "expected a positive number");
  if (o.samples < 1) throw CLI::ValidationError("--samples", "expected at least 1");
  if (!std::isfinite(o.plan_margin))
    throw CLI::ValidationError("--plan-margin", "expected a number of metres");
  if (o.plan_rounds < 0) throw CLI::ValidationError("--plan-rounds", "expected 0 or more");
  if (o.plan_rounds > 0 && (!o.sensitivities.empty() || o.name == "active"))
    throw CLI::ValidationError("--plan-rounds",
                               "learns the sensitivities, so it takes neither --sensitivities nor "
                               "the active experiment");
  if (o.name == "generalize" && !(o.offset > 0.0))
    throw CLI::ValidationError("--offset", "expected a positive number of metres");
  for (const auto& sc : o.scenarios) {
    if (sc != "offset_u+" && sc != "offset_u-" && sc != "offset_v+" && sc != "offset_v-" &&
        sc != "obstacle")
      throw CLI::ValidationError("--scenarios",
                                 "expected offset_u+, offset_u-, offset_v+, "
                                 "offset_v- or obstacle, got \"" +
                                     sc + "\"");
  }
  try {
    experiment::parse_shard(o.shard);
  } catch (const std::invalid_argument& e) {
    throw CLI::ValidationError("--shard", e.what());
  }
}

// "name: help" per registered experiment, one a line.
std::string experiment_help() {
  std::string out = "The experiment:";
  for (const experiment::ExperimentEntry& x : experiment::registered_experiments()) {
    out += "\n  " + x.name + ": " + x.help;
  }
  return out;
}

}  // namespace

void add_experiment_command(CLI::App& parent, int& exit_code) {
  auto o = std::make_shared<ExperimentOptions>();
  CLI::App* e =
      parent.add_subcommand("experiment", "The seed's experiments and those beyond it (" +
                                              experiment::experiment_name_list() + ") and merge");
  e->add_option("NAME", o->name, experiment_help());
  e->add_option("--trials", o->trials, "Planning trials per task and budget")
      ->capture_default_str();
  CLI::Option* time_option =
      e->add_option("--time", o->time,
                    "Planning time per plan in seconds (table1 also runs 2x; active: the "
                    "oracle's RRT* seconds per task, default 600)")
          ->capture_default_str();
  e->add_option("--iterations", o->iterations,
                "Also stop each plan after this many RRT* iterations (2x for the second budget; "
                "active: the oracle's RRT* iterations per task, default 600)");
  e->add_flag("--conservative", o->conservative, "active: ask every adjacent pair once");
  e->add_option("--offset", o->offset,
                "generalize: offset of the moved targets from the demonstrated one (m)")
      ->capture_default_str();
  e->add_option("--scene", o->scene,
                "Scene file or bundled scene name (default cube6; planar: planar5)");
  e->add_option("--refine", o->refine,
                "Plans (and the oracle in active): local moves refining each path after RRT* "
                "(0: off)")
      ->capture_default_str();
  e->add_option("--plan-margin", o->plan_margin,
                "Plans: cylinder probe margin in m (< 0: one voxel, as the oracle's "
                "demonstrations; 0: the true probe); plans are evaluated with the true probe")
      ->capture_default_str();
  e->add_option("--scenarios", o->scenarios,
                "generalize: the scenarios to plan (default all: offset_u+, offset_u-, offset_v+, "
                "offset_v-, obstacle)")
      ->delimiter(',');
  e->add_option("--seed", o->seed, "Seed of the run (trial seeds derive from it)")
      ->capture_default_str()
      ->check(whole_number(0));
  e->add_option("--shard", o->shard, "Run every N-th trial starting at I (I/N)")
      ->capture_default_str();
  e->add_option("--out", o->out, "Output directory");
  e->add_option("--sensitivities", o->sensitivities,
                "Sensitivities file (or 'truth'); default: learn them from the demonstrations");
  e->add_option("--from-active", o->from_active,
                "Use the tasks, demonstrations (DIR/tasks, DIR/demos) and sensitivities "
                "(DIR/sensitivities.json) of a `sensei active` run folder");
  e->add_option("--tasks", o->tasks,
                "Bundled task names (default: all of the scene); with --from-active, the run's "
                "task stems (NN-A-B) or task names")
      ->delimiter(',');
  e->add_option("--samples", o->samples, "Samples per demonstration when learning")
      ->capture_default_str();
  e->add_option("--plan-rounds", o->plan_rounds,
                "table1, generalize, planar: learn the sensitivities (with --from-active: again, "
                "from its demonstrations) with this many plan rounds (sensei learn --plan-rounds)")
      ->capture_default_str();
  e->add_flag("!--no-pictures", o->pictures, "No side-by-side pictures in compare/");
  e->add_flag("--videos", o->videos,
              "Also write side-by-side videos (trial 0 of each variant and task) to compare/");
  e->add_option("--environments", o->environments,
                "selectors: random environments per graph family")
      ->capture_default_str();
  e->add_option("--problems", o->problems, "coverage: synthetic problems per configuration")
      ->capture_default_str();
  e->add_option("--draws", o->draws, "coverage: bootstrap draws per problem")
      ->capture_default_str();
  e->add_option("--level", o->level, "coverage: the intervals' coverage")->capture_default_str();
  e->add_option("--planned-draws", o->planned_draws,
                "uncertainty: bootstrap draws planned per task (with --from-active)")
      ->capture_default_str();
  e->add_option("--quantile", o->quantile,
                "uncertainty: the quantile of the cautious plan (each object's ratio to the least "
                "sensitive one)")
      ->capture_default_str();
  auto merge_dirs = std::make_shared<std::vector<std::string>>();
  auto merge_out = std::make_shared<std::string>();
  CLI::App* m = e->add_subcommand("merge", "Combine shard directories into the tables of one run");
  m->add_option("DIR", *merge_dirs, "Shard directories")->required();
  m->add_option("--out", *merge_out, "Output directory")->required();
  m->callback([merge_dirs, merge_out, &exit_code] {
    if (merge_dirs->empty()) throw CLI::RequiredError("DIR");
    exit_code = merge_directories(*merge_dirs, *merge_out);
  });
  e->callback([o, e, time_option, &exit_code] {
    if (e->got_subcommand("merge")) return;
    if (o->name.empty()) throw CLI::RequiredError("NAME");
    o->time_given = time_option->count() > 0;
    check_experiment_flags(*o);
    exit_code = run_experiment(*o);
  });
}

}  // namespace sensei::app::cli
