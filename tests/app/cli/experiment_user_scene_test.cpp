// `experiment active --from-active` on a scene of the user's own (a file whose name no bundled
// scene has): every trial learns from the fixed set's recordings on that scene, and a trial whose
// learning fails leaves a row without values that the tables read without crashing.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "run_sensei.hpp"

namespace {

using sensei::testing::run;

namespace fs = std::filesystem;
using nlohmann::json;
using sensei::testing::asset_path;
using sensei::testing::RunResult;
using sensei::testing::scratch;
using sensei::testing::slurp;

// cube6 renamed "mycube" in `dir`, with its three bundled tasks recorded by their scripts into
// an active run folder `dir`/active whose questions cover every adjacent pair with those three
// recordings (answered as the truth orders the classes).
std::string user_active_run(const std::string& dir) {
  fs::remove_all(dir);
  fs::create_directories(dir + "/active/demos");
  json scene = json::parse(slurp(asset_path("scenes/cube6.json")));
  scene["name"] = "mycube";
  const std::string scene_file = dir + "/mycube.json";
  std::ofstream(scene_file) << scene.dump(2);
  std::string hash;
  const char* tasks[] = {"L1-M1", "M1-H1", "L1-H1"};
  for (const char* t : tasks) {
    json task = json::parse(slurp(asset_path(std::string("tasks/cube6-") + t + ".json")));
    task["scene"] = "mycube";
    const std::string task_file = dir + "/" + t + ".json";
    std::ofstream(task_file) << task.dump(2);
    const std::string demo = dir + "/active/demos/" + t + ".demo";
    const RunResult r = run("record " + scene_file + " --task " + task_file +
                            " --input script:cube6-" + t + " --out " + demo);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    std::istringstream lines(slurp(demo));
    std::string header;
    std::getline(lines, header);
    hash = json::parse(header)["scene_hash"];
  }
  json questions = json::array();
  for (const auto& [a, b] : std::vector<std::pair<std::string, std::string>>{{"L1", "M1"},
                                                                             {"L1", "M2"},
                                                                             {"L1", "H1"},
                                                                             {"L1", "H2"},
                                                                             {"L2", "M1"},
                                                                             {"L2", "M2"},
                                                                             {"L2", "H1"},
                                                                             {"L2", "H2"},
                                                                             {"M1", "H1"},
                                                                             {"M1", "H2"},
                                                                             {"M2", "H1"},
                                                                             {"M2", "H2"}}) {
    const std::string demo = a[0] == 'L' ? (b[0] == 'M' ? "L1-M1" : "L1-H1") : "M1-H1";
    questions.push_back(
        {{"a", a}, {"b", b}, {"demo", demo + ".demo"}, {"preferred", "A"}, {"reached", true}});
  }
  std::ofstream(dir + "/active/active.json") << json{
      {"format", "sensei-active"},
      {"version", 1},
      {"scene", "mycube"},
      {"scene_hash", hash},
      {"questions", questions}}.dump(2);
  return scene_file;
}

TEST(ExperimentOnAUserScene, FixedSetTrialsLearnOnTheGivenSceneFile) {
  const std::string dir = scratch() + "/user-scene";
  const std::string scene_file = user_active_run(dir);
  const RunResult r = run("experiment active --scene " + scene_file + " --from-active " + dir +
                          "/active --trials 2 --samples 5 --seed 1 --out " + dir + "/exp");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json trials = json::parse(slurp(dir + "/exp/trials.json"))["trials"];
  ASSERT_EQ(trials.size(), 2u) << trials.dump(1);
  for (const auto& row : trials) {
    EXPECT_EQ(row["status"], "finished") << row.dump(1);
    EXPECT_TRUE(row["learning_error"].is_null()) << row.dump(1);
    EXPECT_TRUE(row["sensitivities"]["L1"].is_number()) << row.dump(1);
  }
}

TEST(ExperimentOnAUserScene, TrialsWhoseLearningFailsAreTabledWithoutValues) {
  const std::string dir = scratch() + "/user-scene-broken";
  const std::string scene_file = user_active_run(dir);
  // Every recording cut to its header: the fixed set still answers, the learning fails.
  for (const auto& e : fs::directory_iterator(dir + "/active/demos")) {
    std::istringstream lines(slurp(e.path().string()));
    std::string header;
    std::getline(lines, header);
    std::ofstream(e.path()) << header << "\n";
  }
  const RunResult r = run("experiment active --scene " + scene_file + " --from-active " + dir +
                          "/active --trials 2 --samples 5 --seed 1 --out " + dir + "/exp");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json trials = json::parse(slurp(dir + "/exp/trials.json"))["trials"];
  ASSERT_EQ(trials.size(), 2u);
  for (const auto& row : trials) EXPECT_FALSE(row["learning_error"].is_null()) << row.dump(1);
}

}  // namespace
