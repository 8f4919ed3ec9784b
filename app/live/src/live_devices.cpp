#include "sensei/app/live/live_devices.hpp"

#include <SDL.h>
#include <spnav.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <optional>
#include <thread>

#include "sensei/app/live/live_view.hpp"
#include "sensei/app/wall_clock.hpp"
#include "sensei/engine/error.hpp"
#include "sensei/engine/scene_view.hpp"
#include "sensei/engine/soft_body_simulation.hpp"

namespace sensei::app::live {
using capture::InputCommand;

namespace {

using engine::InputError;
using Deflection = std::array<double, 6>;

double dead(double v, double zone) {
  v = std::clamp(v, -1.0, 1.0);
  if (std::abs(v) <= zone) return 0.0;
  return (v > 0 ? 1 : -1) * (std::abs(v) - zone) / (1 - zone);
}

// What moves the probe; the live device adds the window, the pacing and the keyboard's events.
class Source {
 public:
  virtual ~Source() = default;
  virtual Deflection deflection(const LiveWindow& window) = 0;
  // Device buttons seen in window events, and events the device reports itself.
  virtual void on_event(const WindowEvent& /*e*/, std::vector<std::string>& /*raised*/) {}
  virtual void poll_device(std::vector<std::string>& /*raised*/) {}
  virtual std::string describe() const = 0;
};

class KeyboardSource : public Source {
 public:
  explicit KeyboardSource(const InputConfig& c) {
    for (std::size_t i = 0; i < 6; ++i) {
      for (int j = 0; j < 2; ++j) {
        keys_[i][j] = c.keys[i][j].empty() ? SDL_SCANCODE_UNKNOWN
                                           : SDL_GetScancodeFromName(c.keys[i][j].c_str());
      }
    }
  }
  Deflection deflection(const LiveWindow& window) override {
    Deflection d{};
    for (std::size_t i = 0; i < 6; ++i)
      d[i] =
          (window.key_held(keys_[i][0]) ? 1.0 : 0.0) - (window.key_held(keys_[i][1]) ? 1.0 : 0.0);
    return d;
  }
  std::string describe() const override { return "keyboard"; }

 private:
  std::array<std::array<int, 2>, 6> keys_{};
};

class GamepadSource : public Source {
 public:
  explicit GamepadSource(const InputConfig& c) : config_(c) {
    if (SDL_InitSubSystem(SDL_INIT_GAMECONTROLLER) != 0) {
      throw InputError("--input gamepad", "",
                       std::string("SDL cannot start its game controller support (SDL: ") +
                           SDL_GetError() + "); check that /dev/input is available");
    }
    const int joysticks = SDL_NumJoysticks();
    int index = -1;
    if (c.gamepad_index >= 0) {
      if (c.gamepad_index < joysticks && SDL_IsGameController(c.gamepad_index))
        index = c.gamepad_index;
    } else {
      for (int i = 0; i < joysticks && index < 0; ++i)
        if (SDL_IsGameController(i)) index = i;
    }
    if (index < 0) {
      SDL_QuitSubSystem(SDL_INIT_GAMECONTROLLER);
      const std::string which = c.gamepad_index >= 0
                                    ? "game controller " + std::to_string(c.gamepad_index)
                                    : std::string("game controller");
      throw InputError(
          "--input gamepad", "",
          "SDL finds no " + which + " (it sees " + std::to_string(std::max(joysticks, 0)) +
              " joystick(s)); check that the controller is plugged in or paired, that you may "
              "read /dev/input/event* (group 'input'), and for an unknown model set "
              "SDL_GAMECONTROLLERCONFIG to its mapping");
    }
    controller_ = SDL_GameControllerOpen(index);
    if (controller_ == nullptr) {
      const std::string error = SDL_GetError();
      SDL_QuitSubSystem(SDL_INIT_GAMECONTROLLER);
      throw InputError("--input gamepad", "",
                       "SDL cannot open game controller " + std::to_string(index) +
                           " (SDL: " + error + "); check its permissions under /dev/input");
    }
    const char* name = SDL_GameControllerName(controller_);
    name_ = name ? name : "unnamed controller";
    for (const auto& [event, button] : c.gamepad_buttons)
      buttons_.push_back({SDL_GameControllerGetButtonFromString(button.c_str()), event});
  }
  ~GamepadSource() override {
    SDL_GameControllerClose(controller_);
    SDL_QuitSubSystem(SDL_INIT_GAMECONTROLLER);
  }
  Deflection deflection(const LiveWindow&) override {
    Deflection d{};
    for (std::size_t i = 0; i < 6; ++i) {
      for (const AxisTerm& t : config_.gamepad_axes[i]) {
        const auto axis = SDL_GameControllerGetAxisFromString(t.axis.c_str());
        const double raw = SDL_GameControllerGetAxis(controller_, axis) / 32767.0;
        d[i] += t.sign * dead(raw, config_.gamepad_deadzone);
      }
      d[i] = std::clamp(d[i], -1.0, 1.0);
    }
    return d;
  }
  void on_event(const WindowEvent& e, std::vector<std::string>& raised) override {
    if (e.kind != WindowEvent::kControllerButton) return;
    for (const auto& [button, event] : buttons_)
      if (button == e.code) raised.push_back(event);
  }
  std::string describe() const override { return "gamepad " + name_; }

 private:
  InputConfig config_;
  SDL_GameController* controller_ = nullptr;
  std::string name_;
  std::vector<std::pair<int, std::string>> buttons_;
};

class SpacemouseSource : public Source {
 public:
  explicit SpacemouseSource(const InputConfig& c) : config_(c) {
    errno = 0;
    if (spnav_open() == -1) {
      const std::string why = errno ? std::strerror(errno) : "no connection";
      throw InputError(
          "--input spacemouse", "",
          "cannot connect to spacenavd (libspnav spnav_open: " + why +
              "); check that spacenavd is installed and running ('systemctl status spacenavd', "
              "or start 'spacenavd -v'), that its socket /var/run/spnav.sock exists and that the "
              "3D mouse is plugged in");
    }
  }
  ~SpacemouseSource() override { spnav_close(); }
  void poll_device(std::vector<std::string>& raised) override {
    spnav_event ev;
    while (spnav_poll_event(&ev) != 0) {
      if (ev.type == SPNAV_EVENT_MOTION) {
        raw_ = {static_cast<double>(ev.motion.x),  static_cast<double>(ev.motion.y),
                static_cast<double>(ev.motion.z),  static_cast<double>(ev.motion.rx),
                static_cast<double>(ev.motion.ry), static_cast<double>(ev.motion.rz)};
      } else if (ev.type == SPNAV_EVENT_BUTTON && ev.button.press) {
        for (const auto& [event, button] : config_.spacemouse_buttons)
          if (button == ev.button.bnum) raised.push_back(event);
      }
    }
  }
  Deflection deflection(const LiveWindow&) override {
    static const char* names[6] = {"x", "y", "z", "rx", "ry", "rz"};
    Deflection d{};
    for (std::size_t i = 0; i < 6; ++i) {
      for (const AxisTerm& t : config_.spacemouse_axes[i]) {
        const int a = static_cast<int>(
            std::find_if(names, names + 6, [&](const char* n) { return t.axis == n; }) - names);
        d[i] += t.sign * dead(raw_[a] / config_.spacemouse_full_scale, config_.spacemouse_deadzone);
      }
      d[i] = std::clamp(d[i], -1.0, 1.0);
    }
    return d;
  }
  std::string describe() const override { return "spacemouse"; }

 private:
  InputConfig config_;
  Deflection raw_{};
};

class Live : public LiveDevice {
 public:
  Live(std::string spec, std::unique_ptr<Source> source, const engine::Scene& scene,
       const engine::DemonstrationTask& task, const LiveOptions& options)
      : spec_(std::move(spec)),
        source_(std::move(source)),
        scene_(scene),
        task_(task),
        options_(options),
        window_("sensei record " + task.name + " (" + spec_ + ")", options.size,
                engine::make_camera(
                    scene, options.camera.empty() ? engine::default_camera(scene) : options.camera,
                    "--camera"),
                "--input " + spec_) {
    for (const auto& [event, key] : options.config.event_keys)
      if (!key.empty()) event_keys_.push_back({SDL_GetKeyFromName(key.c_str()), event});
    const auto& k = options.config.keys;
    auto pair = [&](int i) { return k[i][0] + "/" + k[i][1]; };
    auto key = [&](const char* e) {
      auto it = options.config.event_keys.find(e);
      return it == options.config.event_keys.end() ? std::string("-") : it->second;
    };
    help_ = {"keys: x " + pair(0) + "  y " + pair(1) + "  z " + pair(2) + "  turn " + pair(3) +
                 " " + pair(4) + " " + pair(5),
             key("finish") + " finish  " + key("discard") + " redo  " + key("pause") + " pause  " +
                 key("speed_up") + " " + key("speed_down") + " speed",
             key("reset_view") + " reset view  " + key("quit") +
                 " quit  mouse: drag to orbit, wheel to zoom"};
  }

  std::string name() const override { return spec_; }
  bool redo_requested() const override { return redo_; }

  InputCommand poll(double time, double dt) override {
    (void)dt;
    if (time == 0.0) {  // a new take
      anchor_wall_ = Clock::now();
      anchor_sim_ = 0.0;
      paused_ = redo_ = false;
      state_.reset();
    }
    InputCommand c;
    for (;;) {
      handle_events(c);
      if (c.finish || c.discard || c.pause) break;  // a pause returns at once: flushed first
      if (paused_) {
        draw_if_due(time);
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
        continue;
      }
      const double due = (time - anchor_sim_) / speed_, elapsed = seconds_since(anchor_wall_);
      if (elapsed < due) {
        draw_if_due(time);
        std::this_thread::sleep_for(std::chrono::duration<double>(std::min(due - elapsed, 0.005)));
        continue;
      }
      if (elapsed > due + 0.25) reanchor(time);  // fell behind: go on at real time, no rush
      break;
    }
    if (c.pause && !paused_) reanchor(time);  // resumed
    if (c.speed_up || c.speed_down) reanchor(time);
    const Deflection d = source_->deflection(window_);
    const double lin = options_.config.linear_gain, ang = options_.config.angular_gain;
    c.velocity = lin * Eigen::Vector3d(d[0], d[1], d[2]);
    c.angular = ang * Eigen::Vector3d(d[3], d[4], d[5]);
    last_time_ = time;
    return c;
  }

  void after_step(const engine::SoftBodySimulation& sim, const engine::StepReport&) override {
    if (!renderer_) {
      renderer_ = std::make_unique<TaskFrameRenderer>(scene_, task_, sim, options_.size);
    }
    // 30 frames/s; when the simulation falls behind real time, 5 frames/s until it catches up.
    const bool behind = seconds_since(anchor_wall_) > (sim.time() - anchor_sim_) / speed_ + 0.02;
    if (state_ && seconds_since(last_frame_) < (behind ? 0.2 : 1.0 / 30)) return;
    state_ = SimSnapshot::of(sim);
    draw();
  }

 private:
  void reanchor(double time) {
    anchor_wall_ = Clock::now();
    anchor_sim_ = time;
  }

  void handle_events(InputCommand& c) {
    std::vector<std::string> raised;
    for (const WindowEvent& e : window_.pump()) {
      if (e.kind == WindowEvent::kQuit) raised.push_back("quit");
      if (e.kind == WindowEvent::kKey) {
        for (const auto& [key, event] : event_keys_)
          if (key == e.code) raised.push_back(event);
      }
      source_->on_event(e, raised);
    }
    source_->poll_device(raised);
    for (const std::string& event : raised) {
      if (event == "finish") c.finish = true;
      if (event == "discard") c.discard = redo_ = true;
      if (event == "quit") c.discard = true, redo_ = false;
      if (event == "pause") c.pause = true, paused_ = !paused_;
      if (event == "speed_up") c.speed_up = true, speed_ = std::min(8.0, speed_ * 2);
      if (event == "speed_down") c.speed_down = true, speed_ = std::max(0.125, speed_ / 2);
      if (event == "reset_view") c.reset_view = true, window_.reset_camera();
    }
    if (!raised.empty()) last_frame_ = {};  // redraw with the new state soon
  }

  void draw_if_due(double) {
    if (state_ && seconds_since(last_frame_) >= 1.0 / 30) draw();
  }

  void draw() {
    char line[200];
    const double distance = renderer_->distance_to_target(state_->probe);
    std::snprintf(line, sizeof line, "t = %.2f s  step %d  speed %gx%s", state_->time, state_->step,
                  speed_, paused_ ? "  PAUSED" : "");
    char target[200];
    std::snprintf(target, sizeof target, "tip to target %.1f mm (reach within %.1f mm)",
                  1000 * distance, 1000 * task_.tolerance);
    std::vector<std::string> lines = {"task " + task_.name + "  (" + source_->describe() +
                                          ")  bars: deformation, * = probed pair",
                                      line, target};
    lines.insert(lines.end(), help_.begin(), help_.end());
    window_.show(
        renderer_->render(*state_, window_.camera(), lines, FrameLayout::kOverviewWithActionInset));
    last_frame_ = Clock::now();
  }

  std::string spec_;
  std::unique_ptr<Source> source_;
  const engine::Scene& scene_;
  const engine::DemonstrationTask& task_;
  LiveOptions options_;
  LiveWindow window_;
  std::unique_ptr<TaskFrameRenderer> renderer_;
  std::optional<SimSnapshot> state_;
  std::vector<std::pair<int, std::string>> event_keys_;
  std::vector<std::string> help_;
  Clock::time_point anchor_wall_ = Clock::now(), last_frame_{};
  double anchor_sim_ = 0.0, speed_ = 1.0, last_time_ = 0.0;
  bool paused_ = false, redo_ = false;
};

}  // namespace

bool is_live_device(const std::string& spec) {
  return spec == "keyboard" || spec == "gamepad" || spec == "spacemouse";
}

std::unique_ptr<LiveDevice> open_live_device(const std::string& spec, const engine::Scene& scene,
                                             const engine::DemonstrationTask& task,
                                             const LiveOptions& options) {
  std::unique_ptr<Source> source;
  if (spec == "keyboard") {
    source = std::make_unique<KeyboardSource>(options.config);
  } else if (spec == "gamepad") {
    source = std::make_unique<GamepadSource>(options.config);
  } else if (spec == "spacemouse") {
    source = std::make_unique<SpacemouseSource>(options.config);
  } else {
    throw InputError("--input", "", "\"" + spec + "\" is not a live device");
  }
  return std::make_unique<Live>(spec, std::move(source), scene, task, options);
}

}  // namespace sensei::app::live
