#include "sensei/app/live/live_devices.hpp"

#include <SDL.h>
#include <spnav.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <functional>
#include <vector>

#include "live_sources.hpp"
#include "sensei/engine/error.hpp"
#include "sensei/engine/name_list.hpp"

namespace sensei::app::live {
namespace detail {

namespace {

using engine::InputError;

double dead(double v, double zone) {
  v = std::clamp(v, -1.0, 1.0);
  if (std::abs(v) <= zone) return 0.0;
  return (v > 0 ? 1 : -1) * (std::abs(v) - zone) / (1 - zone);
}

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
  Deflection deflection() override {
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
  Deflection deflection() override {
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

}  // namespace

Deflection KeyboardSource::deflection() {
  const Deflection d = mapping_.deflection([&](int scancode) {
    return scancode != SDL_SCANCODE_UNKNOWN &&
           (std::find(held_.begin(), held_.end(), scancode) != held_.end() ||
            std::find(tapped_.begin(), tapped_.end(), scancode) != tapped_.end());
  });
  tapped_.clear();
  return d;
}

void KeyboardSource::on_event(const WindowEvent& e, std::vector<std::string>& /*raised*/) {
  if (e.kind == WindowEvent::kFocusLost) {
    held_.clear();
  } else if (e.kind == WindowEvent::kKey) {
    if (std::find(held_.begin(), held_.end(), e.scancode) == held_.end())
      held_.push_back(e.scancode);
    if (std::find(tapped_.begin(), tapped_.end(), e.scancode) == tapped_.end())
      tapped_.push_back(e.scancode);
  } else if (e.kind == WindowEvent::kKeyUp) {
    held_.erase(std::remove(held_.begin(), held_.end(), e.scancode), held_.end());
  }
}

std::unique_ptr<Source> make_gamepad_source(const InputConfig& config) {
  return std::make_unique<GamepadSource>(config);
}

std::unique_ptr<Source> make_spacemouse_source(const InputConfig& config) {
  return std::make_unique<SpacemouseSource>(config);
}

}  // namespace detail

namespace {

// \brief A live device's entry: what commands list and how its source is opened.
struct LiveDeviceEntry {
  LiveDeviceInfo info;
  std::function<std::unique_ptr<detail::Source>(const InputConfig&)> open;
};

// The live devices in the order commands list them (the first is the default).
const std::vector<LiveDeviceEntry>& entries() {
  static const std::vector<LiveDeviceEntry> table = {
      {{"keyboard", "the keyboard, in the live window (the default)"},
       [](const InputConfig& c) { return std::make_unique<detail::KeyboardSource>(c); }},
      {{"gamepad", "a game controller (SDL2), in the live window"},
       [](const InputConfig& c) { return detail::make_gamepad_source(c); }},
      {{"spacemouse", "a 3D mouse (libspnav, through spacenavd), in the live window"},
       [](const InputConfig& c) { return detail::make_spacemouse_source(c); }},
  };
  return table;
}

const LiveDeviceEntry* find_entry(const std::string& spec) {
  for (const LiveDeviceEntry& e : entries())
    if (e.info.name == spec) return &e;
  return nullptr;
}

}  // namespace

std::vector<LiveDeviceInfo> live_devices() {
  std::vector<LiveDeviceInfo> out;
  for (const LiveDeviceEntry& e : entries()) out.push_back(e.info);
  return out;
}

std::string live_device_names(const std::string& last_separator) {
  std::vector<std::string> names;
  for (const LiveDeviceEntry& e : entries()) names.push_back(e.info.name);
  return engine::join_names(names, last_separator);
}

bool is_live_device(const std::string& spec) {
  return find_entry(spec) != nullptr;
}

std::unique_ptr<LiveDevice> open_live_device(const std::string& spec, const engine::Scene& scene,
                                             const engine::DemonstrationTask& task,
                                             const LiveOptions& options) {
  const LiveDeviceEntry* entry = find_entry(spec);
  if (entry == nullptr) {
    throw engine::InputError(
        "--input", "",
        "\"" + spec + "\" is not a live device (live devices: " + live_device_names(", ") + ")");
  }
  std::unique_ptr<detail::Source> source = entry->open(options.config);
  return detail::make_live_device(spec, std::move(source), scene, task, options);
}

}  // namespace sensei::app::live
