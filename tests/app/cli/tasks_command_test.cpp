// `sensei tasks generate` run as a user would: task file, JSON summary, PNG, errors and exit codes.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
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

RunResult run_with_env(const std::string& args, const std::string& env = "") {
  return sensei::testing::run_sensei(args, SENSEI_BINARY, ".", env);
}

TEST(TasksGenerate, WritesADemonstrableTaskAndPictureDeterministically) {
  const std::string task = scratch() + "/l1-h1.json", again = scratch() + "/l1-h1-again.json";
  const std::string png = scratch() + "/l1-h1.png";
  const RunResult r = run_with_env("tasks generate cube6 --pair L1,H1 --seed 4 --out " + task +
                                       " --png " + png + " --size 320x240 --json",
                                   "env -u DISPLAY");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto summary = nlohmann::json::parse(r.out);
  EXPECT_EQ(summary["pair"], nlohmann::json::array({"L1", "H1"}));
  EXPECT_EQ(summary["seed"], 4);
  EXPECT_TRUE(summary["demonstrable"].get<bool>());
  for (const char* other : {"L2", "M1", "M2", "H2"}) {
    EXPECT_EQ(summary["straight_insertion_features"][other], 0.0) << other;
  }
  // Leaning into either object of the pair displaces mostly that one.
  const auto& lean = summary["lean_features"];
  EXPECT_GE(lean["L1"]["L1"].get<double>(), 2 * lean["L1"]["H1"].get<double>()) << lean;
  EXPECT_GE(lean["H1"]["H1"].get<double>(), 2 * lean["H1"]["L1"].get<double>()) << lean;
  const auto file = nlohmann::json::parse(slurp(task));
  EXPECT_EQ(file["format"], "sensei-task");
  EXPECT_EQ(file["version"], 1);
  EXPECT_EQ(file["scene"], "cube6");
  EXPECT_EQ(file["collision_planes"].size(), 6u);
  EXPECT_NE(r.err.find("generating a task"), std::string::npos) << r.err;  // progress on stderr
  const std::string bytes = slurp(png);
  ASSERT_GT(bytes.size(), 1000u);
  EXPECT_EQ(bytes.substr(1, 3), "PNG");

  const RunResult second =
      run_with_env("tasks generate cube6 --pair L1,H1 --seed 4 --out " + again);
  ASSERT_EQ(second.exit_code, 0) << second.err;
  EXPECT_EQ(slurp(again), slurp(task));
  EXPECT_NE(second.out.find("wrote " + again), std::string::npos) << second.out;
}

TEST(TasksGenerate, AGeneratedTaskRecordsAndReplaysBitForBit) {
  const std::string task = scratch() + "/m1-h2.json", script = scratch() + "/m1-h2-script.json";
  const std::string demo = scratch() + "/m1-h2.demo";
  const RunResult g = run_with_env("tasks generate cube6 --pair M1,H2 --seed 9 --out " + task);
  ASSERT_EQ(g.exit_code, 0) << g.err;
  // A script that pushes straight along the start axis at 0.1 m/s until the tip is on the target
  // (cube6's probe is 0.6 m long: the tip is 0.3 m ahead of the centre).
  const auto t = nlohmann::json::parse(slurp(task));
  double distance2 = 0;
  nlohmann::json velocity = nlohmann::json::array();
  for (int i = 0; i < 3; ++i) {
    const double axis = t["start"]["axis"][i].get<double>();
    const double tip = t["start"]["position"][i].get<double>() + 0.3 * axis;
    distance2 += std::pow(t["target"][i].get<double>() - tip, 2);
    velocity.push_back(0.1 * axis);
  }
  const nlohmann::json commands = {
      {{"duration", std::sqrt(distance2) / 0.1 + 0.2}, {"velocity", velocity}},
      {{"event", "finish"}}};
  std::ofstream(script) << nlohmann::json{
      {"format", "sensei-input-script"},
      {"version", 1},
      {"description", "straight insertion"},
      {"commands", commands}}.dump(2);
  const RunResult rec = run_with_env("record cube6 --task " + task + " --input script:" + script +
                                     " --out " + demo + " --json");
  ASSERT_EQ(rec.exit_code, 0) << rec.err;
  const auto summary = nlohmann::json::parse(rec.out);
  EXPECT_EQ(summary["status"], "finished");
  for (const char* other : {"L1", "L2", "M2", "H1"}) {
    // The funnel kept the probe off them: no deformation beyond rounding (a 5 mm voxel is
    // 1.25e-7 m^3).
    EXPECT_LT(std::abs(summary["sim_features"][other].get<double>()), 1e-12) << other;
  }
  const RunResult replay = run_with_env("replay " + demo + " --check");
  EXPECT_EQ(replay.exit_code, 0) << replay.out << replay.err;
  EXPECT_NE(replay.out.find("bit for bit"), std::string::npos) << replay.out;
}

TEST(TasksGenerate, BadPairsAreExitThreeAndWriteNothing) {
  const std::string out = scratch() + "/never.json";
  const RunResult opposite = run_with_env("tasks generate cube6 --pair L1,L2 --out " + out);
  EXPECT_EQ(opposite.exit_code, 3);
  EXPECT_NE(opposite.err.find("L1, L2"), std::string::npos) << opposite.err;
  EXPECT_NE(opposite.err.find("not adjacent"), std::string::npos) << opposite.err;
  const RunResult unknown = run_with_env("tasks generate cube6 --pair L1,Q7 --out " + out);
  EXPECT_EQ(unknown.exit_code, 3);
  EXPECT_NE(unknown.err.find("--pair"), std::string::npos) << unknown.err;
  EXPECT_NE(unknown.err.find("Q7"), std::string::npos) << unknown.err;
  const RunResult same = run_with_env("tasks generate cube6 --pair M1,M1 --out " + out);
  EXPECT_EQ(same.exit_code, 3);
  const RunResult usage = run_with_env("tasks generate cube6 --out " + out);
  EXPECT_EQ(usage.exit_code, 2);
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
