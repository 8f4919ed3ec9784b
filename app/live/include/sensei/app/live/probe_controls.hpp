#pragma once
/// \file
/// \brief How a live device's six deflections become a probe command: in the probe's own frame
/// (advance along the shaft, slide sideways, pivot the shaft about its tip) or along the world's
/// axes. Pure functions, shared by the live devices and the headless person-model expert.

#include <array>
#include <string>

#include "sensei/app/capture/input_device.hpp"
#include "sensei/engine/geometry.hpp"
#include "sensei/engine/scene.hpp"

namespace sensei::app::live {

/// Six deflections in [-1, 1], one per command component (the order of kCommandAxes, or of
/// kProbeAxes in the probe frame).
using Deflection = std::array<double, 6>;

/// \brief The frame a device's deflections are read in.
enum class ControlFrame {
  /// The probe's frame (the default). Cylinder probes: slide_x, slide_y move the probe sideways
  /// along its local x and y axes, advance moves it along its shaft (+ towards the tip),
  /// pivot_x, pivot_y turn the shaft about the local x and y axes through the tip (the tip stays
  /// where it is, to first order in the step), roll turns it about the shaft. Planar probes:
  /// advance along the probe's local +x, slide_x along its local -y (to the right of +x seen from
  /// above), roll turns it about +z through its centre; the other components do nothing.
  kProbe,
  /// The world's axes: vx, vy, vz move the probe's centre, wx, wy, wz turn it about its centre.
  kWorld,
};

/// The component names of the probe frame, in Deflection order.
inline const std::array<const char*, 6> kProbeAxes = {"slide_x", "slide_y", "advance",
                                                      "pivot_x", "pivot_y", "roll"};

/// "probe" or "world".
std::string control_frame_name(ControlFrame frame);
/// Parses "probe" or "world" into `frame`; false (and `frame` unchanged) for anything else.
bool parse_control_frame(const std::string& name, ControlFrame& frame);

/// The world-frame command for deflections `d` at probe pose `pose` in `scene`:
/// `linear_gain` m/s and `angular_gain` rad/s at full deflection. Events are left unset.
capture::InputCommand command_from_deflection(const engine::Scene& scene, const engine::Pose& pose,
                                              const Deflection& d, double linear_gain,
                                              double angular_gain, ControlFrame frame);

}  // namespace sensei::app::live
