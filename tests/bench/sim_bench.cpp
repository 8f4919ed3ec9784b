// Soft-body simulation cost on cube6 at its default settings: building the model (meshes, masses,
// links) and a state over it, and executing the bundled seam and face pushes, per step and per
// path, with the axis-depth figure of each.
// Run through `./run.sh bench`, which pins it to one core and writes JSON.
#include <benchmark/benchmark.h>

#include "sensei/engine/path.hpp"
#include "sensei/engine/scene_loader.hpp"
#include "sensei/engine/soft_body_simulation.hpp"

namespace {

using namespace sensei::engine;

Scene cube6() {
  return load_scene(std::string(SENSEI_ASSETS_DIR) + "/scenes/cube6.json");
}

void run_path(benchmark::State& state, const char* path_name) {
  const Scene scene = cube6();
  const ProbePath path = read_path(std::string(SENSEI_ASSETS_DIR) + "/paths/" + path_name + ".csv");
  SimulatedPath result;
  for (auto _ : state) {
    result = simulate_path(scene, path.poses);
    benchmark::DoNotOptimize(result.features.data());
  }
  state.counters["steps"] = result.steps;
  state.counters["simulated_s"] = result.simulated_seconds;
  state.counters["ms_per_step"] =
      benchmark::Counter(1e-3 * result.steps * state.iterations(),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["axis_depth_mm"] = 1e3 * result.max_axis_depth;
}

// make_soft_body_model: what every simulation of a scene shares.
void BM_Cube6_Model(benchmark::State& state) {
  const Scene scene = cube6();
  for (auto _ : state) {
    auto model = make_soft_body_model(scene);
    benchmark::DoNotOptimize(model.get());
  }
}

// A fresh state (Bullet's soft bodies, links and tetrahedra) over a model built once.
void BM_Cube6_State(benchmark::State& state) {
  const auto model = make_soft_body_model(cube6());
  for (auto _ : state) {
    SoftBodySimulation sim(model);
    benchmark::DoNotOptimize(sim.steps());
  }
}

void BM_Simulate_Cube6SeamPush(benchmark::State& state) {
  run_path(state, "cube6-seam-push");
}
void BM_Simulate_Cube6FacePush(benchmark::State& state) {
  run_path(state, "cube6-face-push");
}

BENCHMARK(BM_Cube6_Model)->Unit(benchmark::kMillisecond)->Iterations(10);
BENCHMARK(BM_Cube6_State)->Unit(benchmark::kMillisecond)->Iterations(10);
BENCHMARK(BM_Simulate_Cube6SeamPush)->Unit(benchmark::kSecond)->Iterations(2);
BENCHMARK(BM_Simulate_Cube6FacePush)->Unit(benchmark::kSecond)->Iterations(2);

}  // namespace

BENCHMARK_MAIN();
