#include "sensei/app/pipeline/active_run.hpp"

#include "active_setup.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>

#include "sensei/app/assets.hpp"
#include "sensei/app/capture/recording.hpp"
#include "sensei/app/exit_code.hpp"
#include "sensei/app/method/experts.hpp"
#include "sensei/app/method/learning_run.hpp"
#include "sensei/app/method/question_loop.hpp"
#include "sensei/app/method/truth_evaluation.hpp"
#include "sensei/app/method/uncertainty.hpp"
#include "sensei/app/method/untestable.hpp"
#include "sensei/app/option_error.hpp"
#include "sensei/app/pipeline/preference_picture.hpp"
#include "sensei/app/pipeline/run_settings.hpp"
#include "sensei/app/pipeline/uncertainty_report.hpp"
#include "sensei/app/render_options.hpp"
#include "sensei/app/version.hpp"
#include "sensei/app/wall_clock.hpp"
#include "sensei/engine/deformation_cost.hpp"
#include "sensei/engine/error.hpp"
#include "sensei/engine/scene_loader.hpp"
#include "sensei/engine/task.hpp"
#include "sensei/engine/voxel_model.hpp"
#include "sensei/learning/preference_graph.hpp"
#include "sensei/learning/task_generation.hpp"
#include "sensei/planning/puncture_checker.hpp"

namespace sensei::app::pipeline {
using capture::scene_hash;
using method::Expert;
using method::learn_sensitivities;
using method::LearnOptions;
using method::named_answer;
using method::NamedAnswer;
using method::ordered_like_truth;
using method::untestable_json;

namespace {

namespace fs = std::filesystem;
using engine::InputError;
using nlohmann::json;

// The preference graph as DOT and as pictures laid out by Graphviz (PNG and SVG); returns the
// DOT and PNG files.
std::pair<std::string, std::string> write_preference_graph(
    const fs::path& dir, const learning::CollectionResult& collected,
    const std::vector<std::string>& names, const engine::Scene& scene) {
  const std::string dot_file = (dir / "preference.dot").string();
  const std::string png_file = (dir / "preference.png").string();
  const std::string dot = learning::preference_graph_dot(
      collected.graph, names,
      scene.name + ": " + std::to_string(collected.graph.edges().size()) + " demonstrations");
  engine::write_file_atomically(dot_file, dot);
  render_dot(dot, png_file, (dir / "preference.svg").string());
  return {dot_file, png_file};
}

// Learning from every demonstration: the values (null when learning failed), whether they order
// the objects like the truth, and why learning failed (empty when it did not).
struct LearnedOutcome {
  json sensitivities = nullptr, ordered = nullptr;
  json uncertainty = nullptr;  // the sensitivities file's `uncertainty` block, when learned
  // The sensitivities file's `answers` and `contradicted_answers`, when learned.
  json answers = nullptr, contradicted = nullptr;
  std::string learning_error;
  std::string file;  // the sensitivities file: DIR/sensitivities.json
};

// The answers of the questions asked, in order (an undecided pair gives none).
std::vector<NamedAnswer> answers_asked(const std::vector<learning::AskedPair>& asked,
                                       const std::vector<std::string>& names) {
  std::vector<NamedAnswer> answers;
  for (std::size_t q = 0; q < asked.size(); ++q) {
    const auto answer = named_answer(static_cast<int>(q) + 1, names[asked[q].a], names[asked[q].b],
                                     learning::preferred_name(asked[q].outcome));
    if (answer) answers.push_back(*answer);
  }
  return answers;
}

LearnedOutcome learn_from_demonstrations(const ActiveOptions& o, const engine::Scene& scene,
                                         const std::string& scene_file,
                                         const std::vector<std::string>& demo_files,
                                         const std::vector<NamedAnswer>& answers,
                                         const std::function<void(const std::string&)>& progress) {
  LearnedOutcome out;
  out.file = (fs::path(o.out) / "sensitivities.json").string();
  const std::string& sens_file = out.file;
  json& sensitivities = out.sensitivities;
  json& ordered = out.ordered;
  std::string& learning_error = out.learning_error;
  LearnOptions learn;
  learn.demos = demo_files;
  learn.scene = scene_file;
  learn.samples = o.samples;
  learn.features = o.features;
  learn.seed = o.seed;
  learn.plan_rounds = o.plan_rounds;
  learn.rank_weight = o.rank_weight;
  learn.bootstrap = o.bootstrap;
  learn.answers = answers;
  if (demo_files.empty()) {
    learning_error =
        "no demonstration to learn from (the scene has no adjacent pair to ask about, or no pair "
        "got a task: see \"untestable\")";
    progress("learning: " + learning_error);
    return out;
  }
  try {
    const json learned = learn_sensitivities(learn);
    engine::write_file_atomically(sens_file, learned.dump(2) + "\n");
    sensitivities = learned["sensitivities"];
    out.answers = learned["answers"];
    out.contradicted = learned["contradicted_answers"];
    for (const auto& label : out.contradicted) {
      progress("learning: the demonstrations contradict answer \"" + label.get<std::string>() +
               "\": left out of the constraints (sensitivities.json, \"answers\")");
    }
    if (learned.contains("uncertainty") && !sensitivities.empty()) {
      out.uncertainty = learned["uncertainty"];
      write_uncertainty_plot(fs::path(sens_file).parent_path().string(), "intervals",
                             learned["uncertainty"], sensitivities, scene);
    }
    if (sensitivities.empty()) {
      learning_error =
          "no demonstration deformed any object (every feature 0), so no sensitivity is "
          "identifiable";
      progress("learning: " + learning_error);
    }
    const auto order = ordered_like_truth(scene, sensitivities);
    if (order) ordered = *order;
  } catch (const InputError& e) {
    learning_error = e.what();
    progress("learning failed: " + learning_error);
  }
  return out;
}

// What the question loop left for active.json besides the collection.
struct AskedRun {
  std::string expert_name;
  const json& questions;
  const std::vector<std::pair<int, int>>& undecided;  // pairs of object indices
  const std::vector<std::string>& names;              // the objects', scene order
  int reused;                                         // demonstrations of an earlier run
  std::pair<std::string, std::string> graph_files;    // the preference graph: .dot, .png
  const std::map<std::string, double>& stage_seconds;
};

// active.json's fields besides the collection (docs/formats.md, "Active learning run").
void fill_active_document(json& document, const ActiveOptions& o, const engine::Scene& scene,
                          const LearnedOutcome& learned, const AskedRun& run) {
  const std::string& sens_file = learned.file;
  const std::string& expert_name = run.expert_name;
  const json& questions = run.questions;
  const std::vector<std::pair<int, int>>& undecided = run.undecided;
  const std::vector<std::string>& names = run.names;
  const int reused = run.reused;
  const std::pair<std::string, std::string>& graph_files = run.graph_files;
  const std::map<std::string, double>& stage_seconds = run.stage_seconds;
  const json& sensitivities = learned.sensitivities;
  const json& ordered = learned.ordered;
  const std::string& learning_error = learned.learning_error;
  const auto& [dot_file, png_file] = graph_files;
  json seconds = json::object();
  for (const auto& [k, s] : stage_seconds) seconds[k] = s;
  document["format"] = "sensei-active";
  document["version"] = 1;
  document["scene"] = scene.name;
  document["scene_hash"] = scene_hash(scene);
  document["expert"] = expert_name;
  document["conservative"] = o.conservative;
  document["selector"] = o.conservative ? "conservative" : o.selector;
  document["seed"] = o.seed;
  document["sensitivities"] = sensitivities;
  document["sensitivities_file"] = sensitivities.is_null() ? json(nullptr) : json(sens_file);
  document["ordered_like_truth"] = ordered;
  document["intervals_picture"] =
      learned.uncertainty.is_null()
          ? json(nullptr)
          : json((fs::path(sens_file).parent_path() / "intervals.png").string());
  document["learning_error"] = learning_error.empty() ? json(nullptr) : json(learning_error);
  document["answers"] = learned.answers;
  document["contradicted_answers"] = learned.contradicted;
  document["questions"] = questions;
  json undecided_pairs = json::array();
  for (const auto& [a, b] : undecided) undecided_pairs.push_back({names[a], names[b]});
  document["undecided"] = undecided_pairs;
  document["reused"] = reused;
  document["graph"] = {{"dot", dot_file}, {"png", png_file}};
  document["seconds"] = seconds;
  document["settings"] = {{"features", o.features},
                          {"samples", o.samples},
                          {"plan_time", o.plan_time},
                          {"plan_iterations", o.plan_iterations},
                          {"plan_plateau", o.plan_plateau},
                          {"oracle_restarts", o.oracle_restarts},
                          {"refine", o.refine},
                          {"plan_rounds", o.plan_rounds},
                          {"rank_weight", o.rank_weight},
                          {"oracle_noise", o.oracle_noise},
                          {"oracle_margin", o.oracle_margin},
                          {"tie_relative", o.relative_tie},
                          {"tie_absolute", o.absolute_tie},
                          {"tie_tries", o.tie_tries},
                          {"bootstrap", o.bootstrap}};
  if (o.expert == "person") {
    const method::PersonModelSettings p = person_settings(o);
    document["settings"]["person"] = {{"delay", p.delay},
                                      {"tremor", p.tremor},
                                      {"position_tolerance", p.position_tolerance},
                                      {"angle_tolerance", p.angle_tolerance},
                                      {"move_limit", p.move_limit},
                                      {"max_keys", p.max_keys},
                                      {"give_up", p.give_up},
                                      {"seed", p.seed},
                                      {"device", method::person_device_name(p)}};
  }
  document["software_version"] = kVersion;
}

}  // namespace

json run_active_learning(const ActiveOptions& o) {
  const auto t_start = Clock::now();
  check_active_options(o);
  const ExpertFactory& experts = o.experts ? *o.experts : oracle_expert_factory();
  experts.check(o);
  const std::string scene_file = as_option(
      "active", "scene", [&] { return resolve_asset(o.scene, "scenes", ".json", "scene"); });
  const engine::Scene scene = engine::load_scene(scene_file);
  std::vector<std::string> names;
  for (const auto& ob : scene.objects) names.push_back(ob.name);

  const fs::path dir(o.out);
  const fs::path tasks_dir = dir / "tasks", demos_dir = dir / "demos";
  const bool existed = fs::exists(demos_dir) && !fs::is_empty(demos_dir);
  // Before any work: a re-run whose recordings were made with other settings is refused.
  std::optional<RunRecord> record;
  if (o.run_record) record.emplace(active_run_start(o, scene_file, scene));
  fs::create_directories(tasks_dir);
  fs::create_directories(demos_dir);
  const std::string prefix = o.progress_prefix;
  const std::function<void(const std::string&)> progress = [prefix](const std::string& line) {
    if (!prefix.empty()) std::cerr << prefix << ": " << line << "\n" << std::flush;
  };
  if (existed && !o.fresh) {
    progress(o.out + " already holds demonstrations: reusing those of the same tasks");
  }

  progress("voxelising " + scene.name + " and computing its distance fields...");
  auto t0 = Clock::now();
  const engine::VoxelModel model(scene);
  const engine::DeformationCost cost(model);
  // The lean payoff check weighs only straight insertions the planner may take (no puncture).
  learning::TaskGenerator generator(model, o.tasks, planning::straight_motion_check(cost));
  const learning::AdjacencyGraph adjacency = learning::adjacency_graph(model);
  std::map<std::string, double> stage_seconds = {
      {"model", seconds_since(t0)}, {"tasks", 0.0}, {"expert", 0.0}, {"learning", 0.0}};

  // Each question asks a distinct adjacent pair: there are at most as many as pairs.
  const std::unique_ptr<Expert> expert =
      experts.make(o, scene, cost, static_cast<int>(adjacency.pairs().size()));

  learning::CollectionOptions collection;
  collection.conservative = o.conservative;
  collection.seed = o.seed;
  collection.selector = learning::selector_from_name(o.selector);
  learning::DemonstrationCollector collector(adjacency, collection);
  method::QuestionLoopSettings asking;
  asking.seed = o.seed;
  asking.tie_tries = o.tie_tries;
  asking.fresh = o.fresh;
  asking.redo = o.redo;
  asking.accept_short = o.accept_short;
  asking.features = o.features;
  asking.thresholds.relative = o.relative_tie;
  asking.thresholds.absolute = o.absolute_tie;
  asking.tasks_dir = tasks_dir.string();
  asking.demos_dir = demos_dir.string();
  const method::TaskDraw draw = [&generator](int a, int b, std::uint64_t seed) {
    return generator.generate(a, b, seed);
  };
  const method::QuestionLoopResult asked =
      method::ask_questions(collector, scene, draw, *expert, asking, progress);
  stage_seconds["tasks"] = asked.task_seconds;
  stage_seconds["expert"] = asked.expert_seconds;
  if (asked.reused > 0)
    progress("reused " + std::to_string(asked.reused) + " demonstrations of an earlier run");

  const learning::CollectionResult collected{collector.asked(), collector.graph(),
                                             collector.ranking()};
  json document = learning::collection_json(collected, names);
  progress(std::to_string(collected.asked.size()) + " demonstrations; ranking " +
           (collected.ranking.complete ? "complete" : "INCOMPLETE"));

  const auto [dot_file, png_file] = write_preference_graph(dir, collected, names, scene);

  // Learning from every demonstration.
  t0 = Clock::now();
  const LearnedOutcome learned = learn_from_demonstrations(
      o, scene, scene_file, asked.demo_files, answers_asked(collected.asked, names), progress);
  stage_seconds["learning"] = seconds_since(t0);
  stage_seconds["total"] = seconds_since(t_start);

  fill_active_document(document, o, scene, learned,
                       AskedRun{expert->name(),
                                asked.questions,
                                asked.undecided,
                                names,
                                asked.reused,
                                {dot_file, png_file},
                                stage_seconds});
  document["untestable"] = untestable_json(asked.untestable, names);
  // Keys in a fixed, readable order is not needed: nlohmann sorts them.
  engine::write_file_atomically((dir / "active.json").string(), document.dump(2) + "\n");
  progress("wrote " + (dir / "active.json").string());
  if (record) record->finish(reused_files(asked.questions), progress);

  return document;
}

}  // namespace sensei::app::pipeline
