// Sensei's soft-body simulation beside Bullet's own deformable world, on the same cube6 pushes.
// BM_Sensei/<scenario>: engine::SoftBodySimulation through its public API, cube6's default
// settings; each path also goes through simulate_path, which must give the same state hash, axis
// depth and features (matches_simulate_path). BM_BulletDeformable/<scenario>: Bullet 3.24's
// btDeformableMultiBodyDynamicsWorld on Sensei's rest tetrahedra at the same step poses, in ONE
// setting (run_bullet; the world, its setting and the research runs behind it are described in
// bullet_deformable_world.hpp). To keep it affordable its world holds only the objects the
// probe's box meets (face push, sweep: L1; seam push, samples: L1 and M1, touching, VF_DD), its
// paths run in two processes at a time after Sensei's (bullet_results), and only those of the
// BM_BulletDeformable rows --benchmark_filter selects (register_benchmarks), so that
// --benchmark_filter='face_push|side_sweep' runs those two rows of both solvers in about a minute
// of CPU (SolverTable.CommandReproducesResultsTable, tests/bench/solver_table_test.cpp, does).
//
// Counters (report(); over the benchmark's paths): max_depth_m, the deepest axis point inside
// deformed material (distance to that body's nearest boundary face, axis sampled every r/4);
// pass_throughs (paths deeper than r); blow_ups (a node not finite or 1 m outside its body's rest
// box; Bullet stops there); fastest_node_m_per_s (displacement per 1/60 s step / the step);
// cpu_ms_per_step (the step alone: Sensei process CPU, as it steps bodies on TBB's threads,
// Bullet thread CPU); deformation_<object> (sum over tets of |volume - rest volume|, m^3) and
// Sensei's feature_<object> (displaced volume, m^3), means at the end; Sensei's refused_steps
// (steps whose commanded motion the simulation refused, StepReport::refused, summed over the
// paths). stderr: a line per path.
#include <benchmark/benchmark.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iterator>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "bench_support.hpp"
#include "bullet_deformable_world.hpp"
#include "sensei/engine/feature_extractor.hpp"
#include "sensei/engine/path.hpp"
#include "sensei/engine/soft_body_simulation.hpp"
#include "sensei/engine/task.hpp"
#include "sensei/learning/demonstration_samples.hpp"
#include "sensei/learning/path_sampler.hpp"
#include "solver_bench_support.hpp"

namespace sensei::bench {
namespace {

using engine::Pose;

// The sample paths: Sensei runs the first 12 of BM_SimFeatures1200's paths; Bullet only the
// first 2 (L1 and M1, about 300 steps: some 130-150 s of CPU each; 12 would take half an hour).
constexpr int kSamplePaths = 12;
constexpr int kBulletSamplePaths = 2;

// ---- Sensei's simulation ----

PathResult run_sensei(engine::SoftBodySimulation& sim, const std::vector<Pose>& path) {
  const auto start = std::chrono::steady_clock::now();
  const std::vector<Pose> poses = step_poses(path);
  const std::size_t objects = scene().objects.size();
  auto all_nodes = [&] {
    Positions x;
    for (std::size_t i = 0; i < objects; ++i) {
      const Positions xi = sim.node_positions(int(i));
      x.insert(x.end(), xi.begin(), xi.end());
    }
    return x;
  };
  PathResult r;
  sim.reset(poses.front());
  Positions before = all_nodes();
  for (std::size_t k = 1; k < poses.size(); ++k) {
    const double c0 = cpu_seconds(CLOCK_PROCESS_CPUTIME_ID);
    const engine::StepReport report = sim.step(poses[k]);
    r.add_step(cpu_seconds(CLOCK_PROCESS_CPUTIME_ID) - c0);
    if (report.refused) ++r.refused;
    if (report.problem.find("blow-up") != std::string::npos) r.blow_up = true;
    Positions now = all_nodes();
    r.fastest = std::max(r.fastest, fastest_node(before, now));
    before.swap(now);
    r.add_depth(sim.axis_depth(poses[k]));
  }
  r.features = sim.displaced_volumes();
  r.deformation = sim.deformation_volumes();
  r.hash = sim.state_hash();
  // The same path through simulate_path: the same physics, its warnings and axis depth.
  const engine::SimulatedPath check = engine::simulate_path(sim, path);
  for (const std::string& w : check.warnings)
    if (w.find("blow-up") != std::string::npos) r.blow_up = true;
  r.matches = check.state_hash == r.hash && check.max_axis_depth == r.max_depth &&
              check.steps == r.steps && check.features == r.features;
  r.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

// ---- scenarios ----

struct Scenario {
  std::string name;
  std::vector<std::vector<Pose>> paths;  // waypoints, as a path file or the sampler gives them
};
// The objects whose features and deformation are reported: every path's pair.
const char* const kPair[] = {"L1", "M1"};

Scenario path_file(const std::string& name) {
  const std::string file = std::string(SENSEI_ASSETS_DIR) + "/paths/" + name + ".csv";
  const engine::ProbePath path = engine::read_path(file);
  engine::check_path_fits_scene(path, file, scene());
  return Scenario{name, {path.poses}};
}

// The first `count` of BM_SimFeatures1200's 1,212 paths (its demonstrations: bench::cube6_demos,
// 4 copies), in its order: demonstration k, then its samples. A sample's noise depends only on
// (seed, demonstration, round, sample), so sampling just the demonstrations those paths come from
// (count <= 101: demonstration 0, cube6-L1-M1) gives the same paths as sampling all 12.
Scenario sample_paths(int count) {
  learning::SamplerSettings settings;
  settings.samples = 100;
  const learning::PathSampler sampler(scene(), settings, &cube6());
  std::vector<learning::DemonstrationPath> demos = cube6_demos(scene(), 4, settings.waypoints);
  demos.resize(std::size_t((count + settings.samples) / (settings.samples + 1)));
  const auto voxel = engine::make_feature_extractor("voxel", cube6());
  learning::SamplingOptions options;
  options.optimizer_rounds = 0;
  const learning::SamplingReport report =
      learning::sample_demonstrations(demos, sampler, *voxel, options);
  Scenario s{"sample_paths", {}};
  for (const auto& demo : report.demos) {
    if (int(s.paths.size()) < count) s.paths.push_back(demo.waypoints);
    for (const auto& sample : demo.samples)
      if (int(s.paths.size()) < count && !sample.failed) s.paths.push_back(sample.poses);
  }
  return s;
}

// The scenario of a path file ("cube6-face-push") or "sample_paths", made once.
const Scenario& scenario(const std::string& name) {
  static std::map<std::string, Scenario> made;  // the benchmarks run on the main thread
  if (made.count(name) == 0)
    made[name] = name == "sample_paths" ? sample_paths(kSamplePaths) : path_file(name);
  return made[name];
}

// The table's rows: BM_Sensei/<name> and BM_BulletDeformable/<name> run `scenario`, Sensei all its
// paths, Bullet the first bullet_paths.
struct Row {
  const char* name;
  const char* scenario;
  std::size_t bullet_paths;
};
const Row kRows[] = {{"face_push", "cube6-face-push", 1},
                     {"seam_push", "cube6-seam-push", 1},
                     {"side_sweep", "cube6-side-sweep", 1},
                     {"sample_paths", "sample_paths", kBulletSamplePaths}};

// The Bullet paths this run makes (scenario -> how many): those of the BM_BulletDeformable rows
// its --benchmark_filter selects (register_benchmarks, before any benchmark runs).
std::map<std::string, std::size_t> bullet_runs;

// A Bullet result through a pipe: text, floating-point numbers in hexadecimal (exact).
std::string encode(const PathResult& r) {
  std::ostringstream s;
  s << std::hexfloat << r.max_depth << ' ' << r.fastest << ' ' << r.cpu << ' ' << r.cpu_max << ' '
    << r.wall << ' ' << r.steps << ' ' << r.first_through << ' ' << r.blow_up << ' ' << r.hash;
  for (double d : r.deformation) s << ' ' << d;
  for (int b : r.bodies) s << ' ' << b;
  return s.str();
}

PathResult decode(const std::string& text) {
  std::istringstream s(text);
  std::vector<std::string> f{std::istream_iterator<std::string>(s), {}};
  auto number = [&](std::size_t i) { return std::strtod(f.at(i).c_str(), nullptr); };
  PathResult r;
  r.max_depth = number(0), r.fastest = number(1), r.cpu = number(2), r.cpu_max = number(3);
  r.wall = number(4), r.steps = std::stoi(f.at(5)), r.first_through = std::stoi(f.at(6));
  r.blow_up = f.at(7) == "1", r.hash = std::stoull(f.at(8));
  for (std::size_t i = 0; i < scene().objects.size(); ++i) r.deformation.push_back(number(9 + i));
  for (std::size_t i = 9 + scene().objects.size(); i < f.size(); ++i)
    r.bodies.push_back(std::stoi(f[i]));
  return r;
}

// Every Bullet path of bullet_runs, the costliest (steps x bodies) first, each in a process of its
// own, as many at once as there are cores, all when the first Bullet benchmark asks: after every
// Sensei benchmark, so that they never share the cores. Not threads, nor one after the other in
// one process: Bullet keeps something from one world to the next (a two-body path gave another
// result after the seam push in the same process than alone) and two two-body worlds on two
// threads changed each other's results (one-body worlds did not). A fresh process each is
// reproducible (tested: identical state hashes run after run).
const std::map<std::string, std::vector<PathResult>>& bullet_results() {
  static const auto results = [] {
    std::vector<std::pair<std::size_t, std::pair<std::string, std::size_t>>> jobs;  // cost, job
    std::map<std::string, std::vector<PathResult>> out;
    std::string rows;  // for the log line
    for (const auto& [name, count] : bullet_runs) {
      const Scenario& s = scenario(name);  // made before any fork
      out[name].resize(std::min(count, s.paths.size()));
      rows += " " + name + " (" + std::to_string(out[name].size()) + ")";
      for (std::size_t k = 0; k < out[name].size(); ++k) {
        const auto poses = step_poses(s.paths[k]);
        jobs.push_back({poses.size() * reached_objects(poses).size(), {name, k}});
      }
    }
    std::stable_sort(jobs.begin(), jobs.end(), [](auto& a, auto& b) { return a.first > b.first; });
    std::fprintf(stderr, "BM_BulletDeformable: %zu paths, one process each:%s\n", jobs.size(),
                 rows.c_str());
    std::map<pid_t, std::pair<int, std::size_t>> running;  // pid -> (pipe, job)
    const std::size_t cores = std::max(1u, std::thread::hardware_concurrency());
    for (std::size_t next = 0; next < jobs.size() || !running.empty();) {
      if (next < jobs.size() && running.size() < cores) {
        int pipe_fds[2];
        if (pipe(pipe_fds) != 0) std::abort();
        const pid_t pid = fork();
        if (pid < 0) std::abort();
        if (pid == 0) {  // the child: one path, its result to the pipe
          const auto& [name, k] = jobs[next].second;
          const std::string text = encode(run_bullet(scenario(name).paths[k]));
          _exit(write(pipe_fds[1], text.data(), text.size()) == ssize_t(text.size()) ? 0 : 1);
        }
        close(pipe_fds[1]);
        running[pid] = {pipe_fds[0], next++};
        continue;
      }
      int status = 0;
      const pid_t pid = wait(&status);
      const auto [fd, job] = running.at(pid);  // the result is far below a pipe's buffer
      std::string text;
      char buffer[4096];
      for (ssize_t n; (n = read(fd, buffer, sizeof buffer)) > 0;) text.append(buffer, n);
      close(fd);
      running.erase(pid);
      if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) std::abort();
      out.at(jobs[job].second.first)[jobs[job].second.second] = decode(text);
    }
    return out;
  }();
  return results;
}

// ---- benchmarks ----

void report(benchmark::State& state, const std::vector<PathResult>& results, bool sensei) {
  double depth = 0, fastest = 0, cpu = 0, cpu_max = 0, steps = 0, through = 0, blown = 0;
  double bodies = 0, matches = 0, wall = 0, refused = 0;
  for (const PathResult& r : results) {
    wall += r.wall;
    depth = std::max(depth, r.max_depth);
    fastest = std::max(fastest, r.fastest);
    cpu += r.cpu;
    cpu_max = std::max(cpu_max, r.cpu_max);
    steps += r.steps;
    through += r.max_depth > kRadius ? 1 : 0;
    blown += r.blow_up ? 1 : 0;
    bodies += double(r.bodies.size()) / results.size();
    matches += r.matches ? 1 : 0;
    refused += r.refused;
  }
  auto& c = state.counters;
  c.insert({{"max_depth_m", depth},
            {"pass_throughs", through},
            {"blow_ups", blown},
            {"fastest_node_m_per_s", fastest},
            {"cpu_ms_per_step", 1e3 * cpu / std::max(1.0, steps)},
            {"cpu_ms_max_step", 1e3 * cpu_max},
            {"steps", steps},
            {"paths", double(results.size())},
            {"wall_s", wall}});
  for (const std::string name : kPair) {
    const int i = scene().object_index(name);
    double feature = 0, deformation = 0;
    for (const PathResult& r : results) {
      if (sensei) feature += r.features[i] / results.size();
      deformation += r.deformation[i] / results.size();
    }
    if (sensei) c["feature_" + name] = feature;
    c["deformation_" + name] = deformation;
  }
  c[sensei ? "matches_simulate_path" : "bodies"] = sensei ? matches : bodies;
  if (sensei) c["refused_steps"] = refused;
}

void print_path(const char* solver, const Scenario& s, std::size_t k, const PathResult& r) {
  std::string bodies, values;
  auto add = [&](const std::string& label, double v) {
    char number[32];
    std::snprintf(number, sizeof number, " %.4g", v);
    values += " " + label + number;
  };
  for (int b : r.bodies) bodies += (bodies.empty() ? " bodies " : "+") + scene().objects[b].name;
  for (const std::string name : kPair) {
    const int i = scene().object_index(name);
    if (!r.features.empty()) add("feature_" + name, r.features[i]);
    add("deformation_" + name, r.deformation[i]);
  }
  std::fprintf(stderr,
               "%s/%s path %zu: %d steps, depth %.4f m (first > r: step %d), fastest node %.3f "
               "m/s, %s, %.2f ms CPU/step,%s%s, hash %016llx\n",
               solver, s.name.c_str(), k, r.steps, r.max_depth, r.first_through, r.fastest,
               r.blow_up ? "BLOW-UP" : "no blow-up", r.steps > 0 ? 1e3 * r.cpu / r.steps : 0.0,
               bodies.c_str(), values.c_str(), static_cast<unsigned long long>(r.hash));
}

void BM_Sensei(benchmark::State& state, const std::string& name) {
  const Scenario& s = scenario(name);
  std::vector<PathResult> results;
  for (auto _ : state) {
    engine::SoftBodySimulation sim(sim_model());
    for (const auto& path : s.paths) results.push_back(run_sensei(sim, path));
  }
  for (std::size_t k = 0; k < results.size(); ++k) print_path("BM_Sensei", s, k, results[k]);
  report(state, results, true);
}

// Its time is that of every Bullet path for the first one to run, ~0 for the others: see the
// counters wall_s (its paths' wall time) and cpu_ms_per_step.
void BM_BulletDeformable(benchmark::State& state, const std::string& name) {
  if (bullet_runs.count(name) == 0) {  // register_benchmarks did not foresee this row
    state.SkipWithError("solver_bench: this row's Bullet paths were not run (register_benchmarks)");
    return;
  }
  const Scenario& s = scenario(name);
  std::vector<PathResult> results;
  for (auto _ : state) results = bullet_results().at(name);
  for (std::size_t k = 0; k < results.size(); ++k)
    print_path("BM_BulletDeformable", s, k, results[k]);
  report(state, results, false);
}

// Whether Google Benchmark runs the benchmark named `full_name` under --benchmark_filter=`filter`,
// by its own rule (1.7, BenchmarkFamilies::FindBenchmarks): "" or "all" select every benchmark, a
// leading '-' negates, the rest is an extended regular expression searched in the name.
bool filter_selects(const std::string& filter, const std::string& full_name) {
  std::string spec = filter.empty() || filter == "all" ? "." : filter;
  const bool negative = spec[0] == '-';
  if (negative) spec.erase(0, 1);
  try {
    return std::regex_search(full_name, std::regex(spec, std::regex::extended)) != negative;
  } catch (const std::regex_error&) {
    return false;  // Google Benchmark refuses the filter itself
  }
}

// Every BM_Sensei row first, then every BM_BulletDeformable row (bullet_results), one iteration
// each; the Bullet rows `filter` selects give bullet_runs.
void register_benchmarks(const std::string& filter) {
  for (const bool bullet : {false, true})
    for (const Row& row : kRows) {
      const std::string name =
          std::string(bullet ? "BM_BulletDeformable/" : "BM_Sensei/") + row.name;
      benchmark::RegisterBenchmark(name.c_str(), bullet ? BM_BulletDeformable : BM_Sensei,
                                   std::string(row.scenario))
          ->Iterations(1)
          ->UseRealTime()
          ->Unit(benchmark::kSecond);
      // The name the filter is matched against: Iterations(1) and UseRealTime() add their parts.
      if (bullet && filter_selects(filter, name + "/iterations:1/real_time"))
        bullet_runs[row.scenario] = row.bullet_paths;
    }
}

}  // namespace
}  // namespace sensei::bench

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  sensei::bench::register_benchmarks(benchmark::GetBenchmarkFilter());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
