// Physics a person can trust (docs/results.md, "Soft-body simulation (simulator version 6)"): over
// the sample paths learning evaluates, and over the pushes of the lattice-refinement table, how
// often the simulation refuses a motion (the material did not make way), how many pass-throughs and
// divergences remain, the fastest node, the rank correlation of simulated and voxel features, and
// how far the features move when the lattice is refined.
//
//   build/tests/bench/physics_bench --benchmark_out=physics.json --benchmark_out_format=json
//
// Sample paths: cube6's 1,212 (the bundled tasks' straight insertions, 12 demonstrations x 100
// samples, as learn_bench's BM_SimFeatures1200), and on a closed box and a hexagonal prism of the
// test suite's builders the samples around generated tasks (3 adjacent pairs, seed 1, 100 samples
// each). Pushes: cube6's bundled face and seam pushes, and a seam push along a mitre of the box
// and of the prism, at 5, 3.5, 2.5 and 2 cm lattices. Beside them: the box's paths on finer
// lattices, with quasi-static steps, and shifted by 1e-12 m (how much a path's outcome depends
// on rounding); the pushes at 2.5, 1.5 and 1.25 cm with quasi-static steps.
#include <benchmark/benchmark.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <map>
#include <memory>

#include "../engine/test_scenes.hpp"
#include "bench_support.hpp"
#include "sensei/engine/feature_extractor.hpp"
#include "sensei/engine/path.hpp"
#include "sensei/engine/scene_loader.hpp"
#include "sensei/engine/soft_body_simulation.hpp"
#include "sensei/learning/task_generation.hpp"

namespace {

using namespace sensei;

// Every face (wall, plate) of the test builders' enclosures pinned over its outer 2 cm in the
// middle, as cube6's faces are.
nlohmann::json pinned(nlohmann::json j) {
  for (auto& o : j["objects"])
    o["fixed"] = {{{"min", {-0.15, -0.15, -0.04}}, {"max", {0.15, 0.15, -0.02}}}};
  return j;
}

engine::Scene closed_box() {
  return engine::testing::load_scene_json(
      pinned(engine::testing::closed_box_json(
          {0.35, 0.45, 0.3}, 0.08, 0.002,
          {{"L", 0.2}, {"M", 0.4}, {"H", 0.8}, {"L", 0.2}, {"M", 0.4}, {"H", 0.8}})),
      "bench-box.json");
}

engine::Scene hex_prism() {
  return engine::testing::load_scene_json(
      pinned(engine::testing::hex_prism_json(0.4, 0.3, 0.08, 0.002,
                                             {{"A", 0.1},
                                              {"B", 0.3},
                                              {"C", 0.9},
                                              {"A", 0.1},
                                              {"B", 0.3},
                                              {"C", 0.9},
                                              {"D", 2.7},
                                              {"D", 2.7}})),
      "bench-prism.json");
}

engine::Scene cube6() {
  return engine::load_scene(std::string(SENSEI_ASSETS_DIR) + "/scenes/cube6.json");
}

// Straight insertions of generated tasks for the first `pairs` adjacent pairs (seed 1).
std::vector<learning::DemonstrationPath> generated_demos(const engine::VoxelModel& model, int pairs,
                                                         int waypoints) {
  const learning::AdjacencyGraph graph = learning::adjacency_graph(model);
  // The tasks the physics figures of docs/results.md were measured on, drawn before the lean
  // payoff check existed: with it, some draws would be refused and the sample paths would differ.
  learning::TaskGenerationSettings settings;
  settings.lean_ratio = 0;
  learning::TaskGenerator generator(model, settings);
  std::vector<learning::DemonstrationPath> out;
  for (const auto& [a, b] : graph.pairs()) {
    if (static_cast<int>(out.size()) == pairs) break;
    const learning::GeneratedTask generated = generator.generate(a, b, 1);
    out.push_back(bench::straight_insertion(model.scene(), generated.task, waypoints));
  }
  return out;
}

// The paths (demonstrations and their samples) and their voxel features.
struct PathSet {
  std::vector<std::vector<engine::Pose>> paths;
  std::vector<std::vector<double>> voxel;
};

PathSet sample_paths(const engine::VoxelModel& model,
                     const std::vector<learning::DemonstrationPath>& demos) {
  learning::SamplerSettings settings;
  settings.samples = 100;
  const learning::PathSampler sampler(model.scene(), settings, &model);
  const auto voxel = engine::make_feature_extractor("voxel", model);
  learning::SamplingOptions options;
  options.optimizer_rounds = 0;
  const learning::SamplingReport report =
      learning::sample_demonstrations(demos, sampler, *voxel, options);
  PathSet set;
  for (const auto& d : report.demos) {
    set.paths.push_back(d.waypoints);
    set.voxel.push_back(d.demo.features);
    for (std::size_t l = 0; l < d.samples.size(); ++l) {
      if (d.samples[l].failed || d.sample_features[l].features.empty()) continue;
      set.paths.push_back(d.samples[l].poses);
      set.voxel.push_back(d.sample_features[l].features);
    }
  }
  return set;
}

// The sample paths around generated tasks of the first 3 adjacent pairs (the box's and the
// prism's sets).
PathSet generated_sample_paths(const engine::VoxelModel& model) {
  return sample_paths(model, generated_demos(model, 3, learning::SamplerSettings{}.waypoints));
}

bool mentions(const engine::SimulatedPath& p, const std::string& what) {
  for (const auto& w : p.warnings)
    if (w.find(what) != std::string::npos) return true;
  return false;
}

// FNV-1a over the bits of every path's features, fastest node, refused steps, deepest axis point
// and final state hash, and its warnings, in path order: equal digests mean the simulator gave
// every path the same results.
std::string digest(const std::vector<engine::SimulatedPath>& results) {
  std::uint64_t hash = 1469598103934665603ull;
  auto add = [&](const void* data, std::size_t size) {
    const auto* bytes = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < size; ++i) hash = (hash ^ bytes[i]) * 1099511628211ull;
  };
  for (const auto& r : results) {
    add(r.features.data(), r.features.size() * sizeof(double));
    add(&r.fastest_node, sizeof r.fastest_node);
    add(&r.refused_steps, sizeof r.refused_steps);
    add(&r.max_axis_depth, sizeof r.max_axis_depth);
    add(&r.state_hash, sizeof r.state_hash);
    for (const auto& w : r.warnings) add(w.data(), w.size());
  }
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(hash));
  return text;
}

// Every path through the simulator (in parallel, one model), then the counters. As the
// simulated features of learning do (engine::make_feature_extractor("sim")), each thread builds
// one simulation and resets it for each of its paths (bit for bit a fresh one).
std::vector<engine::SimulatedPath> simulate_all(
    const std::shared_ptr<const engine::SoftBodyModel>& sim_model,
    const std::vector<std::vector<engine::Pose>>& paths) {
  std::vector<engine::SimulatedPath> results(paths.size());
  tbb::enumerable_thread_specific<std::unique_ptr<engine::SoftBodySimulation>> simulations;
  tbb::parallel_for(std::size_t{0}, paths.size(), [&](std::size_t k) {
    if (paths[k].empty()) return;
    std::unique_ptr<engine::SoftBodySimulation>& simulation = simulations.local();
    if (!simulation)
      simulation = std::make_unique<engine::SoftBodySimulation>(sim_model, paths[k].front());
    results[k] = engine::simulate_path(*simulation, paths[k]);
  });
  return results;
}

void run_paths(benchmark::State& state, const engine::VoxelModel& model, const PathSet& set) {
  const auto sim_model = engine::make_soft_body_model(model.scene());
  std::vector<engine::SimulatedPath> results;
  const std::clock_t cpu0 = std::clock();
  for (auto _ : state) results = simulate_all(sim_model, set.paths);
  const double cpu = static_cast<double>(std::clock() - cpu0) / CLOCKS_PER_SEC;
  int pass_through = 0, refused = 0, diverged = 0, over = 0;
  long refused_steps = 0, finer_steps = 0;
  double fastest = 0;
  std::vector<double> speeds;
  for (const auto& r : results) {
    pass_through += r.pass_through_steps > 0;
    refused += r.refused_steps > 0;
    refused_steps += r.refused_steps;
    finer_steps += r.finer_steps;
    diverged += mentions(r, "blow-up");
    over += r.fastest_node > 1.0;
    fastest = std::max(fastest, r.fastest_node);
    speeds.push_back(r.fastest_node);
  }
  std::sort(speeds.begin(), speeds.end());
  state.SetLabel("digest " + digest(results));
  state.counters["paths"] = static_cast<double>(results.size());
  state.counters["pass_through_paths"] = pass_through;
  state.counters["refused_paths"] = refused;
  state.counters["refused_steps"] = static_cast<double>(refused_steps);
  state.counters["finer_steps"] = static_cast<double>(finer_steps);
  state.counters["diverged_paths"] = diverged;
  state.counters["paths_node_over_1m_s"] = over;
  state.counters["fastest_node_m_s"] = fastest;
  state.counters["median_fastest_node_m_s"] = speeds.empty() ? 0.0 : speeds[speeds.size() / 2];
  state.counters["cpu_s"] = cpu;
  const engine::Scene& scene = model.scene();
  for (std::size_t o = 0; o < scene.objects.size(); ++o) {
    std::vector<double> a, b;
    for (std::size_t k = 0; k < results.size(); ++k) {
      a.push_back(results[k].features[o]);
      b.push_back(set.voxel[k][o]);
    }
    if (*std::max_element(b.begin(), b.end()) > 0)
      state.counters["rho_" + scene.objects[o].name] = bench::rank_correlation(a, b);
  }
}

void BM_SamplePathsCube6(benchmark::State& state) {
  const engine::VoxelModel model(cube6());
  const PathSet set = sample_paths(
      model, bench::cube6_demos(model.scene(), 4, learning::SamplerSettings{}.waypoints));
  run_paths(state, model, set);
}
BENCHMARK(BM_SamplePathsCube6)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

void BM_SamplePathsBox(benchmark::State& state) {
  const engine::VoxelModel model(closed_box());
  run_paths(state, model, generated_sample_paths(model));
}
BENCHMARK(BM_SamplePathsBox)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

void BM_SamplePathsPrism(benchmark::State& state) {
  const engine::VoxelModel model(hex_prism());
  run_paths(state, model, generated_sample_paths(model));
}
BENCHMARK(BM_SamplePathsPrism)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

// The closed box's sample paths (the same paths as BM_SamplePathsBox: the voxel model and the
// tasks do not depend on the lattice) on a finer simulation lattice, spacing in mm.
void BM_BoxSamplesOnFinerLattice(benchmark::State& state) {
  engine::Scene scene = closed_box();
  scene.simulation.node_spacing = 1e-3 * static_cast<double>(state.range(0));
  const engine::VoxelModel model(scene);
  run_paths(state, model, generated_sample_paths(model));
}
BENCHMARK(BM_BoxSamplesOnFinerLattice)
    ->ArgName("spacing_mm")
    ->Arg(35)
    ->Arg(25)
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->UseRealTime();

// Every 10th of the same paths (31) on a lattice of range(0) x 0.1 mm with quasi-static steps
// (damping 1: no velocity is carried from one substep to the next).
void BM_BoxSamplesQuasiStatic(benchmark::State& state) {
  engine::Scene scene = closed_box();
  scene.simulation.node_spacing = 1e-4 * static_cast<double>(state.range(0));
  scene.simulation.damping = 1.0;
  const engine::VoxelModel model(scene);
  const PathSet all = generated_sample_paths(model);
  PathSet every_tenth;
  for (std::size_t k = 0; k < all.paths.size(); k += 10) {
    every_tenth.paths.push_back(all.paths[k]);
    every_tenth.voxel.push_back(all.voxel[k]);
  }
  run_paths(state, model, every_tenth);
}
BENCHMARK(BM_BoxSamplesQuasiStatic)
    ->ArgName("spacing_0.1mm")
    ->Arg(250)
    ->Arg(125)
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->UseRealTime();

// How much a path's outcome depends on rounding: the box's 303 paths as given and with every
// pose's position moved by 1e-12 m along (1, 1, 1). Counters: the paths whose results differ at
// all, the paths that have a refused step (an undone divergence) in one run and not the other,
// both runs' counts, and over the object features above 1e-6 m^3 in either run the relative
// change (median, 90th percentile, largest) and how many change by more than 10 %.
void BM_SamplePathsBoxShifted(benchmark::State& state) {
  const engine::VoxelModel model(closed_box());
  const PathSet set = generated_sample_paths(model);
  std::vector<std::vector<engine::Pose>> shifted = set.paths;
  for (auto& path : shifted)
    for (auto& pose : path) pose.position += 1e-12 * Eigen::Vector3d(1, 1, 1);
  const auto sim_model = engine::make_soft_body_model(model.scene());
  std::vector<engine::SimulatedPath> given, moved;
  for (auto _ : state) {
    given = simulate_all(sim_model, set.paths);
    moved = simulate_all(sim_model, shifted);
  }
  int differing = 0, refused_flips = 0, diverged_flips = 0, refused[2] = {0, 0},
      diverged[2] = {0, 0}, over_10pct = 0;
  std::vector<double> changes;
  for (std::size_t k = 0; k < given.size(); ++k) {
    const engine::SimulatedPath& a = given[k];
    const engine::SimulatedPath& b = moved[k];
    differing += a.state_hash != b.state_hash || a.features != b.features;
    refused_flips += (a.refused_steps > 0) != (b.refused_steps > 0);
    diverged_flips += mentions(a, "blow-up") != mentions(b, "blow-up");
    refused[0] += a.refused_steps > 0;
    refused[1] += b.refused_steps > 0;
    diverged[0] += mentions(a, "blow-up");
    diverged[1] += mentions(b, "blow-up");
    for (std::size_t o = 0; o < a.features.size(); ++o) {
      const double larger = std::max(a.features[o], b.features[o]);
      if (!(larger > 1e-6)) continue;
      changes.push_back(std::abs(a.features[o] - b.features[o]) / larger);
      over_10pct += changes.back() > 0.1;
    }
  }
  std::sort(changes.begin(), changes.end());
  state.counters["paths"] = static_cast<double>(given.size());
  state.counters["paths_differing"] = differing;
  state.counters["refused_flag_flips"] = refused_flips;
  state.counters["diverged_flag_flips"] = diverged_flips;
  state.counters["refused_paths_given"] = refused[0];
  state.counters["refused_paths_shifted"] = refused[1];
  state.counters["diverged_paths_given"] = diverged[0];
  state.counters["diverged_paths_shifted"] = diverged[1];
  state.counters["features_compared"] = static_cast<double>(changes.size());
  state.counters["features_over_10pct"] = over_10pct;
  if (!changes.empty()) {
    state.counters["feature_change_median"] = changes[changes.size() / 2];
    state.counters["feature_change_p90"] = changes[changes.size() * 9 / 10];
    state.counters["feature_change_max"] = changes.back();
  }
}
BENCHMARK(BM_SamplePathsBoxShifted)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

// A push of the refinement table: the scene, the path, and the objects whose features it moves.
struct Push {
  engine::Scene scene;
  std::vector<engine::Pose> poses;
  std::vector<std::string> objects;
};

// From outside an enclosure along a mitred seam towards its inner corner `corner` (z = 0), 0.45 m,
// 5 mm towards the first object, the tip ending at the corner (0.6 m probe).
std::vector<engine::Pose> seam_push(const Eigen::Vector3d& corner, const Eigen::Vector3d& inward,
                                    const Eigen::Vector3d& towards_first) {
  const Eigen::Vector3d end_tip = corner + 0.005 * towards_first;
  const Eigen::Vector3d start_tip = end_tip - 0.45 * inward;
  return {engine::pose_from_axis(start_tip - 0.3 * inward, inward),
          engine::pose_from_axis(end_tip - 0.3 * inward, inward)};
}

Push make_push(int which) {
  if (which <= 1) {
    const std::string name = which == 0 ? "cube6-face-push" : "cube6-seam-push";
    const engine::ProbePath path =
        engine::read_path(std::string(SENSEI_ASSETS_DIR) + "/paths/" + name + ".csv");
    return {cube6(), path.poses, {"L1", "M1"}};
  }
  if (which == 2) {
    const Eigen::Vector3d inward = Eigen::Vector3d(-1, -1, 0).normalized();
    return {closed_box(),
            seam_push({0.35, 0.45, 0}, inward, Eigen::Vector3d(1, -1, 0).normalized()),
            {"XP", "YP"}};
  }
  const double c30 = std::cos(M_PI / 6), s30 = std::sin(M_PI / 6);
  const Eigen::Vector3d corner = (0.4 / c30) * Eigen::Vector3d(c30, s30, 0);
  return {hex_prism(),
          seam_push(corner, -corner.normalized(), Eigen::Vector3d(s30, -c30, 0)),
          {"wall0", "wall1"}};
}

// One push on each lattice of `spacings` (m, coarsest first; damping `damping`, negative: the
// scene's): each object's feature (x 1e-6 m^3) per lattice, its change from the first to the
// third lattice (%), the fastest node over all lattices, refused steps and warnings.
void refine(benchmark::State& state, const std::vector<double>& spacings, double damping) {
  const Push push = make_push(static_cast<int>(state.range(0)));
  std::map<double, engine::SimulatedPath> results;
  for (auto _ : state) {
    for (const double spacing : spacings) {
      engine::Scene refined = push.scene;
      refined.simulation.node_spacing = spacing;
      if (damping >= 0) refined.simulation.damping = damping;
      results[spacing] = engine::simulate_path(refined, push.poses);
    }
  }
  double fastest = 0, refused = 0, warnings = 0;
  for (const double spacing : spacings) {
    const engine::SimulatedPath& r = results[spacing];
    char cm[16];  // mm, with a decimal only where the spacing has one (12.5)
    const double mm = spacing * 1000;
    std::snprintf(cm, sizeof cm, std::abs(mm - std::round(mm)) < 1e-9 ? "%.0f" : "%.1f", mm);
    fastest = std::max(fastest, r.fastest_node);
    refused += r.refused_steps;
    warnings += static_cast<double>(r.warnings.size());
    state.counters[std::string("fastest_node_") + cm + "mm"] = r.fastest_node;
    for (const std::string& name : push.objects) {
      const double f = r.features[push.scene.object_index(name)];
      state.counters[name + "_" + cm + "mm"] = 1e6 * f;
    }
  }
  for (const std::string& name : push.objects) {
    const int o = push.scene.object_index(name);
    const double coarse = results[spacings[0]].features[o], fine = results[spacings[2]].features[o];
    state.counters[name + "_change_pct"] = coarse > 0 ? 100 * (fine - coarse) / coarse : 0.0;
  }
  state.counters["fastest_node_m_s"] = fastest;
  state.counters["refused_steps"] = refused;
  state.counters["warnings"] = warnings;
}

// One push at 5, 3.5, 2.5 and 2 cm: the change is from 5 to 2.5 cm.
void BM_Refinement(benchmark::State& state) {
  refine(state, {0.05, 0.035, 0.025, 0.02}, -1);
}
BENCHMARK(BM_Refinement)
    ->ArgName("push")  // 0 cube6 face, 1 cube6 seam, 2 box seam XP/YP, 3 prism seam wall0/wall1
    ->DenseRange(0, 3)
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->UseRealTime();

// The same pushes at 2.5, 1.5 and 1.25 cm (a lattice about the probe's radius) with quasi-static
// steps (damping 1); the change is from 2.5 to 1.25 cm.
void BM_RefinementQuasiStatic(benchmark::State& state) {
  refine(state, {0.025, 0.015, 0.0125}, 1.0);
}
BENCHMARK(BM_RefinementQuasiStatic)
    ->ArgName("push")
    ->DenseRange(0, 3)
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->UseRealTime();

}  // namespace
BENCHMARK_MAIN();
