// What a run's answers and learned values contradict in a known ground truth (the verdict of
// `sensei demo`'s report), on a ring of eight slabs in four classes of our own.
#include <gtest/gtest.h>

#include <optional>
#include <string>
#include <vector>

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

#include "sensei/app/method/verdict.hpp"

namespace {

using sensei::app::method::NamedAnswer;

// A scene of eight objects A1, A2 ... D1, D2 with the truth 0.1, 0.3, 0.9, 2.7 per class.
sensei::engine::Scene ring() {
  sensei::engine::Scene scene;
  scene.name = "ring";
  for (const char c : std::string("ABCD")) {
    for (const char k : std::string("12")) {
      sensei::engine::DeformableObject o;
      o.name = std::string(1, c) + k;
      o.class_label = std::string(1, c);
      scene.objects.push_back(o);
    }
  }
  return scene;
}

const std::vector<double> kTruth = {0.1, 0.1, 0.3, 0.3, 0.9, 0.9, 2.7, 2.7};

TEST(Verdict, AnswersTheTruthContradictsAreNamedWithTheTruth) {
  const std::vector<NamedAnswer> answers = {{"A1", "B2", false, "question 1: A1 below B2"},
                                            {"C2", "B1", false, "question 2: C2 below B1"},
                                            {"A1", "A2", true, "question 3: A1 ties A2"},
                                            {"C1", "D1", true, "question 4: C1 ties D1"}};
  const auto against = sensei::app::method::answers_against_truth(ring(), kTruth, answers);
  ASSERT_EQ(against.size(), 2u);
  EXPECT_EQ(against[0], "question 2: C2 below B1 (truth 0.9 and 0.3)");
  EXPECT_EQ(against[1], "question 4: C1 ties D1 (truth 0.9 and 2.7)");
  EXPECT_TRUE(sensei::app::method::answers_against_truth(ring(), kTruth, {answers[0]}).empty());
}

TEST(Verdict, EveryObjectOfALowerClassMustBeLearnedStrictlyBelowEveryObjectOfAHigherOne) {
  std::vector<std::optional<double>> learned = {0.1, 0.1, 0.5, 0.6, 2.0, 2.0, 9.0, 9.0};
  EXPECT_TRUE(sensei::app::method::order_against_truth(ring(), kTruth, learned).empty());
  // Equal values within a class are fine; equal across classes are not (strictly below).
  learned[4] = 0.6;  // C1 = B2
  auto order = sensei::app::method::order_against_truth(ring(), kTruth, learned);
  ASSERT_EQ(order.size(), 1u);
  EXPECT_EQ(order[0], "C1 0.6 not above B2 0.6 (truth 0.9 > 0.3)");
  // The report in the words: C2 at the lower bound, B2 at the upper.
  learned = {0.1, 0.1, 3.38, 1000.0, 61.5, 0.1, 1000.0, 1000.0};
  order = sensei::app::method::order_against_truth(ring(), kTruth, learned, 3);
  ASSERT_EQ(order.size(), 4u);
  EXPECT_EQ(order.back().rfind("... and ", 0), 0u) << order.back();
  // Not identified is a disagreement too.
  learned = {0.1, 0.1, 0.5, 0.6, 2.0, 2.0, 9.0, std::nullopt};
  order = sensei::app::method::order_against_truth(ring(), kTruth, learned);
  ASSERT_EQ(order.size(), 1u);
  EXPECT_EQ(order[0], "D2 not identified");
}

TEST(Verdict, TruthProblemsNameAnswersOrderAndBehaviour) {
  using nlohmann::json;
  const json active = {{"pairs",
                        {{{"a", "B1"}, {"b", "C2"}, {"preferred", "B"}},
                         {{"a", "A1"}, {"b", "B1"}, {"preferred", "A"}}}},
                       {"sensitivities_file", "s.json"}};
  sensei::app::pipeline::LearnedValues values;
  values.learned = {0.1, 0.1, 0.5, 0.6, 2.0, 2.0, 9.0, 9.0};
  std::vector<sensei::app::pipeline::TaskRun> runs(2);
  runs[0].id = "01-B1-C2";
  runs[0].solved = true;
  runs[0].strict.ok = false;
  runs[0].strict.problem = "the plan deforms C2, the demonstration does not";
  runs[1].solved = true;
  runs[1].strict.ok = true;
  json problems = sensei::app::pipeline::truth_problems(ring(), kTruth, active, values, runs);
  ASSERT_EQ(problems.size(), 2u) << problems.dump(1);
  EXPECT_EQ(problems[0],
            "1 of the expert's answers disagree with the ground truth: question 1: C2 below B1 "
            "(truth 0.9 and 0.3)");
  EXPECT_EQ(problems[1],
            "1 of 2 plans do not keep their demonstration's behaviour (strict rule): 01-B1-C2: "
            "the plan deforms C2, the demonstration does not");
  values.learned[0] = 1.0;  // A1 above B1 and B2
  problems = sensei::app::pipeline::truth_problems(ring(), kTruth, active, values, runs);
  ASSERT_EQ(problems.size(), 3u);
  EXPECT_EQ(problems[1].get<std::string>().rfind(
                "the learned values do not order the objects like the ground truth: B1 0.5 not "
                "above A1 1",
                0),
            0u)
      << problems[1];
}

}  // namespace
