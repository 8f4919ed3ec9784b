#pragma once
/// \file
/// \brief The seed's experiments behind `sensei experiment`: run_experiment and
/// merge_directories, and what their source files share (tested in tests/app/experiment): the
/// options, shards and trial seeds, the demonstration sets, the tables and plots built from a
/// run's header and rows (the same code for a run and for a merge of shards), the output writer,
/// and the runs of the generalize and active experiments. Formats: docs/formats.md, "Experiment
/// directory".

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <set>
#include <sstream>
#include <tuple>

#include "sensei/app/assets.hpp"
#include "sensei/app/capture/input_device.hpp"
#include "sensei/app/capture/recording.hpp"
#include "sensei/app/exit_code.hpp"
#include "sensei/app/number_format.hpp"
#include "sensei/app/option_error.hpp"
#include "sensei/app/pipeline/active_run.hpp"
#include "sensei/app/pipeline/comparison_views.hpp"
#include "sensei/app/pipeline/experts.hpp"
#include "sensei/app/pipeline/learning_run.hpp"
#include "sensei/app/plot.hpp"
#include "sensei/app/render_options.hpp"
#include "sensei/app/version.hpp"
#include "sensei/engine/error.hpp"
#include "sensei/engine/json_reader.hpp"
#include "sensei/engine/path.hpp"
#include "sensei/engine/scene_loader.hpp"
#include "sensei/engine/sensitivities.hpp"
#include "sensei/engine/task.hpp"
#include "sensei/engine/voxel_model.hpp"
#include "sensei/learning/preference_graph.hpp"
#include "sensei/learning/task_generation.hpp"
#include "sensei/planning/planner.hpp"

class plstream;  // PLplot's C++ stream (experiment_plots.cpp)

namespace sensei::app::experiment {
// The experiments are built on the main job's stages: learning, the experts, the active run and
// the evaluation under the ground truth.
using namespace sensei::app::pipeline;
using capture::Demonstration;

namespace fs = std::filesystem;
using engine::InputError;
using nlohmann::json;

constexpr int kFormatVersion = 1;  ///< of experiment.json, trials.json and timing.json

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
/// table1, generalize and planar: the demonstrations, the sensitivities to plan with, the voxel
/// model and the plans of every variant (experiment_run.cpp; generalize goes on in
/// run_generalize).
int run_planning_experiment(const ExperimentOptions& options);

struct Shard {
  int index = 0, count = 1;
};

// ---- support (experiment_support.cpp) ------------------------------------------------------

/// "I/N" -> Shard; throws std::invalid_argument otherwise.
Shard parse_shard(const std::string& text);
/// The whole file; throws InputError when it cannot be read.
std::string slurp_file(const std::string& file);
/// One "sensei experiment: ..." progress line on stderr.
void progress(const std::string& line);
/// The seed of one plan: splitmix64 of the run seed, variant, task and trial, never 0, so a
/// trial plans the same in whichever shard it runs.
std::uint32_t trial_seed(std::uint32_t seed, int variant, int task, int trial);
/// One plan's timing entry: `time_s`, `iterations` and `trace` ([seconds, best objective] each
/// time RRT* improved); the caller adds the plan's variant, task, scenario and trial.
json plan_timing(const planning::PlanResult& r);
/// `line` with the plan's seconds and iterations appended, for the progress line.
std::string with_plan_time(const std::string& line, const planning::PlanResult& r);
/// Mean and sample standard deviation (0 for fewer than two values); (0, 0) when empty.
std::pair<double, double> mean_std(const std::vector<double>& v);
/// A ground-truth evaluation as JSON (volumes in m^3, costs in S x m^3).
json evaluation_json(const engine::Scene& scene, const TruthEvaluation& e);
/// The header's `objects` (name, class, truth), `class_colors` and `class_labels`.
void add_scene_objects(json& header, const engine::Scene& scene, const std::vector<double>& truth);
/// Writes `j` indented, atomically.
void write_json(const fs::path& file, const json& j);
/// Reads a JSON file and checks its format name and version (InputError otherwise).
json read_json_file(const fs::path& file, const std::string& format);
/// The bundled task names of `scene` (assets/tasks/<scene>-*.json), sorted.
std::vector<std::string> bundled_tasks(const std::string& scene);
/// One S per scene object for planning: `values`, an object without one filled with `fill`
/// (and a note in `notes`).
std::vector<double> planning_values(const std::vector<std::optional<double>>& values,
                                    const engine::Scene& scene, double fill, json& notes);

// The demonstrations an experiment compares against: tasks, their demonstration files (in the
// experiment's demos/), the demonstrations and their probe poses, in task order.
struct DemonstrationSet {
  std::vector<engine::DemonstrationTask> tasks;
  std::vector<std::string> files;
  std::vector<std::vector<engine::Pose>> poses;
  std::vector<Demonstration> demos;
};

/// The active-learning run in `active_dir` (its active.json), checked to be of `scene`.
json read_active_run(const fs::path& active_dir, const engine::Scene& scene);
/// The demonstrations of an active run (those of `select` when not empty), copied into `out`/demos.
DemonstrationSet active_demonstrations(const fs::path& active_dir, const json& doc,
                                       const engine::Scene& scene,
                                       const std::vector<std::string>& select, const fs::path& out);
/// The bundled scripted demonstrations of `names`, recorded into `out`/demos.
DemonstrationSet scripted_demonstrations(const std::vector<std::string>& names,
                                         const engine::Scene& scene, const fs::path& out);

// A planning variant: its sensitivities and budget.
struct PlanVariant {
  std::string id, label;
  double time;
  unsigned iterations;
  std::vector<double> sensitivities;
};

// ---- tables (experiment_tables.cpp) ------------------------------------------------------

struct Variant {
  std::string id, label;
};

/// The header's variants in order.
std::vector<Variant> variants_of(const json& header);
/// The solved rows of (variant, task).
std::vector<const json*> rows_of(const json& rows, const std::string& variant,
                                 const std::string& task);
/// Per row: row[group][key] (a per-class cost, say).
std::vector<double> column(const std::vector<const json*>& rows, const std::string& group,
                           const std::string& key);
/// Per row: its total cost under the truth.
std::vector<double> totals(const std::vector<const json*>& rows);
/// Rows of (variant, task), solved or not.
std::size_t count_rows(const json& rows, const std::string& variant, const std::string& task);

/// \brief The rows of one table as cells, each written to the CSV and to the JSON from one call:
/// a column is added in one place. The first row fixes the columns; every later row gives the
/// same CSV headers in the same order (std::logic_error otherwise). The tables lay out their
/// Markdown, which is for reading, from the same values.
class TableBuilder {
 public:
  /// A cell of the current row: under the CSV header `csv` (empty: not in the CSV) and at the
  /// JSON pointer `pointer` of the row's object (e.g. "/planned/budget1/total/mean"; empty: not
  /// in the JSON). In the CSV, strings are written as they are, booleans as true/false, integers
  /// in full, other numbers by format_number and null as an empty field.
  void cell(const std::string& csv, const std::string& pointer, const json& value);
  /// Ends the current row.
  void end_row();
  /// `name` as one step of a JSON pointer ("/" and "~" escaped), e.g. a class label or an id.
  static std::string key(const std::string& name);
  /// The CSV: the header line, then a line per row ("" when there is no row).
  std::string csv() const;
  /// The rows' JSON objects.
  const json& rows() const { return rows_; }

 private:
  std::vector<std::string> headers_;
  std::string lines_, line_;
  std::size_t cells_ = 0;  // CSV cells of the current row
  bool first_row_ = true;
  json row_ = json::object(), rows_ = json::array();
};

struct Tables {
  std::vector<std::pair<std::string, std::string>> csvs;  // file name, text
  json table;
  std::string markdown;
};

/// Table 1: per task the demonstrated per-class cost, per variant (budget) the planned per-class
/// mean [std], the error E = C_S(demo) - C_S(plan) and the planned over demonstrated cost.
Tables table1(const json& header, const json& rows);
/// Table 2 (planar): per object the deformation of the demonstration and of each variant's plans.
Tables table2(const json& header, const json& rows);
/// One CSV line per plan (table1, planar, generalize).
std::string trials_csv(const json& header, const json& rows);

struct ActiveSummary {
  std::vector<int> counts;                  // demonstrations per finished trial
  std::map<int, int> histogram;             // count -> trials
  std::vector<std::vector<double>> values;  // per object: recovered S over trials
  int trials = 0, finished = 0, complete = 0, ordered = 0;
};

/// Demonstration counts and recovered values over the active experiment's trials.
ActiveSummary summarise_active(const json& header, const json& rows);
/// The median (0 when empty).
double median_of(std::vector<int> v);
/// The active experiment's tables: demonstration counts and per-object values over trials.
Tables table_active(const json& header, const json& rows);
/// One CSV line per active trial.
std::string active_trials_csv(const json& header, const json& rows);
/// The rows of (variant, task, scenario), only solved ones when `solved_only`.
std::vector<const json*> scenario_rows(const json& rows, const std::string& variant,
                                       const std::string& task, const std::string& scenario,
                                       bool solved_only);
/// The generalize experiment's table: per task and scenario, per variant plans that keep the
/// demonstrated behaviour.
Tables table_generalize(const json& header, const json& rows);

// Sorts rows (or timing rows) into one run's order: trial, then variant, then task, then
// scenario (generalize), each in the header's order; rows without variants or tasks (active) by
// trial alone.
template <class Rows>
void sort_rows(const json& header, Rows& rows) {
  std::vector<std::string> variant_order, task_order, scenario_order;
  if (header["settings"].contains("tasks"))
    task_order = header["settings"]["tasks"].get<std::vector<std::string>>();
  if (header.contains("variants")) {
    for (const auto& v : header["variants"]) variant_order.push_back(v["id"]);
  }
  if (header.contains("scenarios")) {
    for (const auto& v : header["scenarios"]) scenario_order.push_back(v["id"]);
  }
  auto index_in = [](const std::vector<std::string>& order, const json& r, const char* field) {
    if (!r.contains(field)) return std::ptrdiff_t{0};
    return std::find(order.begin(), order.end(), r[field].template get<std::string>()) -
           order.begin();
  };
  auto key = [&](const json& r) {
    return std::make_tuple(r["trial"].template get<int>(), index_in(variant_order, r, "variant"),
                           index_in(task_order, r, "task"),
                           index_in(scenario_order, r, "scenario"));
  };
  std::stable_sort(rows.begin(), rows.end(),
                   [&](const json& a, const json& b) { return key(a) < key(b); });
}

// ---- plots (experiment_plots.cpp) --------------------------------------------------------

using app::Plot;
using app::write_plot;
/// Per task stacked per-class bars: the demonstration, then each variant's mean.
Plot class_bar_plot(const json& header, const json& rows);
/// RRT*'s best objective against planning time, per plan.
Plot cost_time_plot(const json& timing);
/// Demonstration counts and per-object values of the active experiment.
Plot active_plot(const json& header, const json& rows);
/// Per task and scenario stacked per-class bars of the generalize experiment.
Plot generalize_bar_plot(const json& header, const json& rows);

// ---- outputs and runs -------------------------------------------------------------------

/// Writes a directory's tables, plots and report from its header, rows and timing
/// (experiment_outputs.cpp).
void write_outputs(const fs::path& dir, const json& header, const json& rows, const json& timing);
/// write_outputs(), then a progress line with the run's wall time since `t_start`; returns
/// kExitOk (experiment_outputs.cpp).
int finish_run(const fs::path& dir, const json& header, const json& rows, const json& timing,
               std::chrono::steady_clock::time_point t_start);
/// `sensei experiment merge`: combines shard directories into `out` (experiment_outputs.cpp).
/// Throws std::invalid_argument when `dirs` is empty, InputError for a directory that is not a
/// shard of the same run.
int merge_directories(const std::vector<std::string>& dirs, const std::string& out);
/// \brief The set-up run_planning_experiment makes and every plan of table1, planar and
/// generalize shares (references into its locals).
struct PlanningRun {
  const ExperimentOptions& o;
  const engine::Scene& scene;
  const std::vector<double>& truth;  ///< one S per scene object
  const DemonstrationSet& set;
  const engine::DeformationCost& cost;             ///< under the true probe (evaluations)
  const planning::PlanningModel& planning_model;   ///< under the plans' probe margin
  const std::vector<TruthEvaluation>& demo_evals;  ///< per task, of its demonstration
  const std::vector<PlanVariant>& variants;
  const fs::path& dir;  ///< the run's output directory
};
/// `experiment generalize` after the shared set-up of run_planning_experiment
/// (generalize_experiment.cpp).
int run_generalize(const PlanningRun& run, const Shard& shard, json header,
                   std::chrono::steady_clock::time_point t_start);
/// `experiment active` (active_experiment.cpp).
int run_active_experiment(const ExperimentOptions& o, const Shard& shard);
/// `experiment selectors` and `experiment coverage` (uncertainty_experiments.cpp; beyond the
/// seed): no shards, their own outputs (docs/formats.md, "Experiment directory").
int run_selectors(const ExperimentOptions& o);
int run_coverage(const ExperimentOptions& o);
/// `experiment uncertainty` (uncertainty_plans.cpp).
int run_plans_across_draws(const ExperimentOptions& o);

}  // namespace sensei::app::experiment
