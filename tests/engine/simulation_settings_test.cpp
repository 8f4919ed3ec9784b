#include <gtest/gtest.h>

#include "sensei/engine/error.hpp"
#include "sensei/engine/scene_loader.hpp"
#include "test_scenes.hpp"

namespace sensei::engine {
namespace {

TEST(SimulationSettings, DefaultsWhenTheSceneHasNoBlock) {
  const Scene scene = testing::load_scene_json(testing::minimal_scene_json());
  EXPECT_DOUBLE_EQ(scene.simulation.time_step, 1.0 / 60.0);
  EXPECT_DOUBLE_EQ(scene.simulation.node_spacing, 0.05);
  EXPECT_EQ(scene.simulation.to_json()["substeps"], 3);
}

TEST(SimulationSettings, ReadsTheBlock) {
  nlohmann::json j = testing::minimal_scene_json();
  j["simulation"] = {{"time_step", 0.002}, {"substeps", 8}, {"node_spacing", 0.01}};
  const Scene scene = testing::load_scene_json(j);
  EXPECT_DOUBLE_EQ(scene.simulation.time_step, 0.002);
  EXPECT_EQ(scene.simulation.substeps, 8);
  EXPECT_DOUBLE_EQ(scene.simulation.node_spacing, 0.01);
  EXPECT_DOUBLE_EQ(scene.simulation.to_json()["node_spacing"].get<double>(), 0.01);
}

TEST(SimulationSettings, BadSettingsAreRejectedNamingTheField) {
  const std::vector<std::pair<nlohmann::json, std::string>> cases = {
      {{{"time_step", -1}}, "simulation.time_step: expected a positive number"},
      {{{"time_step", 1}}, "simulation.time_step: expected at most 0.1 s"},
      {{{"substeps", 0}}, "simulation.substeps: expected an integer in [1, 64]"},
      {{{"substeps", 2.5}}, "simulation.substeps: expected an integer"},
      {{{"stiffness", 0}}, "simulation.stiffness: expected a number in (0, 1]"},
      {{{"damping", 2}}, "simulation.damping: expected a number in [0, 1]"},
      {{{"node_spacng", 0.1}}, "simulation.node_spacng: unknown field"},
  };
  for (const auto& [block, expected] : cases) {
    nlohmann::json j = testing::minimal_scene_json();
    j["simulation"] = block;
    try {
      testing::load_scene_json(j, "bad-sim.json");
      FAIL() << expected;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("bad-sim.json"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace sensei::engine
