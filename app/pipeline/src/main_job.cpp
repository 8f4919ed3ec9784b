#include "sensei/app/pipeline/main_job.hpp"

#include "sensei/app/html_report.hpp"
#include "sensei/app/option_error.hpp"
#include "sensei/app/pipeline/main_job_stages.hpp"

#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "sensei/app/assets.hpp"
#include "sensei/app/capture/recording.hpp"
#include "sensei/app/exit_code.hpp"
#include "sensei/app/method/experts.hpp"
#include "sensei/app/method/learning_run.hpp"
#include "sensei/app/method/truth_evaluation.hpp"
#include "sensei/app/number_format.hpp"
#include "sensei/app/pipeline/active_run.hpp"
#include "sensei/app/pipeline/comparison_views.hpp"
#include "sensei/app/render_options.hpp"
#include "sensei/app/version.hpp"
#include "sensei/app/wall_clock.hpp"
#include "sensei/engine/deformation_cost.hpp"
#include "sensei/engine/error.hpp"
#include "sensei/engine/path.hpp"
#include "sensei/engine/scene_loader.hpp"
#include "sensei/engine/sensitivities.hpp"
#include "sensei/engine/task.hpp"
#include "sensei/engine/voxel_model.hpp"
#include "sensei/planning/planner.hpp"

#include "sensei/app/pipeline/run_settings.hpp"

namespace sensei::app::pipeline {
using method::MarginPlanningModel;
using method::truth_sensitivities;

namespace {

// How stage [3/4] compares: the strict rule of the options, the lenient rule's volume
// (--min-voxels voxels), pictures of `view` pixels and videos into `compare_dir`.
ComparisonSettings comparison_settings(const PipelineOptions& o, const engine::Scene& scene,
                                       const fs::path& compare_dir, cv::Size view) {
  const double voxel_volume = scene.voxel_size * scene.voxel_size * scene.voxel_size;
  return {{o.behaviour_share_distance, o.behaviour_volume_factor, o.behaviour_cost_factor},
          o.min_voxels * voxel_volume,
          compare_dir,
          view,
          o.videos};
}

std::vector<std::string> object_names(const engine::Scene& scene) {
  std::vector<std::string> names;
  for (const auto& ob : scene.objects) names.push_back(ob.name);
  return names;
}

// Why the run is not ok (pipeline_problems), then what contradicts the truth (truth_problems).
json all_problems(const json& active, const engine::Scene& scene, const std::vector<double>& truth,
                  const LearnedValues& values, const std::vector<TaskRun>& runs) {
  int solved = 0;
  for (const auto& t : runs) solved += t.solved ? 1 : 0;
  json problems = pipeline_problems(active, active["ranking"]["complete"].get<bool>(), solved,
                                    static_cast<int>(runs.size()));
  for (const auto& p : truth_problems(scene, truth, active, values, runs)) problems.push_back(p);
  return problems;
}

// Seconds per stage for report.md and summary.json.
struct StageTimes {
  std::vector<std::pair<std::string, double>> stages;
  double total, tasks, expert;  // the whole run; of the active stage: tasks, the expert
};

// [4/4] report.md (`r`, then its table of seconds per stage), report.html and summary.json.
void write_report_files(const PipelineOutcome& outcome, std::ostringstream& r, const json& tasks,
                        const StageTimes& times) {
  const fs::path& dir = outcome.dir;
  const json seconds = seconds_table(r, times.stages, times.total, times.tasks, times.expert);
  engine::write_file_atomically((dir / "report.md").string(), r.str());
  write_html_report(dir.string(), "sensei demo: " + outcome.scene.name);
  const json summary = summary_json(outcome, tasks, seconds, dir / "active");
  engine::write_file_atomically((dir / "summary.json").string(), summary.dump(2) + "\n");
}

}  // namespace

int run_pipeline(const PipelineOptions& o) {
  const auto t_start = Clock::now();
  check_pipeline_options(o);
  const cv::Size view = as_option("demo", "size", [&] { return parse_frame_size(o.size, "size"); });

  // A bad scene fails before anything is written.
  const std::string scene_file = as_option(
      "demo", "scene", [&] { return resolve_asset(o.scene, "scenes", ".json", "scene"); });
  const engine::Scene scene = engine::load_scene(scene_file);
  const fs::path dir(o.out);
  const fs::path active_dir = dir / "active", plans_dir = dir / "plans",
                 compare_dir = dir / "compare";
  const ActiveOptions ao = active_options(o, active_dir);
  // Recordings made with other settings are refused before anything is written (run.json).
  check_run_record(active_run_start(ao, scene_file, scene));
  RunRecord record(demo_run_start(o, ao, scene_file, scene));
  // A summary of an earlier run must not outlive a failed one.
  fs::remove(dir / "summary.json");

  // [1/4] Active learning: Algorithms 1 and 2 with the expert, and recovery.
  progress("[1/4] active learning on " + o.scene + " with the " + o.expert + " (" +
           std::to_string(o.plan_iterations) + " RRT* iterations per demonstration, " +
           std::to_string(o.samples) + " samples each for learning) into " + active_dir.string());
  auto t0 = Clock::now();
  const json active = run_active_learning(ao);
  const double active_wall = seconds_since(t0);
  const double s_tasks = active["seconds"].value("tasks", 0.0);
  const double s_expert = active["seconds"].value("expert", 0.0);
  const double s_learning = active["seconds"].value("learning", 0.0);

  t0 = Clock::now();
  const std::vector<double> truth = truth_sensitivities(scene);
  const auto labels = scene.class_labels();
  const std::vector<std::string> names = object_names(scene);
  const LearnedValues values = learned_values(active, scene, names);
  std::vector<TaskRun> runs = task_runs(active, scene);
  const engine::VoxelModel model(scene);
  const engine::DeformationCost cost(model);
  // Planned with the true probe unless --plan-margin asks for a thicker one; always evaluated
  // with the true probe.
  const MarginPlanningModel margin_model(cost, o.plan_margin, "demo", "plan_margin");
  const double setup_seconds = active_wall - s_tasks - s_expert - s_learning + seconds_since(t0);

  // [2/4] A plan of every demonstrated task under the learned sensitivities.
  t0 = Clock::now();
  plan_tasks(runs, o, margin_model.planning(), values, scene, plans_dir);
  const double planning_seconds = seconds_since(t0);

  // [3/4] Demonstration and plan under the ground truth, side by side.
  t0 = Clock::now();
  const ComparisonSettings comparison = comparison_settings(o, scene, compare_dir, view);
  const int same_count = compare_tasks(runs, scene, cost, truth, comparison);
  int strict_count = 0;
  for (const auto& t : runs) strict_count += t.solved && t.strict.ok ? 1 : 0;
  const double comparison_seconds = seconds_since(t0);

  // [4/4] The report and the summary.
  t0 = Clock::now();
  progress("[4/4] writing " + (dir / "report.md").string() + " and " +
           (dir / "summary.json").string());
  const bool complete = active["ranking"]["complete"].get<bool>();
  int solved = 0;
  for (const auto& t : runs) solved += t.solved ? 1 : 0;
  const json problems = all_problems(active, scene, truth, values, runs);
  const bool ok = problems.empty();
  const json tasks = task_entries(runs, scene, truth, labels);

  const PipelineOutcome outcome{o,
                                scene,
                                active,
                                values,
                                truth,
                                names,
                                labels,
                                runs,
                                problems,
                                ok,
                                complete,
                                same_count,
                                strict_count,
                                comparison.rule,
                                comparison.min_volume,
                                margin_model.margin(),
                                dir};
  std::ostringstream r;
  report_results(r, outcome);
  const double report_seconds = seconds_since(t0);
  const double total = seconds_since(t_start);
  const std::vector<std::pair<std::string, double>> stages = {
      {"active", s_tasks + s_expert},     {"learning", s_learning},
      {"setup", setup_seconds},           {"planning", planning_seconds},
      {"comparison", comparison_seconds}, {"report", report_seconds}};
  write_report_files(outcome, r, tasks, {stages, total, s_tasks, s_expert});

  record.finish({}, progress);
  print_outcome(outcome, solved, total);
  for (const auto& p : problems) progress("error: " + p.get<std::string>());
  return ok ? kExitOk : kExitInvalidResult;
}

}  // namespace sensei::app::pipeline
