// Refinement of planned paths (path_refinement.hpp) on cube6: never costlier, still valid (the
// planner's checks from scratch, planes, endpoints), deterministic per seed.

#include "sensei/planning/path_refinement.hpp"

#include <gtest/gtest.h>

#include "../engine/test_scenes.hpp"
#include "sensei/engine/collision_planes.hpp"
#include "sensei/engine/scene_loader.hpp"
#include "sensei/engine/sensitivities.hpp"
#include "sensei/planning/planner.hpp"
#include "sensei/planning/puncture_checker.hpp"

namespace sensei::planning {
namespace {

TEST(PathRefinement, Cube6PlanGetsCheaperStaysValidAndRepeats) {
  const engine::Scene scene = engine::load_scene(engine::testing::bundled("scenes/cube6.json"));
  const engine::VoxelModel model(scene);
  const engine::DeformationCost cost(model);
  std::vector<double> truth;
  for (const auto& s : engine::ground_truth_sensitivities(scene)) truth.push_back(*s);
  const engine::DemonstrationTask task =
      engine::read_task(engine::testing::bundled("tasks/cube6-M1-H1.json"), scene);
  PlanSettings settings;
  settings.time_limit = 120.0;
  settings.max_iterations = 400;
  settings.seed = 3;
  const PlanResult rrt = plan(cost, task, truth, settings);
  ASSERT_EQ(rrt.status, PlanStatus::kSolved) << rrt.failure;

  RefineSettings refine;
  refine.iterations = 200;
  refine.seed = 9;
  const RefineResult r = refine_path(cost, task, truth, rrt.path.poses, refine);
  EXPECT_LE(r.objective_after, r.objective_before);
  EXPECT_LT(r.objective_after, r.objective_before);  // RRT*'s 400-iteration path is not optimal
  EXPECT_GT(r.accepted, 0);
  // Still a path of the task: same endpoints, planes kept at every step, no puncture or cut.
  ASSERT_GE(r.poses.size(), 2u);
  EXPECT_EQ(r.poses.front().position, rrt.path.poses.front().position);
  EXPECT_EQ(r.poses.back().position, rrt.path.poses.back().position);
  for (std::size_t k = 1; k < r.poses.size(); ++k) {
    const int steps = cost.steps_between(r.poses[k - 1], r.poses[k]);
    for (int i = 0; i <= steps; ++i) {
      EXPECT_TRUE(engine::probe_respects_planes(
          scene.probe, engine::interpolate(r.poses[k - 1], r.poses[k], double(i) / steps),
          task.planes));
    }
  }
  PunctureChecker fresh(cost);
  EXPECT_TRUE(fresh.check_path(r.poses, true).valid());
  const double refined_cost = engine::weighted_cost(cost.path(r.poses).features, truth);
  // The objective fell; the deformation cost alone may differ from it by the length term only
  // (1e-7 per metre, a few metres at most).
  EXPECT_LE(refined_cost, rrt.cost + 1e-6);
  // The same seed gives the same path.
  const RefineResult again = refine_path(cost, task, truth, rrt.path.poses, refine);
  ASSERT_EQ(again.poses.size(), r.poses.size());
  for (std::size_t k = 0; k < r.poses.size(); ++k) {
    EXPECT_EQ(again.poses[k].position, r.poses[k].position);
  }
  // Through plan(): the result is never costlier than RRT*'s own path.
  settings.refine_iterations = 200;
  const PlanResult refined = plan(cost, task, truth, settings);
  ASSERT_EQ(refined.status, PlanStatus::kSolved);
  EXPECT_DOUBLE_EQ(refined.unrefined_cost, rrt.cost);
  EXPECT_LE(refined.cost, refined.unrefined_cost + 1e-6);
}

TEST(PathRefinement, BadInputsAreRejected) {
  const engine::Scene scene = engine::load_scene(engine::testing::bundled("scenes/cube6.json"));
  const engine::VoxelModel model(scene);
  const engine::DeformationCost cost(model);
  const engine::DemonstrationTask task =
      engine::read_task(engine::testing::bundled("tasks/cube6-M1-H1.json"), scene);
  EXPECT_THROW(refine_path(cost, task, {1.0}, {task.start, task.start}, {}), std::invalid_argument);
  EXPECT_THROW(refine_path(cost, task, std::vector<double>(6, 1.0), {task.start}, {}),
               std::invalid_argument);
}

}  // namespace
}  // namespace sensei::planning
