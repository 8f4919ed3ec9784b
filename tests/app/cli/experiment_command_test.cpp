// `sensei experiment table1` and `sensei compare` run as a user would: the tables' shape and
// invariants, shards merged into exactly the tables of one run, compare --json, and bad input.
// The active experiment and what is made from its run: experiment_active_test.cpp.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "experiment_checks.hpp"
#include "run_sensei.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

using sensei::testing::check_evaluation;
using sensei::testing::objects_of;
using sensei::testing::run;
using sensei::testing::run_whole_and_two_shards;
using sensei::testing::RunResult;
using sensei::testing::scratch;
using sensei::testing::slurp;

// Short, iteration-capped planning: the plans depend only on their seeds.
const std::string kTable1 =
    "experiment table1 --tasks cube6-L1-M1 --trials 3 --time 120 --iterations 400 --seed 5 "
    "--sensitivities truth --no-pictures";

// One unsharded run and its two shards merged, shared by the tests below.
// ctest runs each TEST in its own process, so the runs are made once, in one TEST, and checked by
// the functions below.
namespace table1_runs {
std::string all_, merged_;
void set_up() {
  all_ = scratch() + "/t1-all";
  merged_ = scratch() + "/t1-merged";
  ASSERT_NO_FATAL_FAILURE(run_whole_and_two_shards(kTable1, all_, "", merged_, "-s1", "-s0"));
}

}  // namespace table1_runs

namespace table1_runs {

void TablesHaveOneRowPerTaskAndConsistentNonNegativeCosts() {
  const json t = json::parse(slurp(fs::path(all_) / "table1.json"));
  ASSERT_EQ(t["rows"].size(), 1u);
  const json& row = t["rows"][0];
  EXPECT_EQ(row["task"], "cube6-L1-M1");
  ASSERT_EQ(row["planned"].size(), 2u);  // two budgets
  for (const auto& [id, p] : row["planned"].items()) {
    EXPECT_EQ(p["trials"], 3) << id;
    EXPECT_LE(p["solved"].get<int>(), 3);
  }
  for (const auto& [c, v] : row["demonstrated"].items()) EXPECT_GE(v.get<double>(), 0.0) << c;
  EXPECT_GT(row["demonstrated_total"].get<double>(), 0.0);  // the script pushes through a seam

  // Every trial: costs >= 0, per-class sums = per-object sums = the total, costs = S x V.
  const json trials = json::parse(slurp(fs::path(all_) / "trials.json"));
  const json header = json::parse(slurp(fs::path(all_) / "experiment.json"));
  ASSERT_EQ(trials["trials"].size(), 6u);  // 3 trials x 2 budgets x 1 task
  const auto objects = objects_of(header);
  int solved = 0;
  check_evaluation(header["demonstrations"][0]["evaluation"], objects);
  for (const auto& r : trials["trials"]) {
    if (r["status"] != "solved") continue;
    ++solved;
    check_evaluation(r["evaluation"], objects);
    EXPECT_TRUE(fs::exists(fs::path(all_) / r["plan"].get<std::string>()));
  }
  EXPECT_GT(solved, 0);
  // E = demonstrated total - planned mean total.
  const json& b1 = row["planned"]["budget1"];
  if (b1["solved"].get<int>() > 0) {
    EXPECT_NEAR(b1["error"]["mean"].get<double>(),
                row["demonstrated_total"].get<double>() - b1["total"]["mean"].get<double>(), 1e-12);
  }
  // CSV: header + one row, the same column count.
  std::istringstream csv(slurp(fs::path(all_) / "table1.csv"));
  std::string head, line, extra;
  std::getline(csv, head);
  std::getline(csv, line);
  EXPECT_FALSE(std::getline(csv, extra) && !extra.empty());
  EXPECT_EQ(std::count(head.begin(), head.end(), ','), std::count(line.begin(), line.end(), ','));
  for (const char* f : {"report.md", "report.html", "class_costs.png", "cost_vs_time.png",
                        "class_costs.svg", "cost_vs_time.svg", "trials.csv"}) {
    EXPECT_TRUE(fs::exists(fs::path(all_) / f)) << f;
  }
  // The plots are PLplot's: a PNG that decodes and an SVG; the report shows them.
  EXPECT_NE(slurp(fs::path(all_) / "cost_vs_time.svg").find("<svg"), std::string::npos);
  const std::string html = slurp(fs::path(all_) / "report.html");
  EXPECT_NE(html.find("<img src=\"class_costs.png\""), std::string::npos);
  EXPECT_NE(html.find("<table>"), std::string::npos);
}

void MergedShardsGiveExactlyTheUnshardedTables() {
  for (const char* f : {"table1.csv", "table1.json", "trials.csv", "trials.json"}) {
    const std::string a = slurp(fs::path(all_) / f), m = slurp(fs::path(merged_) / f);
    EXPECT_FALSE(a.empty()) << f;
    EXPECT_EQ(a, m) << f << " differs between the unsharded run and the merged shards";
  }
  // A shard alone holds only its trials.
  const json s1 = json::parse(slurp(fs::path(all_ + "-s1") / "trials.json"));
  for (const auto& r : s1["trials"]) EXPECT_EQ(r["trial"].get<int>() % 2, 1);
}

void MergeRefusesMissingOrDuplicatedShards() {
  EXPECT_EQ(run("experiment merge '" + all_ + "-s0' --out '" + scratch() + "/bad1'").exit_code, 3);
  EXPECT_EQ(
      run("experiment merge '" + all_ + "-s0' '" + all_ + "-s0' --out '" + scratch() + "/bad2'")
          .exit_code,
      3);
  EXPECT_EQ(
      run("experiment merge '" + scratch() + "/nothing' --out '" + scratch() + "/bad3'").exit_code,
      3);
}

void CompareJsonOfTheDemonstrationAndAPlan() {
  const json trials = json::parse(slurp(fs::path(all_) / "trials.json"));
  std::string plan;
  json expected;
  for (const auto& r : trials["trials"]) {
    if (r["status"] == "solved") {
      plan = (fs::path(all_) / r["plan"].get<std::string>()).string();
      expected = r["evaluation"];
      break;
    }
  }
  ASSERT_FALSE(plan.empty());
  const std::string demo = (fs::path(all_) / "demos" / "cube6-L1-M1.demo").string();
  const std::string png = scratch() + "/cmp.png";
  const RunResult r = run("compare '" + demo + "' '" + plan + "' --json --png '" + png + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["format"], "sensei-compare");
  EXPECT_EQ(j["task"], "cube6-L1-M1");
  EXPECT_NEAR(j["planned"]["total"].get<double>(), expected["total"].get<double>(),
              1e-9 * expected["total"].get<double>() + 1e-15);
  EXPECT_NEAR(j["error"].get<double>(),
              j["demonstration"]["total"].get<double>() - j["planned"]["total"].get<double>(),
              1e-15);
  double classes = 0.0;
  for (const auto& [c, v] : j["demonstration"]["classes"].items()) classes += v.get<double>();
  EXPECT_NEAR(classes, j["demonstration"]["total"].get<double>(), 1e-12);
  EXPECT_TRUE(j["demonstration_sim"].is_object());
  EXPECT_GT(fs::file_size(png), 1000u);
  // Bad input: a plan file that is not a path, a missing demonstration, usage errors.
  const std::string bad = scratch() + "/bad.csv";
  std::ofstream(bad) << "not a path\n";
  EXPECT_EQ(run("compare '" + demo + "' '" + bad + "' --json").exit_code, 3);
  EXPECT_EQ(run("compare '" + scratch() + "/none.demo' '" + plan + "'").exit_code, 3);
  EXPECT_EQ(run("compare '" + demo + "'").exit_code, 2);
}

}  // namespace table1_runs

TEST(Table1Runs, TablesMergeAndCompareOfOneShortRun) {
  ASSERT_NO_FATAL_FAILURE(table1_runs::set_up());
  {
    SCOPED_TRACE("TablesHaveOneRowPerTaskAndConsistentNonNegativeCosts");
    table1_runs::TablesHaveOneRowPerTaskAndConsistentNonNegativeCosts();
  }
  {
    SCOPED_TRACE("MergedShardsGiveExactlyTheUnshardedTables");
    table1_runs::MergedShardsGiveExactlyTheUnshardedTables();
  }
  {
    SCOPED_TRACE("MergeRefusesMissingOrDuplicatedShards");
    table1_runs::MergeRefusesMissingOrDuplicatedShards();
  }
  {
    SCOPED_TRACE("CompareJsonOfTheDemonstrationAndAPlan");
    table1_runs::CompareJsonOfTheDemonstrationAndAPlan();
  }
}

}  // namespace
