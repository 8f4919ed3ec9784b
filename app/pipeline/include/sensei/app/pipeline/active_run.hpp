#pragma once
/// \file
/// \brief The active-learning run behind `sensei active` (seed Sec. 4.2): Algorithm 1 asks for the
/// demonstrations that rank the scene's objects, Algorithm 2 generates each task, an expert
/// (oracle or a person) demonstrates it, and the sensitivities are learned from all of them
/// (`docs/formats.md`, "Active learning run").

#include <cstdint>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "sensei/app/method/experts.hpp"
#include "sensei/app/method/person_settings.hpp"
#include "sensei/engine/deformation_cost.hpp"
#include "sensei/engine/scene.hpp"
#include "sensei/learning/task_generation.hpp"

namespace sensei::app::pipeline {

struct ActiveOptions;

/// \brief Makes a run's expert from its options. The oracle needs nothing beyond this library;
/// the person model and the interactive expert live with the live window (live/person_model.hpp,
/// live/live_expert.hpp), so a program that offers them passes a factory that knows them (the
/// `sensei` CLI does). Without one a run offers the oracle alone, and the experiments, which
/// use the oracle only, never link the window's library.
class ExpertFactory {
 public:
  /// \brief One expert: its --expert name, a line of help, and how it is checked and made.
  struct Entry {
    std::string name, help;
    bool needs_window = false;  ///< the expert works in the live window (a person at the keys)
    /// Checks the expert's own options before any work (empty: nothing beyond the run's
    /// options); throws OptionError naming the flag.
    std::function<void(const ActiveOptions&)> check;
    /// The expert of the options for the scene, planning under the cost (both outlive it),
    /// asking at most the given number of questions. Throws as `check` does.
    std::function<std::unique_ptr<method::Expert>(const ActiveOptions&, const engine::Scene&,
                                                  const engine::DeformationCost&, int)>
        make;
  };
  /// A factory of `entries` (unique names, each with `make`). `refusal` (may be empty) is added
  /// to the error for an expert not among them (why the program offers no other).
  explicit ExpertFactory(std::vector<Entry> entries, std::string refusal = "");
  /// The experts this factory makes, in the order help lists them (the commands' --expert
  /// choices and help come from here).
  const std::vector<Entry>& experts() const { return entries_; }
  /// Checks the options of the expert `o.expert` before any work (for the interactive expert: a
  /// display, the input configuration, the window size); throws OptionError naming the flag,
  /// also for an expert this factory does not make (listing those it does).
  void check(const ActiveOptions& o) const;
  /// The expert of `o` (Entry::make). Throws OptionError for an expert this factory does not
  /// make, or as its `make` does.
  std::unique_ptr<method::Expert> make(const ActiveOptions& o, const engine::Scene& scene,
                                       const engine::DeformationCost& cost,
                                       int max_questions) const;

 private:
  const Entry& entry_of(const ActiveOptions& o) const;  // throws OptionError naming --expert
  std::vector<Entry> entries_;
  std::string refusal_;
};

/// The oracle's entry, for factories that offer more experts beside it.
ExpertFactory::Entry oracle_expert_entry();

/// The factory of the oracle alone: the default of ActiveOptions::experts.
const ExpertFactory& oracle_expert_factory();

/// The oracle's settings of `o` (its RRT* budgets, seed, noise and margin).
method::OracleSettings oracle_settings(const ActiveOptions& o);

/// The person model's settings of `o`, with its seed (person_seed, else seed).
method::PersonModelSettings person_settings(const ActiveOptions& o);

/// \brief Everything `sensei active` takes (the CLI flags of the same names).
struct ActiveOptions {
  std::string scene;   ///< scene file or bundled scene name
  std::string expert;  ///< "oracle", "person" (live/person_model.hpp) or "interactive"
  /// Who makes the expert (not owned; outlives the run); null: oracle_expert_factory().
  const ExpertFactory* experts = nullptr;
  std::string out;  ///< run folder (tasks/, demos/, preference.*, sensitivities.json)
  std::string features = "voxel";  ///< "voxel" or "sim": preferences and learning
  std::string input = "keyboard";  ///< interactive device
  std::string input_config, camera;
  std::string size = "960x720";  ///< interactive window WxH
  bool conservative = false;     ///< ask every adjacent pair once
  /// How the next pair is chosen: "heuristic" (Algorithm 1) or "information"
  /// (learning/information_selector.hpp); ignored when `conservative`.
  std::string selector = "heuristic";
  /// Bootstrap draws for the learned values' intervals (LearnOptions::bootstrap; 0: none): the
  /// sensitivities file has an `uncertainty` block and the run folder `intervals.png`, `.svg`.
  int bootstrap = 200;
  bool fresh = false;  ///< do not reuse demonstrations already in `out`
  /// Reuse the recordings in `out` although its run record (run_record.hpp) says they were made
  /// with other settings, or has none; the new record lists the differences.
  bool reuse_recordings = false;
  /// Keep the run record `out`/run.json: refuse a re-run whose recordings were made with other
  /// settings, and remove at the end the earlier run's outputs this run did not write. Off when
  /// a caller keeps its own record of the folder.
  bool run_record = true;
  /// Interactive: a take that stopped short of the target counts as an answer without the
  /// person's confirmation at its summary.
  bool accept_short = false;
  bool hide_names = false;         ///< interactive: the window labels objects by number, not name
  std::string controls = "probe";  ///< interactive: "probe" or "world" (live::ControlFrame)
  /// Questions (numbers from 1) asked again although their folder holds an answer: the other
  /// answers are reused.
  std::vector<int> redo;
  std::uint64_t seed = 1;           ///< tie-breaks, tasks, oracle plans and samples
  int samples = 100;                ///< noisy samples per demonstration for learning (>= 1)
  double plan_time = 600.0;         ///< oracle: RRT* seconds per task at most (> 0)
  unsigned plan_iterations = 3000;  ///< oracle: RRT* iterations per plan at most (0: time only)
  unsigned plan_plateau = 600;      ///< oracle: plateau window in iterations (0: to the cap)
  int oracle_restarts = 1;          ///< oracle: independent plans per task, the cheapest wins
  unsigned refine = 0;              ///< oracle: refinement moves after each RRT* plan (0: off)
  int plan_rounds = 0;              ///< learning: plan rounds (LearnOptions::plan_rounds, >= 0)
  double rank_weight = 0.0;         ///< learning: the rank prior (LearnOptions::rank_weight, >= 0)
  double oracle_noise = 0.0;        ///< oracle: log-normal noise on the truth it plans under
  double oracle_margin = 0.0;       ///< oracle: probe margin in m (< 0: one voxel; 0: none)
  double relative_tie = 0.1;        ///< tie when the features differ by at most this fraction
  double absolute_tie = 0.0;        ///< tie when both features are at most this (m^3)
  /// Tasks tried per pair while demonstrations tie (>= 1); a pair whose every try ties stays
  /// undecided (learning::Preferred::kUndecided), so the ranking says it is not known.
  int tie_tries = 3;
  /// Algorithm 2's settings for every task (the target rule, ranges, checks). A pair without a
  /// task in three draws is recorded in active.json's "untestable" with the generator's reason
  /// and left undecided; the run goes on.
  learning::TaskGenerationSettings tasks;
  /// Progress lines go to stderr as "<prefix>: ..."; empty: no progress lines.
  std::string progress_prefix = "sensei active";
  /// person: how the modelled person sees, moves and trembles (live/person_model.hpp); it
  /// follows the oracle's plan (the oracle fields). Its `seed` is ignored: see person_seed.
  method::PersonModelSettings person;
  /// person: the seed of its random draws; unset: `seed`.
  std::optional<std::uint64_t> person_seed;
};

/// Runs active learning as `sensei active` does and writes the run folder, `active.json` and then
/// the completed run record (`run.json`, run_record.hpp) last. Throws InputError before any work
/// when the folder's recordings were made with other settings (check_run_record).
/// Returns the active.json document (docs/formats.md, "Active learning run"): its "ranking"
/// says whether the ranking is complete and "learning_error" is null when learning succeeded.
/// Throws InputError for bad options, scenes or an expert that cannot demonstrate a task; a pair
/// without a task does not stop the run (active.json, "untestable").
nlohmann::json run_active_learning(const ActiveOptions& options);

}  // namespace sensei::app::pipeline
