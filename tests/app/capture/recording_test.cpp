// The simulator version a recording carries, and the replay's refusal of other physics.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "../../engine/test_scenes.hpp"
#include "sensei/app/capture/input_device.hpp"
#include "sensei/app/capture/recording.hpp"
#include "sensei/engine/error.hpp"
#include "sensei/engine/scene_loader.hpp"
#include "sensei/engine/soft_body_simulation.hpp"
#include "sensei/engine/task.hpp"

namespace sensei::app::capture {
namespace {

// A short recording of the bundled planar5 script (a tenth of a simulated second).
const std::string& recorded_file() {
  static const std::string file = [] {
    const engine::Scene scene = engine::load_scene(engine::testing::bundled("scenes/planar5.json"));
    const engine::DemonstrationTask task =
        engine::read_task(engine::testing::bundled("tasks/planar5-O1-O2.json"), scene);
    auto device =
        open_input_device("script:" + engine::testing::bundled("inputs/planar5-O1-O2.json"));
    const std::string out = ::testing::TempDir() + "/simulator-version.demo";
    record_demonstration(scene, task, *device, out, /*force=*/true, /*max_seconds=*/0.1);
    return out;
  }();
  return file;
}

// The recording with its header's simulator_version replaced by `value` (or removed when empty).
std::string with_simulator_version(const std::string& value, const std::string& name) {
  std::ifstream in(recorded_file());
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  const std::string key = "\"simulator_version\":" + std::to_string(engine::kSimulatorVersion);
  const std::size_t at = s.find(key);
  EXPECT_NE(at, std::string::npos);
  s.replace(at, key.size() + (value.empty() ? 1 : 0),
            value.empty() ? "" : "\"simulator_version\":" + value);
  const std::string file = ::testing::TempDir() + "/" + name;
  std::ofstream(file) << s;
  return file;
}

TEST(Recording, TakeStatusesReadAsTheFileSpellsThemAndNothingElse) {
  for (const TakeStatus status :
       {TakeStatus::kFinished, TakeStatus::kDiscarded, TakeStatus::kInterrupted}) {
    EXPECT_EQ(parse_take_status(take_status_name(status)), status);
  }
  EXPECT_STREQ(take_status_name(TakeStatus::kFinished), "finished");
  EXPECT_STREQ(take_status_name(TakeStatus::kNone), "");
  EXPECT_FALSE(parse_take_status(""));
  EXPECT_FALSE(parse_take_status("Finished"));
  EXPECT_FALSE(parse_take_status("incomplete"));
}

TEST(Recording, CarriesTheSimulatorVersionAndReplaysOnlyWithThatPhysics) {
  const engine::Scene scene = engine::load_scene(engine::testing::bundled("scenes/planar5.json"));
  const Demonstration demo = read_demonstration(recorded_file(), false);
  EXPECT_EQ(demo.simulator_version, engine::kSimulatorVersion);
  EXPECT_GE(demo.steps.size(), 5u);  // 0.1 s of script at 60 steps/s
  EXPECT_LT(replay_demonstration(scene, demo).first_divergence, 0);

  // Written before the field existed: simulator version 1.
  const Demonstration old =
      read_demonstration(with_simulator_version("", "no-version.demo"), false);
  EXPECT_EQ(old.simulator_version, 1);

  // Another physics: read, but never replayed.
  const Demonstration other = read_demonstration(with_simulator_version("99", "v99.demo"), false);
  EXPECT_EQ(other.simulator_version, 99);
  try {
    replay_demonstration(scene, other);
    FAIL() << "replayed a recording of simulator version 99";
  } catch (const engine::InputError& e) {
    EXPECT_EQ(e.field(), "simulator_version");
    EXPECT_NE(e.problem().find("recorded with simulator version 99"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(read_demonstration(with_simulator_version("0", "v0.demo"), false),
               engine::InputError);
  EXPECT_THROW(read_demonstration(with_simulator_version("\"one\"", "vone.demo"), false),
               engine::InputError);
}

}  // namespace
}  // namespace sensei::app::capture

namespace sensei::app::capture {
namespace {

// A take pushing the probe into a slab pinned everywhere (it cannot make way): the simulation
// refuses the motion, the recording's end record says so, and the replay says the same.
TEST(Recording, WhatTheSimulationRefusedIsRecordedAndReplayed) {
  nlohmann::json j = engine::testing::minimal_scene_json();
  j["name"] = "pinned-slab";
  j["objects"] = {engine::testing::box_object("A", {0, 0, 0}, {0.3, 0.3, 0.1}, 0.5),
                  engine::testing::box_object("B", {0.5, 0, 0}, {0.3, 0.3, 0.1}, 0.5)};
  j["objects"][0]["fixed"] = {{{"min", {-1, -1, -1}}, {"max", {1, 1, 1}}}};
  j["start"] = {{"position", {0, 0, 0.25}}, {"axis", {0, 0, -1}}};
  const std::string scene_file = engine::testing::write_temp_file("pinned-slab.json", j.dump());
  const engine::Scene scene = engine::load_scene(scene_file);
  const nlohmann::json task = {
      {"format", "sensei-task"}, {"version", 1},
      {"name", "into-the-slab"}, {"scene", "pinned-slab"},
      {"pair", {"A", "B"}},      {"start", {{"position", {0, 0, 0.25}}, {"axis", {0, 0, -1}}}},
      {"target", {0, 0, 0.0}},   {"tolerance", 0.01}};
  const std::string task_file = engine::testing::write_temp_file("into-the-slab.json", task.dump());
  const nlohmann::json script = {
      {"format", "sensei-input-script"},
      {"version", 1},
      {"commands", {{{"duration", 1.0}, {"velocity", {0, 0, -0.1}}}, {{"event", "finish"}}}}};
  const std::string script_file =
      engine::testing::write_temp_file("into-the-slab-script.json", script.dump());
  auto device = open_input_device("script:" + script_file);
  const std::string out = ::testing::TempDir() + "/refused.demo";
  const Demonstration recorded = record_demonstration(scene, engine::read_task(task_file, scene),
                                                      *device, out, /*force=*/true, 2.0);
  ASSERT_FALSE(recorded.physics_warnings.empty());
  EXPECT_NE(recorded.physics_warnings.front().find("refused"), std::string::npos)
      << recorded.physics_warnings.front();
  bool held = false;
  for (const RecordedStep& step : recorded.steps) held = held || step.blocked;
  EXPECT_TRUE(held);  // the refused steps are marked as blocked (step field b)
  const Demonstration read = read_demonstration(out, false);
  EXPECT_EQ(read.physics_warnings, recorded.physics_warnings);
  const ReplayResult replay = replay_demonstration(scene, read);
  EXPECT_LT(replay.first_divergence, 0);
  EXPECT_EQ(replay.physics_warnings, recorded.physics_warnings);
  EXPECT_TRUE(replay.problems.empty()) << replay.problems.front();
}

}  // namespace
}  // namespace sensei::app::capture
