// Organ scenes (learning/organ_scene.hpp) and Algorithm 2's free target rule: the generator is
// deterministic and writes closed meshes that touch their neighbours only, and the bundled organ
// scenes are its output; on such a scene (no enclosed cavity) the cavity rule finds nothing, the
// free rule (and auto) finds a demonstrable, balanced task whose leans agree for every touching
// pair and none for a pair a probe fits between (a free channel); the funnel's insertions end
// within the tolerance inside the planes; on organs6 a target with a channel beside the contact
// is drawn again; the lean payoff refuses tasks whose cheapest insertion deforms one organ more
// either way; a target region confines the targets; cube6 keeps its tasks bit for bit.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <variant>

#include "../engine/test_scenes.hpp"
#include "sensei/engine/deformation_cost.hpp"
#include "sensei/engine/error.hpp"
#include "sensei/engine/scene_loader.hpp"
#include "sensei/engine/task.hpp"
#include "sensei/learning/organ_scene.hpp"
#include "sensei/learning/task_generation.hpp"

namespace sensei::learning {
namespace {

namespace fs = std::filesystem;
using engine::Pose;

// Small organs, 1 cm voxels: voxelising and the SDFs take well under a second.
OrganSceneSettings small_organs(const std::string& name, OrganLayout layout, int organs) {
  OrganSceneSettings s;
  s.name = name;
  s.seed = 7;
  s.organs = organs;
  s.layout = layout;
  s.size_min = 0.22;
  s.size_max = 0.28;
  s.subdivisions = 3;
  s.voxel_size = 0.01;
  s.probe_length = 0.3;
  return s;
}

// Writes the scene and its meshes under the test's temporary folder and loads it.
engine::Scene write_and_load(const OrganScene& organs) {
  const fs::path dir = fs::path(engine::testing::temp_dir()) / organs.settings.name;
  fs::create_directories(dir / "meshes");
  for (const auto& organ : organs.organs) {
    std::ofstream(dir / "meshes" / organ_mesh_file(organs, organ)) << organ_obj(organ);
  }
  const fs::path file = dir / (organs.settings.name + ".json");
  std::ofstream(file) << organ_scene_json(organs, "meshes").dump(2);
  return engine::load_scene(file.string());
}

TEST(OrganScene, SameSettingsSameMeshesOtherSeedOtherMeshes) {
  const OrganSceneSettings s = small_organs("organs-seed", OrganLayout::kRing, 4);
  const OrganScene a = generate_organ_scene(s), b = generate_organ_scene(s);
  OrganSceneSettings other = s;
  other.seed = 8;
  const OrganScene c = generate_organ_scene(other);
  ASSERT_EQ(a.organs.size(), 4u);
  for (std::size_t i = 0; i < a.organs.size(); ++i) {
    EXPECT_EQ(organ_obj(a.organs[i]), organ_obj(b.organs[i]));
    EXPECT_NE(organ_obj(a.organs[i]), organ_obj(c.organs[i]));
  }
  EXPECT_EQ(organ_scene_json(a, "m").dump(), organ_scene_json(b, "m").dump());
  EXPECT_THROW(generate_organ_scene([] {
                 OrganSceneSettings bad;
                 bad.organs = 2;
                 return bad;
               }()),
               std::invalid_argument);
}

TEST(OrganScene, MeshesAreClosedAndOnlyNeighboursTouch) {
  const OrganScene organs =
      generate_organ_scene(small_organs("organs-ring", OrganLayout::kRing, 5));
  for (const auto& organ : organs.organs) {
    std::map<std::pair<int, int>, int> edges;
    for (const auto& t : organ.triangles) {
      for (int k = 0; k < 3; ++k) ++edges[{t[k], t[(k + 1) % 3]}];
    }
    for (const auto& [edge, count] : edges) {
      ASSERT_EQ(count, 1) << organ.name;  // each directed edge once: closed, consistently wound
      ASSERT_EQ(edges.count({edge.second, edge.first}), 1u) << organ.name;
    }
  }
  EXPECT_EQ(organs.contacts.size(), 5u);
  const engine::Scene scene = write_and_load(organs);  // the loader checks closedness
  const engine::VoxelModel model(scene);               // voxelisation refuses overlaps
  std::vector<std::pair<int, int>> adjacent;
  for (const auto& p : model.adjacency()) adjacent.emplace_back(p.a, p.b);
  std::sort(adjacent.begin(), adjacent.end());
  std::vector<std::pair<int, int>> contacts = organs.contacts;
  std::sort(contacts.begin(), contacts.end());
  EXPECT_EQ(adjacent, contacts);
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    EXPECT_EQ(scene.objects[i].class_label, organs.organs[i].class_label);
  }
  // The ring's hole is open above and below: a probe reaches its centre, so it is no cavity.
  const auto& grid = model.grid();
  EXPECT_TRUE(probe_reachable(model.environment_sdf(),
                              0.01)[grid.index(grid.cell_of(Eigen::Vector3d::Zero()))]);
}

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

TEST(OrganScene, TheBundledOrganScenesAreTheGeneratorsOutputByteForByte) {
  // build/app/sensei_organ_scene --assets assets, and --name organs8arc --seed 5 --organs 8
  // --layout arc: the bundled files are what the generator writes.
  OrganSceneSettings ring;
  OrganSceneSettings arc;
  arc.name = "organs8arc";
  arc.seed = 5;
  arc.organs = 8;
  arc.layout = OrganLayout::kArc;
  const fs::path assets = SENSEI_ASSETS_DIR;
  for (const OrganSceneSettings& settings : {ring, arc}) {
    SCOPED_TRACE(settings.name);
    const OrganScene organs = generate_organ_scene(settings);
    EXPECT_EQ(read_text(assets / "scenes" / (settings.name + ".json")),
              organ_scene_json(organs, "../meshes").dump(2) + "\n");
    for (const auto& organ : organs.organs) {
      EXPECT_EQ(read_text(assets / "meshes" / organ_mesh_file(organs, organ)), organ_obj(organ))
          << organ.name;
    }
  }
}

TEST(Organs6, ATargetWhoseGoalAPathReachesBesideTheContactIsDrawnAgain) {
  // The bundled organs6, M1-L1, the seed its first demo run drew. With the channel check off
  // the first target the other checks pass is the one whose goal RRT* under the truth reached
  // displacing nothing (tip 1.8 cm off the target, axis 13.6 degrees off): an insertion that
  // ends off the target passes beside the rounded contact, though none about the target does.
  const engine::Scene scene =
      engine::load_scene(std::string(SENSEI_ASSETS_DIR) + "/scenes/organs6.json");
  const engine::VoxelModel model(scene);
  const int m1 = scene.object_index("M1"), l1 = scene.object_index("L1");
  constexpr std::uint64_t kSeed = 4377375503872933018ull;
  TaskGenerationSettings unchecked;
  unchecked.free_channel_fraction = 0;
  unchecked.lean_ratio = 0;
  const GeneratedTask first = TaskGenerator(model, unchecked).generate(m1, l1, kSeed);
  const TaskGenerationSettings defaults;
  EXPECT_FALSE(free_channel_closed(model, first, defaults));
  const engine::DeformationCost cost(model);
  const engine::Features straight =
      cost.path({first.task.start, insertion_end(scene, first.task.start, first.task.target)})
          .features;
  const double need = defaults.free_channel_fraction * (straight[m1] + straight[l1]);
  int open_on_target = 0, open_off_target = 0;
  for_each_funnel_insertion(
      scene, first.task, first.direction, defaults, [&](const Pose& a, const Pose& b) {
        const auto r = cost.path({a, b});
        if (!r.valid || r.features[m1] + r.features[l1] >= need) return true;
        const double miss = (engine::probe_tip(scene, b) - first.task.target).norm();
        ++(miss > 1e-6 ? open_off_target : open_on_target);
        return true;
      });
  EXPECT_EQ(open_on_target, 0);
  EXPECT_GT(open_off_target, 0);
  // The checked generator draws on and keeps a target with no such channel.
  const GeneratedTask kept = TaskGenerator(model, defaults).generate(m1, l1, kSeed);
  EXPECT_GT(kept.tries, first.tries);
  EXPECT_NE(kept.task.target, first.task.target);
  EXPECT_TRUE(free_channel_closed(model, kept, defaults));
}

class OrganArc : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scene_ = std::make_unique<engine::Scene>(
        write_and_load(generate_organ_scene(small_organs("organs-arc", OrganLayout::kArc, 4))));
    model_ = std::make_unique<engine::VoxelModel>(*scene_);
  }
  static void TearDownTestSuite() {
    model_.reset();
    scene_.reset();
  }
  // Whether a probe fits between the pair: their voxels lie a probe diameter apart or more (the
  // arc's two end organs), so a path between them displaces next to nothing and no task can
  // make the expert choose.
  static bool probe_fits_between(const engine::AdjacentPair& pair) {
    return pair.gap >= 2 * std::get<engine::CylinderProbe>(scene_->probe).radius - 1e-9;
  }
  static std::unique_ptr<engine::Scene> scene_;
  static std::unique_ptr<engine::VoxelModel> model_;
};
std::unique_ptr<engine::Scene> OrganArc::scene_;
std::unique_ptr<engine::VoxelModel> OrganArc::model_;

TEST_F(OrganArc, TheCavityRuleFindsNothingWithoutAnEnclosedCavity) {
  ASSERT_FALSE(model_->adjacency().empty());
  TaskGenerationSettings settings;
  settings.target_rule = TargetRule::kCavity;
  settings.max_tries = 2000;
  TaskGenerator generator(*model_, settings);
  const auto& pair = model_->adjacency().front();
  try {
    generator.generate(pair.a, pair.b, 1);
    FAIL() << "expected InputError";
  } catch (const engine::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not inside"), std::string::npos) << e.what();
  }
}

TEST_F(OrganArc, TheFreeRuleGetsABalancedLeaningTaskForEveryTouchingPairAndNoneAcrossAFreeChannel) {
  int free_channels = 0;
  for (TargetRule rule : {TargetRule::kFree, TargetRule::kAuto}) {
    TaskGenerationSettings settings;
    settings.target_rule = rule;
    TaskGenerator generator(*model_, settings);
    InsideMap inside(model_->environment_sdf());
    for (const auto& pair : model_->adjacency()) {
      SCOPED_TRACE(std::string(target_rule_name(rule)) + " " + scene_->objects[pair.a].name + "-" +
                   scene_->objects[pair.b].name);
      if (probe_fits_between(pair)) {
        // Every target's funnel holds a straight insertion that ends within the tolerance and
        // displaces under a quarter of the straight insertion's volume. (The task this pair got
        // before insertions off the target were weighed: RRT* under the truth, seeds 1-4, reached
        // it displacing 0-5 cm^3 against the straight insertion's 10.)
        try {
          generator.generate(pair.a, pair.b, 5);
          ADD_FAILURE() << "expected no task";
        } catch (const engine::InputError& e) {
          EXPECT_NE(std::string(e.what()).find("(free channel)"), std::string::npos) << e.what();
        }
        ++free_channels;
        continue;
      }
      const GeneratedTask g = generator.generate(pair.a, pair.b, 5);
      EXPECT_EQ(g.rule, TargetRule::kFree);
      const TaskCheck check = check_task(*model_, g.task);
      ASSERT_TRUE(check.ok()) << check.problem;
      const double va = check.features[pair.a], vb = check.features[pair.b];
      EXPECT_GE(std::min(va, vb), settings.balance * std::max(va, vb));
      EXPECT_GT(std::min(va, vb), 0.0);
      // Leaning into either organ costs mostly that organ, at about equal totals: an oracle
      // planning under the truth leans into the less sensitive one.
      ASSERT_FALSE(g.lean_first.empty());
      EXPECT_TRUE(
          leans_agree({g.lean_first, g.lean_second}, pair.a, pair.b, settings.lean_symmetry));
      // The target: free, clear by the scaled clearance, within the scaled range, not inside.
      const TaskGenerator::Limits limits = generator.free_limits(pair.a, pair.b);
      EXPECT_DOUBLE_EQ(g.clearance, limits.clearance);
      EXPECT_LT(limits.clearance, settings.clearance);  // scaled below the cavity rule's
      EXPECT_GE(limits.clearance, 4 * 0.01 - 1e-12);    // at least four probe radii
      const auto& grid = model_->grid();
      EXPECT_GE(model_->environment_sdf().at(grid.cell_of(g.task.target)), limits.clearance);
      const double distance = (g.task.target - g.edge_point).norm();
      EXPECT_GE(distance, limits.range_min - 1e-9);
      EXPECT_LE(distance, limits.range_max + 1e-9);
      EXPECT_FALSE(inside.inside(g.task.target));
    }
  }
  EXPECT_EQ(free_channels, 2) << "the arc's two end organs, once per rule";
}

TEST_F(OrganArc, TheFunnelsInsertionsEndWithinTheToleranceInsideThePlanesAndMayStopEarly) {
  TaskGenerationSettings settings;
  settings.target_rule = TargetRule::kFree;
  TaskGenerator generator(*model_, settings);
  const auto& pair = model_->adjacency().front();
  ASSERT_FALSE(probe_fits_between(pair));
  const GeneratedTask g = generator.generate(pair.a, pair.b, 5);
  const double half_angle = settings.funnel_half_angle_deg * 3.14159265358979323846 / 180.0;
  int visited = 0, tilted = 0, off_target = 0;
  bool straight = false;
  for_each_funnel_insertion(
      *scene_, g.task, g.direction, settings, [&](const engine::Pose& a, const engine::Pose& b) {
        ++visited;
        EXPECT_TRUE(insertion_respects_planes(*scene_, g.task, a, b));
        const Eigen::Vector3d tip = engine::probe_tip(*scene_, b);
        const double miss = (tip - g.task.target).norm();
        EXPECT_LE(miss, g.task.tolerance + 1e-9);
        const Eigen::Vector3d axis = b.rotation * Eigen::Vector3d::UnitZ();
        const double tilt = std::acos(std::clamp(axis.dot(g.direction), -1.0, 1.0));
        EXPECT_LE(tilt, half_angle + 1e-9);
        EXPECT_NEAR((b.position - a.position).norm(),
                    (g.task.target - engine::probe_tip(*scene_, g.task.start)).norm(), 1e-9);
        if (tilt > 1e-6) ++tilted;
        if (miss > 1e-6) ++off_target;
        if (tilt < 1e-9 && miss < 1e-9) straight = true;
        return true;
      });
  EXPECT_TRUE(straight) << "the task's own straight insertion is one of them";
  EXPECT_GT(tilted, 0);
  EXPECT_GT(off_target, 0);
  int until_stopped = 0;
  for_each_funnel_insertion(
      *scene_, g.task, g.direction, settings,
      [&](const engine::Pose&, const engine::Pose&) { return ++until_stopped < 3; });
  EXPECT_EQ(until_stopped, 3);
  ASSERT_GT(visited, 3);
}

TEST_F(OrganArc, TheLeanPayoffRefusesTasksWhoseCheapestInsertionDeformsOneOrganEitherWay) {
  // Without the payoff check: find a task (a seed and a pair) whose cheapest insertion deforms
  // the same organ more whichever organ is taken as the less sensitive at ratio 2; at rounded
  // contacts a tilt towards the patch's rim displaces less of both, so such tasks exist (on this
  // scene, once the free channel check has refused the tasks a path could pass nearly free, one
  // of the 36 of seeds 1-12: H1-L2 at seed 11).
  TaskGenerationSettings without;
  without.target_rule = TargetRule::kFree;
  without.lean_ratio = 0;
  TaskGenerationSettings with = without;
  with.lean_ratio = 2;
  TaskGenerator unchecked(*model_, without), checked(*model_, with);
  int refused = 0, kept = 0;
  for (const auto& pair : model_->adjacency()) {
    if (probe_fits_between(pair)) continue;  // no task either way
    for (std::uint64_t seed = 9; seed <= 12; ++seed) {
      SCOPED_TRACE(scene_->objects[pair.a].name + "-" + scene_->objects[pair.b].name + " seed " +
                   std::to_string(seed));
      const GeneratedTask plain = unchecked.generate(pair.a, pair.b, seed);
      EXPECT_TRUE(plain.cheapest_first.empty());  // the check was off
      const CheapestInsertions c = cheapest_insertions(*model_, plain, without, 2.0);
      EXPECT_GT(c.evaluated, 1);
      const GeneratedTask g = checked.generate(pair.a, pair.b, seed);
      // The checked generator's task always pays off, and is the unchecked one exactly when
      // that one does: the check only refuses.
      ASSERT_FALSE(g.cheapest_first.empty());
      EXPECT_TRUE(lean_pays_off(cheapest_insertions(*model_, g, with, 2.0), pair.a, pair.b));
      if (lean_pays_off(c, pair.a, pair.b)) {
        ++kept;
        EXPECT_EQ(g.tries, plain.tries);
        EXPECT_EQ(g.task.target, plain.task.target);
      } else {
        ++refused;
        EXPECT_GT(g.tries, plain.tries);
      }
    }
  }
  EXPECT_GT(refused, 0) << "no task of this scene without the check failed it";
  EXPECT_GT(kept, 0);
}

TEST_F(OrganArc, TheLeanPayoffWeighsOnlyInsertionsTheFilterLetsThrough) {
  const auto& pair = model_->adjacency().front();
  TaskGenerationSettings settings;
  settings.target_rule = TargetRule::kFree;
  int asked = 0;
  const InsertionFilter none = [&asked](const engine::Pose&, const engine::Pose&) {
    ++asked;
    return false;
  };
  // No insertion a planner may take: nothing to weigh, no task, and the error says why.
  try {
    TaskGenerator(*model_, settings, none).generate(pair.a, pair.b, 1);
    FAIL() << "expected InputError";
  } catch (const engine::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("lean payoff"), std::string::npos) << e.what();
  }
  EXPECT_GT(asked, 0);
  // A filter that lets everything through is no filter: the same task.
  const InsertionFilter all = [](const engine::Pose&, const engine::Pose&) { return true; };
  const GeneratedTask a = TaskGenerator(*model_, settings, all).generate(pair.a, pair.b, 2);
  const GeneratedTask b = TaskGenerator(*model_, settings).generate(pair.a, pair.b, 2);
  EXPECT_EQ(a.tries, b.tries);
  EXPECT_EQ(a.task.target, b.task.target);
}

TEST_F(OrganArc, ATargetRegionHoldsEveryTargetAndOneOutOfRangeGivesNone) {
  const auto& pair = model_->adjacency().front();
  TaskGenerationSettings settings;
  settings.target_rule = TargetRule::kFree;
  const GeneratedTask free = TaskGenerator(*model_, settings).generate(pair.a, pair.b, 5);
  // A box around the free rule's target: every target drawn lies in it.
  Eigen::AlignedBox3d region(free.task.target - Eigen::Vector3d::Constant(0.03),
                             free.task.target + Eigen::Vector3d::Constant(0.03));
  settings.target_region = region;
  TaskGenerator in_region(*model_, settings);
  for (std::uint64_t seed : {1, 2, 3}) {
    const GeneratedTask g = in_region.generate(pair.a, pair.b, seed);
    EXPECT_TRUE(region.contains(g.task.target));
    EXPECT_TRUE(check_task(*model_, g.task).ok());
  }
  // A region far from the seam: no target, and the error says why.
  settings.target_region =
      Eigen::AlignedBox3d(Eigen::Vector3d::Constant(5.0), Eigen::Vector3d::Constant(5.1));
  settings.max_tries = 200;
  try {
    TaskGenerator(*model_, settings).generate(pair.a, pair.b, 1);
    FAIL() << "expected InputError";
  } catch (const engine::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("target region out of T_range"), std::string::npos)
        << e.what();
  }
  settings.target_region = Eigen::AlignedBox3d(Eigen::Vector3d::Ones(), Eigen::Vector3d::Zero());
  EXPECT_THROW(TaskGenerator(*model_, settings), engine::InputError);  // min > max
}

TEST(TargetRules, NamesRoundTrip) {
  for (TargetRule rule : {TargetRule::kAuto, TargetRule::kCavity, TargetRule::kFree}) {
    EXPECT_EQ(target_rule_from_name(target_rule_name(rule)), rule);
  }
  EXPECT_FALSE(target_rule_from_name("inside").has_value());
}

}  // namespace
}  // namespace sensei::learning
