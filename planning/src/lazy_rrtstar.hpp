#pragma once
/// \file
/// \brief RRT* (Karaman & Frazzoli) as OMPL 1.5 runs it with k-nearest neighbours and delayed
/// collision checking, but with edge costs computed lazily: a candidate edge is costed only when
/// its admissible lower bound (OptimizationObjective::motionCostHeuristic) says it could still
/// win. Internal to the planner.

#include <ompl/geometric/planners/rrt/RRTstar.h>

#include <cstdint>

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
/// pruning, no informed or rejection sampling, no new-state rejection.
class LazyRRTstar : public ompl::geometric::RRTstar {
 public:
  /// \param seed seeds the planner's own RNG (goal bias); \param lazy false runs
  /// og::RRTstar::solve itself (for comparison)
  LazyRRTstar(const ompl::base::SpaceInformationPtr& si, std::uint32_t seed, bool lazy = true);
  ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition& ptc) override;

  /// Edge costs computed (motionCost calls) and skipped thanks to the bound, over all solves
  /// (0 when not lazy).
  long costed() const { return costed_; }
  long skipped() const { return skipped_; }

 private:
  bool lazy_ = true;
  long costed_ = 0, skipped_ = 0;
};

}  // namespace sensei::planning
