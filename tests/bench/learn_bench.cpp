// Learning throughput: sample generation, feature evaluation of sample
// paths on cube6 with either extractor, and recovery on 12 demonstrations x 100 samples.
// `./run.sh bench` pins it to one core; for the 2-core figures of docs/results.md run it unpinned.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "bench_support.hpp"
#include "sensei/engine/feature_extractor.hpp"
#include "sensei/engine/scene_loader.hpp"
#include "sensei/engine/task.hpp"
#include "sensei/learning/demonstration_samples.hpp"
#include "sensei/learning/path_sampler.hpp"
#include "sensei/learning/recovery.hpp"

namespace {

using namespace sensei;

const engine::VoxelModel& cube6() {
  static const engine::VoxelModel model(
      engine::load_scene(std::string(SENSEI_ASSETS_DIR) + "/scenes/cube6.json"));
  return model;
}

std::vector<learning::DemonstrationPath> cube6_demos(int copies, int waypoints) {
  return bench::cube6_demos(cube6().scene(), copies, waypoints);
}

void BM_SampleGeneration(benchmark::State& state) {
  learning::SamplerSettings settings;
  const learning::PathSampler sampler(cube6().scene(), settings, &cube6());
  const auto demos = cube6_demos(1, settings.waypoints);
  std::uint64_t l = 0;
  long redraws = 0;
  for (auto _ : state) {
    const auto s = sampler.sample(demos[0].waypoints, demos[0].planes, 0, 0, l++);
    redraws += s.redraws;
    benchmark::DoNotOptimize(s.poses.data());
  }
  state.counters["samples_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["redraws_per_sample"] = static_cast<double>(redraws) / state.iterations();
}
BENCHMARK(BM_SampleGeneration)->Unit(benchmark::kMicrosecond);

// Samples plus features of `demos x samples` paths (sample_demonstrations, no optimizer rounds),
// on as many threads as TBB gets.
void run_features(benchmark::State& state, const std::string& extractor_name, int copies,
                  int samples) {
  learning::SamplerSettings settings;
  settings.samples = samples;
  const learning::PathSampler sampler(cube6().scene(), settings, &cube6());
  const auto extractor = engine::make_feature_extractor(extractor_name, cube6());
  const auto demos = cube6_demos(copies, settings.waypoints);
  learning::SamplingOptions options;
  options.optimizer_rounds = 0;
  long paths = 0;
  for (auto _ : state) {
    const auto report = learning::sample_demonstrations(demos, sampler, *extractor, options);
    paths += report.paths_evaluated;
    benchmark::DoNotOptimize(report.demos.data());
  }
  state.counters["paths"] = static_cast<double>(paths) / state.iterations();
  state.counters["paths_per_s"] =
      benchmark::Counter(static_cast<double>(paths), benchmark::Counter::kIsRate);
}

// 12 demonstrations x 100 samples = 1,212 paths (the demonstrations included).
void BM_VoxelFeatures1200(benchmark::State& state) {
  run_features(state, "voxel", 4, 100);
}
BENCHMARK(BM_VoxelFeatures1200)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

// The simulated extractor on 3 demonstrations x 1 sample = 6 paths (a quick figure; the 1,200
// paths are BM_SimFeatures1200).
void BM_SimFeatures6(benchmark::State& state) {
  run_features(state, "sim", 1, 1);
}
BENCHMARK(BM_SimFeatures6)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

// 12 demonstrations x 100 samples = 1,212 paths through the simulator (the time), then the same
// paths (same sampler seed) through the voxel model: per object, the rank correlation of the
// simulated and the voxel feature over the 1,212 paths (counter rho_<object>).
void BM_SimFeatures1200(benchmark::State& state) {
  learning::SamplerSettings settings;
  settings.samples = 100;
  const learning::PathSampler sampler(cube6().scene(), settings, &cube6());
  const auto demos = cube6_demos(4, settings.waypoints);
  learning::SamplingOptions options;
  options.optimizer_rounds = 0;
  learning::SamplingReport sim;
  for (auto _ : state) {
    const auto extractor = engine::make_feature_extractor("sim", cube6());
    sim = learning::sample_demonstrations(demos, sampler, *extractor, options);
  }
  const auto voxel_extractor = engine::make_feature_extractor("voxel", cube6());
  const auto voxel = learning::sample_demonstrations(demos, sampler, *voxel_extractor, options);
  const engine::Scene& scene = cube6().scene();
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    std::vector<double> a, b;
    for (std::size_t k = 0; k < sim.demos.size(); ++k) {
      a.push_back(sim.demos[k].demo.features[i]);
      b.push_back(voxel.demos[k].demo.features[i]);
      for (std::size_t l = 0; l < sim.demos[k].sample_features.size(); ++l) {
        if (sim.demos[k].sample_features[l].features.empty() ||
            voxel.demos[k].sample_features[l].features.empty())
          continue;
        a.push_back(sim.demos[k].sample_features[l].features[i]);
        b.push_back(voxel.demos[k].sample_features[l].features[i]);
      }
    }
    state.counters["rho_" + scene.objects[i].name] = bench::rank_correlation(a, b);
  }
  state.counters["paths"] = static_cast<double>(sim.paths_evaluated);
}
BENCHMARK(BM_SimFeatures1200)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

// Synthetic recovery input of cube6's shape: 12 demonstrations (adjacent pairs of 6 objects),
// 100 samples each, optimal under S = (0.2, 0.2, 0.4, 0.4, 0.8, 0.8).
std::vector<learning::FeatureSet> synthetic_sets() {
  const std::vector<double> truth = {0.2, 0.2, 0.4, 0.4, 0.8, 0.8};
  // Faces 0/1, 2/3, 4/5 are opposite; every other pair is adjacent.
  std::vector<std::pair<int, int>> pairs;
  for (int a = 0; a < 6; ++a)
    for (int b = a + 1; b < 6; ++b)
      if (b != a + 1 || a % 2 == 1) pairs.emplace_back(a, b);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<learning::FeatureSet> sets;
  for (const auto& [a, b] : pairs) {
    std::vector<std::vector<double>> paths;
    for (int l = 0; l < 101; ++l) {
      std::vector<double> v(6, 0.0);
      const double share = u(rng), amount = 0.5 + u(rng);
      v[a] = share * amount;
      v[b] = (1 - share) * amount;
      paths.push_back(v);
    }
    std::size_t best = 0;
    auto cost = [&](const std::vector<double>& v) {
      double c = 0;
      for (int i = 0; i < 6; ++i) c += truth[i] * v[i];
      return c;
    };
    for (std::size_t l = 1; l < paths.size(); ++l)
      if (cost(paths[l]) < cost(paths[best])) best = l;
    learning::FeatureSet set;
    set.demo = paths[best];
    for (std::size_t l = 0; l < paths.size(); ++l)
      if (l != best) set.samples.push_back(paths[l]);
    sets.push_back(set);
  }
  return sets;
}

void run_recovery(benchmark::State& state, learning::RecoveryForm form) {
  const auto sets = synthetic_sets();
  learning::RecoverySettings settings;
  settings.form = form;
  int evaluations = 0;
  for (auto _ : state) {
    const auto r = learning::recover(sets, 6, settings);
    evaluations = r.evaluations;
    benchmark::DoNotOptimize(r.objective);
  }
  state.counters["demos"] = static_cast<double>(sets.size());
  state.counters["evaluations"] = evaluations;
}
void BM_RecoveryRatio12x100(benchmark::State& state) {
  run_recovery(state, learning::RecoveryForm::kRatio);
}
void BM_RecoveryLoglik12x100(benchmark::State& state) {
  run_recovery(state, learning::RecoveryForm::kLogLikelihood);
}
BENCHMARK(BM_RecoveryRatio12x100)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RecoveryLoglik12x100)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
