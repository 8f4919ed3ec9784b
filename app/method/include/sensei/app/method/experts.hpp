#pragma once
/// \file
/// \brief Experts for active learning (seed Sec. 4.2): given a demonstration task, an
/// expert returns a `sensei-demo` recording of it (recording.hpp). `oracle` is a simulated
/// expert that knows the scene's ground-truth sensitivities: it plans under them (RRT*,
/// planning/planner.hpp) and plays the plan as an input script through the same
/// record_demonstration as a person's, so its recordings replay with `sensei replay --check`.
/// The person model (live/person_model.hpp) follows the oracle's plan with keys; the
/// interactive expert (live/live_expert.hpp) asks a person in the live window.

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sensei/app/capture/recording.hpp"
#include "sensei/engine/deformation_cost.hpp"
#include "sensei/engine/scene.hpp"
#include "sensei/engine/task.hpp"
#include "sensei/engine/voxel_model.hpp"
#include "sensei/planning/planner.hpp"
#include "sensei/planning/planning_model.hpp"

namespace sensei::app::method {
using capture::Demonstration;
using capture::record_demonstration;
using capture::ScriptDevice;

/// \brief What an expert delivered for one task.
struct ExpertResult {
  std::string demo_file;  ///< the sensei-demo recording written
  Demonstration demo;     ///< the recording as written (complete, with both features)
  /// Distance (m) from the recording's last tip position to the target; <= task.tolerance when
  /// demo.reached.
  double distance_to_target = 0.0;
  /// Human-readable remarks, e.g. "stopped short: ..." or the planner's status; may be empty.
  std::vector<std::string> notes;
  /// Expert-specific facts for run summaries (the oracle: plan status, iterations, seconds,
  /// planned features).
  nlohmann::json details = nlohmann::json::object();
};

/// \brief A source of demonstrations.
class Expert {
 public:
  virtual ~Expert() = default;
  /// "oracle", "person" or "interactive".
  virtual std::string name() const = 0;
  /// Demonstrates `task` into the file `out` (overwritten), `question` counting from 1 (seeds
  /// and window titles). `work_dir` may receive side files (the oracle's plan and input script).
  /// Throws InputError when the task cannot be demonstrated at all (the oracle found no plan; the
  /// person quit).
  virtual ExpertResult demonstrate(const engine::DemonstrationTask& task, const std::string& out,
                                   const std::string& work_dir, int question) = 0;
  /// Whether a complete recording of the same task found in a run folder (an earlier run's) may
  /// stand for this expert's answer. The default: any recording but a person model's (their
  /// device name starts with "person"), whose takes are not an oracle's or a live person's.
  virtual bool reuses(const Demonstration& demo) const;
};

/// \brief The scene a planner plans in when it keeps a safety margin, as the oracle does: the
/// scene with its cylinder probe's radius grown by the margin, with that scene's voxel model and
/// deformation cost (voxelising cube6 takes about 2 s). A plan made here is evaluated, recorded
/// and compared with the true probe. Planar probes get no margin.
class MarginPlanningModel {
 public:
  /// `cost` (and its model and scene) must outlive this object. `margin` in m; < 0: one voxel of
  /// the scene, 0: the true probe (then cost() is `cost` and nothing is built). Throws
  /// OptionError(run, option, ...) when `margin` is not finite (`option` names the margin among
  /// the options of `run`).
  MarginPlanningModel(const engine::DeformationCost& cost, double margin, const std::string& run,
                      const std::string& option);
  /// The margin in effect (m): 0 for planar probes or margin 0.
  double margin() const { return margin_; }
  /// The cost to plan under: the thickened scene's, or the true one when the margin is 0.
  const engine::DeformationCost& cost() const { return thick_cost_ ? *thick_cost_ : cost_; }
  /// cost() with its objects' rest topology, for planning::plan (built once, shared by plans).
  const planning::PlanningModel& planning() const { return *planning_; }

 private:
  const engine::DeformationCost& cost_;
  double margin_ = 0.0;
  std::unique_ptr<engine::Scene> thick_scene_;
  std::unique_ptr<engine::VoxelModel> thick_model_;
  std::unique_ptr<engine::DeformationCost> thick_cost_;
  std::unique_ptr<planning::PlanningModel> planning_;
};

/// \brief Settings of the oracle. Prefer an iteration limit with a generous time: then a plan,
/// and so the whole run, depends only on the inputs and seeds, not on the machine's load.
///
/// The oracle must answer as the truth would, so it plans until RRT* has converged: each plan
/// stops when its last `plateau_iterations` iterations improved the best cost by less than
/// `plateau_relative` (planning::PlanSettings), or at `max_iterations`; of `restarts` such
/// plans (independent seeds) it records the cheapest.
struct OracleSettings {
  double time_limit = 600.0;          ///< RRT* wall seconds per plan (> 0), a safety net
  unsigned max_iterations = 3000;     ///< RRT* iterations per plan at most (0: time only)
  unsigned plateau_iterations = 600;  ///< the plateau rule's window (0: run to the cap)
  double plateau_relative = 0.01;     ///< the plateau rule's improvement threshold
  int restarts = 1;                   ///< independent plans per task (>= 1); the cheapest wins
  unsigned refine_iterations = 0;     ///< refinement moves after each plan (0: off)
  std::uint64_t seed = 1;             ///< with the question number, seeds every plan and the noise
  /// Imperfect expert: the sensitivities it plans under are the ground truth times
  /// exp(noise * z_i), z_i standard normal per object and question (0: the exact truth).
  double noise = 0.0;
  double length_weight = 1e-7;  ///< as PlanSettings::length_weight
  /// The oracle plans as if the cylinder probe were this much thicker (m; < 0: one voxel of the
  /// scene; 0, the default: the true probe), an option for experiments with a cautious expert.
  /// The recording is always made and measured with the true probe.
  double margin = 0.0;
};

/// A plan (poses from start to goal) as a sensei-input-script v1 document (docs/formats.md):
/// per plan segment one timed constant-velocity segment at the scene's simulation.probe_speed
/// (centre travel plus the probe's half length times the turn, as simulate_path counts it),
/// rounded up to whole simulation steps so that the script device replays the segment exactly,
/// then a finish event. Cylinder probes turn by the smallest rotation taking one axis to the next
/// (the roll is immaterial); planar probes turn about +z.
nlohmann::json path_to_input_script(const engine::Scene& scene,
                                    const std::vector<engine::Pose>& poses,
                                    const std::string& description);

/// \brief The oracle's plan of one task, before it is recorded.
struct OraclePlan {
  /// The cheapest solved attempt (status kSolved; its `seed` is the attempt's plan seed).
  planning::PlanResult plan;
  /// The sensitivities planned under, scene object order (the truth when noise is 0).
  std::vector<double> sensitivities;
  /// Per attempt: seed, status, iterations, converged, seconds, cost (null unless solved).
  nlohmann::json attempts = nlohmann::json::array();
};

/// The oracle. `cost` (and its model and scene) must outlive it. Throws InputError naming the
/// scene file when an object has no ground-truth sensitivity, and std::invalid_argument on
/// settings out of range (time_limit > 0 s, restarts >= 1, plateau_relative in [0, 1), noise >= 0;
/// the commands check their flags before).
class OracleExpert : public Expert {
 public:
  OracleExpert(const engine::DeformationCost& cost, OracleSettings settings);
  std::string name() const override { return "oracle"; }
  /// Plans under the (noisy) truth with seed derived from settings.seed and `question`, writes
  /// `work_dir/<stem>.plan.csv` and `<stem>.input.json` (stem: out's file name without
  /// extension), records the script with a ScriptDevice into `out`, and checks the recording
  /// reaches the target (a note otherwise: the funnel stopped it short). Throws InputError
  /// naming the task when no plan is found.
  ExpertResult demonstrate(const engine::DemonstrationTask& task, const std::string& out,
                           const std::string& work_dir, int question) override;
  /// The sensitivities planned under for `question` (the truth when noise is 0).
  std::vector<double> planning_sensitivities(int question) const;
  /// The plan demonstrate() records for `task` and `question`: settings.restarts RRT* plans
  /// with seeds from settings.seed and `question`, the cheapest under planning_sensitivities.
  /// Throws InputError naming the task when no attempt found a plan. Other experts (the person
  /// model) follow this plan.
  OraclePlan plan_task(const engine::DemonstrationTask& task, int question) const;
  /// The scene's true cost this oracle records and measures with.
  const engine::DeformationCost& cost() const { return cost_; }

 private:
  const engine::DeformationCost& cost_;  // the true scene's (recording, features)
  OracleSettings settings_;
  std::vector<double> truth_;
  MarginPlanningModel planning_;  // the scene planned in (with the margin)
};

/// Whether a recording counts as an answer of active learning: complete and finished, and, for
/// a person's take (any device but an input script), it reached the target, or the person
/// confirmed it short of the target (`confirmed_short`), or `accept_short`.
bool is_answer(const Demonstration& demo, bool accept_short);

/// A per-question seed from a run seed: splitmix64 of seed and question (never 0).
std::uint64_t question_seed(std::uint64_t seed, int question);

}  // namespace sensei::app::method
