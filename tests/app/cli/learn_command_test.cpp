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

using sensei::testing::run_sensei;

using sensei::testing::RunResult;
using sensei::testing::scratch;
using sensei::testing::slurp;

// Records the bundled scripted demonstration of `task` once per test process.
std::string demo(const std::string& task) {
  const std::string file = scratch() + "/" + task + ".demo";
  if (!std::filesystem::exists(file)) {
    const RunResult r =
        run_sensei("record cube6 --task " + task + " --input script:" + task + " --out " + file);
    EXPECT_EQ(r.exit_code, 0) << r.err;
  }
  return file;
}

TEST(LearnCommand, Cube6DemonstrationsRankLBelowMBelowHWithIdenticalFilesForAnyThreadCount) {
  const std::string demos = demo("cube6-L1-M1") + " " + demo("cube6-M1-H1");
  const std::string one = scratch() + "/one.json", two = scratch() + "/two.json";
  const RunResult r1 =
      run_sensei("learn " + demos + " --samples 20 --plan-rounds 0 --threads 1 --out " + one);
  ASSERT_EQ(r1.exit_code, 0) << r1.err;
  EXPECT_NE(r1.err.find("sensei learn: "), std::string::npos);  // progress on stderr
  const RunResult r2 =
      run_sensei("learn " + demos + " --samples 20 --plan-rounds 0 --threads 2 --out " + two);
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
  // cube6 knows its truth: the ratio of every pair of classes, learned beside it (no learned
  // ratio here: every class has an object without a value).
  ASSERT_EQ(j["class_ratios"].size(), 3u) << j["class_ratios"];
  EXPECT_EQ(j["class_ratios"][0]["lower"], "L");
  EXPECT_EQ(j["class_ratios"][0]["higher"], "M");
  EXPECT_NEAR(j["class_ratios"][0]["truth"].get<double>(), 2.0, 1e-12);
  EXPECT_TRUE(j["class_ratios"][0]["learned"].is_null());
  EXPECT_NE(r1.out.find("class ratios, learned (ground truth): M/L - (2)"), std::string::npos)
      << r1.out;
  EXPECT_EQ(j["margins"].size(), 2u);
  EXPECT_EQ(j["settings"]["samples"], 20);
  EXPECT_EQ(j["settings"]["features"], "voxel");
  EXPECT_EQ(j["status"].get<std::string>().rfind("NLOPT_", 0), 0u);
  for (const auto& p : j["preferences"]) EXPECT_EQ(p["consistent"], true) << p.dump();

  // Intervals from 200 bootstrap draws (the same for any thread count, as the files show), the
  // values' ratios to the most sensitive object, and the draws themselves for plans.
  const auto& u = j["uncertainty"];
  EXPECT_EQ(u["draws"], 200);
  EXPECT_EQ(u["level"], 0.9);
  EXPECT_EQ(u["method"], "bound-aware");
  EXPECT_EQ(u["reference"], "H1");
  EXPECT_EQ(u["draw_values"].size(), 200u);
  for (const std::string name : {"L1", "M1", "H1"}) {
    const auto& o = u["objects"][name];
    ASSERT_TRUE(o["value"].is_array()) << name;
    EXPECT_LE(o["value"][0].get<double>(), s[name].get<double>() * (1 + 1e-12)) << name;
    EXPECT_GE(o["value"][1].get<double>(), s[name].get<double>() * (1 - 1e-12)) << name;
    EXPECT_GE(o["value"][0].get<double>(), 0.1) << name;
    EXPECT_LE(o["value"][1].get<double>(), 1000.0) << name;
  }
  EXPECT_DOUBLE_EQ(u["objects"]["H1"]["ratio"][0].get<double>(), 1.0);
  EXPECT_TRUE(u["objects"]["H2"]["value"].is_null());                // unidentifiable
  EXPECT_EQ(u["separated"].size() + u["not_separated"].size(), 3u);  // pairs of L1, M1, H1
  EXPECT_NE(r1.out.find("90 % intervals (200 bootstrap draws, bound-aware); ratio to H1"),
            std::string::npos)
      << r1.out;
  EXPECT_NE(r1.out.find("not separated by the data:"), std::string::npos) << r1.out;
  EXPECT_NE(r1.out.find("order held in fewer than 90 % of the draws:"), std::string::npos)
      << r1.out;
  ASSERT_TRUE(u["order_not_supported"].is_array());
  for (const std::string name : {"L1", "M1", "H1"}) {
    EXPECT_TRUE(u["objects"][name]["near_bound"].is_boolean()) << name;
  }

  // The file is what `sensei scene cost` reads.
  const RunResult cost =
      run_sensei("scene cost cube6 --path cube6-seam-push --json --sensitivities " + one);
  ASSERT_EQ(cost.exit_code, 0) << cost.err;
  EXPECT_EQ(nlohmann::json::parse(cost.out)["sensitivities"]["M1"], s["M1"]);

  // Another seed draws other samples.
  const std::string other = scratch() + "/other.json";
  ASSERT_EQ(
      run_sensei("learn " + demos + " --samples 20 --plan-rounds 0 --seed 9 --quiet --out " + other)
          .exit_code,
      0);
  EXPECT_NE(slurp(other), slurp(one));
}

TEST(LearnCommand, PlanRoundsAddEachTasksPlanAsAnAlternativeWithIdenticalFilesForAnyThreadCount) {
  const std::string demos = demo("cube6-L1-M1") + " " + demo("cube6-M1-H1");
  const std::string one = scratch() + "/rounds1.json", two = scratch() + "/rounds2.json";
  const std::string flags =
      " --samples 20 --plan-rounds 2 --plan-iterations 150 --plan-tolerance 0";
  const RunResult r1 = run_sensei("learn " + demos + flags + " --threads 1 --out " + one);
  ASSERT_EQ(r1.exit_code, 0) << r1.err;
  EXPECT_NE(r1.err.find("plan round 1: "), std::string::npos) << r1.err;
  ASSERT_EQ(run_sensei("learn " + demos + flags + " --threads 2 --quiet --out " + two).exit_code,
            0);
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

  // Without --plan-rounds the command runs the best measured method: 5 rounds (they stop early
  // once no plan is cheaper than its demonstration).
  const std::string by_default = scratch() + "/rounds-default.json";
  ASSERT_EQ(run_sensei("learn " + demos + " --samples 20 --plan-iterations 100 --quiet --out " +
                       by_default)
                .exit_code,
            0);
  const auto d = nlohmann::json::parse(slurp(by_default));
  EXPECT_EQ(d["settings"]["plan_rounds"], 5);
  EXPECT_GE(d["plan_rounds"].size(), 1u);

  const std::string never = scratch() + "/rounds-never.json";
  EXPECT_EQ(run_sensei("learn " + demos + " --plan-rounds -1 --out " + never).exit_code, 3);
  const RunResult tolerance = run_sensei("learn " + demos + " --plan-tolerance 1 --out " + never);
  EXPECT_EQ(tolerance.exit_code, 3);
  EXPECT_NE(tolerance.err.find("--plan-tolerance"), std::string::npos) << tolerance.err;
  EXPECT_EQ(run_sensei("learn " + demos + " --alternative-weight -2 --out " + never).exit_code, 3);
  EXPECT_FALSE(std::filesystem::exists(never));
}

TEST(LearnCommand, NoBootstrapWritesNoUncertaintyAndPlansAtAQuantileNeedOne) {
  const std::string demos = demo("cube6-L1-M1") + " " + demo("cube6-M1-H1");
  const std::string none = scratch() + "/none.json";
  const RunResult r = run_sensei(
      "learn " + demos + " --samples 20 --plan-rounds 0 --bootstrap 0 --quiet --out " + none);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(nlohmann::json::parse(slurp(none)).contains("uncertainty"));
  EXPECT_EQ(r.out.find("intervals"), std::string::npos) << r.out;
  const std::string plan = scratch() + "/q.csv";
  const RunResult refused = run_sensei("plan cube6 --task cube6-L1-M1 --sensitivities " + none +
                                       " --quantile 0.95 --time 5 --iterations 50 --out " + plan);
  EXPECT_EQ(refused.exit_code, 3);
  EXPECT_NE(refused.err.find("uncertainty"), std::string::npos) << refused.err;
  EXPECT_FALSE(std::filesystem::exists(plan));
  // A file with draws for every object (the bundled demonstrations touch only L1, M1, H1): at
  // the median, each object's ratio to L1 (the least sensitive) is the median of its draws'.
  const std::string drawn = scratch() + "/drawn.json";
  std::ofstream(drawn) << R"({"format": "sensei-sensitivities", "version": 1,
    "sensitivities": {"L1": 1, "L2": 1.5, "M1": 3, "M2": 4, "H1": 8, "H2": 8},
    "uncertainty": {"draw_values": [
      {"L1": 1, "L2": 2, "M1": 4, "M2": 4, "H1": 8, "H2": 8},
      {"L1": 2, "L2": 2, "M1": 4, "M2": 8, "H1": 16, "H2": 8},
      {"L1": 1, "L2": 1, "M1": 2, "M2": 2, "H1": 4, "H2": 4}]}})";
  const RunResult planned = run_sensei("plan cube6 --task cube6-L1-M1 --sensitivities " + drawn +
                                       " --quantile 0.5 --time 5 --iterations 50 --out " + plan);
  ASSERT_EQ(planned.exit_code, 0) << planned.err;
  EXPECT_NE(planned.err.find("at quantile 0.5 of the bootstrap draws: L1=1 L2=1 M1=2 M2=4 H1=8 "
                             "H2=4"),
            std::string::npos)
      << planned.err;
  EXPECT_TRUE(std::filesystem::exists(plan));
  // A draw naming an object the scene does not have.
  const std::string foreign = scratch() + "/foreign.json";
  std::ofstream(foreign) << R"({"format": "sensei-sensitivities", "version": 1,
    "sensitivities": {"L1": 1}, "uncertainty": {"draw_values": [{"L1": 1}, {"X9": 2}]}})";
  const RunResult bad = run_sensei("plan cube6 --task cube6-L1-M1 --sensitivities " + foreign +
                                   " --quantile 0.5 --time 5 --iterations 50 --out " + plan + "2");
  EXPECT_EQ(bad.exit_code, 3);
  EXPECT_NE(bad.err.find("X9"), std::string::npos) << bad.err;
}

// An active run's answers (`--answers active.json`, its `pairs`) are constraints the values
// meet exactly, also against the demonstrations; a cycle of answers names the one they
// contradict.
TEST(LearnCommand, AnswersOfAnActiveRunAreConstraintsTheValuesMeet) {
  const std::string demos = demo("cube6-L1-M1") + " " + demo("cube6-M1-H1");
  const std::string answers = scratch() + "/answers-active.json";
  // Against the demonstrations (which rank L1 < M1 < H1): M1 below L1.
  std::ofstream(answers) << R"({"format": "sensei-active", "version": 1, "pairs": [
      {"a": "L1", "b": "M1", "preferred": "B"},
      {"a": "M1", "b": "H1", "preferred": "A"},
      {"a": "H1", "b": "H2", "preferred": "undecided"}]})";
  const std::string out = scratch() + "/answered.json";
  const RunResult r =
      run_sensei("learn " + demos + " --samples 20 --plan-rounds 0 --bootstrap 5 --answers " +
                 answers + " --out " + out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("2 answers as constraints: 2 held (1 against the demonstrations alone"),
            std::string::npos)
      << r.err;
  const auto j = nlohmann::json::parse(slurp(out));
  const auto& s = j["sensitivities"];
  EXPECT_LE(s["M1"].get<double>() * 1.1, s["L1"].get<double>()) << s.dump();
  EXPECT_LE(s["M1"].get<double>() * 1.1, s["H1"].get<double>()) << s.dump();
  ASSERT_EQ(j["answers"].size(), 2u);
  EXPECT_EQ(j["answers"][0]["label"], "question 1: M1 below L1");
  EXPECT_EQ(j["answers"][0]["status"], "held");
  EXPECT_EQ(j["answers"][0]["data_agrees"], false);
  EXPECT_EQ(j["answers"][1]["label"], "question 2: M1 below H1");
  EXPECT_TRUE(j["contradicted_answers"].empty());
  // Without the answers the demonstrations put L1 below M1.
  const auto& free = j["data_only_sensitivities"];
  EXPECT_LT(free["L1"].get<double>(), free["M1"].get<double>()) << free.dump();
  EXPECT_EQ(j["settings"]["answer_margin"], 0.1);
  // Every bootstrap draw meets the answers too (where a draw has both values).
  for (const auto& draw : j["uncertainty"]["draw_values"]) {
    if (draw["M1"].is_null() || draw["L1"].is_null()) continue;
    EXPECT_LE(draw["M1"].get<double>() * 1.1, draw["L1"].get<double>()) << draw.dump();
  }

  // A cycle: L1 < M1 < H1 < L1. The demonstrations support H1 < L1 least: it is left out.
  std::ofstream(answers) << R"({"pairs": [
      {"a": "L1", "b": "M1", "preferred": "A"},
      {"a": "M1", "b": "H1", "preferred": "A"},
      {"a": "H1", "b": "L1", "preferred": "A"}]})";
  const RunResult cycle =
      run_sensei("learn " + demos + " --samples 20 --plan-rounds 0 --bootstrap 0 --answers " +
                 answers + " --out " + out);
  ASSERT_EQ(cycle.exit_code, 0) << cycle.err;
  EXPECT_NE(cycle.out.find("answers the demonstrations contradict (left out): \"question 3: H1 "
                           "below L1\""),
            std::string::npos)
      << cycle.out;
  const auto c = nlohmann::json::parse(slurp(out));
  EXPECT_EQ(c["contradicted_answers"], nlohmann::json({"question 3: H1 below L1"}));
  EXPECT_EQ(c["answers"][2]["status"], "contradicted");
  EXPECT_LE(c["sensitivities"]["L1"].get<double>() * 1.1, c["sensitivities"]["M1"].get<double>());

  // An answer naming an object the scene lacks is refused under its flag.
  std::ofstream(answers) << R"({"pairs": [{"a": "L1", "b": "X9", "preferred": "A"}]})";
  const std::string never = scratch() + "/never-answered.json";
  const RunResult bad = run_sensei("learn " + demos + " --answers " + answers + " --out " + never);
  EXPECT_EQ(bad.exit_code, 3);
  EXPECT_NE(bad.err.find("--answers"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("X9"), std::string::npos) << bad.err;
  EXPECT_EQ(run_sensei("learn " + demos + " --answer-margin 0 --out " + never).exit_code, 3);
  EXPECT_FALSE(std::filesystem::exists(never));
}

TEST(LearnCommand, BadOptionsAndInputsAreReportedNotCrashed) {
  const std::string d = demo("cube6-L1-M1"), out = scratch() + "/never.json";
  const RunResult form = run_sensei("learn " + d + " --form bogus --out " + out);
  EXPECT_EQ(form.exit_code, 3);
  EXPECT_NE(form.err.find("--form"), std::string::npos) << form.err;
  EXPECT_EQ(run_sensei("learn " + d + " --features nope --out " + out).exit_code, 3);
  EXPECT_EQ(run_sensei("learn " + d + " --noise 0.1,0.1 --out " + out).exit_code, 3);
  EXPECT_EQ(run_sensei("learn " + d + " --algorithm LN_COBYLA --out " + out).exit_code, 3);
  EXPECT_EQ(run_sensei("learn " + d).exit_code, 2);  // --out missing
  const RunResult one_draw = run_sensei("learn " + d + " --bootstrap 1 --out " + out);
  EXPECT_EQ(one_draw.exit_code, 3);
  EXPECT_NE(one_draw.err.find("--bootstrap"), std::string::npos) << one_draw.err;
  EXPECT_EQ(run_sensei("learn " + d + " --level 1 --out " + out).exit_code, 3);
  const RunResult not_demo = run_sensei("learn " + std::string(SENSEI_ASSETS_DIR) +
                                        "/tasks/cube6-L1-M1.json --out " + out);
  EXPECT_EQ(not_demo.exit_code, 3);
  // Demonstrations of two scenes cannot be learned from together.
  const std::string planar = scratch() + "/planar.demo";
  ASSERT_EQ(
      run_sensei("record planar5 --task planar5-O1-O2 --input script:planar5-O1-O2 --out " + planar)
          .exit_code,
      0);
  const RunResult mixed = run_sensei("learn " + d + " " + planar + " --out " + out);
  EXPECT_EQ(mixed.exit_code, 3);
  EXPECT_NE(mixed.err.find("planar5"), std::string::npos) << mixed.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
