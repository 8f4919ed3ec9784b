#include "sensei/planning/planner.hpp"

#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/PlannerData.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/base/spaces/SE3StateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <unordered_map>

#include "lazy_rrtstar.hpp"
#include "planner_ompl.hpp"
#include "planners/planner_entry.hpp"
#include "sensei/engine/collision_planes.hpp"
#include "sensei/engine/sensitivities.hpp"
#include "sensei/planning/path_refinement.hpp"
#include "sensei/planning/puncture_checker.hpp"

namespace sensei::planning {
namespace ob = ompl::base;
namespace og = ompl::geometric;

const char* to_string(PlanStatus status) {
  switch (status) {
    case PlanStatus::kSolved:
      return "solved";
    case PlanStatus::kNoSolution:
      return "no_solution";
    case PlanStatus::kInvalidStart:
      return "invalid_start";
    case PlanStatus::kRecheckFailed:
      return "recheck_failed";
  }
  return "?";
}

using namespace detail;  // NOLINT: the OMPL glue of this file

namespace {

// The probe's state space (5DoF: R^3 x SO(3); planar: SE(2)) over the workspace, sampling
// through the funnel sampler.
ob::StateSpacePtr make_space(Context& ctx, const engine::DeformationCost& cost,
                             std::uint32_t seed) {
  const engine::Scene& scene = *ctx.scene;
  ob::StateSpacePtr space;
  if (ctx.five_dof) {
    const auto& cyl = std::get<engine::CylinderProbe>(scene.probe);
    ctx.half_length = 0.5 * cyl.length;
    auto s = std::make_shared<Space5>();
    ob::RealVectorBounds b(3);
    for (int i = 0; i < 3; ++i) {
      b.setLow(i, scene.workspace.min()[i]);
      b.setHigh(i, scene.workspace.max()[i]);
    }
    s->setBounds(b);
    // SO(3) distance is half the rotation angle: weighting it by the length makes a rotation
    // about the centre count as the tip's travel.
    s->setSubspaceWeight(1, cyl.length);
    space = s;
  } else {
    auto s = std::make_shared<Space2>();
    ob::RealVectorBounds b(2);
    for (int i = 0; i < 2; ++i) {
      b.setLow(i, scene.workspace.min()[i]);
      b.setHigh(i, scene.workspace.max()[i]);
    }
    s->setBounds(b);
    s->setSubspaceWeight(1, cost.rasterizer().bounding_radius());
    space = s;
  }
  space->setStateSamplerAllocator([&ctx, seed](const ob::StateSpace* sp) {
    return std::make_shared<FunnelSampler>(sp, ctx, seed * 4 + 1);
  });

  return space;
}

// Rechecks RRT*'s `solution` as a whole; when a rewire left it unchecked somewhere, falls back to
// the chain of records that reached the same goal state (checked edge by edge). Then refines the
// path (settings.refine_iterations) and fills `result`: status, path, features, costs, length.
// What a query plans with: the model, one S per scene object and the settings.
struct QueryInputs {
  const PlanningModel& model;
  const std::vector<double>& sensitivities;
  const PlanSettings& settings;
};

void finish_path(const QueryInputs& in, const Context& ctx, PunctureChecker& checker,
                 const og::PathGeometric& solution, PlanResult& result) {
  const PlanningModel& model = in.model;
  const std::vector<double>& sensitivities = in.sensitivities;
  const PlanSettings& settings = in.settings;
  const engine::DeformationCost& cost = *ctx.cost;
  const engine::Scene& scene = *ctx.scene;
  const engine::DemonstrationTask& task = *ctx.task;
  // Recheck the tree's path as a whole; when a rewire left it unchecked somewhere, fall back to
  // the chain of records that reached the same goal state (checked edge by edge).
  std::vector<engine::Pose> poses;
  for (std::size_t i = 0; i < solution.getStateCount(); ++i) {
    poses.push_back(ctx.pose(solution.getState(i)));
  }
  PathCheck check = checker.check_path(poses, true);
  if (!check.valid()) {
    const int last = record_of(solution.getState(solution.getStateCount() - 1));
    std::vector<engine::Pose> chain = checker.chain_poses(last);
    chain.front() = task.start;
    PathCheck chain_check = checker.check_path(chain, true);
    result.failure = std::string("tree path: ") + to_string(check.failure) +
                     (check.matches_from_scratch ? "" : ", counts differ from scratch");
    if (!chain_check.valid()) {
      result.status = PlanStatus::kRecheckFailed;
      result.failure += std::string("; record chain: ") + to_string(chain_check.failure);
      return;
    }
    poses = std::move(chain);
    result.used_record_chain = true;
  }
  std::optional<double> unrefined;  // the path cost before refinement (computed only with one)
  if (settings.refine_iterations > 0) {
    unrefined = engine::weighted_cost(cost.path(poses).features, sensitivities);
    RefineSettings refine;
    refine.iterations = settings.refine_iterations;
    refine.seed = settings.seed * 4;  // the query's other streams use seed * 4 + 1 .. 3
    refine.length_weight = settings.length_weight;
    RefineResult refined = refine_path(model, task, sensitivities, poses, refine);
    poses = std::move(refined.poses);
    result.refine_accepted = refined.accepted;
  }
  result.status = PlanStatus::kSolved;
  result.path.kind = scene.probe_kind();
  result.path.poses = poses;
  const engine::CostEvaluation e = cost.path(poses);
  result.features = e.features;
  result.cost = engine::weighted_cost(e.features, sensitivities);
  result.unrefined_cost = unrefined.value_or(result.cost);
  for (std::size_t i = 1; i < poses.size(); ++i) {
    result.length += (poses[i].position - poses[i - 1].position).norm();
  }
  const auto truth = engine::ground_truth_sensitivities(scene);
  bool have_truth = !truth.empty();
  std::vector<double> s_true;
  for (const auto& t : truth) {
    if (!t) have_truth = false;
    s_true.push_back(t.value_or(0.0));
  }
  if (have_truth) result.true_cost = engine::weighted_cost(e.features, s_true);
}

// Stops at the time limit, the iteration cap or the plateau rule (setting result.converged), and
// records the best-cost trace; prints progress about once a second when asked.
ob::PlannerTerminationCondition stop_condition(const PlannerProgress& planner,
                                               const PlanSettings& settings,
                                               std::chrono::steady_clock::time_point t0,
                                               PlanResult& result) {
  double next_report = 1.0;
  // The plateau rule: the iteration at which the best objective last fell by more than
  // plateau_relative below the reference value set then.
  double plateau_reference = std::numeric_limits<double>::infinity();
  unsigned plateau_since = 0;
  return ob::PlannerTerminationCondition([=, &result, &settings]() mutable {
    const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double now_best = planner.best_cost();
    if (std::isfinite(now_best) &&
        (result.best_cost_trace.empty() || now_best < result.best_cost_trace.back().second)) {
      result.best_cost_trace.emplace_back(t, now_best);
    }
    if (settings.progress && t >= next_report) {
      next_report += 1.0;
      const double best = planner.best_cost();
      std::fprintf(stderr, "plan: %.0f s, %.0f s left, %u iterations, best cost %s\n", t,
                   std::max(0.0, settings.time_limit - t), planner.iterations(),
                   std::isfinite(best) ? std::to_string(best).c_str() : "none yet");
    }
    const unsigned it = planner.iterations();
    if (std::isfinite(now_best) &&
        !(now_best >= plateau_reference * (1.0 - settings.plateau_relative))) {
      plateau_reference = now_best;
      plateau_since = it;
    }
    if (settings.plateau_iterations > 0 && std::isfinite(plateau_reference) &&
        it - plateau_since >= settings.plateau_iterations) {
      result.converged = true;
      return true;
    }
    return t >= settings.time_limit ||
           (settings.max_iterations > 0 && it >= settings.max_iterations);
  });
}

// The query's problem: the start, the tip goal region and the deformation objective. BIT*
// connects samples at any distance (its neighbours are the k nearest of a batch) and uses
// motionCostHeuristic as the cost-to-come of a sample as well, so its objective has no edge cap
// and a path heuristic.
ob::ProblemDefinitionPtr make_problem(const ob::SpaceInformationPtr& si, const Context& ctx,
                                      const ob::ScopedState<>& start,
                                      const std::vector<double>& sensitivities,
                                      const PlanSettings& settings, double range) {
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  pdef->addStartState(start);
  const bool batch = planner_info(settings.planner).batch;
  pdef->setGoal(
      batch ? std::make_shared<TipGoal>(si, ctx, settings.seed * 4 + 2, settings.goal_samples)
            : std::make_shared<TipGoal>(si, ctx, settings.seed * 4 + 2));
  pdef->setOptimizationObjective(std::make_shared<DeformationObjective>(
      si, ctx, sensitivities, settings.length_weight,
      batch ? std::numeric_limits<double>::infinity() : range * (1.0 + 1e-9), batch));
  return pdef;
}

// The planner's and checker's counters of a finished query.
void record_counters(const QueryPlanner& query, const ob::SpaceInformationPtr& si,
                     const PunctureChecker& checker, const SweepCache& sweeps, PlanResult& result) {
  ob::PlannerData data(si);
  query.planner->getPlannerData(data);
  result.tree_nodes = data.numVertices();
  result.edge_records = checker.records().size();
  result.bytes_per_node = result.tree_nodes == 0 ? 0.0
                                                 : static_cast<double>(checker.record_bytes()) /
                                                       static_cast<double>(result.tree_nodes);
  result.edges_checked = checker.extensions();
  result.edges_rejected = checker.rejected();
  result.sweeps = sweeps.misses();
  if (query.counters) query.counters(result);
}

}  // namespace

PlanResult plan(const engine::DeformationCost& cost, const engine::DemonstrationTask& task,
                const std::vector<double>& sensitivities, const PlanSettings& settings) {
  return plan(PlanningModel(cost), task, sensitivities, settings);
}

PlanResult plan(const PlanningModel& model, const engine::DemonstrationTask& task,
                const std::vector<double>& sensitivities, const PlanSettings& settings) {
  const engine::DeformationCost& cost = model.cost();
  const engine::Scene& scene = cost.model().scene();
  if (sensitivities.size() != scene.objects.size()) {
    throw std::invalid_argument("plan: one sensitivity per scene object expected");
  }
  if (!(settings.time_limit > 0.0)) throw std::invalid_argument("plan: time limit must be > 0");
  if (!(settings.plateau_relative >= 0.0 && settings.plateau_relative < 1.0)) {
    throw std::invalid_argument("plan: plateau_relative must be in [0, 1)");
  }
  if (!(settings.rewire_factor > 0.0))
    throw std::invalid_argument("plan: rewire_factor must be > 0");
  if (!(settings.corridor_fraction >= 0.0 && settings.corridor_fraction <= 1.0)) {
    throw std::invalid_argument("plan: corridor_fraction must be in [0, 1]");
  }
  if (settings.batch_samples == 0 || settings.goal_samples == 0) {
    throw std::invalid_argument("plan: batch_samples and goal_samples must be > 0");
  }
  const PlannerEntry& entry = planner_entry(settings.planner);  // throws on an unknown name

  // OMPL's global seed only takes effect before its first RNG; every RNG this query uses is also
  // seeded locally from settings.seed, so results do not depend on earlier queries.
  static std::once_flag seeded;
  std::call_once(seeded, [&] { ompl::RNG::setSeed(settings.seed); });
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);

  Context ctx;
  ctx.cost = &cost;
  ctx.scene = &scene;
  ctx.task = &task;
  ctx.five_dof = scene.probe_kind() == engine::ProbeKind::kFiveDof;
  ctx.bounds = scene.workspace;
  ctx.corridor_fraction = settings.corridor_fraction;
  SweepCache sweeps(cost);
  ctx.sweeps = &sweeps;
  {
    const Eigen::Vector3d to_target = task.target - engine::probe_tip(scene, task.start);
    ctx.prior = to_target.norm() > 1e-9 ? to_target.normalized()
                                        : task.start.rotation * Eigen::Vector3d::UnitZ();
  }
  const ob::StateSpacePtr space = make_space(ctx, cost, settings.seed);

  PunctureChecker checker(cost, model.topology());
  auto si = std::make_shared<ob::SpaceInformation>(space);
  si->setStateValidityChecker(std::make_shared<ProbeValidity>(si, ctx));
  si->setMotionValidator(std::make_shared<ProbeMotionValidator>(si, ctx, checker));
  si->setup();

  PlanResult result;
  result.seed = settings.seed;
  ob::ScopedState<> start(space);
  ctx.set(start.get(), task.start);
  record_of(start.get()) = checker.reset(task.start);
  if (!si->isValid(start.get())) {
    result.status = PlanStatus::kInvalidStart;
    result.failure =
        "start pose outside the workspace, across a collision plane or in rigid material";
    return result;
  }

  const double range =
      settings.range > 0.0 ? settings.range : 0.05 * scene.workspace.diagonal().norm();
  auto pdef = make_problem(si, ctx, start, sensitivities, settings, range);
  const QueryPlanner query = entry.make(PlannerBuild{si, settings, range});
  const ob::PlannerPtr& planner = query.planner;
  const PlannerProgress& progress = query.progress;
  planner->setProblemDefinition(pdef);
  planner->setup();

  const auto t0 = std::chrono::steady_clock::now();
  const ob::PlannerTerminationCondition ptc = stop_condition(progress, settings, t0, result);
  planner->solve(ptc);
  result.time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  result.iterations = progress.iterations();
  record_counters(query, si, checker, sweeps, result);
  if (!pdef->hasExactSolution()) {
    result.status = PlanStatus::kNoSolution;
    return result;
  }

  // Recheck the tree's path as a whole (the record chain as a fallback), refine, evaluate.
  auto solution = std::static_pointer_cast<og::PathGeometric>(pdef->getSolutionPath());
  result.planner_cost = progress.best_cost();
  finish_path(QueryInputs{model, sensitivities, settings}, ctx, checker, *solution, result);
  return result;
}

}  // namespace sensei::planning
