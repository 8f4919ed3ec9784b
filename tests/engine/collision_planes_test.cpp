#include <gtest/gtest.h>

#include "sensei/engine/collision_planes.hpp"

namespace sensei::engine {
namespace {

TEST(CollisionPlanes, TipAndTailMustBeOnTheAllowedSide) {
  const CylinderProbe probe{0.01, 0.4};
  const std::vector<CollisionPlane> floor = {{Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ()}};
  EXPECT_TRUE(probe_respects_planes(probe, pose_from_axis({0, 0, 0.3}, {0, 0, -1}), floor));
  EXPECT_FALSE(probe_respects_planes(probe, pose_from_axis({0, 0, 0.1}, {0, 0, -1}), floor));
  EXPECT_TRUE(probe_respects_planes(probe, pose_from_axis({0, 0, 0.1}, {1, 0, 0}), floor));
  EXPECT_TRUE(probe_respects_planes(probe, pose_from_axis({0, 0, -5}, {1, 0, 0}), {}));
}

TEST(CollisionPlanes, PolygonVerticesMustBeOnTheAllowedSide) {
  const PolygonProbe square{{{-0.1, -0.1}, {0.1, -0.1}, {0.1, 0.1}, {-0.1, 0.1}}};
  const std::vector<CollisionPlane> wall = {
      {Eigen::Vector3d(0.5, 0, 0), -Eigen::Vector3d::UnitX()}};
  EXPECT_TRUE(probe_respects_planes(square, planar_pose(0.3, 0, 0), wall));
  EXPECT_FALSE(probe_respects_planes(square, planar_pose(0.45, 0, 0), wall));
}

TEST(CollisionPlanes, MotionIsCutShortAtThePlane) {
  const CylinderProbe probe{0.01, 0.4};
  const std::vector<CollisionPlane> floor = {{Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ()}};
  const Pose from = pose_from_axis({0, 0, 0.5}, {0, 0, -1}),
             to = pose_from_axis({0, 0, 0.0}, {0, 0, -1});
  const Pose stopped = constrain_motion(probe, from, to, floor);
  EXPECT_TRUE(probe_respects_planes(probe, stopped, floor));
  EXPECT_NEAR(stopped.position.z(), 0.2, 0.001);  // the tip reaches the plane
  const Pose free_motion =
      constrain_motion(probe, from, pose_from_axis({0, 0, 0.3}, {0, 0, -1}), floor);
  EXPECT_EQ(free_motion.position, Eigen::Vector3d(0, 0, 0.3));
}

}  // namespace
}  // namespace sensei::engine
