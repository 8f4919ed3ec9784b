#include <gtest/gtest.h>

#include <fstream>

#include "../../engine/test_scenes.hpp"
#include "sensei/app/capture/input_device.hpp"
#include "sensei/engine/error.hpp"
#include "sensei/engine/scene_loader.hpp"
#include "sensei/engine/task.hpp"

namespace sensei::app::capture {
namespace {

std::string write(const std::string& name, const std::string& text) {
  const std::string file = ::testing::TempDir() + "/" + name;
  std::ofstream(file) << text;
  return file;
}

TEST(ScriptDevice, EveryBundledTaskIsDemonstratedByItsScript) {
  for (const std::string name : {"cube6-L1-M1", "cube6-L1-H1", "cube6-M1-H1", "planar5-O1-O2"}) {
    const std::string scene_name = name.substr(0, name.find('-'));
    const engine::Scene scene =
        engine::load_scene(engine::testing::bundled("scenes/" + scene_name + ".json"));
    const engine::DemonstrationTask task =
        engine::read_task(engine::testing::bundled("tasks/" + name + ".json"), scene);
    auto device =
        open_input_device("script:" + engine::testing::bundled("inputs/" + name + ".json"));
    engine::Pose pose = task.start;
    const double dt = scene.simulation.time_step;
    bool finished = false;
    for (int step = 0; step < 100000 && !finished; ++step) {
      const InputCommand c = device->poll(step * dt, dt);
      finished = c.finish;
      pose = apply_command(pose, c, dt, scene.probe_kind());
      ASSERT_TRUE(engine::probe_respects_planes(scene.probe, pose, task.planes))
          << name << " step " << step;
    }
    EXPECT_TRUE(finished) << name;
    EXPECT_TRUE(engine::target_reached(scene, task, pose))
        << name << ": tip ends at " << engine::probe_tip(scene, pose).transpose();
  }
}

TEST(ScriptDevice, SegmentsThenEvents) {
  const std::string file = write("s.json", R"({"format": "sensei-input-script", "version": 1,
      "commands": [{"duration": 1.0, "velocity": [1, 0, 0]},
                   {"duration": 0.5, "angular": [0, 0, 2]}, {"event": "finish"}]})");
  ScriptDevice device(file);
  EXPECT_DOUBLE_EQ(device.duration(), 1.5);
  EXPECT_EQ(device.poll(0.0, 0.1).velocity, Eigen::Vector3d(1, 0, 0));
  EXPECT_EQ(device.poll(1.1, 0.1).angular, Eigen::Vector3d(0, 0, 2));
  EXPECT_FALSE(device.poll(1.3, 0.1).finish);
  EXPECT_TRUE(device.poll(1.45, 0.1).finish);
  EXPECT_TRUE(device.poll(3.0, 0.1).finish);
  EXPECT_EQ(device.poll(3.0, 0.1).velocity, Eigen::Vector3d::Zero());
}

TEST(ScriptDevice, BadScriptsAndDevicesAreClearErrors) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {R"({"format": "x", "version": 1, "commands": []})",
       "format: expected \"sensei-input-script\""},
      {R"({"format": "sensei-input-script", "version": 1, "commands": []})",
       "commands: expected an array of at least 1"},
      {R"({"format": "sensei-input-script", "version": 1, "commands": [{"duration": -1}]})",
       "commands[0].duration: expected a positive number"},
      {R"({"format": "sensei-input-script", "version": 1, "commands": [{"event": "explode"}]})",
       "commands[0].event: expected \"finish\""},
      {R"({"format": "sensei-input-script", "version": 1, "commands": [{"duration": 1, "velocity": [1, 2]}]})",
       "commands[0].velocity: expected an array of 3 numbers"},
  };
  for (const auto& [text, expected] : cases) {
    const std::string file = write("bad-script.json", text);
    try {
      ScriptDevice device(file);
      FAIL() << expected;
    } catch (const engine::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(file + ": " + expected), std::string::npos) << e.what();
    }
  }
  for (const std::string spec : {"gamepad", "keyboard", "spacemouse", "joystick", "script:"}) {
    EXPECT_THROW(open_input_device(spec), engine::InputError) << spec;
  }
}

TEST(ApplyCommand, PlanarPosesStayPlanar) {
  InputCommand c;
  c.velocity = {1, 2, 3};
  c.angular = {0.5, 0.5, 1.0};
  const engine::Pose p =
      apply_command(engine::planar_pose(0, 0, 0), c, 0.5, engine::ProbeKind::kPlanar);
  EXPECT_EQ(p.position, Eigen::Vector3d(0.5, 1.0, 0.0));
  EXPECT_NEAR(engine::planar_angle(p), 0.5, 1e-12);
}

}  // namespace
}  // namespace sensei::app::capture
