#include "sensei/learning/path_sampler.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "sensei/engine/deformation_cost.hpp"
#include "sensei/engine/seeding.hpp"

namespace sensei::learning {
namespace {

using engine::Pose;

double half_length_of(const engine::Scene& scene) {
  if (const auto* c = std::get_if<engine::CylinderProbe>(&scene.probe)) return 0.5 * c->length;
  double r = 0.0;
  if (const auto* p = std::get_if<engine::PolygonProbe>(&scene.probe)) {
    for (const auto& v : p->vertices) r = std::max(r, v.norm());
  }
  return r;
}

double pose_distance(const Pose& a, const Pose& b, double half_length) {
  return (a.position - b.position).norm() +
         half_length * engine::rotation_distance(a.rotation, b.rotation);
}

}  // namespace

std::vector<double> SamplerSettings::defaults_for(engine::ProbeKind kind) {
  if (kind == engine::ProbeKind::kPlanar) return {0.03, 0.03, 0.05};
  return {0.03, 0.03, 0.03, 0.05, 0.05};
}

std::vector<std::string> SamplerSettings::dof_names(engine::ProbeKind kind) {
  if (kind == engine::ProbeKind::kPlanar) return {"x", "y", "theta"};
  return {"x", "y", "z", "rx", "ry"};
}

std::uint64_t sample_seed(std::uint64_t seed, std::uint64_t demo, std::uint64_t round,
                          std::uint64_t sample) {
  using engine::splitmix64;
  std::uint64_t h = splitmix64(seed);
  h = splitmix64(h ^ demo);
  h = splitmix64(h ^ round);
  return splitmix64(h ^ sample);
}

std::vector<Pose> resample_path(const std::vector<Pose>& poses, int waypoints, double half_length) {
  if (poses.empty()) throw std::invalid_argument("resample_path: no poses");
  if (waypoints < 2) throw std::invalid_argument("resample_path: fewer than 2 waypoints");
  std::vector<double> along(poses.size(), 0.0);
  for (std::size_t i = 1; i < poses.size(); ++i) {
    along[i] = along[i - 1] + pose_distance(poses[i - 1], poses[i], half_length);
  }
  const double total = along.back();
  std::vector<Pose> out;
  out.reserve(waypoints);
  if (total <= 0.0) return std::vector<Pose>(waypoints, poses.front());
  out.push_back(poses.front());
  std::size_t segment = 1;
  for (int w = 1; w + 1 < waypoints; ++w) {
    const double target = total * w / (waypoints - 1);
    while (segment + 1 < poses.size() && along[segment] < target) ++segment;
    const double length = along[segment] - along[segment - 1];
    const double s = length > 0.0 ? (target - along[segment - 1]) / length : 1.0;
    out.push_back(engine::interpolate(poses[segment - 1], poses[segment], std::clamp(s, 0.0, 1.0)));
  }
  out.push_back(poses.back());
  return out;
}

PathSampler::PathSampler(const engine::Scene& scene, SamplerSettings settings,
                         const engine::VoxelModel* rigid)
    : scene_(scene),
      settings_(std::move(settings)),
      rigid_(rigid),
      noise_(std::max(settings_.waypoints, 3)) {
  const engine::ProbeKind kind = scene_.probe_kind();
  stddev_ = settings_.stddev.empty() ? SamplerSettings::defaults_for(kind) : settings_.stddev;
  if (settings_.samples < 1) throw std::invalid_argument("samples must be at least 1");
  if (settings_.waypoints < 3) throw std::invalid_argument("waypoints must be at least 3");
  if (settings_.max_redraws < 0) throw std::invalid_argument("max_redraws must be >= 0");
  if (stddev_.size() != SamplerSettings::dof_names(kind).size()) {
    throw std::invalid_argument("expected " +
                                std::to_string(SamplerSettings::dof_names(kind).size()) +
                                " noise scales, got " + std::to_string(stddev_.size()));
  }
  for (double s : stddev_) {
    if (!(s >= 0.0) || !std::isfinite(s)) throw std::invalid_argument("noise scales must be >= 0");
  }
}

std::string PathSampler::rejection(const std::vector<Pose>& poses,
                                   const std::vector<engine::CollisionPlane>& planes) const {
  const bool planar = scene_.probe_kind() == engine::ProbeKind::kPlanar;
  const double half_length = half_length_of(scene_);
  auto inside = [&](const Pose& p) {
    const Eigen::Vector3d& x = p.position;
    const auto& w = scene_.workspace;
    for (int d = 0; d < (planar ? 2 : 3); ++d) {
      if (x[d] < w.min()[d] || x[d] > w.max()[d]) return false;
    }
    return true;
  };
  for (std::size_t i = 0; i < poses.size(); ++i) {
    if (!inside(poses[i])) return "waypoint " + std::to_string(i) + " leaves the workspace";
    if (i == 0) {
      if (!engine::probe_respects_planes(scene_.probe, poses[0], planes)) {
        return "waypoint 0 crosses a collision plane";
      }
      continue;
    }
    // Walk the segment in steps of at most 5 mm of probe motion.
    const double length = pose_distance(poses[i - 1], poses[i], half_length);
    const int steps = std::max(1, static_cast<int>(std::ceil(length / 0.005)));
    for (int k = 1; k <= steps; ++k) {
      const Pose p = engine::interpolate(poses[i - 1], poses[i], static_cast<double>(k) / steps);
      if (!engine::probe_respects_planes(scene_.probe, p, planes)) {
        return "segment " + std::to_string(i - 1) + " crosses a collision plane";
      }
    }
  }
  if (rigid_ != nullptr && !scene_.obstacles.empty()) {
    const engine::CostEvaluation cost = engine::DeformationCost(*rigid_).path(poses);
    if (!cost.valid) {
      return "touches rigid obstacle \"" + scene_.obstacles[cost.rigid_obstacle].name + "\"";
    }
  }
  return "";
}

SampledPath PathSampler::sample(const std::vector<Pose>& waypoints,
                                const std::vector<engine::CollisionPlane>& planes,
                                std::uint64_t demo, std::uint64_t round,
                                std::uint64_t sample) const {
  if (static_cast<int>(waypoints.size()) != settings_.waypoints) {
    throw std::invalid_argument("sample: expected " + std::to_string(settings_.waypoints) +
                                " waypoints, got " + std::to_string(waypoints.size()));
  }
  const bool planar = scene_.probe_kind() == engine::ProbeKind::kPlanar;
  const int n = settings_.waypoints;
  const int dofs = static_cast<int>(stddev_.size());
  std::mt19937_64 rng(sample_seed(settings_.seed, demo, round, sample));
  SampledPath out;
  for (int attempt = 0; attempt <= settings_.max_redraws; ++attempt) {
    std::vector<Eigen::VectorXd> noise(dofs);
    for (int d = 0; d < dofs; ++d) noise[d] = noise_.sample(rng, stddev_[d]);
    std::vector<Pose> poses = waypoints;
    for (int w = 1; w + 1 < n; ++w) {
      Pose& p = poses[w];
      if (planar) {
        p.position.x() += noise[0][w];
        p.position.y() += noise[1][w];
        p.rotation = Eigen::AngleAxisd(noise[2][w], Eigen::Vector3d::UnitZ()) * p.rotation;
        p.rotation.normalize();
      } else {
        p.position += Eigen::Vector3d(noise[0][w], noise[1][w], noise[2][w]);
        // Tilt the axis about the probe's own x and y axes, then drop the roll again.
        const Eigen::Quaterniond tilted = p.rotation *
                                          Eigen::AngleAxisd(noise[3][w], Eigen::Vector3d::UnitX()) *
                                          Eigen::AngleAxisd(noise[4][w], Eigen::Vector3d::UnitY());
        p = engine::pose_from_axis(p.position, tilted * Eigen::Vector3d::UnitZ());
      }
    }
    const std::string why = rejection(poses, planes);
    if (why.empty()) {
      out.poses = std::move(poses);
      return out;
    }
    out.last_rejection = why;
    if (attempt < settings_.max_redraws) ++out.redraws;
  }
  out.failed = true;
  return out;
}

}  // namespace sensei::learning
