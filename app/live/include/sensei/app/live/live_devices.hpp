#pragma once
/// \file
/// \brief The live input devices: `keyboard` (keys in the live window), `gamepad` (an SDL2 game
/// controller) and `spacemouse` (a 3D mouse through libspnav and spacenavd). Each drives the live
/// window (live_view.hpp) while recording: the simulation runs in real time (times the speed) on
/// the calling thread while frames are rendered on a thread of their own, and the window shows
/// the HUD: the features being recorded per object, the target through the material, the time
/// left, a blocked motion. A take's clock starts at the first motion input; when the take ends
/// the window shows a summary and asks to keep it or record it again.

#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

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
  /// Lines shown first in the HUD (e.g. "question 3 of at most 12: push into ..."); may be empty.
  std::vector<std::string> banner;
  /// The feature the bars show first and the summary calls "recorded": "voxel" (the voxel
  /// model's displaced volume, DeformationCost) or "sim" (the simulation's displaced material).
  /// Both are shown with their numbers.
  std::string features = "voxel";
  /// Objects are labelled "object 1", "object 2", ... instead of by name (bundled scenes' names
  /// reveal their class); the probed pair is marked by colour and "*" as always.
  bool hide_names = false;
};

/// \brief How a live take went: frames shown and simulation speed from the first input to the
/// end (pauses excluded), and the worst delay from an input event to the first frame showing
/// the step it commanded.
struct LiveStats {
  int frames = 0;                  ///< distinct frames shown
  double wall_seconds = 0.0;       ///< from the first input to the end of the take, s
  double simulated_seconds = 0.0;  ///< simulated over the same span, s
  double step_seconds = 0.0;       ///< wall time spent stepping the simulation (busy), s
  double worst_latency = 0.0;      ///< s; 0 when no input reached a frame
  int latency_samples = 0;         ///< inputs whose frame was seen
  double frames_per_second() const { return wall_seconds > 0 ? frames / wall_seconds : 0.0; }
  double real_time_factor() const {
    return wall_seconds > 0 ? simulated_seconds / wall_seconds : 0.0;
  }
  /// "live: F frames/s, simulation R x real time, worst latency L ms".
  std::string line() const;
};

/// \brief A device that drives the live window. Its events: finish, discard (and redo), pause
/// (holds the simulation; the step that raises it is returned at once so the recording is
/// flushed first), speed up / down (wall-clock pacing x2 / /2, 1/8..8), reset view, quit (closes
/// the take as discarded, no redo), confirm (at the summary: keep a take short of the target as
/// an answer). poll() keeps the simulation at real time times the speed.
class LiveDevice : public InputDevice {
 public:
  /// True when the last take ended with the discard event or was redone at its summary: the
  /// caller records the take again.
  virtual bool redo_requested() const = 0;
  /// True when the person quit (during a take, at its summary, or by closing the window).
  virtual bool quit_requested() const = 0;
  /// The last take's figures (printed as LiveStats::line() to stderr when a take ends).
  virtual LiveStats stats() const = 0;
  /// The per-object features the HUD showed last (m^3, scene order): the voxel feature of the
  /// path so far and the simulated feature. At the end of a take they equal the recording's
  /// `voxel_features` and `sim_features` bit for bit.
  virtual const std::vector<double>& shown_voxel_features() const = 0;
  virtual const std::vector<double>& shown_sim_features() const = 0;
};

/// \brief A live input device as commands list it (`--input NAME`).
struct LiveDeviceInfo {
  std::string name;  ///< e.g. "keyboard"
  std::string help;  ///< one line for a command's help
};

/// Every live device, in the order commands list them: keyboard (the default), gamepad,
/// spacemouse. Commands take their `--input` choices and help from this list.
std::vector<LiveDeviceInfo> live_devices();

/// The devices' names joined by ", ", the last two by `last_separator` (e.g. " or ").
std::string live_device_names(const std::string& last_separator = " or ");

/// True for a name of live_devices().
bool is_live_device(const std::string& spec);

/// Opens the device named by `spec` for `task` in `scene` (both must outlive the device), then
/// the live window. Throws InputError naming the device (flag `--input`) and what to check when
/// it is missing: no game controller (SDL), no connection to spacenavd, no display.
std::unique_ptr<LiveDevice> open_live_device(const std::string& spec, const engine::Scene& scene,
                                             const engine::DemonstrationTask& task,
                                             const LiveOptions& options);

}  // namespace sensei::app::live
