#include <gtest/gtest.h>

#include <fstream>
#include <functional>

#include "sensei/engine/error.hpp"
#include "sensei/engine/scene_loader.hpp"
#include "sensei/engine/task.hpp"
#include "test_scenes.hpp"

namespace sensei::engine {
namespace {

TEST(Task, BundledTasksLoadAndTheirStraightPushReachesTheTarget) {
  const Scene cube = load_scene(testing::bundled("scenes/cube6.json"));
  for (const std::string name : {"cube6-L1-M1", "cube6-L1-H1", "cube6-M1-H1"}) {
    const DemonstrationTask task = read_task(testing::bundled("tasks/" + name + ".json"), cube);
    EXPECT_EQ(task.name, name);
    EXPECT_EQ(task.planes.size(), 2u);
    EXPECT_FALSE(target_reached(cube, task, task.start));
    // Pushing straight along the start axis until the tip is at the target respects the funnel.
    const Eigen::Vector3d axis = task.start.rotation * Eigen::Vector3d::UnitZ();
    const Pose end = pose_from_axis(task.target - 0.3 * axis, axis);
    EXPECT_TRUE(target_reached(cube, task, end)) << name;
    EXPECT_TRUE(probe_respects_planes(cube.probe, end, task.planes)) << name;
  }
  const Scene planar = load_scene(testing::bundled("scenes/planar5.json"));
  const DemonstrationTask task = read_task(testing::bundled("tasks/planar5-O1-O2.json"), planar);
  EXPECT_EQ(task.pair.first, "O1");
  EXPECT_TRUE(target_reached(planar, task, planar_pose(1.0, 0.46, 1.0)));
}

TEST(Task, FormatRoundTrips) {
  const Scene cube = load_scene(testing::bundled("scenes/cube6.json"));
  const DemonstrationTask task = read_task(testing::bundled("tasks/cube6-L1-M1.json"), cube);
  const std::string text = format_task(task, cube);
  const DemonstrationTask back = read_task(testing::write_temp_file("rt-task.json", text), cube);
  EXPECT_EQ(format_task(back, cube), text);
}

TEST(Task, BadTasksAreRejectedNamingFileAndField) {
  const Scene cube = load_scene(testing::bundled("scenes/cube6.json"));
  const nlohmann::json good =
      nlohmann::json::parse(std::ifstream(testing::bundled("tasks/cube6-L1-M1.json")));
  const std::vector<std::pair<std::function<void(nlohmann::json&)>, std::string>> cases = {
      {[](auto& j) { j["scene"] = "planar5"; }, "scene: expected the scene \"cube6\""},
      {[](auto& j) {
         j["pair"] = {"L1", "Q9"};
       },
       "pair[1]: scene \"cube6\" has no deformable object"},
      {[](auto& j) {
         j["pair"] = {"L1", "L1"};
       },
       "pair: expected two different objects"},
      {[](auto& j) { j["tolerance"] = 0; }, "tolerance: expected a positive number"},
      {[](auto& j) {
         j["target"] = {9, 9, 9};
       },
       "target: expected a point inside the workspace"},
      {[](auto& j) {
         j["collision_planes"][0]["normal"] = {0, 0, 0};
       },
       "collision_planes[0].normal: expected a non-zero normal"},
      {[](auto& j) { j["start"]["position"][2] = 0.5; },
       "start: the start pose crosses a collision plane"},
      {[](auto& j) { j["version"] = 3; }, "version: expected 1"},
      {[](auto& j) { j["targett"] = 1; }, "targett: unknown field"},
  };
  for (const auto& [mutate, expected] : cases) {
    nlohmann::json j = good;
    mutate(j);
    const std::string file = testing::write_temp_file("bad-task.json", j.dump());
    try {
      read_task(file, cube);
      FAIL() << expected;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(file + ": " + expected), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace sensei::engine
