// `sensei experiment` and `sensei compare` run as a user would: the tables' shape and invariants,
// shards merged into exactly the tables of one run, compare --json, and bad input.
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

#include "run_sensei.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

using sensei::testing::RunResult;
using sensei::testing::scratch;

std::string slurp(const fs::path& file) {
  return sensei::testing::slurp(file.string());
}

RunResult run(const std::string& args) {
  return sensei::testing::run_sensei(args);
}

// Short, iteration-capped planning: the plans depend only on their seeds.
const std::string kTable1 =
    "experiment table1 --tasks cube6-L1-M1 --trials 3 --time 120 --iterations 60 --seed 5 "
    "--sensitivities truth --no-pictures";

// One unsharded run and its two shards merged, shared by the tests below.
class Table1Runs : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    all_ = scratch() + "/t1-all";
    merged_ = scratch() + "/t1-merged";
    const RunResult a = run(kTable1 + " --out '" + all_ + "'");
    ASSERT_EQ(a.exit_code, 0) << a.err;
    const RunResult s0 = run(kTable1 + " --shard 0/2 --out '" + all_ + "-s0'");
    ASSERT_EQ(s0.exit_code, 0) << s0.err;
    const RunResult s1 = run(kTable1 + " --shard 1/2 --out '" + all_ + "-s1'");
    ASSERT_EQ(s1.exit_code, 0) << s1.err;
    const RunResult m =
        run("experiment merge '" + all_ + "-s1' '" + all_ + "-s0' --out '" + merged_ + "'");
    ASSERT_EQ(m.exit_code, 0) << m.err;
  }
  static std::string all_, merged_;
};
std::string Table1Runs::all_, Table1Runs::merged_;

TEST_F(Table1Runs, TablesHaveOneRowPerTaskAndConsistentNonNegativeCosts) {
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
  ASSERT_EQ(trials["trials"].size(), 6u);                         // 3 trials x 2 budgets x 1 task
  std::map<std::string, std::pair<std::string, double>> objects;  // name -> class, truth
  for (const auto& o : header["objects"]) objects[o["name"]] = {o["class"], o["truth"]};
  int solved = 0;
  auto check = [&](const json& e) {
    double sum_objects = 0.0, sum_classes = 0.0;
    std::map<std::string, double> by_class;
    for (const auto& [name, c] : e["object_cost"].items()) {
      EXPECT_GE(c.get<double>(), 0.0);
      EXPECT_NEAR(c.get<double>(), objects[name].second * e["volumes_m3"][name].get<double>(),
                  1e-15);
      sum_objects += c.get<double>();
      by_class[objects[name].first] += c.get<double>();
    }
    for (const auto& [label, c] : e["class_cost"].items()) {
      EXPECT_NEAR(c.get<double>(), by_class[label], 1e-12 + 1e-9 * by_class[label]);
      sum_classes += c.get<double>();
    }
    EXPECT_NEAR(sum_objects, sum_classes, 1e-12 + 1e-9 * sum_objects);
    EXPECT_NEAR(sum_objects, e["total"].get<double>(), 1e-12 + 1e-9 * sum_objects);
  };
  check(header["demonstrations"][0]["evaluation"]);
  for (const auto& r : trials["trials"]) {
    if (r["status"] != "solved") continue;
    ++solved;
    check(r["evaluation"]);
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
  for (const char* f : {"report.md", "class_costs.png", "cost_vs_time.png", "trials.csv"}) {
    EXPECT_TRUE(fs::exists(fs::path(all_) / f)) << f;
  }
}

TEST_F(Table1Runs, MergedShardsGiveExactlyTheUnshardedTables) {
  for (const char* f : {"table1.csv", "table1.json", "trials.csv", "trials.json"}) {
    const std::string a = slurp(fs::path(all_) / f), m = slurp(fs::path(merged_) / f);
    EXPECT_FALSE(a.empty()) << f;
    EXPECT_EQ(a, m) << f << " differs between the unsharded run and the merged shards";
  }
  // A shard alone holds only its trials.
  const json s1 = json::parse(slurp(fs::path(all_ + "-s1") / "trials.json"));
  for (const auto& r : s1["trials"]) EXPECT_EQ(r["trial"].get<int>() % 2, 1);
}

TEST_F(Table1Runs, MergeRefusesMissingOrDuplicatedShards) {
  EXPECT_EQ(run("experiment merge '" + all_ + "-s0' --out '" + scratch() + "/bad1'").exit_code, 3);
  EXPECT_EQ(
      run("experiment merge '" + all_ + "-s0' '" + all_ + "-s0' --out '" + scratch() + "/bad2'")
          .exit_code,
      3);
  EXPECT_EQ(
      run("experiment merge '" + scratch() + "/nothing' --out '" + scratch() + "/bad3'").exit_code,
      3);
}

TEST_F(Table1Runs, CompareJsonOfTheDemonstrationAndAPlan) {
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

TEST(Experiment, PlanarTable2WithLearnedSensitivities) {
  const std::string dir = scratch() + "/planar";
  const RunResult r =
      run("experiment planar --trials 2 --time 120 --iterations 1500 --samples 10 "
          "--videos --out '" +
          dir + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json t = json::parse(slurp(fs::path(dir) / "table2.json"));
  ASSERT_EQ(t["rows"].size(), 3u);
  EXPECT_EQ(t["rows"][0]["row"], "uniform");
  EXPECT_EQ(t["rows"][1]["row"], "demonstration");
  EXPECT_EQ(t["rows"][2]["row"], "recovered");
  for (const auto& row : t["rows"]) {
    ASSERT_EQ(row["volumes_m3"].size(), 5u);
    for (const auto& [o, v] : row["volumes_m3"].items()) {
      EXPECT_GE(v["mean"].get<double>(), 0.0) << o;
      EXPECT_GE(v["std"].get<double>(), 0.0) << o;
    }
  }
  EXPECT_EQ(t["rows"][0]["solved"], 2);  // 1500 iterations reach the target from these seeds
  EXPECT_EQ(t["rows"][1]["solved"], 1);
  EXPECT_EQ(t["rows"][2]["solved"], 2);
  // The scripted demonstration takes the O1-O2 passage and leaves the sensitive O3 alone.
  EXPECT_EQ(t["rows"][1]["volumes_m3"]["O3"]["mean"].get<double>(), 0.0);
  EXPECT_GT(t["rows"][1]["volumes_m3"]["O1"]["mean"].get<double>(), 0.0);
  for (const char* f :
       {"compare/recovered-planar5-O1-O2.png", "compare/recovered-planar5-O1-O2.mp4",
        "compare/uniform-planar5-O1-O2.mp4", "cost_vs_time.png"}) {
    EXPECT_GT(fs::file_size(fs::path(dir) / f), 1000u) << f;
  }
  EXPECT_TRUE(fs::exists(fs::path(dir) / "sensitivities.json"));
  EXPECT_TRUE(fs::exists(fs::path(dir) / "report.md"));
}

TEST(Experiment, BadArgumentsExitWithUsageOrInputCodes) {
  EXPECT_EQ(run("experiment active --out '" + scratch() + "/a'").exit_code, 2);
  EXPECT_EQ(run("experiment generalize --out '" + scratch() + "/g'").exit_code, 2);
  EXPECT_EQ(run("experiment nosuch --out '" + scratch() + "/n'").exit_code, 2);
  EXPECT_EQ(run("experiment table1 --shard 2/2 --out '" + scratch() + "/s'").exit_code, 2);
  EXPECT_EQ(run("experiment table1 --trials 0 --out '" + scratch() + "/s'").exit_code, 2);
  EXPECT_EQ(run("experiment table1").exit_code, 2);
  EXPECT_EQ(
      run("experiment table1 --tasks nosuch --sensitivities truth --out '" + scratch() + "/t'")
          .exit_code,
      3);
  EXPECT_EQ(run("experiment table1 --sensitivities '" + scratch() + "/none.json' --out '" +
                scratch() + "/t2'")
                .exit_code,
            3);
}

}  // namespace
