#pragma once
/// \file
/// \brief Refinement of a planned path under the planner's own cost and checks (seed Sec. 4.4):
/// RRT* in seconds returns a valid but unconverged path; local moves of its waypoints lower its
/// cost while every check the planner makes still holds.
///
/// The objective is the path cost sum_i S_i V_i (DeformationCost::path: every cell once along the
/// whole path, S x m^3) plus `length_weight` per unit of distance travelled (centre travel plus
/// the probe's lever times the turn, m). A candidate path is valid when every pose's centre lies
/// in the workspace, every pose and every interpolation step of every motion respects the task's
/// collision planes, no pose overlaps rigid material, and the puncture checker finds no new hole,
/// cut or void along the whole path (PunctureChecker::check_path). The first and the last pose
/// never move, so the path still starts at the task's start and ends in its goal region.

#include <cstdint>
#include <vector>

#include "sensei/engine/deformation_cost.hpp"
#include "sensei/engine/geometry.hpp"
#include "sensei/engine/task.hpp"
#include "sensei/planning/planning_model.hpp"

namespace sensei::planning {

/// \brief Knobs of one refinement.
struct RefineSettings {
  unsigned iterations = 300;    ///< random local moves tried (0: shortcuts only)
  std::uint32_t seed = 1;       ///< seeds every random choice
  double length_weight = 1e-7;  ///< cost per metre travelled, >= 0 (as PlanSettings)
  double max_segment =
      0.03;  ///< motions longer than this (m) are split first, so waypoints can bend
};

/// \brief What a refinement did.
struct RefineResult {
  std::vector<engine::Pose> poses;  ///< the refined path (the input when nothing improved)
  double objective_before = 0.0;    ///< objective of the input path
  double objective_after = 0.0;     ///< objective of `poses` (<= objective_before)
  int accepted = 0;                 ///< moves and shortcuts that lowered the objective
  int tried = 0;                    ///< candidate paths evaluated
};

/// Refines `poses` (a valid path of `task`, at least two poses) under `sensitivities` (one S >= 0
/// per scene object, object order): greedy shortcuts (drop an inner waypoint), then every motion
/// longer than `max_segment` split at equal steps, then `iterations` random moves of one inner
/// waypoint (a Gaussian offset of the centre with a scale drawn log-uniformly in [0.5 mm, 2 cm],
/// and half the time a turn of the axis, cylinders, or of the heading, planar probes, with a
/// scale in [0.002, 0.05] rad), then shortcuts again. A change is kept only when the candidate is
/// valid (file comment) and lowers the objective, so the result is never worse. Deterministic
/// for a given seed. Throws std::invalid_argument on a sensitivity count that does not match
/// the scene or fewer than two poses.
RefineResult refine_path(const PlanningModel& model, const engine::DemonstrationTask& task,
                         const std::vector<double>& sensitivities,
                         const std::vector<engine::Pose>& poses, const RefineSettings& settings);

/// The same building the PlanningModel of `cost` first.
RefineResult refine_path(const engine::DeformationCost& cost, const engine::DemonstrationTask& task,
                         const std::vector<double>& sensitivities,
                         const std::vector<engine::Pose>& poses, const RefineSettings& settings);

}  // namespace sensei::planning
