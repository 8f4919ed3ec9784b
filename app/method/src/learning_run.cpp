#include "sensei/app/method/learning_run.hpp"
#include "sensei/app/method/recording_use.hpp"

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>

#include "sensei/app/assets.hpp"
#include "sensei/app/capture/recording.hpp"
#include "sensei/app/exit_code.hpp"
#include "sensei/app/method/truth_evaluation.hpp"
#include "sensei/app/method/uncertainty.hpp"
#include "sensei/app/option_error.hpp"
#include "sensei/app/version.hpp"
#include "sensei/engine/error.hpp"
#include "sensei/engine/feature_extractor.hpp"
#include "sensei/engine/path.hpp"
#include "sensei/engine/scene_loader.hpp"
#include "sensei/engine/sensitivities.hpp"
#include "sensei/engine/task.hpp"
#include "sensei/engine/voxel_model.hpp"
#include "sensei/learning/bootstrap.hpp"
#include "sensei/learning/demonstration_samples.hpp"
#include "sensei/learning/path_sampler.hpp"
#include "sensei/learning/recovery.hpp"
#include "sensei/planning/planner.hpp"
#include "sensei/planning/planning_model.hpp"

namespace sensei::app::method {
using capture::Demonstration;
using capture::read_demonstration;
using capture::scene_hash;

namespace {

using engine::InputError;
using nlohmann::json;

double half_length(const engine::Scene& scene) {
  if (const auto* c = std::get_if<engine::CylinderProbe>(&scene.probe)) return 0.5 * c->length;
  double r = 0.0;
  if (const auto* p = std::get_if<engine::PolygonProbe>(&scene.probe)) {
    for (const auto& v : p->vertices) r = std::max(r, v.norm());
  }
  return r;
}

json by_name(const engine::Scene& scene, const std::vector<double>& values) {
  json out = json::object();
  for (std::size_t i = 0; i < scene.objects.size(); ++i) out[scene.objects[i].name] = values[i];
  return out;
}

json names(const engine::Scene& scene, const std::vector<int>& indices) {
  json out = json::array();
  for (int i : indices) out.push_back(scene.objects[i].name);
  return out;
}

void check_options(const LearnOptions& o) {
  auto bad = [](const std::string& option, const std::string& problem) {
    throw OptionError("learn", option, problem);
  };
  if (o.samples < 1) bad("samples", "expected at least 1, got " + std::to_string(o.samples));
  if (o.waypoints < 3) bad("waypoints", "expected at least 3, got " + std::to_string(o.waypoints));
  if (o.rounds < 0) bad("rounds", "expected 0 or more, got " + std::to_string(o.rounds));
  if (o.threads < 0) bad("threads", "expected 0 (all cores) or more");
  if (o.form != "ratio" && o.form != "loglik") {
    bad("form", "expected \"ratio\" or \"loglik\", got \"" + o.form + "\"");
  }
  if (!(o.lower > 0.0)) bad("lower", "expected a positive number");
  if (!(o.upper > o.lower) || !std::isfinite(o.upper)) {
    bad("upper", "expected a finite number above lower");
  }
  if (!std::isfinite(o.start)) bad("start", "expected a finite number");
  if (!(o.l1 >= 0.0)) bad("l1", "expected a number >= 0");
  for (double s : o.noise) {
    if (!(s >= 0.0) || !std::isfinite(s)) bad("noise", "expected numbers >= 0");
  }
  if (o.plan_rounds < 0) bad("plan_rounds", "expected 0 or more");
  if (o.plan_iterations < 1) bad("plan_iterations", "expected at least 1");
  if (!(o.plan_tolerance >= 0.0 && o.plan_tolerance < 1.0)) {
    bad("plan_tolerance", "expected a number in [0, 1)");
  }
  if (o.bootstrap < 0 || o.bootstrap == 1) {
    bad("bootstrap",
        "expected 0 (no intervals) or at least 2 draws, got " + std::to_string(o.bootstrap));
  }
  if (!(o.level > 0.0 && o.level < 1.0)) bad("level", "expected a number in (0, 1)");
  if (!(o.alternative_weight >= 0.0) || !std::isfinite(o.alternative_weight)) {
    bad("alternative_weight", "expected a finite number >= 0");
  }
  if (!(o.rank_weight >= 0.0) || !std::isfinite(o.rank_weight)) {
    bad("rank_weight", "expected a finite number >= 0");
  }
  if (!(o.answer_margin > 0.0) || !std::isfinite(o.answer_margin)) {
    bad("answer_margin", "expected a finite number > 0");
  }
  if (!(o.tie_tolerance > 0.0) || !std::isfinite(o.tie_tolerance)) {
    bad("tie_tolerance", "expected a finite number > 0");
  }
  for (const auto& demo : o.demos) {
    std::error_code error;
    if (std::filesystem::equivalent(demo, o.out, error)) {
      throw OptionError("learn", "out",
                        "\"" + o.out + "\" is also an input demonstration; not replaced");
    }
  }
}

/// What one plan round found, for the document.
struct PlanRound {
  std::vector<double> sensitivities;  ///< planned with (scene order)
  int plans = 0, solved = 0, cheaper = 0;
  std::vector<double> plan_over_demo;  ///< per demonstration: S.V_plan / S.V_demo (0: unsolved)
};

double weighted(const std::vector<double>& s, const std::vector<double>& v) {
  double c = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) c += s[i] * v[i];
  return c;
}

/// What recovery works from besides the feature sets.
struct RecoveryInputs {
  const LearnOptions& options;
  const engine::Scene& scene;
  const engine::VoxelModel& model;
  const engine::FeatureExtractor& extractor;  // the plans' features, as the samples'
  const learning::RecoverySettings& settings;
  const std::vector<engine::DemonstrationTask>& tasks;  // per demonstration
  const std::vector<std::pair<int, int>>& pairs;        // per demonstration: its pair's objects
  const std::vector<learning::Answer>& answers;
  const std::function<void(const std::string&)>& progress;
};

/// Recovery with plan rounds (LearnOptions::plan_rounds): `sets` gains the plans as
/// alternatives; returns the final recovery and fills `rounds`.
learning::RecoveryResult recover_with_plan_rounds(const RecoveryInputs& in,
                                                  std::vector<learning::FeatureSet>& sets,
                                                  std::vector<PlanRound>& rounds) {
  const LearnOptions& options = in.options;
  const engine::Scene& scene = in.scene;
  const engine::VoxelModel& model = in.model;
  const engine::FeatureExtractor& extractor = in.extractor;
  const learning::RecoverySettings& settings = in.settings;
  const std::vector<engine::DemonstrationTask>& tasks = in.tasks;
  const std::vector<std::pair<int, int>>& pairs = in.pairs;
  const std::vector<learning::Answer>& answers = in.answers;
  const std::function<void(const std::string&)>& progress = in.progress;
  learning::RecoveryResult result =
      learning::recover(sets, scene.objects.size(), settings, pairs, answers);
  if (options.plan_rounds == 0) return result;
  const engine::DeformationCost cost(model);
  const planning::PlanningModel planning_model(cost);
  for (int round = 1; round <= options.plan_rounds; ++round) {
    PlanRound r;
    for (const auto& value : result.sensitivities) {
      r.sensitivities.push_back(value.value_or(options.upper));  // unidentifiable: cautious
    }
    std::vector<std::optional<std::vector<double>>> alternatives(tasks.size());
    tbb::parallel_for(std::size_t{0}, tasks.size(), [&](std::size_t k) {
      planning::PlanSettings ps;
      ps.max_iterations = options.plan_iterations;
      ps.time_limit = 1e6;  // iteration-capped, so the plan does not depend on the machine
      ps.seed = static_cast<std::uint32_t>(options.seed + 1000003ull * round + k);
      const planning::PlanResult plan =
          planning::plan(planning_model, tasks[k], r.sensitivities, ps);
      if (plan.status != planning::PlanStatus::kSolved) return;
      const auto waypoints =
          learning::resample_path(plan.path.poses, options.waypoints, half_length(scene));
      const engine::PathFeatures f = extractor.extract(waypoints);
      if (f.valid) alternatives[k] = f.features;
    });
    r.plans = static_cast<int>(tasks.size());
    r.plan_over_demo.assign(tasks.size(), 0.0);
    for (std::size_t k = 0; k < tasks.size(); ++k) {
      if (!alternatives[k]) continue;
      ++r.solved;
      const double demo = weighted(r.sensitivities, sets[k].demo);
      r.plan_over_demo[k] = demo > 0.0 ? weighted(r.sensitivities, *alternatives[k]) / demo : 0.0;
      if (r.plan_over_demo[k] < 1.0 - options.plan_tolerance) ++r.cheaper;
      sets[k].alternatives.push_back(*alternatives[k]);
    }
    progress("plan round " + std::to_string(round) + ": " + std::to_string(r.solved) + " of " +
             std::to_string(r.plans) + " plans solved, " + std::to_string(r.cheaper) +
             " cheaper than their demonstration under the values planned with");
    rounds.push_back(r);
    if (r.cheaper == 0) break;  // the values already make every demonstration (nearly) optimal
    result = learning::recover(sets, scene.objects.size(), settings, pairs, answers);
  }
  return result;
}

// One line on the answers: how many hold, against the data alone, and contradicted.
std::string answers_summary(const learning::RecoveryResult& result) {
  int held = 0, against = 0, binding = 0;
  for (const auto& o : result.answers) {
    if (o.status != learning::AnswerStatus::kHeld) continue;
    ++held;
    against += o.data_agrees == false ? 1 : 0;
    binding += o.binding ? 1 : 0;
  }
  return std::to_string(result.answers.size()) +
         " answers as constraints: " + std::to_string(held) + " held (" + std::to_string(against) +
         " against the demonstrations alone, " + std::to_string(binding) + " at their margin), " +
         std::to_string(result.contradicted.size()) + " contradicted by the demonstrations";
}

// Recovery settings from the options (InputError naming the flag when they are out of range),
// after checking that the feature extractor exists.
learning::RecoverySettings recovery_settings(const LearnOptions& options) {
  learning::RecoverySettings settings;
  settings.form = options.form == "ratio" ? learning::RecoveryForm::kRatio
                                          : learning::RecoveryForm::kLogLikelihood;
  settings.lower = options.lower;
  settings.upper = options.upper;
  settings.start = options.start;
  settings.l1 = options.l1;
  settings.algorithm = options.algorithm;
  settings.alternative_weight = options.alternative_weight;
  settings.rank_weight = options.rank_weight;
  settings.answer_margin = options.answer_margin;
  settings.tie_tolerance = options.tie_tolerance;
  try {
    learning::check_settings(settings);
  } catch (const std::invalid_argument& e) {
    throw OptionError("learn", "algorithm", e.what());
  }
  if (!engine::is_feature_extractor(options.features))
    throw OptionError("learn", "features", engine::unknown_feature_extractor(options.features));
  return settings;
}

// The recordings, all complete, finished and of one scene.
std::vector<Demonstration> read_recordings(const std::vector<std::string>& files) {
  // The demonstrations, all of one scene.
  std::vector<Demonstration> recordings;
  for (const auto& file : files) {
    Demonstration d = read_demonstration(file);
    require_usable_recording(d);
    if (!recordings.empty() && d.scene_name != recordings.front().scene_name) {
      throw InputError(file, "scene",
                       "expected \"" + recordings.front().scene_name + "\" like " +
                           recordings.front().file + ", got \"" + d.scene_name + "\"");
    }
    recordings.push_back(std::move(d));
  }
  if (recordings.empty()) throw InputError("DEMO", "", "expected at least one demonstration");
  return recordings;
}

// The learner's view of the recordings: resampled paths with their funnels and pairs, the tasks,
// and the document's "demonstrations" entries.
struct LearnerDemonstrations {
  std::vector<learning::DemonstrationPath> demos;
  std::vector<engine::DemonstrationTask> tasks;
  std::vector<std::pair<int, int>> pairs;
  json demo_info = json::array();
};

LearnerDemonstrations learner_demonstrations(const std::vector<Demonstration>& recordings,
                                             const engine::Scene& scene, int waypoints) {
  const std::string hash = scene_hash(scene);
  LearnerDemonstrations out;
  std::vector<learning::DemonstrationPath>& demos = out.demos;
  std::vector<engine::DemonstrationTask>& tasks = out.tasks;
  std::vector<std::pair<int, int>>& pairs = out.pairs;
  json& demo_info = out.demo_info;
  for (const auto& d : recordings) {
    if (d.scene_name != scene.name || d.scene_hash != hash) {
      throw InputError(d.file, "scene_hash",
                       "recorded in scene \"" + d.scene_name + "\" (" + d.scene_hash +
                           "), not in this one \"" + scene.name + "\" (" + hash + ")");
    }
    const engine::DemonstrationTask task =
        engine::task_from_json(json::parse(d.task_json), d.file + ": task", scene);
    std::vector<engine::Pose> poses = {task.start};
    for (const auto& s : d.steps) poses.push_back(s.pose);
    learning::DemonstrationPath path;
    path.name = d.file;
    path.waypoints = learning::resample_path(poses, waypoints, half_length(scene));
    path.planes = task.planes;
    path.pair_a = scene.object_index(task.pair.first);
    path.pair_b = scene.object_index(task.pair.second);
    pairs.emplace_back(path.pair_a, path.pair_b);
    demos.push_back(std::move(path));
    tasks.push_back(task);
    demo_info.push_back({{"file", d.file}, {"task", task.name}, {"steps", d.steps.size()}});
  }
  return out;
}

// The labels of the answers the demonstrations contradict.
json contradicted_labels(const learning::RecoveryResult& result) {
  json labels = json::array();
  for (int k : result.contradicted) labels.push_back(result.answers[k].label);
  return labels;
}

// The values without the answers; null without answers (the recovery is the seed's).
json data_only_json(const learning::RecoveryResult& result, const engine::Scene& scene) {
  if (result.data_only.empty()) return nullptr;
  json values = json::object();
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    if (result.data_only[i]) values[scene.objects[i].name] = *result.data_only[i];
  }
  return values;
}

// Per pair of classes the learned ratio beside the truth's (class_ratios), when the scene gives
// every object a ground truth; null otherwise.
json class_ratios_by_name(const engine::Scene& scene, const json& sensitivities) {
  const auto gt = engine::ground_truth_sensitivities(scene);
  std::vector<double> truth;
  std::vector<std::optional<double>> learned;
  for (std::size_t i = 0; i < gt.size(); ++i) {
    if (!gt[i]) return nullptr;
    truth.push_back(*gt[i]);
    const auto at = sensitivities.find(scene.objects[i].name);
    learned.push_back(at != sensitivities.end() ? std::optional<double>(at->get<double>())
                                                : std::nullopt);
  }
  return class_ratios_json(scene, truth, learned);
}

// What one `sensei learn` run made, for its document.
struct LearnedRun {
  const std::vector<learning::DemonstrationPath>& demos;
  json demo_info;  // per demonstration: its file, task and checks
  const learning::SamplingReport& report;
  const learning::RecoveryResult& result;
  const std::vector<PlanRound>& rounds;
  const learning::PathSampler& sampler;
};

// The document's `margins` and `preferences`: per demonstration how it compares with its
// samples and alternatives, and which object it deformed rather than which.
std::pair<json, json> margins_and_preferences(const engine::Scene& scene, const LearnedRun& run) {
  json margins = json::array();
  for (const auto& m : run.result.margins) {
    margins.push_back({{"demo", run.demos[m.demo].name},
                       {"used", m.used},
                       {"note", m.note},
                       {"samples", m.samples},
                       {"demo_cost", m.demo_cost},
                       {"min_sample_cost", m.min_sample_cost},
                       {"mean_sample_cost", m.mean_sample_cost},
                       {"margin", m.margin},
                       {"cheaper_samples", m.cheaper_samples},
                       {"alternatives", m.alternatives},
                       {"min_alternative_ratio", m.min_alternative_ratio}});
  }
  json preferences = json::array();
  for (const auto& p : run.result.preferences) {
    preferences.push_back({{"demo", run.demos[p.demo].name},
                           {"deformed", scene.objects[p.deformed].name},
                           {"avoided", scene.objects[p.avoided].name},
                           {"consistent", p.consistent ? json(*p.consistent) : json(nullptr)}});
  }
  return {margins, preferences};
}

// The document's `optimizer.replacements` and `plan_rounds`.
std::pair<json, json> replacements_and_rounds(const engine::Scene& scene, const LearnedRun& run) {
  json replacements = json::array();
  for (const auto& r : run.report.replacements) {
    replacements.push_back({{"round", r.round},
                            {"demo", run.demos[r.demo].name},
                            {"sample", r.sample},
                            {"before", by_name(scene, r.before)},
                            {"after", by_name(scene, r.after)}});
  }
  json plan_rounds = json::array();
  for (const auto& r : run.rounds) {
    json ratios = json::object();
    for (std::size_t k = 0; k < run.demos.size(); ++k)
      ratios[run.demos[k].name] = r.plan_over_demo[k];
    plan_rounds.push_back({{"planned_with", by_name(scene, r.sensitivities)},
                           {"plans", r.plans},
                           {"solved", r.solved},
                           {"cheaper", r.cheaper},
                           {"plan_over_demonstration", ratios}});
  }
  return {replacements, plan_rounds};
}

// The document's `settings`: every option that changes the result, and the sampler's noise.
json learn_settings_json(const LearnOptions& options, const engine::Scene& scene,
                         const learning::PathSampler& sampler) {
  const auto dofs = learning::SamplerSettings::dof_names(scene.probe_kind());
  json noise = json::object();
  for (std::size_t d = 0; d < dofs.size(); ++d) noise[dofs[d]] = sampler.stddev()[d];
  return {{"features", options.features},
          {"form", options.form},
          {"samples", options.samples},
          {"waypoints", options.waypoints},
          {"noise", noise},
          {"seed", options.seed},
          {"rounds", options.rounds},
          {"start", options.start},
          {"l1", options.l1},
          {"algorithm", options.algorithm},
          {"plan_rounds", options.plan_rounds},
          {"plan_iterations", options.plan_iterations},
          {"plan_tolerance", options.plan_tolerance},
          {"alternative_weight", options.alternative_weight},
          {"rank_weight", options.rank_weight},
          {"bootstrap", options.bootstrap},
          {"level", options.level},
          {"answer_margin", options.answer_margin},
          {"tie_tolerance", options.tie_tolerance}};
}

// The document `sensei learn` writes (docs/formats.md, "Sensitivities").
json learn_document(const LearnOptions& options, const engine::Scene& scene, LearnedRun run) {
  const learning::RecoveryResult& result = run.result;
  const learning::SamplingReport& report = run.report;
  json sensitivities = json::object();
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    if (result.sensitivities[i]) sensitivities[scene.objects[i].name] = *result.sensitivities[i];
  }
  const auto [margins, preferences] = margins_and_preferences(scene, run);
  const auto [replacements, plan_rounds] = replacements_and_rounds(scene, run);
  json& demo_info = run.demo_info;
  for (std::size_t k = 0; k < run.demos.size(); ++k) {
    demo_info[k]["features"] = by_name(scene, report.demos[k].demo.features);
    demo_info[k]["redraws"] = report.demos[k].redraws;
    demo_info[k]["failed_samples"] = report.demos[k].failed;
  }
  return {{"format", "sensei-sensitivities"},
          {"version", engine::SensitivityTable::kFormatVersion},
          {"sensitivities", sensitivities},
          {"scene", scene.name},
          {"scene_hash", scene_hash(scene)},
          {"bounds", {{"lower", options.lower}, {"upper", options.upper}}},
          {"objective", result.objective},
          {"start_objective", result.start_objective},
          {"evaluations", result.evaluations},
          {"status", result.status},
          {"normalisation", result.normalisation},
          {"unidentifiable", names(scene, result.unidentifiable)},
          {"ranking", names(scene, result.ranking)},
          {"preferences", preferences},
          {"margins", margins},
          {"notes", result.notes},
          {"answers", answers_json(result, scene)},
          {"contradicted_answers", contradicted_labels(result)},
          {"data_only_sensitivities", data_only_json(result, scene)},
          {"demonstrations", demo_info},
          {"optimizer", {{"rounds_run", report.rounds}, {"replacements", replacements}}},
          {"sampling",
           {{"redraws", report.redraws},
            {"failed_samples", report.failed},
            {"paths_evaluated", report.paths_evaluated}}},
          {"warnings", report.warnings},
          {"plan_rounds", plan_rounds},
          {"class_ratios", class_ratios_by_name(scene, sensitivities)},
          {"settings", learn_settings_json(options, scene, run.sampler)},
          {"software_version", kVersion}};
}

}  // namespace

json learn_sensitivities(const LearnOptions& options) {
  check_options(options);
  auto progress = [&](const std::string& line) {
    if (!options.quiet) std::cerr << "sensei learn: " << line << "\n" << std::flush;
  };
  const learning::RecoverySettings settings = recovery_settings(options);
  std::optional<tbb::global_control> threads;
  if (options.threads > 0) {
    threads.emplace(tbb::global_control::max_allowed_parallelism, options.threads);
  }

  const std::vector<Demonstration> recordings = read_recordings(options.demos);
  const std::string scene_file = as_option("learn", "scene", [&] {
    return resolve_asset(options.scene.empty() ? recordings.front().scene_name : options.scene,
                         "scenes", ".json", "scene");
  });
  const engine::Scene scene = engine::load_scene(scene_file);
  const std::vector<learning::Answer> answers =
      as_option("learn", "answers", [&] { return scene_answers(options.answers, scene); });
  LearnerDemonstrations learner = learner_demonstrations(recordings, scene, options.waypoints);
  const std::vector<learning::DemonstrationPath>& demos = learner.demos;
  progress("scene " + scene.name + ", " + std::to_string(demos.size()) + " demonstrations, " +
           std::to_string(options.samples) + " samples each, " + options.features + " features");

  const auto dofs = learning::SamplerSettings::dof_names(scene.probe_kind());
  if (!options.noise.empty() && options.noise.size() != dofs.size()) {
    throw OptionError("learn", "noise",
                      "expected " + std::to_string(dofs.size()) + " numbers for this probe, got " +
                          std::to_string(options.noise.size()));
  }
  // Samples and features.
  const engine::VoxelModel model(scene);
  const auto extractor = as_option("learn", "features", [&] {
    return engine::make_feature_extractor(options.features, model, "features");
  });
  learning::SamplerSettings sampler_settings;
  sampler_settings.samples = options.samples;
  sampler_settings.waypoints = options.waypoints;
  sampler_settings.seed = options.seed;
  sampler_settings.stddev = options.noise;
  const learning::PathSampler sampler(scene, sampler_settings, &model);
  learning::SamplingOptions sampling_options;
  sampling_options.optimizer_rounds = options.rounds;
  sampling_options.progress = progress;
  const auto t0 = std::chrono::steady_clock::now();
  const learning::SamplingReport report =
      learning::sample_demonstrations(demos, sampler, *extractor, sampling_options);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  progress(std::to_string(report.paths_evaluated) + " paths evaluated in " +
           std::to_string(seconds) + " s; " + std::to_string(report.redraws) + " redraws, " +
           std::to_string(report.failed) + " samples given up, " +
           std::to_string(report.replacements.size()) + " demonstrations replaced");
  // Not progress: said with --quiet too, as `sensei record` says its take's warnings.
  if (const std::string summary = learning::warnings_summary(report); !summary.empty())
    std::cerr << "sensei learn: warning: " << summary << "; all of them in " << options.out
              << "'s \"warnings\"\n";

  // Recovery.
  learning::RecoveryResult result;
  std::vector<learning::FeatureSet> sets = learning::feature_sets(report);
  std::vector<PlanRound> rounds;
  try {
    const std::function<void(const std::string&)> report_line = progress;
    result =
        recover_with_plan_rounds(RecoveryInputs{options, scene, model, *extractor, settings,
                                                learner.tasks, learner.pairs, answers, report_line},
                                 sets, rounds);
  } catch (const std::invalid_argument& e) {
    throw OptionError("learn", "algorithm", e.what());
  }
  progress("recovered with " + result.status + " after " + std::to_string(result.evaluations) +
           " evaluations, objective " + std::to_string(result.objective));
  for (const auto& note : result.notes) progress("note: " + note);
  if (!answers.empty()) progress(answers_summary(result));
  if (result.nlopt_code < 0) {
    progress("warning: NLopt stopped with " + result.status +
             "; the values written are the best point it reached");
  }

  json document = learn_document(
      options, scene,
      LearnedRun{demos, std::move(learner.demo_info), report, result, rounds, sampler});
  if (options.bootstrap > 0) {
    learning::BootstrapSettings b;
    b.draws = options.bootstrap;
    b.level = options.level;
    b.seed = options.seed;
    const auto t1 = std::chrono::steady_clock::now();
    const learning::BootstrapResult spread =
        learning::bootstrap_recovery(sets, scene.objects.size(), settings, b, result, answers);
    progress(std::to_string(b.draws) + " bootstrap draws in " +
             std::to_string(
                 std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count()) +
             " s");
    document["uncertainty"] = uncertainty_json(spread, b, scene);
  }
  return document;
}

}  // namespace sensei::app::method
