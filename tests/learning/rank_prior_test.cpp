// The rank prior of recovery (learning/recovery.hpp, "Rank prior") and the ranks it groups by
// (learning/answer_constraints.hpp, answer_ranks).

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "sensei/learning/answer_constraints.hpp"
#include "sensei/learning/recovery.hpp"

namespace sensei::learning {
namespace {

std::vector<Edge> strict_edges(const std::vector<std::pair<int, int>>& answers) {
  std::vector<Edge> edges;
  for (std::size_t k = 0; k < answers.size(); ++k) {
    const auto [a, b] = answers[k];
    for (const auto& e : answer_edges({a, b, false, ""}, static_cast<int>(k), a, b, 0.1, 0.01))
      edges.push_back(e);
  }
  return edges;
}

TEST(AnswerRanks, AreTheLongestChainOfAnswersEndingAtEachObject) {
  // 0 < 1 < 2 < 3 and 4 < 3, 5 untouched.
  const auto ranks = answer_ranks(strict_edges({{0, 1}, {1, 2}, {2, 3}, {4, 3}}), 6);
  EXPECT_EQ(ranks, (std::vector<int>{0, 1, 2, 3, 0, -1}));
  // A tie adds no rank: 0 < 1, 1 = 2.
  std::vector<Edge> edges = strict_edges({{0, 1}});
  for (const auto& e : answer_edges({1, 2, true, ""}, 1, 1, 2, 0.1, 0.01)) edges.push_back(e);
  EXPECT_EQ(answer_ranks(edges, 3), (std::vector<int>{0, 1, -1}));
  EXPECT_THROW(answer_ranks(strict_edges({{0, 1}, {1, 0}}), 2), std::invalid_argument);
  EXPECT_THROW(answer_ranks(strict_edges({{0, 3}}), 2), std::invalid_argument);
}

TEST(RankPrior, GradientMatchesFiniteDifferences) {
  RecoveryProblem problem;
  problem.objects = {0, 1, 2, 3, 4};
  problem.rank_groups = {{0, 2}, {1, 3, 4}};
  const std::vector<double> s = {0.3, 40.0, 2.0, 7.0, 900.0};
  std::vector<double> gradient(s.size(), 0.0);
  const double f = rank_penalty(problem, s, 0.5, &gradient);
  EXPECT_GT(f, 0.0);
  for (std::size_t i = 0; i < s.size(); ++i) {
    std::vector<double> up = s, down = s;
    const double h = 1e-6 * s[i];
    up[i] += h;
    down[i] -= h;
    const double numeric =
        (rank_penalty(problem, up, 0.5, nullptr) - rank_penalty(problem, down, 0.5, nullptr)) /
        (2 * h);
    EXPECT_NEAR(gradient[i], numeric, 1e-6 * std::max(1.0, std::abs(numeric))) << i;
  }
  // Scale-free: multiplying every value leaves it unchanged; weight 0 or no groups: nothing.
  std::vector<double> scaled = s;
  for (double& v : scaled) v *= 13.0;
  EXPECT_NEAR(rank_penalty(problem, scaled, 0.5, nullptr), f, 1e-12);
  EXPECT_EQ(rank_penalty(problem, s, 0.0, nullptr), 0.0);
  problem.rank_groups.clear();
  EXPECT_EQ(rank_penalty(problem, s, 0.5, nullptr), 0.0);
}

// A ring of eight objects in four classes, A1 B1 C1 D1 A2 B2 C2 D2 (indices 0-7), each adjacent to
// its neighbours. Within each chain (A1-B1, B1-C1, C1-D1 and the same for the second) a
// demonstration deforms mostly the less sensitive object and two alternatives it did not take
// (as plan rounds find them) hold the ratio of the two between 2.5 and 5. The chains meet at
// A2-D1 and A1-D2. A2-D1 is demonstrated by deforming A2 alone, with samples that also deform D1:
// that pushes D1 up and A2 down, bounding S_D1 / S_A2 from below only; A1-D2's demonstration
// deformed nothing (it is not among the sets). Nothing in the data sets one chain's level
// against the other's, and the answer A1 < D2 only keeps the second chain's top above the
// first chain's bottom.
std::vector<FeatureSet> ring_of_two_chains() {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<FeatureSet> sets;
  auto path = [](std::initializer_list<std::pair<int, double>> parts) {
    std::vector<double> v(8, 0.0);
    for (const auto& [i, x] : parts) v[i] = x;
    return v;
  };
  for (const auto& [a, b] :
       std::vector<std::pair<int, int>>{{0, 1}, {1, 2}, {2, 3}, {4, 5}, {5, 6}, {6, 7}}) {
    FeatureSet set;
    set.demo = path({{a, 0.5}, {b, 0.1}});
    for (int l = 0; l < 20; ++l) {
      set.samples.push_back(path({{a, 0.45 + 0.1 * u(rng)}, {b, 0.08 + 0.04 * u(rng)}}));
    }
    set.alternatives = {path({{a, 1.0}}), path({{b, 0.3}})};
    sets.push_back(set);
  }
  FeatureSet a2_d1;
  a2_d1.demo = path({{4, 0.5}});
  for (int l = 0; l < 20; ++l) {
    a2_d1.samples.push_back(path({{4, 0.4 + 0.2 * u(rng)}, {3, 0.05 * u(rng)}}));
  }
  sets.push_back(a2_d1);
  return sets;
}

std::vector<Answer> ring_answers() {
  std::vector<Answer> answers;
  for (const auto& [a, b] : std::vector<std::pair<int, int>>{
           {0, 1}, {1, 2}, {2, 3}, {4, 5}, {5, 6}, {6, 7}, {4, 3}, {0, 7}}) {
    answers.push_back({a, b, false, ""});
  }
  return answers;
}

// Every object of a lower class (index % 4) strictly below every object of a higher one.
bool ordered_by_class(const RecoveryResult& r) {
  for (int a = 0; a < 8; ++a) {
    for (int b = 0; b < 8; ++b) {
      if (a % 4 < b % 4 && !(*r.sensitivities[a] < *r.sensitivities[b])) return false;
    }
  }
  return true;
}

TEST(RankPrior, TwoChainsOfAnswersMeetingAtTheirEndsComeOutAtOneLevel) {
  const auto sets = ring_of_two_chains();
  const auto answers = ring_answers();
  RecoverySettings settings;
  const RecoveryResult without = recover(sets, 8, settings, {}, answers);
  // Without the prior the answers hold but the chains sit at different levels: some B above a C.
  EXPECT_FALSE(ordered_by_class(without));

  settings.rank_weight = 0.1;
  const RecoveryResult with = recover(sets, 8, settings, {}, answers);
  EXPECT_TRUE(ordered_by_class(with));

  for (const auto& o : with.answers) EXPECT_EQ(o.status, AnswerStatus::kHeld);
  // The data-only values are those without answers and without the prior.
  EXPECT_EQ(with.data_only, without.data_only);
  // Within a chain the ratios stay where the alternatives hold them (2.5 to 5, up to the
  // softness of their penalty).
  for (int k : {0, 1, 2, 4, 5, 6}) {
    const double ratio = *with.sensitivities[k + 1] / *with.sensitivities[k];
    EXPECT_GT(ratio, 2.4) << k;
    EXPECT_LT(ratio, 5.3) << k;
  }
}

TEST(RankPrior, WithoutAnswersChangesNothing) {
  const auto sets = ring_of_two_chains();
  RecoverySettings settings;
  const RecoveryResult plain = recover(sets, 8, settings);
  settings.rank_weight = 1.0;
  const RecoveryResult with = recover(sets, 8, settings);
  EXPECT_EQ(with.sensitivities, plain.sensitivities);
  EXPECT_EQ(with.evaluations, plain.evaluations);
}

TEST(RankPrior, ANegativeWeightIsRefused) {
  RecoverySettings settings;
  settings.rank_weight = -1.0;
  EXPECT_THROW(check_settings(settings), std::invalid_argument);
}

}  // namespace
}  // namespace sensei::learning
