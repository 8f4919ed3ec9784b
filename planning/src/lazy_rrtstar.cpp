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

LazyRRTstar::LazyRRTstar(const ob::SpaceInformationPtr& si, std::uint32_t seed, bool lazy,
                         bool informed)
    : og::RRTstar(si), lazy_(lazy), informed_(informed) {
  rng_.setLocalSeed(seed);
  setName(informed ? "InformedRRTstar" : "RRTstar");
}

bool LazyRRTstar::draw_sample(ob::State* state, const RefinedHeuristic* heuristic) {
  if (!informed_ || bestGoalMotion_ == nullptr) return sampleUniform(state);
  const ob::Goal* goal = pdef_->getGoal().get();
  for (int attempt = 0; attempt < kInformedAttempts; ++attempt) {
    if (!sampleUniform(state)) return false;
    ob::Cost through = opt_->infiniteCost();
    for (const Motion* start : startMotions_) {
      through = opt_->betterCost(through, heuristic->costToComeHeuristic(start->state, state));
    }
    through = opt_->combineCosts(through, opt_->costToGo(state, goal));
    if (opt_->isCostBetterThan(through, bestCost_)) return true;
    ++informed_rejections_;
  }
  return false;
}

// Lazy choose-parent (the class comment): `motion` keeps `nmotion` as its parent unless a cheaper
// neighbour's motion to it is valid. valid[i] becomes 1 or -1 for each neighbour checked.
void LazyRRTstar::choose_parent(Motion* motion, Motion* nmotion, const std::vector<Motion*>& nbh,
                                const RefinedHeuristic* refined, std::vector<int>& valid) {
  const std::size_t n = nbh.size();
  std::vector<ob::Cost>& costs = costs_;
  std::vector<ob::Cost>& inc_costs = inc_costs_;
  costs.resize(n);
  inc_costs.resize(n);

  // Lazy choose-parent: every neighbour in one min-heap by its best-known value: its bound
  // (level 0), its refined bound (level 1) or its cost (level 2). The minimum is refined one
  // level at a time; a cost at the top is no dearer than any other candidate's, so the
  // candidates reach the motion check in order of cost, as in OMPL.
  struct Entry {
    ob::Cost value;
    int level;
    std::size_t i;
  };
  std::vector<Entry> heap;
  heap.reserve(n);
  auto after = [&](const Entry& a, const Entry& b) {
    return opt_->isCostBetterThan(b.value, a.value);
  };
  for (std::size_t i = 0; i < n; ++i) {
    const ob::Cost bound =
        opt_->combineCosts(nbh[i]->cost, opt_->motionCostHeuristic(nbh[i]->state, motion->state));
    heap.push_back({bound, refined != nullptr ? 0 : 1, i});
  }
  std::make_heap(heap.begin(), heap.end(), after);
  std::size_t costed_here = 0;
  while (!heap.empty()) {
    std::pop_heap(heap.begin(), heap.end(), after);
    Entry top = heap.back();
    heap.pop_back();
    const std::size_t i = top.i;
    if (!std::isfinite(top.value.value())) {
      // Only infinite values are left: OMPL would check and reject them all (too far, or a
      // rigid sweep); motion keeps nmotion as its parent.
      for (std::size_t k = 0; k < n; ++k) {
        if (valid[k] == 0) valid[k] = -1;
      }
      break;
    }
    if (top.level == 0) {
      top.value = opt_->combineCosts(
          nbh[i]->cost, refined->refinedMotionCostHeuristic(nbh[i]->state, motion->state));
      top.level = 1;
    } else if (top.level == 1) {
      inc_costs[i] = opt_->motionCost(nbh[i]->state, motion->state);
      costs[i] = opt_->combineCosts(nbh[i]->cost, inc_costs[i]);
      ++costed_;
      ++costed_here;
      top.value = costs[i];
      top.level = 2;
    } else {
      if (nbh[i] == nmotion || (si_->distance(nbh[i]->state, motion->state) < maxDistance_ &&
                                si_->checkMotion(nbh[i]->state, motion->state))) {
        motion->incCost = inc_costs[i];
        motion->cost = costs[i];
        motion->parent = nbh[i];
        valid[i] = 1;
        break;
      }
      valid[i] = -1;
      continue;
    }
    heap.push_back(top);
    std::push_heap(heap.begin(), heap.end(), after);
  }
  skipped_ += static_cast<long>(n - costed_here);
}

// Lazy rewire (the class comment); returns whether a neighbour was rewired through `motion`.
bool LazyRRTstar::rewire(Motion* motion, const std::vector<Motion*>& nbh,
                         const RefinedHeuristic* refined, const std::vector<int>& valid) {
  const std::size_t n = nbh.size();
  // Lazy rewire: a neighbour whose bound through the new state is not cheaper than its cost
  // cannot be rewired, so its edge is not costed.
  bool check_for_solution = false;
  for (std::size_t i = 0; i < n; ++i) {
    if (nbh[i] == motion->parent) continue;
    const ob::Cost bound =
        opt_->combineCosts(motion->cost, opt_->motionCostHeuristic(motion->state, nbh[i]->state));
    if (!opt_->isCostBetterThan(bound, nbh[i]->cost) ||
        (refined != nullptr &&
         !opt_->isCostBetterThan(
             opt_->combineCosts(motion->cost,
                                refined->refinedMotionCostHeuristic(motion->state, nbh[i]->state)),
             nbh[i]->cost))) {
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
  return check_for_solution;
}

// The cheapest goal motion becomes the best (OMPL's order: the first one found, then any cheaper).
void LazyRRTstar::update_best_goal() {
  if (!bestGoalMotion_ && !goalMotions_.empty()) {
    bestGoalMotion_ = goalMotions_.front();
    bestCost_ = bestGoalMotion_->cost;
    return;
  }
  for (Motion* goal_motion : goalMotions_) {
    if (opt_->isCostBetterThan(goal_motion->cost, bestCost_)) {
      bestGoalMotion_ = goal_motion;
      bestCost_ = bestGoalMotion_->cost;
      if (opt_->isSatisfied(bestCost_)) break;
    }
  }
}

// Adds the tree path to `solution` to the problem definition (approximate when no goal motion
// exists, `approx_dist` from the goal).
void LazyRRTstar::publish(Motion* solution, double approx_dist) {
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
  const auto* refined = dynamic_cast<const RefinedHeuristic*>(opt_.get());
  if (informed_ && refined == nullptr) {
    throw ompl::Exception(getName(), "informed sampling needs a RefinedHeuristic objective");
  }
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
  std::vector<int> valid;

  while (!ptc) {
    iterations_++;
    if (goal_s && goalMotions_.size() < goal_s->maxSampleCount() && rng_.uniform01() < goalBias_ &&
        goal_s->canSample()) {
      goal_s->sampleGoal(rstate);
    } else if (!draw_sample(rstate, refined)) {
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
    valid.assign(nbh.size(), 0);
    choose_parent(motion, nmotion, nbh, refined, valid);
    nn_->add(motion);
    motion->parent->children.push_back(motion);
    bool check_for_solution = rewire(motion, nbh, refined, valid);

    double distance_from_goal;
    if (goal->isSatisfied(motion->state, &distance_from_goal)) {
      motion->inGoal = true;
      goalMotions_.push_back(motion);
      check_for_solution = true;
    }
    if (check_for_solution) update_best_goal();
    if (goalMotions_.empty() && distance_from_goal < approx_dist) {
      approx_goal = motion;
      approx_dist = distance_from_goal;
    }
    if (bestGoalMotion_ && opt_->isSatisfied(bestCost_)) break;
  }

  Motion* solution = bestGoalMotion_ != nullptr ? bestGoalMotion_ : approx_goal;
  if (solution != nullptr) {
    ptc.terminate();
    publish(solution, approx_dist);
  }
  si_->freeState(xstate);
  si_->freeState(rmotion->state);
  delete rmotion;
  return {solution != nullptr, bestGoalMotion_ == nullptr};
}

}  // namespace sensei::planning
