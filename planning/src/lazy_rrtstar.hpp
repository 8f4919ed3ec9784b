#pragma once
/// \file
/// \brief RRT* (Karaman & Frazzoli) as OMPL 1.5 runs it with k-nearest neighbours and delayed
/// collision checking, but with edge costs computed lazily: a candidate edge is costed only when
/// its admissible lower bound (OptimizationObjective::motionCostHeuristic) says it could still
/// win. Internal to the planner.

#include <ompl/geometric/planners/rrt/RRTstar.h>

#include <cstdint>
#include <vector>

namespace sensei::planning {

/// \brief An objective with a second lower bound of motionCost, tighter and dearer than
/// motionCostHeuristic: LazyRRTstar asks for it only where the first bound does not settle a
/// candidate.
class RefinedHeuristic {
 public:
  virtual ~RefinedHeuristic() = default;
  /// A lower bound of motionCost(s1, s2), never below motionCostHeuristic(s1, s2).
  virtual ompl::base::Cost refinedMotionCostHeuristic(const ompl::base::State* s1,
                                                      const ompl::base::State* s2) const = 0;
  /// A lower bound of the cost of every path from s1 to s2 (not only the straight motion).
  virtual ompl::base::Cost costToComeHeuristic(const ompl::base::State* s1,
                                               const ompl::base::State* s2) const = 0;
};

/// \brief OMPL's RRT* loop with lazy choose-parent and rewire costing.
///
/// It makes the same decisions as og::RRTstar::solve (up to the order of candidates of exactly
/// equal cost) when the objective's motionCostHeuristic is a lower bound of motionCost and
/// costs combine by addition:
/// - choose-parent: OMPL costs every neighbour, sorts by cost and takes the first that passes
///   the motion check. Here neighbours are taken in order of their lower bound and costed until
///   the cheapest costed one is no dearer than the next bound, which yields the same order of
///   checks.
/// - rewire: OMPL costs the edge from the new state to every neighbour and rewires when that is
///   cheaper than the neighbour's cost. Here a neighbour whose bound is not cheaper is skipped
///   without costing the edge.
/// When the objective is also a RefinedHeuristic, a candidate's first bound is refined before
/// its edge is costed (choose-parent keeps every candidate in one heap by its best-known value:
/// first bound, refined bound or cost), and a rewire is skipped when either bound rules it out.
/// Supports the settings plan() uses: k-nearest neighbours, delayed collision checking, no tree
/// pruning, no new-state rejection, and OMPL's own informed or rejection sampling off.
///
/// Informed sampling (Gammell et al.'s informed RRT*, in the rejection form OMPL uses for
/// objectives without a direct informed sampler): once a solution exists, a uniform sample is
/// redrawn (up to kInformedAttempts times) while the heuristic cost of a path through it,
/// RefinedHeuristic::costToComeHeuristic from the start plus the objective's costToGo, is not
/// below the best cost. Such a sample cannot lie on a better path. Goal samples are kept.
class LazyRRTstar : public ompl::geometric::RRTstar {
 public:
  /// \param seed seeds the planner's own RNG (goal bias); \param lazy false runs
  /// og::RRTstar::solve itself (for comparison); \param informed rejects samples that cannot
  /// improve the solution (needs a RefinedHeuristic objective and `lazy`)
  LazyRRTstar(const ompl::base::SpaceInformationPtr& si, std::uint32_t seed, bool lazy = true,
              bool informed = false);
  ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition& ptc) override;

  /// Edge costs computed (motionCost calls) and skipped thanks to the bound, over all solves
  /// (0 when not lazy).
  long costed() const { return costed_; }
  long skipped() const { return skipped_; }
  /// Uniform samples rejected by informed sampling (0 without it).
  long informed_rejections() const { return informed_rejections_; }

  /// Draws per iteration before informed sampling gives up (the iteration then adds nothing).
  static constexpr int kInformedAttempts = 100;

 private:
  // A uniform sample; with informed sampling, one whose heuristic path cost is below the best.
  bool draw_sample(ompl::base::State* state, const RefinedHeuristic* heuristic);
  // The two lazy steps of an iteration (lazy_rrtstar.cpp).
  void choose_parent(Motion* motion, Motion* nmotion, const std::vector<Motion*>& nbh,
                     const RefinedHeuristic* refined, std::vector<int>& valid);
  bool rewire(Motion* motion, const std::vector<Motion*>& nbh, const RefinedHeuristic* refined,
              const std::vector<int>& valid);
  void update_best_goal();
  void publish(Motion* solution, double approx_dist);

  bool lazy_ = true;
  bool informed_ = false;
  long costed_ = 0, skipped_ = 0, informed_rejections_ = 0;
  std::vector<ompl::base::Cost> costs_, inc_costs_;  // choose-parent's scratch, per neighbour
};

}  // namespace sensei::planning
