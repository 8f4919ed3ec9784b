#pragma once
// What the experiment library's source files share (not installed; the public interface is
// experiment.hpp, experiment_tables.hpp and experiment_registry.hpp): support, the
// demonstration sets, the plots, the output writer and the runs of each experiment.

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
#include "sensei/app/method/experts.hpp"
#include "sensei/app/method/learning_run.hpp"
#include "sensei/app/number_format.hpp"
#include "sensei/app/option_error.hpp"
#include "sensei/app/pipeline/active_run.hpp"
#include "sensei/app/pipeline/comparison_views.hpp"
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

#include "sensei/app/experiment/experiment.hpp"
#include "sensei/app/experiment/experiment_tables.hpp"

class plstream;  // PLplot's C++ stream (experiment_plots.cpp)

namespace sensei::app::experiment {

/// A trial row's `status` in the active experiment's trials file (docs/formats.md): the trial
/// ran to its end, or it failed (its `error` says why).
inline constexpr const char* kTrialFinished = "finished";
inline constexpr const char* kTrialFailed = "failed";

// The experiments are built on the main job's stages: learning, the experts, the active run and
// the evaluation under the ground truth.
using capture::Demonstration;
using method::answers_of_active_run;
using method::class_rank_label;
using method::deformed_class_rank;
using method::demonstration_poses;
using method::demonstration_task;
using method::evaluate_under_truth;
using method::learn_sensitivities;
using method::LearnOptions;
using method::MarginPlanningModel;
using method::named_answer;
using method::ordered_like_truth;
using method::NamedAnswer;
using method::same_behaviour;
using method::truth_sensitivities;
using method::TruthEvaluation;
using pipeline::ActiveOptions;
using pipeline::comparison_picture;
using pipeline::run_active_learning;
using pipeline::write_comparison_video;

namespace fs = std::filesystem;
using engine::InputError;
using nlohmann::json;

constexpr int kFormatVersion = 1;  ///< of experiment.json, trials.json and timing.json

/// table1, generalize and planar: the demonstrations, the sensitivities to plan with, the voxel
/// model and the plans of every variant (experiment_run.cpp; generalize goes on in
/// run_generalize).
int run_planning_experiment(const ExperimentOptions& options);

// ---- support (experiment_support.cpp) ------------------------------------------------------

/// The whole file; throws InputError when it cannot be read.
std::string slurp_file(const std::string& file);
/// One "sensei experiment: ..." progress line on stderr.
void progress(const std::string& line);
/// One plan's timing entry: `time_s`, `iterations` and `trace` ([seconds, best objective] each
/// time RRT* improved); the caller adds the plan's variant, task, scenario and trial.
json plan_timing(const planning::PlanResult& r);
/// `line` with the plan's seconds and iterations appended, for the progress line.
std::string with_plan_time(const std::string& line, const planning::PlanResult& r);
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
