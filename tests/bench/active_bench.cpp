// Active learning: Algorithm 2 task generation on cube6 and Algorithm 1 on the cube6
// octahedron. Run through `./run.sh bench`, which pins it to one core and writes JSON.
#include <benchmark/benchmark.h>

#include "sensei/engine/scene_loader.hpp"
#include "sensei/learning/preference_graph.hpp"
#include "sensei/learning/task_generation.hpp"

namespace {

using namespace sensei;

const engine::VoxelModel& cube6() {
  static const engine::VoxelModel model(
      engine::load_scene(std::string(SENSEI_ASSETS_DIR) + "/scenes/cube6.json"));
  return model;
}

// One task per iteration, cycling through the 12 adjacent pairs and fresh seeds; the model's
// SDFs are computed before timing starts.
void BM_GenerateCube6Task(benchmark::State& state) {
  const auto& model = cube6();
  model.environment_sdf();
  for (int i = 0; i < static_cast<int>(model.object_count()); ++i) model.object_sdf(i);
  learning::TaskGenerator generator(model);
  const auto& pairs = model.adjacency();
  std::uint64_t k = 0;
  double tries = 0;
  for (auto _ : state) {
    const auto& p = pairs[k % pairs.size()];
    const auto g = generator.generate(p.a, p.b, 1000 + k);
    benchmark::DoNotOptimize(g.task.target.data());
    tries += g.tries;
    ++k;
  }
  state.counters["tries_per_task"] = tries / static_cast<double>(state.iterations());
}
BENCHMARK(BM_GenerateCube6Task)->Unit(benchmark::kMillisecond);

// A whole Algorithm 1 run on the octahedron with the ground-truth oracle.
void BM_CollectOctahedron(benchmark::State& state) {
  std::vector<std::pair<int, int>> pairs;
  for (int a = 0; a < 6; ++a) {
    for (int b = a + 1; b < 6; ++b) {
      if (a / 2 != b / 2) pairs.emplace_back(a, b);
    }
  }
  const learning::AdjacencyGraph adjacency(6, pairs);
  const auto oracle = learning::sensitivity_oracle({0.2, 0.2, 0.4, 0.4, 0.8, 0.8});
  std::uint64_t seed = 1;
  double asked = 0;
  for (auto _ : state) {
    const auto r = learning::collect_demonstrations(adjacency, {false, seed++}, oracle);
    asked += static_cast<double>(r.asked.size());
  }
  state.counters["demonstrations"] = asked / static_cast<double>(state.iterations());
}
BENCHMARK(BM_CollectOctahedron)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
