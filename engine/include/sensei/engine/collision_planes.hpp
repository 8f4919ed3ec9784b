#pragma once
/// \file
/// \brief Collision planes of a demonstration task (seed Sec. 4.1, Fig. 3): half-spaces that
/// form a funnel and constrain the probe.

#include <Eigen/Core>
#include <vector>

#include "sensei/engine/geometry.hpp"
#include "sensei/engine/scene.hpp"

namespace sensei::engine {

/// \brief A plane through `point` with unit `normal`; the allowed side is (x - point) . normal >=
/// 0.
struct CollisionPlane {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
};

/// True when the probe at `pose` keeps to the allowed side of every plane: for the cylinder its
/// tip and tail (seed Sec. 4.2, Fig. 3), for a polygon probe all its vertices.
bool probe_respects_planes(const ProbeShape& probe, const Pose& pose,
                           const std::vector<CollisionPlane>& planes);

/// The pose on the way from `from` to `to` (interpolate()) that goes furthest without crossing a
/// plane: `to` when it is allowed, else the allowed pose found by bisection to 1/1024 of the way
/// (`from` itself when even the first step is blocked). `from` must be allowed.
Pose constrain_motion(const ProbeShape& probe, const Pose& from, const Pose& to,
                      const std::vector<CollisionPlane>& planes);

}  // namespace sensei::engine
