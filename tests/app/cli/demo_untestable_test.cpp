// A pair without a task does not stop a run: on a scene of two boxes side by side and a small
// cube on one of them (too small for a target at the probe's clearance behind its seam), `sensei
// demo` asks the testable pair, records the other as untestable with the generator's reason in
// active.json, and writes its whole report, whose ranking text names the untestable pair.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "run_sensei.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

json box(const std::string& name, double x, double y, double z, double size, double s) {
  return {{"name", name},
          {"class", name},
          {"shape", {{"type", "box"}, {"size", {size, size, size}}}},
          {"pose", {{"position", {x, y, z}}}},
          {"sensitivity", s}};
}

// A, B: 0.2 m cubes 4 mm apart (their seam gets a free-rule task); C: a 3 cm cube 4 mm above B
// (adjacent to B only; no point 4 probe radii from material lies within 3 cm of their seam).
std::string write_scene(const std::string& dir) {
  const json scene = {{"format", "sensei-scene"},
                      {"version", 1},
                      {"name", "boxes-untestable"},
                      {"workspace", {{"min", {-1, -1, -1}}, {"max", {1, 1, 1}}}},
                      {"voxel_size", 0.01},
                      {"grid_margin", 0.15},
                      {"probe", {{"type", "cylinder"}, {"radius", 0.01}, {"length", 0.3}}},
                      {"start", {{"position", {0, -0.6, 0}}, {"axis", {0, 1, 0}}}},
                      {"objects",
                       {box("A", -0.102, 0, 0, 0.2, 0.2), box("B", 0.102, 0, 0, 0.2, 0.8),
                        box("C", 0.102, 0, 0.119, 0.03, 0.4)}}};
  fs::create_directories(dir);
  const std::string file = dir + "/boxes-untestable.json";
  std::ofstream(file) << scene.dump(2);
  return file;
}

TEST(DemoUntestable, APairWithoutATaskIsRecordedAndTheRunAndReportAreComplete) {
  const std::string dir = sensei::testing::scratch() + "/demo-untestable";
  fs::remove_all(dir);
  const std::string scene = write_scene(dir + "-scene");
  const auto result = sensei::testing::run_sensei(
      "demo '" + scene +
      "' --seed 2 --plan-iterations 400 --plan-plateau 100 --samples 4 --iterations 200 "
      "--videos 0 --size 160x120 --out '" +
      dir + "'");
  // The ranking cannot order C: the run ends "not ok" (exit 4), never as bad input (3).
  EXPECT_NE(result.exit_code, 3) << result.err;
  ASSERT_TRUE(fs::exists(dir + "/summary.json")) << result.err;
  ASSERT_TRUE(fs::exists(dir + "/report.md")) << result.err;
  const json active = json::parse(sensei::testing::slurp(dir + "/active/active.json"));
  ASSERT_EQ(active["untestable"].size(), 1u) << active["untestable"].dump();
  const json& u = active["untestable"][0];
  EXPECT_EQ(std::set<std::string>({u["a"], u["b"]}), std::set<std::string>({"B", "C"}));
  EXPECT_NE(u["reason"].get<std::string>().find("T_clearance"), std::string::npos) << u.dump();
  // The testable pair was asked and learned from.
  bool asked_ab = false;
  for (const auto& q : active["questions"]) {
    asked_ab =
        asked_ab || std::set<std::string>({q["a"], q["b"]}) == std::set<std::string>({"A", "B"});
  }
  EXPECT_TRUE(asked_ab);
  EXPECT_TRUE(active["sensitivities"].is_object());
  EXPECT_FALSE(active["ranking"]["complete"].get<bool>());
  const std::string report = sensei::testing::slurp(dir + "/report.md");
  const bool named = report.find("Untestable (no task, not ranked): B-C") != std::string::npos ||
                     report.find("Untestable (no task, not ranked): C-B") != std::string::npos;
  EXPECT_TRUE(named) << report.substr(0, 2000);
}

}  // namespace
