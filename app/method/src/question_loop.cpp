#include "sensei/app/method/question_loop.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "sensei/app/capture/recording.hpp"
#include "sensei/app/method/recording_use.hpp"
#include "sensei/app/wall_clock.hpp"
#include "sensei/engine/error.hpp"
#include "sensei/engine/task.hpp"

namespace sensei::app::method {
namespace {

namespace fs = std::filesystem;
using capture::read_demonstration;
using nlohmann::json;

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
    if (recording_problem(d, &scene) || !is_answer(d, accept_short) || !expert.reuses(d))
      return false;
    if (json::parse(d.task_json) != json::parse(engine::format_task(task, scene))) return false;
    *demo = std::move(d);
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

// What every question of one loop shares.
struct Loop {
  const engine::Scene& scene;
  const TaskDraw& draw;
  Expert& expert;
  const QuestionLoopSettings& settings;
  const ProgressLine& progress;
  std::vector<std::string> names;
  QuestionLoopResult result;
};

// Try `attempt` of question `q`: the task (its own seed; a few draws when a seed admits none),
// written to the tasks folder.
std::pair<learning::GeneratedTask, std::uint64_t> draw_task(Loop& loop, int q, int attempt, int a,
                                                            int b, const std::string& ask) {
  std::uint64_t task_seed = question_seed(loop.settings.seed ^ 0x7461736bULL, q);
  if (attempt > 1) task_seed = question_seed(task_seed, attempt);
  // A seed whose edge points admit no target within the generator's tries is followed by
  // another (bounded): the pair is still adjacent, only that draw was unlucky.
  for (int draw = 1;; ++draw) {
    try {
      return {loop.draw(a, b, task_seed), task_seed};
    } catch (const engine::InputError& e) {
      if (draw == kTaskDraws) throw NoTaskError(e.what());
      loop.progress(ask + ": " + e.what() + "; drawing again");
      task_seed = question_seed(task_seed, 1000 + draw);
    }
  }
}

// The progress line of an answer: both features and the preference they show.
struct AnswerLine {
  std::string ask, name_a, name_b, features;  // features: the extractor's name
  double feature_a = 0, feature_b = 0;        // m^3
  learning::Preferred preferred = learning::Preferred::kTie;
  bool reached = false;
  double seconds = 0;  // the expert's
};

std::string format_answer(const AnswerLine& l) {
  std::ostringstream line;
  line << l.ask << ": " << l.name_a << " " << l.feature_a << " m^3, " << l.name_b << " "
       << l.feature_b << " m^3 (" << l.features << ") -> "
       << (l.preferred == learning::Preferred::kTie
               ? std::string("tie")
               : (l.preferred == learning::Preferred::kA ? l.name_a : l.name_b) +
                     " deformed (less sensitive)")
       << (l.reached ? "" : "; did NOT reach the target") << " [" << static_cast<int>(l.seconds)
       << " s]";
  return line.str();
}

// Try `attempt` of question q (pair a, b): draws its task, gets or reuses the demonstration,
// appends it to the questions, and returns the preference its features show.
learning::Preferred ask_once(Loop& loop, int q, int attempt, const learning::AskedPair& asked) {
  const QuestionLoopSettings& s = loop.settings;
  const std::vector<std::string>& names = loop.names;
  const int a = asked.a, b = asked.b;
  const std::string stem = two_digits(q) + "-" + names[a] + "-" + names[b] +
                           (attempt > 1 ? "-try" + std::to_string(attempt) : "");
  const std::string ask = "question " + std::to_string(q) +
                          (attempt > 1 ? " (try " + std::to_string(attempt) + ")" : "");
  loop.progress(ask + ": " + names[a] + " or " + names[b] + " (" +
                learning::ask_reason_name(asked.reason) + "), generating the task...");
  auto t0 = Clock::now();
  const auto [generated, task_seed] = draw_task(loop, q, attempt, a, b, ask);
  const std::string task_file = (fs::path(s.tasks_dir) / (stem + ".json")).string();
  engine::write_file_atomically(task_file, engine::format_task(generated.task, loop.scene));
  loop.result.task_seconds += seconds_since(t0);

  const std::string demo_file = (fs::path(s.demos_dir) / (stem + ".demo")).string();
  t0 = Clock::now();
  ExpertResult result;
  const bool redo = std::find(s.redo.begin(), s.redo.end(), q) != s.redo.end();
  if (redo) loop.progress(ask + ": asked again (--redo)");
  const bool again =
      !s.fresh && !redo &&
      reusable(demo_file, loop.scene, generated.task, loop.expert, s.accept_short, &result.demo);
  if (again) {
    ++loop.result.reused;
    result.demo_file = demo_file;
    loop.progress(ask + ": reusing " + demo_file);
  } else {
    loop.progress(ask + ": task " + generated.task.name + " (" + std::to_string(generated.tries) +
                  " tries), asking the " + loop.expert.name() + "...");
    result = loop.expert.demonstrate(generated.task, demo_file, s.demos_dir, q);
  }
  const double expert_seconds = seconds_since(t0);
  loop.result.expert_seconds += expert_seconds;
  const std::vector<double> v = features_of(loop.scene, result.demo, s.features);
  const learning::Preferred preferred = learning::preferred_from_features(v, a, b, s.thresholds);
  loop.result.demo_files.push_back(demo_file);
  loop.progress(format_answer({ask, names[a], names[b], s.features, v[a], v[b], preferred,
                               result.demo.reached, expert_seconds}));
  for (const auto& note : result.notes) loop.progress(ask + ": " + note);
  json features = json::object();
  for (std::size_t i = 0; i < names.size(); ++i) features[names[i]] = v[i];
  json& questions = loop.result.questions;
  questions.push_back({{"question", q},
                       {"try", attempt},
                       {"a", names[a]},
                       {"b", names[b]},
                       {"reason", learning::ask_reason_name(asked.reason)},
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
      (fs::path(s.demos_dir).parent_path() / "progress.json").string(),
      json({{"format", "sensei-active-progress"}, {"version", 1}, {"questions", questions}})
              .dump(2) +
          "\n");
  return preferred;
}

// Asks question q on up to tie_tries tasks while they tie. A pair whose first task cannot be
// drawn is untestable (returns kUndecided); one whose later tasks cannot keeps its ties
// (undecided).
learning::Preferred ask_pair(Loop& loop, int q, const learning::AskedPair& asked) {
  const std::vector<std::string>& names = loop.names;
  learning::Preferred preferred = learning::Preferred::kTie;
  for (int attempt = 1;
       attempt <= loop.settings.tie_tries && preferred == learning::Preferred::kTie; ++attempt) {
    try {
      preferred = ask_once(loop, q, attempt, asked);
    } catch (const NoTaskError& e) {
      loop.progress("question " + std::to_string(q) + ": no task for " + names[asked.a] + ", " +
                    names[asked.b] + " (" + e.what() + ")" +
                    (attempt == 1 ? "; the pair is untestable, the run goes on"
                                  : "; the pair keeps its ties"));
      if (attempt == 1) loop.result.untestable.push_back({asked.a, asked.b, e.what()});
      return learning::Preferred::kUndecided;
    }
  }
  return preferred;
}

}  // namespace

QuestionLoopResult ask_questions(learning::DemonstrationCollector& collector,
                                 const engine::Scene& scene, const TaskDraw& draw, Expert& expert,
                                 const QuestionLoopSettings& settings,
                                 const ProgressLine& progress) {
  if (settings.tie_tries < 1) throw std::invalid_argument("ask_questions: tie_tries < 1");
  Loop loop{scene, draw, expert, settings, progress, {}, {}};
  for (const auto& o : scene.objects) loop.names.push_back(o.name);
  const std::vector<std::string>& names = loop.names;
  for (int q = 1;; ++q) {
    const auto asked = collector.next();
    if (!asked) break;
    const int a = asked->a, b = asked->b;
    // A tie tells nothing about the pair: ask again on a new task (its own seed), up to
    // tie_tries tasks; when every one ties, the pair stays undecided (unranked).
    const std::size_t untestable_before = loop.result.untestable.size();
    learning::Preferred preferred = ask_pair(loop, q, *asked);
    if (preferred == learning::Preferred::kTie) {
      preferred = learning::Preferred::kUndecided;
      loop.result.undecided.emplace_back(a, b);
      progress("question " + std::to_string(q) + ": " + std::to_string(settings.tie_tries) +
               " tasks all tied: " + names[a] + " and " + names[b] +
               " stay undecided (not ranked by this pair)");
    } else if (preferred == learning::Preferred::kUndecided &&
               loop.result.untestable.size() == untestable_before) {
      loop.result.undecided.emplace_back(a, b);
    }
    collector.record(preferred);
  }
  return std::move(loop.result);
}

}  // namespace sensei::app::method
