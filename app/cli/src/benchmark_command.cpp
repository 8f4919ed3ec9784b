#include "commands.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "cli.hpp"
#include "flag_checks.hpp"
#include "sensei/app/assets.hpp"
#include "sensei/app/method/planning_values.hpp"
#include "sensei/app/number_format.hpp"
#include "sensei/app/render_options.hpp"
#include "sensei/app/version.hpp"
#include "sensei/engine/error.hpp"
#include "sensei/engine/scene_loader.hpp"
#include "sensei/engine/task.hpp"
#include "sensei/planning/planner_benchmark.hpp"
#include "sensei/planning/planner_registry.hpp"

namespace sensei::app::cli {
using method::planning_sensitivities;
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct BenchmarkOptions {
  std::string scene;
  std::vector<std::string> tasks;
  std::string sensitivities = "truth";
  double time = 10.0;
  unsigned iterations = 0;
  unsigned seeds = 3;
  std::uint32_t first_seed = 1;
  std::vector<std::string> planners = {planning::PlanSettings().planner};
  std::vector<double> rewire_factors = {planning::PlanSettings().rewire_factor};
  std::vector<unsigned> refine = {0};
  std::string out;
};

std::vector<planning::PlannerConfig> configurations(const BenchmarkOptions& o) {
  std::vector<planning::PlannerConfig> out;
  for (const std::string& name : o.planners) {
    const planning::PlannerInfo& info = planning::planner_info(name);  // checked by CLI11
    // A planner without RRT*'s neighbour factor: one configuration per refinement.
    const std::vector<double> factors =
        info.rewire_factor ? o.rewire_factors : std::vector<double>{0.0};
    for (double s : factors) {
      for (unsigned r : o.refine) {
        planning::PlannerConfig c;
        c.name = info.benchmark_name;
        if (info.rewire_factor) c.name += "_s" + format_number(s, "%g");
        if (r > 0) c.name += "_refine" + std::to_string(r);
        c.settings.planner = info.name;
        c.settings.time_limit = o.time;
        c.settings.max_iterations = o.iterations;
        if (s > 0.0) c.settings.rewire_factor = s;
        c.settings.refine_iterations = r;
        out.push_back(c);
      }
    }
  }
  return out;
}

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// RRT*'s best objective against time for one task: one step line per run, one colour per
// configuration, the objective as a multiple of the best final one of any run.
cv::Mat trace_plot(const std::string& title, const std::vector<planning::PlannerConfig>& planners,
                   const std::vector<planning::BenchmarkRun>& runs, std::size_t task) {
  const int left = 70, top = 40, w = 560, h = 300;
  cv::Mat m(top + h + 40 + 18 * static_cast<int>(planners.size()), left + w + 30, CV_8UC3,
            cv::Scalar(255, 255, 255));
  double tmax = 1e-9, best = std::numeric_limits<double>::infinity(), worst = 0.0;
  for (const auto& r : runs) {
    if (r.task != task || r.result.best_cost_trace.empty()) continue;
    tmax = std::max(tmax, r.result.time);
    best = std::min(best, r.result.best_cost_trace.back().second);
    worst = std::max(worst, r.result.best_cost_trace.front().second);
  }
  auto put = [&](const std::string& s, cv::Point at) {
    cv::putText(m, s, at, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  };
  put(title, {10, 20});
  cv::rectangle(m, {left, top}, {left + w, top + h}, cv::Scalar(0, 0, 0));
  if (!std::isfinite(best) || !(best > 0)) {
    put("no run found a path", {left + 10, top + 30});
    return m;
  }
  const double hi = std::max(1.5, std::min(worst / best, 3.0));  // y: best .. hi x best
  put("x" + format_number(hi, "%g"), {5, top + 5});
  put("x1", {5, top + h});
  put("0", {left, top + h + 16});
  put(format_number(tmax, "%g") + " s", {left + w - 60, top + h + 16});
  const cv::Scalar palette[] = {{200, 80, 30},  {30, 30, 200}, {40, 150, 40},
                                {150, 40, 150}, {0, 140, 200}, {120, 120, 120}};
  for (const auto& r : runs) {
    if (r.task != task || r.result.best_cost_trace.empty()) continue;
    std::vector<cv::Point> pts;
    for (const auto& [t, c] : r.result.best_cost_trace) {
      const double ratio = std::min(c / best, hi);
      const int x = left + static_cast<int>(std::lround(w * t / tmax));
      const int y = top + h - static_cast<int>(std::lround(h * (ratio - 1.0) / (hi - 1.0)));
      if (!pts.empty()) pts.emplace_back(x, pts.back().y);
      pts.emplace_back(x, y);
    }
    pts.emplace_back(left + static_cast<int>(std::lround(w * r.result.time / tmax)), pts.back().y);
    cv::polylines(m, pts, false, palette[r.planner % 6], 1, cv::LINE_AA);
  }
  for (std::size_t p = 0; p < planners.size(); ++p) {
    const int y = top + h + 36 + 18 * static_cast<int>(p);
    cv::line(m, {left, y - 4}, {left + 20, y - 4}, palette[p % 6], 2);
    put(planners[p].name, {left + 26, y});
  }
  return m;
}

void write_atomically(const fs::path& file, const std::string& text) {
  const fs::path tmp = file.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    if (!out) throw engine::InputError(file.string(), "", "cannot write the file");
  }
  fs::rename(tmp, file);
}

json run_json(const planning::BenchmarkRun& r, const std::vector<planning::PlannerConfig>& ps,
              const std::vector<engine::DemonstrationTask>& tasks) {
  const planning::PlanResult& p = r.result;
  const bool solved = p.status == planning::PlanStatus::kSolved;
  json trace = json::array();
  for (const auto& [t, c] : p.best_cost_trace) trace.push_back({t, c});
  return {{"task", tasks[r.task].name},
          {"planner", ps[r.planner].name},
          {"seed", r.seed},
          {"status", planning::to_string(p.status)},
          {"time_s", p.time},
          {"wall_s", r.wall_s},
          {"iterations", p.iterations},
          {"tree_nodes", p.tree_nodes},
          {"sweeps", p.sweeps},
          {"cost", solved ? json(p.cost) : json(nullptr)},
          {"true_cost", solved && p.true_cost ? json(*p.true_cost) : json(nullptr)},
          {"trace", trace}};
}

int run_benchmark(const BenchmarkOptions& o) {
  const std::string scene_file = resolve_asset(o.scene, "scenes", ".json", "SCENE");
  const engine::Scene scene = engine::load_scene(scene_file);
  std::vector<engine::DemonstrationTask> tasks;
  for (const std::string& t : o.tasks) {
    tasks.push_back(engine::read_task(resolve_asset(t, "tasks", ".json", "--tasks"), scene));
  }
  const std::vector<double> s = planning_sensitivities(o.sensitivities, scene);
  const std::vector<planning::PlannerConfig> planners = configurations(o);
  std::vector<std::uint32_t> seeds;
  for (unsigned k = 0; k < o.seeds; ++k) seeds.push_back(o.first_seed + k);
  fs::create_directories(o.out);

  std::fprintf(stderr, "benchmark: voxelising %s\n", scene.name.c_str());
  const engine::VoxelModel model(scene);
  const engine::DeformationCost cost(model);
  const planning::PlanningModel planning_model(cost);
  const std::time_t start = std::time(nullptr);
  char date[32];
  std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&start));
  std::size_t done = 0;
  const std::vector<planning::BenchmarkRun> runs = planning::run_planner_benchmark(
      planning_model, tasks, planners, seeds, s,
      [&](const planning::BenchmarkRun& r, std::size_t total) {
        std::fprintf(stderr, "benchmark: %zu of %zu: %s %s seed %u: %s, %u iterations\n", ++done,
                     total, tasks[r.task].name.c_str(), planners[r.planner].name.c_str(), r.seed,
                     planning::to_string(r.result.status), r.result.iterations);
      });

  char host[256] = "unknown";
  gethostname(host, sizeof host - 1);
  json summary = json::array();
  std::ostringstream table;
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    planning::BenchmarkLogInfo info;
    info.experiment = tasks[t].name;
    info.version = std::string("sensei version ") + kVersion;
    info.host = host;
    info.date = date;
    info.setup = "scene " + scene.name + " (" + scene_file + ")\ntask " + tasks[t].name +
                 "\nsensitivities " + o.sensitivities + "\nplanner: OMPL RRT* (lazy edge costs), " +
                 "voxel deformation cost, puncture/cut/void checks per edge";
    info.first_seed = o.first_seed;
    info.time_limit = o.time;
    for (const auto& r : runs) info.total_time += r.task == t ? r.wall_s : 0.0;
    std::ostringstream log;
    planning::write_ompl_benchmark_log(log, info, planners, runs, t);
    write_atomically(fs::path(o.out) / (tasks[t].name + ".log"), log.str());
    write_png((fs::path(o.out) / (tasks[t].name + ".png")).string(),
              trace_plot(tasks[t].name + ": RRT* best objective / best of all runs, against s",
                         planners, runs, t));
    double best = std::numeric_limits<double>::infinity();
    for (const auto& r : runs) {
      if (r.task == t && r.result.true_cost) best = std::min(best, *r.result.true_cost);
    }
    for (std::size_t p = 0; p < planners.size(); ++p) {
      std::vector<double> costs;
      int solved = 0, n = 0;
      for (const auto& r : runs) {
        if (r.task != t || r.planner != p) continue;
        ++n;
        if (r.result.status != planning::PlanStatus::kSolved) continue;
        ++solved;
        if (r.result.true_cost) costs.push_back(*r.result.true_cost);
      }
      const double med = median(costs);
      summary.push_back({{"task", tasks[t].name},
                         {"planner", planners[p].name},
                         {"runs", n},
                         {"solved", solved},
                         {"median_true_cost", std::isfinite(med) ? json(med) : json(nullptr)},
                         {"best_true_cost", std::isfinite(best) ? json(best) : json(nullptr)}});
      char line[256];
      std::snprintf(
          line, sizeof line, "%-20s %-34s solved %d/%d  median true cost %-10s (%sx best)\n",
          tasks[t].name.c_str(), planners[p].name.c_str(), solved, n,
          std::isfinite(med) ? format_number(med, "%g").c_str() : "-",
          std::isfinite(med) && std::isfinite(best) ? format_number(med / best, "%g").c_str()
                                                    : "-");
      table << line;
    }
  }
  json all = json::array();
  for (const auto& r : runs) all.push_back(run_json(r, planners, tasks));
  write_atomically(fs::path(o.out) / "benchmark.json", json{{"format", "sensei-benchmark"},
                                                            {"version", 1},
                                                            {"scene", scene.name},
                                                            {"sensitivities", o.sensitivities},
                                                            {"time_limit_s", o.time},
                                                            {"max_iterations", o.iterations},
                                                            {"summary", summary},
                                                            {"runs", all},
                                                            {"software_version", kVersion}}
                                                               .dump(2) +
                                                           "\n");
  std::cout << table.str();
  return kExitOk;
}

}  // namespace

void add_benchmark_command(CLI::App& parent, int& exit_code) {
  auto o = std::make_shared<BenchmarkOptions>();
  CLI::App* c = parent.add_subcommand(
      "benchmark", "Benchmark planner configurations on tasks x seeds (OMPL benchmark logs)");
  c->add_option("SCENE", o->scene, "Scene file, or the name of a bundled scene")->required();
  c->add_option("--tasks", o->tasks, "Task files or bundled task names (comma-separated)")
      ->required()
      ->delimiter(',');
  c->add_option("--sensitivities", o->sensitivities,
                "Sensitivities file, or 'truth' for the scene's own values")
      ->capture_default_str();
  c->add_option("--time", o->time, "Seconds per run")->required()->check(positive_number());
  c->add_option("--iterations", o->iterations, "Also stop each run after this many iterations");
  c->add_option("--seeds", o->seeds, "Runs per task and configuration, seeds --seed, --seed + 1...")
      ->capture_default_str()
      ->check(CLI::Range(1u, 1000u));
  c->add_option("--seed", o->first_seed, "First seed")
      ->capture_default_str()
      ->check(whole_number(0));
  c->add_option("--planners", o->planners,
                "Planners to compare (comma-separated): " + planning::planner_name_list())
      ->delimiter(',')
      ->check(CLI::IsMember(planning::planner_names()))
      ->capture_default_str();
  c->add_option("--rewire-factors", o->rewire_factors,
                "RRT* rewire factors to compare (comma-separated; OMPL's default 1.1)")
      ->delimiter(',')
      ->check(positive_number());
  c->add_option("--refine", o->refine,
                "Refinement moves after RRT* to compare (comma-separated; 0: none)")
      ->delimiter(',');
  c->add_option("--out", o->out, "Folder for <task>.log, <task>.png and benchmark.json")
      ->required();
  c->callback([o, &exit_code] { exit_code = run_benchmark(*o); });
}

}  // namespace sensei::app::cli
