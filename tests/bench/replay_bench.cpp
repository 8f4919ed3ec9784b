// Headless replay speed of a cube6 demonstration (target: at least 5x real
// time). The scripted cube6-L1-M1 demonstration is recorded once, then replayed: the whole
// `replay_demonstration` (re-simulation, bit-for-bit pose comparison and both extractors' final
// features), and the re-simulation alone. `real_time_factor` = simulated seconds / wall seconds.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <string>

#include "sensei/app/capture/input_device.hpp"
#include "sensei/app/capture/recording.hpp"
#include "sensei/engine/scene_loader.hpp"
#include "sensei/engine/soft_body_simulation.hpp"
#include "sensei/engine/task.hpp"

namespace {

using namespace sensei;

struct Recorded {
  engine::Scene scene;
  app::capture::Demonstration demo;
};

const Recorded& recorded() {
  static const Recorded r = [] {
    const std::string assets = SENSEI_ASSETS_DIR;
    Recorded out{engine::load_scene(assets + "/scenes/cube6.json"), {}};
    const auto task = engine::read_task(assets + "/tasks/cube6-L1-M1.json", out.scene);
    app::capture::ScriptDevice device(assets + "/inputs/cube6-L1-M1.json");
    const std::string file = (std::filesystem::temp_directory_path() /
                              ("sensei-replay-bench-" + std::to_string(::getpid()) + ".demo"))
                                 .string();
    app::capture::record_demonstration(out.scene, task, device, file, /*force=*/true);
    out.demo = app::capture::read_demonstration(file);
    std::filesystem::remove(file);
    return out;
  }();
  return r;
}

void report(benchmark::State& state, const app::capture::Demonstration& demo) {
  const double simulated = demo.steps.size() * demo.time_step;
  state.counters["steps"] = static_cast<double>(demo.steps.size());
  state.counters["simulated_s"] = simulated;
  // Rate counters divide by the measured time: simulated seconds per wall second.
  state.counters["real_time_factor"] =
      benchmark::Counter(simulated * state.iterations(), benchmark::Counter::kIsRate);
}

void BM_Replay_Cube6L1M1_Whole(benchmark::State& state) {
  const Recorded& r = recorded();
  for (auto _ : state) {
    const app::capture::ReplayResult result = app::capture::replay_demonstration(r.scene, r.demo);
    if (result.first_divergence >= 0) state.SkipWithError("the replay diverged");
  }
  report(state, r.demo);
}

void BM_Replay_Cube6L1M1_SimulationOnly(benchmark::State& state) {
  const Recorded& r = recorded();
  const auto task =
      engine::task_from_json(nlohmann::json::parse(r.demo.task_json), "bench", r.scene);
  for (auto _ : state) {
    const auto simulation =
        app::capture::task_simulation(r.scene, task);  // as the replay sets it up
    engine::SoftBodySimulation& sim = *simulation;
    for (const auto& step : r.demo.steps) {
      sim.step(app::capture::apply_command(sim.probe_pose(), step.command, r.demo.time_step,
                                           r.scene.probe_kind()));
    }
    benchmark::DoNotOptimize(sim.state_hash());
  }
  report(state, r.demo);
}

BENCHMARK(BM_Replay_Cube6L1M1_Whole)->Unit(benchmark::kSecond)->Iterations(3)->UseRealTime();
BENCHMARK(BM_Replay_Cube6L1M1_SimulationOnly)
    ->Unit(benchmark::kSecond)
    ->Iterations(3)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
