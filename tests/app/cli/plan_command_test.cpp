// `sensei plan` run as a user would: exit codes, the PLAN file, the JSON summary.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "sensei/engine/path.hpp"
#include "sensei/planning/planner_registry.hpp"

#include "run_sensei.hpp"

namespace {

using sensei::testing::run;

using sensei::testing::RunResult;
using sensei::testing::scratch;
using sensei::testing::slurp;

TEST(PlanCommand, PlanarPlanWritesAReadablePathWithTheReportedFeatures) {
  const std::string plan = scratch() + "/p5.csv";
  const RunResult r =
      run("plan planar5 --task planar5-O1-O2 --sensitivities truth --time 60 --iterations 400 "
          "--seed 3 --out '" +
          plan + "' --video '" + plan + ".mp4' --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "solved");
  EXPECT_EQ(j["seed"], 3);
  ASSERT_TRUE(j["true_cost"].is_number());
  EXPECT_TRUE(j["features"].contains("O1"));
  EXPECT_NE(r.err.find("plan: "), std::string::npos);  // progress lines on stderr
  EXPECT_EQ(j["iterations"], 400);
  EXPECT_GT(j["video_frames"].get<int>(), 1);
  EXPECT_GT(std::filesystem::file_size(plan + ".mp4"), 1000u);
  const sensei::engine::ProbePath path = sensei::engine::read_path(plan);
  EXPECT_EQ(path.kind, sensei::engine::ProbeKind::kPlanar);
  EXPECT_EQ(path.poses.size(), j["poses"].get<std::size_t>());
  EXPECT_NE(slurp(plan).find("# plan status=solved seed=3"), std::string::npos);
  // The path costs what the plan said, measured by another command.
  const RunResult cost = run("scene cost planar5 --path '" + plan + "' --json");
  ASSERT_EQ(cost.exit_code, 0) << cost.err;
  const nlohmann::json c = nlohmann::json::parse(cost.out);
  for (auto& [name, v] : j["features"].items()) {
    EXPECT_DOUBLE_EQ(c["features"][name].get<double>(), v.get<double>()) << name;
  }
  EXPECT_NEAR(c["cost"].get<double>(), j["true_cost"].get<double>(), 1e-15);
}

TEST(PlanCommand, BadArgumentsAndFiles) {
  const std::string plan = scratch() + "/bad.csv";
  EXPECT_EQ(run("plan planar5 --task planar5-O1-O2 --time 1 --out '" + plan + "'").exit_code, 2);
  EXPECT_EQ(
      run("plan planar5 --task planar5-O1-O2 --sensitivities truth --time -1 --out '" + plan + "'")
          .exit_code,
      2);
  EXPECT_EQ(
      run("plan planar5 --task no-such-task --sensitivities truth --time 1 --out '" + plan + "'")
          .exit_code,
      3);
  const std::string partial = scratch() + "/partial.json";
  std::ofstream(partial) << R"({"format": "sensei-sensitivities", "version": 1,
                               "sensitivities": {"O1": 1.0}})";
  const RunResult r = run("plan planar5 --task planar5-O1-O2 --sensitivities '" + partial +
                          "' --time 1 --out '" + plan + "'");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("O2"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(plan));
}

// --planner's choices and help come from the planner registry: every registered planner is
// offered with its help line, and an unknown one is refused (exit 2) before anything is written.
TEST(PlanCommand, PlannerChoicesAndHelpComeFromTheRegistry) {
  const RunResult help = run("plan --help");
  ASSERT_EQ(help.exit_code, 0) << help.err;
  for (const sensei::planning::PlannerInfo& p : sensei::planning::registered_planners()) {
    EXPECT_NE(help.out.find(p.name + ", " + p.help), std::string::npos) << p.name << help.out;
  }
  const std::string plan = scratch() + "/unknown-planner.csv";
  const RunResult r =
      run("plan planar5 --task planar5-O1-O2 --sensitivities truth --time 1 "
          "--planner no-such-planner --out '" +
          plan + "'");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(sensei::planning::planner_names().back()), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(plan));
  const RunResult b =
      run("benchmark planar5 --tasks planar5-O1-O2 --time 1 --planners "
          "rrtstar,no-such-planner --out '" +
          scratch() + "/b-unknown'");
  EXPECT_EQ(b.exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(scratch() + "/b-unknown"));
}

TEST(BenchmarkCommand, WritesAnOmplLogAPictureAndASummaryPerTask) {
  const std::string dir = scratch() + "/bench";
  const RunResult r =
      run("benchmark planar5 --tasks planar5-O1-O2 --time 60 --iterations 150 --seeds 2 --seed 5 "
          "--rewire-factors 1.1,0.05 --out '" +
          dir + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("sensei_RRTstar_s0.05"), std::string::npos) << r.out;
  const std::string log = slurp(dir + "/planar5-O1-O2.log");
  EXPECT_EQ(log.rfind("sensei version ", 0), 0u);
  EXPECT_NE(log.find("\nExperiment planar5-O1-O2\n"), std::string::npos);
  EXPECT_NE(log.find("\n5 is the random seed\n"), std::string::npos);
  EXPECT_NE(log.find("\n2 runs per planner\n"), std::string::npos) << log;
  EXPECT_NE(log.find("\n2 planners\nsensei_RRTstar_s1.1\n"), std::string::npos) << log;
  EXPECT_GT(std::filesystem::file_size(dir + "/planar5-O1-O2.png"), 1000u);
  const nlohmann::json j = nlohmann::json::parse(slurp(dir + "/benchmark.json"));
  EXPECT_EQ(j["format"], "sensei-benchmark");
  ASSERT_EQ(j["runs"].size(), 4u);
  ASSERT_EQ(j["summary"].size(), 2u);
  for (const auto& s : j["summary"]) EXPECT_EQ(s["runs"], 2);
  for (const auto& run : j["runs"]) EXPECT_EQ(run["iterations"], 150);
  // Bad input: an unknown task (3), a bad flag value (2); nothing written.
  EXPECT_EQ(
      run("benchmark planar5 --tasks no-such-task --time 1 --out '" + scratch() + "/b2'").exit_code,
      3);
  EXPECT_EQ(run("benchmark planar5 --tasks planar5-O1-O2 --time 1 --rewire-factors 0 --out '" +
                scratch() + "/b3'")
                .exit_code,
            2);
  EXPECT_FALSE(std::filesystem::exists(scratch() + "/b2"));
  EXPECT_FALSE(std::filesystem::exists(scratch() + "/b3"));
}

}  // namespace
