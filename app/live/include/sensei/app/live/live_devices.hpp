#pragma once
/// \file
/// \brief The live input devices: `keyboard` (keys held in the live window), `gamepad` (an SDL2
/// game controller) and `spacemouse` (a 3D mouse through libspnav and spacenavd). Each drives the
/// live window (live_view.hpp) while recording: the simulation runs in real time (times the
/// speed), and the window shows it with the HUD.

#include <memory>
#include <opencv2/core.hpp>
#include <string>

#include "sensei/app/capture/input_device.hpp"
#include "sensei/app/live/input_config.hpp"
#include "sensei/engine/scene.hpp"
#include "sensei/engine/task.hpp"

namespace sensei::app::live {
using capture::InputDevice;

/// \brief Options of the live window and its devices.
struct LiveOptions {
  InputConfig config = InputConfig::defaults();
  std::string camera;  ///< preset or free camera; "" for the scene's default
  cv::Size size{960, 720};
};

/// \brief A device that drives the live window. Its events: finish, discard (and redo), pause
/// (holds the simulation; the step that raises it is returned at once so the recording is
/// flushed first), speed up / down (wall-clock pacing x2 / /2, 1/8..8), reset view, quit (closes
/// the take as discarded, no redo). poll() keeps the simulation at real time times the speed.
class LiveDevice : public InputDevice {
 public:
  /// True when the last take ended with the discard event (not quit or window close): the
  /// caller records the take again.
  virtual bool redo_requested() const = 0;
};

/// True for "keyboard", "gamepad" and "spacemouse".
bool is_live_device(const std::string& spec);

/// Opens the device named by `spec` for `task` in `scene` (both must outlive the device), then
/// the live window. Throws InputError naming the device (flag `--input`) and what to check when
/// it is missing: no game controller (SDL), no connection to spacenavd, no display.
std::unique_ptr<LiveDevice> open_live_device(const std::string& spec, const engine::Scene& scene,
                                             const engine::DemonstrationTask& task,
                                             const LiveOptions& options);

}  // namespace sensei::app::live
