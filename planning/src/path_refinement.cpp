#include "sensei/planning/path_refinement.hpp"

#include <ompl/util/RandomNumbers.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "sensei/engine/collision_planes.hpp"
#include "sensei/planning/puncture_checker.hpp"

namespace sensei::planning {
namespace {

// One refinement: the objective and the validity of candidate paths.
class Refiner {
 public:
  Refiner(const PlanningModel& model, const engine::DemonstrationTask& task,
          const std::vector<double>& sensitivities, double length_weight)
      : cost_(model.cost()),
        scene_(cost_.model().scene()),
        task_(task),
        sensitivities_(sensitivities),
        length_weight_(length_weight),
        checker_(cost_, model.topology()) {
    planar_ = scene_.probe_kind() == engine::ProbeKind::kPlanar;
    lever_ = planar_ ? cost_.rasterizer().bounding_radius()
                     : 0.5 * std::get<engine::CylinderProbe>(scene_.probe).length;
  }

  bool planar() const { return planar_; }

  // The objective of a valid path, or +infinity when the path is invalid.
  double evaluate(const std::vector<engine::Pose>& poses) {
    ++tried_;
    for (std::size_t k = 0; k < poses.size(); ++k) {
      if (!pose_ok(poses[k])) return kInvalid;
      if (k == 0) continue;
      const int steps = cost_.steps_between(poses[k - 1], poses[k]);
      for (int i = 1; i < steps; ++i) {
        if (!pose_ok(engine::interpolate(poses[k - 1], poses[k], static_cast<double>(i) / steps)))
          return kInvalid;
      }
    }
    const engine::CostEvaluation e = cost_.path(poses);
    if (!e.valid) return kInvalid;
    if (!checker_.check_path(poses, false).valid()) return kInvalid;
    double length = 0.0;
    for (std::size_t k = 1; k < poses.size(); ++k) length += distance(poses[k - 1], poses[k]);
    return engine::weighted_cost(e.features, sensitivities_) + length_weight_ * length;
  }

  // The final check, with the counts verified from scratch, as the planner's recheck.
  bool verify(const std::vector<engine::Pose>& poses) {
    return checker_.check_path(poses, true).valid();
  }

  int tried() const { return tried_; }
  static constexpr double kInvalid = std::numeric_limits<double>::infinity();

 private:
  bool pose_ok(const engine::Pose& p) const {
    for (int i = 0; i < (planar_ ? 2 : 3); ++i) {
      if (p.position[i] < scene_.workspace.min()[i] || p.position[i] > scene_.workspace.max()[i])
        return false;
    }
    return engine::probe_respects_planes(scene_.probe, p, task_.planes);
  }
  double distance(const engine::Pose& a, const engine::Pose& b) const {
    return (b.position - a.position).norm() + lever_ * a.rotation.angularDistance(b.rotation);
  }

  const engine::DeformationCost& cost_;
  const engine::Scene& scene_;
  const engine::DemonstrationTask& task_;
  const std::vector<double>& sensitivities_;
  double length_weight_;
  PunctureChecker checker_;
  bool planar_ = false;
  double lever_ = 0.0;
  int tried_ = 0;
};

double log_uniform(ompl::RNG& rng, double lo, double hi) {
  return std::exp(rng.uniformReal(std::log(lo), std::log(hi)));
}

// Drops inner waypoints, one at a time, while that lowers the objective.
void shortcut(Refiner& refiner, std::vector<engine::Pose>& poses, double& best, int& accepted) {
  for (bool improved = true; improved;) {
    improved = false;
    for (std::size_t k = 1; k + 1 < poses.size(); ++k) {
      std::vector<engine::Pose> candidate = poses;
      candidate.erase(candidate.begin() + static_cast<std::ptrdiff_t>(k));
      const double value = refiner.evaluate(candidate);
      if (value < best) {
        best = value;
        poses = std::move(candidate);
        ++accepted;
        improved = true;
        break;
      }
    }
  }
}

// Splits every motion longer than `max_segment` (centre travel) into equal interpolated steps.
std::vector<engine::Pose> subdivide(const std::vector<engine::Pose>& poses, double max_segment) {
  std::vector<engine::Pose> out = {poses.front()};
  for (std::size_t k = 1; k < poses.size(); ++k) {
    const double travel = (poses[k].position - poses[k - 1].position).norm();
    const int pieces = std::max(1, static_cast<int>(std::ceil(travel / max_segment)));
    for (int i = 1; i < pieces; ++i) {
      out.push_back(engine::interpolate(poses[k - 1], poses[k], static_cast<double>(i) / pieces));
    }
    out.push_back(poses[k]);
  }
  return out;
}

// One random move of the inner waypoint `k`.
engine::Pose moved(const engine::Pose& p, bool planar, ompl::RNG& rng) {
  engine::Pose q = p;
  const double spread = log_uniform(rng, 0.0005, 0.02);
  q.position +=
      spread * Eigen::Vector3d(rng.gaussian01(), rng.gaussian01(), planar ? 0.0 : rng.gaussian01());
  if (rng.uniform01() < 0.5) {
    const double turn = log_uniform(rng, 0.002, 0.05);
    if (planar) {
      q = engine::planar_pose(q.position.x(), q.position.y(),
                              engine::planar_angle(q) + turn * rng.gaussian01());
    } else {
      const Eigen::Vector3d axis = q.rotation * Eigen::Vector3d::UnitZ();
      const Eigen::Vector3d bent =
          axis + turn * Eigen::Vector3d(rng.gaussian01(), rng.gaussian01(), rng.gaussian01());
      if (bent.norm() > 1e-9) q = engine::pose_from_axis(q.position, bent.normalized());
    }
  }
  return q;
}

}  // namespace

RefineResult refine_path(const engine::DeformationCost& cost, const engine::DemonstrationTask& task,
                         const std::vector<double>& sensitivities,
                         const std::vector<engine::Pose>& poses, const RefineSettings& settings) {
  return refine_path(PlanningModel(cost), task, sensitivities, poses, settings);
}

RefineResult refine_path(const PlanningModel& model, const engine::DemonstrationTask& task,
                         const std::vector<double>& sensitivities,
                         const std::vector<engine::Pose>& poses, const RefineSettings& settings) {
  if (sensitivities.size() != model.cost().model().scene().objects.size()) {
    throw std::invalid_argument("refine_path: one sensitivity per scene object expected");
  }
  if (poses.size() < 2) throw std::invalid_argument("refine_path: at least two poses expected");
  Refiner refiner(model, task, sensitivities, settings.length_weight);
  RefineResult result;
  result.poses = poses;
  double best = refiner.evaluate(poses);
  result.objective_before = best;
  if (!std::isfinite(best)) {  // not a valid path: nothing to refine against
    result.objective_after = best;
    result.tried = refiner.tried();
    return result;
  }
  std::vector<engine::Pose> current = poses;
  shortcut(refiner, current, best, result.accepted);
  // Splitting alone changes the interpolation slightly; keep it only when it is no worse.
  std::vector<engine::Pose> fine = subdivide(current, settings.max_segment);
  const double fine_value = refiner.evaluate(fine);
  if (fine_value <= best) {
    if (fine_value < best) ++result.accepted;
    best = fine_value;
    current = std::move(fine);
  }
  ompl::RNG rng;
  rng.setLocalSeed(settings.seed);
  for (unsigned it = 0; it < settings.iterations && current.size() > 2; ++it) {
    const std::size_t k =
        1 + static_cast<std::size_t>(rng.uniformInt(0, static_cast<int>(current.size()) - 3));
    std::vector<engine::Pose> candidate = current;
    candidate[k] = moved(current[k], refiner.planar(), rng);
    const double value = refiner.evaluate(candidate);
    if (value < best) {
      best = value;
      current = std::move(candidate);
      ++result.accepted;
    }
  }
  shortcut(refiner, current, best, result.accepted);
  // The planner's own recheck (counts from scratch); should it ever fail, keep the input.
  if (result.accepted > 0 && refiner.verify(current)) {
    result.poses = std::move(current);
    result.objective_after = best;
  } else {
    result.objective_after = result.objective_before;
  }
  result.tried = refiner.tried();
  return result;
}

}  // namespace sensei::planning
