#include "sensei/engine/collision_planes.hpp"

namespace sensei::engine {

bool probe_respects_planes(const ProbeShape& probe, const Pose& pose,
                           const std::vector<CollisionPlane>& planes) {
  if (planes.empty()) return true;
  std::vector<Eigen::Vector3d> points;
  if (const auto* c = std::get_if<CylinderProbe>(&probe)) {
    const Eigen::Vector3d d = pose.rotation * Eigen::Vector3d::UnitZ();
    points = {pose.position + 0.5 * c->length * d, pose.position - 0.5 * c->length * d};
  } else {
    for (const auto& v : std::get<PolygonProbe>(probe).vertices) {
      points.push_back(pose.apply(Eigen::Vector3d(v.x(), v.y(), 0.0)));
    }
  }
  for (const auto& plane : planes) {
    for (const auto& p : points) {
      if ((p - plane.point).dot(plane.normal) < 0) return false;
    }
  }
  return true;
}

Pose constrain_motion(const ProbeShape& probe, const Pose& from, const Pose& to,
                      const std::vector<CollisionPlane>& planes) {
  if (probe_respects_planes(probe, to, planes)) return to;
  double good = 0.0, bad = 1.0;
  for (int i = 0; i < 10; ++i) {
    const double mid = 0.5 * (good + bad);
    if (probe_respects_planes(probe, interpolate(from, to, mid), planes)) {
      good = mid;
    } else {
      bad = mid;
    }
  }
  return good == 0.0 ? from : interpolate(from, to, good);
}

}  // namespace sensei::engine
