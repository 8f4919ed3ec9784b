#pragma once
/// \file
/// \brief Pictures and videos of a demonstration beside a plan (seed Fig. 5).

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "sensei/app/pipeline/truth_evaluation.hpp"

namespace sensei::app::pipeline {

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

}  // namespace sensei::app::pipeline
