#pragma once
/// \file
/// \brief Paths evaluated under the scene's ground truth (costs "under the truth" in the seed's
/// Table 1 and Fig. 6): per-object and per-class deformation cost, the class ranks and the
/// same-behaviour rule, and a demonstration's task and poses.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "sensei/app/capture/recording.hpp"
#include "sensei/engine/deformation_cost.hpp"
#include "sensei/engine/geometry.hpp"
#include "sensei/engine/scene.hpp"
#include "sensei/engine/task.hpp"

namespace sensei::app::method {
using capture::Demonstration;

/// The scene's ground-truth sensitivities in object order; throws InputError naming the scene
/// file when an object has none (costs "under the ground truth" need every one).
std::vector<double> truth_sensitivities(const engine::Scene& scene);

/// Whether `sensitivities` ({name: value}) order every two objects of different ground truth as
/// the truth does (a missing value counts as wrong); nothing when an object has no truth.
std::optional<bool> ordered_like_truth(const engine::Scene& scene,
                                       const nlohmann::json& sensitivities);

/// \brief The deformable voxel cells a path displaces (what its features count).
struct DisplacedCells {
  std::vector<Eigen::Vector3d> centres;  ///< cell centres (m), in the order first displaced
  std::vector<int> objects;              ///< the object index of each cell
  double cell_size = 0.0;                ///< the voxel edge (m)
};

/// Appends to `out` the deformable cells of `displaced` from its `from`-th cell on (in the order
/// first displaced), as centres and objects; returns the number of cells of `displaced`, where
/// the next call goes on from.
std::size_t append_displaced_cells(const engine::VoxelModel& model,
                                   const engine::DisplacedVoxels& displaced, std::size_t from,
                                   DisplacedCells& out);

/// The cells `poses` displace as DeformationCost::path counts them: displace() at the first pose,
/// then motion() along each segment into one set, stopping at a rigid overlap.
DisplacedCells displaced_cells(const engine::DeformationCost& cost,
                               const std::vector<engine::Pose>& poses);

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

/// \brief The strict behaviour rule, in the seed's words (Sec. 5.1): plans "imitate the behavior
/// of the demonstrations by deforming the same objects with similar amounts of deformation",
/// except where "the planner found a path superior to the original demonstration".
///
/// "The same objects": each path's shares of its displaced volume per object (V_i / sum V) are
/// compared by their total variation distance, half the sum of |share_plan,i - share_demo,i|, in
/// [0, 1]: 0 when the two split their volume alike, 0.25 when a quarter of the volume moved to
/// other objects, 1 when they share no object. "Similar amounts": the plan's total displaced volume
/// within `volume_factor` of the demonstration's, either way. The plan keeps the behaviour when
/// both hold and it costs at most `cost_factor` times the demonstration under the truth, or when
/// it costs less than the demonstration (superior).
struct BehaviourRule {
  double share_distance = 0.1;  ///< the largest distance of the shares, in [0, 1)
  double volume_factor = 2.0;   ///< total volumes within this factor (>= 1)
  double cost_factor = 1.5;     ///< the plan's true cost at most this times the demonstration's
};

/// \brief How a plan compares with its demonstration under the strict rule.
struct BehaviourMatch {
  /// The shares' total variation distance (BehaviourRule), 0 when neither path displaces
  /// anything, 1 when only one does.
  double share_distance = 0.0;
  std::string most_changed;  ///< the object whose share changed most ("" when none did)
  double demo_share = 0.0, plan_share = 0.0;  ///< that object's shares in the two paths
  /// The plan's total displaced volume over the demonstration's: 1 when both are 0, infinity when
  /// only the demonstration's is.
  double volume_ratio = 1.0;
  /// The plan's true cost over the demonstration's: 1 when both are 0, infinity when only the
  /// demonstration's is.
  double cost_ratio = 1.0;
  bool superior = false;  ///< the plan costs less than the demonstration under the truth
  bool ok = false;        ///< superior, or shares, volume and cost within the rule
  /// The first condition that fails, e.g. "the shares differ by 0.26 (at most 0.1): H2 26 % in
  /// the demonstration, 0 % in the plan"; empty when ok.
  std::string problem;
};

/// The strict rule on a demonstration `demo` and its plan `plan` (both evaluated under the
/// truth), objects named as in `scene`.
BehaviourMatch strict_behaviour(const engine::Scene& scene, const TruthEvaluation& demo,
                                const TruthEvaluation& plan, const BehaviourRule& rule);

/// \brief The learned ratio of two classes beside the truth's.
struct ClassRatio {
  std::string lower, higher;  ///< class labels, `lower` less sensitive under the truth
  double truth = 0.0;         ///< S_higher / S_lower under the truth (geometric class means)
  /// The same ratio of the learned values; empty when a class has an object without one.
  std::optional<double> learned;
};

/// Every pair of classes of different ground truth, least sensitive pairs first: the ratio of the
/// geometric means of their objects' values, under `truth` and `learned` (object order).
std::vector<ClassRatio> class_ratios(const engine::Scene& scene, const std::vector<double>& truth,
                                     const std::vector<std::optional<double>>& learned);

/// class_ratios() as the summaries write them (docs/formats.md, `class_ratios`): per pair
/// `lower`, `higher`, `truth` and `learned` (null when the ratio has no learned value).
nlohmann::json class_ratios_json(const engine::Scene& scene, const std::vector<double>& truth,
                                 const std::vector<std::optional<double>>& learned);

/// The demonstration's probe poses: the task's start, then the pose after every step.
std::vector<engine::Pose> demonstration_poses(const Demonstration& demo,
                                              const engine::DemonstrationTask& task);

/// The task a demonstration embeds, parsed against `scene`.
engine::DemonstrationTask demonstration_task(const Demonstration& demo, const engine::Scene& scene);

}  // namespace sensei::app::method
