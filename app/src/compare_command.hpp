#pragma once
/// \file
/// \brief `sensei compare DEMO PLAN`: a demonstration and a plan for the same task side by side
/// (seed Fig. 5), with per-object and per-class deformation cost under the scene's ground truth
/// and the seed's error E(S_hat, S) = C_S(demo) - C_S(plan). The evaluation helpers are shared
/// with `sensei experiment`.

#include <CLI/CLI.hpp>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "sensei/app/capture/recording.hpp"
#include "sensei/engine/deformation_cost.hpp"
#include "sensei/engine/geometry.hpp"
#include "sensei/engine/scene.hpp"
#include "sensei/engine/task.hpp"

namespace sensei::app {
using capture::Demonstration;

/// The scene's ground-truth sensitivities in object order; throws InputError naming the scene
/// file when an object has none (costs "under the ground truth" need every one).
std::vector<double> truth_sensitivities(const engine::Scene& scene);

/// \brief A path evaluated under the ground truth with the voxel deformation cost.
struct TruthEvaluation {
  bool valid = true;                ///< false when the path overlaps rigid material
  engine::Features volumes;         ///< V_i (m^3), object order
  std::vector<double> object_cost;  ///< S_i V_i (S x m^3), object order
  std::vector<double> class_cost;   ///< sums of object_cost per Scene::class_labels() entry
  double total = 0.0;               ///< sum_i S_i V_i
};

/// Evaluates `poses` with DeformationCost::path and weights by `truth` (one S per object).
TruthEvaluation evaluate_under_truth(const engine::DeformationCost& cost,
                                     const std::vector<engine::Pose>& poses,
                                     const std::vector<double>& truth);

/// The class ranks of `scene`: for each Scene::class_labels() entry its rank 1..K when the
/// classes are sorted by their objects' largest ground-truth S (`truth`, object order), least
/// sensitive first (on cube6: L 1, M 2, H 3). Ties share the lower rank.
std::vector<int> class_ranks(const engine::Scene& scene, const std::vector<double>& truth);

/// The rank (class_ranks) of the most sensitive class whose objects `e` deforms by more than
/// `min_volume` m^3 in total; 0 when it deforms none.
int deformed_class_rank(const engine::Scene& scene, const std::vector<double>& truth,
                        const TruthEvaluation& e, double min_volume = 0.0);

/// The label of a deformed_class_rank(): the class label, or "none" for 0.
std::string class_rank_label(const engine::Scene& scene, const std::vector<double>& truth,
                             int rank);

/// Whether a plan keeps a demonstration's behaviour: the plan deforms the same class
/// as the demonstration or a cheaper one, i.e. deformed_class_rank(plan) <=
/// deformed_class_rank(demo), both with `min_volume`.
bool same_behaviour(const engine::Scene& scene, const std::vector<double>& truth,
                    const TruthEvaluation& demo, const TruthEvaluation& plan,
                    double min_volume = 0.0);

/// The demonstration's probe poses: the task's start, then the pose after every step.
std::vector<engine::Pose> demonstration_poses(const Demonstration& demo,
                                              const engine::DemonstrationTask& task);

/// The task a demonstration embeds, parsed against `scene`.
engine::DemonstrationTask demonstration_task(const Demonstration& demo, const engine::Scene& scene);

/// The side-by-side picture (seed Fig. 5): the scene at rest with the probe at the last pose of
/// each path and each probe centre's path drawn as a polyline, demonstration left, plan right,
/// and per-class cost bars below. `view` is each half's size in pixels.
cv::Mat comparison_picture(const engine::Scene& scene, const engine::DemonstrationTask& task,
                           const std::vector<engine::Pose>& demo,
                           const std::vector<engine::Pose>& plan, const TruthEvaluation& demo_eval,
                           const TruthEvaluation& plan_eval, const std::string& camera,
                           cv::Size view);

/// Writes the side-by-side video: `demo` replayed in the simulation (left) and `plan` executed
/// with engine::simulate_path (right), each half `view` pixels, about 30 frames per simulated
/// second, the shorter half holding its last frame. Returns the frames written.
int write_comparison_video(const std::string& file, const engine::Scene& scene,
                           const engine::DemonstrationTask& task, const Demonstration& demo,
                           const std::vector<engine::Pose>& plan, const std::vector<double>& truth,
                           const std::string& camera, cv::Size view);

/// Adds `compare` under `parent`; `exit_code` receives the run's result.
void add_compare_command(CLI::App& parent, int& exit_code);

}  // namespace sensei::app
