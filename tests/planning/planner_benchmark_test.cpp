// The planner benchmark runs every configuration x task x seed and writes OMPL's benchmark log:
// its counts and fields must line up as OMPL's reader (ompl_benchmark_statistics.py) expects.
#include "sensei/planning/planner_benchmark.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "../engine/test_scenes.hpp"

namespace sensei::planning {
namespace {

using engine::testing::box_object;

// One wall with a seam-free face the probe must dent (1 cm voxels): a fast 5DoF problem.
struct OneWall {
  OneWall() {
    nlohmann::json scene = engine::testing::minimal_scene_json();
    scene["name"] = "one-wall";
    scene["workspace"] = {{"min", {-0.5, -0.5, -0.5}}, {"max", {0.5, 0.5, 0.5}}};
    scene["voxel_size"] = 0.01;
    scene["start"] = {{"position", {0.35, 0, 0}}, {"axis", {-1, 0, 0}}};
    scene["objects"] = {box_object("A", {-0.1, 0, 0}, {0.1, 0.3, 0.3}, 1.0)};
    model = std::make_unique<engine::VoxelModel>(
        engine::testing::load_scene_json(scene, "one-wall.json"));
    cost = std::make_unique<engine::DeformationCost>(*model);
    planning = std::make_unique<PlanningModel>(*cost);
    for (double y : {0.0, 0.05}) {
      engine::DemonstrationTask t;
      t.name = y == 0.0 ? "straight" : "aside";
      t.scene = "one-wall";
      t.start = model->scene().start;
      t.target = {0.0, y, 0.0};
      t.tolerance = 0.02;
      tasks.push_back(t);
    }
  }
  std::unique_ptr<engine::VoxelModel> model;
  std::unique_ptr<engine::DeformationCost> cost;
  std::unique_ptr<PlanningModel> planning;
  std::vector<engine::DemonstrationTask> tasks;
};

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

int leading_int(const std::string& line) {
  return std::stoi(line.substr(0, line.find(' ')));
}

TEST(PlannerBenchmark, EveryConfigurationTaskAndSeedRunsAndTheOmplLogLinesUp) {
  OneWall w;
  std::vector<PlannerConfig> planners(2);
  planners[0].name = "RRTstar_s1.1";
  planners[1].name = "RRTstar_s0.1";
  for (auto& p : planners) {
    p.settings.time_limit = 60.0;
    p.settings.max_iterations = 60;
  }
  planners[1].settings.rewire_factor = 0.1;
  std::size_t calls = 0;
  const std::vector<BenchmarkRun> runs =
      run_planner_benchmark(*w.planning, w.tasks, planners, {3, 4, 5}, {1.0},
                            [&](const BenchmarkRun&, std::size_t total) {
                              ++calls;
                              EXPECT_EQ(total, 12u);
                            });
  ASSERT_EQ(runs.size(), 12u);
  EXPECT_EQ(calls, 12u);
  int per_cell[2][2] = {{0, 0}, {0, 0}};
  for (const BenchmarkRun& r : runs) {
    ++per_cell[r.task][r.planner];
    EXPECT_EQ(r.result.seed, r.seed);
    EXPECT_EQ(r.result.iterations, 60u);
    EXPECT_GE(r.wall_s, r.result.time);
  }
  for (auto& row : per_cell) {
    for (int n : row) {
      EXPECT_EQ(n, 3);
    }
  }

  BenchmarkLogInfo info;
  info.experiment = "aside";
  info.version = "sensei version 0.1.0";
  info.host = "test";
  info.date = "2026-12-17T00:00:00Z";
  info.setup = "scene one-wall\ntask aside";
  info.first_seed = 3;
  info.time_limit = 60.0;
  std::ostringstream log;
  write_ompl_benchmark_log(log, info, planners, runs, 1);
  const std::vector<std::string> l = lines_of(log.str());
  ASSERT_GT(l.size(), 20u);
  EXPECT_EQ(l[0], "sensei version 0.1.0");
  EXPECT_EQ(l[1], "Experiment aside");
  EXPECT_EQ(l[2], "Running on test");
  std::size_t i = 4;
  ASSERT_EQ(l[i++], "<<<|");
  while (l[i] != "|>>>") ++i;
  ++i;
  ASSERT_EQ(l[i++], "<<<|");
  while (l[i] != "|>>>") ++i;
  ++i;
  EXPECT_EQ(l[i++], "3 is the random seed");
  EXPECT_EQ(l[i++], "60 seconds per run");
  ++i;  // MB per run
  EXPECT_EQ(l[i++], "3 runs per planner");
  ++i;  // seconds spent
  EXPECT_EQ(l[i++], "0 enum type");
  ASSERT_EQ(l[i++], "2 planners");
  for (const PlannerConfig& p : planners) {
    EXPECT_EQ(l[i++], p.name);
    const int common = leading_int(l[i++]);
    i += static_cast<std::size_t>(common);
    const int properties = leading_int(l[i]);
    EXPECT_NE(l[i++].find("properties for each run"), std::string::npos);
    i += static_cast<std::size_t>(properties);
    ASSERT_EQ(l[i++], "3 runs");
    for (int r = 0; r < 3; ++r) {
      const std::string& run = l[i++];
      // One "; "-terminated field per property, as OMPL's reader splits them.
      int fields = 0;
      for (std::size_t at = run.find("; "); at != std::string::npos; at = run.find("; ", at + 2))
        ++fields;
      EXPECT_EQ(fields, properties) << run;
    }
    EXPECT_EQ(l[i++], "2 progress properties for each run");
    i += 2;
    ASSERT_EQ(l[i++], "3 runs");
    for (int r = 0; r < 3; ++r) {
      const std::string& samples = l[i++];
      // Every sample is "time,cost," ended by ';'.
      if (!samples.empty()) {
        EXPECT_EQ(samples.back(), ';') << samples;
      }
    }
    EXPECT_EQ(l[i++], ".");
  }
  EXPECT_EQ(i, l.size());

  std::vector<PlannerConfig> bad = planners;
  bad[0].name = "has space";
  EXPECT_THROW(run_planner_benchmark(*w.planning, w.tasks, bad, {1}, {1.0}), std::invalid_argument);
  EXPECT_THROW(run_planner_benchmark(*w.planning, w.tasks, planners, {}, {1.0}),
               std::invalid_argument);
}

}  // namespace
}  // namespace sensei::planning
