#pragma once
/// \file
/// \brief Planning with recovered sensitivities (seed Sec. 4.4): OMPL's RRT* over the probe's
/// space (5DoF cylinder: R^3 x SO(3) with the roll about the axis ignored; polygon probe: SE(2))
/// under the voxel deformation cost, towards a task-space goal region for the probe tip, with
/// incremental puncture, cut and void checks on every edge and a recheck of the returned path.
///
/// Costs are sum_i S_i V_i (DeformationCost; V in m^3, so a cost is S x m^3) plus an optional
/// `length_weight` per unit of state-space distance (m; rotations count as the probe's half
/// length times the angle). RRT* needs additive edge costs: an edge's cost counts the cells its
/// sweep newly displaces beyond those of its start configuration. The returned path's `cost` is
/// the path cost proper (every cell once along the whole path, DeformationCost::path).

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "sensei/engine/deformation_cost.hpp"
#include "sensei/engine/path.hpp"
#include "sensei/engine/task.hpp"
#include "sensei/planning/planning_model.hpp"

namespace sensei::planning {

/// \brief Knobs of one planning query.
struct PlanSettings {
  /// Which OMPL planner runs the query, by its registered name (planner_registry.hpp:
  /// "rrtstar", the seed's, by default). All share the objective, the validity, puncture and cut
  /// checks, the samplers and the recheck of the returned path. plan() throws
  /// std::invalid_argument on an unknown name.
  std::string planner = "rrtstar";
  double time_limit = 10.0;  ///< wall-clock seconds of RRT* (> 0)
  /// Stop after this many RRT* iterations as well (0: no limit). With a limit and a generous
  /// time, a plan depends only on its inputs and seed, not on the machine's load.
  unsigned max_iterations = 0;
  /// Stop early once RRT* has converged (0: off): when a path exists and the last
  /// `plateau_iterations` iterations lowered the best objective by less than `plateau_relative`
  /// of it in all. `max_iterations` and `time_limit` still cap the query.
  unsigned plateau_iterations = 0;
  double plateau_relative = 0.01;  ///< in [0, 1)
  std::uint32_t seed = 1;          ///< seeds every random choice of the query
  double length_weight = 1e-7;     ///< cost per metre of path length, >= 0 (the authors' (1-p)/p)
  double range = 0.0;       ///< RRT* maximum edge length (state-space distance); 0 = automatic
  double goal_bias = 0.05;  ///< fraction of RRT* samples drawn from the goal region
  /// Share of the uniform samples drawn near the task's straight insertion (the funnel's axis,
  /// from the start to the target at the seam) rather than over the whole workspace, in [0, 1].
  double corridor_fraction = 0.5;
  /// BIT*: samples per batch (> 0) and goal states drawn from the goal region at its start (> 0).
  unsigned batch_samples = 100;
  unsigned goal_samples = 20;
  /// RRT*'s neighbours: the k = rewire_factor * 2^(d+1) e (1 + 1/d) log(n) nearest tree states
  /// (OMPL's k-nearest RRT*, d the state dimension, n the tree size), > 0. OMPL's default 1.1
  /// keeps its asymptotic-optimality bound; on a 6-dimensional space that is about 450 log n,
  /// i.e. every state of a tree of a few thousand.
  double rewire_factor = 1.1;
  bool progress = false;  ///< print a progress line on stderr about once a second
  /// Cost candidate edges lazily (only those whose lower bound could win choose-parent or a
  /// rewire). The same decisions as OMPL's RRT*, which `false` runs, with far fewer sweeps.
  bool lazy_edge_costs = true;
  /// Refine the returned path with this many random local moves after RRT* (0: off), under the
  /// same cost and checks (path_refinement.hpp); the result is never costlier than RRT*'s path.
  unsigned refine_iterations = 0;
};

/// \brief How a planning query ended.
enum class PlanStatus {
  kSolved,         ///< a path reaching the goal region, rechecked as a whole
  kNoSolution,     ///< no path reached the goal region in the time
  kInvalidStart,   ///< the task's start pose is invalid (bounds, planes, rigid overlap)
  kRecheckFailed,  ///< paths were found but none survived the whole-path recheck
};
const char* to_string(PlanStatus status);

/// \brief The outcome of a planning query.
struct PlanResult {
  PlanStatus status = PlanStatus::kNoSolution;
  engine::ProbePath path;           ///< start to goal; empty unless kSolved
  double cost = 0.0;                ///< path cost under the planning sensitivities (S x m^3)
  double planner_cost = 0.0;        ///< RRT*'s objective value of its best path (edge sum + length)
  std::optional<double> true_cost;  ///< path cost under the scene's ground truth, when it has one
  engine::Features features;        ///< V_i of the path (m^3), scene object order
  double length = 0.0;              ///< distance travelled by the probe's centre (m)
  bool used_record_chain = false;   ///< the tree path failed the recheck; the checked chain is used
  double unrefined_cost = 0.0;      ///< `cost` of RRT*'s own path, before any refinement
  int refine_accepted = 0;          ///< refinement moves kept (0 without refinement)
  unsigned iterations = 0;          ///< planner iterations (RRT*: samples; BIT*: edges processed)
  long informed_rejections = 0;     ///< samples informed RRT* redrew (0 for the others)
  bool converged = false;           ///< stopped by the plateau rule (PlanSettings)
  double time = 0.0;                ///< seconds spent in RRT*
  std::uint32_t seed = 0;
  std::size_t tree_nodes = 0;    ///< RRT* tree vertices at the end
  std::size_t edge_records = 0;  ///< per-edge topology records made (valid edges, rewires)
  double bytes_per_node = 0.0;   ///< edge-record bytes per tree node (planner state excluded)
  long edges_checked = 0;        ///< motions checked by the puncture checker
  long edges_rejected = 0;       ///< of which rejected (rigid, puncture, cut, void)
  long sweeps = 0;               ///< motions swept (edge costs and checks share one sweep)
  long edge_costs = 0;           ///< RRT* edge costs computed
  long edge_costs_skipped = 0;   ///< candidate edges not costed: their lower bound could not win
  std::string failure;           ///< for kRecheckFailed/kInvalidStart: what failed
  /// (seconds, RRT*'s best objective value) each time it improved, checked every iteration
  std::vector<std::pair<double, double>> best_cost_trace;
};

/// Plans the probe from `task.start` until its tip is within `task.tolerance` of `task.target`,
/// minimising the deformation cost under `sensitivities` (one S > 0 per scene object, object
/// order) for `settings.time_limit` seconds. Throws std::invalid_argument on a sensitivity count
/// that does not match the scene or a non-positive time limit.
PlanResult plan(const PlanningModel& model, const engine::DemonstrationTask& task,
                const std::vector<double>& sensitivities, const PlanSettings& settings);

/// The same for a single plan: builds the PlanningModel of `cost` first (about 0.6 s on cube6;
/// keep a PlanningModel when planning more than once on one model).
PlanResult plan(const engine::DeformationCost& cost, const engine::DemonstrationTask& task,
                const std::vector<double>& sensitivities, const PlanSettings& settings);

}  // namespace sensei::planning
