#pragma once
/// \file
/// \brief The live window (SDL2): shows frames of the offscreen renderer (the engine stays
/// screen-free) with a HUD of the task's target and funnel, per-object deformation bars, elapsed
/// time and key help; orbit with the mouse. Also the frame rendering shared by the live recording,
/// `sensei replay --view` and `sensei replay --video`.

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "sensei/app/capture/recording.hpp"
#include "sensei/engine/renderer.hpp"
#include "sensei/engine/scene.hpp"
#include "sensei/engine/scene_view.hpp"
#include "sensei/engine/task.hpp"
#include "sensei/engine/tet_mesh.hpp"

namespace sensei::app::live {
using capture::Demonstration;
using capture::ReplayResult;

/// \brief What a frame shows of one simulation state (copied, so it can be kept and re-drawn).
struct SimSnapshot {
  int step = 0;                                     ///< steps done
  double time = 0.0;                                ///< simulated s
  engine::Pose probe;                               ///< probe pose
  std::vector<std::vector<Eigen::Vector3d>> nodes;  ///< per object, current node positions (m)
  std::vector<double> volumes;                      ///< per object, deformation volume (m^3)
  /// Copies the state of `simulation`.
  static SimSnapshot of(const engine::SoftBodySimulation& simulation);
};

/// \brief How a frame combines the overview (the camera given) with the action view
/// (engine::action_view: following the tip towards the target, cut away through the probe's
/// axis, surfaces coloured by displacement, the tip's trail).
enum class FrameLayout {
  kOverview,                 ///< the overview alone
  kOverviewWithActionInset,  ///< the overview, the action view inset bottom right (a third as wide)
  kActionWithOverviewInset,  ///< the action view, the overview inset bottom right
};

/// \brief Renders frames of a task: deformed objects, obstacles, the probe, the target marker and
/// the funnel's collision planes, with a HUD (given text lines; bars of deformation volume per
/// object, full scale the largest seen so far).
class TaskFrameRenderer {
 public:
  /// `simulation` gives the rest meshes (copied). Throws RenderError when OSMesa is missing.
  TaskFrameRenderer(const engine::Scene& scene, const engine::DemonstrationTask& task,
                    const engine::SoftBodySimulation& simulation, cv::Size size);
  /// 8-bit BGR frame of `size`, laid out as `layout` says. The tip's trail is the tips of the
  /// states rendered so far, up to `state`'s step (a state of an earlier step shortens it). The
  /// target is drawn over everything (a ring and its distance from the tip) so that material
  /// never hides it; collision planes are drawn as translucent squares sized to the task with
  /// their outlines. The bars show each object's deformation volume (full scale the largest seen).
  cv::Mat render(const SimSnapshot& state, const engine::Camera& camera,
                 const std::vector<std::string>& hud_lines,
                 FrameLayout layout = FrameLayout::kOverview);
  /// The same with the HUD bars given (e.g. the features being recorded).
  cv::Mat render(const SimSnapshot& state, const engine::Camera& camera,
                 const std::vector<std::string>& hud_lines, const std::vector<engine::HudBar>& bars,
                 FrameLayout layout);
  /// Distance (m) from the probe tip at `pose` to the target (x, y only for planar scenes).
  double distance_to_target(const engine::Pose& pose) const;
  cv::Size size() const { return size_; }

 private:
  const engine::Scene& scene_;
  const engine::DemonstrationTask& task_;
  // The meshes of `state` as `camera` sees them (the action view's when `action`).
  cv::Mat draw(const SimSnapshot& state, const engine::Camera& camera, engine::OffscreenRenderer& r,
               const Eigen::Vector4f& cut, bool action);
  // The target ring and distance, and the planes' outlines, drawn over `frame`.
  void draw_overlay(cv::Mat& frame, const SimSnapshot& state, const engine::Camera& camera,
                    bool action) const;
  double plane_half_size() const;
  engine::CollisionPlane plane_square(const engine::CollisionPlane& plane) const;
  std::vector<engine::TetMesh> rest_;
  cv::Size size_;
  engine::OffscreenRenderer renderer_;
  std::unique_ptr<engine::OffscreenRenderer> inset_renderer_;
  std::vector<std::pair<int, Eigen::Vector3d>> trail_;  ///< (step, tip) of the states rendered
  double full_scale_ = 0.0;
};

/// \brief A key press or release, controller button press, lost focus or window close seen by
/// the live window.
struct WindowEvent {
  enum Kind { kKey, kKeyUp, kControllerButton, kFocusLost, kQuit } kind = kKey;
  int code = 0;      ///< SDL_Keycode for kKey / kKeyUp, SDL_GameControllerButton for buttons
  int scancode = 0;  ///< SDL_Scancode for kKey / kKeyUp
  std::uint32_t timestamp_ms = 0;  ///< when SDL saw it (SDL_GetTicks, ms)
};

/// Milliseconds on the clock of WindowEvent::timestamp_ms (SDL_GetTicks).
std::uint32_t window_clock_ms();

/// \brief An SDL2 window showing rendered frames; left-drag orbits the camera, the wheel zooms.
class LiveWindow {
 public:
  /// Opens the window (`device` names what needs it in errors). Throws InputError (flag
  /// `--input` / `--view`) naming SDL's message and what to check when there is no display.
  LiveWindow(const std::string& title, cv::Size size, const engine::Camera& camera,
             const std::string& device);
  ~LiveWindow();
  LiveWindow(const LiveWindow&) = delete;
  LiveWindow& operator=(const LiveWindow&) = delete;

  /// Handles pending window events (camera orbit/zoom, close); returns key and button presses.
  std::vector<WindowEvent> pump();
  /// True while the key with SDL scancode `scancode` is held.
  bool key_held(int scancode) const;
  /// Shows an 8-bit BGR frame (scaled to the window).
  void show(const cv::Mat& frame);
  const engine::Camera& camera() const { return camera_; }
  void reset_camera() { camera_ = preset_; }
  /// Where in the window (x in [0, 1]) the left button was last clicked without dragging, or
  /// -1; cleared by reading.
  double take_click();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  engine::Camera camera_, preset_;
};

/// Options of `sensei replay --view` and `--video`.
struct ReplayViewOptions {
  std::string camera;  ///< preset or free camera; "" for the scene's default
  cv::Size size{960, 720};
};

/// Plays `demo` in the live window: Space pause, . and , (or Right/Left) one frame forward/back,
/// PageUp/PageDown 1 s, Home/End, click the timeline to scrub, = and - speed, R reset view, Esc or
/// Q quit. Returns the number of distinct frames shown. Throws InputError when there is no display.
int view_replay(const engine::Scene& scene, const Demonstration& demo,
                const ReplayViewOptions& options);

/// Renders `demo`'s replay at 30 frames per simulated second into `video` (MP4, via a temporary
/// file: never half-written) while checking it; returns the replay result and sets `frames`.
ReplayResult replay_to_video(const engine::Scene& scene, const Demonstration& demo,
                             const std::string& video, const ReplayViewOptions& options,
                             int* frames);

}  // namespace sensei::app::live
