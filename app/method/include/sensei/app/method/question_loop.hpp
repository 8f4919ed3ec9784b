#pragma once
/// \file
/// \brief The question loop of active learning (seed Sec. 4.2, Algorithm 1 with Algorithm 2 for
/// each task): the collector picks the next adjacent pair, a task is drawn for it, the expert
/// demonstrates it (or an earlier run's recording of the same task stands in), and the
/// preference its features show goes back to the collector, until it has no question left.
/// No picture, report or window: the pipeline draws the preference graph and writes the run's
/// documents from what this returns.

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "sensei/app/method/experts.hpp"
#include "sensei/app/method/untestable.hpp"
#include "sensei/engine/scene.hpp"
#include "sensei/learning/preference_graph.hpp"
#include "sensei/learning/task_generation.hpp"

namespace sensei::app::method {

/// Algorithm 2 for one draw: the task of the adjacent objects `a`, `b` (scene indices) with
/// `seed`. Throws engine::InputError when that draw admits no task (the loop draws again with
/// another seed, up to kTaskDraws draws).
using TaskDraw = std::function<learning::GeneratedTask(int a, int b, std::uint64_t seed)>;

/// A progress line (without the command's prefix); may do nothing.
using ProgressLine = std::function<void(const std::string&)>;

/// Draws of Algorithm 2 per task before a pair is given up as untestable.
constexpr int kTaskDraws = 3;

/// \brief How the loop asks and where it keeps what it is told.
struct QuestionLoopSettings {
  /// The run's seed: question q's task seed is question_seed(seed ^ "task", q) (a new draw or
  /// try derives its own from that).
  std::uint64_t seed = 1;
  /// Tasks tried per pair while its demonstrations tie (>= 1); a pair whose every try ties stays
  /// undecided (learning::Preferred::kUndecided).
  int tie_tries = 3;
  bool fresh = false;              ///< never reuse a recording found in `demos_dir`
  std::vector<int> redo;           ///< questions (from 1) asked again although a recording is there
  bool accept_short = false;       ///< as is_answer's: a take short of the target counts
  std::string features = "voxel";  ///< the recorded features the preference reads: voxel, sim
  learning::PreferenceThresholds thresholds;  ///< when two features tie
  /// Where each try's task (`NN-A-B[-tryK].json`) and recording (`.demo`) go; both folders must
  /// exist. After every answer `progress.json` (sensei-active-progress v1) is rewritten in the
  /// parent of `demos_dir`, so an interrupted run leaves an account of what was asked.
  std::string tasks_dir, demos_dir;
};

/// \brief What the loop asked and was told.
struct QuestionLoopResult {
  /// One entry per try, in order (active.json's "questions", docs/formats.md): question, try,
  /// a, b, reason, task_seed, task, task_tries, demo, reused, steps, reached, features (m^3 per
  /// object), preferred, notes, expert, seconds.
  nlohmann::json questions = nlohmann::json::array();
  std::vector<std::string> demo_files;  ///< every try's recording, in order
  /// Pairs (scene indices) whose every try tied, or whose later tries got no task: not ranked.
  std::vector<std::pair<int, int>> undecided;
  std::vector<UntestablePair> untestable;  ///< pairs whose first task could not be drawn
  int reused = 0;                          ///< recordings of an earlier run that stood in
  double task_seconds = 0.0;               ///< drawing and writing tasks (s, wall)
  double expert_seconds = 0.0;             ///< the expert's demonstrations (s, wall)
};

/// Asks `collector`'s questions until it has none left, recording each answer in it. A pair
/// whose first task cannot be drawn is untestable and recorded kUndecided; the run goes on.
/// `scene` names the objects; `expert` demonstrates (Expert::demonstrate, its errors go
/// through). Deterministic given the settings, the draws and the expert.
QuestionLoopResult ask_questions(learning::DemonstrationCollector& collector,
                                 const engine::Scene& scene, const TaskDraw& draw, Expert& expert,
                                 const QuestionLoopSettings& settings,
                                 const ProgressLine& progress);

}  // namespace sensei::app::method
