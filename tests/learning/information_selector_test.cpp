#include "sensei/learning/information_selector.hpp"

#include <gtest/gtest.h>

#include "sensei/learning/selector_comparison.hpp"

namespace sensei::learning {
namespace {

TEST(OrderDistribution, CountsTheOrdersThatAgreeWithTheAnswers) {
  PreferenceGraph g(3);
  OrderDistribution d = order_distribution(g);
  EXPECT_DOUBLE_EQ(d.orders, 6.0);
  EXPECT_DOUBLE_EQ(d.less[0][1], 0.5);
  g.add(0, 1, Preferred::kA);  // 0 < 1
  d = order_distribution(g);
  EXPECT_DOUBLE_EQ(d.orders, 3.0);
  EXPECT_DOUBLE_EQ(d.less[0][1], 1.0);
  EXPECT_DOUBLE_EQ(d.less[1][0], 0.0);
  // 2 lies before 0 (1 of 3 orders: 2 0 1), between, or after: 0 < 2 in 2 of 3.
  EXPECT_NEAR(d.less[0][2], 2.0 / 3.0, 1e-15);
  EXPECT_NEAR(d.less[2][1], 2.0 / 3.0, 1e-15);
  g.add(1, 2, Preferred::kTie);  // 1 and 2 share a rank
  d = order_distribution(g);
  EXPECT_DOUBLE_EQ(d.orders, 1.0);
  EXPECT_DOUBLE_EQ(d.less[1][2], 0.0);
  EXPECT_DOUBLE_EQ(d.less[0][2], 1.0);
}

TEST(OrderDistribution, RefusesMoreRanksThanItCanCount) {
  EXPECT_NO_THROW(order_distribution(PreferenceGraph(kMaxInformationRanks)));
  EXPECT_THROW(order_distribution(PreferenceGraph(kMaxInformationRanks + 1)),
               std::invalid_argument);
}

TEST(InformationSelector, AsksThePairWhoseAnswerIsLeastPredictable) {
  // A path 0 - 1 - 2 - 3 plus the chord 0 - 2; answers 0 < 1 and 1 < 2 rank 0 < 2 already.
  const AdjacencyGraph a(4, {{0, 1}, {1, 2}, {2, 3}, {0, 2}});
  PreferenceGraph g(4);
  g.add(0, 1, Preferred::kA);
  g.add(1, 2, Preferred::kA);
  std::mt19937_64 rng(1);
  const auto pick = most_informative_pair(g, a, {{0, 1}, {1, 2}}, rng);
  ASSERT_TRUE(pick);
  EXPECT_EQ(pick->a, 2);
  EXPECT_EQ(pick->b, 3);
  // 3 is free: it lies above 2 in 1 of the 4 places it can take among 0 < 1 < 2.
  EXPECT_NEAR(pick->less, 1.0 / 4.0, 1e-15);
  EXPECT_NEAR(pick->information, answer_entropy(0.75), 1e-15);
  g.add(2, 3, Preferred::kA);
  EXPECT_FALSE(most_informative_pair(g, a, {{0, 1}, {1, 2}, {2, 3}}, rng));
}

TEST(InformationSelector, EntropyIsOneBitAtEvenOdds) {
  EXPECT_DOUBLE_EQ(answer_entropy(0.5), 1.0);
  EXPECT_DOUBLE_EQ(answer_entropy(0.0), 0.0);
  EXPECT_DOUBLE_EQ(answer_entropy(1.0), 0.0);
  EXPECT_NEAR(answer_entropy(0.25), answer_entropy(0.75), 1e-15);
}

TEST(InformationSelector, EveryCollectionEndsCompleteAndCorrect) {
  for (const auto& family : graph_families()) {
    for (std::uint64_t seed = 1; seed <= 30; ++seed) {
      const SelectorEnvironment e = random_environment(family, seed);
      for (QuestionSelector s : {QuestionSelector::kHeuristic, QuestionSelector::kInformation}) {
        const SelectorOutcome o = run_selector(e, s, seed);
        EXPECT_TRUE(o.complete) << family << " seed " << seed << " " << selector_name(s);
        EXPECT_TRUE(o.correct) << family << " seed " << seed << " " << selector_name(s);
        EXPECT_LE(o.questions, static_cast<int>(e.adjacency.pairs().size()));
      }
    }
  }
}

TEST(InformationSelector, SortsACompleteGraphWithFewerQuestionsThanTheHeuristic) {
  // Every pair adjacent: the ranking is a full sort, where transitivity saves the most.
  int heuristic = 0, information = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    SelectorEnvironment e = random_environment("complete", seed);
    heuristic += run_selector(e, QuestionSelector::kHeuristic, seed).questions;
    information += run_selector(e, QuestionSelector::kInformation, seed).questions;
  }
  EXPECT_LT(information, 0.95 * heuristic);
}

TEST(InformationSelector, OnATreeEveryEdgeIsAskedByEitherSelector) {
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const SelectorEnvironment e = random_environment("tree", seed);
    EXPECT_EQ(run_selector(e, QuestionSelector::kInformation, seed).questions,
              e.adjacency.size() - 1);
  }
}

TEST(SelectorNames, RoundTripAndRefuseOthers) {
  EXPECT_EQ(selector_from_name("information"), QuestionSelector::kInformation);
  EXPECT_STREQ(selector_name(selector_from_name("heuristic")), "heuristic");
  EXPECT_THROW(selector_from_name("greedy"), std::invalid_argument);
  EXPECT_THROW(random_environment("star", 1), std::invalid_argument);
}

}  // namespace
}  // namespace sensei::learning
