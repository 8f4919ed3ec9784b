#include "lazy_rrtstar.hpp"

#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Exception.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace sensei::planning {
namespace ob = ompl::base;
namespace og = ompl::geometric;

LazyRRTstar::LazyRRTstar(const ob::SpaceInformationPtr& si, std::uint32_t seed, bool lazy)
    : og::RRTstar(si), lazy_(lazy) {
  rng_.setLocalSeed(seed);
}

// The loop of og::RRTstar::solve (OMPL 1.5.2) for k-nearest, delayed collision checking and no
// pruning, with the two lazy steps marked below.
ob::PlannerStatus LazyRRTstar::solve(const ob::PlannerTerminationCondition& ptc) {
  if (!lazy_) return og::RRTstar::solve(ptc);
  checkValidity();
  if (useTreePruning_ || useInformedSampling_ || useRejectionSampling_ || useNewStateRejection_ ||
      !useKNearest_ || !delayCC_) {
    throw ompl::Exception(getName(), "only k-nearest RRT* with delayed collision checking");
  }
  ob::Goal* goal = pdef_->getGoal().get();
  auto* goal_s = dynamic_cast<ob::GoalSampleableRegion*>(goal);

  while (const ob::State* st = pis_.nextStart()) {
    auto* motion = new Motion(si_);
    si_->copyState(motion->state, st);
    motion->cost = opt_->identityCost();
    nn_->add(motion);
    startMotions_.push_back(motion);
  }
  if (nn_->size() == 0) return ob::PlannerStatus::INVALID_START;
  if (!sampler_) allocSampler();

  Motion* approx_goal = nullptr;
  double approx_dist = std::numeric_limits<double>::infinity();
  auto* rmotion = new Motion(si_);
  ob::State* rstate = rmotion->state;
  ob::State* xstate = si_->allocState();

  std::vector<Motion*> nbh;
  std::vector<ob::Cost> costs, inc_costs, bounds;
  std::vector<std::size_t> order, costed;
  std::vector<int> valid;
  // Min-heap of costed candidates by cost.
  auto heap_after = [&](std::size_t a, std::size_t b) {
    return opt_->isCostBetterThan(costs[b], costs[a]);
  };

  while (!ptc) {
    iterations_++;
    if (goal_s && goalMotions_.size() < goal_s->maxSampleCount() && rng_.uniform01() < goalBias_ &&
        goal_s->canSample()) {
      goal_s->sampleGoal(rstate);
    } else if (!sampleUniform(rstate)) {
      continue;
    }
    Motion* nmotion = nn_->nearest(rmotion);
    ob::State* dstate = rstate;
    const double d = si_->distance(nmotion->state, rstate);
    if (d > maxDistance_) {
      si_->getStateSpace()->interpolate(nmotion->state, rstate, maxDistance_ / d, xstate);
      dstate = xstate;
    }
    if (!si_->checkMotion(nmotion->state, dstate)) continue;

    auto* motion = new Motion(si_);
    si_->copyState(motion->state, dstate);
    motion->parent = nmotion;
    motion->incCost = opt_->motionCost(nmotion->state, motion->state);
    motion->cost = opt_->combineCosts(nmotion->cost, motion->incCost);
    ++costed_;
    getNeighbors(motion, nbh);
    const std::size_t n = nbh.size();
    costs.resize(n);
    inc_costs.resize(n);
    bounds.resize(n);
    order.resize(n);
    valid.assign(n, 0);

    // Lazy choose-parent: neighbours in order of their lower bound; a neighbour is costed only
    // while its bound is cheaper than the cheapest costed candidate not yet rejected, so the
    // candidates reach the motion check in order of cost, as in OMPL.
    for (std::size_t i = 0; i < n; ++i) {
      bounds[i] =
          opt_->combineCosts(nbh[i]->cost, opt_->motionCostHeuristic(nbh[i]->state, motion->state));
      order[i] = i;
    }
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return opt_->isCostBetterThan(bounds[a], bounds[b]);
    });
    costed.clear();
    std::size_t next = 0;
    while (true) {
      while (next < n && (costed.empty() ||
                          opt_->isCostBetterThan(bounds[order[next]], costs[costed.front()]))) {
        const std::size_t i = order[next++];
        inc_costs[i] = opt_->motionCost(nbh[i]->state, motion->state);
        costs[i] = opt_->combineCosts(nbh[i]->cost, inc_costs[i]);
        ++costed_;
        costed.push_back(i);
        std::push_heap(costed.begin(), costed.end(), heap_after);
      }
      if (costed.empty()) break;
      std::pop_heap(costed.begin(), costed.end(), heap_after);
      const std::size_t i = costed.back();
      costed.pop_back();
      if (!std::isfinite(costs[i].value())) {
        // Only infinite costs are left: OMPL would check and reject them all (too far, or a
        // rigid sweep); motion keeps nmotion as its parent.
        for (std::size_t k = 0; k < n; ++k) {
          if (valid[k] == 0) valid[k] = -1;
        }
        break;
      }
      if (nbh[i] == nmotion || (si_->distance(nbh[i]->state, motion->state) < maxDistance_ &&
                                si_->checkMotion(nbh[i]->state, motion->state))) {
        motion->incCost = inc_costs[i];
        motion->cost = costs[i];
        motion->parent = nbh[i];
        valid[i] = 1;
        break;
      }
      valid[i] = -1;
    }
    skipped_ += static_cast<long>(n - next);

    nn_->add(motion);
    motion->parent->children.push_back(motion);

    // Lazy rewire: a neighbour whose bound through the new state is not cheaper than its cost
    // cannot be rewired, so its edge is not costed.
    bool check_for_solution = false;
    for (std::size_t i = 0; i < n; ++i) {
      if (nbh[i] == motion->parent) continue;
      const ob::Cost bound =
          opt_->combineCosts(motion->cost, opt_->motionCostHeuristic(motion->state, nbh[i]->state));
      if (!opt_->isCostBetterThan(bound, nbh[i]->cost)) {
        ++skipped_;
        continue;
      }
      const ob::Cost inc = opt_->motionCost(motion->state, nbh[i]->state);
      ++costed_;
      const ob::Cost new_cost = opt_->combineCosts(motion->cost, inc);
      if (!opt_->isCostBetterThan(new_cost, nbh[i]->cost)) continue;
      const bool motion_valid = valid[i] == 0
                                    ? si_->distance(nbh[i]->state, motion->state) < maxDistance_ &&
                                          si_->checkMotion(motion->state, nbh[i]->state)
                                    : valid[i] == 1;
      if (!motion_valid) continue;
      removeFromParent(nbh[i]);
      nbh[i]->parent = motion;
      nbh[i]->incCost = inc;
      nbh[i]->cost = new_cost;
      nbh[i]->parent->children.push_back(nbh[i]);
      updateChildCosts(nbh[i]);
      check_for_solution = true;
    }

    double distance_from_goal;
    if (goal->isSatisfied(motion->state, &distance_from_goal)) {
      motion->inGoal = true;
      goalMotions_.push_back(motion);
      check_for_solution = true;
    }
    if (check_for_solution) {
      if (!bestGoalMotion_ && !goalMotions_.empty()) {
        bestGoalMotion_ = goalMotions_.front();
        bestCost_ = bestGoalMotion_->cost;
      } else {
        for (Motion* goal_motion : goalMotions_) {
          if (opt_->isCostBetterThan(goal_motion->cost, bestCost_)) {
            bestGoalMotion_ = goal_motion;
            bestCost_ = bestGoalMotion_->cost;
            if (opt_->isSatisfied(bestCost_)) break;
          }
        }
      }
    }
    if (goalMotions_.empty() && distance_from_goal < approx_dist) {
      approx_goal = motion;
      approx_dist = distance_from_goal;
    }
    if (bestGoalMotion_ && opt_->isSatisfied(bestCost_)) break;
  }

  Motion* solution = bestGoalMotion_ != nullptr ? bestGoalMotion_ : approx_goal;
  if (solution != nullptr) {
    ptc.terminate();
    std::vector<Motion*> chain;
    for (Motion* m = solution; m != nullptr; m = m->parent) chain.push_back(m);
    auto path = std::make_shared<og::PathGeometric>(si_);
    for (auto it = chain.rbegin(); it != chain.rend(); ++it) path->append((*it)->state);
    ob::PlannerSolution psol(path);
    psol.setPlannerName(getName());
    if (!bestGoalMotion_) psol.setApproximate(approx_dist);
    psol.setOptimized(opt_, solution->cost, opt_->isSatisfied(bestCost_));
    pdef_->addSolutionPath(psol);
  }
  si_->freeState(xstate);
  si_->freeState(rmotion->state);
  delete rmotion;
  return {solution != nullptr, bestGoalMotion_ == nullptr};
}

}  // namespace sensei::planning
