#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include <tbb/task_arena.h>

#include "sensei/engine/error.hpp"
#include "sensei/engine/feature_extractor.hpp"
#include "sensei/engine/path.hpp"
#include "sensei/engine/scene_loader.hpp"
#include "sensei/engine/soft_body_simulation.hpp"
#include "test_scenes.hpp"

namespace sensei::engine {
namespace {

// Two slabs side by side (A at x < 0, B at x > 0), 2.5 cm lattice, a 1 cm probe pushed along -z
// into the middle of A by `depth` (tip starts 5 cm above the slabs' top at z = 0.05).
nlohmann::json two_slabs() {
  nlohmann::json j = testing::minimal_scene_json();
  j["objects"] = {testing::box_object("A", {-0.16, 0, 0}, {0.3, 0.3, 0.1}, 0.2),
                  testing::box_object("B", {0.16, 0, 0}, {0.3, 0.3, 0.1}, 0.8)};
  for (auto& o : j["objects"])
    o["fixed"] = {{{"min", {-0.15, -0.15, -0.05}}, {"max", {0.15, 0.15, -0.04}}}};
  j["simulation"] = {{"node_spacing", 0.025}, {"probe_speed", 0.2}};
  return j;
}

std::vector<Pose> push(double depth, double x = -0.16) {
  const double top = 0.05;
  return {pose_from_axis({x, 0.0, top + 0.05 + 0.15}, {0, 0, -1}),
          pose_from_axis({x, 0.0, top - depth + 0.15}, {0, 0, -1})};
}

class SoftBodySimulationTest : public ::testing::Test {
 protected:
  SoftBodySimulationTest() : scene_(testing::load_scene_json(two_slabs(), "two-slabs-sim.json")) {}
  Scene scene_;
};

TEST_F(SoftBodySimulationTest, IndentingAFaceRaisesItsFeatureAndNoOther) {
  const SimulatedPath shallow = simulate_path(scene_, push(0.02));
  const SimulatedPath deep = simulate_path(scene_, push(0.04));
  EXPECT_GT(shallow.features[0], 0.0);
  EXPECT_EQ(shallow.features[1], 0.0);
  EXPECT_EQ(deep.features[1], 0.0);
  EXPECT_GT(deep.features[0], shallow.features[0]);
  EXPECT_TRUE(deep.warnings.empty()) << deep.warnings.front();
}

TEST_F(SoftBodySimulationTest, ContactKeepsTheProbeAxisOutOfTheMaterialOnAnyLattice) {
  // Including 2 cm, where the 2 cm probe fits between four nodes and node contact alone misses it.
  for (const double spacing : {0.05, 0.025, 0.02}) {
    Scene scene = scene_;
    scene.simulation.node_spacing = spacing;
    const SimulatedPath deep = simulate_path(scene, push(0.04));
    EXPECT_LE(deep.max_axis_depth, 0.25 * 0.01) << spacing;  // a quarter of the probe radius
    EXPECT_GT(deep.features[0], 0.0) << spacing;
    EXPECT_TRUE(deep.warnings.empty()) << spacing << ": " << deep.warnings.front();
  }
}

TEST_F(SoftBodySimulationTest, AMotionIntoMaterialThatCannotMakeWayIsRefusedAndReported) {
  // Material pinned everywhere cannot move aside: the probe is held at the surface instead of
  // going through it, and the refusal is reported with step and object, never silent.
  nlohmann::json j = two_slabs();
  j["objects"][0]["fixed"] = {{{"min", {-1, -1, -1}}, {"max", {1, 1, 1}}}};
  const Scene pinned = testing::load_scene_json(j, "pinned-slab.json");
  const std::vector<Pose> path = push(0.04);
  const SimulatedPath held = simulate_path(pinned, path);
  ASSERT_FALSE(held.warnings.empty());
  EXPECT_NE(held.warnings.front().find("refused"), std::string::npos) << held.warnings.front();
  EXPECT_NE(held.warnings.front().find("\"A\""), std::string::npos) << held.warnings.front();
  EXPECT_EQ(held.warnings.front().rfind("step ", 0), 0u) << held.warnings.front();
  EXPECT_GT(held.refused_steps, 0);
  EXPECT_EQ(held.pass_through_steps, 0);
  EXPECT_LE(held.max_axis_depth, 0.01);  // never more than the probe's radius inside
  // Step by step: every refused step holds the probe where the last step left it.
  Scene from_top = pinned;
  from_top.start = path[0];
  SoftBodySimulation sim(from_top);
  int refused = 0;
  for (int i = 1; i <= 100; ++i) {
    const Pose before = sim.probe_pose();
    const StepReport report = sim.step(interpolate(path[0], path[1], i / 100.0));
    EXPECT_FALSE(report.pass_through) << i;
    if (!report.refused) continue;
    ++refused;
    EXPECT_TRUE(report.blocked);
    EXPECT_EQ(report.refused_object, 0);
    // The probe would cross the fixed surface (every node pinned), or go deeper than its radius.
    EXPECT_TRUE(report.refused_through_fixed || report.refused_depth > 0.01) << i;
    EXPECT_EQ(sim.probe_pose().position, before.position);
  }
  EXPECT_GT(refused, 0);
}

// A sideways sweep through a face (the probe 4 cm into slab A, then 12 cm sideways, its shaft
// across the face): after every step the axis is at most the probe's radius inside material, at
// 5 and 2.5 cm, and any motion the material could not make way for is reported as refused.
TEST_F(SoftBodySimulationTest, ASidewaysSweepThroughAFaceNeverLeavesTheAxisInMaterial) {
  for (const double spacing : {0.05, 0.025}) {
    Scene scene = scene_;
    scene.simulation.node_spacing = spacing;
    const std::vector<Pose> in = push(0.04, -0.22);
    Pose swept = in[1];
    swept.position.x() += 0.12;
    const std::vector<Pose> path = {in[0], in[1], swept};
    int steps_with_axis_inside = 0;
    const SimulatedPath result =
        simulate_path(scene, path, [&](const SoftBodySimulation& sim, const Pose&) {
          if (sim.axis_depth(sim.probe_pose()) > 0.01) ++steps_with_axis_inside;
        });
    EXPECT_EQ(steps_with_axis_inside, 0) << spacing;
    EXPECT_EQ(result.pass_through_steps, 0) << spacing;
    EXPECT_GT(result.features[0], 0.0) << spacing;
    for (const std::string& w : result.warnings)
      EXPECT_EQ(w.find("pass-through"), std::string::npos) << spacing << ": " << w;
  }
}

TEST_F(SoftBodySimulationTest, ADivergingStepIsUndoneReportedAndTheBodyGoesOn) {
  // The probe lies across slab A (its axis along y spans the slab's width) and is yanked 5 m
  // sideways in one step: the material in front of it cannot slide round it, and the pinned
  // bottom layer holds the rest, so taken, the step would carry A's nodes metres from their
  // body. It is undone instead: named in the report, the probe held, A as it was.
  const Pose lying = pose_from_axis({-0.16, 0.0, 0.0}, {0, 1, 0});
  scene_.start = lying;
  scene_.workspace.max().x() = 6.0;  // the yank stays inside the workspace
  SoftBodySimulation sim(scene_);
  for (int i = 1; i <= 5; ++i) EXPECT_TRUE(sim.step(lying).problem.empty()) << i;
  const auto before = sim.node_positions(0);
  Pose yanked = lying;
  yanked.position.x() += 5.0;
  const StepReport report = sim.step(yanked);
  EXPECT_EQ(report.step, 5);
  EXPECT_EQ(report.object, 0);
  EXPECT_TRUE(report.refused);
  EXPECT_NE(report.problem.find("blow-up"), std::string::npos) << report.problem;
  EXPECT_NE(report.problem.find("\"A\""), std::string::npos) << report.problem;
  EXPECT_NE(report.problem.find("undone"), std::string::npos) << report.problem;
  EXPECT_EQ(sim.probe_pose().position, lying.position);
  EXPECT_EQ(sim.steps(), 6);
  const auto after = sim.node_positions(0);
  for (std::size_t n = 0; n < before.size(); ++n) EXPECT_LT((after[n] - before[n]).norm(), 0.01);
  EXPECT_TRUE(sim.step(lying).problem.empty());  // and it goes on
}

// A closed box of other proportions than cube6 (0.7 x 0.9 x 0.6 m inside, 8 cm walls, 2 mm seams,
// classes L M H twice), every wall pinned over its outer 2 cm in the middle, as cube6's faces are.
nlohmann::json pinned_closed_box_json() {
  nlohmann::json j = testing::closed_box_json(
      {0.35, 0.45, 0.3}, 0.08, 0.002,
      {{"L", 0.2}, {"M", 0.4}, {"H", 0.8}, {"L", 0.2}, {"M", 0.4}, {"H", 0.8}});
  for (auto& o : j["objects"])
    o["fixed"] = {{{"min", {-0.15, -0.15, -0.04}}, {"max", {0.15, 0.15, -0.02}}}};
  return j;
}

// Whatever moves a node, the solver or the contact between bodies after it, no step ends with a
// node more than 1 m from its body's rest bounds: such a step is reported and undone. A closed box
// of other proportions than cube6 on a 2 cm lattice, 8 solver iterations, the probe pushed 0.45 m
// along a mitred seam: the bodies pressed together there go unstable, and before the blow-up check
// also ran after the contact pass, nodes the contact threw metres away came back in the next step's
// solve, unreported. At their own substeps three steps fail (version 5 reported undone blow-ups
// there); retaken with more substeps (simulator version 6) they pass.
TEST(SoftBodySimulation, NoStepEndsWithANodeFarFromItsBody) {
  nlohmann::json j = pinned_closed_box_json();
  j["simulation"] = {{"node_spacing", 0.02}, {"solver_iterations", 8}};
  Scene scene = testing::load_scene_json(j, "box-seam-sim.json");
  // Along the XP/YP mitre (x - y = -0.1), 5 mm towards XP, the tip (0.3 m ahead of the pose)
  // ending at the inner corner (0.3535, 0.4465, 0).
  const ProbePath path = read_path(
      testing::write_temp_file("box-seam.csv",
                               "# sensei-path 1\n"
                               "x,y,z,dx,dy,dz\n"
                               "0.883830086,0.976830086,0,-0.707106781,-0.707106781,0\n"
                               "0.565632034,0.658632034,0,-0.707106781,-0.707106781,0\n"));
  std::vector<Eigen::AlignedBox3d> allowed;
  int far = -1;
  const SimulatedPath result =
      simulate_path(scene, path.poses, [&](const SoftBodySimulation& sim, const Pose&) {
        if (allowed.empty()) {
          // The check's own bound: 1 m beyond the rest bounds, here the nodes' bounds after the
          // first step, which the probe does not reach.
          for (std::size_t b = 0; b < scene.objects.size(); ++b) {
            Eigen::AlignedBox3d box;
            for (const Eigen::Vector3d& x : sim.node_positions(static_cast<int>(b))) box.extend(x);
            allowed.emplace_back(box.min().array() - 1.0, box.max().array() + 1.0);
          }
        }
        for (std::size_t b = 0; b < scene.objects.size() && far < 0; ++b) {
          for (const Eigen::Vector3d& x : sim.node_positions(static_cast<int>(b))) {
            if (!allowed[b].contains(x)) far = sim.steps() - 1;
          }
        }
      });
  int reported = -1;
  for (const std::string& warning : result.warnings) {
    if (warning.find("blow-up") != std::string::npos && reported < 0)
      reported = std::stoi(warning.substr(5));  // "step N: ..."
  }
  // Taken at their own substeps, steps of this scenario throw nodes away: they are retaken with
  // more substeps (or, if that diverges too, reported as undone blow-ups); no step ends with a
  // node beyond the bound.
  EXPECT_TRUE(reported >= 0 || result.finer_steps > 0)
      << "no step diverged: the scenario no longer tests the check";
  // Since simulator version 6 those steps are retaken with more substeps and pass: the probe
  // goes as commanded, nothing is refused, nothing reported.
  EXPECT_GT(result.finer_steps, 0);
  EXPECT_EQ(result.refused_steps, 0);
  EXPECT_EQ(reported, -1);
  EXPECT_LT(far, 0) << "a node ended step " << far << " more than 1 m from its body";
}

TEST_F(SoftBodySimulationTest, TheProbeCannotCrossACollisionPlane) {
  const auto path = push(0.04);
  scene_.start = path[0];
  SoftBodySimulation sim(scene_);
  // Allowed side: z >= 0.07, so the tip may not go below 7 cm.
  sim.set_collision_planes({{Eigen::Vector3d(0, 0, 0.07), Eigen::Vector3d::UnitZ()}});
  bool blocked = false;
  for (int i = 1; i <= 100; ++i)
    blocked = sim.step(interpolate(path[0], path[1], i / 100.0)).blocked || blocked;
  EXPECT_TRUE(blocked);
  const Eigen::Vector3d tip =
      sim.probe_pose().position + 0.15 * (sim.probe_pose().rotation * Eigen::Vector3d::UnitZ());
  EXPECT_GE(tip.z(), 0.07 - 1e-9);
  EXPECT_LE(tip.z(), 0.07 + 0.01);               // it got as far as the plane lets it
  EXPECT_EQ(sim.deformation_volumes()[0], 0.0);  // and never reached the slab (top at 5 cm)
}

TEST(SoftBodySimulation, MaterialPushedAgainstARigidWallStaysOutOfIt) {
  // A slab resting against a rigid wall on its -x side; the probe pushes it from +x.
  nlohmann::json j = testing::minimal_scene_json();
  j["objects"] = {testing::box_object("A", {0.0, 0, 0}, {0.1, 0.3, 0.3}, 0.5)};
  j["obstacles"] = {{{"name", "wall"},
                     {"shape", {{"type", "box"}, {"size", {0.05, 0.4, 0.4}}}},
                     {"pose", {{"position", {-0.075, 0, 0}}}}}};
  j["simulation"] = {{"node_spacing", 0.025}, {"probe_speed", 0.2}};
  const Scene scene = testing::load_scene_json(j, "wall.json");
  const std::vector<Pose> path = {
      pose_from_axis({0.2, 0.0, 0.0}, {-1, 0, 0}),
      pose_from_axis({0.12, 0.0, 0.0}, {-1, 0, 0})};  // tip 8 cm in, 2 cm short of the wall
  Scene start_here = scene;
  start_here.start = path[0];
  SoftBodySimulation sim(start_here);
  for (int i = 1; i <= 150; ++i) sim.step(interpolate(path[0], path[1], i / 150.0));
  EXPECT_GT(sim.deformation_volumes()[0], 0.0);
  for (const auto& x : sim.node_positions(0))
    EXPECT_GE(x.x(), -0.05 - 0.003);  // wall face at -0.05
}

TEST(SoftBodySimulation, Cube6PushesKeepTheAxisOutAtDefaultSettings) {
  const Scene scene = load_scene(testing::bundled("scenes/cube6.json"));
  for (const std::string name : {"cube6-seam-push", "cube6-face-push"}) {
    const ProbePath path = read_path(testing::bundled("paths/" + name + ".csv"));
    const SimulatedPath result = simulate_path(scene, path.poses);
    EXPECT_LE(result.max_axis_depth, 0.25 * 0.01) << name;
    EXPECT_GT(result.features[scene.object_index("L1")], 0.0) << name;
    for (const std::string other : {"L2", "M2", "H1", "H2"}) {
      EXPECT_EQ(result.features[scene.object_index(other)], 0.0) << name << " " << other;
    }
    if (name == "cube6-face-push") {
      EXPECT_EQ(result.features[scene.object_index("M1")], 0.0);  // only the indented face
    }
    EXPECT_TRUE(result.warnings.empty()) << name << ": " << result.warnings.front();
  }
}

// The simulated feature converges as the lattice is refined: from 5 and from 3.5 cm to 2.5 cm
// every object's feature on both bundled pushes changes by at most 10 % (from 3.5 cm, 20 %), with
// no warning at any
// spacing (simulator version 4 moved the seam's neighbour M1 by 17 % from 5 to 2.5 cm; the
// probe's face contact brought it within 10 %).
TEST(SoftBodySimulation, Cube6FeaturesConvergeAsTheLatticeIsRefined) {
  const Scene scene = load_scene(testing::bundled("scenes/cube6.json"));
  for (const std::string name : {"cube6-seam-push", "cube6-face-push"}) {
    const ProbePath path = read_path(testing::bundled("paths/" + name + ".csv"));
    std::vector<std::vector<double>> features;
    for (const double spacing : {0.05, 0.035, 0.025}) {
      Scene refined = scene;
      refined.simulation.node_spacing = spacing;
      const SimulatedPath result = simulate_path(refined, path.poses);
      EXPECT_TRUE(result.warnings.empty())
          << name << " " << spacing << ": " << result.warnings.front();
      features.push_back(result.features);
    }
    // The change on refining to 2.5 cm, relative to the coarser lattice's value.
    for (std::size_t o = 0; o < scene.objects.size(); ++o) {
      const double finest = features.back()[o];
      for (std::size_t k = 0; k + 1 < features.size(); ++k) {
        const double allowed = k == 0 ? 0.1 : 0.2;  // from 5 cm: 10 %; from 3.5 cm: 20 %
        EXPECT_LE(std::abs(finest - features[k][o]), allowed * features[k][o])
            << name << " " << scene.objects[o].name << " lattice " << k << ": " << features[k][o]
            << " -> " << finest;
      }
    }
  }
}

// Bodies step in parallel, then touch in a fixed pair order: the state is the same bit for bit
// whatever the thread count (cube6's seam push: two faces pressed together, the rest asleep).
TEST(SoftBodySimulation, TheStateDoesNotDependOnTheThreadCount) {
  const Scene scene = load_scene(testing::bundled("scenes/cube6.json"));
  const ProbePath path = read_path(testing::bundled("paths/cube6-seam-push.csv"));
  auto run = [&](int threads) {
    tbb::task_arena arena(threads);
    SimulatedPath result;
    arena.execute([&] { result = simulate_path(scene, path.poses); });
    return result;
  };
  const SimulatedPath one = run(1), two = run(2);
  EXPECT_EQ(one.state_hash, two.state_hash);
  EXPECT_EQ(one.features, two.features);
  EXPECT_EQ(one.held_features, two.held_features);
  EXPECT_GT(one.features[scene.object_index("M1")], 0.0);
}

TEST_F(SoftBodySimulationTest, SamePathTwiceIsBitIdentical) {
  const SimulatedPath a = simulate_path(scene_, push(0.03));
  const SimulatedPath b = simulate_path(scene_, push(0.03));
  EXPECT_EQ(a.state_hash, b.state_hash);
  EXPECT_EQ(a.features, b.features);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_GT(a.steps, 10);
}

// The model/state split: simulations over one shared model, and a reset one, step bit for bit as
// a fresh simulation does, with and without rigid obstacles.
TEST_F(SoftBodySimulationTest, SharedModelsAndResetsStepBitIdenticallyToAFreshSimulation) {
  nlohmann::json walled = two_slabs();
  walled["obstacles"] = {{{"name", "wall"},
                          {"shape", {{"type", "box"}, {"size", {0.05, 0.4, 0.2}}}},
                          {"pose", {{"position", {-0.36, 0, 0}}}}}};
  for (const Scene& scene : {scene_, testing::load_scene_json(walled, "walled-slabs.json")}) {
    const std::vector<Pose> path = push(0.04);
    auto run = [&](SoftBodySimulation& sim) {
      for (int i = 1; i <= 40; ++i) sim.step(interpolate(path[0], path[1], i / 40.0));
      return sim.state_hash();
    };
    Scene from_top = scene;
    from_top.start = path[0];
    SoftBodySimulation fresh(from_top);
    const std::uint64_t at_rest = fresh.state_hash();
    const std::uint64_t pushed = run(fresh);
    ASSERT_NE(pushed, at_rest);  // the push deformed something
    const auto model = make_soft_body_model(from_top);
    SoftBodySimulation a(model), b(model);
    EXPECT_EQ(a.model(), b.model());
    EXPECT_EQ(a.state_hash(), at_rest);
    EXPECT_EQ(run(a), pushed);
    EXPECT_EQ(run(b), pushed);  // b was not touched by a's steps
    a.reset();
    EXPECT_EQ(a.steps(), 0);
    EXPECT_EQ(a.time(), 0.0);
    EXPECT_EQ(a.probe_pose().position, path[0].position);
    EXPECT_EQ(a.state_hash(), at_rest);
    EXPECT_EQ(a.deformation_volumes(), std::vector<double>(scene.objects.size(), 0.0));
    EXPECT_EQ(run(a), pushed);
  }
  EXPECT_THROW(SoftBodySimulation(std::shared_ptr<const SoftBodyModel>()), std::invalid_argument);
}

// One simulation reused path after path (reset to each path's start) gives every path's result
// bit for bit, whatever ran in it before.
// Simulates `path` on a fresh simulation of `model` and on `reused`, expects the same results bit
// for bit, and returns the fresh one.
SimulatedPath expect_same_as_fresh(const std::shared_ptr<const SoftBodyModel>& model,
                                   SoftBodySimulation& reused, const std::vector<Pose>& path) {
  const SimulatedPath fresh = simulate_path(model, path);
  const SimulatedPath again = simulate_path(reused, path);
  EXPECT_EQ(again.state_hash, fresh.state_hash);
  EXPECT_EQ(again.features, fresh.features);
  EXPECT_EQ(again.held_features, fresh.held_features);
  EXPECT_EQ(again.steps, fresh.steps);
  EXPECT_EQ(again.refused_steps, fresh.refused_steps);
  return fresh;
}

TEST_F(SoftBodySimulationTest, AReusedSimulationGivesEachPathAsAFreshOne) {
  const auto model = make_soft_body_model(scene_);
  const std::vector<std::vector<Pose>> paths = {push(0.04), push(0.02, 0.16), push(0.03, -0.1)};
  SoftBodySimulation reused(model);
  for (int round = 0; round < 2; ++round) {
    for (const auto& path : paths) {
      const SimulatedPath fresh = expect_same_as_fresh(model, reused, path);
      EXPECT_GT(fresh.features[0] + fresh.features[1], 0.0);
    }
  }
}

// The same on a closed box, where the contact between bodies moves a face's nodes before that
// face is first stepped: a body's links take their rest lengths at its first step, so a reset that
// kept the last path's would give each path the result of the paths before it (296 of the box's
// 303 sample paths, before reset set them again).
TEST(SoftBodySimulation, AReusedSimulationGivesEachPathAsAFreshOneOnAClosedBox) {
  nlohmann::json j = pinned_closed_box_json();
  const Scene scene = testing::load_scene_json(j, "box-reuse.json");
  const auto model = make_soft_body_model(scene);
  // Along the XP/YP mitre, 5 mm towards XP, the tip ending at the inner corner; and the same 2 cm
  // towards XP.
  const Eigen::Vector3d d = Eigen::Vector3d(-1, -1, 0).normalized();
  auto seam = [&](double shift) {
    const Eigen::Vector3d offset(shift, -shift, 0);
    return std::vector<Pose>{
        pose_from_axis(Eigen::Vector3d(0.883830086, 0.976830086, 0) + offset, d),
        pose_from_axis(Eigen::Vector3d(0.565632034, 0.658632034, 0) + offset, d)};
  };
  // Into XP from outside, 4 cm deep, at several distances from the XP/YP seam: the probe never
  // comes near YP's box, but XP's material pressed towards the seam moves YP's nodes.
  auto face = [&](double y) {
    const Eigen::Vector3d in(-1, 0, 0);
    return std::vector<Pose>{pose_from_axis(Eigen::Vector3d(0.80, y, 0), in),
                             pose_from_axis(Eigen::Vector3d(0.69, y, 0), in)};
  };
  const std::vector<std::vector<Pose>> paths = {seam(0.0),  face(0.40), seam(0.014),
                                                face(0.42), face(0.40), seam(0.0)};
  SoftBodySimulation reused(model);
  for (const auto& path : paths) {
    const SimulatedPath fresh = expect_same_as_fresh(model, reused, path);
    EXPECT_GT(fresh.features[scene.object_index("XP")], 0.0);
  }
}

TEST_F(SoftBodySimulationTest, PinnedNodesNeverMoveAndFarBodiesSleep) {
  const auto path = push(0.04);
  scene_.start = path[0];
  SoftBodySimulation sim(scene_);
  for (int i = 1; i <= 200; ++i) sim.step(interpolate(path[0], path[1], i / 200.0));
  const auto x = sim.node_positions(0);
  const TetMesh& rest = sim.rest_mesh(0);
  std::size_t pinned = 0;
  for (std::size_t n = 0; n < x.size(); ++n) {
    if (!rest.fixed[n]) continue;
    ++pinned;
    EXPECT_EQ(x[n], rest.nodes[n]);
  }
  EXPECT_GT(pinned, 0u);
  EXPECT_TRUE(sim.awake(0));
  EXPECT_FALSE(sim.awake(1));  // the probe never came near B
  EXPECT_EQ(sim.node_positions(1), sim.rest_mesh(1).nodes);
}

TEST_F(SoftBodySimulationTest, SimulatedExtractorIsChosenByName) {
  const VoxelModel model(scene_);
  const auto sim = make_feature_extractor("sim", model);
  EXPECT_EQ(sim->name(), "sim");
  const PathFeatures f = sim->extract(push(0.02));
  EXPECT_EQ(f.features, simulate_path(scene_, push(0.02)).features);
}

TEST(SoftBodySimulation, ObjectTooSmallForTheLatticeIsAnInputError) {
  nlohmann::json j = testing::minimal_scene_json();
  j["simulation"] = {{"node_spacing", 0.5}};
  j["objects"][0]["shape"]["size"] = {0.2, 0.2, 0.2};
  // One cube of 0.2 m still fits (round(0.2 / 0.5) is clamped to 1), so shrink a polygon instead.
  j["objects"][0]["shape"] = {
      {"type", "extruded_polygon"},
      {"height", 0.1},
      {"vertices", {{0, 0}, {0.2, 0}, {0.2, 0.01}, {0.01, 0.01}, {0.01, 0.2}, {0, 0.2}}}};
  try {
    SoftBodySimulation sim(testing::load_scene_json(j, "tiny.json"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no lattice cube"), std::string::npos) << e.what();
  }
}

// A command far outside the workspace (50.8 m away, as a runaway script gave) stops the probe's
// centre at the workspace's edge, reported as blocked, in a few substeps.
TEST(SoftBodySimulation, TheProbeCannotLeaveTheWorkspace) {
  const Scene scene = testing::load_scene_json(testing::minimal_scene_json(), "leave-ws.json");
  SoftBodySimulation sim(scene);
  Pose far = scene.start;
  far.position = Eigen::Vector3d(50.8, 0.3, 0);
  for (int k = 0; k < 3; ++k) {
    const StepReport report = sim.step(far);
    EXPECT_TRUE(report.blocked) << "step " << k;
    EXPECT_TRUE(scene.workspace.contains(sim.probe_pose().position)) << sim.probe_pose().position;
  }
  EXPECT_DOUBLE_EQ(sim.probe_pose().position.x(), scene.workspace.max().x());
  EXPECT_DOUBLE_EQ(sim.probe_pose().position.y(), 0.3);
}

}  // namespace
}  // namespace sensei::engine
