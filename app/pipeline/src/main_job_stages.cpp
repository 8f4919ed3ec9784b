/// \file
/// \brief The stages of the main job, `sensei demo` (see main_job_stages.hpp).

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
#include "sensei/engine/feature_extractor.hpp"
#include "sensei/engine/path.hpp"
#include "sensei/engine/scene_loader.hpp"
#include "sensei/engine/sensitivities.hpp"
#include "sensei/engine/task.hpp"
#include "sensei/engine/voxel_model.hpp"
#include "sensei/planning/planner.hpp"

#include "sensei/app/method/uncertainty.hpp"
#include "sensei/app/method/verdict.hpp"
#include "sensei/app/option_error.hpp"
#include "sensei/engine/json_reader.hpp"

namespace sensei::app::pipeline {
using method::answers_against_truth;
using method::answers_of_active_run;
using method::BehaviourMatch;
using method::class_rank_label;
using method::class_ratios_json;
using method::deformed_class_rank;
using method::demonstration_poses;
using method::demonstration_task;
using method::evaluate_under_truth;
using method::LearnOptions;
using method::order_against_truth;
using method::question_seed;
using method::same_behaviour;
using method::strict_behaviour;

using capture::read_demonstration;
using engine::InputError;

void progress(const std::string& line) {
  std::cerr << kPrefix << ": " << line << "\n" << std::flush;
}

// The plan file: the path with a few comment lines after its version line (read_path skips them).
std::string plan_csv(const TaskRun& t, const engine::Scene& scene, const std::string& s_origin) {
  std::string csv = engine::format_path(t.plan.path);
  std::ostringstream meta;
  meta << "# plan scene=" << scene.name << " task=" << t.task.name << " demo=" << t.id
       << " sensitivities=" << s_origin << "\n# plan status=" << planning::to_string(t.plan.status)
       << " seed=" << t.plan.seed << " iterations=" << t.plan.iterations
       << " time_s=" << format_number(t.plan.time, "%.9g")
       << " cost=" << format_number(t.plan.cost, "%.9g") << "\n# plan software=sensei " << kVersion
       << "\n";
  csv.insert(csv.find('\n') + 1, meta.str());
  return csv;
}

json class_costs(const std::vector<std::string>& labels, const std::vector<double>& costs) {
  json out = json::object();
  for (std::size_t k = 0; k < labels.size(); ++k) out[labels[k]] = costs[k];
  return out;
}

std::string relative(const std::string& file, const fs::path& dir) {
  return fs::path(file).lexically_relative(dir).generic_string();
}

LearnedValues learned_values(const json& active, const engine::Scene& scene,
                             const std::vector<std::string>& names) {
  LearnedValues v;
  const double fill = v.fill = LearnOptions{}.upper;
  std::vector<std::optional<double>>& learned = v.learned;
  learned.resize(names.size());
  std::string& s_origin = v.s_origin;
  // find, not operator[]: on a const document operator[] of a missing key is undefined
  // behaviour (an active run whose learning failed has no sensitivities file).
  const auto file = active.find("sensitivities_file");
  if (file != active.end() && file->is_string()) {
    s_origin = file->get<std::string>();
    learned = engine::sensitivities_for_scene(engine::read_sensitivities(s_origin), scene);
    const json document = engine::JsonReader::parse_file(s_origin);
    if (document.contains("uncertainty")) {
      v.uncertainty = document["uncertainty"];
      v.uncertainty.erase("draw_values");
    }
  }
  json& notes = v.notes;
  std::vector<double>& s_plan = v.s_plan;
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (learned[i]) {
      s_plan.push_back(*learned[i]);
    } else {
      s_plan.push_back(fill);
      notes.push_back(names[i] +
                      " has no recovered value (no demonstration or sample deforms it): planned "
                      "with the learner's upper bound " +
                      format_number(fill, "%.4g"));
    }
  }
  for (const auto& n : notes) progress("[1/4] note: " + n.get<std::string>());
  return v;
}

// The active run's questions, each with its demonstration read back.
std::vector<TaskRun> task_runs(const json& active, const engine::Scene& scene) {
  std::vector<TaskRun> runs;
  for (const auto& q : active["questions"]) {
    TaskRun t;
    t.demo_file = q["demo"].get<std::string>();
    t.task_file = q["task"].get<std::string>();
    t.id = fs::path(t.demo_file).stem().string();
    t.a = q["a"].get<std::string>();
    t.b = q["b"].get<std::string>();
    t.reason = q["reason"].get<std::string>();
    t.demo = read_demonstration(t.demo_file);
    t.task = demonstration_task(t.demo, scene);
    t.demo_poses = demonstration_poses(t.demo, t.task);
    runs.push_back(std::move(t));
  }
  return runs;
}

// [2/4] A plan of every task under `s_plan`, written to `plans_dir`. The plans are independent:
// each has its own seed and iteration cap, so they are the same in any order and on any number of
// threads.
void plan_tasks(std::vector<TaskRun>& runs, const PipelineOptions& o,
                const planning::PlanningModel& plan_model, const LearnedValues& values,
                const engine::Scene& scene, const fs::path& plans_dir) {
  const std::vector<double>& s_plan = values.s_plan;
  const std::string& s_origin = values.s_origin;
  const int n = static_cast<int>(runs.size());
  fs::create_directories(plans_dir);
  std::mutex progress_mutex;
  int planned = 0;
  auto plan_one = [&](int k) {
    TaskRun& t = runs[k];
    {
      const std::lock_guard<std::mutex> lock(progress_mutex);
      progress("[2/4] planning " + t.id + " (task " + t.task.name + ", " + std::to_string(k + 1) +
               " of " + std::to_string(n) + ", " + std::to_string(o.iterations) +
               " RRT* iterations)...");
    }
    planning::PlanSettings settings;
    settings.time_limit = o.time;
    settings.max_iterations = o.iterations;
    settings.refine_iterations = o.refine;
    std::uint32_t seed =
        static_cast<std::uint32_t>(question_seed(o.seed ^ 0x706c616eULL /* "plan" */, k + 1));
    settings.seed = seed == 0 ? 1 : seed;
    const auto tp = Clock::now();
    t.plan = planning::plan(plan_model, t.task, s_plan, settings);
    t.plan_seconds = seconds_since(tp);
    t.solved = t.plan.status == planning::PlanStatus::kSolved;
    if (t.solved) {
      t.plan_file = (plans_dir / (t.id + ".csv")).string();
      engine::write_file_atomically(t.plan_file, plan_csv(t, scene, s_origin));
    }
    const std::lock_guard<std::mutex> lock(progress_mutex);
    ++planned;
    progress("[2/4] " + t.id + ": " + planning::to_string(t.plan.status) + " after " +
             std::to_string(t.plan.iterations) + " iterations in " +
             format_number(t.plan_seconds, "%.1f") + " s" +
             (t.solved ? ", cost " + format_number(t.plan.cost, "%.4g") + " (learned S)" : "") +
             " [" + std::to_string(planned) + " of " + std::to_string(n) + " done]");
  };
  tbb::task_arena arena(o.threads > 0 ? o.threads : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(
        0, n, [&](int k) { plan_one(k); }, tbb::simple_partitioner());
  });
}

// [3/4] Demonstration and plan of every task under the ground truth, with a picture of each;
// returns how many keep the demonstrated behaviour.
int compare_tasks(std::vector<TaskRun>& runs, const engine::Scene& scene,
                  const engine::DeformationCost& cost, const std::vector<double>& truth,
                  const ComparisonSettings& settings) {
  const double min_volume = settings.min_volume;
  const fs::path& compare_dir = settings.dir;
  const cv::Size view = settings.view;
  int videos = settings.videos;
  const int n = static_cast<int>(runs.size());
  fs::create_directories(compare_dir);
  int same_count = 0;
  for (int k = 0; k < n; ++k) {
    TaskRun& t = runs[k];
    progress("[3/4] comparing " + t.id + " (" + std::to_string(k + 1) + " of " + std::to_string(n) +
             ") under the ground truth...");
    t.demo_eval = evaluate_under_truth(cost, t.demo_poses, truth);
    t.demo_rank = deformed_class_rank(scene, truth, t.demo_eval, min_volume);
    if (!t.solved) continue;
    t.plan_eval = evaluate_under_truth(cost, t.plan.path.poses, truth);
    t.plan_rank = deformed_class_rank(scene, truth, t.plan_eval, min_volume);
    t.same = same_behaviour(scene, truth, t.demo_eval, t.plan_eval, min_volume);
    t.strict = strict_behaviour(scene, t.demo_eval, t.plan_eval, settings.rule);
    same_count += t.same ? 1 : 0;
    t.picture_file = (compare_dir / (t.id + ".png")).string();
    write_png(t.picture_file, comparison_picture({cost, t.task}, {t.demo_poses, t.demo_eval},
                                                 {t.plan.path.poses, t.plan_eval}, {"", view}));
    if (videos-- > 0) {
      progress("[3/4] " + t.id + ": rendering the side-by-side video...");
      t.video_file = (compare_dir / (t.id + ".mp4")).string();
      write_comparison_video(t.video_file, {cost, t.task}, t.demo, t.plan.path.poses, truth,
                             {"", view});
    }
    progress("[3/4] " + t.id + ": demonstration deforms " +
             class_rank_label(scene, truth, t.demo_rank) + ", plan " +
             class_rank_label(scene, truth, t.plan_rank) + " -> " +
             (t.same ? "same class or cheaper" : "NOT the same class or cheaper") +
             "; strict rule: " + (t.strict.ok ? "same behaviour" : t.strict.problem));
  }
  return same_count;
}

namespace {

// A number, or "infinity".
json finite_or_infinity(double x) {
  return std::isfinite(x) ? json(x) : json("infinity");
}

// A task's strict_behaviour entry (docs/formats.md, "Demo summary").
json strict_json(const BehaviourMatch& m) {
  return {{"ok", m.ok},
          {"superior", m.superior},
          {"share_distance", m.share_distance},
          {"most_changed", m.most_changed},
          {"volume_ratio", finite_or_infinity(m.volume_ratio)},
          {"cost_ratio", finite_or_infinity(m.cost_ratio)},
          {"problem", m.problem}};
}

}  // namespace

// The summary's per-task entries.
json task_entries(const std::vector<TaskRun>& runs, const engine::Scene& scene,
                  const std::vector<double>& truth, const std::vector<std::string>& labels) {
  json tasks = json::array();
  for (const auto& t : runs) {
    tasks.push_back(
        {{"id", t.id},
         {"task", t.task.name},
         {"pair", {t.a, t.b}},
         {"reason", t.reason},
         {"demo", t.demo_file},
         {"demo_reached", t.demo.reached},
         {"plan", t.solved ? json(t.plan_file) : json(nullptr)},
         {"plan_status", planning::to_string(t.plan.status)},
         {"plan_seed", t.plan.seed},
         {"plan_iterations", t.plan.iterations},
         {"plan_seconds", t.plan_seconds},
         {"picture", t.solved ? json(t.picture_file) : json(nullptr)},
         {"video", t.video_file.empty() ? json(nullptr) : json(t.video_file)},
         {"demonstrated", class_costs(labels, t.demo_eval.class_cost)},
         {"planned", t.solved ? class_costs(labels, t.plan_eval.class_cost) : json(nullptr)},
         {"demonstrated_total", t.demo_eval.total},
         {"planned_total", t.solved ? json(t.plan_eval.total) : json(nullptr)},
         {"error", t.solved ? json(t.demo_eval.total - t.plan_eval.total) : json(nullptr)},
         {"demonstrated_class", class_rank_label(scene, truth, t.demo_rank)},
         {"planned_class",
          t.solved ? json(class_rank_label(scene, truth, t.plan_rank)) : json(nullptr)},
         {"same_behaviour", t.same},
         {"strict_behaviour", t.solved ? strict_json(t.strict) : json(nullptr)}});
  }
  return tasks;
}

// summary.json (docs/formats.md, "Main job").
json summary_json(const PipelineOutcome& c, const json& tasks, const json& seconds,
                  const fs::path& active_dir) {
  const PipelineOptions& o = c.o;
  const engine::Scene& scene = c.scene;
  const json& active = c.active;
  const std::vector<double>& truth = c.truth;
  const std::vector<std::string>& names = c.names;
  const std::vector<std::string>& labels = c.labels;
  const auto& learned = c.values.learned;
  const auto& s_plan = c.values.s_plan;
  const json& notes = c.values.notes;
  const int n = static_cast<int>(c.runs.size());
  const fs::path& dir = c.dir;
  const json& problems = c.problems;
  const bool ok = c.ok;
  const int same_count = c.same_count;
  const double min_volume = c.min_volume;
  const json ratios = class_ratios_json(scene, truth, learned);
  json sensitivities = json::object(), planning_s = json::object(), truth_json = json::object(),
       object_class = json::object();
  json unidentified = json::array();
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (learned[i]) {
      sensitivities[names[i]] = *learned[i];
    } else {
      unidentified.push_back(names[i]);
    }
    planning_s[names[i]] = s_plan[i];
    truth_json[names[i]] = truth[i];
    object_class[names[i]] = scene.objects[i].class_label;
  }
  const json person =
      o.expert == "person" ? json(method::person_device_name(person_of(o))) : json(nullptr);
  return {{"format", "sensei-demo-summary"},
          {"version", 1},
          {"scene", scene.name},
          {"expert", o.expert},
          {"seed", o.seed},
          {"ok", ok},
          {"problems", problems},
          {"sensitivities", sensitivities},
          {"unidentified", unidentified},
          {"planning_sensitivities", planning_s},
          {"truth", truth_json},
          {"object_class", object_class},
          {"class_labels", labels},
          {"ordered_like_truth", active["ordered_like_truth"]},
          {"uncertainty", c.values.uncertainty},
          {"ranking", active["ranking"]},
          {"learning_error", active["learning_error"]},
          {"answers", active.value("answers", json(nullptr))},
          {"contradicted_answers", active.value("contradicted_answers", json(nullptr))},
          {"notes", notes},
          {"demonstrations", n},
          {"reused_demonstrations", active["reused"]},
          {"class_ratios", ratios},
          {"same_behaviour_count", same_count},
          {"strict_behaviour_count", c.strict_count},
          {"min_volume_m3", min_volume},
          {"tasks", tasks},
          {"seconds", seconds},
          {"settings",
           {{"plan_iterations", o.plan_iterations},
            {"plan_plateau", o.plan_plateau},
            {"oracle_restarts", o.oracle_restarts},
            {"refine", o.refine},
            {"plan_rounds", o.plan_rounds},
            {"rank_weight", o.rank_weight},
            {"scene", o.scene},
            {"plan_time", o.plan_time},
            {"samples", o.samples},
            {"features", o.features},
            {"iterations", o.iterations},
            {"plan_margin_m", c.margin},
            {"time", o.time},
            {"min_voxels", o.min_voxels},
            {"behaviour_share_distance", o.behaviour_share_distance},
            {"behaviour_volume_factor", o.behaviour_volume_factor},
            {"behaviour_cost_factor", o.behaviour_cost_factor},
            {"threads", o.threads},
            {"target_rule", o.target_rule},
            {"lean_ratio", o.lean_ratio},
            {"selector", o.selector},
            {"bootstrap", o.bootstrap},
            {"person", person}}},
          {"active", (active_dir / "active.json").string()},
          {"report", (dir / "report.md").string()},
          {"report_html", (dir / "report.html").string()},
          {"preference_graph", active["graph"]["png"]},
          {"software_version", kVersion},
          {"units", {{"cost", "S x m^3"}, {"seconds", "s (wall)"}}}};
}

// The options run_pipeline checks itself (InputError naming the flag).
void check_pipeline_options(const PipelineOptions& o) {
  if (o.out.empty()) throw OptionError("demo", "out", "expected a folder");
  if (o.expert != "oracle" && o.expert != "person")
    throw OptionError("demo", "expert", "expected oracle or person, got \"" + o.expert + "\"");
  method::check_person_options(o.person, "demo");
  if (o.samples < 1) throw OptionError("demo", "samples", "expected at least 1");
  if (!engine::is_feature_extractor(o.features))
    throw OptionError("demo", "features", engine::unknown_feature_extractor(o.features));
  if (o.plan_iterations < 1) throw OptionError("demo", "plan_iterations", "expected at least 1");
  if (o.iterations < 1) throw OptionError("demo", "iterations", "expected at least 1");
  if (!(o.plan_time > 0)) throw OptionError("demo", "plan_time", "expected seconds > 0");
  if (!(o.time > 0)) throw OptionError("demo", "time", "expected seconds > 0");
  if (o.threads < 0) throw OptionError("demo", "threads", "expected a number >= 0");
  if (!std::isfinite(o.plan_margin))
    throw OptionError("demo", "plan_margin", "expected a number of metres");
  if (!(o.min_voxels >= 0)) throw OptionError("demo", "min_voxels", "expected a number >= 0");
  if (!(o.behaviour_share_distance >= 0 && o.behaviour_share_distance < 1))
    throw OptionError("demo", "behaviour_share_distance", "expected a distance in [0, 1)");
  if (!(o.behaviour_volume_factor >= 1) || !std::isfinite(o.behaviour_volume_factor))
    throw OptionError("demo", "behaviour_volume_factor", "expected a number >= 1");
  if (!(o.behaviour_cost_factor > 0) || !std::isfinite(o.behaviour_cost_factor))
    throw OptionError("demo", "behaviour_cost_factor", "expected a number > 0");
  if (o.bootstrap < 0 || o.bootstrap == 1)
    throw OptionError("demo", "bootstrap", "expected 0 (no intervals) or at least 2 draws");
}

method::PersonModelSettings person_of(const PipelineOptions& o) {
  method::PersonModelSettings p = o.person;
  p.seed = o.person_seed.value_or(o.seed);
  return p;
}

// The active stage's options: the expert, into `active_dir`.
ActiveOptions active_options(const PipelineOptions& o, const fs::path& active_dir) {
  ActiveOptions ao;
  ao.scene = o.scene;
  ao.expert = o.expert;
  ao.experts = o.experts;
  ao.person = o.person;
  ao.person_seed = o.person_seed;
  ao.out = active_dir.string();
  ao.seed = o.seed;
  ao.samples = o.samples;
  ao.features = o.features;
  ao.plan_time = o.plan_time;
  ao.plan_iterations = o.plan_iterations;
  ao.plan_plateau = o.plan_plateau;
  ao.oracle_restarts = o.oracle_restarts;
  ao.refine = o.refine;
  ao.plan_rounds = o.plan_rounds;
  ao.rank_weight = o.rank_weight;
  ao.selector = o.selector;
  ao.bootstrap = o.bootstrap;
  const auto rule = learning::target_rule_from_name(o.target_rule);
  if (!rule) {
    throw OptionError("demo", "target_rule",
                      "expected auto, cavity or free, got \"" + o.target_rule + "\"");
  }
  ao.tasks.target_rule = *rule;
  ao.tasks.lean_ratio = o.lean_ratio;
  ao.reuse_recordings = o.reuse_recordings;
  ao.fresh = o.fresh;
  ao.progress_prefix = std::string(kPrefix) + ": [1/4] active";
  return ao;
}

// Why the run is not ok (empty when it is): an incomplete ranking, failed learning, tasks
// without a plan.
json pipeline_problems(const json& active, bool complete, int solved, int n) {
  const bool learning_ok = active["learning_error"].is_null();
  json problems = json::array();
  if (!complete)
    problems.push_back(
        "the ranking is incomplete: the demonstrations do not order "
        "every object (see active/active.json, \"ranking\")");
  if (!learning_ok) {
    problems.push_back("learning failed: " + active["learning_error"].get<std::string>());
  }
  const auto contradicted = active.find("contradicted_answers");
  if (contradicted != active.end() && contradicted->is_array() && !contradicted->empty()) {
    std::string list;
    for (const auto& label : *contradicted) list += (list.empty() ? "" : "; ") + label.dump();
    problems.push_back("the demonstrations contradict " + std::to_string(contradicted->size()) +
                       " of the expert's answers, left out of learning's constraints: " + list +
                       " (see active/sensitivities.json, \"answers\")");
  }
  if (solved < n) {
    problems.push_back(std::to_string(n - solved) + " of " + std::to_string(n) +
                       " tasks have no plan (raise --iterations or --time)");
  }
  return problems;
}

json truth_problems(const engine::Scene& scene, const std::vector<double>& truth,
                    const json& active, const LearnedValues& values,
                    const std::vector<TaskRun>& runs) {
  json problems = json::array();
  auto joined = [](const std::vector<std::string>& lines) {
    std::string out;
    for (const auto& line : lines) out += (out.empty() ? "" : "; ") + line;
    return out;
  };
  const auto against = answers_against_truth(scene, truth, answers_of_active_run(active, "active"));
  if (!against.empty()) {
    problems.push_back(
        std::to_string(against.size()) +
        " of the expert's answers disagree with the ground truth: " + joined(against));
  }
  if (active.contains("sensitivities_file")) {
    const auto order = order_against_truth(scene, truth, values.learned);
    if (!order.empty())
      problems.push_back("the learned values do not order the objects like the ground truth: " +
                         joined(order));
  }
  std::vector<std::string> behaviour;
  for (const auto& t : runs)
    if (t.solved && !t.strict.ok) behaviour.push_back(t.id + ": " + t.strict.problem);
  if (!behaviour.empty()) {
    problems.push_back(
        std::to_string(behaviour.size()) + " of " + std::to_string(runs.size()) +
        " plans do not keep their demonstration's behaviour (strict rule): " + joined(behaviour));
  }
  return problems;
}

}  // namespace sensei::app::pipeline
