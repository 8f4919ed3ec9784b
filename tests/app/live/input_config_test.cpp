#include <gtest/gtest.h>

#include <fstream>

#include "sensei/app/live/input_config.hpp"
#include "sensei/engine/error.hpp"

namespace sensei::app::live {
namespace {

std::string write(const std::string& name, const std::string& text) {
  const std::string file = ::testing::TempDir() + "/" + name;
  std::ofstream(file) << text;
  return file;
}

TEST(InputConfig, FieldsOverrideTheDefaults) {
  const std::string file = write("config.json", R"({"format": "sensei-input-config", "version": 1,
      "frame": "world", "gains": {"linear": 0.02},
      "keyboard": {"axes": {"vx": ["D", "A"], "wz": ["", ""]}, "events": {"finish": "F"}},
      "gamepad": {"index": 1, "deadzone": 0.3, "axes": {"vz": "-righty"},
                  "buttons": {"pause": "x"}},
      "spacemouse": {"full_scale": 500, "axes": {"vy": ["y", "-z"]}, "buttons": {"quit": 3}}})");
  const InputConfig c = read_input_config(file);
  const InputConfig d = InputConfig::defaults(ControlFrame::kWorld);
  EXPECT_EQ(c.frame, ControlFrame::kWorld);
  EXPECT_EQ(c.linear_gain, 0.02);
  EXPECT_EQ(c.angular_gain, d.angular_gain);
  EXPECT_EQ(c.keys[0][0], "D");
  EXPECT_EQ(c.keys[0][1], "A");
  EXPECT_EQ(c.keys[1], d.keys[1]);  // untouched
  EXPECT_EQ(c.keys[5][0], "");
  EXPECT_EQ(c.event_keys.at("finish"), "F");
  EXPECT_EQ(c.event_keys.at("pause"), "Space");
  EXPECT_EQ(c.gamepad_index, 1);
  EXPECT_EQ(c.gamepad_deadzone, 0.3);
  ASSERT_EQ(c.gamepad_axes[2].size(), 1u);
  EXPECT_EQ(c.gamepad_axes[2][0].axis, "righty");
  EXPECT_EQ(c.gamepad_axes[2][0].sign, -1.0);
  EXPECT_EQ(c.gamepad_buttons.at("pause"), "x");
  EXPECT_EQ(c.spacemouse_full_scale, 500);
  ASSERT_EQ(c.spacemouse_axes[1].size(), 2u);
  EXPECT_EQ(c.spacemouse_axes[1][1].axis, "z");
  EXPECT_EQ(c.spacemouse_buttons.at("quit"), 3);
}

TEST(InputConfig, TheProbeFrameIsTheDefaultAndNamesItsOwnComponents) {
  const InputConfig d = InputConfig::defaults();
  EXPECT_EQ(d.frame, ControlFrame::kProbe);
  EXPECT_EQ(d.keys[2][0], "Up");  // advance
  EXPECT_EQ(d.keys[2][1], "Down");
  EXPECT_EQ(d.event_keys.at("confirm"), "Y");
  const std::string file = write("probe.json", R"({"format": "sensei-input-config", "version": 1,
      "keyboard": {"axes": {"advance": ["W", "S"], "pivot_x": ["I", "K"]}}})");
  const InputConfig c = read_input_config(file);
  EXPECT_EQ(c.keys[2][0], "W");
  EXPECT_EQ(c.keys[3][1], "K");
  // A file without `frame` takes the frame it is read for.
  const InputConfig w =
      read_input_config(write("plain.json", R"({"format": "sensei-input-config", "version": 1})"),
                        ControlFrame::kWorld);
  EXPECT_EQ(w.frame, ControlFrame::kWorld);
  EXPECT_EQ(w.keys[1][0], "Up");
  // The mapping gives +-1 per held key, without a window.
  const KeyboardMapping mapping(d);
  const int up = mapping.key(2, +1), left = mapping.key(0, -1);
  EXPECT_NE(up, 0);
  const Deflection held = mapping.deflection([&](int k) { return k == up || k == left; });
  EXPECT_EQ(held, (Deflection{-1, 0, 1, 0, 0, 0}));
}

TEST(InputConfig, BadConfigsAreClearErrorsNamingFileAndField) {
  const std::string head = R"({"format": "sensei-input-config", "version": 1, "frame": "world", )";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {R"({"format": "sensei-input-script", "version": 1})",
       "format: expected \"sensei-input-config\""},
      {R"({"format": "sensei-input-config", "version": 2})", "version: expected 1"},
      {head + R"("gains": {"linear": -1}})", "gains.linear: expected a positive number"},
      {head + R"("gains": {"lineer": 1}})", "lineer"},
      {head + R"("keyboard": {"axes": {"vx": ["Rihgt", "Left"]}}})",
       "keyboard.axes.vx[0]: unknown key name \"Rihgt\""},
      {head + R"("keyboard": {"axes": {"vq": ["Right", "Left"]}}})",
       "keyboard.axes.vq: unknown command component"},
      {head + R"("keyboard": {"axes": {"vx": ["Right"]}}})", "keyboard.axes.vx: expected"},
      {head + R"("keyboard": {"events": {"explode": "X"}}})",
       "keyboard.events.explode: unknown event"},
      {head + R"("gamepad": {"axes": {"vx": "leftz"}}})",
       "gamepad.axes.vx: unknown axis \"leftz\""},
      {head + R"("gamepad": {"buttons": {"finish": "zz"}}})",
       "gamepad.buttons.finish: unknown game controller button"},
      {head + R"("gamepad": {"deadzone": 1.5}})", "gamepad.deadzone: expected a number in"},
      {head + R"("gamepad": {"index": -3}})", "gamepad.index: expected -1"},
      {head + R"("spacemouse": {"axes": {"wx": ["rw"]}}})",
       "spacemouse.axes.wx[0]: unknown axis \"rw\""},
      {head + R"("spacemouse": {"buttons": {"finish": 99}}})",
       "spacemouse.buttons.finish: expected a button number"},
      {R"({"format": "sensei-input-config", "version": 1,)", "config"},  // syntax error
      {R"({"format": "sensei-input-config", "version": 1, "frame": "tool"})",
       "frame: expected \"probe\" or \"world\""},
      {R"({"format": "sensei-input-config", "version": 1, "keyboard": {"axes": {"vx": ["D", "A"]}}})",
       "keyboard.axes.vx: unknown command component \"vx\" of the probe frame"},
  };
  for (const auto& [text, expected] : cases) {
    const std::string file = write("config-bad.json", text);
    try {
      read_input_config(file);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const engine::InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(expected), std::string::npos) << what;
      EXPECT_EQ(what.rfind(file, 0), 0u) << what;  // names the file first
      EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    }
  }
  EXPECT_THROW(read_input_config(::testing::TempDir() + "/no-such-config.json"),
               engine::InputError);
}

}  // namespace
}  // namespace sensei::app::live
