#include "sensei/planning/planner.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include <memory>
#include <string>

#include "../engine/test_scenes.hpp"
#include "sensei/engine/scene_loader.hpp"
#include "sensei/engine/sensitivities.hpp"
#include "sensei/planning/planner_registry.hpp"
#include "sensei/planning/puncture_checker.hpp"

namespace sensei::planning {
namespace {

using engine::testing::box_object;

// Two walls A (y < 0) and B (y > 0), 0.1 m thick along x, with a 1 cm seam at y = 0. The probe
// (r = 1 cm, 0.3 m) starts at x = 0.35 pointing along -x; the target lies behind the walls, and
// collision planes keep its tip and tail within 5 cm of the x axis, so it must pass the seam:
// deforming A, B or both. Going through a wall away from the seam punctures it.
struct TwoWalls {
  TwoWalls() {
    nlohmann::json scene = engine::testing::minimal_scene_json();
    scene["name"] = "two-walls";
    scene["workspace"] = {{"min", {-0.5, -0.5, -0.5}}, {"max", {0.5, 0.5, 0.5}}};
    scene["voxel_size"] = 0.005;
    scene["grid_margin"] = 0.05;
    scene["start"] = {{"position", {0.35, 0, 0}}, {"axis", {-1, 0, 0}}};
    scene["objects"] = {box_object("A", {0, -0.155, 0}, {0.1, 0.3, 0.4}, 1.0),
                        box_object("B", {0, 0.155, 0}, {0.1, 0.3, 0.4}, 10.0)};
    model =
        std::make_unique<engine::VoxelModel>(engine::testing::load_scene_json(scene, "two.json"));
    cost = std::make_unique<engine::DeformationCost>(*model);
    task.name = "two-walls";
    task.scene = "two-walls";
    task.pair = {"A", "B"};
    task.start = model->scene().start;
    task.target = {-0.15, 0, 0};
    task.tolerance = 0.02;
    for (int axis = 1; axis < 3; ++axis) {
      for (double side : {-1.0, 1.0}) {
        engine::CollisionPlane p;
        p.point = Eigen::Vector3d::Zero();
        p.point[axis] = 0.05 * side;
        p.normal = Eigen::Vector3d::Zero();
        p.normal[axis] = -side;
        task.planes.push_back(p);
      }
    }
  }
  std::unique_ptr<engine::VoxelModel> model;
  std::unique_ptr<engine::DeformationCost> cost;
  engine::DemonstrationTask task;
};

TwoWalls& two_walls() {
  static TwoWalls w;
  return w;
}

// Iteration budgets (a second or two on an idle machine) with a generous time, so that results do
// not depend on the machine's load.
PlanSettings quick(std::uint32_t seed, unsigned iterations = 600) {
  PlanSettings s;
  s.time_limit = 120.0;
  s.max_iterations = iterations;
  s.seed = seed;
  return s;
}

TEST(PunctureChecker, PushThroughAWallIsAPunctureThroughTheSeamIsNot) {
  TwoWalls& w = two_walls();
  PunctureChecker checker(*w.cost);
  const engine::Pose start = engine::pose_from_axis({0.35, -0.15, 0}, {-1, 0, 0});
  const int root = checker.reset(start);
  // Into the middle of A and stopping inside: a blind bore.
  const engine::Pose inside = engine::pose_from_axis({0.17, -0.15, 0}, {-1, 0, 0});
  const Extension bore = checker.extend(root, start, inside);
  ASSERT_TRUE(bore.valid());
  // On from there through A: a tunnel.
  const engine::Pose through = engine::pose_from_axis({0.0, -0.15, 0}, {-1, 0, 0});
  const Extension tunnel = checker.extend(bore.record, inside, through);
  EXPECT_EQ(tunnel.failure, TopologyFailure::kPuncture);
  EXPECT_EQ(tunnel.object, 0);
  // The whole straight push at once is the same puncture.
  EXPECT_EQ(checker.extend(root, start, through).failure, TopologyFailure::kPuncture);
  // Along the seam, a groove open to the side: valid.
  const engine::Pose s0 = engine::pose_from_axis({0.35, -0.003, 0}, {-1, 0, 0});
  const engine::Pose s1 = engine::pose_from_axis({0.0, -0.003, 0}, {-1, 0, 0});
  const int root2 = checker.reset(s0);
  const Extension seam = checker.extend(root2, s0, s1);
  EXPECT_TRUE(seam.valid());
  EXPECT_FALSE(checker.records()[seam.record].cells.empty());
  const PathCheck whole = checker.check_path({s0, s1}, true);
  EXPECT_TRUE(whole.valid());
  EXPECT_TRUE(whole.matches_from_scratch);
  EXPECT_FALSE(checker.check_path({start, through}, true).valid());
}

TEST(PunctureChecker, TheStraightMotionCheckRefusesATunnelAndTakesAGroove) {
  TwoWalls& w = two_walls();
  const auto may_take = straight_motion_check(*w.cost);
  const engine::Pose start = engine::pose_from_axis({0.35, -0.15, 0}, {-1, 0, 0});
  const engine::Pose through = engine::pose_from_axis({0.0, -0.15, 0}, {-1, 0, 0});
  const engine::Pose s0 = engine::pose_from_axis({0.35, -0.003, 0}, {-1, 0, 0});
  const engine::Pose s1 = engine::pose_from_axis({0.0, -0.003, 0}, {-1, 0, 0});
  EXPECT_FALSE(may_take(start, through));  // a tunnel through A
  EXPECT_TRUE(may_take(s0, s1));           // a groove along the seam
  EXPECT_FALSE(may_take(start, through));  // each call starts from the untouched walls
  EXPECT_TRUE(may_take(start, engine::pose_from_axis({0.17, -0.15, 0}, {-1, 0, 0})));  // bore
}

TEST(PunctureChecker, CuttingAWallInTwoIsACut) {
  TwoWalls& w = two_walls();
  PunctureChecker checker(*w.cost);
  // Sweep the probe, lying along z, through A's full height at mid-y: A falls in two.
  const engine::Pose a = engine::pose_from_axis({0.2, -0.15, 0}, {0, 0, 1});
  const engine::Pose b = engine::pose_from_axis({-0.2, -0.15, 0}, {0, 0, 1});
  const int root = checker.reset(a);
  // The probe (0.3 m) is shorter than A's height (0.4 m): a window through A, a hole.
  EXPECT_EQ(checker.extend(root, a, b).failure, TopologyFailure::kPuncture);
  // A slot from A's top edge down past the middle is open at the top: valid. A second one from
  // the bottom edge that meets it cuts A in two.
  const engine::Pose up_a = engine::pose_from_axis({0.2, -0.15, 0.12}, {0, 0, 1});
  const engine::Pose up_b = engine::pose_from_axis({-0.2, -0.15, 0.12}, {0, 0, 1});
  const engine::Pose down_b = engine::pose_from_axis({-0.2, -0.15, -0.12}, {0, 0, 1});
  const engine::Pose down_a = engine::pose_from_axis({0.2, -0.15, -0.12}, {0, 0, 1});
  EXPECT_TRUE(checker.check_path({up_a, up_b, down_b}, true).valid());
  const PathCheck cut = checker.check_path({up_a, up_b, down_b, down_a}, false);
  EXPECT_EQ(cut.failure, TopologyFailure::kCut);
  EXPECT_EQ(cut.segment, 2);
}

void expect_rechecks(const TwoWalls& w, const PlanResult& r) {
  PunctureChecker fresh(*w.cost);
  const PathCheck check = fresh.check_path(r.path.poses, true);
  EXPECT_TRUE(check.valid()) << to_string(check.failure) << " at segment " << check.segment;
  EXPECT_TRUE(engine::target_reached(w.model->scene(), w.task, r.path.poses.back()));
  EXPECT_EQ(r.path.poses.front().position, w.task.start.position);
}

TEST(Planner, TwoWallsDeformsTheLowerSensitivityWall) {
  TwoWalls& w = two_walls();
  const PlanResult r = plan(*w.cost, w.task, {1.0, 10.0}, quick(1));
  ASSERT_EQ(r.status, PlanStatus::kSolved) << r.failure;
  ASSERT_EQ(r.features.size(), 2u);
  EXPECT_GT(r.features[0], 0.0);
  EXPECT_LT(r.features[1], 0.5 * r.features[0]);
  ASSERT_TRUE(r.true_cost.has_value());
  EXPECT_GT(r.iterations, 0u);
  EXPECT_GT(r.bytes_per_node, 0.0);
  expect_rechecks(w, r);
}

TEST(Planner, TwoWallsSwappedSensitivitiesSwapTheWall) {
  TwoWalls& w = two_walls();
  const PlanResult r = plan(*w.cost, w.task, {10.0, 1.0}, quick(2));
  ASSERT_EQ(r.status, PlanStatus::kSolved) << r.failure;
  EXPECT_GT(r.features[1], 0.0);
  EXPECT_LT(r.features[0], 0.5 * r.features[1]);
  expect_rechecks(w, r);
}

TEST(Planner, ReturnedPathsNeverPunctureOrCut) {
  TwoWalls& w = two_walls();
  for (std::uint32_t seed : {3u, 4u, 5u}) {
    PlanSettings s = quick(seed, 400);
    const PlanResult r = plan(*w.cost, w.task, {1.0, 1.0}, s);
    if (r.status != PlanStatus::kSolved) {
      EXPECT_EQ(r.status, PlanStatus::kNoSolution) << r.failure;
      continue;
    }
    expect_rechecks(w, r);
  }
}

TEST(Planner, SameSeedAndIterationBudgetGiveTheSamePlanBitForBit) {
  TwoWalls& w = two_walls();
  const PlanResult a = plan(*w.cost, w.task, {1.0, 10.0}, quick(11, 300));
  const PlanResult b = plan(*w.cost, w.task, {1.0, 10.0}, quick(11, 300));
  ASSERT_EQ(a.status, b.status);
  EXPECT_EQ(a.iterations, 300u);
  ASSERT_EQ(a.path.poses.size(), b.path.poses.size());
  for (std::size_t i = 0; i < a.path.poses.size(); ++i) {
    EXPECT_EQ(a.path.poses[i].position, b.path.poses[i].position);
    EXPECT_EQ(a.path.poses[i].rotation.coeffs(), b.path.poses[i].rotation.coeffs());
  }
  EXPECT_EQ(a.cost, b.cost);
  const PlanResult c = plan(*w.cost, w.task, {1.0, 10.0}, quick(12, 300));
  EXPECT_TRUE(c.path.poses.size() != a.path.poses.size() ||
              c.path.poses.back().position != a.path.poses.back().position);
}

// The lazy edge costs take the same decisions as OMPL's RRT*: the same tree, hence the same plan
// bit for bit, with fewer sweeps.
void expect_same_plan_as_ompl(const engine::DeformationCost& cost,
                              const engine::DemonstrationTask& task,
                              const std::vector<double>& sensitivities, PlanSettings s) {
  s.lazy_edge_costs = false;
  const PlanResult ompl = plan(cost, task, sensitivities, s);
  s.lazy_edge_costs = true;
  const PlanResult lazy = plan(cost, task, sensitivities, s);
  ASSERT_EQ(ompl.status, lazy.status);
  EXPECT_EQ(ompl.tree_nodes, lazy.tree_nodes);
  EXPECT_EQ(ompl.edges_checked, lazy.edges_checked);
  EXPECT_EQ(ompl.planner_cost, lazy.planner_cost);
  EXPECT_EQ(ompl.cost, lazy.cost);
  ASSERT_EQ(ompl.path.poses.size(), lazy.path.poses.size());
  for (std::size_t i = 0; i < ompl.path.poses.size(); ++i) {
    EXPECT_EQ(ompl.path.poses[i].position, lazy.path.poses[i].position);
    EXPECT_EQ(ompl.path.poses[i].rotation.coeffs(), lazy.path.poses[i].rotation.coeffs());
  }
  EXPECT_LT(lazy.sweeps, ompl.sweeps);
  EXPECT_GT(lazy.edge_costs_skipped, 0);
}

TEST(Planner, LazyEdgeCostsGiveTheSamePlanAsOmplsRRTstar) {
  TwoWalls& w = two_walls();
  for (std::uint32_t seed : {3u, 4u})
    expect_same_plan_as_ompl(*w.cost, w.task, {1.0, 10.0}, quick(seed, 300));
}

TEST(Planner, LazyEdgeCostsGiveTheSamePlanAsOmplsRRTstarOnCube6) {
  const engine::Scene scene = engine::load_scene(engine::testing::bundled("scenes/cube6.json"));
  const engine::VoxelModel model(scene);
  const engine::DeformationCost cost(model);
  std::vector<double> truth;
  for (const auto& s : engine::ground_truth_sensitivities(scene)) truth.push_back(*s);
  const engine::DemonstrationTask task =
      engine::read_task(engine::testing::bundled("tasks/cube6-M1-H1.json"), scene);
  expect_same_plan_as_ompl(cost, task, truth, quick(1, 300));
}

// A rigid block beside the seam on A's side, in front of the walls: plans must never overlap it.
TEST(Planner, PlansNeverOverlapRigidObstacles) {
  nlohmann::json scene = engine::testing::minimal_scene_json();
  scene["name"] = "two-walls-block";
  scene["workspace"] = {{"min", {-0.5, -0.5, -0.5}}, {"max", {0.5, 0.5, 0.5}}};
  scene["voxel_size"] = 0.005;
  scene["start"] = {{"position", {0.35, 0, 0}}, {"axis", {-1, 0, 0}}};
  scene["objects"] = {box_object("A", {0, -0.155, 0}, {0.1, 0.3, 0.4}, 1.0),
                      box_object("B", {0, 0.155, 0}, {0.1, 0.3, 0.4}, 10.0)};
  scene["obstacles"] = {{{"name", "R"},
                         {"shape", {{"type", "box"}, {"size", {0.04, 0.03, 0.2}}}},
                         {"pose", {{"position", {0.15, -0.02, 0}}}}}};
  const engine::VoxelModel model(engine::testing::load_scene_json(scene, "block.json"));
  ASSERT_EQ(model.scene().obstacles.size(), 1u);
  const engine::DeformationCost cost(model);
  engine::DemonstrationTask task = two_walls().task;
  task.start = model.scene().start;
  const PlanResult r = plan(cost, task, {1.0, 10.0}, quick(5));
  ASSERT_NE(r.status, PlanStatus::kInvalidStart);
  if (r.status == PlanStatus::kSolved) {
    EXPECT_TRUE(cost.path(r.path.poses).valid);
    PunctureChecker fresh(cost);
    EXPECT_TRUE(fresh.check_path(r.path.poses, true).valid());
  } else {
    EXPECT_EQ(r.status, PlanStatus::kNoSolution) << r.failure;
  }
  // A start inside the block is invalid.
  task.start = engine::pose_from_axis({0.15, -0.02, 0}, {-1, 0, 0});
  EXPECT_EQ(plan(cost, task, {1.0, 10.0}, quick(5)).status, PlanStatus::kInvalidStart);
  // And the checker rejects a motion through it as rigid.
  PunctureChecker checker(cost);
  const engine::Pose a = engine::pose_from_axis({0.15, -0.2, 0}, {0, 1, 0});
  const engine::Pose b = engine::pose_from_axis({0.15, 0.2, 0}, {0, 1, 0});
  EXPECT_EQ(checker.extend(checker.reset(a), a, b).failure, TopologyFailure::kRigid);
}

TEST(Planner, RejectsBadArguments) {
  TwoWalls& w = two_walls();
  EXPECT_THROW(plan(*w.cost, w.task, {1.0}, quick(1)), std::invalid_argument);
  PlanSettings s = quick(1);
  s.time_limit = 0.0;
  EXPECT_THROW(plan(*w.cost, w.task, {1.0, 1.0}, s), std::invalid_argument);
  engine::DemonstrationTask bad = w.task;
  bad.start = engine::pose_from_axis({0.35, 0.2, 0}, {-1, 0, 0});  // across a plane
  EXPECT_EQ(plan(*w.cost, bad, {1.0, 1.0}, quick(1)).status, PlanStatus::kInvalidStart);
}

// Seed Sec. 5.1: with the true values (L 0.2, M 0.4, H 0.8) the planned paths deform no H face.
// cube6's seams are closed: every way in through an edge displaces material, and the cheapest
// leans into the less sensitive face, grazing the H face at most.
TEST(Planner, Cube6WithTrueValuesLeansIntoTheCheaperFace) {
  const engine::Scene scene = engine::load_scene(engine::testing::bundled("scenes/cube6.json"));
  const engine::VoxelModel model(scene);
  const engine::DeformationCost cost(model);
  std::vector<double> truth;
  for (const auto& s : engine::ground_truth_sensitivities(scene)) truth.push_back(*s);
  for (const char* name : {"cube6-L1-H1", "cube6-M1-H1"}) {
    const engine::DemonstrationTask task =
        engine::read_task(engine::testing::bundled(std::string("tasks/") + name + ".json"), scene);
    PlanSettings s = quick(7, 600);
    const PlanResult r = plan(cost, task, truth, s);
    ASSERT_EQ(r.status, PlanStatus::kSolved) << name << ": " << r.failure;
    double h = 0.0, other = 0.0;
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
      (scene.objects[i].class_label == "H" ? h : other) += r.features[i];
    }
    EXPECT_GE(h + other, 50 * std::pow(scene.voxel_size, 3)) << name;  // no open channel
    EXPECT_LT(h, 0.25 * other) << name;
    PunctureChecker fresh(cost);
    EXPECT_TRUE(fresh.check_path(r.path.poses, true).valid()) << name;
  }
}

// Informed RRT* and BIT* run under the same objective and checks: their plans are valid as a
// whole, lean into the cheaper wall, and repeat bit for bit with an iteration budget.
TEST(Planner, InformedRRTstarAndBITstarPlanValidRepeatablePaths) {
  TwoWalls& w = two_walls();
  for (const std::string kind : {"informed-rrtstar", "bitstar"}) {
    PlanSettings s = quick(1, kind == "bitstar" ? 200 : 600);
    s.planner = kind;
    const PlanResult a = plan(*w.cost, w.task, {1.0, 10.0}, s);
    ASSERT_EQ(a.status, PlanStatus::kSolved) << kind << ": " << a.failure;
    expect_rechecks(w, a);
    EXPECT_LT(a.features[1], 0.5 * a.features[0]) << kind;
    const PlanResult b = plan(*w.cost, w.task, {1.0, 10.0}, s);
    EXPECT_EQ(a.cost, b.cost) << kind;
    ASSERT_EQ(a.path.poses.size(), b.path.poses.size()) << kind;
    for (std::size_t i = 0; i < a.path.poses.size(); ++i) {
      EXPECT_EQ(a.path.poses[i].position, b.path.poses[i].position);
    }
  }
}

// Informed sampling changes nothing until a path exists (the same first solution as RRT*), then
// redraws samples that cannot lie on a cheaper path.
TEST(Planner, InformedSamplingStartsOnceAPathExists) {
  TwoWalls& w = two_walls();
  PlanSettings s = quick(2, 600);
  const PlanResult plain = plan(*w.cost, w.task, {1.0, 10.0}, s);
  s.planner = "informed-rrtstar";
  const PlanResult informed = plan(*w.cost, w.task, {1.0, 10.0}, s);
  ASSERT_EQ(plain.status, PlanStatus::kSolved) << plain.failure;
  ASSERT_EQ(informed.status, PlanStatus::kSolved) << informed.failure;
  ASSERT_FALSE(plain.best_cost_trace.empty());
  ASSERT_FALSE(informed.best_cost_trace.empty());
  EXPECT_EQ(plain.best_cost_trace.front().second, informed.best_cost_trace.front().second);
  EXPECT_EQ(plain.informed_rejections, 0);
  EXPECT_GT(informed.informed_rejections, 0);
}

// Every registered planner builds and runs under the same checks; an unknown name is refused
// before any planning, naming the registered ones.
TEST(Planner, EveryRegisteredPlannerBuildsAndRuns) {
  TwoWalls& w = two_walls();
  for (const PlannerInfo& p : registered_planners()) {
    // Seed 1: a second for BIT* here (its 150 edges cost 0.1-39 s across seeds 1-6, by how long
    // the edges its batches join are).
    PlanSettings s = quick(1, 150);
    s.planner = p.name;
    const PlanResult r = plan(*w.cost, w.task, {1.0, 10.0}, s);
    EXPECT_NE(r.status, PlanStatus::kInvalidStart) << p.name;
    EXPECT_GT(r.iterations, 0u) << p.name;
    EXPECT_GT(r.tree_nodes, 0u) << p.name;
    if (r.status == PlanStatus::kSolved) expect_rechecks(w, r);
  }
  PlanSettings s = quick(1);
  s.planner = "no-such-planner";
  try {
    plan(*w.cost, w.task, {1.0, 10.0}, s);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(planner_name_list()), std::string::npos) << e.what();
  }
}

TEST(Planner, RejectsBadPlannerSettings) {
  TwoWalls& w = two_walls();
  PlanSettings s = quick(1);
  s.corridor_fraction = 1.5;
  EXPECT_THROW(plan(*w.cost, w.task, {1.0, 1.0}, s), std::invalid_argument);
  s = quick(1);
  s.planner = "bitstar";
  s.goal_samples = 0;
  EXPECT_THROW(plan(*w.cost, w.task, {1.0, 1.0}, s), std::invalid_argument);
}

}  // namespace
}  // namespace sensei::planning
