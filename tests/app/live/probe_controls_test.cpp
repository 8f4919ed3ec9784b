// The probe-frame controls: advance along the shaft, slide across it, pivot the shaft about its
// tip (the tip stays put), and the world-axis mode.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "sensei/app/capture/input_device.hpp"
#include "sensei/app/live/probe_controls.hpp"
#include "sensei/engine/scene_loader.hpp"
#include "sensei/engine/task.hpp"

namespace sensei::app::live {
namespace {

engine::Scene cube6() {
  return engine::load_scene(std::string(SENSEI_ASSETS_DIR) + "/scenes/cube6.json");
}

const Eigen::Vector3d kTilted = Eigen::Vector3d(-0.27, -0.71, -0.65).normalized();

TEST(ProbeControls, AdvanceMovesAlongTheShaftAndSlidesAcrossIt) {
  const engine::Scene scene = cube6();
  const engine::Pose pose = engine::pose_from_axis(Eigen::Vector3d(0.8, 0.6, 0.7), kTilted);
  const auto advance =
      command_from_deflection(scene, pose, {0, 0, 1, 0, 0, 0}, 0.05, 0.5, ControlFrame::kProbe);
  EXPECT_NEAR((advance.velocity - 0.05 * kTilted).norm(), 0.0, 1e-12);
  EXPECT_EQ(advance.angular, Eigen::Vector3d::Zero());
  const auto retract =
      command_from_deflection(scene, pose, {0, 0, -1, 0, 0, 0}, 0.05, 0.5, ControlFrame::kProbe);
  EXPECT_NEAR((retract.velocity + 0.05 * kTilted).norm(), 0.0, 1e-12);
  for (int i = 0; i < 2; ++i) {
    Deflection d{};
    d[i] = 1;
    const auto slide = command_from_deflection(scene, pose, d, 0.05, 0.5, ControlFrame::kProbe);
    EXPECT_NEAR(slide.velocity.norm(), 0.05, 1e-12);
    EXPECT_NEAR(slide.velocity.dot(kTilted), 0.0, 1e-12) << "slide " << i;
  }
}

TEST(ProbeControls, PivotTurnsTheShaftAboutItsTip) {
  const engine::Scene scene = cube6();
  const engine::Pose pose = engine::pose_from_axis(Eigen::Vector3d(0.8, 0.6, 0.7), kTilted);
  const double dt = scene.simulation.time_step;
  for (int i = 3; i < 5; ++i) {
    Deflection d{};
    d[i] = 1;
    const auto pivot = command_from_deflection(scene, pose, d, 0.05, 0.5, ControlFrame::kProbe);
    EXPECT_NEAR(pivot.angular.norm(), 0.5, 1e-12);
    EXPECT_NEAR(pivot.angular.dot(kTilted), 0.0, 1e-12);  // the shaft turns, not rolls
    engine::Pose p = pose;
    for (int k = 0; k < 60; ++k) {  // one second of pivoting: the axis turns by 0.5 rad
      const auto c = command_from_deflection(scene, p, d, 0.05, 0.5, ControlFrame::kProbe);
      p = capture::apply_command(p, c, dt, scene.probe_kind());
    }
    const Eigen::Vector3d axis = p.rotation * Eigen::Vector3d::UnitZ();
    EXPECT_NEAR(std::acos(std::clamp(axis.dot(kTilted), -1.0, 1.0)), 0.5, 1e-3);
    // The tip stays where it was (to second order in the step: a few tenths of a millimetre).
    EXPECT_LT((engine::probe_tip(scene, p) - engine::probe_tip(scene, pose)).norm(), 1e-3);
  }
  // Roll turns about the shaft and moves nothing.
  const auto roll =
      command_from_deflection(scene, pose, {0, 0, 0, 0, 0, 1}, 0.05, 0.5, ControlFrame::kProbe);
  EXPECT_NEAR((roll.angular - 0.5 * kTilted).norm(), 0.0, 1e-12);
  EXPECT_NEAR(roll.velocity.norm(), 0.0, 1e-12);
}

TEST(ProbeControls, TheWorldFrameMovesAlongTheWorldsAxes) {
  const engine::Scene scene = cube6();
  const engine::Pose pose = engine::pose_from_axis(Eigen::Vector3d(0.8, 0.6, 0.7), kTilted);
  const auto c =
      command_from_deflection(scene, pose, {1, 0, -1, 0, 0, 1}, 0.05, 0.5, ControlFrame::kWorld);
  EXPECT_EQ(c.velocity, Eigen::Vector3d(0.05, 0, -0.05));
  EXPECT_EQ(c.angular, Eigen::Vector3d(0, 0, 0.5));
  ControlFrame frame = ControlFrame::kProbe;
  EXPECT_TRUE(parse_control_frame("world", frame));
  EXPECT_EQ(frame, ControlFrame::kWorld);
  EXPECT_FALSE(parse_control_frame("tool", frame));
  EXPECT_EQ(frame, ControlFrame::kWorld);
  EXPECT_EQ(control_frame_name(ControlFrame::kProbe), "probe");
}

}  // namespace
}  // namespace sensei::app::live
