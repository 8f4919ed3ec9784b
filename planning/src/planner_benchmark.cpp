#include "sensei/planning/planner_benchmark.hpp"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iterator>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace sensei::planning {
namespace {

bool has_whitespace(const std::string& s) {
  return std::any_of(s.begin(), s.end(), [](unsigned char c) { return std::isspace(c) != 0; });
}

// A value of a run measurement: a number, or empty when it does not apply.
std::string real(double v) {
  std::ostringstream s;
  s << std::setprecision(std::numeric_limits<double>::max_digits10) << v;
  return s.str();
}

void multi_line(std::ostream& out, const std::string& text) {
  out << "<<<|\n";
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) out << line << "\n";
  out << "|>>>\n";
}

}  // namespace

std::vector<BenchmarkRun> run_planner_benchmark(
    const PlanningModel& model, const std::vector<engine::DemonstrationTask>& tasks,
    const std::vector<PlannerConfig>& planners, const std::vector<std::uint32_t>& seeds,
    const std::vector<double>& sensitivities,
    const std::function<void(const BenchmarkRun&, std::size_t total)>& progress) {
  if (tasks.empty() || planners.empty() || seeds.empty()) {
    throw std::invalid_argument("planner benchmark: tasks, planners and seeds must not be empty");
  }
  for (const PlannerConfig& p : planners) {
    if (p.name.empty() || has_whitespace(p.name)) {
      throw std::invalid_argument("planner benchmark: planner name \"" + p.name +
                                  "\" must be non-empty and without whitespace");
    }
  }
  const std::size_t total = tasks.size() * seeds.size() * planners.size();
  std::vector<BenchmarkRun> runs;
  runs.reserve(total);
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    for (std::uint32_t seed : seeds) {
      for (std::size_t p = 0; p < planners.size(); ++p) {
        BenchmarkRun run;
        run.planner = p;
        run.task = t;
        run.seed = seed;
        PlanSettings settings = planners[p].settings;
        settings.seed = seed;
        const auto t0 = std::chrono::steady_clock::now();
        run.result = plan(model, tasks[t], sensitivities, settings);
        run.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        runs.push_back(std::move(run));
        if (progress) progress(runs.back(), total);
      }
    }
  }
  return runs;
}

void write_ompl_benchmark_log(std::ostream& out, const BenchmarkLogInfo& info,
                              const std::vector<PlannerConfig>& planners,
                              const std::vector<BenchmarkRun>& runs, std::size_t task) {
  out << info.version << "\n";
  out << "Experiment " << info.experiment << "\n";
  out << "Running on " << info.host << "\n";
  out << "Starting at " << info.date << "\n";
  multi_line(out, info.setup);
  multi_line(out, "");  // no CPU description
  out << info.first_seed << " is the random seed\n";
  out << real(info.time_limit) << " seconds per run\n";
  out << real(info.memory_limit) << " MB per run\n";
  std::size_t per_planner = 0;
  for (const BenchmarkRun& r : runs) per_planner += r.task == task && r.planner == 0;
  out << per_planner << " runs per planner\n";
  out << real(info.total_time) << " seconds spent to collect the data\n";
  out << "0 enum type\n";
  out << planners.size() << " planners\n";
  const char* properties[] = {"time REAL",      "solved BOOLEAN",        "cost REAL",
                              "true cost REAL", "iterations INTEGER",    "graph states INTEGER",
                              "sweeps INTEGER", "edges checked INTEGER", "solution length REAL",
                              "seed INTEGER"};
  for (std::size_t p = 0; p < planners.size(); ++p) {
    const PlanSettings& s = planners[p].settings;
    out << planners[p].name << "\n";
    out << "8 common properties\n";
    out << "planner = " << s.planner << "\n";
    out << "corridor_fraction = " << real(s.corridor_fraction) << "\n";
    out << "rewire_factor = " << real(s.rewire_factor) << "\n";
    out << "range = " << real(s.range) << "\n";
    out << "goal_bias = " << real(s.goal_bias) << "\n";
    out << "length_weight = " << real(s.length_weight) << "\n";
    out << "max_iterations = " << s.max_iterations << "\n";
    out << "refine_iterations = " << s.refine_iterations << "\n";
    std::vector<const BenchmarkRun*> mine;
    for (const BenchmarkRun& r : runs) {
      if (r.task == task && r.planner == p) mine.push_back(&r);
    }
    out << std::size(properties) << " properties for each run\n";
    for (const char* prop : properties) out << prop << "\n";
    out << mine.size() << " runs\n";
    for (const BenchmarkRun* r : mine) {
      const PlanResult& res = r->result;
      const bool solved = res.status == PlanStatus::kSolved;
      out << real(res.time) << "; " << (solved ? 1 : 0) << "; " << (solved ? real(res.cost) : "")
          << "; " << (solved && res.true_cost ? real(*res.true_cost) : "") << "; " << res.iterations
          << "; " << res.tree_nodes << "; " << res.sweeps << "; " << res.edges_checked << "; "
          << (solved ? real(res.length) : "") << "; " << r->seed << "; \n";
    }
    out << "2 progress properties for each run\n";
    out << "time REAL\n";
    out << "best cost REAL\n";
    out << mine.size() << " runs\n";
    for (const BenchmarkRun* r : mine) {
      // Each sample "time,cost," ends with ';', as OMPL writes them (its reader drops what
      // follows the last ';').
      for (const auto& [t, c] : r->result.best_cost_trace) out << real(t) << "," << real(c) << ",;";
      out << "\n";
    }
    out << ".\n";
  }
}

}  // namespace sensei::planning
