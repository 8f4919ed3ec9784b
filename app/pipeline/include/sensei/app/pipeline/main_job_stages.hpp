#pragma once
/// \file
/// \brief The stages of the main job (`sensei demo`), used by run_pipeline (main_job.cpp): the
/// learned values, the tasks of the active run, their plans, the comparison of demonstration and
/// plan under the ground truth, and the report and summary written from them (docs/formats.md,
/// "Main job").

#include <filesystem>
#include <iosfwd>
#include <nlohmann/json.hpp>
#include <opencv2/core/types.hpp>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "sensei/app/capture/recording.hpp"
#include "sensei/app/method/truth_evaluation.hpp"
#include "sensei/app/pipeline/active_run.hpp"
#include "sensei/app/pipeline/main_job.hpp"
#include "sensei/engine/path.hpp"
#include "sensei/engine/task.hpp"
#include "sensei/planning/planner.hpp"

namespace sensei::app::pipeline {
using capture::Demonstration;

namespace fs = std::filesystem;
using nlohmann::json;

/// The prefix of every progress line.
inline const char* const kPrefix = "sensei demo";

/// Everything about one demonstrated task, filled stage by stage.
struct TaskRun {
  std::string id;  // the demonstration's file stem, e.g. "01-M1-H1"
  std::string a, b, reason, demo_file, task_file;
  Demonstration demo;
  engine::DemonstrationTask task;
  std::vector<engine::Pose> demo_poses;
  planning::PlanResult plan;
  bool solved = false;
  std::string plan_file, picture_file, video_file;  // video_file empty: no video
  double plan_seconds = 0.0;
  method::TruthEvaluation demo_eval, plan_eval;
  int demo_rank = 0, plan_rank = 0;
  bool same = false;              // the lenient rule (same_behaviour)
  method::BehaviourMatch strict;  // the strict rule (strict_behaviour)
};

/// The learned values, and those the plans use: an object learning could not identify is planned
/// with the learner's upper bound (with a note).
struct LearnedValues {
  std::vector<std::optional<double>> learned;  // per object, scene order
  std::vector<double> s_plan;                  // per object, scene order
  json notes = json::array();
  std::string s_origin = "none";  // the sensitivities file, or "none"
  double fill = 0.0;              // the upper bound unidentified objects are planned with
  json uncertainty = nullptr;     // the file's `uncertainty` block without its draws, if any
};

/// What the report and the summary are written from.
struct PipelineOutcome {
  const PipelineOptions& o;
  const engine::Scene& scene;
  const json& active;
  const LearnedValues& values;
  const std::vector<double>& truth;
  const std::vector<std::string>& names;
  const std::vector<std::string>& labels;
  const std::vector<TaskRun>& runs;
  const json& problems;
  bool ok = false, complete = false;
  int same_count = 0;                     // plans keeping the behaviour by the lenient rule
  int strict_count = 0;                   // by the strict rule
  method::BehaviourRule rule;             // the strict rule
  double min_volume = 0.0, margin = 0.0;  // min_volume: the lenient rule's (m^3)
  fs::path dir;
};

/// \brief How stage [3/4] compares each demonstration with its plan.
struct ComparisonSettings {
  method::BehaviourRule rule;  ///< the strict rule
  double min_volume = 0.0;     ///< the lenient rule: a class is deformed above this volume (m^3)
  fs::path dir;                ///< the pictures and videos are written here
  cv::Size view;               ///< each half of a picture, pixels
  int videos = 0;              ///< side-by-side videos of the first this many planned tasks
};

/// One "sensei demo: ..." progress line on stderr.
void progress(const std::string& line);
/// The plan file: the path with a few comment lines after its version line (read_path skips them).
std::string plan_csv(const TaskRun& t, const engine::Scene& scene, const std::string& s_origin);
/// Class label -> cost (S x m^3).
json class_costs(const std::vector<std::string>& labels, const std::vector<double>& costs);
/// `file` relative to `dir`, with forward slashes.
std::string relative(const std::string& file, const fs::path& dir);
/// The values the active run learned (its sensitivities file), and those the plans use.
LearnedValues learned_values(const json& active, const engine::Scene& scene,
                             const std::vector<std::string>& names);
/// The active run's questions, each with its demonstration read back.
std::vector<TaskRun> task_runs(const json& active, const engine::Scene& scene);
/// [2/4] A plan of every task under `values.s_plan`, written to `plans_dir` (its header names
/// `values.s_origin`). The plans are independent:
/// each has its own seed and iteration cap, so they are the same in any order and on any number of
/// threads.
void plan_tasks(std::vector<TaskRun>& runs, const PipelineOptions& o,
                const planning::PlanningModel& plan_model, const LearnedValues& values,
                const engine::Scene& scene, const fs::path& plans_dir);
/// [3/4] Demonstration and plan of every task under the ground truth, with a picture of each and a
/// side-by-side video of the first `settings.videos` planned tasks: each run's `same` (lenient
/// rule) and `strict` (strict rule). Returns how many keep the demonstrated behaviour by the
/// lenient rule.
int compare_tasks(std::vector<TaskRun>& runs, const engine::Scene& scene,
                  const engine::DeformationCost& cost, const std::vector<double>& truth,
                  const ComparisonSettings& settings);
/// The summary's per-task entries.
json task_entries(const std::vector<TaskRun>& runs, const engine::Scene& scene,
                  const std::vector<double>& truth, const std::vector<std::string>& labels);
/// report.md up to its table of seconds per stage.
void report_results(std::ostringstream& r, const PipelineOutcome& c);
/// summary.json (docs/formats.md, "Main job").
json summary_json(const PipelineOutcome& c, const json& tasks, const json& seconds,
                  const fs::path& active_dir);
/// The options run_pipeline checks itself (InputError naming the flag).
void check_pipeline_options(const PipelineOptions& o);
/// The person model's settings of `o`, with its seed (person_seed, else seed).
method::PersonModelSettings person_of(const PipelineOptions& o);
/// The active stage's options: the expert (oracle or person), into `active_dir`.
ActiveOptions active_options(const PipelineOptions& o, const fs::path& active_dir);
/// Why the run is not ok (empty when it is): an incomplete ranking, failed learning, answers the
/// demonstrations contradict (`active["contradicted_answers"]`, so the learned values may order
/// those pairs against the expert), tasks without a plan.
json pipeline_problems(const json& active, bool complete, int solved, int n);
/// What the results contradict in the ground truth `truth` (the verdict's other half): answers of
/// the expert the truth contradicts, learned values ordered against it, plans that do not keep
/// their demonstration's behaviour by the strict rule. One line each; empty when none.
json truth_problems(const engine::Scene& scene, const std::vector<double>& truth,
                    const json& active, const LearnedValues& values,
                    const std::vector<TaskRun>& runs);
/// report.md's paragraph and table on the expert's answers as constraints of learning, from the
/// active run's `answers` (docs/formats.md, "Sensitivities"): per answer its status, the learned
/// S_more / S_less and that ratio without the answers; empty when there are none (learning
/// failed).
std::string answers_markdown(const json& active, double margin);
/// report.md's table of seconds per stage (and its note); returns them as the summary's
/// "seconds" (stage -> s, and "total").
json seconds_table(std::ostringstream& r, const std::vector<std::pair<std::string, double>>& stages,
                   double total, double s_tasks, double s_expert);
/// The two lines `sensei demo` prints on stdout: ranking, learned values, plans, behaviour, time.
void print_outcome(const PipelineOutcome& c, int solved, double total);

}  // namespace sensei::app::pipeline
