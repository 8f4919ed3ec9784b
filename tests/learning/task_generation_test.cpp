// Algorithm 2 (seed Sec. 4.2) on cube6: generated targets are inside, clear and reachable, the
// funnel planes exclude third objects, the same seed gives the same task.

#include "sensei/learning/task_generation.hpp"

#include <gtest/gtest.h>

#include <memory>

#include "../engine/test_scenes.hpp"
#include "sensei/engine/error.hpp"
#include "sensei/engine/scene_loader.hpp"

namespace sensei::learning {
namespace {

using engine::testing::bundled;

// One cube6 model for the whole suite (voxelising and the SDFs take a few seconds).
class Cube6 : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scene_ = std::make_unique<engine::Scene>(engine::load_scene(bundled("scenes/cube6.json")));
    model_ = std::make_unique<engine::VoxelModel>(*scene_);
    generator_ = std::make_unique<TaskGenerator>(*model_);
  }
  static void TearDownTestSuite() {
    generator_.reset();
    model_.reset();
    scene_.reset();
  }
  static int index(const std::string& name) { return scene_->object_index(name); }

  static std::unique_ptr<engine::Scene> scene_;
  static std::unique_ptr<engine::VoxelModel> model_;
  static std::unique_ptr<TaskGenerator> generator_;
};
std::unique_ptr<engine::Scene> Cube6::scene_;
std::unique_ptr<engine::VoxelModel> Cube6::model_;
std::unique_ptr<TaskGenerator> Cube6::generator_;

TEST_F(Cube6, InsideMapSeparatesTheHollowFromTheOutside) {
  InsideMap map(model_->environment_sdf());
  EXPECT_TRUE(map.inside(Eigen::Vector3d(0, 0, 0)));
  EXPECT_TRUE(map.inside(Eigen::Vector3d(0.3, -0.35, 0.4)));
  EXPECT_FALSE(map.inside(Eigen::Vector3d(0.8, 0.8, 0.8)));
  EXPECT_FALSE(map.inside(Eigen::Vector3d(0.0, 0.0, 0.7)));
  EXPECT_FALSE(map.inside(Eigen::Vector3d(0.56, 0.0, 0.0)));  // in L1's material
  EXPECT_FALSE(map.inside(Eigen::Vector3d(5, 5, 5)));         // outside the grid
  // Labels are cached: asking again gives the same answers.
  EXPECT_TRUE(map.inside(Eigen::Vector3d(0, 0, 0)));
  EXPECT_FALSE(map.inside(Eigen::Vector3d(0.8, 0.8, 0.8)));
}

TEST_F(Cube6, GeneratedTasksAreInsideClearReachableAndFunnelled) {
  const auto& settings = generator_->settings();
  InsideMap map(model_->environment_sdf());
  const auto& grid = model_->grid();
  for (const auto& [a, b] : std::vector<std::pair<std::string, std::string>>{
           {"L1", "M1"}, {"M1", "H1"}, {"L2", "H2"}, {"M2", "L1"}}) {
    SCOPED_TRACE(a + "-" + b);
    const int o1 = index(a), o2 = index(b);
    const GeneratedTask g = generator_->generate(o1, o2, 11);
    const auto& task = g.task;
    EXPECT_EQ(task.pair.first, a);
    EXPECT_EQ(task.pair.second, b);
    EXPECT_GT(g.edge_candidates, 0);
    // The edge point lies on the seam: about as far from both objects, and close to both.
    const auto& sdf1 = model_->object_sdf(o1);
    const auto& sdf2 = model_->object_sdf(o2);
    const double e1 = sdf1.at(sdf1.geometry().cell_of(g.edge_point)),
                 e2 = sdf2.at(sdf2.geometry().cell_of(g.edge_point));
    EXPECT_LE(std::abs(e1 - e2), grid.resolution() + 1e-9);
    EXPECT_LT(std::max(e1, e2), scene_->adjacency_gap);
    // Target: T_range from the edge point, inside, at least T_clearance from every object.
    const double distance = (task.target - g.edge_point).norm();
    EXPECT_GE(distance, settings.range_min - 1e-9);
    EXPECT_LE(distance, settings.range_max + 1e-9);
    EXPECT_TRUE(map.inside(task.target));
    EXPECT_GE(model_->environment_sdf().at(grid.cell_of(task.target)), settings.clearance);
    // The start is outside.
    EXPECT_FALSE(map.inside(engine::probe_tip(*scene_, task.start)));
    // Demonstrable: the straight insertion keeps to the funnel, touches no rigid voxel, reaches
    // the target and deforms no third object.
    const TaskCheck check = check_task(*model_, task);
    EXPECT_TRUE(check.ok()) << check.problem;
    EXPECT_TRUE(check.start_free && check.respects_planes && check.rigid_free &&
                check.reaches_target && check.excludes_others);
    for (int j = 0; j < static_cast<int>(scene_->objects.size()); ++j) {
      if (j == o1 || j == o2) continue;
      EXPECT_EQ(check.features[j], 0.0) << scene_->objects[j].name;
      EXPECT_TRUE(planes_exclude_object(*model_, j, task.planes, 0.01));
    }
    // The pair's objects are reachable inside the funnel (the planes do not exclude them).
    EXPECT_FALSE(planes_exclude_object(*model_, o1, task.planes, 0.0));
    EXPECT_FALSE(planes_exclude_object(*model_, o2, task.planes, 0.0));
    // Balanced: the closed seam makes the straight insertion displace both, neither more than
    // twice the other, so that the expert's lean decides.
    EXPECT_GT(check.features[o1], 0.0);
    EXPECT_GE(std::min(check.features[o1], check.features[o2]),
              settings.balance * std::max(check.features[o1], check.features[o2]));
    // Leaning into either object displaces mostly that one, at about the same total volume, so
    // the cheaper way in is the one that leans into the less sensitive object.
    ASSERT_EQ(g.lean_first.size(), scene_->objects.size());
    ASSERT_EQ(g.lean_second.size(), scene_->objects.size());
    EXPECT_GE(g.lean_first[o1], 2 * g.lean_first[o2]);
    EXPECT_GE(g.lean_second[o2], 2 * g.lean_second[o1]);
    const double lean1 = g.lean_first[o1] + g.lean_first[o2];
    const double lean2 = g.lean_second[o1] + g.lean_second[o2];
    EXPECT_LE(std::max(lean1, lean2), settings.lean_symmetry * std::min(lean1, lean2));
    const auto again = lean_insertions(*model_, task, g.edge_point,
                                       settings.lean_shift_radii * 0.01);  // 1 cm radius
    ASSERT_TRUE(again.has_value());
    EXPECT_EQ(again->first, g.lean_first);
    EXPECT_EQ(again->second, g.lean_second);
    // It is a valid sensei-task v1 file that reads back exactly as written (so a recording of it
    // replays from the same start pose, bit for bit).
    const std::string text = engine::format_task(task, *scene_);
    const auto reread = engine::task_from_json(nlohmann::json::parse(text), "generated", *scene_);
    EXPECT_EQ(engine::format_task(reread, *scene_), text);
    EXPECT_EQ(reread.start.position, task.start.position);
    EXPECT_EQ(reread.start.rotation.coeffs(), task.start.rotation.coeffs());
  }
}

TEST_F(Cube6, TheLeanCheckRejectsTasksWhoseLeansCostUnequally) {
  // Without the check, some balanced tasks at the top edge (H1 over M1) tilt their axis so that
  // leaning into one face runs the probe along it for far longer than leaning into the other.
  TaskGenerationSettings off = generator_->settings();
  off.lean_shift_radii = 0;
  TaskGenerator unchecked(*model_, off);
  const int m1 = index("M1"), h1 = index("H1");
  int rejected = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const GeneratedTask g = unchecked.generate(m1, h1, seed);
    EXPECT_TRUE(g.lean_first.empty());
    const auto leans = lean_insertions(*model_, g.task, g.edge_point, 0.015);
    ASSERT_TRUE(leans.has_value());
    rejected += leans_agree(*leans, m1, h1, generator_->settings().lean_symmetry) ? 0 : 1;
  }
  EXPECT_GT(rejected, 0);
  // A symmetry of exactly 1 accepts only equal totals, which the voxel grid all but never gives.
  TaskGenerationSettings strict = generator_->settings();
  strict.lean_symmetry = 1.0;
  strict.max_tries = 300;
  EXPECT_THROW(TaskGenerator(*model_, strict).generate(m1, h1, 1), engine::InputError);
  strict.lean_symmetry = 0.5;
  EXPECT_THROW(TaskGenerator(*model_, strict), engine::InputError);
}

TEST_F(Cube6, EveryAdjacentPairGetsADemonstrableTask) {
  // Active learning may ask for any of the 12 adjacent pairs, in either order.
  ASSERT_EQ(model_->adjacency().size(), 12u);
  for (const auto& pair : model_->adjacency()) {
    for (const auto& [o1, o2] : {std::pair<int, int>{pair.a, pair.b}, {pair.b, pair.a}}) {
      SCOPED_TRACE(scene_->objects[o1].name + "-" + scene_->objects[o2].name);
      const GeneratedTask g = generator_->generate(o1, o2, 1);
      EXPECT_TRUE(check_task(*model_, g.task).ok());
      EXPECT_LE(g.tries, generator_->settings().max_tries);
    }
  }
}

TEST_F(Cube6, ActiveLearningWithAGroundTruthOracleGetsATaskForEveryQuestion) {
  // Algorithm 1 on cube6's own adjacency, answered from the scene's ground truth, each question
  // turned into a task by Algorithm 2 (one seed per question): the pipeline of `sensei active`
  // without the expert.
  const AdjacencyGraph adjacency = adjacency_graph(*model_);
  ASSERT_EQ(adjacency.pairs().size(), 12u);
  std::vector<double> truth;
  for (const auto& o : scene_->objects) truth.push_back(*o.sensitivity);
  const auto oracle = sensitivity_oracle(truth);
  DemonstrationCollector collector(adjacency, {false, 2});
  std::uint64_t question = 0;
  while (const auto pair = collector.next()) {
    const GeneratedTask g = generator_->generate(pair->a, pair->b, 100 + question++);
    EXPECT_EQ(g.task.pair.first, scene_->objects[pair->a].name);
    EXPECT_TRUE(check_task(*model_, g.task).ok());
    collector.record(oracle(pair->a, pair->b));
  }
  EXPECT_GE(collector.asked().size(), 8u);
  EXPECT_LE(collector.asked().size(), 10u);
  const Ranking ranking = collector.ranking();
  EXPECT_TRUE(ranking.complete);
  ASSERT_EQ(ranking.levels.size(), 3u);
  for (int d = 0; d < 3; ++d) {
    for (int o : ranking.levels[d])
      EXPECT_EQ(scene_->objects[o].class_label, "LMH"[d] + std::string());
  }
}

TEST_F(Cube6, SameSeedSameTaskOtherSeedOtherTask) {
  const int l1 = index("L1"), h1 = index("H1");
  const std::string first = engine::format_task(generator_->generate(l1, h1, 5).task, *scene_);
  // A fresh generator (fresh inside labels) gives the same text.
  TaskGenerator other(*model_);
  EXPECT_EQ(engine::format_task(other.generate(l1, h1, 5).task, *scene_), first);
  EXPECT_EQ(engine::format_task(generator_->generate(l1, h1, 5).task, *scene_), first);
  EXPECT_NE(engine::format_task(generator_->generate(l1, h1, 6).task, *scene_), first);
}

TEST_F(Cube6, TheHollowIsEnclosedAgainstTheProbeTheOutsideIsNot) {
  const auto& sdf = model_->environment_sdf();
  const auto& grid = model_->grid();
  const std::vector<std::uint8_t> reached = probe_reachable(sdf, 0.01);
  EXPECT_FALSE(reached[grid.index(grid.cell_of(Eigen::Vector3d(0, 0, 0)))]);
  EXPECT_FALSE(reached[grid.index(grid.cell_of(Eigen::Vector3d(0.3, -0.35, 0.4)))]);
  EXPECT_TRUE(reached[grid.index(grid.cell_of(Eigen::Vector3d(0.63, 0.63, 0.63)))]);  // outside
  EXPECT_TRUE(reached[grid.index(grid.cell_of(Eigen::Vector3d(0.0, 0.0, 0.65)))]);
}

TEST_F(Cube6, TheAutoRuleIsTheCavityRuleBitForBit) {
  TaskGenerationSettings cavity;
  cavity.target_rule = TargetRule::kCavity;
  TaskGenerator generator(*model_, cavity);
  for (const auto& [a, b] :
       std::vector<std::pair<std::string, std::string>>{{"L1", "M1"}, {"H2", "M2"}}) {
    SCOPED_TRACE(a + "-" + b);
    const GeneratedTask automatic = generator_->generate(index(a), index(b), 4);
    const GeneratedTask explicit_cavity = generator.generate(index(a), index(b), 4);
    EXPECT_EQ(automatic.rule, TargetRule::kCavity);
    EXPECT_EQ(automatic.tries, explicit_cavity.tries);
    EXPECT_EQ(engine::format_task(automatic.task, *scene_),
              engine::format_task(explicit_cavity.task, *scene_));
  }
}

TEST_F(Cube6, TheLeanPayoffKeepsEveryTaskOfTheMitredSeams) {
  // On cube6's flat mitred seams the cheapest insertion leans into whichever face is taken as
  // the less sensitive, so the payoff check refuses none of its tasks: the same bytes without it.
  TaskGenerationSettings without;
  without.lean_ratio = 0;
  TaskGenerator unchecked(*model_, without);
  for (const auto& [a, b] :
       std::vector<std::pair<std::string, std::string>>{{"L1", "M1"}, {"M2", "H1"}}) {
    SCOPED_TRACE(a + "-" + b);
    const GeneratedTask checked = generator_->generate(index(a), index(b), 3);
    const GeneratedTask plain = unchecked.generate(index(a), index(b), 3);
    EXPECT_EQ(checked.tries, plain.tries);
    EXPECT_EQ(engine::format_task(checked.task, *scene_), engine::format_task(plain.task, *scene_));
    ASSERT_FALSE(checked.cheapest_first.empty());
    EXPECT_GE(checked.cheapest_first[index(a)], 2 * checked.cheapest_first[index(b)]);
    EXPECT_GE(checked.cheapest_second[index(b)], 2 * checked.cheapest_second[index(a)]);
  }
}

TEST_F(Cube6, OppositeFacesHaveNoSeam) {
  try {
    generator_->generate(index("L1"), index("L2"), 1);
    FAIL() << "expected InputError";
  } catch (const engine::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("L1, L2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not adjacent"), std::string::npos) << e.what();
  }
}

TEST_F(Cube6, ImpossibleClearanceGivesUpAfterBoundedTriesNamingThePair) {
  TaskGenerationSettings settings;
  settings.clearance = 0.6;  // more than the hollow's half-width
  settings.max_tries = 50;
  TaskGenerator generator(*model_, settings);
  try {
    generator.generate(index("M2"), index("H1"), 1);
    FAIL() << "expected InputError";
  } catch (const engine::InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("M2, H1"), std::string::npos) << what;
    EXPECT_NE(what.find("50 tries"), std::string::npos) << what;
  }
}

TEST_F(Cube6, BadSettingsAndPairsAreInputErrors) {
  TaskGenerationSettings settings;
  settings.range_min = 0.3;
  settings.range_max = 0.1;
  EXPECT_THROW(TaskGenerator(*model_, settings), engine::InputError);
  EXPECT_THROW(generator_->generate(0, 0, 1), engine::InputError);
  EXPECT_THROW(generator_->generate(0, 17, 1), engine::InputError);
}

TEST_F(Cube6, NoPlanesExcludeNothing) {
  EXPECT_FALSE(planes_exclude_object(*model_, 0, {}, 0.01));
  // A plane whose allowed side is far from H1 (z < 0.2) excludes it but not H2.
  const std::vector<engine::CollisionPlane> below = {
      {Eigen::Vector3d(0, 0, 0.2), Eigen::Vector3d(0, 0, -1)}};
  EXPECT_TRUE(planes_exclude_object(*model_, index("H1"), below, 0.01));
  EXPECT_FALSE(planes_exclude_object(*model_, index("H2"), below, 0.01));
}

TEST(TaskGeneration, AClosedBoxOfOtherProportionsAndClassesGetsBalancedTasksForEveryPair) {
  const engine::Scene scene = engine::testing::load_scene_json(
      engine::testing::closed_box_json(
          {0.35, 0.28, 0.22}, 0.08, 0.003,
          {{"H", 0.8}, {"M", 0.4}, {"L", 0.2}, {"H", 0.8}, {"M", 0.4}, {"L", 0.2}}),
      "closed-box-tasks.json");
  const engine::VoxelModel model(scene);
  TaskGenerator generator(model);
  ASSERT_EQ(model.adjacency().size(), 12u);
  for (const auto& pair : model.adjacency()) {
    SCOPED_TRACE(scene.objects[pair.a].name + "-" + scene.objects[pair.b].name);
    const GeneratedTask g = generator.generate(pair.a, pair.b, 3);
    const TaskCheck check = check_task(model, g.task);
    ASSERT_TRUE(check.ok()) << check.problem;
    const double va = check.features[pair.a], vb = check.features[pair.b];
    EXPECT_GT(std::min(va, vb), 0.0);
    EXPECT_GE(std::min(va, vb), 0.5 * std::max(va, vb));
  }
}

TEST(TaskGeneration, PlanarScenesAreRejectedClearly) {
  const engine::Scene scene = engine::load_scene(bundled("scenes/planar5.json"));
  const engine::VoxelModel model(scene);
  EXPECT_THROW(TaskGenerator generator(model), engine::InputError);
}

}  // namespace
}  // namespace sensei::learning
