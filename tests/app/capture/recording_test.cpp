// The simulator version a recording carries, and the replay's refusal of other physics.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "sensei/app/capture/input_device.hpp"
#include "sensei/app/capture/recording.hpp"
#include "sensei/engine/error.hpp"
#include "sensei/engine/scene_loader.hpp"
#include "sensei/engine/soft_body_simulation.hpp"
#include "sensei/engine/task.hpp"

namespace sensei::app::capture {
namespace {

std::string assets(const std::string& relative) {
  return std::string(SENSEI_ASSETS_DIR) + "/" + relative;
}

// A short recording of the bundled planar5 script (a tenth of a simulated second).
const std::string& recorded_file() {
  static const std::string file = [] {
    const engine::Scene scene = engine::load_scene(assets("scenes/planar5.json"));
    const engine::DemonstrationTask task =
        engine::read_task(assets("tasks/planar5-O1-O2.json"), scene);
    auto device = open_input_device("script:" + assets("inputs/planar5-O1-O2.json"));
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

TEST(Recording, CarriesTheSimulatorVersionAndReplaysOnlyWithThatPhysics) {
  const engine::Scene scene = engine::load_scene(assets("scenes/planar5.json"));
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
