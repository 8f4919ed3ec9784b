#pragma once
// The OMPL side of planning (internal to planner.cpp): the probe's state spaces carrying the
// puncture checker's record per state, the query context, the sweep cache behind edge costs and
// their lower bounds, the validity and motion checks, the deformation objective, the funnel
// sampler and the tip goal region.

#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/base/spaces/SE3StateSpace.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <unordered_map>

#include "lazy_rrtstar.hpp"
#include "sensei/engine/collision_planes.hpp"
#include "sensei/engine/sensitivities.hpp"
#include "sensei/planning/planner.hpp"
#include "sensei/planning/puncture_checker.hpp"

namespace sensei::planning::detail {
namespace ob = ompl::base;

// A state space whose states also carry the index of the puncture checker's record for the path
// that reached them. copyState() carries it along, so RRT*'s copies of a checked state keep it.
struct RecordHolder {
  mutable int record = -1;
};
template <class Base>
class TrackedSpace : public Base {
 public:
  class StateType : public Base::StateType, public RecordHolder {};
  ob::State* allocState() const override {
    auto* state = new StateType();
    this->allocStateComponents(state);
    return state;
  }
  void copyState(ob::State* destination, const ob::State* source) const override {
    Base::copyState(destination, source);
    dynamic_cast<RecordHolder&>(*destination).record =
        dynamic_cast<const RecordHolder&>(*source).record;
  }
};
using Space5 = TrackedSpace<ob::SE3StateSpace>;
using Space2 = TrackedSpace<ob::SE2StateSpace>;

int& record_of(const ob::State* s) {
  return dynamic_cast<const RecordHolder&>(*s).record;
}

class SweepCache;

// What every OMPL callback needs.
struct Context {
  const engine::DeformationCost* cost = nullptr;
  const engine::Scene* scene = nullptr;
  const engine::DemonstrationTask* task = nullptr;
  SweepCache* sweeps = nullptr;
  bool five_dof = true;
  double half_length = 0.0;                          // cylinder: tip offset from the centre (m)
  Eigen::Vector3d prior = Eigen::Vector3d::UnitZ();  // start tip -> target direction (unit)
  Eigen::AlignedBox3d bounds;
  double corridor_fraction = 0.5;  // share of uniform samples drawn by corridor_sample, [0, 1]

  engine::Pose pose(const ob::State* s) const {
    if (five_dof) {
      const auto* st = static_cast<const ob::SE3StateSpace::StateType*>(s);
      const auto& r = st->rotation();
      Eigen::Quaterniond q(r.w, r.x, r.y, r.z);
      q.normalize();
      engine::Pose p;
      p.position = {st->getX(), st->getY(), st->getZ()};
      p.rotation = q;
      return p;
    }
    const auto* st = static_cast<const ob::SE2StateSpace::StateType*>(s);
    return engine::planar_pose(st->getX(), st->getY(), st->getYaw());
  }
  void set(ob::State* s, const engine::Pose& p) const {
    if (five_dof) {
      auto* st = static_cast<ob::SE3StateSpace::StateType*>(s);
      st->setXYZ(p.position.x(), p.position.y(), p.position.z());
      st->rotation().x = p.rotation.x();
      st->rotation().y = p.rotation.y();
      st->rotation().z = p.rotation.z();
      st->rotation().w = p.rotation.w();
    } else {
      auto* st = static_cast<ob::SE2StateSpace::StateType*>(s);
      st->setXY(p.position.x(), p.position.y());
      st->setYaw(engine::planar_angle(p));
    }
  }
  // How far the probe's tip at `p` is outside the goal ball (m; 0 inside; x, y only for SE(2)).
  double tip_goal_distance(const engine::Pose& p) const {
    Eigen::Vector3d d = engine::probe_tip(*scene, p) - task->target;
    if (!five_dof) d.z() = 0.0;
    return std::max(0.0, d.norm() - task->tolerance);
  }
  bool planes_ok(const engine::Pose& p) const {
    return engine::probe_respects_planes(scene->probe, p, task->planes);
  }
  // The pose's centre within the workspace (x, y only for SE(2)).
  bool in_bounds(const engine::Pose& p) const {
    for (int i = 0; i < (five_dof ? 3 : 2); ++i) {
      if (p.position[i] < bounds.min()[i] || p.position[i] > bounds.max()[i]) return false;
    }
    return true;
  }
  // A scale drawn log-uniformly in [lo, hi].
  static double log_uniform(ompl::RNG& rng, double lo, double hi) {
    return std::exp(rng.uniformReal(std::log(lo), std::log(hi)));
  }
  // The straight insertion's axis (cylinder) scattered by an angle scale drawn log-uniformly in
  // [0.005, 0.3] rad.
  Eigen::Vector3d scattered_axis(ompl::RNG& rng) const {
    const double spread = log_uniform(rng, 0.005, 0.3);
    return prior + spread * Eigen::Vector3d(rng.gaussian01(), rng.gaussian01(), rng.gaussian01());
  }
  // A pose near the straight insertion from the start to the target: the centre on the segment
  // from the start's centre to the centre of the probe with its tip on the target along the
  // insertion axis, offset by a scale drawn log-uniformly in [1 mm, 0.1 m]; the orientation
  // scattered about the insertion's.
  engine::Pose corridor_sample(ompl::RNG& rng) const {
    const double t = rng.uniform01();
    const double spread = log_uniform(rng, 0.001, 0.1);
    Eigen::Vector3d offset(rng.gaussian01(), rng.gaussian01(), rng.gaussian01());
    if (five_dof) {
      const Eigen::Vector3d end = task->target - half_length * prior;
      const Eigen::Vector3d centre = (1 - t) * task->start.position + t * end + spread * offset;
      return engine::pose_from_axis(centre, scattered_axis(rng));
    }
    const Eigen::Vector3d centre = (1 - t) * task->start.position + t * task->target;
    const double theta =
        engine::planar_angle(task->start) + log_uniform(rng, 0.005, 0.3) * rng.gaussian01();
    return engine::planar_pose(centre.x() + spread * offset.x(), centre.y() + spread * offset.y(),
                               theta);
  }
};

// Sweeps of recent motions, keyed by their two poses and shared by the objective and the motion
// validator (RRT* asks for the cost of a motion and then checks it): the cells the motion newly
// displaces beyond its start configuration, their features, and whether it hit rigid material.
class SweepCache {
 public:
  struct Sweep {
    bool valid = true;
    engine::Features features;
    std::vector<std::uint32_t> cells;
  };
  // The deformable cells inside the probe at a pose, ascending.
  struct Configuration {
    bool valid = true;
    std::vector<std::uint32_t> cells;
  };
  explicit SweepCache(const engine::DeformationCost& cost)
      : cost_(cost),
        displaced_(cost.model().grid()),
        bound_cells_(cost.model().grid()),
        interior_(cost.model().grid()) {}
  const Sweep& get(const engine::Pose& a, const engine::Pose& b) {
    const Key key = key_of(a, b);
    auto it = map_.find(key);
    if (it != map_.end()) {
      ++hits_;
      return it->second;
    }
    if (map_.size() >= 1024) map_.clear();
    ++misses_;
    displaced_.clear();
    cost_.displace(a, displaced_);
    const std::size_t before = displaced_.cells().size();
    const engine::CostEvaluation e = cost_.motion(a, b, displaced_);
    Sweep& sweep = map_[key];
    sweep.valid = e.valid;
    sweep.features = e.features;
    sweep.cells.assign(displaced_.cells().begin() + static_cast<std::ptrdiff_t>(before),
                       displaced_.cells().end());
    return sweep;
  }
  // Per-object lower bounds of the features of the sweep from a to b: its own when cached (and
  // `use_cache`), else those of the cells inside the probe at b, or (with `interior`) at a few of
  // the sweep's own interior steps (the poses DeformationCost::motion visits), and not at a. The
  // sweep displaces all of them, and they were not displaced at its start. Empty when a or b
  // overlaps rigid material. The end poses' cells are rasterised once and kept (tree states
  // recur). Without the cache and `interior`, the bound holds for every path from a to b, not
  // only the straight sweep: each cell inside the probe at b and not at a is newly displaced by
  // some edge of the path (the one after which it stays inside the probe).
  engine::Features lower_bound(const engine::Pose& a, const engine::Pose& b, bool interior,
                               bool use_cache = true) {
    auto it = use_cache ? map_.find(key_of(a, b)) : map_.end();
    if (it != map_.end()) {
      if (!it->second.valid) return {};
      return it->second.features;
    }
    return count_bound(a, b, interior);
  }
  long hits() const { return hits_; }
  long bounds() const { return bounds_; }
  long misses() const { return misses_; }

 private:
  // lower_bound without the caches.
  engine::Features count_bound(const engine::Pose& a, const engine::Pose& b, bool interior) {
    ++bounds_;
    // Cleared before the look-ups, so that the two references below stay valid.
    if (configurations_.size() >= 65536) configurations_.clear();
    const Configuration& ca = configuration(a);
    const Configuration& cb = configuration(b);
    if (!ca.valid || !cb.valid) return {};
    std::array<std::uint32_t, 256> counts{};
    const std::uint8_t* owners = cost_.model().owners().values().data();
    bound_cells_.clear();
    for (std::uint32_t c : ca.cells) bound_cells_.mark(c);
    for (std::uint32_t c : cb.cells) {
      if (bound_cells_.mark(c)) ++counts[owners[c]];
    }
    const int steps = interior ? cost_.steps_between(a, b) : 0;
    for (int k = 1; interior && k <= kInteriorSamples && steps > 1; ++k) {
      const int i = static_cast<int>(static_cast<long>(steps) * k / (kInteriorSamples + 1));
      if (i < 1 || i >= steps) continue;
      // The same pose as motion()'s step i, so its cells are a subset of the sweep's.
      const engine::Pose step = engine::interpolate(a, b, static_cast<double>(i) / steps);
      interior_.clear();
      cost_.displace(step, interior_);  // an invalid step: the sweep is invalid, any bound holds
      for (std::uint32_t c : interior_.cells()) {
        if (bound_cells_.mark(c)) ++counts[owners[c]];
      }
    }
    const double volume = cost_.model().grid().cell_volume();
    const auto& d = cost_.model().owner_deformability();
    engine::Features features(cost_.model().object_count(), 0.0);
    for (std::size_t i = 0; i < features.size(); ++i) {
      features[i] = counts[i + 1] * d[i + 1] * volume;  // as DeformationCost counts them
    }
    return features;
  }
  struct Key {
    double v[14];
    bool operator==(const Key& o) const { return std::equal(v, v + 14, o.v); }
  };
  struct Hash {
    std::size_t operator()(const Key& k) const {
      std::uint64_t h = 1469598103934665603ull;  // FNV-1a over the bytes
      const auto* bytes = reinterpret_cast<const unsigned char*>(k.v);
      for (std::size_t i = 0; i < sizeof(k.v); ++i) h = (h ^ bytes[i]) * 1099511628211ull;
      return static_cast<std::size_t>(h);
    }
  };
  // Interior steps in a refined lower bound: the midpoint halves the sweeps of cube6 plans at the
  // cost of one configuration each (more gave no further gain in time).
  static constexpr int kInteriorSamples = 1;
  const engine::DeformationCost& cost_;
  engine::DisplacedVoxels displaced_, bound_cells_, interior_;
  std::unordered_map<Key, Sweep, Hash> map_;
  std::unordered_map<Key, Configuration, Hash> configurations_;
  const Configuration& configuration(const engine::Pose& p) {
    const Key key = key_of(p, p);
    auto it = configurations_.find(key);
    if (it != configurations_.end()) return it->second;
    displaced_.clear();
    Configuration& c = configurations_[key];
    c.valid = cost_.displace(p, displaced_).valid;
    c.cells = displaced_.cells();
    std::sort(c.cells.begin(), c.cells.end());
    return c;
  }
  static Key key_of(const engine::Pose& a, const engine::Pose& b) {
    Key key;
    const engine::Pose* poses[2] = {&a, &b};
    for (int i = 0; i < 2; ++i) {
      for (int j = 0; j < 3; ++j) key.v[7 * i + j] = poses[i]->position[j];
      const auto& q = poses[i]->rotation.coeffs();
      for (int j = 0; j < 4; ++j) key.v[7 * i + 3 + j] = q[j];
    }
    return key;
  }
  long hits_ = 0, misses_ = 0, bounds_ = 0;
};

// Validity: inside the workspace bounds, on the allowed side of every collision plane, no rigid
// overlap (seed Sec. 4.2 and 4.4).
class ProbeValidity : public ob::StateValidityChecker {
 public:
  ProbeValidity(const ob::SpaceInformationPtr& si, const Context& ctx)
      : ob::StateValidityChecker(si), ctx_(ctx) {}
  bool isValid(const ob::State* s) const override {
    if (!si_->satisfiesBounds(s)) return false;
    const engine::Pose p = ctx_.pose(s);
    return ctx_.planes_ok(p) && ctx_.cost->configuration(p).valid;
  }

 private:
  const Context& ctx_;
};

// Motions: planes respected at every half-voxel step, end state valid, and the puncture checker's
// extension of the start state's record (rigid, puncture, cut, void). A valid motion gives the end
// state its new record.
class ProbeMotionValidator : public ob::MotionValidator {
 public:
  ProbeMotionValidator(const ob::SpaceInformationPtr& si, const Context& ctx,
                       PunctureChecker& checker)
      : ob::MotionValidator(si), ctx_(ctx), checker_(checker) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const int parent = record_of(s1);
    if (parent < 0 || !si_->isValid(s2)) {
      ++invalid_;
      return false;
    }
    const engine::Pose a = ctx_.pose(s1), b = ctx_.pose(s2);
    const int steps = ctx_.cost->steps_between(a, b);
    for (int i = 1; i < steps; ++i) {
      if (!ctx_.planes_ok(engine::interpolate(a, b, static_cast<double>(i) / steps))) {
        ++invalid_;
        return false;
      }
    }
    const SweepCache::Sweep& sweep = ctx_.sweeps->get(a, b);
    if (!sweep.valid) {
      ++invalid_;
      return false;
    }
    const Extension e = checker_.extend(parent, b, sweep.cells);
    if (!e.valid()) {
      ++invalid_;
      return false;
    }
    record_of(s2) = e.record;
    ++valid_;
    return true;
  }
  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& last_valid) const override {
    if (checkMotion(s1, s2)) return true;
    if (last_valid.first != nullptr) si_->copyState(last_valid.first, s1);
    last_valid.second = 0.0;
    return false;
  }

 private:
  const Context& ctx_;
  PunctureChecker& checker_;
};

// Edge cost: the cells the sweep from s1 to s2 displaces beyond s1's own, weighted by S, plus the
// length term. Not symmetric. Motions longer than `max_edge` cost infinity (RRT* never connects
// them); `path_heuristic` makes motionCostHeuristic a bound of every path between the two states
// (BIT* also uses it as the cost-to-come of a sample).
class DeformationObjective : public ob::OptimizationObjective, public RefinedHeuristic {
 public:
  DeformationObjective(const ob::SpaceInformationPtr& si, const Context& ctx,
                       std::vector<double> sensitivities, double length_weight, double max_edge,
                       bool path_heuristic)
      : ob::OptimizationObjective(si),
        max_edge_(max_edge),
        path_heuristic_(path_heuristic),
        ctx_(ctx),
        sensitivities_(std::move(sensitivities)),
        length_weight_(length_weight) {
    description_ = "Sensei deformation cost";
    const auto& deformability = ctx.cost->model().owner_deformability();
    for (std::size_t i = 0; i < sensitivities_.size(); ++i) {
      nonnegative_ = nonnegative_ && sensitivities_[i] >= 0.0 && deformability[i + 1] >= 0.0;
    }
    setCostThreshold(ob::Cost(-std::numeric_limits<double>::infinity()));  // use the whole time
    // A bound of the cost from a state to the goal region: the length term of the tip's distance
    // to the goal ball. The state distance is never below the tip's travel (rotations count as
    // the probe's half length, or the polygon's bounding radius, times the angle).
    setCostToGoHeuristic([this](const ob::State* s, const ob::Goal*) {
      return ob::Cost(length_weight_ * ctx_.tip_goal_distance(ctx_.pose(s)));
    });
  }
  ob::Cost stateCost(const ob::State*) const override { return identityCost(); }
  ob::Cost motionCost(const ob::State* s1, const ob::State* s2) const override {
    // RRT*'s k nearest neighbours can lie far away in a sparse tree; it would never connect
    // them (they exceed its range), so do not sweep them.
    const double d = si_->distance(s1, s2);
    if (d > max_edge_) return infiniteCost();
    const SweepCache::Sweep& e = ctx_.sweeps->get(ctx_.pose(s1), ctx_.pose(s2));
    if (!e.valid) return infiniteCost();
    return ob::Cost(engine::weighted_cost(e.features, sensitivities_) + length_weight_ * d);
  }
  // A lower bound of motionCost for the lazy RRT*, without the sweep: the length term plus the
  // cost of the cells the sweep must displace at its end (SweepCache::lower_bound). It is a bound
  // because every term of the weighted sum is >= 0 (S >= 0, D >= 0), so fewer cells never cost
  // more, in floating point too; otherwise only the length term is used.
  ob::Cost motionCostHeuristic(const ob::State* s1, const ob::State* s2) const override {
    return path_heuristic_ ? costToComeHeuristic(s1, s2) : bound(s1, s2, false, true);
  }
  // The same bound with the cells of the sweep's middle step too.
  ob::Cost refinedMotionCostHeuristic(const ob::State* s1, const ob::State* s2) const override {
    return bound(s1, s2, true, true);
  }
  // A bound of every path from s1 to s2: the length term of the straight distance (the state
  // space's distance obeys the triangle inequality) plus the cells inside the probe at s2 and not
  // at s1 (SweepCache::lower_bound without its cache).
  ob::Cost costToComeHeuristic(const ob::State* s1, const ob::State* s2) const override {
    return bound(s1, s2, false, false);
  }
  bool isSymmetric() const override { return false; }

 private:
  ob::Cost bound(const ob::State* s1, const ob::State* s2, bool interior, bool use_cache) const {
    const double d = si_->distance(s1, s2);
    if (use_cache && d > max_edge_) return infiniteCost();
    if (!nonnegative_) return ob::Cost(length_weight_ * d);
    const engine::Features f =
        ctx_.sweeps->lower_bound(ctx_.pose(s1), ctx_.pose(s2), interior, use_cache);
    if (f.empty()) return ob::Cost(length_weight_ * d);
    return ob::Cost(engine::weighted_cost(f, sensitivities_) + length_weight_ * d);
  }
  double max_edge_;
  bool path_heuristic_;
  const Context& ctx_;
  std::vector<double> sensitivities_;
  double length_weight_;
  bool nonnegative_ = true;  // every S_i and D_i >= 0: the deformation part of the bound holds
};

// Uniform samples over the workspace with any orientation that respect the collision planes (the
// task's funnel), by rejection: the centre first (the midpoint of tip and tail must be allowed
// too, and axis-aligned planes shrink the box it is drawn from), then the orientation. After
// 1000 rejections of either the last draw is returned (and later found invalid).
class FunnelSampler : public ob::StateSampler {
 public:
  FunnelSampler(const ob::StateSpace* space, const Context& ctx, std::uint32_t seed)
      : ob::StateSampler(space), ctx_(ctx), fallback_(space->allocDefaultStateSampler()) {
    rng_.setLocalSeed(seed);
    box_ = ctx.bounds;
    for (const auto& plane : ctx.task->planes) {
      for (int i = 0; i < 3; ++i) {
        if (std::abs(std::abs(plane.normal[i]) - 1.0) > 1e-12) continue;
        if (plane.normal[i] > 0) box_.min()[i] = std::max(box_.min()[i], plane.point[i]);
        if (plane.normal[i] < 0) box_.max()[i] = std::min(box_.max()[i], plane.point[i]);
      }
    }
    if (box_.isEmpty()) box_ = ctx.bounds;
    if (!ctx.five_dof) {  // a polygon probe's planes hold for all vertices: use the full box
      box_ = ctx.bounds;
    }
  }
  void sampleUniform(ob::State* s) override {
    // A share of the samples near the straight insertion (Context::corridor_sample; a positive
    // density everywhere remains, so RRT*'s guarantees hold), the rest uniform.
    if (rng_.uniform01() < ctx_.corridor_fraction) {
      for (int attempt = 0; attempt < 100; ++attempt) {
        const engine::Pose p = ctx_.corridor_sample(rng_);
        if (!ctx_.in_bounds(p) || !ctx_.planes_ok(p)) continue;
        ctx_.set(s, p);
        return;
      }
    }
    const Eigen::Vector3d& lo = box_.min();
    const Eigen::Vector3d& hi = box_.max();
    Eigen::Vector3d centre;
    for (int attempt = 0; attempt < 1000; ++attempt) {
      centre = {rng_.uniformReal(lo.x(), hi.x()), rng_.uniformReal(lo.y(), hi.y()),
                rng_.uniformReal(lo.z(), hi.z())};
      bool ok = true;
      for (const auto& plane : ctx_.task->planes)
        ok = ok && (centre - plane.point).dot(plane.normal) >= 0;
      if (ok || !ctx_.five_dof) break;
    }
    engine::Pose p;
    for (int attempt = 0; attempt < 1000; ++attempt) {
      if (ctx_.five_dof) {
        double q[4];
        rng_.quaternion(q);
        p.position = centre;
        p.rotation = Eigen::Quaterniond(q[3], q[0], q[1], q[2]);
      } else {
        p = engine::planar_pose(centre.x(), centre.y(), rng_.uniformReal(-M_PI, M_PI));
      }
      if (ctx_.planes_ok(p)) break;
    }
    ctx_.set(s, p);
  }
  void sampleUniformNear(ob::State* s, const ob::State* near, double distance) override {
    fallback_->sampleUniformNear(s, near, distance);
  }
  void sampleGaussian(ob::State* s, const ob::State* mean, double stddev) override {
    fallback_->sampleGaussian(s, mean, stddev);
  }

 private:
  const Context& ctx_;
  ob::StateSamplerPtr fallback_;
  Eigen::AlignedBox3d box_;
};

// The task-space goal: the tip within `tolerance` of the target (seed Sec. 4.4). Samples: tip
// uniform in the tolerance ball (disc for SE(2)), orientation random, the probe backed off along
// its axis; redrawn until valid (bounds, planes, rigid). For the cylinder, half of the axis draws
// are uniform on the sphere and half scatter (0.3 rad) about the start-tip-to-target direction,
// so that goals the funnel admits are found in seconds.
class TipGoal : public ob::GoalSampleableRegion {
 public:
  // `max_samples`: how many goal states a planner may draw (BIT* draws them all at its start).
  TipGoal(const ob::SpaceInformationPtr& si, const Context& ctx, std::uint32_t seed,
          unsigned max_samples = std::numeric_limits<unsigned>::max())
      : ob::GoalSampleableRegion(si), ctx_(ctx), max_samples_(max_samples) {
    rng_.setLocalSeed(seed);
    setThreshold(1e-9);  // distanceGoal is already 0 inside the tolerance; OMPL needs > 0
  }
  double distanceGoal(const ob::State* s) const override {
    return ctx_.tip_goal_distance(ctx_.pose(s));
  }
  void sampleGoal(ob::State* s) const override {
    const double tol = ctx_.task->tolerance;
    for (int attempt = 0; attempt < 100; ++attempt) {
      Eigen::Vector3d offset;
      do {
        offset = {rng_.uniformReal(-1, 1), rng_.uniformReal(-1, 1),
                  ctx_.five_dof ? rng_.uniformReal(-1, 1) : 0.0};
      } while (offset.squaredNorm() > 1.0);
      const Eigen::Vector3d tip = ctx_.task->target + tol * offset;
      engine::Pose p;
      if (ctx_.five_dof) {
        Eigen::Vector3d axis(rng_.gaussian01(), rng_.gaussian01(), rng_.gaussian01());
        if (rng_.uniform01() < 0.5) axis = ctx_.scattered_axis(rng_);
        if (axis.norm() < 1e-9) continue;
        axis.normalize();
        p = engine::pose_from_axis(tip - ctx_.half_length * axis, axis);
      } else {
        p = engine::planar_pose(tip.x(), tip.y(), rng_.uniformReal(-M_PI, M_PI));
      }
      ctx_.set(s, p);
      if (si_->isValid(s)) return;
    }
  }
  unsigned int maxSampleCount() const override { return max_samples_; }

 private:
  const Context& ctx_;
  unsigned max_samples_;
  mutable ompl::RNG rng_;
};

}  // namespace sensei::planning::detail
