#pragma once
/// \file
/// \brief Paths evaluated under the scene's ground truth (costs "under the truth" in the seed's
/// Table 1 and Fig. 6): per-object and per-class deformation cost, the class ranks and the
/// same-behaviour rule, and a demonstration's task and poses.

#include <string>
#include <vector>

#include "sensei/app/capture/recording.hpp"
#include "sensei/engine/deformation_cost.hpp"
#include "sensei/engine/geometry.hpp"
#include "sensei/engine/scene.hpp"
#include "sensei/engine/task.hpp"

namespace sensei::app::pipeline {
using capture::Demonstration;

/// The scene's ground-truth sensitivities in object order; throws InputError naming the scene
/// file when an object has none (costs "under the ground truth" need every one).
std::vector<double> truth_sensitivities(const engine::Scene& scene);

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

/// The demonstration's probe poses: the task's start, then the pose after every step.
std::vector<engine::Pose> demonstration_poses(const Demonstration& demo,
                                              const engine::DemonstrationTask& task);

/// The task a demonstration embeds, parsed against `scene`.
engine::DemonstrationTask demonstration_task(const Demonstration& demo, const engine::Scene& scene);

}  // namespace sensei::app::pipeline
