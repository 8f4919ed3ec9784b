// `experiment active` as a user runs it, on the run experiment_active_setup_test.cpp makes (2
// short trials, unsharded and as 2 shards merged, in the ctest fixture folder): the trials' rows
// and summary, the merged shards' tables, and what trial 0's run folder (a `sensei active` run:
// tasks/, demos/, active.json, sensitivities.json) feeds: `experiment table1 --from-active`,
// `experiment generalize` and `experiment uncertainty`. Each TEST is a ctest test of its own.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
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

// The fixture's runs (experiment_active_setup_test.cpp), and this process's own outputs.
const std::string all_ = std::string(SENSEI_ACTIVE_FIXTURE) + "/act-all";
const std::string merged_ = std::string(SENSEI_ACTIVE_FIXTURE) + "/act-merged";
const std::string table1_ = scratch() + "/t1-active";
const std::string generalize_ = scratch() + "/gen";

// The stem of trial 0's first demonstration (NN-A-B).
std::string first_task() {
  const json active = json::parse(slurp(fs::path(all_) / "trials" / "0" / "active.json"));
  return fs::path(active["questions"][0]["demo"].get<std::string>()).stem().string();
}

TEST(ActiveRuns, OneRowPerTrialWithDemonstrationCountsInRange) {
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

TEST(ActiveRuns, MergedShardsGiveExactlyTheUnshardedTables) {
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

TEST(ActiveRuns, Table1FromActiveUsesTheRunsDemonstrations) {
  const RunResult made = run("experiment table1 --from-active '" + all_ +
                             "/trials/0' --trials 1 --time 120 --iterations 250 --seed 2 "
                             "--no-pictures --out '" +
                             table1_ + "'");
  ASSERT_EQ(made.exit_code, 0) << made.err;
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
TEST(ActiveRuns, GeneralizeTablesPicturesAndShards) {
  // generalize on the run's first task: 2 trials, and as 2 shards merged.
  const std::string gen = "experiment generalize --from-active '" + all_ + "/trials/0' --tasks " +
                          first_task() + " --trials 2 --time 120 --iterations 250 --seed 4";
  ASSERT_NO_FATAL_FAILURE(run_whole_and_two_shards(gen, generalize_, " --no-pictures",
                                                   generalize_ + "-merged", "-s1", "-s0"));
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
    EXPECT_EQ(row["task"], first_task());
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
  const json& g = header["generalize"][first_task()];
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
      const std::string picture = r["variant"].get<std::string>() + "-" + first_task() + "-" +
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
TEST(ActiveRuns, UncertaintyPlansAcrossTheRunsDraws) {
  const std::string dir = scratch() + "/unc";
  const RunResult r = run("experiment uncertainty --from-active '" + all_ + "/trials/0' --tasks " +
                          first_task() + " --planned-draws 3 --iterations 250 --out '" + dir + "'");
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

}  // namespace
