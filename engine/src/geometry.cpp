#include "sensei/engine/geometry.hpp"

#include <algorithm>
#include <cmath>

namespace sensei::engine {

Eigen::Isometry3d Pose::isometry() const {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = rotation.toRotationMatrix();
  t.translation() = position;
  return t;
}

Eigen::Quaterniond rotation_from_rpy(const Eigen::Vector3d& rpy) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
      .normalized();
}

Eigen::Vector3d unit_direction(const Eigen::Vector3d& v) {
  // normalized() squares the components: (1e308, 1e308, 0) overflows to a zero vector, and
  // components below 1e-154 underflow. Ordinary vectors keep normalized()'s bits, which
  // recordings replay against.
  const double norm = v.norm();
  return std::isfinite(norm) && norm > 1e-150 ? v.normalized() : v.stableNormalized();
}

Pose pose_from_axis(const Eigen::Vector3d& position, const Eigen::Vector3d& axis) {
  Pose pose;
  pose.position = position;
  pose.rotation = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), unit_direction(axis))
                      .normalized();
  return pose;
}

Pose planar_pose(double x, double y, double theta) {
  Pose pose;
  pose.position = {x, y, 0.0};
  pose.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()));
  return pose;
}

double planar_angle(const Pose& pose) {
  const Eigen::Vector3d x_axis = pose.rotation * Eigen::Vector3d::UnitX();
  return std::atan2(x_axis.y(), x_axis.x());
}

Pose interpolate(const Pose& a, const Pose& b, double s) {
  Pose out;
  out.position = (1.0 - s) * a.position + s * b.position;
  out.rotation = a.rotation.slerp(s, b.rotation).normalized();
  return out;
}

double rotation_distance(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  const double d = std::min(1.0, std::abs(a.normalized().dot(b.normalized())));
  return 2.0 * std::acos(d);
}

}  // namespace sensei::engine
