#pragma once
// Private to the live library: where a live device's deflections come from (keyboard, game
// controller, 3D mouse), and the live take that turns them into commands.

#include <memory>
#include <string>
#include <vector>

#include "sensei/app/live/live_devices.hpp"
#include "sensei/app/live/live_view.hpp"
#include "sensei/app/live/probe_controls.hpp"

namespace sensei::app::live::detail {

// What moves the probe; the live take adds the window, the pacing and the keyboard's events.
class Source {
 public:
  virtual ~Source() = default;
  // The deflections for the next step. Called once per step.
  virtual Deflection deflection() = 0;
  // Window events (keys, buttons) as they arrive; device buttons raise events into `raised`.
  virtual void on_event(const WindowEvent& /*e*/, std::vector<std::string>& /*raised*/) {}
  // Events the device reports itself (not through the window).
  virtual void poll_device(std::vector<std::string>& /*raised*/) {}
  virtual std::string describe() const = 0;
  // True when motion input arrives as window events (the keyboard), false when the device is
  // read directly (deflection() then tells whether it is moved).
  virtual bool motion_from_events() const { return false; }
};

// The keyboard: held keys from the window's key events. A key pressed and released between two
// steps still counts as held for one step, so a short tap always moves the probe.
class KeyboardSource : public Source {
 public:
  explicit KeyboardSource(const InputConfig& config) : mapping_(config) {}
  Deflection deflection() override;
  void on_event(const WindowEvent& e, std::vector<std::string>& raised) override;
  std::string describe() const override { return "keyboard"; }
  bool motion_from_events() const override { return true; }

 private:
  KeyboardMapping mapping_;
  std::vector<int> held_, tapped_;
};

std::unique_ptr<Source> make_gamepad_source(const InputConfig& config);
std::unique_ptr<Source> make_spacemouse_source(const InputConfig& config);

// The live take: window, pacing, frames on a worker thread, HUD, summary.
std::unique_ptr<LiveDevice> make_live_device(std::string spec, std::unique_ptr<Source> source,
                                             const engine::Scene& scene,
                                             const engine::DemonstrationTask& task,
                                             const LiveOptions& options);

}  // namespace sensei::app::live::detail
