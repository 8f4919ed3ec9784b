// Deformation cost throughput on cube6 at its default resolution.
// Run through `./run.sh bench`, which pins it to one core and writes JSON.
#include <benchmark/benchmark.h>

#include <random>

#include "sensei/engine/deformation_cost.hpp"
#include "sensei/engine/scene_loader.hpp"

namespace {

using namespace sensei::engine;

const VoxelModel& cube6() {
  static const VoxelModel model(load_scene(std::string(SENSEI_ASSETS_DIR) + "/scenes/cube6.json"));
  return model;
}

// Poses whose tips lie within `depth` of a seam between two faces, pointing inwards: the probe
// touches material in most of them.
std::vector<Pose> seam_poses(int count, double depth, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> z(-0.4, 0.4), d(0.0, depth), jitter(-0.01, 0.01),
      tilt(-0.2, 0.2);
  std::vector<Pose> poses;
  for (int k = 0; k < count; ++k) {
    const Eigen::Vector3d axis =
        Eigen::Vector3d(-1 + tilt(rng), -1 + tilt(rng), tilt(rng)).normalized();
    const Eigen::Vector3d tip(0.505 + jitter(rng), 0.505 - jitter(rng), z(rng));
    const Eigen::Vector3d t = tip + axis * d(rng);
    poses.push_back(pose_from_axis(t - 0.3 * axis, axis));
  }
  return poses;
}

// Poses anywhere in the workspace, any direction: mostly free space.
std::vector<Pose> random_poses(int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.3, 1.3), n(-1, 1);
  std::vector<Pose> poses;
  for (int k = 0; k < count; ++k) {
    poses.push_back(pose_from_axis({u(rng), u(rng), u(rng)}, {n(rng), n(rng), n(rng) + 1e-3}));
  }
  return poses;
}

void run_configurations(benchmark::State& state, const std::vector<Pose>& poses) {
  const DeformationCost cost(cube6());
  std::size_t i = 0, touching = 0;
  for (auto _ : state) {
    const CostEvaluation c = cost.configuration(poses[i++ % poses.size()]);
    benchmark::DoNotOptimize(c.features.data());
    double total = 0;
    for (double f : c.features) total += f;
    touching += total > 0 || !c.valid;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["evaluations_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["touching_fraction"] = static_cast<double>(touching) / state.iterations();
}

void BM_ConfigurationCost_RandomWorkspace(benchmark::State& state) {
  run_configurations(state, random_poses(4096, 1));
}
// Random workspace poses that touch no material: what culling alone costs.
void BM_ConfigurationCost_FreeSpace(benchmark::State& state) {
  const DeformationCost cost(cube6());
  std::vector<Pose> free_poses;
  for (const Pose& p : random_poses(20000, 3)) {
    const CostEvaluation c = cost.configuration(p);
    double total = 0;
    for (double f : c.features) total += f;
    if (c.valid && total == 0) free_poses.push_back(p);
  }
  run_configurations(state, free_poses);
}
void BM_ConfigurationCost_SeamContact(benchmark::State& state) {
  run_configurations(state, seam_poses(4096, 0.3, 2));
}

// Motion cost of pushing 0.3 m through the L1/M1 seam (tip path), per metre of travel.
void BM_MotionCost_SeamPush(benchmark::State& state) {
  const DeformationCost cost(cube6());
  const Eigen::Vector3d axis = Eigen::Vector3d(-1, -1, 0).normalized();
  const Eigen::Vector3d tip0(0.7535, 0.7465, 0.0);
  const double travel = 0.45;
  const Pose a = pose_from_axis(tip0 - 0.3 * axis, axis);
  const Pose b = pose_from_axis(tip0 + travel * axis - 0.3 * axis, axis);
  DisplacedVoxels displaced(cube6().grid());
  for (auto _ : state) {
    displaced.clear();
    cost.displace(a, displaced);
    const CostEvaluation m = cost.motion(a, b, displaced);
    benchmark::DoNotOptimize(m.features.data());
  }
  state.counters["metres_per_s"] = benchmark::Counter(
      travel * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["steps_per_motion"] = cost.steps_between(a, b);
}

// Building the voxel model of cube6 (voxelisation + adjacency), and its environment SDF.
void BM_VoxelModel_Cube6(benchmark::State& state) {
  const Scene scene = load_scene(std::string(SENSEI_ASSETS_DIR) + "/scenes/cube6.json");
  for (auto _ : state) {
    VoxelModel model(scene);
    benchmark::DoNotOptimize(model.environment_sdf().values().data());
  }
}

BENCHMARK(BM_ConfigurationCost_RandomWorkspace);
BENCHMARK(BM_ConfigurationCost_FreeSpace);
BENCHMARK(BM_ConfigurationCost_SeamContact);
BENCHMARK(BM_MotionCost_SeamPush)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_VoxelModel_Cube6)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
