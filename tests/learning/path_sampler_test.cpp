#include "sensei/learning/path_sampler.hpp"

#include <gtest/gtest.h>

#include <set>

#include "../engine/test_scenes.hpp"
#include "sensei/engine/collision_planes.hpp"
#include "sensei/engine/deformation_cost.hpp"
#include "sensei/engine/voxel_model.hpp"

namespace sensei::learning {
namespace {

using engine::Pose;
namespace t = engine::testing;

// A straight 5DoF push along -x from x = 0.8 to x = 0.2 (probe length 0.3).
std::vector<Pose> straight_push(int poses) {
  std::vector<Pose> out;
  for (int i = 0; i < poses; ++i) {
    const double x = 0.8 - 0.6 * i / (poses - 1);
    out.push_back(engine::pose_from_axis({x, 0, 0}, {-1, 0, 0}));
  }
  return out;
}

TEST(ResamplePath, KeepsTheEndsAndSpacesWaypointsEvenly) {
  // Uneven input: 3 poses bunched at the start, then one far away; plus a repeated pose.
  std::vector<Pose> in = straight_push(5);
  in.insert(in.begin() + 1, in[0]);
  const auto out = resample_path(in, 7, 0.15);
  ASSERT_EQ(out.size(), 7u);
  EXPECT_EQ(out.front().position, in.front().position);
  EXPECT_EQ(out.back().position, in.back().position);
  for (int i = 1; i < 7; ++i) {
    EXPECT_NEAR((out[i].position - out[i - 1].position).norm(), 0.1, 1e-12);
  }
  // A path without length: copies of its pose.
  const auto still = resample_path({in[0], in[0]}, 4, 0.15);
  ASSERT_EQ(still.size(), 4u);
  EXPECT_EQ(still[3].position, in[0].position);
}

TEST(PathSampler, EndsStayFixedAndTheSeedsDecide) {
  const engine::Scene scene = t::load_scene_json(t::minimal_scene_json());
  SamplerSettings settings;
  settings.waypoints = 12;
  settings.seed = 7;
  const PathSampler sampler(scene, settings);
  const auto waypoints = resample_path(straight_push(2), 12, 0.15);
  const SampledPath a = sampler.sample(waypoints, {}, 0, 0, 3);
  const SampledPath b = sampler.sample(waypoints, {}, 0, 0, 3);
  const SampledPath other_sample = sampler.sample(waypoints, {}, 0, 0, 4);
  const SampledPath other_demo = sampler.sample(waypoints, {}, 1, 0, 3);
  ASSERT_FALSE(a.failed);
  ASSERT_EQ(a.poses.size(), 12u);
  EXPECT_EQ(a.poses.front().position, waypoints.front().position);
  EXPECT_EQ(a.poses.back().position, waypoints.back().position);
  EXPECT_TRUE(a.poses.back().rotation.isApprox(waypoints.back().rotation));
  EXPECT_NE(a.poses[5].position, waypoints[5].position);
  for (int i = 0; i < 12; ++i) EXPECT_EQ(a.poses[i].position, b.poses[i].position);
  EXPECT_NE(a.poses[5].position, other_sample.poses[5].position);
  EXPECT_NE(a.poses[5].position, other_demo.poses[5].position);

  // Per-DOF scales: no z noise and no tilt keeps every waypoint in z = 0 with the same axis.
  settings.stddev = {0.05, 0.05, 0.0, 0.0, 0.0};
  const PathSampler flat(scene, settings);
  const SampledPath f = flat.sample(waypoints, {}, 0, 0, 0);
  for (const auto& p : f.poses) {
    EXPECT_EQ(p.position.z(), 0.0);
    EXPECT_NEAR((p.rotation * Eigen::Vector3d::UnitZ() - Eigen::Vector3d(-1, 0, 0)).norm(), 0,
                1e-12);
  }
  EXPECT_THROW(PathSampler(scene,
                           [] {
                             SamplerSettings s;
                             s.stddev = {0.1, 0.1};
                             return s;
                           }()),
               std::invalid_argument);
}

TEST(PathSampler, SamplesCrossingAPlaneOrLeavingTheWorkspaceAreRedrawnAndCounted) {
  const engine::Scene scene = t::load_scene_json(t::minimal_scene_json());
  SamplerSettings settings;
  settings.waypoints = 15;
  settings.stddev = {0.02, 0.05, 0.02, 0.05, 0.05};
  const PathSampler sampler(scene, settings);
  const auto waypoints = resample_path(straight_push(2), 15, 0.15);
  // A funnel |y| <= 3 cm: y noise of 5 cm often crosses it.
  const std::vector<engine::CollisionPlane> planes = {{{0, 0.03, 0}, {0, -1, 0}},
                                                      {{0, -0.03, 0}, {0, 1, 0}}};
  long redraws = 0;
  for (int l = 0; l < 20; ++l) {
    const SampledPath s = sampler.sample(waypoints, planes, 0, 0, l);
    ASSERT_FALSE(s.failed);
    redraws += s.redraws;
    EXPECT_EQ(sampler.rejection(s.poses, planes), "");
    for (const auto& p : s.poses)
      EXPECT_TRUE(engine::probe_respects_planes(scene.probe, p, planes));
  }
  EXPECT_GT(redraws, 0);

  // The workspace ends at x = 1: a path hugging it leaves it with large x noise.
  std::vector<Pose> edge = waypoints;
  for (auto& p : edge) p.position.x() = 0.99;
  EXPECT_NE(
      sampler.rejection({edge[0], engine::pose_from_axis({1.2, 0, 0}, {-1, 0, 0}), edge[2]}, {}),
      "");
  settings.stddev = {0.5, 0, 0, 0, 0};
  settings.max_redraws = 3;
  const PathSampler wild(scene, settings);
  int failed = 0;
  for (int l = 0; l < 10; ++l) {
    const SampledPath s = wild.sample(edge, {}, 0, 0, l);
    if (s.failed) {
      ++failed;
      EXPECT_EQ(s.redraws, 3);
      EXPECT_TRUE(s.poses.empty());
      EXPECT_NE(s.last_rejection.find("workspace"), std::string::npos);
    }
  }
  EXPECT_GT(failed, 0);
}

TEST(PathSampler, SamplesTouchingARigidObstacleAreRedrawn) {
  nlohmann::json doc = t::minimal_scene_json();
  // A rigid post just beside the straight path at y = 4 cm.
  doc["obstacles"] = {{{"name", "post"},
                       {"shape", {{"type", "box"}, {"size", {0.05, 0.04, 0.4}}}},
                       {"pose", {{"position", {0.5, 0.055, 0}}}}}};
  const engine::Scene scene = t::load_scene_json(doc, "post.json");
  const engine::VoxelModel model(scene);
  SamplerSettings settings;
  settings.waypoints = 15;
  settings.stddev = {0.0, 0.04, 0.0, 0.0, 0.0};
  const PathSampler checked(scene, settings, &model);
  const PathSampler unchecked(scene, settings);
  const auto waypoints = resample_path(straight_push(2), 15, 0.15);
  const engine::DeformationCost cost(model);
  long redraws = 0;
  int unchecked_hits = 0;
  for (int l = 0; l < 30; ++l) {
    const SampledPath s = checked.sample(waypoints, {}, 0, 0, l);
    ASSERT_FALSE(s.failed);
    EXPECT_TRUE(cost.path(s.poses).valid);
    redraws += s.redraws;
    if (!cost.path(unchecked.sample(waypoints, {}, 0, 0, l).poses).valid) ++unchecked_hits;
  }
  EXPECT_GT(unchecked_hits, 0);
  EXPECT_GT(redraws, 0);
}

TEST(SampleSeed, DiffersInEveryArgument) {
  std::set<std::uint64_t> seen;
  for (std::uint64_t s = 0; s < 3; ++s)
    for (std::uint64_t d = 0; d < 3; ++d)
      for (std::uint64_t r = 0; r < 3; ++r)
        for (std::uint64_t l = 0; l < 3; ++l) seen.insert(sample_seed(s, d, r, l));
  EXPECT_EQ(seen.size(), 81u);
}

}  // namespace
}  // namespace sensei::learning
