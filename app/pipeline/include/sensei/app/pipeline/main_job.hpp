#pragma once
/// \file
/// \brief The main job behind `sensei demo`: on a scene (cube6 by default) with the oracle
/// expert, active learning and recovery (`run_active_learning`), an RRT* plan of every demonstrated
/// task under the learned sensitivities, the comparison of demonstration and plan under the ground
/// truth, and a report (`DIR/report.md`) with its summary (`DIR/summary.json`, docs/formats.md,
/// "Demo summary"). The demonstrations can come from the person model instead, which follows the
/// oracle's plans with keys (live/person_model.hpp).

#include <cstdint>
#include <optional>
#include <string>

#include "sensei/app/method/person_settings.hpp"
#include "sensei/app/pipeline/active_run.hpp"

namespace sensei::app::pipeline {

/// \brief Everything `sensei demo` takes (the CLI flags of the same names).
struct PipelineOptions {
  std::string scene = "cube6";      ///< scene file or bundled scene name (needs ground truth)
  std::string out = "sensei-demo";  ///< run folder: active/, plans/, compare/, report.md, summary
  std::uint64_t seed = 1;           ///< the oracle's tasks and plans, the samples, the plans
  unsigned plan_iterations = 3000;  ///< oracle: RRT* iterations per plan at most (>= 1)
  unsigned plan_plateau = 600;      ///< oracle: plateau window in iterations (0: to the cap)
  int oracle_restarts = 1;          ///< oracle: independent plans per task, the cheapest wins
  double plan_time = 600.0;         ///< oracle: RRT* seconds per demonstration at most (> 0)
  int samples = 100;                ///< noisy samples per demonstration for learning (>= 1)
  /// The features the preferences are read from and learning uses: "voxel" (the deformation
  /// model's displaced volume) or "sim" (the soft-body simulation's, the seed's choice, slower).
  std::string features = "voxel";
  unsigned iterations = 600;  ///< plans: RRT* iterations per task (>= 1)
  double time = 600.0;        ///< plans: RRT* seconds per task at most (> 0), a safety net
  /// Plans: the cylinder probe is planned as this much thicker (m; < 0: one voxel; 0, the
  /// default: the true probe). The plans are always evaluated with the true probe.
  double plan_margin = 0.0;
  unsigned refine = 0;  ///< plans and the oracle: refinement moves after RRT* (0: off)
  /// Learning: plan rounds (LearnOptions::plan_rounds, >= 0). 5 by default, the best measured
  /// method on cube6 (docs/results.md); 0 is the seed's Eq. 1 alone.
  int plan_rounds = 5;
  /// Learning: the rank prior's weight (LearnOptions::rank_weight, >= 0; 0: off). 0.1 by default
  /// with the plan rounds, the best measured method (docs/results.md).
  double rank_weight = 0.1;
  int threads = 0;  ///< plans at once (0: one per core); the plans are the same
  /// A class counts as deformed (same_behaviour) when its objects' displaced volume exceeds this
  /// many voxel volumes (scene voxel_size^3) in total.
  double min_voxels = 0.5;
  /// The strict behaviour rule (BehaviourRule): the paths' shares of their volume per object at
  /// most this total variation distance apart, in [0, 1)...
  double behaviour_share_distance = 0.1;
  /// ...the plan's total displaced volume within this factor of the demonstration's (>= 1)...
  double behaviour_volume_factor = 2.0;
  /// ...and the plan's true cost at most this times the demonstration's (> 0).
  double behaviour_cost_factor = 1.5;
  std::string size = "480x360";  ///< each half of the comparison pictures, WxH pixels
  /// Side-by-side videos (demonstration replayed, plan simulated) of the first this many planned
  /// tasks (>= 0), about 7 s each on cube6.
  int videos = 2;
  /// Where task targets lie: "auto" (a cavity behind the seam where the scene has one, else free
  /// space behind it), "cavity" or "free" (learning::TargetRule; as `tasks generate`).
  std::string target_rule = "auto";
  /// Tasks' lean payoff: the least sensitivity ratio a task must tell apart (0: no check;
  /// learning::TaskGenerationSettings::lean_ratio, as `tasks generate --lean-ratio`).
  double lean_ratio = learning::TaskGenerationSettings{}.lean_ratio;
  /// Active learning's question selector: "heuristic" (Algorithm 1) or "information".
  std::string selector = "heuristic";
  /// Bootstrap draws for the learned values' intervals (0: none, else >= 2).
  int bootstrap = 200;
  /// Who demonstrates: "oracle" (plays its plans as input scripts) or "person" (a person model
  /// following the oracle's plans with keys, as `person` says).
  std::string expert = "oracle";
  /// Who makes the expert (not owned; outlives the run; ActiveOptions::experts); null: the
  /// oracle alone.
  const ExpertFactory* experts = nullptr;
  /// person: how the modelled person sees, moves and trembles; its `seed` is ignored.
  method::PersonModelSettings person;
  /// person: the seed of its draws; unset: `seed`.
  std::optional<std::uint64_t> person_seed;
  /// Reuse the recordings of `out`/active although its run record says they were made with
  /// other settings (ActiveOptions::reuse_recordings).
  bool reuse_recordings = false;
  bool fresh = false;  ///< record every demonstration again (ActiveOptions::fresh)
};

/// Runs the whole pipeline and writes `options.out` (summary.json, then the completed run record
/// run.json, atomically; run_record.hpp). Returns kExitOk when the ranking is complete, learning
/// succeeded, every task has a plan, and the expert's answers, the learned values' order and
/// every plan's behaviour (strict rule) agree with the ground truth; kExitInvalidResult otherwise
/// (the summary is still written and says why: `problems`). Throws InputError for bad option
/// values.
int run_pipeline(const PipelineOptions& options);

}  // namespace sensei::app::pipeline
