#pragma once
/// \file
/// \brief Pictures and videos of a demonstration beside a plan (seed Fig. 5).

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "sensei/app/method/truth_evaluation.hpp"

namespace sensei::app::pipeline {

/// \brief Where a comparison is drawn: the cost model (its voxel model and scene) and the task.
struct ComparisonScene {
  const engine::DeformationCost& cost;
  const engine::DemonstrationTask& task;
};

/// \brief One path of a comparison picture and its evaluation under the ground truth.
struct EvaluatedPath {
  const std::vector<engine::Pose>& poses;
  const method::TruthEvaluation& evaluation;
};

/// \brief How a comparison looks: `camera` a preset or free camera (empty: the scene's default,
/// and in videos each half follows its tip), `view` each half's size in pixels.
struct ComparisonLook {
  std::string camera;
  cv::Size view;
};

/// The comparison picture (seed Fig. 5): both paths in the same frame, the demonstration in red
/// and the plan in blue (each probe at its last pose, its tip's path as a line, the voxel cells
/// it displaces as small cubes in the colour of their object, shaded towards its source's
/// colour: the demonstration's full size, the plan's smaller, inside them). Left: the action
/// view (engine::action_view of the demonstration's last pose towards the mean of the displaced
/// cells, or the target when there are none; cut away through
/// its axis, the probes translucent so the cells inside them show); right: `look.camera`. Below:
/// per-class cost bars under the ground truth.
cv::Mat comparison_picture(const ComparisonScene& where, const EvaluatedPath& demo,
                           const EvaluatedPath& plan, const ComparisonLook& look);

/// Writes the side-by-side video: `demo` replayed in the simulation (left) and `plan` executed
/// with engine::simulate_path (right), each half `look.view` pixels, about 30 frames per
/// simulated second, the shorter half holding its last frame. Each half follows its own tip in
/// the action view (with `look.camera`: that camera), coloured by displacement, its probe
/// translucent in its source's colour (red, blue) with the voxel cells displaced so far as cubes
/// (the cost's voxel model), its tip's path, and the other half's whole path thin; costs under
/// `truth` (one S per scene object). Returns the frames written.
int write_comparison_video(const std::string& file, const ComparisonScene& where,
                           const capture::Demonstration& demo,
                           const std::vector<engine::Pose>& plan, const std::vector<double>& truth,
                           const ComparisonLook& look);

}  // namespace sensei::app::pipeline
