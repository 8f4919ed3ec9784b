// docs/results.md's "Solvers side by side" table ("Soft-body simulation") from its own command,
// build/tests/bench/solver_bench, on the rows CI can afford: the face push and the sideways sweep
// (`--benchmark_filter='face_push|side_sweep'`, both solvers, about a minute of CPU, nearly all of
// it Bullet's). The seam push (382 Bullet steps at ~0.48 s, 3 minutes of CPU) and the sample paths
// (2 Bullet paths, 5 minutes) are left to the full command.
//
// Checked on the benchmark's JSON counters: the table's outcomes that could fail (Sensei's deepest
// axis point 0 mm on each push; Bullet's deformable world through on the sweep; Bullet's CPU per
// step more than kMinCpuRatio times Sensei's in the same run), and every figure of the rows'
// "Sensei v5" and "Bullet's deformable world" cells, read from docs/results.md itself, within the
// tolerances below.
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "../app/cli/run_sensei.hpp"

namespace sensei::testing {
namespace {

using nlohmann::json;

// The rows run: solver_bench's name for the row -> the start of its first cell in the doc table.
const std::map<std::string, std::string> kRows = {{"face_push", "face push"},
                                                  {"side_sweep", "sideways sweep"}};
const char kFilter[] = "face_push|side_sweep";
const char kSenseiColumn[] = "Sensei v5";
const char kBulletColumn[] = "Bullet's deformable world";

// Tolerances. The physics figures (deepest axis point, fastest node) are deterministic in one
// build, so they must match the doc's figure to its rounding (half a unit of its last digit) plus
// kPhysicsTolerance of it, for other CPUs and compilers. CPU per step depends on the machine and
// its load (the doc's run: the 2-core VM, load 2-3.5): within a factor kCpuFactor of the doc's,
// and not checked against the doc in the sanitizer build (its Sensei code is instrumented).
constexpr double kPhysicsTolerance = 0.02;
constexpr double kCpuFactor = 2.0;
constexpr double kMinCpuRatio = 50.0;  // Bullet's CPU per step / Sensei's, measured in this run
constexpr double kRadius = 0.01;       // cube6's probe (m): an axis deeper in material is through

// A figure of the doc: its value and half a unit of its last digit ("24.1": 24.1 and 0.05).
struct Figure {
  double value = NAN, rounding = NAN;
};

Figure figure(const std::string& text) {
  std::string digits;
  for (char c : text) {
    if (c == ',') continue;  // "1,212"
    if (!std::isdigit(static_cast<unsigned char>(c)) && c != '.') break;
    digits += c;
  }
  if (digits.empty()) return {};
  const std::size_t dot = digits.find('.');
  const int decimals = dot == std::string::npos ? 0 : int(digits.size() - dot - 1);
  return {std::strtod(digits.c_str(), nullptr), 0.5 * std::pow(10.0, -decimals)};
}

// One solver's cell: "0 mm / 0.46 m/s / 0.19 ms", "0 mm, 0 refused steps / 2.2 m/s / 0.31 ms",
// "**24.1 mm (through)** / 1.07 m/s / 190 ms": deepest axis point, fastest node, CPU per step.
struct Cell {
  Figure depth_mm, fastest_m_per_s, cpu_ms;
  bool through = false;
  int refused = -1;  // "N refused steps"; -1: not stated
  bool parsed = false;
};

Cell parse_cell(std::string text) {
  std::string plain;
  for (char c : text)
    if (c != '*') plain += c;
  std::vector<std::string> parts;
  for (std::size_t at = 0;;) {
    const std::size_t next = plain.find(" / ", at);
    parts.push_back(plain.substr(at, next == std::string::npos ? next : next - at));
    if (next == std::string::npos) break;
    at = next + 3;
  }
  Cell cell;
  if (parts.size() != 3 || parts[0].find(" mm") == std::string::npos ||
      parts[1].find(" m/s") == std::string::npos || parts[2].find(" ms") == std::string::npos)
    return cell;
  cell.depth_mm = figure(parts[0]);
  cell.fastest_m_per_s = figure(parts[1]);
  cell.cpu_ms = figure(parts[2]);
  cell.through = parts[0].find("(through)") != std::string::npos;
  const std::size_t refused = parts[0].find(" refused steps");
  if (refused != std::string::npos) {
    const std::size_t start = parts[0].rfind(", ", refused);
    if (start != std::string::npos) cell.refused = std::atoi(parts[0].c_str() + start + 2);
  }
  cell.parsed = !std::isnan(cell.depth_mm.value) && !std::isnan(cell.fastest_m_per_s.value) &&
                !std::isnan(cell.cpu_ms.value);
  return cell;
}

std::vector<std::string> table_cells(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream s(line.substr(1));  // after the leading '|'
  for (std::string cell; std::getline(s, cell, '|');) {
    const std::size_t first = cell.find_first_not_of(' '), last = cell.find_last_not_of(' ');
    cells.push_back(first == std::string::npos ? "" : cell.substr(first, last - first + 1));
  }
  return cells;
}

// docs/results.md's table after "**Solvers side by side**": first cell -> (header -> cell), the
// headers without their '*'.
std::map<std::string, std::map<std::string, std::string>> doc_table() {
  std::stringstream doc(slurp(SENSEI_RESULTS_MD));
  std::string line;
  while (std::getline(doc, line) && line.find("**Solvers side by side**") == std::string::npos) {
  }
  while (std::getline(doc, line) && line.rfind("|", 0) != 0) {
  }
  std::vector<std::string> headers = table_cells(line);
  for (std::string& h : headers) h.erase(std::remove(h.begin(), h.end(), '*'), h.end());
  std::getline(doc, line);  // |---|---|
  std::map<std::string, std::map<std::string, std::string>> rows;
  while (std::getline(doc, line) && line.rfind("|", 0) == 0) {
    const std::vector<std::string> cells = table_cells(line);
    for (std::size_t i = 1; i < cells.size() && i < headers.size(); ++i)
      rows[cells[0]][headers[i]] = cells[i];
  }
  return rows;
}

// The doc's cell of `column` in the row whose first cell starts with `row`.
Cell doc_cell(const std::string& row, const std::string& column) {
  for (const auto& [first, cells] : doc_table())
    if (first.rfind(row, 0) == 0 && cells.count(column) != 0) return parse_cell(cells.at(column));
  return {};
}

void expect_figure(double measured, const Figure& doc, double relative, const char* what) {
  EXPECT_LE(std::abs(measured - doc.value), doc.rounding + relative * std::abs(doc.value))
      << what << ": measured " << measured << ", docs/results.md " << doc.value;
}

// A benchmark's counters against its doc cell.
void expect_matches_doc(const json& bench, const Cell& cell) {
  ASSERT_TRUE(cell.parsed) << "docs/results.md: no readable cell for " << bench["name"];
  expect_figure(1e3 * bench["max_depth_m"].get<double>(), cell.depth_mm, kPhysicsTolerance,
                "deepest axis point (mm)");
  expect_figure(bench["fastest_node_m_per_s"].get<double>(), cell.fastest_m_per_s,
                kPhysicsTolerance, "fastest node (m/s)");
  EXPECT_EQ(bench["pass_throughs"].get<double>(), cell.through ? 1.0 : 0.0) << bench["name"];
  if (cell.refused >= 0) {
    EXPECT_EQ(bench["refused_steps"].get<double>(), double(cell.refused)) << bench["name"];
  }
#ifndef SENSEI_SANITIZED
  const double cpu = bench["cpu_ms_per_step"].get<double>();
  EXPECT_GE(cpu, cell.cpu_ms.value / kCpuFactor) << "CPU per step (ms), " << bench["name"];
  EXPECT_LE(cpu, cell.cpu_ms.value * kCpuFactor) << "CPU per step (ms), " << bench["name"];
#endif
}

double children_cpu_seconds() {
  rusage usage{};
  getrusage(RUSAGE_CHILDREN, &usage);
  auto seconds = [](const timeval& t) { return double(t.tv_sec) + 1e-6 * double(t.tv_usec); };
  return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

TEST(SolverTable, CommandReproducesResultsTable) {
  const std::string out = scratch() + "/solver.json";
  const double cpu0 = children_cpu_seconds();
  const auto wall0 = std::chrono::steady_clock::now();
  const RunResult r = run_sensei(std::string("--benchmark_filter='") + kFilter +
                                     "' --benchmark_out='" + out + "' --benchmark_out_format=json",
                                 SOLVER_BENCH_BINARY);
  std::printf("solver_bench --benchmark_filter='%s': %.1f s CPU, %.1f s wall; %s\n", kFilter,
              children_cpu_seconds() - cpu0,
              std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count(),
              out.c_str());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::map<std::string, json> benches;  // "BM_Sensei/face_push" -> its run
  const json results = json::parse(slurp(out));
  for (const json& b : results.at("benchmarks")) {
    const std::string name = b.at("name");
    benches[name.substr(0, name.find("/iterations"))] = b;
  }
  ASSERT_EQ(benches.size(), 2 * kRows.size()) << "the filter ran other benchmarks";

  for (const auto& [row, doc_row] : kRows) {
    SCOPED_TRACE(row);
    const json& sensei = benches["BM_Sensei/" + row];
    const json& bullet = benches["BM_BulletDeformable/" + row];
    ASSERT_FALSE(sensei.is_null() || bullet.is_null()) << "a benchmark did not run";
    ASSERT_FALSE(sensei.contains("error_occurred") || bullet.contains("error_occurred")) << r.err;
    // Sensei: no pass-through, no blow-up, and simulate_path gives the same state.
    EXPECT_EQ(sensei["max_depth_m"].get<double>(), 0.0);
    EXPECT_EQ(sensei["blow_ups"].get<double>(), 0.0);
    EXPECT_EQ(sensei["matches_simulate_path"].get<double>(), sensei["paths"].get<double>());
    EXPECT_EQ(bullet["blow_ups"].get<double>(), 0.0);
    const double ratio =
        bullet["cpu_ms_per_step"].get<double>() / sensei["cpu_ms_per_step"].get<double>();
    EXPECT_GT(ratio, kMinCpuRatio) << "Bullet's CPU per step / Sensei's";
    std::printf("%s: Bullet's CPU per step %.0f times Sensei's\n", row.c_str(), ratio);
    expect_matches_doc(sensei, doc_cell(doc_row, kSenseiColumn));
    expect_matches_doc(bullet, doc_cell(doc_row, kBulletColumn));
  }
  // Bullet's deformable world lets the probe's axis through the face on the sideways sweep.
  const json& sweep = benches["BM_BulletDeformable/side_sweep"];
  EXPECT_GT(sweep["max_depth_m"].get<double>(), kRadius);
  EXPECT_EQ(sweep["pass_throughs"].get<double>(), 1.0);
}

}  // namespace
}  // namespace sensei::testing
