#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "sensei/engine/deformation_cost.hpp"
#include "sensei/engine/scene_loader.hpp"
#include "test_scenes.hpp"

namespace sensei::engine {
namespace {

// Two slabs A (x in [-0.1, 0]) and B (x in [0, 0.1]) side by side, a wall far away, 1 cm voxels.
nlohmann::json two_slab_json() {
  nlohmann::json j = testing::minimal_scene_json();
  j["objects"] = {testing::box_object("A", {-0.05, 0, 0}, {0.1, 0.4, 0.4}, 0.2),
                  testing::box_object("B", {0.05, 0, 0}, {0.1, 0.4, 0.4}, 0.8)};
  j["obstacles"] = {{{"name", "wall"},
                     {"shape", {{"type", "box"}, {"size", {0.1, 0.1, 0.1}}}},
                     {"pose", {{"position", {0.0, 0.5, 0}}}}}};
  return j;
}

class DeformationCostTest : public ::testing::Test {
 protected:
  DeformationCostTest()
      : model_(testing::load_scene_json(two_slab_json(), "two-slab.json")), cost_(model_) {}
  // Probe (length 0.3) pushed along -z from above: tip from z = 0.3 to z = depth.
  std::vector<Pose> push_along_z(double x, double depth, int waypoints) const {
    std::vector<Pose> poses;
    for (int k = 0; k < waypoints; ++k) {
      const double tip = 0.3 + (depth - 0.3) * k / (waypoints - 1);
      poses.push_back(pose_from_axis({x, 0.001, tip + 0.15}, {0, 0, -1}));
    }
    return poses;
  }
  VoxelModel model_;
  DeformationCost cost_;
};

TEST_F(DeformationCostTest, ZeroInFreeSpace) {
  const auto c = cost_.configuration(pose_from_axis({0.5, 0.5, 0.5}, {1, 0, 0}));
  EXPECT_TRUE(c.valid);
  for (double f : c.features) EXPECT_EQ(f, 0.0);
  const auto path = cost_.path(
      {pose_from_axis({0.5, -0.5, 0.5}, {1, 0, 0}), pose_from_axis({-0.5, -0.5, 0.5}, {1, 0, 0})});
  EXPECT_TRUE(path.valid);
  for (double f : path.features) EXPECT_EQ(f, 0.0);
}

TEST_F(DeformationCostTest, ConfigurationCostIsTheOverlapVolume) {
  // Probe along x through both slabs entirely: 0.1 m of each.
  const auto c = cost_.configuration(pose_from_axis({0.0, 0.003, 0.004}, {1, 0, 0}));
  ASSERT_TRUE(c.valid);
  const double disc = M_PI * 0.01 * 0.01;
  EXPECT_NEAR(c.features[0], disc * 0.1, 0.5 * disc * 0.1);
  EXPECT_DOUBLE_EQ(c.features[0], c.features[1]);  // symmetric placement
}

TEST_F(DeformationCostTest, EachDisplacedVoxelIsCountedOnceHoweverFinelyThePathIsSampled) {
  const auto coarse = cost_.path(push_along_z(-0.05, 0.0, 2));
  const auto fine = cost_.path(push_along_z(-0.05, 0.0, 60));
  ASSERT_TRUE(coarse.valid);
  EXPECT_GT(coarse.features[0], 0.0);
  EXPECT_DOUBLE_EQ(coarse.features[0], fine.features[0]);
  // Going in, out and in again displaces nothing new: cost is a volume, not a dwell time.
  auto in_out_in = push_along_z(-0.05, 0.0, 2);
  in_out_in.push_back(in_out_in[0]);
  in_out_in.push_back(in_out_in[1]);
  in_out_in.push_back(in_out_in[1]);
  EXPECT_DOUBLE_EQ(cost_.path(in_out_in).features[0], coarse.features[0]);
  // Deeper goes further.
  EXPECT_GT(cost_.path(push_along_z(-0.05, -0.1, 2)).features[0], coarse.features[0]);
}

TEST_F(DeformationCostTest, LateralSweepDependsLittleOnSampling) {
  std::vector<Pose> two = {pose_from_axis({-0.08, -0.1, 0.0}, {0, 0, 1}),
                           pose_from_axis({-0.02, 0.1, 0.0}, {0, 0, 1})};
  std::vector<Pose> many;
  for (int k = 0; k <= 40; ++k) many.push_back(interpolate(two[0], two[1], k / 40.0));
  const double a = cost_.path(two).features[0], b = cost_.path(many).features[0];
  EXPECT_GT(a, 0);
  EXPECT_NEAR(a, b, 0.02 * a);
}

TEST_F(DeformationCostTest, AdditiveOverObjectsAndLinearInSensitivity) {
  // A path through both slabs: each object's feature equals what it gets alone.
  const std::vector<Pose> through = {pose_from_axis({-0.3, 0.002, 0.003}, {1, 0, 0}),
                                     pose_from_axis({0.3, 0.002, 0.003}, {1, 0, 0})};
  const auto both = cost_.path(through);
  nlohmann::json only_a = two_slab_json();
  only_a["objects"].erase(1);
  const VoxelModel model_a(testing::load_scene_json(only_a, "only-a.json"));
  const auto alone = DeformationCost(model_a).path(through);
  EXPECT_DOUBLE_EQ(both.features[0], alone.features[0]);
  EXPECT_GT(both.features[1], 0);
  // Cost = sum S_i V_i: linear in S, additive over objects.
  const std::vector<double> s = {0.2, 0.8}, s2 = {0.4, 1.6}, s_a = {0.2, 0.0}, s_b = {0.0, 0.8};
  const double cost = weighted_cost(both.features, s);
  EXPECT_DOUBLE_EQ(weighted_cost(both.features, s2), 2 * cost);
  EXPECT_DOUBLE_EQ(weighted_cost(both.features, s_a) + weighted_cost(both.features, s_b), cost);
}

TEST_F(DeformationCostTest, CullingChangesNoResult) {
  // Free-space culling is an optimisation only: with and without it, every feature is identical.
  const DeformationCost unculled(model_, DeformationCost::Culling::kNone);
  const std::vector<Pose> through = {pose_from_axis({-0.3, 0.002, 0.003}, {1, 0, 0}),
                                     pose_from_axis({0.3, 0.002, 0.003}, {1, 0, 0})};
  for (const auto& path : {through, push_along_z(-0.05, 0.0, 2), push_along_z(0.04, 0.01, 7)}) {
    EXPECT_EQ(unculled.path(path).features, cost_.path(path).features);
  }
  const Pose in_wall = pose_from_axis({0.0, 0.5, 0.0}, {0, 0, 1});
  EXPECT_FALSE(unculled.configuration(in_wall).valid);
}

// path() reuses one displaced set per thread: paths on another model of the same grid, on a model
// of another grid in between, and the same path again all cost what a tracker with a set of its
// own gives.
TEST_F(DeformationCostTest, PathsOnOtherModelsInBetweenChangeNoResult) {
  nlohmann::json shorter = two_slab_json();  // the same grid, B half as tall
  shorter["objects"][1]["shape"]["size"] = {0.1, 0.4, 0.2};
  const VoxelModel same_grid(testing::load_scene_json(shorter, "two-slab-shorter.json"));
  ASSERT_EQ(same_grid.grid().dims(), model_.grid().dims());
  nlohmann::json coarse = two_slab_json();
  coarse["voxel_size"] = 0.02;
  const VoxelModel other_grid(testing::load_scene_json(coarse, "two-slab-coarse.json"));
  ASSERT_NE(other_grid.grid().dims(), model_.grid().dims());
  const DeformationCost same_cost(same_grid), other_cost(other_grid);
  auto tracked = [](const DeformationCost& cost, const std::vector<Pose>& path) {
    PathFeatureTracker tracker(cost);
    tracker.start(path.front());
    for (std::size_t k = 1; k < path.size(); ++k) tracker.add(path[k]);
    return tracker.features();
  };
  const std::vector<Pose> a = push_along_z(-0.05, 0.0, 5), b = push_along_z(0.04, -0.05, 3);
  for (int round = 0; round < 2; ++round) {
    for (const auto* path : {&a, &b}) {
      EXPECT_EQ(cost_.path(*path).features, tracked(cost_, *path));
      EXPECT_EQ(same_cost.path(*path).features, tracked(same_cost, *path));
      EXPECT_EQ(other_cost.path(*path).features, tracked(other_cost, *path));
    }
  }
  EXPECT_NE(cost_.path(b).features, same_cost.path(b).features);  // B differs between the two
}

// motion() visits each step's cells only where they extend the row spans already visited; the
// cells it displaces must be exactly those of displacing every step's pose in turn.
TEST_F(DeformationCostTest, AMotionDisplacesExactlyTheCellsOfItsSteps) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const DeformationCost unculled(model_, DeformationCost::Culling::kNone);
  int touching = 0, invalid = 0;
  for (int trial = 0; trial < 300; ++trial) {
    // Tips near the slabs' shared face, axes within about 60 degrees of -z or of any axis, and
    // a motion of up to 0.1 m with a turn of up to about 0.6 rad.
    Eigen::Vector3d axis(0.6 * u(rng), 0.6 * u(rng), -1.0);
    if (trial % 3 == 1) axis = Eigen::Vector3d(1.0, 0.6 * u(rng), 0.6 * u(rng));
    if (trial % 3 == 2) axis = Eigen::Vector3d(u(rng), u(rng), u(rng));
    if (axis.norm() < 1e-3) continue;
    const Eigen::Vector3d tip(0.05 * u(rng), 0.25 * u(rng), 0.1 * u(rng));
    const Pose a = pose_from_axis(tip - 0.15 * axis.normalized(), axis);
    const Eigen::Vector3d bent = axis.normalized() + 0.6 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    const Eigen::Vector3d moved_tip = tip + 0.1 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    const Pose b = pose_from_axis(moved_tip - 0.15 * bent.normalized(), bent);
    for (const DeformationCost* cost : {static_cast<const DeformationCost*>(&cost_), &unculled}) {
      DisplacedVoxels swept(model_.grid()), stepped(model_.grid());
      const CostEvaluation motion = cost->motion(a, b, swept);
      const int steps = cost->steps_between(a, b);
      Features expected(model_.object_count(), 0.0);
      bool valid = true;
      for (int i = 1; i <= steps && valid; ++i) {
        const CostEvaluation e =
            cost->displace(i == steps ? b : interpolate(a, b, double(i) / steps), stepped);
        for (std::size_t o = 0; o < expected.size(); ++o) expected[o] += e.features[o];
        valid = e.valid;
      }
      ASSERT_EQ(motion.valid, valid) << trial;
      for (std::size_t o = 0; o < expected.size(); ++o) {  // summed per step: rounding differs
        EXPECT_NEAR(motion.features[o], expected[o], 1e-12 * (1 + expected[o])) << trial;
      }
      std::vector<std::uint32_t> got = swept.cells(), want = stepped.cells();
      std::sort(got.begin(), got.end());
      std::sort(want.begin(), want.end());
      ASSERT_EQ(got, want) << trial;
      touching += !got.empty();
      invalid += !valid;
    }
  }
  EXPECT_GT(touching, 200);  // most motions displace material
  EXPECT_GT(invalid, 0);     // and some reach the rigid wall
}

TEST_F(DeformationCostTest, DeformabilityScalesTheFeature) {
  nlohmann::json soft = two_slab_json();
  soft["objects"][0]["deformability"] = 0.5;
  const VoxelModel model_soft(testing::load_scene_json(soft, "soft.json"));
  const auto path = push_along_z(-0.05, 0.0, 2);
  EXPECT_DOUBLE_EQ(DeformationCost(model_soft).path(path).features[0],
                   0.5 * cost_.path(path).features[0]);
}

TEST_F(DeformationCostTest, RigidOverlapIsInvalidNotExpensive) {
  const Pose in_wall = pose_from_axis({0.0, 0.5, 0.0}, {0, 0, 1});
  const auto c = cost_.configuration(in_wall);
  EXPECT_FALSE(c.valid);
  EXPECT_EQ(c.rigid_obstacle, 0);
  const auto path = cost_.path({pose_from_axis({0.3, 0.5, 0.0}, {0, 0, 1}), in_wall});
  EXPECT_FALSE(path.valid);
}

TEST(DeformationCost, PlanarProbeOnPlanar5) {
  const VoxelModel model(load_scene(testing::bundled("scenes/planar5.json")));
  const DeformationCost cost(model);
  // At the start the L-block touches nothing.
  const auto start = cost.configuration(model.scene().start);
  EXPECT_TRUE(start.valid);
  for (double f : start.features) EXPECT_EQ(f, 0.0);
  // Centred on the divider it is invalid.
  EXPECT_FALSE(cost.configuration(planar_pose(0.6, 0.45, 0.0)).valid);
}

}  // namespace
}  // namespace sensei::engine
