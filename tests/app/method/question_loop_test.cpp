// The question loop of active learning (app/method/question_loop.hpp) on hand-built inputs: a
// scene of four boxes, an adjacency chain, task draws that can fail, and an expert that answers
// from given features without any simulation (in-process, milliseconds).
#include "sensei/app/method/question_loop.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "../../engine/test_scenes.hpp"
#include "sensei/engine/error.hpp"

namespace sensei::app::method {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Four 10 cm boxes A, B, C, D in a row (sensitivities 1, 2, 4, 8), adjacent in that order.
engine::Scene four_boxes() {
  json scene = engine::testing::minimal_scene_json();
  scene["objects"] = json::array();
  const char* names[] = {"A", "B", "C", "D"};
  for (int i = 0; i < 4; ++i) {
    scene["objects"].push_back(
        engine::testing::box_object(names[i], Eigen::Vector3d(-0.3 + 0.2 * i, 0, 0),
                                    Eigen::Vector3d(0.1, 0.1, 0.1), std::pow(2.0, i)));
  }
  return engine::testing::load_scene_json(scene, "four_boxes.json");
}

learning::GeneratedTask task_of(const engine::Scene& scene, int a, int b, std::uint64_t seed) {
  learning::GeneratedTask generated;
  generated.task.name =
      scene.objects[a].name + "-" + scene.objects[b].name + "-" + std::to_string(seed % 1000);
  generated.task.scene = scene.name;
  generated.task.pair = {scene.objects[a].name, scene.objects[b].name};
  generated.task.start.position = Eigen::Vector3d(0, 0.5, 0);
  generated.task.target = Eigen::Vector3d(0, 0.2, 0);
  generated.tries = 1;
  return generated;
}

// Answers every task with the features a table gives for its pair: the less sensitive object
// of the pair deformed, unless the pair is listed as tying.
class TableExpert : public Expert {
 public:
  TableExpert(const engine::Scene& scene, std::set<std::pair<std::string, std::string>> ties)
      : scene_(scene), ties_(std::move(ties)) {}
  std::string name() const override { return "table"; }
  ExpertResult demonstrate(const engine::DemonstrationTask& task, const std::string& out,
                           const std::string&, int question) override {
    questions.push_back(question);
    ExpertResult result;
    result.demo_file = out;
    result.demo.complete = true;
    result.demo.reached = true;
    for (const auto& o : scene_.objects) result.demo.voxel_features[o.name] = 0.0;
    const bool tie = ties_.count(task.pair) > 0;
    const double sa = scene_.objects[scene_.object_index(task.pair.first)].sensitivity.value();
    const double sb = scene_.objects[scene_.object_index(task.pair.second)].sensitivity.value();
    result.demo.voxel_features[task.pair.first] = tie ? 1e-6 : (sa < sb ? 2e-6 : 1e-7);
    result.demo.voxel_features[task.pair.second] = tie ? 1e-6 : (sa < sb ? 1e-7 : 2e-6);
    return result;
  }
  std::vector<int> questions;

 private:
  const engine::Scene& scene_;
  std::set<std::pair<std::string, std::string>> ties_;
};

struct LoopRun {
  QuestionLoopSettings settings;
  std::vector<std::string> lines;
  ProgressLine progress;
  explicit LoopRun(const std::string& name) {
    const fs::path dir = fs::path(engine::testing::temp_dir()) / name;
    fs::remove_all(dir);
    fs::create_directories(dir / "tasks");
    fs::create_directories(dir / "demos");
    settings.tasks_dir = (dir / "tasks").string();
    settings.demos_dir = (dir / "demos").string();
    progress = [this](const std::string& line) { lines.push_back(line); };
  }
};

learning::DemonstrationCollector chain_collector() {
  learning::CollectionOptions options;
  options.conservative = true;  // every adjacent pair once, in order
  return learning::DemonstrationCollector(learning::AdjacencyGraph(4, {{0, 1}, {1, 2}, {2, 3}}),
                                          options);
}

TEST(QuestionLoop, EveryAnswerRanksThePairAndIsWrittenDown) {
  const engine::Scene scene = four_boxes();
  LoopRun run("loop_answers");
  TableExpert expert(scene, {});
  auto collector = chain_collector();
  const TaskDraw draw = [&](int a, int b, std::uint64_t seed) {
    return task_of(scene, a, b, seed);
  };
  const QuestionLoopResult result =
      ask_questions(collector, scene, draw, expert, run.settings, run.progress);
  EXPECT_EQ(expert.questions, (std::vector<int>{1, 2, 3}));
  ASSERT_EQ(result.questions.size(), 3u);
  EXPECT_TRUE(collector.ranking().complete);
  EXPECT_TRUE(result.undecided.empty());
  EXPECT_TRUE(result.untestable.empty());
  EXPECT_EQ(result.reused, 0);
  ASSERT_EQ(collector.asked().size(), 3u);
  for (const auto& asked : collector.asked()) EXPECT_EQ(asked.outcome, learning::Preferred::kA);
  EXPECT_EQ(result.questions[0]["a"], "A");
  EXPECT_EQ(result.questions[0]["preferred"], "A");
  EXPECT_EQ(result.questions[1]["demo"], result.demo_files[1]);
  EXPECT_EQ(fs::path(result.demo_files[1]).filename(), "02-B-C.demo");
  // Each task is a file, and progress.json holds every answer after the last one.
  for (const auto& q : result.questions) EXPECT_TRUE(fs::exists(q["task"].get<std::string>()));
  std::ifstream in(fs::path(run.settings.demos_dir).parent_path() / "progress.json");
  const json progress = json::parse(in);
  EXPECT_EQ(progress["format"], "sensei-active-progress");
  EXPECT_EQ(progress["questions"], result.questions);
  EXPECT_NE(run.lines[1].find("asking the table"), std::string::npos) << run.lines[1];
}

TEST(QuestionLoop, APairThatTiesIsAskedOnNewTasksAndThenLeftUndecided) {
  const engine::Scene scene = four_boxes();
  LoopRun run("loop_ties");
  run.settings.tie_tries = 2;
  TableExpert expert(scene, {{"B", "C"}});
  auto collector = chain_collector();
  std::vector<std::uint64_t> seeds;
  const TaskDraw draw = [&](int a, int b, std::uint64_t seed) {
    seeds.push_back(seed);
    return task_of(scene, a, b, seed);
  };
  const QuestionLoopResult result =
      ask_questions(collector, scene, draw, expert, run.settings, run.progress);
  ASSERT_EQ(result.questions.size(), 4u);  // A-B, B-C twice, C-D
  EXPECT_EQ(result.questions[2]["try"], 2);
  EXPECT_EQ(fs::path(result.demo_files[2]).filename(), "02-B-C-try2.demo");
  EXPECT_NE(seeds[1], seeds[2]);  // each try its own task
  ASSERT_EQ(result.undecided.size(), 1u);
  EXPECT_EQ(result.undecided[0], std::make_pair(1, 2));
  EXPECT_EQ(collector.asked()[1].outcome, learning::Preferred::kUndecided);
  EXPECT_FALSE(collector.ranking().complete);
}

TEST(QuestionLoop, APairWithoutATaskIsUntestableAndTheRunGoesOn) {
  const engine::Scene scene = four_boxes();
  LoopRun run("loop_untestable");
  TableExpert expert(scene, {});
  auto collector = chain_collector();
  std::map<std::pair<int, int>, int> draws;
  const TaskDraw draw = [&](int a, int b, std::uint64_t seed) {
    const int k = ++draws[{a, b}];
    if (a == 1 && b == 2) throw engine::InputError("", "", "no target in the cavity");
    if (a == 2 && b == 3 && k == 1) throw engine::InputError("", "", "unlucky draw");
    return task_of(scene, a, b, seed);
  };
  const QuestionLoopResult result =
      ask_questions(collector, scene, draw, expert, run.settings, run.progress);
  EXPECT_EQ((draws[{1, 2}]), kTaskDraws);
  EXPECT_EQ((draws[{2, 3}]), 2);  // the second draw found a task
  ASSERT_EQ(result.untestable.size(), 1u);
  EXPECT_EQ(result.untestable[0].a, 1);
  EXPECT_NE(result.untestable[0].reason.find("no target in the cavity"), std::string::npos);
  EXPECT_TRUE(result.undecided.empty());  // untestable, not undecided
  EXPECT_EQ(expert.questions, (std::vector<int>{1, 3}));
  EXPECT_EQ(result.questions.size(), 2u);
}

}  // namespace
}  // namespace sensei::app::method
