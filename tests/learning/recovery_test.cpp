#include "sensei/learning/recovery.hpp"

#include <gtest/gtest.h>

#include <random>

namespace sensei::learning {
namespace {

// Synthetic demonstrations that are optimal under `truth`: for each object pair, 101 random
// trade-offs between deforming one or the other (x_a + x_b ~ 1, plus a little of a third object
// now and then); the cheapest under `truth` becomes the demonstration, the rest its samples.
std::vector<FeatureSet> optimal_demos(const std::vector<double>& truth,
                                      const std::vector<std::pair<int, int>>& pairs,
                                      std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<FeatureSet> sets;
  for (const auto& [a, b] : pairs) {
    std::vector<std::vector<double>> paths;
    for (int l = 0; l < 101; ++l) {
      std::vector<double> v(truth.size(), 0.0);
      const double share = u(rng), amount = 0.5 + u(rng);
      v[a] = share * amount;
      v[b] = (1 - share) * amount;
      paths.push_back(v);
    }
    std::size_t best = 0;
    auto cost = [&](const std::vector<double>& v) {
      double c = 0;
      for (std::size_t i = 0; i < v.size(); ++i) c += truth[i] * v[i];
      return c;
    };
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

const std::vector<std::pair<int, int>> kChain = {{0, 1}, {1, 2}, {2, 3}, {0, 2}, {1, 3}};

TEST(Recovery, RatioFormRanksObjectsAsTheTrueSensitivitiesDo) {
  const std::vector<double> truth = {0.2, 0.4, 0.8, 1.6};
  const auto sets = optimal_demos(truth, kChain, 1);
  const RecoveryResult r = recover(sets, 4, RecoverySettings{}, kChain);
  EXPECT_EQ(r.ranking, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_TRUE(r.unidentifiable.empty());
  EXPECT_LT(r.objective, r.start_objective);
  EXPECT_GT(r.evaluations, 0);
  EXPECT_GT(r.nlopt_code, 0) << r.status;
  EXPECT_EQ(r.status.rfind("NLOPT_", 0), 0u);
  ASSERT_EQ(r.preferences.size(), kChain.size());
  for (const auto& p : r.preferences) {
    EXPECT_LT(p.deformed, p.avoided);
    EXPECT_EQ(p.consistent, true);
  }
  ASSERT_EQ(r.margins.size(), sets.size());
  for (const auto& m : r.margins) {
    EXPECT_TRUE(m.used);
    EXPECT_EQ(m.samples, 100);
  }
}

TEST(Recovery, LogLikelihoodFormRanksObjectsAsTheTrueSensitivitiesDo) {
  const std::vector<double> truth = {0.2, 0.4, 0.8, 1.6};
  const auto sets = optimal_demos(truth, kChain, 2);
  RecoverySettings settings;
  settings.form = RecoveryForm::kLogLikelihood;
  settings.l1 = 0.01;
  settings.lower = 0.1;
  settings.upper = 100;
  settings.start = 50;
  const RecoveryResult r = recover(sets, 4, settings, kChain);
  EXPECT_EQ(r.ranking, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_GT(r.nlopt_code, 0) << r.status;
  EXPECT_LT(r.objective, r.start_objective);
}

TEST(Recovery, DemonstrationsAlwaysDeformingAInsteadOfBGiveALowerThanB) {
  // Demo deforms A only; every sample deforms B, some also A.
  std::vector<FeatureSet> sets(3);
  for (int k = 0; k < 3; ++k) {
    sets[k].demo = {0.3 + 0.1 * k, 0.0};
    for (int l = 0; l < 20; ++l) sets[k].samples.push_back({0.05 * (l % 4), 0.1 + 0.01 * l});
  }
  for (auto form : {RecoveryForm::kRatio, RecoveryForm::kLogLikelihood}) {
    RecoverySettings settings;
    settings.form = form;
    const RecoveryResult r = recover(sets, 2, settings);
    ASSERT_TRUE(r.sensitivities[0] && r.sensitivities[1]);
    EXPECT_LT(*r.sensitivities[0], *r.sensitivities[1]) << form_name(form);
    EXPECT_EQ(r.ranking, (std::vector<int>{0, 1}));
  }
}

TEST(Recovery, TheDefaultAlgorithmReachesTheMinimumWhenDemonstrationsBarelyDeform) {
  // Like the scripted cube6 demonstrations: each deforms a sliver of one object of its pair,
  // its samples deform both a lot.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<FeatureSet> sets(3);
  const int a[3] = {0, 1, 0}, b[3] = {1, 2, 2};
  for (int k = 0; k < 3; ++k) {
    sets[k].demo = {0, 0, 0};
    sets[k].demo[a[k]] = 0.0025;
    for (int l = 0; l < 100; ++l) {
      std::vector<double> v(3, 0.0);
      v[a[k]] = u(rng) * u(rng);
      v[b[k]] = u(rng) * u(rng);
      sets[k].samples.push_back(v);
    }
  }
  const RecoveryResult r = recover(sets, 3, RecoverySettings{});
  double best = r.objective;
  for (auto algorithm : {"LD_LBFGS", "LD_SLSQP"}) {
    RecoverySettings other;
    other.algorithm = algorithm;
    best = std::min(best, recover(sets, 3, other).objective);
  }
  EXPECT_LE(r.objective, best * (1 + 1e-3));
  EXPECT_EQ(r.ranking, (std::vector<int>{0, 1, 2}));
  EXPECT_LT(*r.sensitivities[1], 100.0);  // far from the start (500), where a stalled solver stays
}

TEST(Recovery, AllValuesEqualAreNoted) {
  // The demonstration beats every sample in every object: the log-likelihood without L1 is flat
  // (at the start, samples are e^-400 as likely as the demonstration) or rises towards the upper
  // bound for every S alike, which says nothing about their order.
  std::vector<FeatureSet> sets(1);
  sets[0].demo = {0.01, 0.01};
  sets[0].samples = {{0.5, 0.4}, {0.3, 0.6}};
  RecoverySettings settings;
  settings.form = RecoveryForm::kLogLikelihood;
  const RecoveryResult r = recover(sets, 2, settings);
  EXPECT_NEAR(*r.sensitivities[0], *r.sensitivities[1], 1e-6 * *r.sensitivities[0]);
  ASSERT_FALSE(r.notes.empty());
  EXPECT_NE(r.notes.back().find("do not rank"), std::string::npos);
}

TEST(Recovery, GradientsMatchFiniteDifferences) {
  const auto sets = optimal_demos({0.2, 0.4, 0.8, 1.6}, kChain, 3);
  const RecoveryProblem problem = make_problem(sets, 4);
  ASSERT_EQ(problem.objects.size(), 4u);
  const std::vector<double> s = {3.0, 0.7, 12.0, 5.5};
  for (int form = 0; form < 2; ++form) {
    auto f = [&](const std::vector<double>& x, std::vector<double>* g) {
      return form == 0 ? ratio_objective(problem, x, g) : loglik_objective(problem, x, 0.3, g);
    };
    std::vector<double> g;
    f(s, &g);
    ASSERT_EQ(g.size(), 4u);
    for (int i = 0; i < 4; ++i) {
      const double h = 1e-6 * s[i];
      std::vector<double> up = s, down = s;
      up[i] += h;
      down[i] -= h;
      const double fd = (f(up, nullptr) - f(down, nullptr)) / (2 * h);
      EXPECT_NEAR(g[i], fd, 1e-6 * std::max(1.0, std::abs(fd))) << "form " << form << " i " << i;
    }
  }
}

TEST(Recovery, BoundsAlwaysHoldAndScalingFeaturesChangesNothing) {
  const auto sets = optimal_demos({0.2, 0.4, 0.8, 1.6}, kChain, 4);
  for (auto algorithm : {"LD_SLSQP", "LD_MMA", "LD_LBFGS"}) {
    RecoverySettings settings;
    settings.algorithm = algorithm;
    settings.lower = 0.5;
    settings.upper = 20;
    settings.start = 1000;  // clamped into the bounds
    const RecoveryResult r = recover(sets, 4, settings);
    for (const auto& v : r.sensitivities) {
      ASSERT_TRUE(v);
      EXPECT_GE(*v, 0.5) << algorithm;
      EXPECT_LE(*v, 20) << algorithm;
    }
  }
  auto scaled = sets;
  for (auto& set : scaled) {
    for (auto& x : set.demo) x *= 1e-6;
    for (auto& s : set.samples)
      for (auto& x : s) x *= 1e-6;
  }
  const RecoveryResult a = recover(sets, 4, RecoverySettings{});
  const RecoveryResult b = recover(scaled, 4, RecoverySettings{});
  for (int i = 0; i < 4; ++i)
    EXPECT_NEAR(*a.sensitivities[i], *b.sensitivities[i], 1e-6 * *a.sensitivities[i]);
  EXPECT_NEAR(a.objective, b.objective, 1e-9);
  EXPECT_NEAR(b.normalisation, 1e-6 * a.normalisation, 1e-18);
}

TEST(Recovery, UnseenObjectsAreUnidentifiableAndEmptyDemonstrationsAreDropped) {
  // Objects 0, 1 take part; object 2 never deforms; demonstration 1 deforms nothing;
  // demonstration 2's samples deform nothing.
  std::vector<FeatureSet> sets(3);
  sets[0].demo = {0.4, 0.0, 0.0};
  for (int l = 0; l < 5; ++l) sets[0].samples.push_back({0.1 * l, 0.3, 0.0});
  sets[1].demo = {0.0, 0.0, 0.0};
  sets[1].samples = {{0.0, 0.0, 0.0}, {0.0, 0.2, 0.0}};
  sets[2].demo = {0.1, 0.0, 0.0};
  sets[2].samples = {{0.0, 0.0, 0.0}};
  const RecoveryResult r = recover(sets, 3, RecoverySettings{}, {{0, 1}, {0, 1}, {0, 1}});
  EXPECT_EQ(r.unidentifiable, (std::vector<int>{2}));
  EXPECT_FALSE(r.sensitivities[2].has_value());
  EXPECT_EQ(r.ranking, (std::vector<int>{0, 1}));
  ASSERT_EQ(r.margins.size(), 3u);
  EXPECT_TRUE(r.margins[0].used);
  EXPECT_FALSE(r.margins[1].used);
  EXPECT_NE(r.margins[1].note.find("deforms nothing"), std::string::npos);
  EXPECT_FALSE(r.margins[2].used);
  EXPECT_NE(r.margins[2].note.find("none of its samples"), std::string::npos);
  EXPECT_EQ(r.notes.size(), 2u);

  // Nothing deformed anywhere: nothing is identifiable, nothing is invented.
  std::vector<FeatureSet> empty(1);
  empty[0].demo = {0.0, 0.0};
  empty[0].samples = {{0.0, 0.0}};
  const RecoveryResult none = recover(empty, 2, RecoverySettings{});
  EXPECT_EQ(none.status, "not run");
  EXPECT_EQ(none.unidentifiable, (std::vector<int>{0, 1}));
  EXPECT_TRUE(none.ranking.empty());
}

TEST(Recovery, BadSettingsAndFeaturesAreRejected) {
  const auto sets = optimal_demos({0.2, 0.4}, {{0, 1}}, 5);
  RecoverySettings bad;
  bad.lower = 0;
  EXPECT_THROW(recover(sets, 2, bad), std::invalid_argument);
  bad = {};
  bad.algorithm = "LN_COBYLA";
  EXPECT_THROW(recover(sets, 2, bad), std::invalid_argument);
  bad.algorithm = "LD_NOPE";
  EXPECT_THROW(recover(sets, 2, bad), std::invalid_argument);
  EXPECT_THROW(recover(sets, 3, RecoverySettings{}), std::invalid_argument);
  auto negative = sets;
  negative[0].samples[0][0] = -1;
  EXPECT_THROW(recover(negative, 2, RecoverySettings{}), std::invalid_argument);
}

// One demonstration of a pair (A, B) that leans into A but still deforms some B, with local
// samples that deform more B: Eq. 1 alone then drives S_B / S_A to the bounds' ratio. The far
// alternative (much more A for a little less B) was not taken, which caps S_B / S_A at about
// (1452 - 280) / (46 - 21) = 46.9.
FeatureSet leaning_demo(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  FeatureSet set;
  set.demo = {280.0, 46.0};
  for (int l = 0; l < 100; ++l)
    set.samples.push_back({260.0 + 40.0 * u(rng), 46.0 + 40.0 * u(rng)});
  return set;
}

TEST(Recovery, AnAlternativeTheExpertDidNotTakeBoundsTheRatioItWouldContradict) {
  const FeatureSet alone = leaning_demo(1);
  const RecoveryResult free_ratio = recover({alone}, 2, RecoverySettings{});
  ASSERT_TRUE(free_ratio.sensitivities[0] && free_ratio.sensitivities[1]);
  EXPECT_GT(*free_ratio.sensitivities[1] / *free_ratio.sensitivities[0], 1000.0);

  FeatureSet with = alone;
  with.alternatives.push_back({1452.0, 21.0});
  const RecoveryResult r = recover({with}, 2, RecoverySettings{});
  ASSERT_TRUE(r.sensitivities[0] && r.sensitivities[1]);
  const double ratio = *r.sensitivities[1] / *r.sensitivities[0];
  EXPECT_GT(ratio, 1.0);         // still B above A
  EXPECT_LT(ratio, 46.9 * 1.2);  // the alternative's cap, softly
  ASSERT_EQ(r.margins.size(), 1u);
  EXPECT_EQ(r.margins[0].alternatives, 1);
  EXPECT_GT(r.margins[0].min_alternative_ratio, 0.9);
  // The log-likelihood form's terms are larger, so the same weight binds less, but it binds.
  RecoverySettings loglik;
  loglik.form = RecoveryForm::kLogLikelihood;
  const RecoveryResult free_loglik = recover({alone}, 2, loglik);
  const RecoveryResult bound_loglik = recover({with}, 2, loglik);
  EXPECT_LT(*bound_loglik.sensitivities[1] / *bound_loglik.sensitivities[0],
            0.5 * *free_loglik.sensitivities[1] / *free_loglik.sensitivities[0]);
  // At weight 0 the alternative changes nothing.
  RecoverySettings off;
  off.alternative_weight = 0.0;
  const RecoveryResult r0 = recover({with}, 2, off);
  EXPECT_DOUBLE_EQ(*r0.sensitivities[1], *free_ratio.sensitivities[1]);
  EXPECT_DOUBLE_EQ(*r0.sensitivities[0], *free_ratio.sensitivities[0]);
}

TEST(Recovery, AlternativesThatDominateOrDeformNothingAreLeftOutWithANote) {
  FeatureSet set = leaning_demo(2);
  set.alternatives = {{100.0, 20.0}, {0.0, 0.0}, {400.0, 30.0}};
  const RecoveryProblem problem = make_problem({set}, 2);
  ASSERT_EQ(problem.alternatives.size(), 1u);
  EXPECT_EQ(problem.alternatives[0].size(), 1u);  // only {400, 30}
  int notes = 0;
  for (const auto& note : problem.notes) {
    notes += note.find("alternative") != std::string::npos;
  }
  EXPECT_EQ(notes, 2);
  set.alternatives = {{1.0, -1.0}};
  EXPECT_THROW(make_problem({set}, 2), std::invalid_argument);
  RecoverySettings bad;
  bad.alternative_weight = -1.0;
  EXPECT_THROW(check_settings(bad), std::invalid_argument);
}

TEST(Recovery, TheAlternativesPenaltyGradientMatchesFiniteDifferences) {
  auto sets = optimal_demos({0.2, 0.4, 0.8, 1.6}, kChain, 5);
  for (auto& set : sets) {
    std::vector<double> far = set.demo;
    far[0] *= 6.0;
    far[3] = 0.0;
    if (!strictly_dominates(far, set.demo)) set.alternatives.push_back(far);
    set.alternatives.push_back({0.1, 0.1, 0.1, 0.1});
  }
  const RecoveryProblem problem = make_problem(sets, 4);
  const std::vector<double> s = {3.0, 0.7, 12.0, 5.5};
  std::vector<double> g(4, 0.0);
  const double f = alternative_penalty(problem, s, 2.0, &g);
  EXPECT_GT(f, 0.0);
  for (int i = 0; i < 4; ++i) {
    const double h = 1e-6 * s[i];
    std::vector<double> up = s, down = s;
    up[i] += h;
    down[i] -= h;
    const double fd = (alternative_penalty(problem, up, 2.0, nullptr) -
                       alternative_penalty(problem, down, 2.0, nullptr)) /
                      (2 * h);
    EXPECT_NEAR(g[i], fd, 1e-6 * std::max(1.0, std::abs(fd))) << "i " << i;
  }
}

}  // namespace
}  // namespace sensei::learning
