#pragma once
/// \file
/// \brief Rigid poses of objects and of the probe. Lengths in metres, angles in radians unless a
/// name says `_deg`.

#include <Eigen/Geometry>
#include <cmath>

namespace sensei::engine {

/// Radians per degree (the files give angles in degrees: rpy_deg, theta_deg).
constexpr double kRadiansPerDegree = M_PI / 180.0;

/// \brief A rigid pose: `world = rotation * local + position`.
struct Pose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();

  /// The pose as a 4x4 rigid transform.
  Eigen::Isometry3d isometry() const;
  /// Maps a point from the local frame to the world.
  Eigen::Vector3d apply(const Eigen::Vector3d& local) const { return rotation * local + position; }
  /// Maps a world point into the local frame.
  Eigen::Vector3d inverse_apply(const Eigen::Vector3d& world) const {
    return rotation.conjugate() * (world - position);
  }
};

/// Rotation from roll, pitch, yaw (radians, extrinsic x then y then z: R = Rz(yaw) Ry(pitch)
/// Rx(roll)).
Eigen::Quaterniond rotation_from_rpy(const Eigen::Vector3d& rpy);

/// `v` scaled to length 1 (v must be non-zero and finite): as `v.normalized()`, bit for bit, for
/// ordinary vectors, and without overflow or underflow for huge or tiny ones, where
/// normalized() would return zero.
Eigen::Vector3d unit_direction(const Eigen::Vector3d& v);

/// The 5DoF pose of an axially symmetric probe: centre `position`, local +z along `axis` (need not
/// be normalised, must be non-zero). The roll about the axis is the minimal rotation from +z, so
/// the same axis always gives the same quaternion.
Pose pose_from_axis(const Eigen::Vector3d& position, const Eigen::Vector3d& axis);

/// The SE(2) pose (x, y in metres, theta in radians about +z) as a 3D pose at z = 0.
Pose planar_pose(double x, double y, double theta);

/// Yaw (radians, in (-pi, pi]) of a pose that rotates about +z only.
double planar_angle(const Pose& pose);

/// Interpolates at s in [0, 1]: position linearly, rotation by slerp along the shorter arc.
Pose interpolate(const Pose& a, const Pose& b, double s);

/// The rotation angle (radians, in [0, pi]) between two orientations.
double rotation_distance(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b);

}  // namespace sensei::engine
