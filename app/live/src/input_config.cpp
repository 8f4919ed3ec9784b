#include "sensei/app/live/input_config.hpp"

#include <SDL.h>

#include <algorithm>

#include "sensei/engine/error.hpp"
#include "sensei/engine/json_reader.hpp"

namespace sensei::app::live {
namespace {

using engine::JsonReader;

const std::array<const char*, 6> kSpacemouseAxes = {"x", "y", "z", "rx", "ry", "rz"};

std::vector<AxisTerm> terms(std::initializer_list<const char*> names) {
  std::vector<AxisTerm> out;
  for (const char* n : names) {
    const std::string s = n;
    out.push_back(s[0] == '-' ? AxisTerm{s.substr(1), -1.0} : AxisTerm{s, 1.0});
  }
  return out;
}

int component_index(const JsonReader& field, const std::string& name, ControlFrame frame) {
  const auto& names = frame == ControlFrame::kProbe ? kProbeAxes : kCommandAxes;
  for (std::size_t i = 0; i < names.size(); ++i)
    if (name == names[i]) return static_cast<int>(i);
  field.fail("unknown command component \"" + name + "\" of the " + control_frame_name(frame) +
             " frame (expected " +
             (frame == ControlFrame::kProbe ? "slide_x, slide_y, advance, pivot_x, pivot_y or roll"
                                            : "vx, vy, vz, wx, wy or wz") +
             ")");
}

bool is_event(const std::string& name) {
  return std::find_if(kDeviceEvents.begin(), kDeviceEvents.end(),
                      [&](const char* e) { return name == e; }) != kDeviceEvents.end();
}

std::string key_name(const JsonReader& r) {
  const std::string name = r.string(false);
  if (!name.empty() && SDL_GetScancodeFromName(name.c_str()) == SDL_SCANCODE_UNKNOWN) {
    r.fail("unknown key name \"" + name + "\" (SDL key names, e.g. \"Right\", \"PageUp\", \"W\")");
  }
  return name;
}

// "axis", "-axis" or a list of them; `valid` checks an axis name.
template <class Valid>
std::vector<AxisTerm> axis_terms(const JsonReader& r, Valid valid, const std::string& expected) {
  std::vector<JsonReader> items;
  if (r.json().is_array()) {
    items = r.array();
  } else {
    items.push_back(r);
  }
  std::vector<AxisTerm> out;
  for (const auto& item : items) {
    const std::string s = item.string();
    AxisTerm t = s[0] == '-' ? AxisTerm{s.substr(1), -1.0} : AxisTerm{s, 1.0};
    if (!valid(t.axis)) item.fail("unknown axis \"" + t.axis + "\" (expected " + expected + ")");
    out.push_back(t);
  }
  return out;
}

void check_event(const JsonReader& r, const std::string& name) {
  if (!is_event(name)) {
    r.fail(
        "unknown event \"" + name +
        "\" (expected finish, discard, pause, speed_up, speed_down, reset_view, quit or confirm)");
  }
}

}  // namespace

InputConfig InputConfig::defaults(ControlFrame frame) {
  InputConfig c;
  c.frame = frame;
  if (frame == ControlFrame::kWorld) {
    c.keys = {{{"Right", "Left"},
               {"Up", "Down"},
               {"PageUp", "PageDown"},
               {"W", "S"},
               {"D", "A"},
               {"Q", "E"}}};
    c.gamepad_axes = {
        terms({"leftx"}),   terms({"-lefty"}), terms({"righttrigger", "-lefttrigger"}),
        terms({"-righty"}), terms({}),         terms({"rightx"})};
    c.spacemouse_axes = {terms({"x"}),  terms({"-z"}),  terms({"y"}),
                         terms({"rx"}), terms({"-rz"}), terms({"ry"})};
  } else {
    // slide_x, slide_y, advance, pivot_x, pivot_y, roll
    c.keys = {{{"Right", "Left"},
               {"PageUp", "PageDown"},
               {"Up", "Down"},
               {"W", "S"},
               {"D", "A"},
               {"Q", "E"}}};
    c.gamepad_axes = {terms({"leftx"}),  terms({"righttrigger", "-lefttrigger"}),
                      terms({"-lefty"}), terms({"-righty"}),
                      terms({"rightx"}), terms({})};
    c.spacemouse_axes = {terms({"x"}),  terms({"y"}),  terms({"-z"}),
                         terms({"rx"}), terms({"ry"}), terms({"rz"})};
  }
  c.event_keys = {{"finish", "Return"}, {"discard", "Backspace"}, {"pause", "Space"},
                  {"speed_up", "="},    {"speed_down", "-"},      {"reset_view", "Home"},
                  {"quit", "Escape"},   {"confirm", "Y"}};
  c.gamepad_buttons = {{"finish", "a"},
                       {"discard", "b"},
                       {"pause", "start"},
                       {"speed_up", "rightshoulder"},
                       {"speed_down", "leftshoulder"},
                       {"reset_view", "back"},
                       {"quit", "guide"},
                       {"confirm", "y"}};
  c.spacemouse_buttons = {{"finish", 0}, {"discard", 1}};
  return c;
}

KeyboardMapping::KeyboardMapping(const InputConfig& config) {
  for (std::size_t i = 0; i < keys_.size(); ++i) {
    for (int j = 0; j < 2; ++j) {
      keys_[i][j] = config.keys[i][j].empty() ? SDL_SCANCODE_UNKNOWN
                                              : SDL_GetScancodeFromName(config.keys[i][j].c_str());
    }
  }
  for (const auto& [event, key] : config.event_keys)
    event_keys_[event] = key.empty() ? SDL_SCANCODE_UNKNOWN : SDL_GetScancodeFromName(key.c_str());
}

int KeyboardMapping::event_key(const std::string& event) const {
  const auto it = event_keys_.find(event);
  return it == event_keys_.end() ? SDL_SCANCODE_UNKNOWN : it->second;
}

InputConfig read_input_config(const std::string& file, ControlFrame frame) {
  const nlohmann::json document = JsonReader::parse_file(file);
  const JsonReader root(document, file);
  root.check_keys(
      {"format", "version", "description", "frame", "gains", "keyboard", "gamepad", "spacemouse"});
  root.expect_format("sensei-input-config", InputConfig::kFormatVersion);
  if (auto f = root.maybe("frame")) {
    if (!parse_control_frame(f->string(), frame)) f->fail("expected \"probe\" or \"world\"");
  }
  InputConfig c = InputConfig::defaults(frame);
  if (auto g = root.maybe("gains")) {
    g->check_keys({"linear", "angular"});
    if (auto v = g->maybe("linear")) c.linear_gain = v->positive_number();
    if (auto v = g->maybe("angular")) c.angular_gain = v->positive_number();
  }
  if (auto k = root.maybe("keyboard")) {
    k->check_keys({"axes", "events"});
    if (auto axes = k->maybe("axes")) {
      for (const auto& [name, value] : axes->json().items()) {
        const JsonReader field = axes->at(name);
        const int i = component_index(field, name, frame);
        const auto pair = field.array(2);
        if (pair.size() != 2) field.fail("expected [key for +, key for -]");
        c.keys[i] = {key_name(pair[0]), key_name(pair[1])};
      }
    }
    if (auto events = k->maybe("events")) {
      for (const auto& [name, value] : events->json().items()) {
        const JsonReader field = events->at(name);
        check_event(field, name);
        c.event_keys[name] = key_name(field);
      }
    }
  }
  if (auto g = root.maybe("gamepad")) {
    g->check_keys({"index", "deadzone", "axes", "buttons"});
    if (auto v = g->maybe("index")) {
      const long index = v->integer();
      if (index < -1 || index > 63) v->fail("expected -1 (the first) or 0..63");
      c.gamepad_index = static_cast<int>(index);
    }
    if (auto v = g->maybe("deadzone")) c.gamepad_deadzone = v->number_in(0.0, 0.9);
    if (auto axes = g->maybe("axes")) {
      for (const auto& [name, value] : axes->json().items()) {
        const JsonReader field = axes->at(name);
        c.gamepad_axes[component_index(field, name, frame)] = axis_terms(
            field,
            [](const std::string& a) {
              return SDL_GameControllerGetAxisFromString(a.c_str()) != SDL_CONTROLLER_AXIS_INVALID;
            },
            "leftx, lefty, rightx, righty, lefttrigger or righttrigger, optionally with a - sign");
      }
    }
    if (auto buttons = g->maybe("buttons")) {
      for (const auto& [name, value] : buttons->json().items()) {
        const JsonReader field = buttons->at(name);
        check_event(field, name);
        const std::string button = field.string();
        if (SDL_GameControllerGetButtonFromString(button.c_str()) ==
            SDL_CONTROLLER_BUTTON_INVALID) {
          field.fail("unknown game controller button \"" + button +
                     "\" (SDL names: a, b, x, y, back, guide, start, leftshoulder, ...)");
        }
        c.gamepad_buttons[name] = button;
      }
    }
  }
  if (auto s = root.maybe("spacemouse")) {
    s->check_keys({"full_scale", "deadzone", "axes", "buttons"});
    if (auto v = s->maybe("full_scale")) c.spacemouse_full_scale = v->positive_number();
    if (auto v = s->maybe("deadzone")) c.spacemouse_deadzone = v->number_in(0.0, 0.9);
    if (auto axes = s->maybe("axes")) {
      for (const auto& [name, value] : axes->json().items()) {
        const JsonReader field = axes->at(name);
        c.spacemouse_axes[component_index(field, name, frame)] = axis_terms(
            field,
            [](const std::string& a) {
              return std::find_if(kSpacemouseAxes.begin(), kSpacemouseAxes.end(),
                                  [&](const char* n) { return a == n; }) != kSpacemouseAxes.end();
            },
            "x, y, z, rx, ry or rz, optionally with a - sign");
      }
    }
    if (auto buttons = s->maybe("buttons")) {
      for (const auto& [name, value] : buttons->json().items()) {
        const JsonReader field = buttons->at(name);
        check_event(field, name);
        const long b = field.integer();
        if (b < 0 || b > 63) field.fail("expected a button number 0..63");
        c.spacemouse_buttons[name] = static_cast<int>(b);
      }
    }
  }
  return c;
}

}  // namespace sensei::app::live
