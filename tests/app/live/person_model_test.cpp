// The person-model expert's device: it reaches the target of a bundled cube6 task and of a
// tilted task by keys alone, its recordings replay bit for bit, and its draws follow its seed.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "../../engine/test_scenes.hpp"
#include "sensei/app/capture/recording.hpp"
#include "sensei/app/live/input_config.hpp"
#include "sensei/app/live/person_model.hpp"
#include "sensei/app/live/probe_controls.hpp"
#include "sensei/app/option_error.hpp"
#include "sensei/engine/deformation_cost.hpp"
#include "sensei/engine/scene_loader.hpp"
#include "sensei/engine/task.hpp"
#include "sensei/engine/voxel_model.hpp"

namespace sensei::app::live {
using method::ExpertResult;
using method::OracleExpert;
using method::OraclePlan;
using method::OracleSettings;
using method::PersonModelSettings;
namespace {

using capture::Demonstration;
using engine::Pose;

// The pose whose tip is at `tip` with the shaft along `axis` (cylinder probe of `length`).
Pose pose_with_tip(const Eigen::Vector3d& tip, const Eigen::Vector3d& axis, double length) {
  const Eigen::Vector3d a = axis.normalized();
  return engine::pose_from_axis(tip - 0.5 * length * a, a);
}

double probe_length(const engine::Scene& scene) {
  return std::get<engine::CylinderProbe>(scene.probe).length;
}

const engine::Scene& cube6() {
  static const engine::Scene scene =
      engine::load_scene(engine::testing::bundled("scenes/cube6.json"));
  return scene;
}

// Two 0.2 m boxes of 2 cm voxels with a 0.3 m probe: quick to simulate and voxelise.
const engine::Scene& box_scene() {
  static const engine::Scene scene = [] {
    nlohmann::json s = engine::testing::minimal_scene_json();
    s["voxel_size"] = 0.02;
    s["objects"] = {engine::testing::box_object("A", {-0.3, 0, 0}, {0.2, 0.2, 0.2}, 2.0),
                    engine::testing::box_object("B", {0.3, 0, 0}, {0.2, 0.2, 0.2}, 50.0)};
    return engine::testing::load_scene_json(s, "person-boxes.json");
  }();
  return scene;
}

// A task in the box scene whose start axis is tilted 20 degrees below the horizontal and 11
// degrees sideways; the target sits inside box B, reached along -x.
engine::DemonstrationTask tilted_task() {
  engine::DemonstrationTask task;
  task.name = "boxes-tilted";
  task.scene = box_scene().name;
  task.pair = {"A", "B"};
  const Eigen::Vector3d axis = Eigen::Vector3d(-1, -0.2, -0.38).normalized();
  task.start = pose_with_tip({0.5, 0.04, 0.07}, axis, probe_length(box_scene()));
  task.target = {0.32, 0.0, 0.0};
  task.tolerance = 0.01;
  return task;
}

// A plan for the tilted task that turns the shaft level while the tip goes in.
std::vector<Pose> tilted_plan(const engine::DemonstrationTask& task) {
  const double length = probe_length(box_scene());
  return {task.start, pose_with_tip({0.43, 0.01, 0.02}, {-1, -0.05, -0.15}, length),
          pose_with_tip(task.target, {-1, 0, 0}, length)};
}

// For cube6-L1-M1: along the start axis with a slight lean half way.
std::vector<Pose> cube6_plan(const engine::DemonstrationTask& task) {
  const double length = probe_length(cube6());
  const Eigen::Vector3d axis = task.start.rotation * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d tip0 = engine::probe_tip(cube6(), task.start);
  const Eigen::Vector3d mid = 0.5 * (tip0 + task.target) + Eigen::Vector3d(0.004, -0.004, 0.0);
  const Eigen::Vector3d leaned = Eigen::AngleAxisd(0.03, Eigen::Vector3d::UnitZ()) * axis;
  return {task.start, pose_with_tip(mid, leaned, length), pose_with_tip(task.target, axis, length)};
}

// What the person model follows: the task and the oracle's plan in a scene.
struct Take {
  const engine::Scene& scene;
  const engine::DemonstrationTask& task;
  const std::vector<Pose>& plan;
};
Demonstration record(const Take& take, const PersonModelSettings& settings, const std::string& name,
                     int question = 1, PersonTakeStats* stats = nullptr) {
  const engine::Scene& scene = take.scene;
  const engine::DemonstrationTask& task = take.task;
  const std::vector<Pose>& plan = take.plan;
  PersonModelDevice device(scene, task, plan, settings, question);
  const std::string out = ::testing::TempDir() + "/" + name;
  Demonstration demo =
      capture::record_demonstration(scene, task, device, out, true, settings.give_up + 1.0);
  if (stats) *stats = device.stats();
  return demo;
}

// Every recorded command is command_from_deflection of a deflection in {-1, 0, 1}^6 at the pose
// before it (probe frame, the default gains): keys, nothing else.
void expect_only_key_deflections(const engine::Scene& scene, const engine::DemonstrationTask& task,
                                 const Demonstration& demo) {
  ASSERT_FALSE(demo.steps.empty());
  const live::InputConfig config = live::InputConfig::defaults(live::ControlFrame::kProbe);
  // The recorder simulates the task as written (its axis normalised again), so the first step
  // starts from that start pose.
  Pose before =
      engine::task_from_json(nlohmann::json::parse(demo.task_json), task.name, scene).start;
  int mismatches = 0;
  for (std::size_t k = 0; k < demo.steps.size(); ++k) {
    const capture::InputCommand& c = demo.steps[k].command;
    bool found = false;
    for (int code = 0; code < 729 && !found; ++code) {
      live::Deflection d{};
      for (int i = 0, rest = code; i < 6; ++i, rest /= 3) d[i] = rest % 3 - 1.0;
      const capture::InputCommand e = live::command_from_deflection(
          scene, before, d, config.linear_gain, config.angular_gain, live::ControlFrame::kProbe);
      found = e.velocity == c.velocity && e.angular == c.angular;
    }
    if (!found && ++mismatches <= 3) ADD_FAILURE() << "step " << k << " is no key deflection";
    before = demo.steps[k].pose;
  }
  EXPECT_EQ(mismatches, 0);
}

bool same_recording(const Demonstration& a, const Demonstration& b) {
  if (a.steps.size() != b.steps.size()) return false;
  for (std::size_t k = 0; k < a.steps.size(); ++k) {
    if (a.steps[k].command.velocity != b.steps[k].command.velocity ||
        a.steps[k].command.angular != b.steps[k].command.angular ||
        !capture::same_pose_bits(a.steps[k].pose, b.steps[k].pose))
      return false;
  }
  return true;
}

TEST(PersonModel, ReachesABundledCube6TargetByKeysAndReplaysBitForBit) {
  const engine::Scene& scene = cube6();
  const engine::DemonstrationTask task =
      engine::read_task(engine::testing::bundled("tasks/cube6-L1-M1.json"), scene);
  PersonTakeStats stats;
  const Demonstration demo =
      record({scene, task, cube6_plan(task)}, PersonModelSettings{}, "cube6.demo", 1, &stats);
  EXPECT_TRUE(demo.reached);
  EXPECT_EQ(demo.status, capture::TakeStatus::kFinished);
  EXPECT_FALSE(stats.gave_up);
  EXPECT_GT(stats.moves, 3);
  EXPECT_GT(demo.voxel_features.at("L1") + demo.voxel_features.at("M1"), 0.0);
  expect_only_key_deflections(scene, task, demo);
  const Demonstration read = capture::read_demonstration(demo.file);
  const capture::ReplayResult replay = capture::replay_demonstration(scene, read);
  EXPECT_EQ(replay.first_divergence, -1);
  EXPECT_TRUE(replay.problems.empty()) << replay.problems.front();
  EXPECT_TRUE(replay.reached);
}

TEST(PersonModel, SteersATiltedShaftLevelAndReachesTheTarget) {
  const engine::DemonstrationTask task = tilted_task();
  PersonTakeStats stats;
  const Demonstration demo = record({box_scene(), task, tilted_plan(task)}, PersonModelSettings{},
                                    "tilted.demo", 1, &stats);
  ASSERT_TRUE(demo.reached) << "gave up: " << stats.gave_up << ", " << stats.waypoints_done
                            << " of " << stats.waypoints << " waypoints";
  expect_only_key_deflections(box_scene(), task, demo);
  // The shaft ends nearly level: the person pivoted it (start: 20 degrees down).
  const Eigen::Vector3d axis = demo.steps.back().pose.rotation * Eigen::Vector3d::UnitZ();
  EXPECT_LT(std::abs(axis.z()), std::sin(0.15)) << axis.transpose();
  const capture::ReplayResult replay =
      capture::replay_demonstration(box_scene(), capture::read_demonstration(demo.file));
  EXPECT_EQ(replay.first_divergence, -1);
  EXPECT_TRUE(replay.problems.empty());
}

TEST(PersonModel, TheSameSeedGivesTheSameTakeAndAnotherSeedAnother) {
  const engine::DemonstrationTask task = tilted_task();
  PersonModelSettings settings;
  settings.tremor = 0.05;
  settings.seed = 7;
  const Demonstration a = record({box_scene(), task, tilted_plan(task)}, settings, "seed7a.demo");
  const Demonstration b = record({box_scene(), task, tilted_plan(task)}, settings, "seed7b.demo");
  EXPECT_TRUE(same_recording(a, b));
  settings.seed = 8;
  const Demonstration c = record({box_scene(), task, tilted_plan(task)}, settings, "seed8.demo");
  EXPECT_FALSE(same_recording(a, c));
  settings.seed = 7;  // another question draws otherwise too
  const Demonstration d = record({box_scene(), task, tilted_plan(task)}, settings, "q2.demo", 2);
  EXPECT_FALSE(same_recording(a, d));
}

TEST(PersonModel, AReactionDelayAndTremorMakeTheTakeLongerThanAPromptSteadyOne) {
  const engine::DemonstrationTask task = tilted_task();
  PersonModelSettings prompt;
  prompt.delay = 0.0;
  prompt.tremor = 0.0;
  PersonModelSettings slow;
  slow.delay = 0.5;
  slow.tremor = 0.1;
  PersonTakeStats stats;
  const Demonstration a = record({box_scene(), task, tilted_plan(task)}, prompt, "prompt.demo");
  const Demonstration b =
      record({box_scene(), task, tilted_plan(task)}, slow, "slow.demo", 1, &stats);
  EXPECT_TRUE(a.reached);
  EXPECT_TRUE(b.reached);
  EXPECT_LT(a.steps.size(), b.steps.size());
  EXPECT_GT(stats.slips, 0);
}

TEST(PersonModel, GivesUpAtItsTimeLimitWithAFinish) {
  const engine::DemonstrationTask task = tilted_task();
  PersonModelSettings settings;
  settings.give_up = 0.5;  // far too short to get there
  PersonTakeStats stats;
  const Demonstration demo =
      record({box_scene(), task, tilted_plan(task)}, settings, "give-up.demo", 1, &stats);
  EXPECT_FALSE(demo.reached);
  EXPECT_TRUE(stats.gave_up);
  EXPECT_EQ(demo.status, capture::TakeStatus::kFinished);
  EXPECT_TRUE(demo.steps.back().command.finish);
  EXPECT_EQ(demo.steps.size(), 31u);  // 30 steps of keys, then the finish step
}

TEST(PersonModel, DrivesAPlanarProbeToo) {
  const engine::Scene scene = engine::load_scene(engine::testing::bundled("scenes/planar5.json"));
  const engine::DemonstrationTask task =
      engine::read_task(engine::testing::bundled("tasks/planar5-O1-O2.json"), scene);
  const double theta = engine::planar_angle(task.start) + 0.2;
  const Eigen::Vector3d mid = 0.5 * (task.start.position + task.target);
  const std::vector<Pose> plan = {task.start, engine::planar_pose(mid.x(), mid.y(), theta),
                                  engine::planar_pose(task.target.x(), task.target.y(), theta)};
  const Demonstration demo = record({scene, task, plan}, PersonModelSettings{}, "planar.demo");
  EXPECT_TRUE(demo.reached);
  expect_only_key_deflections(scene, task, demo);
}

TEST(PersonModel, RefusesSettingsOutOfRangeAndNamesThemInTheDeviceName) {
  PersonModelSettings s;
  EXPECT_NO_THROW(check_person_settings(s));
  s.tremor = 1.0;
  EXPECT_THROW(check_person_settings(s), std::invalid_argument);
  s = PersonModelSettings{};
  s.delay = -0.1;
  EXPECT_THROW(check_person_settings(s), std::invalid_argument);
  s = PersonModelSettings{};
  s.position_tolerance = 0.0;
  EXPECT_THROW(check_person_settings(s), std::invalid_argument);
  s = PersonModelSettings{};
  s.max_keys = 0;
  EXPECT_THROW(check_person_settings(s), std::invalid_argument);
  s = PersonModelSettings{};
  s.angle_tolerance = std::nan("");
  try {
    check_person_options(s, "active");
    FAIL() << "a NaN angle tolerance was accepted";
  } catch (const OptionError& e) {
    EXPECT_EQ(e.option(), "person_precision");
  }
  EXPECT_EQ(person_device_name(PersonModelSettings{}),
            "person(delay=0.25 s, tremor=0.02, precision=0.005 m/0.05 rad, move_limit=0.5 s, "
            "max_keys=2, give_up=120 s, seed=1)");
  const engine::DemonstrationTask task = tilted_task();
  EXPECT_THROW(PersonModelDevice(box_scene(), task, {task.start}, PersonModelSettings{}, 1),
               std::invalid_argument);
}

// The expert end to end on the box scene: the oracle's plan (a short RRT*), followed by keys.
TEST(PersonModelExpert, FollowsTheOraclesPlanAndReusesOnlyItsOwnTakes) {
  static const engine::VoxelModel model(box_scene());
  static const engine::DeformationCost cost(model);
  OracleSettings oracle;
  oracle.max_iterations = 300;
  oracle.plateau_iterations = 0;
  oracle.time_limit = 60;
  PersonModelExpert expert(cost, oracle, PersonModelSettings{});
  EXPECT_EQ(expert.name(), "person");
  const engine::DemonstrationTask task = tilted_task();
  const std::string out = ::testing::TempDir() + "/expert.demo";
  const ExpertResult result = expert.demonstrate(task, out, ::testing::TempDir(), 1);
  EXPECT_TRUE(result.demo.reached) << (result.notes.empty() ? "" : result.notes.front());
  EXPECT_TRUE(result.notes.empty());
  EXPECT_LE(result.distance_to_target, task.tolerance);
  EXPECT_EQ(result.details["person"]["device"], person_device_name(PersonModelSettings{}));
  EXPECT_EQ(result.demo.device, person_device_name(PersonModelSettings{}));
  EXPECT_TRUE(expert.reuses(result.demo));
  PersonModelSettings other;
  other.tremor = 0.1;
  EXPECT_FALSE(PersonModelExpert(cost, oracle, other).reuses(result.demo));
  EXPECT_FALSE(OracleExpert(cost, oracle).reuses(result.demo));
  // The oracle's own plan of the same task and question is the one followed.
  const OraclePlan plan = OracleExpert(cost, oracle).plan_task(task, 1);
  EXPECT_EQ(result.details["plan_seed"], plan.plan.seed);
  EXPECT_EQ(result.details["plan_poses"], plan.plan.path.poses.size());
}

}  // namespace
}  // namespace sensei::app::live
