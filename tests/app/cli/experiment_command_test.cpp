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
    "experiment table1 --tasks cube6-L1-M1 --trials 3 --time 120 --iterations 400 --seed 5 "
    "--sensitivities truth --no-pictures";

// `command` once whole into `whole`, then as shards 0/2 and 1/2 (with `shard_flags` too) into
// `whole`-s0 and `whole`-s1, merged in the order `first`, `second` (suffixes) into `merged`.
void run_whole_and_two_shards(const std::string& command, const std::string& whole,
                              const std::string& shard_flags, const std::string& merged,
                              const std::string& first, const std::string& second) {
  const RunResult a = run(command + " --out '" + whole + "'");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  for (int i = 0; i < 2; ++i) {
    const std::string k = std::to_string(i);
    const RunResult r =
        run(command + shard_flags + " --shard " + k + "/2 --out '" + whole + "-s" + k + "'");
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  const RunResult m = run("experiment merge '" + whole + first + "' '" + whole + second +
                          "' --out '" + merged + "'");
  ASSERT_EQ(m.exit_code, 0) << m.err;
}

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

// An evaluation's invariants: costs >= 0, cost = S x V per object, per-class sums = per-object
// sums = the total. `objects`: name -> (class, truth).
void check_evaluation(const json& e,
                      std::map<std::string, std::pair<std::string, double>> objects) {
  double sum_objects = 0.0, sum_classes = 0.0;
  std::map<std::string, double> by_class;
  for (const auto& [name, c] : e["object_cost"].items()) {
    EXPECT_GE(c.get<double>(), 0.0);
    EXPECT_GE(e["volumes_m3"][name].get<double>(), 0.0);
    EXPECT_NEAR(c.get<double>(), objects[name].second * e["volumes_m3"][name].get<double>(),
                1e-15 + 1e-12 * c.get<double>());
    sum_objects += c.get<double>();
    by_class[objects[name].first] += c.get<double>();
  }
  for (const auto& [label, c] : e["class_cost"].items()) {
    EXPECT_NEAR(c.get<double>(), by_class[label], 1e-12 + 1e-9 * by_class[label]);
    sum_classes += c.get<double>();
  }
  EXPECT_NEAR(sum_objects, sum_classes, 1e-12 + 1e-9 * sum_objects);
  EXPECT_NEAR(sum_objects, e["total"].get<double>(), 1e-12 + 1e-9 * sum_objects);
}

std::map<std::string, std::pair<std::string, double>> objects_of(const json& header) {
  std::map<std::string, std::pair<std::string, double>> objects;  // name -> class, truth
  for (const auto& o : header["objects"]) objects[o["name"]] = {o["class"], o["truth"]};
  return objects;
}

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

// `experiment active` with 2 short trials, unsharded and as 2 shards merged; trial 0's run folder
// (a `sensei active` run: tasks/, demos/, active.json, sensitivities.json) then feeds
// `experiment table1 --from-active`. One set of runs shared by the tests below.
const std::string kActive = "experiment active --trials 2 --iterations 600 --samples 5 --seed 3";

namespace active_runs {
std::string all_, merged_, table1_, generalize_, first_task_;
void set_up() {
  all_ = scratch() + "/act-all";
  merged_ = scratch() + "/act-merged";
  table1_ = scratch() + "/t1-active";
  ASSERT_NO_FATAL_FAILURE(run_whole_and_two_shards(kActive, all_, "", merged_, "-s0", "-s1"));
  const RunResult t = run("experiment table1 --from-active '" + all_ +
                          "/trials/0' --trials 1 --time 120 --iterations 250 --seed 2 "
                          "--no-pictures --out '" +
                          table1_ + "'");
  ASSERT_EQ(t.exit_code, 0) << t.err;
  // generalize on the run's first task: 2 trials, and as 2 shards merged.
  const json active = json::parse(slurp(fs::path(all_) / "trials" / "0" / "active.json"));
  first_task_ = fs::path(active["questions"][0]["demo"].get<std::string>()).stem().string();
  generalize_ = scratch() + "/gen";
  const std::string gen = "experiment generalize --from-active '" + all_ + "/trials/0' --tasks " +
                          first_task_ + " --trials 2 --time 120 --iterations 250 --seed 4";
  ASSERT_NO_FATAL_FAILURE(run_whole_and_two_shards(gen, generalize_, " --no-pictures",
                                                   generalize_ + "-merged", "-s1", "-s0"));
}

void OneRowPerTrialWithDemonstrationCountsInRange() {
  const json header = json::parse(slurp(fs::path(all_) / "experiment.json"));
  const json trials = json::parse(slurp(fs::path(all_) / "trials.json"));
  const int objects = static_cast<int>(header["objects"].size());
  const int pairs = header["adjacent_pairs"];
  EXPECT_EQ(objects, 6);
  EXPECT_EQ(pairs, 12);  // the cube's edges
  ASSERT_EQ(trials["trials"].size(), 2u);
  std::map<int, int> counts;
  for (const auto& r : trials["trials"]) {
    ASSERT_EQ(r["status"], "finished") << r.dump();
    const int n = r["demonstrations"];
    EXPECT_GE(n, objects - 1);  // a connected ranking of 6 objects needs 5 comparisons
    EXPECT_LE(n, pairs);        // each adjacent pair at most once
    ++counts[n];
    const fs::path run_dir = fs::path(all_) / r["run"].get<std::string>();
    const json active = json::parse(slurp(run_dir / "active.json"));
    EXPECT_EQ(active["questions"].size(), static_cast<std::size_t>(n));
    EXPECT_EQ(active["seed"], r["seed"]);
    for (const auto& [name, v] : r["sensitivities"].items()) {
      if (v.is_null()) continue;
      EXPECT_GE(v.get<double>(), 0.1 * (1 - 1e-9)) << name;  // learning's bounds
      EXPECT_LE(v.get<double>(), 1000.0 * (1 + 1e-9)) << name;
      EXPECT_EQ(v, active["sensitivities"][name]) << name;
    }
  }
  EXPECT_NE(trials["trials"][0]["seed"], trials["trials"][1]["seed"]);
  // The summary: the distribution adds up to the trials, per object identified <= trials.
  const json t = json::parse(slurp(fs::path(all_) / "active_summary.json"));
  int total = 0;
  for (const auto& d : t["demonstrations"]["distribution"]) {
    EXPECT_EQ(counts[d["demonstrations"].get<int>()], d["trials"].get<int>());
    total += d["trials"].get<int>();
  }
  EXPECT_EQ(total, 2);
  EXPECT_LE(t["demonstrations"]["min"].get<int>(), t["demonstrations"]["max"].get<int>());
  ASSERT_EQ(t["sensitivities"].size(), 6u);
  for (const auto& o : t["sensitivities"]) {
    EXPECT_LE(o["trials_identified"].get<int>(), 2);
    if (o["trials_identified"].get<int>() > 0) {
      EXPECT_LE(o["min"].get<double>(), o["mean"].get<double>() * (1 + 1e-12));
      EXPECT_GE(o["max"].get<double>(), o["mean"].get<double>() * (1 - 1e-12));
      EXPECT_GE(o["std"].get<double>(), 0.0);
    }
  }
  for (const char* f : {"active_counts.csv", "active_sensitivities.csv", "trials.csv", "report.md",
                        "timing.json"}) {
    EXPECT_TRUE(fs::exists(fs::path(all_) / f)) << f;
  }
  EXPECT_GT(fs::file_size(fs::path(all_) / "active.png"), 1000u);
}

void MergedShardsGiveExactlyTheUnshardedTables() {
  for (const char* f : {"active_summary.json", "active_counts.csv", "active_sensitivities.csv",
                        "trials.csv", "trials.json"}) {
    const std::string a = slurp(fs::path(all_) / f), m = slurp(fs::path(merged_) / f);
    EXPECT_FALSE(a.empty()) << f;
    EXPECT_EQ(a, m) << f << " differs between the unsharded run and the merged shards";
  }
  // The trials' run folders come along.
  EXPECT_TRUE(fs::exists(fs::path(merged_) / "trials" / "0" / "active.json"));
  EXPECT_TRUE(fs::exists(fs::path(merged_) / "trials" / "1" / "active.json"));
}

void Table1FromActiveUsesTheRunsDemonstrations() {
  const json active = json::parse(slurp(fs::path(all_) / "trials" / "0" / "active.json"));
  const json header = json::parse(slurp(fs::path(table1_) / "experiment.json"));
  const json t = json::parse(slurp(fs::path(table1_) / "table1.json"));
  const auto objects = objects_of(header);
  ASSERT_EQ(t["rows"].size(), active["questions"].size());  // one row per demonstration
  ASSERT_EQ(header["demonstrations"].size(), active["questions"].size());
  for (std::size_t k = 0; k < active["questions"].size(); ++k) {
    const json& q = active["questions"][k];
    const std::string stem = fs::path(q["demo"].get<std::string>()).stem().string();
    EXPECT_EQ(t["rows"][k]["task"], stem);
    EXPECT_EQ(t["rows"][k]["pair"][0], q["a"]);
    EXPECT_EQ(t["rows"][k]["pair"][1], q["b"]);
    // The demonstration is copied, byte for byte.
    EXPECT_EQ(slurp(fs::path(table1_) / "demos" / (stem + ".demo")),
              slurp(fs::path(all_) / "trials" / "0" / "demos" / (stem + ".demo")));
    for (const auto& [c, v] : t["rows"][k]["demonstrated"].items())
      EXPECT_GE(v.get<double>(), 0.0) << c;
    check_evaluation(header["demonstrations"][k]["evaluation"], objects);
    // The volumes are those the active run measured (voxel features of the same path).
    for (const auto& [name, v] : q["features"].items()) {
      EXPECT_NEAR(header["demonstrations"][k]["evaluation"]["volumes_m3"][name].get<double>(),
                  v.get<double>(), 1e-9)
          << stem << " " << name;
    }
  }
  EXPECT_EQ(header["sensitivities"], active["sensitivities"]);
  const json trials = json::parse(slurp(fs::path(table1_) / "trials.json"));
  EXPECT_EQ(trials["trials"].size(), 1 * 2 * active["questions"].size());  // trials x budgets
  for (const auto& r : trials["trials"]) {
    if (r["status"] == "solved") check_evaluation(r["evaluation"], objects);
  }
  // --tasks selects among the run's tasks; refusals name the file.
  const std::string first = t["rows"][0]["task"];
  const RunResult one =
      run("experiment table1 --from-active '" + all_ + "/trials/0' --tasks " + first +
          " --trials 1 --time 60 --iterations 5 --no-pictures --out '" + scratch() + "/t1-one'");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_EQ(json::parse(slurp(fs::path(scratch()) / "t1-one" / "table1.json"))["rows"].size(), 1u);
  const RunResult none = run("experiment table1 --from-active '" + scratch() + "/nothing' --out '" +
                             scratch() + "/t1-none'");
  EXPECT_EQ(none.exit_code, 3);
  EXPECT_NE(none.err.find("active.json"), std::string::npos) << none.err;
  // A run folder whose demonstration is missing.
  const fs::path broken = fs::path(scratch()) / "broken-active";
  fs::copy(fs::path(all_) / "trials" / "0", broken, fs::copy_options::recursive);
  const fs::path gone = broken / "demos" / (first + ".demo");
  fs::remove(gone);
  const RunResult missing = run("experiment table1 --from-active '" + broken.string() +
                                "' --out '" + scratch() + "/t1-missing'");
  EXPECT_EQ(missing.exit_code, 3);
  EXPECT_NE(missing.err.find(gone.filename().string()), std::string::npos) << missing.err;
  // A truncated (incomplete) demonstration.
  const std::string text = slurp(fs::path(all_) / "trials" / "0" / "demos" / (first + ".demo"));
  std::ofstream(gone, std::ios::binary) << text.substr(0, text.size() / 2);
  const RunResult cut = run("experiment table1 --from-active '" + broken.string() + "' --out '" +
                            scratch() + "/t1-cut'");
  EXPECT_EQ(cut.exit_code, 3);
  EXPECT_NE(cut.err.find(gone.filename().string()), std::string::npos) << cut.err;
}

// generalize: one row per scenario; per variant the trials, solved <= trials, valid and same
// behaviour <= solved; every solved plan's evaluation consistent; the obstacle blocks the
// demonstration; offsets are --offset from the demonstrated target; shards merge exactly.
void GeneralizeTablesPicturesAndShards() {
  const json header = json::parse(slurp(fs::path(generalize_) / "experiment.json"));
  const json t = json::parse(slurp(fs::path(generalize_) / "generalize.json"));
  const auto objects = objects_of(header);
  ASSERT_EQ(header["scenarios"].size(), 5u);
  ASSERT_EQ(header["variants"].size(), 2u);
  EXPECT_EQ(header["variants"][0]["id"], "recovered");
  EXPECT_EQ(header["variants"][1]["id"], "uniform");
  EXPECT_EQ(header["settings"]["plan_margin_m"].get<double>(), 0.0);  // the true probe
  ASSERT_EQ(t["rows"].size(), 5u);                                    // one task x 5 scenarios
  int available = 0;
  for (const auto& row : t["rows"]) {
    EXPECT_EQ(row["task"], first_task_);
    for (const auto& [c, v] : row["demonstrated"].items()) EXPECT_GE(v.get<double>(), 0.0) << c;
    if (!row["available"].get<bool>()) {
      EXPECT_TRUE(row["note"].is_string()) << row.dump();
      continue;
    }
    ++available;
    for (const auto& [id, p] : row["planned"].items()) {
      EXPECT_EQ(p["trials"], 2) << id;
      EXPECT_LE(p["solved"].get<int>(), 2) << id;
      EXPECT_LE(p["valid"].get<int>(), p["solved"].get<int>()) << id;
      EXPECT_LE(p["same_behaviour"].get<int>(), p["solved"].get<int>()) << id;
    }
  }
  EXPECT_GE(available, 2) << "at least two offset targets stay inside the funnel";
  const json& g = header["generalize"][first_task_];
  const json& ob = g["obstacle"];
  if (ob["available"].get<bool>()) {
    EXPECT_FALSE(ob["demonstration_valid"].get<bool>());
    EXPECT_TRUE(ob["start_free"].get<bool>());
    EXPECT_GT(ob["size_m"].get<double>(), 0.0);
  }
  const double offset = header["settings"]["offset_m"];
  for (const char* axis : {"u", "v"}) {
    const json& plus = g[std::string("offset_") + axis + "+"]["target"];
    const json& minus = g[std::string("offset_") + axis + "-"]["target"];
    double d2 = 0.0;
    for (int i = 0; i < 3; ++i) d2 += std::pow(plus[i].get<double>() - minus[i].get<double>(), 2);
    EXPECT_NEAR(std::sqrt(d2), 2.0 * offset, 1e-9) << axis;
  }
  const json trials = json::parse(slurp(fs::path(generalize_) / "trials.json"));
  for (const auto& r : trials["trials"]) {
    if (r["status"] != "solved") continue;
    check_evaluation(r["evaluation"], objects);
    EXPECT_TRUE(r["same_behaviour"].is_boolean());
    EXPECT_TRUE(fs::exists(fs::path(generalize_) / r["plan"].get<std::string>())) << r["plan"];
    if (r["trial"] == 0) {
      const std::string picture = r["variant"].get<std::string>() + "-" + first_task_ + "-" +
                                  r["scenario"].get<std::string>() + ".png";
      EXPECT_GT(fs::file_size(fs::path(generalize_) / "compare" / picture), 1000u) << picture;
    }
  }
  for (const char* f : {"generalize.csv", "trials.csv", "report.md", "timing.json"})
    EXPECT_TRUE(fs::exists(fs::path(generalize_) / f)) << f;
  for (const char* f : {"class_costs.png", "cost_vs_time.png"})
    EXPECT_GT(fs::file_size(fs::path(generalize_) / f), 1000u) << f;
  for (const char* f : {"generalize.json", "generalize.csv", "trials.csv", "trials.json"}) {
    EXPECT_EQ(slurp(fs::path(generalize_) / f), slurp(fs::path(generalize_ + "-merged") / f))
        << f << " differs between the unsharded run and the merged shards";
  }
}

// `experiment uncertainty` on the run's first task: the learned values, the cautious quantile
// and three bootstrap draws planned.
void UncertaintyPlansAcrossTheRunsDraws() {
  const std::string dir = scratch() + "/unc";
  const RunResult r = run("experiment uncertainty --from-active '" + all_ + "/trials/0' --tasks " +
                          first_task_ + " --planned-draws 3 --iterations 250 --out '" + dir + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json u = json::parse(slurp(fs::path(dir) / "uncertainty.json"));
  EXPECT_EQ(u["format"], "sensei-uncertainty-plans");
  ASSERT_EQ(u["variants"].size(), 5u);  // learned, quantile, 3 draws
  EXPECT_EQ(u["variants"][0]["name"], "learned");
  ASSERT_EQ(u["tasks"].size(), 1u);
  const json& t = u["tasks"][0];
  ASSERT_EQ(t["draws"].size(), 3u);
  int changed = 0;
  for (const auto& rank : t["draws"]) {
    EXPECT_GE(rank.get<int>(), -1);
    EXPECT_LE(rank.get<int>(), 3);  // cube6's classes L, M, H
    changed += rank.get<int>() >= 0 && rank != t["learned"];
  }
  EXPECT_EQ(t["draws_changed"], changed);
  EXPECT_TRUE(fs::exists(fs::path(dir) / "report.html"));
  // The run's learned values carry their intervals, drawn beside its preference graph.
  const json s = json::parse(slurp(fs::path(all_) / "trials" / "0" / "sensitivities.json"));
  EXPECT_EQ(s["uncertainty"]["draws"], 200);
  EXPECT_GT(fs::file_size(fs::path(all_) / "trials" / "0" / "intervals.png"), 1000u);
}

}  // namespace active_runs

TEST(ActiveRuns, TrialsShardsTable1AndGeneralizeFromTheRun) {
  ASSERT_NO_FATAL_FAILURE(active_runs::set_up());
  {
    SCOPED_TRACE("GeneralizeTablesPicturesAndShards");
    active_runs::GeneralizeTablesPicturesAndShards();
  }
  {
    SCOPED_TRACE("OneRowPerTrialWithDemonstrationCountsInRange");
    active_runs::OneRowPerTrialWithDemonstrationCountsInRange();
  }
  {
    SCOPED_TRACE("MergedShardsGiveExactlyTheUnshardedTables");
    active_runs::MergedShardsGiveExactlyTheUnshardedTables();
  }
  {
    SCOPED_TRACE("Table1FromActiveUsesTheRunsDemonstrations");
    active_runs::Table1FromActiveUsesTheRunsDemonstrations();
  }
  {
    SCOPED_TRACE("UncertaintyPlansAcrossTheRunsDraws");
    active_runs::UncertaintyPlansAcrossTheRunsDraws();
  }
}

}  // namespace
