// `sensei experiment` beyond the seed's planning experiments, as a user runs it: the selectors and
// coverage experiments' tables and plots, planar5's Table 2 with learned sensitivities, the help
// and name checks from the registry, and bad arguments.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "run_sensei.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

using sensei::testing::run;
using sensei::testing::RunResult;
using sensei::testing::scratch;
using sensei::testing::slurp;

TEST(Experiment, SelectorsAndCoverageWriteTheirTablesAndPlots) {
  const std::string sel = scratch() + "/sel";
  const RunResult r = run("experiment selectors --environments 12 --out '" + sel + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(slurp(fs::path(sel) / "selectors.json"));
  ASSERT_EQ(j["families"].size(), 8u);  // six graph families, cube6 and planar5
  for (const auto& f : j["families"]) {
    EXPECT_EQ(f["heuristic"].size(), 12u) << f["family"];
    EXPECT_EQ(f["wrong"], 0) << f["family"];
    for (std::size_t e = 0; e < 12; ++e) {
      EXPECT_GE(f["heuristic"][e].get<int>(), 1);
      EXPECT_GE(f["information"][e].get<int>(), 1);
    }
  }
  for (const char* f : {"report.md", "report.html", "selectors.svg"})
    EXPECT_TRUE(fs::exists(fs::path(sel) / f)) << f;
  EXPECT_GT(fs::file_size(fs::path(sel) / "selectors.png"), 1000u);
  // The same seed gives the same questions.
  const std::string again = scratch() + "/sel2";
  ASSERT_EQ(run("experiment selectors --environments 12 --out '" + again + "'").exit_code, 0);
  EXPECT_EQ(json::parse(slurp(fs::path(again) / "selectors.json"))["families"], j["families"]);

  const std::string cov = scratch() + "/cov";
  const RunResult c = run("experiment coverage --problems 4 --draws 20 --out '" + cov + "'");
  ASSERT_EQ(c.exit_code, 0) << c.err;
  const json k = json::parse(slurp(fs::path(cov) / "coverage.json"));
  // Five configurations with far bounds and five with the extreme true values on or near the
  // bounds, three interval methods each.
  ASSERT_EQ(k["rows"].size(), 30u);
  for (const auto& row : k["rows"]) {
    EXPECT_EQ(row["problems"], 4);
    EXPECT_LE(row["covered"].get<int>(), row["intervals"].get<int>());
    EXPECT_EQ(row["intervals"].get<int>(), 4 * (row["objects"].get<int>() - 1));
    const bool bounded = row["bound_margin"].get<double>() > 0.0;
    EXPECT_EQ(row["value_intervals"].get<int>(), bounded ? 4 * row["objects"].get<int>() : 0);
    EXPECT_LE(row["value_covered"].get<int>(), row["value_intervals"].get<int>());
  }
  EXPECT_EQ(run("experiment coverage --draws 1 --out '" + scratch() + "/c1'").exit_code, 2);
  EXPECT_EQ(run("experiment uncertainty --out '" + scratch() + "/u1'").exit_code, 3);
}

TEST(Experiment, PlanarTable2WithLearnedSensitivities) {
  const std::string dir = scratch() + "/planar";
  const RunResult r =
      run("experiment planar --trials 2 --time 120 --iterations 1500 --samples 10 "
          "--plan-rounds 1 --videos --out '" +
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
  EXPECT_TRUE(fs::exists(fs::path(dir) / "report.md"));
  // report.html plays the side-by-side videos of compare/.
  EXPECT_NE(slurp(fs::path(dir) / "report.html")
                .find("<video controls preload=\"metadata\" "
                      "src=\"compare/recovered-planar5-O1-O2.mp4\""),
            std::string::npos);
  // --plan-rounds learns with one plan round: the planned demonstration becomes an alternative.
  const json header = json::parse(slurp(fs::path(dir) / "experiment.json"));
  EXPECT_EQ(header["settings"]["plan_rounds"], 1);
  EXPECT_NE(header["sensitivities_source"].get<std::string>().find("with --plan-rounds 1"),
            std::string::npos)
      << header["sensitivities_source"];
  const json learned = json::parse(slurp(fs::path(dir) / "sensitivities.json"));
  ASSERT_EQ(learned["plan_rounds"].size(), 1u);
  EXPECT_EQ(learned["plan_rounds"][0]["plans"], 1);
}

// The experiment names come from one registry: the help lists each with its line, and an unknown
// name is refused with the list of them (and merge).
TEST(Experiment, HelpAndTheNameCheckListEveryRegisteredExperiment) {
  const RunResult help = run("experiment --help");
  ASSERT_EQ(help.exit_code, 0) << help.err;
  const RunResult bad = run("experiment nosuch --out '" + scratch() + "/nosuch'");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_FALSE(fs::exists(fs::path(scratch()) / "nosuch"));
  for (const std::string name :
       {"table1", "active", "generalize", "planar", "selectors", "coverage", "uncertainty"}) {
    EXPECT_NE(help.out.find("  " + name + ": "), std::string::npos) << name << "\n" << help.out;
    EXPECT_NE(bad.err.find(name), std::string::npos) << name << "\n" << bad.err;
  }
  EXPECT_NE(bad.err.find("or merge, got \"nosuch\""), std::string::npos) << bad.err;
}

TEST(Experiment, BadArgumentsExitWithUsageOrInputCodes) {
  EXPECT_EQ(run("experiment generalize --offset 0 --out '" + scratch() + "/g'").exit_code, 2);
  EXPECT_EQ(run("experiment table1 --plan-margin nan --out '" + scratch() + "/g'").exit_code, 2);
  EXPECT_EQ(run("experiment active --trials 0 --out '" + scratch() + "/g'").exit_code, 2);
  EXPECT_FALSE(fs::exists(fs::path(scratch()) / "g"));
  EXPECT_EQ(run("experiment nosuch --out '" + scratch() + "/n'").exit_code, 2);
  EXPECT_EQ(run("experiment table1 --shard 2/2 --out '" + scratch() + "/s'").exit_code, 2);
  EXPECT_EQ(run("experiment table1 --trials 0 --out '" + scratch() + "/s'").exit_code, 2);
  EXPECT_EQ(run("experiment table1").exit_code, 2);
  const RunResult rounds =
      run("experiment table1 --sensitivities truth --plan-rounds 2 --out '" + scratch() + "/r'");
  EXPECT_EQ(rounds.exit_code, 2);
  EXPECT_NE(rounds.err.find("--plan-rounds"), std::string::npos) << rounds.err;
  EXPECT_EQ(run("experiment active --plan-rounds 1 --out '" + scratch() + "/r2'").exit_code, 2);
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
