#pragma once
/// \file
/// \brief Gains and mappings of the live input devices (keyboard, gamepad, spacemouse), read from
/// a `sensei-input-config` v1 file (docs/formats.md, "Input config") over built-in defaults.

#include <array>
#include <map>
#include <string>
#include <vector>

#include "sensei/app/live/probe_controls.hpp"

namespace sensei::app::live {

/// The six command components of the world frame, in InputCommand order: vx, vy, vz (m/s), wx,
/// wy, wz (rad/s). The probe frame names its six kProbeAxes (probe_controls.hpp).
inline const std::array<const char*, 6> kCommandAxes = {"vx", "vy", "vz", "wx", "wy", "wz"};
/// The events a device can raise, besides motion.
inline const std::array<const char*, 8> kDeviceEvents = {
    "finish", "discard", "pause", "speed_up", "speed_down", "reset_view", "quit", "confirm"};

/// \brief One term of an analogue mapping: `sign` times a named device axis.
struct AxisTerm {
  std::string axis;  ///< gamepad: SDL axis name ("leftx", ...); spacemouse: x y z rx ry rz
  double sign = 1.0;
};

/// \brief Gains and mappings. Every device turns its input into a deflection in [-1, 1] per
/// command component, then scales it by the gain.
struct InputConfig {
  static constexpr int kFormatVersion = 1;
  /// The frame the six components are read in (probe_controls.hpp).
  ControlFrame frame = ControlFrame::kProbe;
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

  /// The built-in defaults of `frame` (docs/formats.md lists them). The probe frame's keys:
  /// Up/Down advance/retract, Left/Right and PageUp/PageDown slide, W/S and A/D pivot about the
  /// tip, Q/E roll; the world frame's: Right/Left x, Up/Down y, PageUp/PageDown z, W/S, D/A, Q/E
  /// turn about x, y, z.
  static InputConfig defaults(ControlFrame frame = ControlFrame::kProbe);
};

/// \brief The keyboard part of a config as key codes: which held keys give which deflection. The
/// live window's keyboard and the headless person-model expert press keys through this one
/// mapping. Needs no window (SDL's key-name table only).
class KeyboardMapping {
 public:
  explicit KeyboardMapping(const InputConfig& config);
  /// Per component +1 when its + key is held, -1 for its - key, 0 for both or neither.
  /// `held(scancode)` says whether the key with that SDL scancode is down.
  template <class Held>
  Deflection deflection(Held&& held) const {
    Deflection d{};
    for (std::size_t i = 0; i < d.size(); ++i)
      d[i] = (held(keys_[i][0]) ? 1.0 : 0.0) - (held(keys_[i][1]) ? 1.0 : 0.0);
    return d;
  }
  /// The SDL scancode of component `component`'s key for `sign` (+1 or -1); 0 (SDL's "unknown")
  /// when the config gives none.
  int key(int component, int sign) const { return keys_[component][sign > 0 ? 0 : 1]; }
  /// The SDL scancode of `event`'s key (kDeviceEvents), 0 when it has none.
  int event_key(const std::string& event) const;

 private:
  std::array<std::array<int, 2>, 6> keys_{};
  std::map<std::string, int> event_keys_;
};

/// Reads `file` over the defaults of its `frame` field (`frame` when the file has none): every
/// section and field is optional; unknown fields, unknown key / axis / button names, component
/// names of the other frame, non-positive gains and out-of-range dead zones throw InputError
/// naming file and field.
InputConfig read_input_config(const std::string& file, ControlFrame frame = ControlFrame::kProbe);

}  // namespace sensei::app::live
