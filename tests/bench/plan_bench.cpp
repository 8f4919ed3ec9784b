// Planning benchmarks: edge check time (sweep + incremental puncture/cut/void check),
// RRT* iterations per second and edge-state bytes per tree node on cube6, their growth with voxel
// resolution, and the time RRT* takes to come within 10% of its final best cost over seeds.
// Run through `./run.sh bench` (pinned to one core) or directly, e.g.
//   ./build/tests/bench/plan_bench --benchmark_filter=EdgeCheck
#include <benchmark/benchmark.h>

#include <ctime>
#include <map>
#include <memory>
#include <random>

#include <nlohmann/json.hpp>

#include "sensei/engine/path.hpp"
#include "sensei/engine/scene_loader.hpp"
#include "sensei/engine/sensitivities.hpp"
#include "sensei/engine/task.hpp"
#include "sensei/planning/planner.hpp"
#include "sensei/planning/puncture_checker.hpp"

namespace {

using namespace sensei;

struct Cube6 {
  explicit Cube6(double voxel) {
    scene = engine::load_scene(std::string(SENSEI_ASSETS_DIR) + "/scenes/cube6.json");
    scene.voxel_size = voxel;
    model = std::make_unique<engine::VoxelModel>(scene);
    cost = std::make_unique<engine::DeformationCost>(*model);
    for (const auto& s : engine::ground_truth_sensitivities(scene)) truth.push_back(*s);
  }
  engine::DemonstrationTask task(const std::string& name) const {
    return engine::read_task(std::string(SENSEI_ASSETS_DIR) + "/tasks/" + name + ".json", scene);
  }
  engine::Scene scene;
  std::unique_ptr<engine::VoxelModel> model;
  std::unique_ptr<engine::DeformationCost> cost;
  std::vector<double> truth;
};

const Cube6& cube6(double voxel) {
  static std::map<double, std::unique_ptr<Cube6>> cache;
  auto& c = cache[voxel];
  if (!c) c = std::make_unique<Cube6>(voxel);
  return *c;
}

// Edges of the planner's length (0.05 x workspace diagonal = 0.225 m at most; here 0.1 m) near
// the straight L1/H1 seam insertion: the start moved 0..0.25 m along the axis, then a step with
// the axis tilted up to 0.05 rad and the centre offset up to 3 cm per axis (into the faces). The
// parent is the record at the edge's start, reached by one straight edge from the task start.
struct EdgeSet {
  std::vector<engine::Pose> from, to;
};
EdgeSet seam_edges(const engine::DemonstrationTask& task, int count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> depth(0.0, 0.25), off(-0.03, 0.03), tilt(-0.05, 0.05);
  const Eigen::Vector3d axis = task.start.rotation * Eigen::Vector3d::UnitZ();
  EdgeSet e;
  for (int k = 0; k < count; ++k) {
    const engine::Pose a = engine::pose_from_axis(task.start.position + depth(rng) * axis, axis);
    const Eigen::Vector3d tilted =
        (axis + Eigen::Vector3d(tilt(rng), tilt(rng), tilt(rng))).normalized();
    e.from.push_back(a);
    e.to.push_back(engine::pose_from_axis(
        a.position + 0.1 * tilted + Eigen::Vector3d(off(rng), off(rng), off(rng)), tilted));
  }
  return e;
}

// Full edge check: the sweep (DeformationCost::motion) plus the incremental topology check,
// with a fresh chain of two records per edge (root -> a), so the chain is rebuilt every time.
void BM_EdgeCheck(benchmark::State& state) {
  const double voxel = state.range(0) * 1e-4;
  const Cube6& c = cube6(voxel);
  const engine::DemonstrationTask task = c.task("cube6-L1-H1");
  const EdgeSet edges = seam_edges(task, 256, 1);
  planning::PunctureChecker checker(*c.cost);
  std::size_t i = 0;
  long valid = 0, cells = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % edges.from.size();
    state.PauseTiming();
    const int root = checker.reset(task.start);
    const planning::Extension first = checker.extend(root, task.start, edges.from[k]);
    state.ResumeTiming();
    if (!first.valid()) continue;
    const planning::Extension e = checker.extend(first.record, edges.from[k], edges.to[k]);
    valid += e.valid();
    if (e.valid()) cells += static_cast<long>(checker.records()[e.record].cells.size());
  }
  state.counters["edges_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["valid_fraction"] = static_cast<double>(valid) / state.iterations();
  state.counters["removed_cells_per_valid_edge"] =
      valid == 0 ? 0.0 : static_cast<double>(cells) / valid;
  state.counters["grid_cells"] = static_cast<double>(c.model->grid().cell_count());
}
BENCHMARK(BM_EdgeCheck)->Arg(100)->Arg(75)->Arg(50)->Unit(benchmark::kMicrosecond);

// The topology part alone: the edge's swept cells are computed outside the timing.
void BM_EdgeTopologyOnly(benchmark::State& state) {
  const Cube6& c = cube6(state.range(0) * 1e-4);
  const engine::DemonstrationTask task = c.task("cube6-L1-H1");
  const EdgeSet edges = seam_edges(task, 256, 1);
  planning::PunctureChecker checker(*c.cost);
  engine::DisplacedVoxels displaced(c.model->grid());
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % edges.from.size();
    state.PauseTiming();
    const int root = checker.reset(task.start);
    const planning::Extension first = checker.extend(root, task.start, edges.from[k]);
    displaced.clear();
    c.cost->displace(edges.from[k], displaced);
    const std::size_t before = displaced.cells().size();
    c.cost->motion(edges.from[k], edges.to[k], displaced);
    const std::vector<std::uint32_t> swept(displaced.cells().begin() + before,
                                           displaced.cells().end());
    // Rebuild the parent's removed set outside the timing too.
    if (first.valid()) checker.extend(first.record, edges.from[k], edges.from[k]);
    state.ResumeTiming();
    if (!first.valid()) continue;
    benchmark::DoNotOptimize(checker.extend(first.record, edges.to[k], swept));
  }
  state.counters["edges_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_EdgeTopologyOnly)->Arg(100)->Arg(50)->Unit(benchmark::kMicrosecond);

// One RRT* plan of `range(1)` seconds on cube6-L1-H1 with the true values.
void BM_RRTstar(benchmark::State& state) {
  const Cube6& c = cube6(state.range(0) * 1e-4);
  const engine::DemonstrationTask task = c.task("cube6-L1-H1");
  planning::PlanSettings s;
  s.time_limit = static_cast<double>(state.range(1));
  planning::PlanResult r;
  for (auto _ : state) {
    r = planning::plan(*c.cost, task, c.truth, s);
    ++s.seed;
  }
  state.counters["iterations_per_s"] = r.iterations / r.time;
  state.counters["tree_nodes"] = static_cast<double>(r.tree_nodes);
  state.counters["bytes_per_node"] = r.bytes_per_node;
  state.counters["edge_checks_per_s"] = r.edges_checked / r.time;
  state.counters["solved"] = r.status == planning::PlanStatus::kSolved;
  state.counters["true_cost"] = r.true_cost.value_or(-1.0);
}
BENCHMARK(BM_RRTstar)
    ->Args({100, 10})
    ->Args({75, 10})
    ->Args({50, 10})
    ->Iterations(1)
    ->Unit(benchmark::kSecond);

// RRT* iterations per CPU second on cube6-M1-H1 (5 mm voxels, true values, seed 1) with an
// iteration budget, so both variants build the same tree: range(0) = 1 with lazy edge costs (the
// default), 0 with OMPL's own RRT* loop. CPU time is the process's (std::clock), so a shared
// machine slows the wall clock but not this figure.
void BM_RRTstarCube6Iterations(benchmark::State& state) {
  const Cube6& c = cube6(0.005);
  const engine::DemonstrationTask task = c.task("cube6-M1-H1");
  planning::PlanSettings s;
  s.time_limit = 600.0;
  s.max_iterations = 1000;
  s.lazy_edge_costs = state.range(0) != 0;
  planning::PlanResult r;
  double cpu = 0.0;
  for (auto _ : state) {
    const std::clock_t t0 = std::clock();
    r = planning::plan(*c.cost, task, c.truth, s);
    cpu = static_cast<double>(std::clock() - t0) / CLOCKS_PER_SEC;
  }
  state.counters["iterations_per_cpu_s"] = r.iterations / cpu;
  state.counters["sweeps"] = static_cast<double>(r.sweeps);
  state.counters["edge_costs"] = static_cast<double>(r.edge_costs);
  state.counters["planner_cost"] = r.planner_cost;
}
BENCHMARK(BM_RRTstarCube6Iterations)->Arg(0)->Arg(1)->Iterations(1)->Unit(benchmark::kSecond);

// Growth with the number of objects: `n` walls 0.1 m thick in a row along y (0.1 m wide each,
// 1 cm seams), 5 mm voxels, the probe pushed 0.3 m along -x through a random seam or wall
// offset; edges of 0.1 m from a fresh root. Reports the same per-edge time as BM_EdgeCheck.
void BM_EdgeCheckWalls(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  nlohmann::json objects = nlohmann::json::array();
  const double pitch = 0.11, width = 0.1;
  const double y0 = -0.5 * pitch * (n - 1);
  for (int i = 0; i < n; ++i) {
    objects.push_back({{"name", "W" + std::to_string(i)},
                       {"class", "W"},
                       {"shape", {{"type", "box"}, {"size", {0.1, width, 0.4}}}},
                       {"pose", {{"position", {0.0, y0 + pitch * i, 0.0}}}},
                       {"sensitivity", 1.0}});
  }
  const double half_y = 0.5 * pitch * n + 0.1;
  const nlohmann::json doc = {
      {"format", "sensei-scene"},
      {"version", 1},
      {"name", "walls"},
      {"workspace", {{"min", {-0.5, -half_y, -0.5}}, {"max", {0.5, half_y, 0.5}}}},
      {"voxel_size", 0.005},
      {"probe", {{"type", "cylinder"}, {"radius", 0.01}, {"length", 0.3}}},
      {"start", {{"position", {0.35, 0, 0}}, {"axis", {-1, 0, 0}}}},
      {"objects", objects}};
  const std::string file = "/tmp/sensei-plan-bench-walls-" + std::to_string(n) + ".json";
  engine::write_file_atomically(file, doc.dump());
  const engine::VoxelModel model(engine::load_scene(file));
  const engine::DeformationCost cost(model);
  planning::PunctureChecker checker(cost);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> y(y0 - 0.5 * pitch, y0 + pitch * (n - 0.5)),
      depth(0.0, 0.2);
  std::vector<std::pair<engine::Pose, engine::Pose>> edges;
  for (int k = 0; k < 256; ++k) {
    const double x = 0.35 - depth(rng), yy = y(rng);
    edges.emplace_back(engine::pose_from_axis({x, yy, 0}, {-1, 0, 0}),
                       engine::pose_from_axis({x - 0.1, yy, 0}, {-1, 0, 0}));
  }
  std::size_t i = 0;
  long valid = 0;
  for (auto _ : state) {
    const auto& [a, b] = edges[i++ % edges.size()];
    state.PauseTiming();
    const int root = checker.reset(a);
    state.ResumeTiming();
    valid += checker.extend(root, a, b).valid();
  }
  state.counters["objects"] = n;
  state.counters["valid_fraction"] = static_cast<double>(valid) / state.iterations();
  state.counters["grid_cells"] = static_cast<double>(model.grid().cell_count());
}
BENCHMARK(BM_EdgeCheckWalls)->Arg(2)->Arg(4)->Arg(8)->Unit(benchmark::kMicrosecond);

// Over seeds: seconds until RRT*'s best cost (deformation only, length weight 0) first comes
// within 10% of the best final cost of all seeds (median and worst over seeds; a seed that never
// does counts as 10x the time limit), on one cube6 task with the true values.
void BM_TimeToWithin10Percent(benchmark::State& state) {
  const Cube6& c = cube6(0.005);
  static const char* tasks[] = {"cube6-L1-H1", "cube6-L1-M1", "cube6-M1-H1"};
  const engine::DemonstrationTask task = c.task(tasks[state.range(0)]);
  const int seeds = static_cast<int>(state.range(1));
  planning::PlanSettings s;
  s.time_limit = static_cast<double>(state.range(2));
  s.length_weight = 0.0;  // pure deformation: with a length term, "10%" would measure the length
  std::vector<planning::PlanResult> results;
  for (auto _ : state) {
    for (int k = 0; k < seeds; ++k) {
      s.seed = static_cast<std::uint32_t>(k + 1);
      results.push_back(planning::plan(*c.cost, task, c.truth, s));
    }
  }
  double best = 1e300;
  for (const auto& r : results) {
    if (!r.best_cost_trace.empty()) best = std::min(best, r.best_cost_trace.back().second);
  }
  std::vector<double> times;
  int no_h = 0, reaching = 0;
  for (const auto& r : results) {
    double t = s.time_limit * 10;  // never within 10%
    for (const auto& [when, cost] : r.best_cost_trace) {
      if (cost <= 1.1 * best + 1e-12) {  // a best of 0 must be reached
        t = when;
        ++reaching;
        break;
      }
    }
    times.push_back(t);
    bool h = false;
    for (std::size_t i = 0; i < c.scene.objects.size() && r.status == planning::PlanStatus::kSolved;
         ++i) {
      h = h || (c.scene.objects[i].class_label == "H" && r.features[i] > 0);
    }
    no_h += r.status == planning::PlanStatus::kSolved && !h;
  }
  std::sort(times.begin(), times.end());
  state.counters["median_s_to_10pct"] = times[times.size() / 2];
  state.counters["worst_s_to_10pct"] = times.back();
  state.counters["best_planner_cost"] = best;
  state.counters["plans_without_H"] = no_h;
  state.counters["seeds"] = seeds;
  state.counters["seeds_reaching"] = reaching;
}
BENCHMARK(BM_TimeToWithin10Percent)
    ->Args({0, 10, 10})
    ->Args({1, 10, 10})
    ->Args({2, 10, 10})
    ->Iterations(1)
    ->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
