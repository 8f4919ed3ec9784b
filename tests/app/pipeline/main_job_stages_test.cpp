// The main job's stages on hand-built inputs (in-process, milliseconds): its option checks, the
// active stage's options, the problems that make a run fail, the seconds table and the values
// the plans use.
#include <gtest/gtest.h>

#include <limits>
#include <sstream>

#include "../../engine/test_scenes.hpp"
#include "sensei/app/option_error.hpp"
#include "sensei/app/pipeline/main_job_stages.hpp"

#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "sensei/app/assets.hpp"
#include "sensei/app/capture/recording.hpp"
#include "sensei/app/exit_code.hpp"
#include "sensei/app/method/experts.hpp"
#include "sensei/app/method/learning_run.hpp"
#include "sensei/app/method/truth_evaluation.hpp"
#include "sensei/app/number_format.hpp"
#include "sensei/app/pipeline/active_run.hpp"
#include "sensei/app/pipeline/comparison_views.hpp"
#include "sensei/app/render_options.hpp"
#include "sensei/app/version.hpp"
#include "sensei/app/wall_clock.hpp"
#include "sensei/engine/deformation_cost.hpp"
#include "sensei/engine/error.hpp"
#include "sensei/engine/path.hpp"
#include "sensei/engine/scene_loader.hpp"
#include "sensei/engine/sensitivities.hpp"
#include "sensei/engine/task.hpp"
#include "sensei/engine/voxel_model.hpp"
#include "sensei/planning/planner.hpp"

namespace sensei::app::pipeline {
using method::LearnOptions;
namespace {

// The option a check refuses, or "" when it passes.
std::string refused_option(const PipelineOptions& o) {
  try {
    check_pipeline_options(o);
  } catch (const OptionError& e) {
    return e.option();
  }
  return "";
}

TEST(MainJobStages, OptionChecksNameTheOption) {
  EXPECT_EQ(refused_option(PipelineOptions{}), "");
  PipelineOptions o;
  o.samples = 0;
  EXPECT_EQ(refused_option(o), "samples");
  o = PipelineOptions{};
  o.plan_margin = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(refused_option(o), "plan_margin");
  o = PipelineOptions{};
  o.out.clear();
  EXPECT_EQ(refused_option(o), "out");
  o = PipelineOptions{};
  o.min_voxels = -1;
  EXPECT_EQ(refused_option(o), "min_voxels");
  o = PipelineOptions{};
  o.features = "sims";
  EXPECT_EQ(refused_option(o), "features");
}

TEST(MainJobStages, TheActiveStageRunsTheOracleWithTheJobsBudgets) {
  PipelineOptions o;
  o.scene = "my-scene.json";
  o.seed = 9;
  o.samples = 7;
  o.plan_time = 12.5;
  o.plan_iterations = 321;
  o.oracle_restarts = 2;
  o.refine = 40;
  o.features = "sim";
  const ActiveOptions a = active_options(o, "run/active");
  EXPECT_EQ(a.scene, "my-scene.json");
  EXPECT_EQ(a.expert, "oracle");
  EXPECT_EQ(a.out, "run/active");
  EXPECT_EQ(a.seed, 9u);
  EXPECT_EQ(a.samples, 7);
  EXPECT_EQ(a.plan_time, 12.5);
  EXPECT_EQ(a.plan_iterations, 321u);
  EXPECT_EQ(a.oracle_restarts, 2);
  EXPECT_EQ(a.refine, 40u);
  EXPECT_EQ(a.features, "sim");
  EXPECT_EQ(a.progress_prefix, "sensei demo: [1/4] active");
}

TEST(MainJobStages, ProblemsSayWhyARunIsNotOk) {
  json active = {{"learning_error", nullptr}};
  EXPECT_TRUE(pipeline_problems(active, true, 5, 5).empty());
  active["learning_error"] = "NLopt failed";
  const json problems = pipeline_problems(active, false, 3, 5);
  ASSERT_EQ(problems.size(), 3u);
  EXPECT_NE(problems[0].get<std::string>().find("ranking is incomplete"), std::string::npos);
  EXPECT_EQ(problems[1], "learning failed: NLopt failed");
  EXPECT_EQ(problems[2].get<std::string>().rfind("2 of 5 tasks have no plan", 0), 0u);
}

TEST(MainJobStages, AnswersTheDemonstrationsContradictAreAProblemTheReportNames) {
  json active = {{"learning_error", nullptr},
                 {"contradicted_answers", {"question 8: C2 below B1"}},
                 {"answers",
                  {{{"label", "question 1: B1 below C2"},
                    {"status", "held"},
                    {"binding", true},
                    {"data_agrees", false},
                    {"data_ratio", 0.0001},
                    {"ratio", 1.1}},
                   {{"label", "question 2: B2 below C2"},
                    {"status", "held"},
                    {"binding", false},
                    {"data_agrees", true},
                    {"data_ratio", 30.0},
                    {"ratio", 30.0}},
                   {{"label", "question 8: C2 below B1"},
                    {"status", "contradicted"},
                    {"binding", false},
                    {"data_agrees", false},
                    {"data_ratio", 0.0001},
                    {"ratio", nullptr}}}}};
  const json problems = pipeline_problems(active, true, 5, 5);
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].get<std::string>().find("contradict 1 of the expert's answers"),
            std::string::npos)
      << problems[0];
  EXPECT_NE(problems[0].get<std::string>().find("\"question 8: C2 below B1\""), std::string::npos);
  const std::string md = answers_markdown(active, 0.1);
  EXPECT_NE(md.find("The expert's 3 answers are constraints of learning (an answered pair at "
                    "least 10 % apart"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("2 hold in the learned values, 1 of them only by the constraint"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("left out: **question 8: C2 below B1**."), std::string::npos) << md;
  EXPECT_NE(md.find("| question 1: B1 below C2 | held, at its margin | 1.1 | 0.0001 (against "
                    "the answer) |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| question 8: C2 below B1 | **contradicted** | - |"), std::string::npos) << md;
  // No answers (learning failed, or a run of an older binary): nothing to say.
  EXPECT_EQ(answers_markdown(json{{"answers", nullptr}}, 0.1), "");
  active["contradicted_answers"] = json::array();
  EXPECT_TRUE(pipeline_problems(active, true, 5, 5).empty());
  EXPECT_NE(answers_markdown(active, 0.1).find("left out: none."), std::string::npos);
}

TEST(MainJobStages, SecondsTableAndSummaryAgree) {
  std::ostringstream r;
  const json seconds = seconds_table(r, {{"active", 12.34}, {"planning", 5.0}}, 17.5, 3.0, 9.0);
  EXPECT_EQ(seconds["active"], 12.34);
  EXPECT_EQ(seconds["planning"], 5.0);
  EXPECT_EQ(seconds["total"], 17.5);
  const std::string text = r.str();
  EXPECT_NE(text.find("| active | 12.3 |"), std::string::npos);
  EXPECT_NE(text.find("| planning | 5.0 |"), std::string::npos);
  EXPECT_NE(text.find("| total | 17.5 |"), std::string::npos);
  EXPECT_EQ(class_costs({"L", "H"}, {1.5, 20.0}), (json{{"L", 1.5}, {"H", 20.0}}));
  EXPECT_EQ(relative("/a/b/c/d.png", "/a/b"), "c/d.png");
}

TEST(MainJobStages, ObjectsWithoutALearnedValueArePlannedWithTheUpperBound) {
  nlohmann::json s = engine::testing::minimal_scene_json();
  s["objects"] = {engine::testing::box_object("A", {-0.3, 0, 0}, {0.2, 0.2, 0.2}, 1.0),
                  engine::testing::box_object("B", {0.3, 0, 0}, {0.2, 0.2, 0.2}, 5.0)};
  const engine::Scene scene = engine::testing::load_scene_json(s, "stages.json");
  const std::string file = engine::testing::write_temp_file(
      "learned.json",
      R"({"format": "sensei-sensitivities", "version": 1, "sensitivities": {"A": 3.5}})");
  const LearnedValues v = learned_values({{"sensitivities_file", file}}, scene, {"A", "B"});
  EXPECT_EQ(v.s_origin, file);
  ASSERT_EQ(v.learned.size(), 2u);
  EXPECT_EQ(v.learned[0], 3.5);
  EXPECT_FALSE(v.learned[1].has_value());
  EXPECT_EQ(v.s_plan, (std::vector<double>{3.5, v.fill}));
  EXPECT_EQ(v.fill, LearnOptions{}.upper);
  ASSERT_EQ(v.notes.size(), 1u);
  EXPECT_EQ(v.notes[0].get<std::string>().rfind("B has no recovered value", 0), 0u);
  // No sensitivities file (learning failed): every object gets the bound.
  const LearnedValues none = learned_values(json::object(), scene, {"A", "B"});
  EXPECT_EQ(none.s_origin, "none");
  EXPECT_EQ(none.s_plan, (std::vector<double>{none.fill, none.fill}));
}

}  // namespace
}  // namespace sensei::app::pipeline
