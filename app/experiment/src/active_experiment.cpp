/// \file
/// \brief `sensei experiment active` (seed Sec. 5.2): trials of Algorithm 1, fresh or from a fixed
/// set.

#include "experiment_internal.hpp"

namespace sensei::app::experiment {

// `experiment active`: trial t runs `sensei active SCENE --expert oracle` with a seed derived from
// --seed and t into DIR/trials/t/.
// The answers of a fixed demonstration set (an active run, typically --conservative): per
// adjacent pair (smaller index first), the outcome its demonstrations gave for (a, b) in that
// order and the demonstration files (every try).
struct FixedAnswer {
  learning::Preferred outcome = learning::Preferred::kUndecided;
  std::vector<std::string> demos;
  int reached = 0;  // of demos, those whose tip reached the target
};
std::map<std::pair<int, int>, FixedAnswer> fixed_answers(const fs::path& active_dir,
                                                         const json& doc,
                                                         const engine::Scene& scene) {
  std::map<std::pair<int, int>, FixedAnswer> answers;
  const std::string file = (active_dir / "active.json").string();
  for (const auto& q : doc["questions"]) {
    const int a = scene.object_index(q.value("a", std::string()));
    const int b = scene.object_index(q.value("b", std::string()));
    if (a < 0 || b < 0 || a == b || !q.contains("demo") || !q["demo"].is_string()) {
      throw InputError(file, "questions", "a question without two objects of the scene and a demo");
    }
    FixedAnswer& answer = answers[{std::min(a, b), std::max(a, b)}];
    const fs::path demo = active_dir / "demos" / fs::path(q["demo"].get<std::string>()).filename();
    if (!fs::exists(demo)) throw InputError(demo.string(), "", "missing (active.json names it)");
    answer.demos.push_back(demo.string());
    answer.reached += q.value("reached", false) ? 1 : 0;
    const std::string preferred = q.value("preferred", std::string());
    if (preferred != "A" && preferred != "B") continue;
    const bool a_first = a < b;
    answer.outcome =
        (preferred == "A") == a_first ? learning::Preferred::kA : learning::Preferred::kB;
  }
  return answers;
}

// Sec. 5.2 as the seed ran it: each trial runs Algorithm 1 with its own seed (random tie-breaks)
// and takes every answer from one fixed demonstration set instead of asking for a new one, then
// learns from the demonstrations it chose.
json fixed_set_trial(const ExperimentOptions& o, const engine::Scene& scene,
                     const std::string& scene_file, const learning::AdjacencyGraph& adjacency,
                     const std::map<std::pair<int, int>, FixedAnswer>& answers, int trial) {
  learning::CollectionOptions options;
  options.seed = trial_seed(o.seed, 0, 0, trial);
  learning::DemonstrationCollector collector(adjacency, options);
  json row = {{"trial", trial}, {"seed", options.seed}, {"run", nullptr}};
  std::vector<std::string> demos;
  json questions = json::array();
  std::string missing;
  int reached = 0;
  while (const auto pair = collector.next()) {
    const auto it = answers.find({std::min(pair->a, pair->b), std::max(pair->a, pair->b)});
    if (it == answers.end()) {
      missing = scene.objects[pair->a].name + "-" + scene.objects[pair->b].name;
      break;
    }
    learning::Preferred outcome = it->second.outcome;
    if (pair->a > pair->b && outcome != learning::Preferred::kUndecided) {
      outcome =
          outcome == learning::Preferred::kA ? learning::Preferred::kB : learning::Preferred::kA;
    }
    collector.record(outcome);
    demos.insert(demos.end(), it->second.demos.begin(), it->second.demos.end());
    reached += it->second.reached;
    questions.push_back({{"a", scene.objects[pair->a].name},
                         {"b", scene.objects[pair->b].name},
                         {"preferred", learning::preferred_name(outcome)}});
  }
  const learning::Ranking ranking = collector.ranking();
  row["status"] = missing.empty() ? kTrialFinished : kTrialFailed;
  if (!missing.empty()) row["error"] = "the fixed set has no demonstration of " + missing;
  row["demonstrations"] = questions.size();
  row["ranking_complete"] = missing.empty() && ranking.complete;
  row["questions"] = questions;
  row["reached"] = reached;
  LearnOptions learn;
  learn.scene = scene_file;  // the recordings name the scene; a file of the user's is not bundled
  learn.demos = demos;
  learn.samples = o.samples;
  learn.seed = o.seed;
  learn.quiet = true;
  for (std::size_t q = 0; q < questions.size(); ++q) {
    const auto answer = named_answer(static_cast<int>(q) + 1, questions[q]["a"].get<std::string>(),
                                     questions[q]["b"].get<std::string>(),
                                     questions[q]["preferred"].get<std::string>());
    if (answer) learn.answers.push_back(*answer);
  }
  json values = json::object();
  row["learning_error"] = nullptr;
  try {
    const json learned = learn_sensitivities(learn);
    for (const auto& obj : scene.objects) {
      values[obj.name] = learned["sensitivities"].contains(obj.name)
                             ? learned["sensitivities"][obj.name]
                             : json(nullptr);
    }
    const auto order = ordered_like_truth(scene, learned["sensitivities"]);
    row["ordered_like_truth"] = order ? json(*order) : json(nullptr);
    row["contradicted_answers"] = learned["contradicted_answers"];
  } catch (const InputError& e) {
    row["learning_error"] = e.what();
    row["ordered_like_truth"] = nullptr;
    row["contradicted_answers"] = nullptr;
  }
  row["sensitivities"] = values;
  return row;
}

// One trial that asks the oracle anew: `sensei active` into DIR/trials/TRIAL with the trial's
// seed; its row (status, counts, values, answers), and its stage seconds in `seconds`.
struct FreshTrials {
  const ExperimentOptions& o;
  const engine::Scene& scene;
  const std::string& scene_file;
  const fs::path& dir;  // the experiment's folder
  unsigned iterations;  // the oracle's RRT* iterations per demonstration
  double plan_time;     // and seconds
};
json fresh_trial(const FreshTrials& run, int trial, json& seconds) {
  const ExperimentOptions& o = run.o;
  const unsigned iterations = run.iterations;
  const double plan_time = run.plan_time;
  ActiveOptions ao;
  ao.scene = run.scene_file;
  ao.expert = "oracle";
  ao.out = (run.dir / "trials" / std::to_string(trial)).string();
  ao.conservative = o.conservative;
  ao.fresh = true;
  ao.seed = trial_seed(o.seed, 0, 0, trial);
  ao.samples = o.samples;
  ao.plan_time = plan_time;
  ao.plan_iterations = iterations;
  ao.refine = o.refine;
  ao.progress_prefix = "sensei experiment: trial " + std::to_string(trial);
  json row = {{"trial", trial}, {"seed", ao.seed}, {"run", "trials/" + std::to_string(trial)}};
  try {
    const json d = run_active_learning(ao);
    row["status"] = kTrialFinished;
    row["demonstrations"] = d["questions"].size();
    row["ranking_complete"] = d["ranking"]["complete"];
    row["ordered_like_truth"] = d["ordered_like_truth"];
    row["learning_error"] = d["learning_error"];
    row["contradicted_answers"] = d["contradicted_answers"];
    json values = json::object();
    for (const auto& obj : run.scene.objects) {
      values[obj.name] = d["sensitivities"].is_object() && d["sensitivities"].contains(obj.name)
                             ? d["sensitivities"][obj.name]
                             : json(nullptr);
    }
    row["sensitivities"] = values;
    json questions = json::array();
    int reached = 0;
    for (const auto& q : d["questions"]) {
      questions.push_back({{"a", q["a"]}, {"b", q["b"]}, {"preferred", q["preferred"]}});
      reached += q["reached"].get<bool>() ? 1 : 0;
    }
    row["reached"] = reached;
    row["questions"] = questions;
    seconds = d["seconds"];
  } catch (const InputError& e) {
    // The oracle could not demonstrate a task (e.g. no plan within the budget).
    row["status"] = kTrialFailed;
    row["error"] = e.what();
    progress("trial " + std::to_string(trial) + " failed: " + e.what());
  }
  return row;
}

int run_active_experiment(const ExperimentOptions& o, const Shard& shard) {
  const auto t_start = std::chrono::steady_clock::now();
  const std::string scene_file = as_option("experiment", "scene", [&] {
    return resolve_asset(o.scene.empty() ? "cube6" : o.scene, "scenes", ".json", "scene");
  });
  const engine::Scene scene = engine::load_scene(scene_file);
  const std::vector<double> truth = truth_sensitivities(scene);
  const unsigned iterations = o.iterations > 0 ? o.iterations : 600;
  const double plan_time = o.time_given ? o.time : 600.0;
  progress("voxelising " + scene.name + " for its adjacent pairs");
  const engine::VoxelModel model(scene);
  const std::size_t adjacent_pairs = model.adjacency().size();
  // --from-active: every trial draws its answers from that run's fixed demonstration set.
  const bool fixed = !o.from_active.empty();
  std::map<std::pair<int, int>, FixedAnswer> answers;
  if (fixed) answers = fixed_answers(o.from_active, read_active_run(o.from_active, scene), scene);
  const learning::AdjacencyGraph adjacency = learning::adjacency_graph(model);
  const fs::path dir(o.out);
  fs::create_directories(dir / "trials");

  json header;
  header["format"] = "sensei-experiment";
  header["version"] = kFormatVersion;
  header["experiment"] = o.name;
  header["scene"] = scene.name;
  header["settings"] = {{"trials", o.trials},       {"time_s", plan_time},
                        {"iterations", iterations}, {"seed", o.seed},
                        {"samples", o.samples},     {"conservative", o.conservative},
                        {"refine", o.refine},       {"expert", "oracle"}};
  header["settings"]["answers"] =
      fixed ? "the fixed demonstration set of " + o.from_active : std::string("a new task each");
  header["shard"] = {{"index", shard.index}, {"count", shard.count}};
  header["notes"] = json::array();
  add_scene_objects(header, scene, truth);
  header["adjacent_pairs"] = adjacent_pairs;
  header["software_version"] = kVersion;

  json rows = json::array(), timing = json::array();
  const int mine = (o.trials - shard.index + shard.count - 1) / shard.count;
  int done = 0;
  for (int trial = shard.index; trial < o.trials && fixed; trial += shard.count) {
    const auto t0 = std::chrono::steady_clock::now();
    json row = fixed_set_trial(o, scene, scene_file, adjacency, answers, trial);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    timing.push_back({{"trial", trial},
                      {"seconds", {{"total", seconds}, {"expert", 0.0}, {"learning", seconds}}}});
    ++done;
    progress("trial " + std::to_string(trial) + ": " +
             std::to_string(row["demonstrations"].get<int>()) + " of the fixed set's pairs, " +
             "ranking " + (row["ranking_complete"].get<bool>() ? "complete" : "incomplete") + " [" +
             format_number(seconds) + " s]; " + std::to_string(done) + " of " +
             std::to_string(mine) + " in this shard done");
    rows.push_back(std::move(row));
  }
  for (int trial = shard.index; trial < o.trials && !fixed; trial += shard.count) {
    const auto t0 = std::chrono::steady_clock::now();
    json seconds = json::object();
    json row = fresh_trial({o, scene, scene_file, dir, iterations, plan_time}, trial, seconds);
    seconds["total"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    rows.push_back(row);
    timing.push_back({{"trial", trial}, {"seconds", seconds}});
    ++done;
    progress("trial " + std::to_string(trial) + ": " +
             (row["status"] == kTrialFinished
                  ? std::to_string(row["demonstrations"].get<int>()) + " demonstrations, ranking " +
                        (row["ranking_complete"].get<bool>() ? "complete" : "incomplete")
                  : std::string("failed")) +
             " [" + format_number(seconds["total"].get<double>()) + " s]; " + std::to_string(done) +
             " of " + std::to_string(mine) + " in this shard done");
  }
  return finish_run(dir, header, rows, timing, t_start);
}

}  // namespace sensei::app::experiment
