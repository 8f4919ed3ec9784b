#include "sensei/app/live/probe_controls.hpp"

#include <Eigen/Geometry>

#include "sensei/engine/task.hpp"

namespace sensei::app::live {

std::string control_frame_name(ControlFrame frame) {
  return frame == ControlFrame::kProbe ? "probe" : "world";
}

bool parse_control_frame(const std::string& name, ControlFrame& frame) {
  if (name == "probe") {
    frame = ControlFrame::kProbe;
  } else if (name == "world") {
    frame = ControlFrame::kWorld;
  } else {
    return false;
  }
  return true;
}

capture::InputCommand command_from_deflection(const engine::Scene& scene, const engine::Pose& pose,
                                              const Deflection& d, double linear_gain,
                                              double angular_gain, ControlFrame frame) {
  capture::InputCommand c;
  if (frame == ControlFrame::kWorld) {
    c.velocity = linear_gain * Eigen::Vector3d(d[0], d[1], d[2]);
    c.angular = angular_gain * Eigen::Vector3d(d[3], d[4], d[5]);
    return c;
  }
  const Eigen::Matrix3d axes = pose.rotation.toRotationMatrix();
  if (scene.probe_kind() == engine::ProbeKind::kPlanar) {
    Eigen::Vector3d heading = axes.col(0), right = -axes.col(1);
    heading.z() = right.z() = 0.0;
    c.velocity = linear_gain * (d[2] * heading + d[0] * right);
    c.angular = angular_gain * d[5] * Eigen::Vector3d::UnitZ();
    return c;
  }
  const Eigen::Vector3d x = axes.col(0), y = axes.col(1), shaft = axes.col(2);
  c.velocity = linear_gain * (d[0] * x + d[1] * y + d[2] * shaft);
  c.angular = angular_gain * (d[3] * x + d[4] * y + d[5] * shaft);
  // Pivot about the tip: the centre moves so that the tip's velocity from the turn is zero,
  // v_centre = w x (centre - tip) (the roll about the shaft moves neither).
  const Eigen::Vector3d tip_offset = pose.position - engine::probe_tip(scene, pose);
  const Eigen::Vector3d pivot = angular_gain * (d[3] * x + d[4] * y);
  c.velocity += pivot.cross(tip_offset);
  return c;
}

}  // namespace sensei::app::live
