#pragma once
/// \file
/// \brief Gains and mappings of the live input devices (keyboard, gamepad, spacemouse), read from
/// a `sensei-input-config` v1 file (docs/formats.md, "Input config") over built-in defaults.

#include <array>
#include <map>
#include <string>
#include <vector>

namespace sensei::app::live {

/// The six command components, in InputCommand order: vx, vy, vz (m/s), wx, wy, wz (rad/s).
inline const std::array<const char*, 6> kCommandAxes = {"vx", "vy", "vz", "wx", "wy", "wz"};
/// The events a device can raise, besides motion.
inline const std::array<const char*, 7> kDeviceEvents = {
    "finish", "discard", "pause", "speed_up", "speed_down", "reset_view", "quit"};

/// \brief One term of an analogue mapping: `sign` times a named device axis.
struct AxisTerm {
  std::string axis;  ///< gamepad: SDL axis name ("leftx", ...); spacemouse: x y z rx ry rz
  double sign = 1.0;
};

/// \brief Gains and mappings. Every device turns its input into a deflection in [-1, 1] per
/// command component, then scales it by the gain.
struct InputConfig {
  static constexpr int kFormatVersion = 1;
  double linear_gain = 0.05;  ///< m/s of probe centre velocity at full deflection
  double angular_gain = 0.5;  ///< rad/s at full deflection
  /// Keyboard: per component the key that pushes it + and the key that pushes it - (SDL key
  /// names, e.g. "Right", "Page Up", "W"; "" for none).
  std::array<std::array<std::string, 2>, 6> keys;
  /// Keyboard keys for the events (kDeviceEvents order), SDL key names.
  std::map<std::string, std::string> event_keys;

  int gamepad_index = -1;          ///< -1: the first game controller found
  double gamepad_deadzone = 0.15;  ///< fraction of full deflection ignored around centre
  std::array<std::vector<AxisTerm>, 6> gamepad_axes;
  std::map<std::string, std::string> gamepad_buttons;  ///< event -> SDL button name ("a", ...)

  double spacemouse_full_scale = 350.0;  ///< raw spacenavd value that counts as full deflection
  double spacemouse_deadzone = 0.05;
  std::array<std::vector<AxisTerm>, 6> spacemouse_axes;
  std::map<std::string, int> spacemouse_buttons;  ///< event -> button number

  /// The built-in defaults (docs/formats.md lists them).
  static InputConfig defaults();
};

/// Reads `file` over the defaults: every section and field is optional; unknown fields, unknown
/// key / axis / button names, non-positive gains and out-of-range dead zones throw InputError
/// naming file and field.
InputConfig read_input_config(const std::string& file);

}  // namespace sensei::app::live
