// The live window for real: an Xvfb display per test suite, xdotool holding keys in the window
// while `sensei record --input keyboard` runs, then the recording read back and replay-checked.
// Also the clear errors of missing devices and displays, and replay --video / --view.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>

#include <SDL.h>

#include "sensei/app/capture/recording.hpp"
#include "sensei/app/live/live_devices.hpp"
#include "sensei/engine/error.hpp"
#include "sensei/engine/png.hpp"
#include "sensei/engine/scene_loader.hpp"
#include "sensei/engine/soft_body_simulation.hpp"
#include "sensei/engine/video_recorder.hpp"

#include "live_fixture.hpp"

namespace sensei::app::live {
using capture::Demonstration;
using capture::InputCommand;
using capture::read_demonstration;

namespace {

using namespace sensei::app::live::testing;

TEST_F(LiveWindowTest, HeldKeysMoveTheProbeAndTheRecordingReplaysBitForBit) {
  const std::string demo = scratch() + "/keys.demo";
  Child record(env() + kSensei +
               " record cube6 --task cube6-L1-M1 --input keyboard --controls world --size 480x360 "
               "--out '" +
               demo + "'");
  const std::string id = window("sensei record");
  ASSERT_FALSE(id.empty()) << record.wait(5).err;
  ASSERT_TRUE(xdotool("windowfocus --sync " + id));
  ASSERT_TRUE(wait_for_steps(demo, 0));  // the header: the clock waits for the first key
  EXPECT_EQ(line_count(demo), 1u);
  // Each key is held for a wall time and for a number of recorded steps (1/60 s each), so a
  // slow machine still sees it held for long enough.
  ASSERT_TRUE(xdotool("keydown Left"));
  EXPECT_TRUE(hold_for(demo, std::chrono::milliseconds(1200), 60));
  ASSERT_TRUE(xdotool("keyup Left"));
  EXPECT_TRUE(hold_for(demo, std::chrono::milliseconds(300), 5));
  ASSERT_TRUE(xdotool("keydown Next"));  // Page Down: -z
  EXPECT_TRUE(hold_for(demo, std::chrono::milliseconds(800), 30));
  ASSERT_TRUE(xdotool("keyup Next"));
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const std::string shot = scratch() + "/live.png";
  const bool grabbed =
      std::system(("'" + std::string(X11_GRAB_BINARY) + "' " + display_ + " '" + shot + "' " + id)
                      .c_str()) == 0;
  ASSERT_TRUE(xdotool("key Return"));  // finish
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  ASSERT_TRUE(xdotool("key Return"));  // keep it at the summary
  const Result r = record.wait(60);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("finished"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("live: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(" frames/s, simulation "), std::string::npos) << r.err;

  const Demonstration d = read_demonstration(demo);
  EXPECT_EQ(d.device, "keyboard");
  ASSERT_TRUE(d.complete);
  EXPECT_EQ(d.status, capture::TakeStatus::kFinished);
  ASSERT_GT(d.steps.size(), 10u);
  EXPECT_TRUE(d.steps.back().command.finish);
  // Left (-x) first, then Page Down (-z), never together, nothing else.
  int left = 0, down = 0, last_left = -1, first_down = -1;
  for (std::size_t k = 0; k < d.steps.size(); ++k) {
    const InputCommand& c = d.steps[k].command;
    EXPECT_EQ(c.velocity.y(), 0.0) << k;
    EXPECT_EQ(c.angular, Eigen::Vector3d::Zero()) << k;
    EXPECT_FALSE(c.velocity.x() != 0 && c.velocity.z() != 0) << k;
    EXPECT_LE(c.velocity.x(), 0.0) << k;
    EXPECT_LE(c.velocity.z(), 0.0) << k;
    if (c.velocity.x() < 0) ++left, last_left = static_cast<int>(k);
    if (c.velocity.z() < 0) {
      ++down;
      if (first_down < 0) first_down = static_cast<int>(k);
    }
  }
  EXPECT_GT(left, 0);
  EXPECT_GT(down, 0);
  EXPECT_LT(last_left, first_down);
  const engine::Pose start = d.steps.front().pose, end = d.steps.back().pose;
  // Each step moved the probe by its command (the default gain, 0.05 m/s per held key).
  double dx = 0, dz = 0;
  for (std::size_t k = 1; k < d.steps.size(); ++k) {
    dx += d.steps[k].command.velocity.x() * d.time_step;
    dz += d.steps[k].command.velocity.z() * d.time_step;
    if (d.steps[k].command.velocity.x() != 0) {
      EXPECT_EQ(d.steps[k].command.velocity.x(), -0.05) << k;
    }
  }
  EXPECT_NEAR(end.position.x() - start.position.x(), dx, 1e-9);
  EXPECT_NEAR(end.position.z() - start.position.z(), dz, 1e-9);
  EXPECT_EQ(end.position.y(), start.position.y());
  EXPECT_LT(end.position.x(), start.position.x() - 0.01);  // held ~1 s at 0.05 m/s

  const Result check = run(kSensei + " replay '" + demo + "' --check");
  EXPECT_EQ(check.exit_code, 0) << check.out << check.err;
  EXPECT_NE(check.out.find("identical"), std::string::npos) << check.out;

  // The window showed rendered frames (not a blank surface).
  ASSERT_TRUE(grabbed);
  const cv::Mat image = sensei::engine::read_png(shot);
  ASSERT_FALSE(image.empty());
  EXPECT_EQ(image.cols, 480);
  cv::Scalar mean, deviation;
  cv::meanStdDev(image, mean, deviation);
  EXPECT_GT(deviation[0] + deviation[1] + deviation[2], 20.0);
}

TEST_F(LiveWindowTest, DiscardRecordsTheTakeAgainAndEscapeEndsItDiscarded) {
  const std::string demo = scratch() + "/redo.demo";
  Child record(env() + kSensei +
               " record cube6 --task cube6-L1-M1 --input keyboard --size 320x240 --out '" + demo +
               "'");
  const std::string id = window("sensei record");
  ASSERT_FALSE(id.empty()) << record.wait(5).err;
  ASSERT_TRUE(xdotool("windowfocus --sync " + id));
  ASSERT_TRUE(xdotool("key Up"));  // a tap: the clock starts and the probe moves one step
  ASSERT_TRUE(wait_for_steps(demo, 5));
  ASSERT_TRUE(xdotool("key BackSpace"));  // discard and redo
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  ASSERT_TRUE(xdotool("key Escape"));  // quit: discarded, no redo
  const Result r = record.wait(60);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("take 1 discarded; recording again"), std::string::npos) << r.err;
  const Demonstration d = read_demonstration(demo);
  EXPECT_TRUE(d.complete);
  EXPECT_EQ(d.status, capture::TakeStatus::kDiscarded);
}

TEST_F(LiveWindowTest, PauseHoldsTheSimulationAndIsFlushedAndRecorded) {
  const std::string demo = scratch() + "/pause.demo";
  Child record(env() + kSensei +
               " record cube6 --task cube6-L1-M1 --input keyboard --size 320x240 --out '" + demo +
               "'");
  const std::string id = window("sensei record");
  ASSERT_FALSE(id.empty()) << record.wait(5).err;
  ASSERT_TRUE(xdotool("windowfocus --sync " + id));
  ASSERT_TRUE(xdotool("key Up"));
  ASSERT_TRUE(wait_for_steps(demo, 5));
  ASSERT_TRUE(xdotool("key equal"));  // speed up
  ASSERT_TRUE(xdotool("key space"));  // pause
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const std::size_t paused_lines = line_count(demo);
  std::this_thread::sleep_for(std::chrono::milliseconds(800));
  EXPECT_EQ(line_count(demo), paused_lines);  // nothing stepped while paused
  ASSERT_TRUE(xdotool("key space"));          // resume
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  ASSERT_TRUE(xdotool("key Return"));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  ASSERT_TRUE(xdotool("key Return"));  // keep
  const Result r = record.wait(60);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Demonstration d = read_demonstration(demo);
  std::vector<int> pauses;
  int speed_ups = 0;
  for (std::size_t k = 0; k < d.steps.size(); ++k) {
    if (d.steps[k].command.pause) pauses.push_back(static_cast<int>(k));
    if (d.steps[k].command.speed_up) ++speed_ups;
  }
  EXPECT_EQ(speed_ups, 1);
  ASSERT_EQ(pauses.size(), 2u);
  // The pause step was flushed before the hold: the file had it (header + steps up to it).
  EXPECT_EQ(paused_lines, static_cast<std::size_t>(pauses[0]) + 2);
  EXPECT_EQ(pauses[1], pauses[0] + 1);  // resumed right after: nothing stepped in between
  EXPECT_GT(d.steps.size(), static_cast<std::size_t>(pauses[1]) + 10);
  EXPECT_EQ(run(kSensei + " replay '" + demo + "' --check").exit_code, 0);
}

TEST_F(LiveWindowTest, ReplayViewScrubsToTheEnd) {
  const std::string demo = scratch() + "/view.demo";
  ASSERT_EQ(
      run(kSensei + " record planar5 --task planar5-O1-O2 --input script:planar5-O1-O2 --out '" +
          demo + "'")
          .exit_code,
      0);
  const std::size_t steps = read_demonstration(demo).steps.size();
  Child view(env() + kSensei + " replay '" + demo + "' --view --size 320x240");
  const std::string id = window("sensei replay");
  ASSERT_FALSE(id.empty()) << view.wait(5).err;
  ASSERT_TRUE(xdotool("windowfocus --sync " + id));
  ASSERT_TRUE(xdotool("key space period period comma End"));  // pause, steps, scrub
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  ASSERT_TRUE(xdotool("key Escape"));
  const Result r = view.wait(60);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("closed at step " + std::to_string(steps) + " of " + std::to_string(steps)),
            std::string::npos)
      << r.out;
}

// The gamepad device in this process, fed by an SDL virtual game controller.
TEST_F(LiveWindowTest, GamepadSticksAndButtonsDriveTheCommand) {
  ::setenv("DISPLAY", display_.c_str(), 1);
  ASSERT_EQ(SDL_InitSubSystem(SDL_INIT_GAMECONTROLLER), 0) << SDL_GetError();
  const int index = SDL_JoystickAttachVirtual(
      SDL_JOYSTICK_TYPE_GAMECONTROLLER, SDL_CONTROLLER_AXIS_MAX, SDL_CONTROLLER_BUTTON_MAX, 0);
  ASSERT_GE(index, 0) << SDL_GetError();
  SDL_Joystick* joystick = SDL_JoystickOpen(index);
  ASSERT_NE(joystick, nullptr) << SDL_GetError();
  const engine::Scene scene =
      engine::load_scene(std::string(SENSEI_ASSETS_DIR) + "/scenes/cube6.json");
  const engine::DemonstrationTask task =
      engine::read_task(std::string(SENSEI_ASSETS_DIR) + "/tasks/cube6-L1-M1.json", scene);
  LiveOptions options;
  options.size = {160, 120};
  options.config = InputConfig::defaults(ControlFrame::kWorld);
  {
    auto device = open_live_device("gamepad", scene, task, options);
    EXPECT_EQ(device->name(), "gamepad");
    const auto sim = capture::task_simulation(scene, task);
    device->on_start(*sim, 120.0);
    const double dt = scene.simulation.time_step;
    SDL_JoystickSetVirtualAxis(joystick, SDL_CONTROLLER_AXIS_LEFTX, 32767);    // full right
    SDL_JoystickSetVirtualAxis(joystick, SDL_CONTROLLER_AXIS_LEFTY, 2000);     // in the dead zone
    SDL_JoystickSetVirtualAxis(joystick, SDL_CONTROLLER_AXIS_RIGHTX, -16384);  // half left
    InputCommand c = device->poll(0.0, dt);
    EXPECT_NEAR(c.velocity.x(), 0.05, 1e-12);  // default gain at full deflection
    EXPECT_EQ(c.velocity.y(), 0.0);
    EXPECT_NEAR(c.angular.z(), -0.5 * (0.5 - 0.15) / 0.85, 1e-3);
    EXPECT_FALSE(c.finish);
    SDL_JoystickSetVirtualButton(joystick, SDL_CONTROLLER_BUTTON_A, 1);  // finish
    c = device->poll(dt, dt);
    EXPECT_TRUE(c.finish);
    SDL_JoystickSetVirtualButton(joystick, SDL_CONTROLLER_BUTTON_A, 0);
    SDL_JoystickSetVirtualButton(joystick, SDL_CONTROLLER_BUTTON_B, 1);  // discard and redo
    c = device->poll(2 * dt, dt);
    EXPECT_TRUE(c.discard);
    EXPECT_TRUE(device->redo_requested());
  }
  SDL_JoystickClose(joystick);
  SDL_JoystickDetachVirtual(index);
  // Asking for a controller index that does not exist names it.
  options.config.gamepad_index = 7;
  try {
    open_live_device("gamepad", scene, task, options);
    ADD_FAILURE() << "opened controller 7";
  } catch (const engine::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no game controller 7"), std::string::npos) << e.what();
  }
  SDL_QuitSubSystem(SDL_INIT_GAMECONTROLLER);
}

TEST(LiveDevices, MissingDisplayAndDevicesAreClearErrors) {
  const std::string out = scratch() + "/never.demo";
  const std::string record = " record cube6 --task cube6-L1-M1 --out '" + out + "' --input ";
  const Result keyboard = run("env -u DISPLAY -u WAYLAND_DISPLAY " + kSensei + record + "keyboard");
  EXPECT_EQ(keyboard.exit_code, 3);
  EXPECT_NE(keyboard.err.find("--input keyboard: cannot open the live window"), std::string::npos)
      << keyboard.err;
  EXPECT_NE(keyboard.err.find("DISPLAY"), std::string::npos) << keyboard.err;
  const Result gamepad = run(kSensei + record + "gamepad");
  EXPECT_EQ(gamepad.exit_code, 3);
  EXPECT_NE(gamepad.err.find("--input gamepad: SDL finds no game controller"), std::string::npos)
      << gamepad.err;
  if (!std::filesystem::exists("/var/run/spnav.sock")) {
    const Result spacemouse = run(kSensei + record + "spacemouse");
    EXPECT_EQ(spacemouse.exit_code, 3);
    EXPECT_NE(spacemouse.err.find("--input spacemouse: cannot connect to spacenavd"),
              std::string::npos)
        << spacemouse.err;
  }
  const Result view =
      run("env -u DISPLAY -u WAYLAND_DISPLAY " + kSensei + " replay '" + out + "' --view");
  EXPECT_EQ(view.exit_code, 3);  // the demo does not exist: named before any window
  for (const Result& r : {keyboard, gamepad})
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);
  EXPECT_FALSE(std::filesystem::exists(out));

  // A bad input config is a bad input file (exit 3), named with its field, before any window.
  const std::string config = scratch() + "/bad-config.json";
  std::ofstream(config) << R"({"format": "sensei-input-config", "version": 1,
                              "keyboard": {"events": {"finish": "Enterr"}}})";
  const Result bad =
      run("env -u DISPLAY " + kSensei + record + "keyboard --input-config '" + config + "'");
  EXPECT_EQ(bad.exit_code, 3);
  EXPECT_NE(bad.err.find(config + ": keyboard.events.finish: unknown key name \"Enterr\""),
            std::string::npos)
      << bad.err;
  const Result script =
      run(kSensei + record + "script:cube6-L1-M1 --input-config '" + config + "'");
  EXPECT_EQ(script.exit_code, 3);
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(ReplayVideo, WritesAValidMp4AndNeverAHalfWrittenOne) {
  const std::string demo = scratch() + "/video.demo", mp4 = scratch() + "/replay.mp4";
  ASSERT_EQ(
      run(kSensei + " record planar5 --task planar5-O1-O2 --input script:planar5-O1-O2 --out '" +
          demo + "'")
          .exit_code,
      0);
  const Result r = run("env -u DISPLAY " + kSensei + " replay '" + demo +
                       "' --check --json --size 320x240 --video '" + mp4 + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["identical"].get<bool>());
  const int frames = j["video_frames"].get<int>();
  EXPECT_GT(frames, 10);
  const sensei::engine::VideoFileInfo video = sensei::engine::read_video_info(mp4);
  ASSERT_TRUE(video.opened);
  EXPECT_EQ(video.frames, frames);
  EXPECT_EQ(video.width, 320);
  EXPECT_FALSE(std::filesystem::exists(mp4 + ".partial.mp4"));

  // A replay that fails (recorded in another scene) leaves no video and no temporary file.
  const std::string never = scratch() + "/never.mp4";
  const Result foreign =
      run(kSensei + " replay '" + demo + "' --scene cube6 --video '" + never + "'");
  EXPECT_EQ(foreign.exit_code, 3) << foreign.err;
  EXPECT_FALSE(std::filesystem::exists(never));
  EXPECT_FALSE(std::filesystem::exists(never + ".partial.mp4"));
  // An interrupted render leaves no video either: kill it while it renders.
  Child slow(kSensei + " replay '" + demo + "' --size 1280x960 --video '" + never + "'");
  for (int i = 0; i < 200 && !std::filesystem::exists(never + ".partial.mp4"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const Result killed = slow.wait(0.05);
  (void)killed;
  EXPECT_FALSE(std::filesystem::exists(never)) << "a killed render left " << never;
}

}  // namespace
}  // namespace sensei::app::live
