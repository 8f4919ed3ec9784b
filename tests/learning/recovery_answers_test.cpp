// The expert's answers as constraints of recovery (learning/recovery.hpp, "Answers";
// learning/answer_constraints.hpp).

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "sensei/learning/answer_constraints.hpp"
#include "sensei/learning/bootstrap.hpp"
#include "sensei/learning/recovery.hpp"

namespace sensei::learning {
namespace {

// Demonstrations optimal under `truth`: per pair, 61 random trade-offs between deforming one
// object or the other; the cheapest under `truth` is the demonstration, the rest its samples.
std::vector<FeatureSet> optimal_answer_demos(const std::vector<double>& truth,
                                             const std::vector<std::pair<int, int>>& pairs,
                                             std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<FeatureSet> sets;
  for (const auto& [a, b] : pairs) {
    std::vector<std::vector<double>> paths;
    for (int l = 0; l < 61; ++l) {
      std::vector<double> v(truth.size(), 0.0);
      const double share = u(rng), amount = 0.5 + u(rng);
      v[a] = share * amount;
      v[b] = (1 - share) * amount;
      paths.push_back(v);
    }
    auto cost = [&](const std::vector<double>& v) {
      return std::inner_product(v.begin(), v.end(), truth.begin(), 0.0);
    };
    std::size_t best = 0;
    for (std::size_t l = 1; l < paths.size(); ++l) {
      if (cost(paths[l]) < cost(paths[best])) best = l;
    }
    FeatureSet set;
    set.demo = paths[best];
    for (std::size_t l = 0; l < paths.size(); ++l) {
      if (l != best) set.samples.push_back(paths[l]);
    }
    sets.push_back(set);
  }
  return sets;
}

// Exactly as the recovery states it: S_less * (1 + margin) <= S_more, or a tie within tolerance.
bool holds(const RecoveryResult& r, const Answer& a, const RecoverySettings& s) {
  const double less = *r.sensitivities[a.less], more = *r.sensitivities[a.more];
  if (a.tie) {
    const double f = 1.0 / (1.0 + s.tie_tolerance);
    return f * less <= more && f * more <= less;
  }
  return less * (1.0 + s.answer_margin) <= more;
}

bool within_bounds(const RecoveryResult& r, const RecoverySettings& s) {
  return std::all_of(r.sensitivities.begin(), r.sensitivities.end(),
                     [&](const auto& v) { return !v || (*v >= s.lower && *v <= s.upper); });
}

// Two objects; every demonstration deforms object 0 instead of object 1, so the data alone put
// S_0 far below S_1.
std::vector<FeatureSet> zero_below_one() {
  std::vector<FeatureSet> sets(3);
  for (int k = 0; k < 3; ++k) {
    sets[k].demo = {0.3 + 0.1 * k, 0.0};
    for (int l = 0; l < 20; ++l) sets[k].samples.push_back({0.05 * (l % 4), 0.1 + 0.01 * l});
  }
  return sets;
}

TEST(RecoveryAnswers, AnAnswerTheDataContradictHoldsOnlyWithTheConstraint) {
  const auto sets = zero_below_one();
  const RecoverySettings settings;
  const RecoveryResult free = recover(sets, 2, settings);
  ASSERT_TRUE(free.sensitivities[0] && free.sensitivities[1]);
  EXPECT_LT(*free.sensitivities[0], *free.sensitivities[1]);  // without: against the answer
  EXPECT_TRUE(free.answers.empty());
  EXPECT_TRUE(free.data_only.empty());

  const Answer answer{1, 0, false, "question 1: B below A"};
  const RecoveryResult r = recover(sets, 2, settings, {}, {answer});
  EXPECT_TRUE(holds(r, answer, settings))
      << *r.sensitivities[1] << " " << *r.sensitivities[0];  // with: as answered
  EXPECT_TRUE(within_bounds(r, settings));
  EXPECT_EQ(r.ranking, (std::vector<int>{1, 0}));
  ASSERT_EQ(r.answers.size(), 1u);
  const AnswerOutcome& o = r.answers[0];
  EXPECT_EQ(o.status, AnswerStatus::kHeld);
  EXPECT_EQ(o.label, "question 1: B below A");
  EXPECT_EQ(o.data_agrees, false);
  ASSERT_TRUE(o.data_ratio && o.ratio);
  EXPECT_LT(*o.data_ratio, 1.0);
  EXPECT_GE(*o.ratio, 1.1);
  EXPECT_TRUE(o.binding);  // the data pull the two together: the margin is all that is left
  EXPECT_TRUE(r.contradicted.empty());
  // The data-only values are the recovery without answers, bit for bit.
  EXPECT_EQ(r.data_only, free.sensitivities);
  // The constraint costs objective: the result is no better than the free optimum.
  EXPECT_GE(r.objective, free.objective);
  EXPECT_TRUE(std::any_of(r.notes.begin(), r.notes.end(), [](const std::string& n) {
    return n.find("\"question 1: B below A\" holds as a constraint") != std::string::npos;
  }));
}

TEST(RecoveryAnswers, AnswersTheDataAlreadyMeetChangeNothing) {
  const std::vector<double> truth = {0.2, 0.4, 0.8, 1.6};
  const std::vector<std::pair<int, int>> pairs = {{0, 1}, {1, 2}, {2, 3}, {0, 2}, {1, 3}};
  const auto sets = optimal_answer_demos(truth, pairs, 4);
  const RecoveryResult free = recover(sets, 4, RecoverySettings{}, pairs);
  ASSERT_EQ(free.ranking, (std::vector<int>{0, 1, 2, 3}));
  const std::vector<Answer> answers = {{0, 1, false, ""}, {1, 3, false, ""}};
  ASSERT_GE(*free.sensitivities[1], 1.1 * *free.sensitivities[0]);
  ASSERT_GE(*free.sensitivities[3], 1.1 * *free.sensitivities[1]);
  const RecoveryResult r = recover(sets, 4, RecoverySettings{}, pairs, answers);
  EXPECT_EQ(r.sensitivities, free.sensitivities);
  EXPECT_EQ(r.objective, free.objective);
  EXPECT_EQ(r.evaluations, free.evaluations);
  for (const auto& o : r.answers) {
    EXPECT_EQ(o.status, AnswerStatus::kHeld);
    EXPECT_EQ(o.data_agrees, true);
    EXPECT_FALSE(o.binding);
  }
  EXPECT_EQ(r.answers[1].label, "answer 1");
}

// Random problems over five objects with random (acyclic) answers that often disagree with the
// truth the demonstrations follow: every form and algorithm returns values that meet every
// answer exactly and lie within the bounds.
TEST(RecoveryAnswers, ARecoveryNeverOrdersTwoObjectsAgainstAnAnswer) {
  const std::vector<std::pair<int, int>> pairs = {{0, 1}, {1, 2}, {2, 3}, {3, 4},
                                                  {4, 0}, {0, 2}, {1, 3}, {2, 4}};
  int against_data = 0, checked = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    std::mt19937_64 rng(seed);
    std::vector<double> truth(5);
    for (double& t : truth) t = std::exp(std::uniform_real_distribution<double>(-2, 2)(rng));
    const auto sets = optimal_answer_demos(truth, pairs, seed);
    // Answers from random levels of the objects (equal levels: a tie), so they never contradict
    // each other, on random pairs.
    std::vector<int> level(5);
    for (int& l : level) l = static_cast<int>(rng() % 4);
    std::vector<Answer> answers;
    for (int k = 0; k < 5; ++k) {
      int i = static_cast<int>(rng() % 5), j = static_cast<int>(rng() % 5);
      if (i == j) continue;
      if (level[i] > level[j]) std::swap(i, j);
      answers.push_back({i, j, level[i] == level[j], ""});
    }
    for (auto form : {RecoveryForm::kRatio, RecoveryForm::kLogLikelihood}) {
      for (const char* algorithm : {"LD_MMA", "LD_SLSQP", "LD_LBFGS"}) {
        RecoverySettings s;
        s.form = form;
        s.algorithm = algorithm;
        s.l1 = form == RecoveryForm::kLogLikelihood ? 0.01 : 0.0;
        const RecoveryResult r = recover(sets, 5, s, pairs, answers);
        SCOPED_TRACE(testing::Message()
                     << "seed " << seed << " " << form_name(form) << " " << algorithm);
        EXPECT_TRUE(within_bounds(r, s));
        EXPECT_TRUE(r.contradicted.empty());
        for (std::size_t k = 0; k < answers.size(); ++k) {
          EXPECT_EQ(r.answers[k].status, AnswerStatus::kHeld);
          EXPECT_TRUE(holds(r, answers[k], s)) << "answer " << k;
          against_data += r.answers[k].data_agrees == false;
          ++checked;
        }
      }
    }
  }
  EXPECT_GT(against_data, checked / 10);  // the test does exercise answers the data contradict
}

TEST(RecoveryAnswers, EveryBootstrapDrawHonoursTheAnswers) {
  const auto sets = zero_below_one();
  const RecoverySettings settings;
  const Answer answer{1, 0, false, ""};
  const RecoveryResult point = recover(sets, 2, settings, {}, {answer});
  BootstrapSettings b;
  b.draws = 20;
  const BootstrapResult spread = bootstrap_recovery(sets, 2, settings, b, point, {answer});
  for (const auto& draw : spread.values) {
    ASSERT_TRUE(draw[0] && draw[1]);
    EXPECT_LE(*draw[1] * 1.1, *draw[0]);
  }
}

TEST(RecoveryAnswers, ATieHoldsWithinItsTolerance) {
  const auto sets = zero_below_one();  // the data alone: S_0 far below S_1
  for (double tolerance : {0.01, 0.2}) {
    RecoverySettings settings;
    settings.tie_tolerance = tolerance;
    const Answer tie{0, 1, true, "question 2: A ties B"};
    const RecoveryResult r = recover(sets, 2, settings, {}, {tie});
    EXPECT_TRUE(holds(r, tie, settings)) << *r.sensitivities[0] << " " << *r.sensitivities[1];
    const double ratio = *r.sensitivities[1] / *r.sensitivities[0];
    EXPECT_LE(ratio, 1.0 + tolerance + 1e-12);
    EXPECT_GE(ratio, 1.0 / (1.0 + tolerance) - 1e-12);
    ASSERT_EQ(r.answers.size(), 1u);
    EXPECT_EQ(r.answers[0].status, AnswerStatus::kHeld);
    EXPECT_EQ(r.answers[0].data_agrees, false);
    EXPECT_TRUE(r.answers[0].binding);  // the data push S_1 up to the tolerance
  }
}

TEST(RecoveryAnswers, ACycleOfAnswersNamesTheAnswerTheDemonstrationsContradict) {
  // The demonstrations follow 0 < 1 < 2; the answers say 0 < 1, 1 < 2 and 2 < 0.
  const std::vector<double> truth = {0.2, 0.8, 3.2};
  const std::vector<std::pair<int, int>> pairs = {{0, 1}, {1, 2}, {0, 2}};
  const auto sets = optimal_answer_demos(truth, pairs, 5);
  const std::vector<Answer> answers = {{0, 1, false, "question 1: A below B"},
                                       {1, 2, false, "question 2: B below C"},
                                       {2, 0, false, "question 3: C below A"}};
  const RecoverySettings settings;
  const RecoveryResult r = recover(sets, 3, settings, pairs, answers);
  EXPECT_EQ(r.contradicted, (std::vector<int>{2}));
  EXPECT_EQ(r.answers[2].status, AnswerStatus::kContradicted);
  EXPECT_EQ(r.answers[2].data_agrees, false);
  EXPECT_FALSE(r.answers[2].ratio);
  EXPECT_NE(r.answers[2].note.find("\"question 3: C below A\" is contradicted by the "
                                   "demonstrations"),
            std::string::npos)
      << r.answers[2].note;
  EXPECT_NE(r.answers[2].note.find("cycle"), std::string::npos) << r.answers[2].note;
  EXPECT_NE(std::find(r.notes.begin(), r.notes.end(), r.answers[2].note), r.notes.end());
  for (int k : {0, 1}) {
    EXPECT_EQ(r.answers[k].status, AnswerStatus::kHeld);
    EXPECT_TRUE(holds(r, answers[k], settings));
  }
  // A tie that contradicts a strict answer: the data decide which one goes.
  const std::vector<Answer> with_tie = {{0, 1, false, "A below B"}, {0, 1, true, "A ties B"}};
  const RecoveryResult t = recover(sets, 3, settings, pairs, with_tie);
  EXPECT_EQ(t.contradicted, (std::vector<int>{1}));
  EXPECT_TRUE(holds(t, with_tie[0], settings));
}

TEST(RecoveryAnswers, AnswersBeyondTheBoundsAreReportedByName) {
  // A chain 0 < 1 < 2 < 3 < 4 at a margin of 10 needs 11^4 = 14,641 between the bounds, which
  // allow 10^4: one answer cannot hold, the one the data support least.
  const std::vector<double> truth = {0.1, 0.2, 0.4, 0.8, 1.6};
  const std::vector<std::pair<int, int>> pairs = {{0, 1}, {1, 2}, {2, 3}, {3, 4}};
  const auto sets = optimal_answer_demos(truth, pairs, 6);
  RecoverySettings settings;
  settings.answer_margin = 10.0;
  std::vector<Answer> answers;
  for (int k = 0; k < 4; ++k) answers.push_back({k, k + 1, false, "chain " + std::to_string(k)});
  const RecoveryResult r = recover(sets, 5, settings, pairs, answers);
  ASSERT_EQ(r.contradicted.size(), 1u);
  const AnswerOutcome& o = r.answers[r.contradicted[0]];
  EXPECT_NE(o.note.find("\"" + o.label + "\" is contradicted"), std::string::npos) << o.note;
  EXPECT_NE(o.note.find("beyond the bounds"), std::string::npos) << o.note;
  for (std::size_t k = 0; k < answers.size(); ++k) {
    if (static_cast<int>(k) == r.contradicted[0]) continue;
    EXPECT_TRUE(holds(r, answers[k], settings)) << k;
  }
  EXPECT_TRUE(within_bounds(r, settings));
}

TEST(RecoveryAnswers, AnAnswerOnAnObjectWithoutValueIsLeftOut) {
  auto sets = zero_below_one();  // with a third object, never deformed
  for (auto& set : sets) {
    set.demo.push_back(0.0);
    for (auto& sample : set.samples) sample.push_back(0.0);
  }
  const RecoveryResult r = recover(sets, 3, RecoverySettings{}, {}, {{0, 2, false, "A below C"}});
  EXPECT_FALSE(r.sensitivities[2]);
  ASSERT_EQ(r.answers.size(), 1u);
  EXPECT_EQ(r.answers[0].status, AnswerStatus::kNoValue);
  EXPECT_NE(r.answers[0].note.find("\"A below C\" left out"), std::string::npos);
  EXPECT_TRUE(r.contradicted.empty());
  EXPECT_THROW(recover(sets, 3, RecoverySettings{}, {}, {{0, 0, false, ""}}),
               std::invalid_argument);
  EXPECT_THROW(recover(sets, 3, RecoverySettings{}, {}, {{0, 3, false, ""}}),
               std::invalid_argument);
  RecoverySettings bad;
  bad.answer_margin = 0.0;
  EXPECT_THROW(recover(sets, 3, bad), std::invalid_argument);
}

TEST(AnswerConstraints, FeasibilityTellsCyclesFromBounds) {
  const auto strict = [](int a, int b, double margin) {
    return answer_edges({a, b, false, ""}, 0, a, b, margin, 0.01);
  };
  std::vector<Edge> chain = strict(0, 1, 1.0);
  for (const auto& e : strict(1, 2, 1.0)) chain.push_back(e);
  EXPECT_EQ(feasibility(chain, 3, 1.0, 4.001), Infeasibility::kNone);   // 1, 2, 4
  EXPECT_EQ(feasibility(chain, 3, 1.0, 3.99), Infeasibility::kBounds);  // needs 4
  std::vector<Edge> cycle = chain;
  for (const auto& e : strict(2, 0, 0.1)) cycle.push_back(e);
  EXPECT_EQ(feasibility(cycle, 3, 0.1, 1000.0), Infeasibility::kCycle);
  // Two ties around a cycle are feasible (all equal).
  std::vector<Edge> ties = answer_edges({0, 1, true, ""}, 0, 0, 1, 0.1, 0.01);
  for (const auto& e : answer_edges({1, 2, true, ""}, 1, 1, 2, 0.1, 0.01)) ties.push_back(e);
  for (const auto& e : answer_edges({2, 0, true, ""}, 2, 2, 0, 0.1, 0.01)) ties.push_back(e);
  EXPECT_EQ(feasibility(ties, 3, 0.1, 1000.0), Infeasibility::kNone);
}

TEST(AnswerConstraints, RepairMeetsEveryEdgeExactlyWithinTheBounds) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.5, 3.5);
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 6;
    std::vector<Edge> edges;
    for (int k = 0; k < 6; ++k) {
      int a = static_cast<int>(rng() % n), b = static_cast<int>(rng() % n);
      if (a == b) continue;
      if (a > b) std::swap(a, b);  // from lower to higher index: never a cycle of strict edges
      for (const auto& e : answer_edges({a, b, k % 3 == 0, ""}, k, a, b, 0.3, 0.02))
        edges.push_back(e);
    }
    if (feasibility(edges, n, 0.1, 1000.0) != Infeasibility::kNone) continue;
    std::vector<double> x(n);
    for (double& v : x) v = std::pow(10.0, u(rng));  // some beyond the bounds
    const std::vector<double> y = repair(x, edges, 0.1, 1000.0);
    EXPECT_TRUE(satisfies(y, edges)) << trial;
    for (double v : y) {
      EXPECT_GE(v, 0.1);
      EXPECT_LE(v, 1000.0);
    }
    EXPECT_EQ(repair(y, edges, 0.1, 1000.0), y);  // a point that meets them stays
  }
  // The top of a chain at the upper bound: the bound and the margin both hold exactly.
  const std::vector<Edge> edge = answer_edges({0, 1, false, ""}, 0, 0, 1, 0.1, 0.01);
  const std::vector<double> y = repair({1000.0, 1000.0}, edge, 0.1, 1000.0);
  EXPECT_EQ(y[1], 1000.0);
  EXPECT_LE(y[0] * 1.1, y[1]);
  EXPECT_THROW(repair({1, 1}, answer_edges({0, 1, false, ""}, 0, 0, 1, 10000.0, 0.01), 0.1, 1000.0),
               std::invalid_argument);
}

}  // namespace
}  // namespace sensei::learning
