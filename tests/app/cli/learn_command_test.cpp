// Runs `sensei learn` as a user would: on recorded cube6 demonstrations, with few samples.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "run_sensei.hpp"

namespace {

using sensei::testing::RunResult;
using sensei::testing::scratch;
using sensei::testing::slurp;

RunResult run(const std::string& args, const std::string& binary = SENSEI_BINARY,
              const std::string& cwd = ".", const std::string& env = "") {
  return sensei::testing::run_sensei(args, binary, cwd, env);
}

// Records the bundled scripted demonstration of `task` once per test process.
std::string demo(const std::string& task) {
  const std::string file = scratch() + "/" + task + ".demo";
  if (!std::filesystem::exists(file)) {
    const RunResult r =
        run("record cube6 --task " + task + " --input script:" + task + " --out " + file);
    EXPECT_EQ(r.exit_code, 0) << r.err;
  }
  return file;
}

TEST(LearnCommand, Cube6DemonstrationsRankLBelowMBelowHWithIdenticalFilesForAnyThreadCount) {
  const std::string demos = demo("cube6-L1-M1") + " " + demo("cube6-M1-H1");
  const std::string one = scratch() + "/one.json", two = scratch() + "/two.json";
  const RunResult r1 = run("learn " + demos + " --samples 20 --threads 1 --out " + one);
  ASSERT_EQ(r1.exit_code, 0) << r1.err;
  EXPECT_NE(r1.err.find("sensei learn: "), std::string::npos);  // progress on stderr
  const RunResult r2 = run("learn " + demos + " --samples 20 --threads 2 --out " + two);
  ASSERT_EQ(r2.exit_code, 0) << r2.err;
  EXPECT_EQ(slurp(one), slurp(two));

  const auto j = nlohmann::json::parse(slurp(one));
  EXPECT_EQ(j["format"], "sensei-sensitivities");
  const auto& s = j["sensitivities"];
  ASSERT_TRUE(s.contains("L1") && s.contains("M1") && s.contains("H1")) << s.dump();
  EXPECT_LT(s["L1"].get<double>(), s["M1"].get<double>());
  EXPECT_LT(s["M1"].get<double>(), s["H1"].get<double>());
  for (const auto& [name, value] : s.items()) {
    EXPECT_GE(value.get<double>(), 0.1) << name;
    EXPECT_LE(value.get<double>(), 1000.0) << name;
  }
  // Objects no demonstration or sample touches get no value.
  EXPECT_EQ(j["unidentifiable"], nlohmann::json({"L2", "M2", "H2"}));
  EXPECT_FALSE(s.contains("H2"));
  EXPECT_EQ(j["ranking"], nlohmann::json({"L1", "M1", "H1"}));
  EXPECT_EQ(j["margins"].size(), 2u);
  EXPECT_EQ(j["settings"]["samples"], 20);
  EXPECT_EQ(j["settings"]["features"], "voxel");
  EXPECT_EQ(j["status"].get<std::string>().rfind("NLOPT_", 0), 0u);
  for (const auto& p : j["preferences"]) EXPECT_EQ(p["consistent"], true) << p.dump();

  // The file is what `sensei scene cost` reads.
  const RunResult cost =
      run("scene cost cube6 --path cube6-seam-push --json --sensitivities " + one);
  ASSERT_EQ(cost.exit_code, 0) << cost.err;
  EXPECT_EQ(nlohmann::json::parse(cost.out)["sensitivities"]["M1"], s["M1"]);

  // Another seed draws other samples.
  const std::string other = scratch() + "/other.json";
  ASSERT_EQ(run("learn " + demos + " --samples 20 --seed 9 --quiet --out " + other).exit_code, 0);
  EXPECT_NE(slurp(other), slurp(one));
}

TEST(LearnCommand, PlanRoundsAddEachTasksPlanAsAnAlternativeWithIdenticalFilesForAnyThreadCount) {
  const std::string demos = demo("cube6-L1-M1") + " " + demo("cube6-M1-H1");
  const std::string one = scratch() + "/rounds1.json", two = scratch() + "/rounds2.json";
  const std::string flags =
      " --samples 20 --plan-rounds 2 --plan-iterations 150 --plan-tolerance 0";
  const RunResult r1 = run("learn " + demos + flags + " --threads 1 --out " + one);
  ASSERT_EQ(r1.exit_code, 0) << r1.err;
  EXPECT_NE(r1.err.find("plan round 1: "), std::string::npos) << r1.err;
  ASSERT_EQ(run("learn " + demos + flags + " --threads 2 --quiet --out " + two).exit_code, 0);
  EXPECT_EQ(slurp(one), slurp(two));

  const auto j = nlohmann::json::parse(slurp(one));
  ASSERT_GE(j["plan_rounds"].size(), 1u);
  ASSERT_LE(j["plan_rounds"].size(), 2u);
  const auto& first = j["plan_rounds"][0];
  EXPECT_EQ(first["plans"], 2);
  EXPECT_EQ(first["solved"], 2) << first.dump();
  // The first round plans with the values of Eq. 1 alone; an object no path touches plans at
  // the upper bound.
  EXPECT_EQ(first["planned_with"]["H2"], 1000.0);
  int alternatives = 0;
  for (const auto& m : j["margins"]) alternatives += m["alternatives"].get<int>();
  EXPECT_GE(alternatives, 1) << j["margins"].dump();
  EXPECT_EQ(j["settings"]["plan_rounds"], 2);
  const auto& s = j["sensitivities"];
  EXPECT_LT(s["L1"].get<double>(), s["M1"].get<double>());
  EXPECT_LT(s["M1"].get<double>(), s["H1"].get<double>());

  const std::string never = scratch() + "/rounds-never.json";
  EXPECT_EQ(run("learn " + demos + " --plan-rounds -1 --out " + never).exit_code, 3);
  const RunResult tolerance = run("learn " + demos + " --plan-tolerance 1 --out " + never);
  EXPECT_EQ(tolerance.exit_code, 3);
  EXPECT_NE(tolerance.err.find("--plan-tolerance"), std::string::npos) << tolerance.err;
  EXPECT_EQ(run("learn " + demos + " --alternative-weight -2 --out " + never).exit_code, 3);
  EXPECT_FALSE(std::filesystem::exists(never));
}

TEST(LearnCommand, BadOptionsAndInputsAreReportedNotCrashed) {
  const std::string d = demo("cube6-L1-M1"), out = scratch() + "/never.json";
  const RunResult form = run("learn " + d + " --form bogus --out " + out);
  EXPECT_EQ(form.exit_code, 3);
  EXPECT_NE(form.err.find("--form"), std::string::npos) << form.err;
  EXPECT_EQ(run("learn " + d + " --features nope --out " + out).exit_code, 3);
  EXPECT_EQ(run("learn " + d + " --noise 0.1,0.1 --out " + out).exit_code, 3);
  EXPECT_EQ(run("learn " + d + " --algorithm LN_COBYLA --out " + out).exit_code, 3);
  EXPECT_EQ(run("learn " + d).exit_code, 2);  // --out missing
  const RunResult not_demo =
      run("learn " + std::string(SENSEI_ASSETS_DIR) + "/tasks/cube6-L1-M1.json --out " + out);
  EXPECT_EQ(not_demo.exit_code, 3);
  // Demonstrations of two scenes cannot be learned from together.
  const std::string planar = scratch() + "/planar.demo";
  ASSERT_EQ(run("record planar5 --task planar5-O1-O2 --input script:planar5-O1-O2 --out " + planar)
                .exit_code,
            0);
  const RunResult mixed = run("learn " + d + " " + planar + " --out " + out);
  EXPECT_EQ(mixed.exit_code, 3);
  EXPECT_NE(mixed.err.find("planar5"), std::string::npos) << mixed.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
