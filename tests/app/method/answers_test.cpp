// The expert's answers by name (app/method/answers.hpp): read from an active run, turned into
// the learner's constraints, written back with their outcomes (in-process, milliseconds).
#include "sensei/app/method/answers.hpp"

#include <gtest/gtest.h>

#include "../../engine/test_scenes.hpp"
#include "sensei/engine/error.hpp"
#include "sensei/engine/scene_loader.hpp"

namespace sensei::app::method {
namespace {

using nlohmann::json;

TEST(Answers, EachOutcomeOfAQuestionIsAnAnswerButUndecided) {
  const auto a = named_answer(3, "C2", "D1", "A");
  ASSERT_TRUE(a);
  EXPECT_EQ(a->less, "C2");
  EXPECT_EQ(a->more, "D1");
  EXPECT_FALSE(a->tie);
  EXPECT_EQ(a->label, "question 3: C2 below D1");
  const auto b = named_answer(4, "C2", "D1", "B");
  ASSERT_TRUE(b);
  EXPECT_EQ(b->less, "D1");
  EXPECT_EQ(b->label, "question 4: D1 below C2");
  const auto tie = named_answer(5, "A1", "A2", "tie");
  ASSERT_TRUE(tie);
  EXPECT_TRUE(tie->tie);
  EXPECT_EQ(tie->label, "question 5: A1 ties A2");
  EXPECT_FALSE(named_answer(6, "A1", "B1", "undecided"));
  EXPECT_THROW(named_answer(7, "A1", "B1", "maybe"), std::invalid_argument);
}

TEST(Answers, AnActiveRunsPairsAreItsAnswersInTheOrderAsked) {
  const json active = {{"pairs",
                        {{{"a", "L1"}, {"b", "M1"}, {"preferred", "A"}},
                         {{"a", "M1"}, {"b", "H1"}, {"preferred", "undecided"}},
                         {{"a", "H1"}, {"b", "M2"}, {"preferred", "B"}}}}};
  const auto answers = answers_of_active_run(active, "run/active.json");
  ASSERT_EQ(answers.size(), 2u);
  EXPECT_EQ(answers[0].label, "question 1: L1 below M1");
  EXPECT_EQ(answers[1].label, "question 3: M2 below H1");
  try {
    answers_of_active_run({{"pairs", {{{"a", "L1"}, {"b", "M1"}, {"preferred", "?"}}}}}, "x.json");
    ADD_FAILURE() << "no error";
  } catch (const engine::InputError& e) {
    EXPECT_EQ(e.file(), "x.json");
    EXPECT_EQ(e.field(), "pairs[0].preferred");
  }
  EXPECT_THROW(answers_of_active_run(json::object(), "x.json"), engine::InputError);
}

TEST(Answers, SceneAnswersNameTheSceneObjectsAndOutcomesComeBackByName) {
  const engine::Scene scene = engine::load_scene(engine::testing::bundled("scenes/cube6.json"));
  const std::vector<NamedAnswer> named = {{"M1", "L1", false, "question 1: M1 below L1"},
                                          {"H1", "H2", true, "question 2: H1 ties H2"}};
  const auto answers = scene_answers(named, scene);
  ASSERT_EQ(answers.size(), 2u);
  EXPECT_EQ(answers[0].less, scene.object_index("M1"));
  EXPECT_EQ(answers[0].more, scene.object_index("L1"));
  EXPECT_TRUE(answers[1].tie);
  EXPECT_EQ(answers[1].label, "question 2: H1 ties H2");
  try {
    scene_answers({{"M1", "X9", false, "question 9: M1 below X9"}}, scene);
    ADD_FAILURE() << "no error";
  } catch (const engine::InputError& e) {
    EXPECT_EQ(e.file(), "answers");
    EXPECT_NE(e.problem().find("no object \"X9\""), std::string::npos) << e.what();
  }
  learning::RecoveryResult result;
  learning::AnswerOutcome o;
  o.answer = answers[0];
  o.label = answers[0].label;
  o.status = learning::AnswerStatus::kContradicted;
  o.data_agrees = false;
  o.data_ratio = 0.5;
  result.answers.push_back(o);
  const json j = answers_json(result, scene);
  ASSERT_EQ(j.size(), 1u);
  EXPECT_EQ(j[0]["less"], "M1");
  EXPECT_EQ(j[0]["more"], "L1");
  EXPECT_EQ(j[0]["status"], "contradicted");
  EXPECT_EQ(j[0]["data_agrees"], false);
  EXPECT_EQ(j[0]["data_ratio"], 0.5);
  EXPECT_TRUE(j[0]["ratio"].is_null());
}

}  // namespace
}  // namespace sensei::app::method
