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

#include "run_sensei.hpp"

namespace {

using sensei::testing::RunResult;
using sensei::testing::scratch;
using sensei::testing::slurp;

RunResult run(const std::string& args) {
  return sensei::testing::run_sensei(args);
}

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

}  // namespace
