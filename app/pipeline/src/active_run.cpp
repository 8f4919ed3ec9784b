#include "sensei/app/pipeline/active_run.hpp"

#include "active_setup.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <tuple>

#include "sensei/app/assets.hpp"
#include "sensei/app/capture/recording.hpp"
#include "sensei/app/exit_code.hpp"
#include "sensei/app/method/experts.hpp"
#include "sensei/app/method/learning_run.hpp"
#include "sensei/app/method/recording_use.hpp"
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
#include "sensei/engine/path.hpp"
#include "sensei/engine/scene_loader.hpp"
#include "sensei/engine/sensitivities.hpp"
#include "sensei/engine/task.hpp"
#include "sensei/engine/voxel_model.hpp"
#include "sensei/learning/preference_graph.hpp"
#include "sensei/learning/task_generation.hpp"

namespace sensei::app::pipeline {
using capture::Demonstration;
using capture::read_demonstration;
using capture::scene_hash;
using method::Expert;
using method::ExpertResult;
using method::is_answer;
using method::learn_sensitivities;
using method::LearnOptions;
using method::named_answer;
using method::NamedAnswer;
using method::question_seed;
using method::untestable_json;
using method::UntestablePair;

namespace {

namespace fs = std::filesystem;
using engine::InputError;
using nlohmann::json;

// Task draws per try before a pair is given up (each draw is Algorithm 2 with its own seed).
constexpr int kTaskDraws = 3;

// Algorithm 2 found no task for a pair in kTaskDraws draws: the pair is untestable, the run goes
// on (what() is the generator's reason).
class NoTaskError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

std::string two_digits(int k) {
  char b[16];
  std::snprintf(b, sizeof b, "%02d", k);
  return b;
}

std::vector<double> features_of(const engine::Scene& scene, const Demonstration& demo,
                                const std::string& kind) {
  const auto& by_name = capture::recorded_features(demo, kind);
  std::vector<double> v;
  for (const auto& o : scene.objects) {
    const auto it = by_name.find(o.name);
    v.push_back(it == by_name.end() ? 0.0 : it->second);
  }
  return v;
}

// A demonstration from an earlier run of the same folder, when it is an answer (is_answer: a
// person's take reached the target or was confirmed short), unedited, of exactly this task in
// this scene, and one `expert` may stand by (Expert::reuses).
bool reusable(const std::string& file, const engine::Scene& scene,
              const engine::DemonstrationTask& task, const Expert& expert, bool accept_short,
              Demonstration* demo) {
  if (!fs::exists(file)) return false;
  try {
    Demonstration d = read_demonstration(file);
    if (method::recording_problem(d, &scene) || !is_answer(d, accept_short) || !expert.reuses(d))
      return false;
    if (json::parse(d.task_json) != json::parse(engine::format_task(task, scene))) return false;
    *demo = std::move(d);
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace

std::optional<bool> ordered_like_truth(const engine::Scene& scene, const json& sensitivities) {
  const auto truth = engine::ground_truth_sensitivities(scene);
  bool ok = true;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    for (std::size_t j = 0; j < truth.size(); ++j) {
      if (!truth[i] || !truth[j]) return std::nullopt;
      if (!(*truth[i] < *truth[j])) continue;
      const std::string& a = scene.objects[i].name;
      const std::string& b = scene.objects[j].name;
      if (!sensitivities.is_object() || !sensitivities.contains(a) || !sensitivities.contains(b) ||
          !(sensitivities[a].get<double>() < sensitivities[b].get<double>())) {
        ok = false;
      }
    }
  }
  return ok;
}

namespace {

// What one question's tries share.
struct QuestionContext {
  const ActiveOptions& o;
  const engine::Scene& scene;
  const std::vector<std::string>& names;
  learning::TaskGenerator& generator;
  Expert& expert;
  const learning::PreferenceThresholds& thresholds;
  const fs::path& tasks_dir;
  const fs::path& demos_dir;
  const std::function<void(const std::string&)>& progress;
  std::map<std::string, double>& stage_seconds;
  json& questions;
  std::vector<std::string>& demo_files;
  int& reused;
};

// Try `attempt` of question q (pair a, b): generates its task (its own seed; a few draws when a
// seed admits no target), gets or reuses the demonstration, appends it to the questions, and
// returns the preference its features show.
learning::Preferred ask_once(QuestionContext& c, int q, int attempt, int a, int b,
                             learning::AskReason reason) {
  const ActiveOptions& o = c.o;
  const engine::Scene& scene = c.scene;
  const std::vector<std::string>& names = c.names;
  learning::TaskGenerator& generator = c.generator;
  Expert* expert = &c.expert;
  const auto& progress = c.progress;
  auto& stage_seconds = c.stage_seconds;
  const fs::path& tasks_dir = c.tasks_dir;
  const fs::path& demos_dir = c.demos_dir;
  const auto* asked = &reason;
  auto t0 = Clock::now();
  learning::Preferred preferred = learning::Preferred::kTie;
  std::uint64_t task_seed = question_seed(o.seed ^ 0x7461736bULL, q);
  if (attempt > 1) task_seed = question_seed(task_seed, attempt);
  const std::string stem = two_digits(q) + "-" + names[a] + "-" + names[b] +
                           (attempt > 1 ? "-try" + std::to_string(attempt) : "");
  const std::string ask = "question " + std::to_string(q) +
                          (attempt > 1 ? " (try " + std::to_string(attempt) + ")" : "");
  progress(ask + ": " + names[a] + " or " + names[b] + " (" + learning::ask_reason_name(*asked) +
           "), generating the task...");
  t0 = Clock::now();
  // A seed whose edge points admit no target within the generator's tries is followed by
  // another (bounded): the pair is still adjacent, only that draw was unlucky.
  learning::GeneratedTask generated;
  for (int draw = 1;; ++draw) {
    try {
      generated = generator.generate(a, b, task_seed);
      break;
    } catch (const InputError& e) {
      if (draw == kTaskDraws) throw NoTaskError(e.what());
      progress(ask + ": " + e.what() + "; drawing again");
      task_seed = question_seed(task_seed, 1000 + draw);
    }
  }
  const std::string task_file = (tasks_dir / (stem + ".json")).string();
  engine::write_file_atomically(task_file, engine::format_task(generated.task, scene));
  stage_seconds["tasks"] += seconds_since(t0);

  const std::string demo_file = (demos_dir / (stem + ".demo")).string();
  t0 = Clock::now();
  ExpertResult result;
  const bool redo = std::find(o.redo.begin(), o.redo.end(), q) != o.redo.end();
  if (redo) progress(ask + ": asked again (--redo)");
  const bool again =
      !o.fresh && !redo &&
      reusable(demo_file, scene, generated.task, *expert, o.accept_short, &result.demo);
  if (again) {
    ++c.reused;
    result.demo_file = demo_file;
    progress(ask + ": reusing " + demo_file);
  } else {
    progress(ask + ": task " + generated.task.name + " (" + std::to_string(generated.tries) +
             " tries), asking the " + expert->name() + "...");
    result = expert->demonstrate(generated.task, demo_file, demos_dir.string(), q);
  }
  const double expert_seconds = seconds_since(t0);
  stage_seconds["expert"] += expert_seconds;
  const std::vector<double> v = features_of(scene, result.demo, o.features);
  preferred = learning::preferred_from_features(v, a, b, c.thresholds);
  c.demo_files.push_back(demo_file);
  std::ostringstream line;
  line << ask << ": " << names[a] << " " << v[a] << " m^3, " << names[b] << " " << v[b] << " m^3 ("
       << o.features << ") -> "
       << (preferred == learning::Preferred::kTie
               ? std::string("tie")
               : (preferred == learning::Preferred::kA ? names[a] : names[b]) +
                     " deformed (less sensitive)")
       << (result.demo.reached ? "" : "; did NOT reach the target") << " ["
       << static_cast<int>(expert_seconds) << " s]";
  progress(line.str());
  for (const auto& note : result.notes) progress(ask + ": " + note);
  json features = json::object();
  for (std::size_t i = 0; i < names.size(); ++i) features[names[i]] = v[i];
  c.questions.push_back({{"question", q},
                         {"try", attempt},
                         {"a", names[a]},
                         {"b", names[b]},
                         {"reason", learning::ask_reason_name(*asked)},
                         {"task_seed", task_seed},
                         {"task", task_file},
                         {"task_tries", generated.tries},
                         {"demo", demo_file},
                         {"reused", again},
                         {"steps", result.demo.steps.size()},
                         {"reached", result.demo.reached},
                         {"features", features},
                         {"preferred", learning::preferred_name(preferred)},
                         {"notes", result.notes},
                         {"expert", result.details},
                         {"seconds", expert_seconds}});
  // After every answer: an interrupted run leaves a readable account of what was asked.
  engine::write_file_atomically(
      (demos_dir.parent_path() / "progress.json").string(),
      json({{"format", "sensei-active-progress"}, {"version", 1}, {"questions", c.questions}})
              .dump(2) +
          "\n");
  return preferred;
}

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

// Asks question q (pair a, b) on up to tie_tries tasks while they tie. A pair whose first task
// cannot be generated is untestable (appended to `untestable`, returns kUndecided); one whose
// later tasks cannot be generated keeps its ties (undecided).
learning::Preferred ask_pair(QuestionContext& context, int q, const learning::AskedPair& asked,
                             std::vector<UntestablePair>& untestable) {
  const ActiveOptions& o = context.o;
  const auto& names = context.names;
  const int a = asked.a, b = asked.b;
  learning::Preferred preferred = learning::Preferred::kTie;
  for (int attempt = 1; attempt <= o.tie_tries && preferred == learning::Preferred::kTie;
       ++attempt) {
    try {
      preferred = ask_once(context, q, attempt, a, b, asked.reason);
    } catch (const NoTaskError& e) {
      context.progress("question " + std::to_string(q) + ": no task for " + names[a] + ", " +
                       names[b] + " (" + e.what() + ")" +
                       (attempt == 1 ? "; the pair is untestable, the run goes on"
                                     : "; the pair keeps its ties"));
      if (attempt == 1) untestable.push_back({a, b, e.what()});
      return learning::Preferred::kUndecided;
    }
  }
  return preferred;
}

// Algorithm 1's questions until the collector has none left; each pair that tied on every one of
// its tie_tries tasks is returned (undecided, not ranked by this pair), each pair without a task
// goes to `untestable` (undecided too).
std::vector<std::pair<int, int>> ask_questions(learning::DemonstrationCollector& collector,
                                               QuestionContext& context,
                                               std::vector<UntestablePair>& untestable) {
  const ActiveOptions& o = context.o;
  const std::vector<std::string>& names = context.names;
  const auto& progress = context.progress;
  std::vector<std::pair<int, int>> undecided;
  for (int q = 1;; ++q) {
    const auto asked = collector.next();
    if (!asked) break;
    const int a = asked->a, b = asked->b;
    // A tie tells nothing about the pair: ask again on a new task (its own seed), up to
    // tie_tries tasks; when every one ties, the pair stays undecided (unranked).
    const std::size_t untestable_before = untestable.size();
    learning::Preferred preferred = ask_pair(context, q, *asked, untestable);
    if (preferred == learning::Preferred::kTie) {
      preferred = learning::Preferred::kUndecided;
      undecided.emplace_back(a, b);
      progress("question " + std::to_string(q) + ": " + std::to_string(o.tie_tries) +
               " tasks all tied: " + names[a] + " and " + names[b] +
               " stay undecided (not ranked by this pair)");
    } else if (preferred == learning::Preferred::kUndecided &&
               untestable.size() == untestable_before) {
      undecided.emplace_back(a, b);
    }
    collector.record(preferred);
  }
  return undecided;
}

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
  learning::TaskGenerator generator(model, o.tasks);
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
  learning::PreferenceThresholds thresholds;
  thresholds.relative = o.relative_tie;
  thresholds.absolute = o.absolute_tie;

  json questions = json::array();
  std::vector<std::string> demo_files;
  int reused = 0;
  QuestionContext context{o,          scene,      names,     generator, *expert,
                          thresholds, tasks_dir,  demos_dir, progress,  stage_seconds,
                          questions,  demo_files, reused};
  std::vector<UntestablePair> untestable;
  const std::vector<std::pair<int, int>> undecided = ask_questions(collector, context, untestable);
  if (reused > 0)
    progress("reused " + std::to_string(reused) + " demonstrations of an earlier run");

  const learning::CollectionResult collected{collector.asked(), collector.graph(),
                                             collector.ranking()};
  json document = learning::collection_json(collected, names);
  progress(std::to_string(collected.asked.size()) + " demonstrations; ranking " +
           (collected.ranking.complete ? "complete" : "INCOMPLETE"));

  const auto [dot_file, png_file] = write_preference_graph(dir, collected, names, scene);

  // Learning from every demonstration.
  t0 = Clock::now();
  const LearnedOutcome learned = learn_from_demonstrations(
      o, scene, scene_file, demo_files, answers_asked(collected.asked, names), progress);
  stage_seconds["learning"] = seconds_since(t0);
  stage_seconds["total"] = seconds_since(t_start);

  fill_active_document(document, o, scene, learned,
                       AskedRun{expert->name(),
                                questions,
                                undecided,
                                names,
                                reused,
                                {dot_file, png_file},
                                stage_seconds});
  document["untestable"] = untestable_json(untestable, names);
  // Keys in a fixed, readable order is not needed: nlohmann sorts them.
  engine::write_file_atomically((dir / "active.json").string(), document.dump(2) + "\n");
  progress("wrote " + (dir / "active.json").string());
  if (record) record->finish(reused_files(questions), progress);

  return document;
}

}  // namespace sensei::app::pipeline
