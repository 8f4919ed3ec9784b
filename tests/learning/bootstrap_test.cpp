#include "sensei/learning/bootstrap.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>

#include "sensei/learning/bootstrap_coverage.hpp"

namespace sensei::learning {
namespace {

RecoverySettings loglik() {
  RecoverySettings r;
  r.form = RecoveryForm::kLogLikelihood;
  r.algorithm = "LD_LBFGS";
  r.lower = 1e-3;
  r.upper = 1e5;
  r.start = 1.0;
  return r;
}

SyntheticProblem problem(int demos, std::uint64_t seed) {
  SyntheticSettings s;
  s.objects = 4;
  s.demos = demos;
  s.candidates = 30;
  return synthetic_problem(s, seed);
}

TEST(Bootstrap, QuantileInterpolatesBetweenOrderStatistics) {
  EXPECT_DOUBLE_EQ(quantile({3.0, 1.0, 2.0}, 0.5), 2.0);
  EXPECT_DOUBLE_EQ(quantile({1.0, 2.0}, 0.25), 1.25);
  EXPECT_DOUBLE_EQ(quantile({1.0, 2.0, 4.0}, 1.0), 4.0);
  EXPECT_THROW(quantile({}, 0.5), std::invalid_argument);
  EXPECT_THROW(quantile({1.0}, 1.5), std::invalid_argument);
}

TEST(Bootstrap, TheSameDrawsForAnyThreadCount) {
  const SyntheticProblem p = problem(20, 3);
  const RecoverySettings r = loglik();
  const RecoveryResult point = recover(p.sets, 4, r);
  BootstrapSettings b;
  b.draws = 24;
  BootstrapResult one, all;
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
    one = bootstrap_recovery(p.sets, 4, r, b, point);
  }
  all = bootstrap_recovery(p.sets, 4, r, b, point);
  ASSERT_EQ(one.values.size(), 24u);
  EXPECT_EQ(one.values, all.values);
  b.seed = 2;
  EXPECT_NE(bootstrap_recovery(p.sets, 4, r, b, point).values, one.values);
}

TEST(Bootstrap, MoreDemonstrationsGiveNarrowerIntervalsAroundTheTruth) {
  const RecoverySettings r = loglik();
  BootstrapSettings b;
  b.draws = 100;
  double width_few = 0, width_many = 0;
  for (int demos : {20, 300}) {
    const SyntheticProblem p = problem(demos, 7);
    const RecoveryResult point = recover(p.sets, 4, r);
    const BootstrapResult result = bootstrap_recovery(p.sets, 4, r, b, point);
    ASSERT_GE(result.reference, 0);
    // The reference is the most sensitive object of the point estimate; its ratio is 1.
    for (int i = 0; i < 4; ++i) {
      ASSERT_TRUE(point.sensitivities[i]);
      EXPECT_LE(*point.sensitivities[i], *point.sensitivities[result.reference]);
    }
    EXPECT_DOUBLE_EQ(result.objects[result.reference].ratio->low, 1.0);
    double width = 0;
    for (int i = 0; i < 4; ++i) {
      const auto& ratio = result.objects[i].ratio;
      ASSERT_TRUE(ratio);
      EXPECT_LE(ratio->low, ratio->high);
      width += std::log(ratio->high / ratio->low);
    }
    (demos == 20 ? width_few : width_many) = width;
    if (demos == 300) {
      for (int i = 0; i < 4; ++i) {
        EXPECT_TRUE(result.objects[i].ratio->contains(p.truth[i] / p.truth[result.reference]))
            << "object " << i;
      }
    }
  }
  EXPECT_LT(width_many, 0.5 * width_few);
}

TEST(Bootstrap, ObjectsOfOneValueAreNotSeparatedAndFarApartOnesAre) {
  // Objects 0 and 1 alike, 2 and 3 alike and four times as sensitive.
  SyntheticSettings settings;
  settings.objects = 4;
  settings.demos = 400;
  settings.truth = {1.0, 1.0, 4.0, 4.0};
  const SyntheticProblem p = synthetic_problem(settings, 11);
  const RecoverySettings r = loglik();
  const RecoveryResult point = recover(p.sets, 4, r);
  BootstrapSettings b;
  b.draws = 60;
  const BootstrapResult result = bootstrap_recovery(p.sets, 4, r, b, point);
  auto has = [](const std::vector<std::pair<int, int>>& v, int a, int c) {
    return std::find(v.begin(), v.end(), std::make_pair(a, c)) != v.end();
  };
  EXPECT_TRUE(has(result.not_separated, 0, 1));
  EXPECT_TRUE(has(result.not_separated, 2, 3));
  EXPECT_TRUE(has(result.separated, 0, 2));
  EXPECT_TRUE(has(result.separated, 1, 3));
  EXPECT_GT(result.below[0][2], 0.95);
  EXPECT_LT(result.below[2][0], 0.05);
}

TEST(Bootstrap, TheCautiousQuantileRaisesEveryObjectAgainstTheLeastSensitive) {
  const SyntheticProblem p = problem(30, 5);
  const RecoverySettings r = loglik();
  const RecoveryResult point = recover(p.sets, 4, r);
  BootstrapSettings b;
  b.draws = 80;
  const BootstrapResult result = bootstrap_recovery(p.sets, 4, r, b, point);
  const auto low = quantile_values(result, point, 0.05);
  const auto high = quantile_values(result, point, 0.95);
  int base = 0;
  for (int i = 1; i < 4; ++i)
    if (*point.sensitivities[i] < *point.sensitivities[base]) base = i;
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(low[i] && high[i]);
    if (i == base) {
      EXPECT_DOUBLE_EQ(*high[i], *point.sensitivities[base]);
    } else {
      EXPECT_LT(*low[i], *high[i]);
    }
  }
  EXPECT_THROW(quantile_values(result, point, 1.5), std::invalid_argument);
}

TEST(Bootstrap, BadSettingsAreRefused) {
  BootstrapSettings b;
  b.draws = 1;
  EXPECT_THROW(check_settings(b), std::invalid_argument);
  b.draws = 10;
  b.level = 1.0;
  EXPECT_THROW(check_settings(b), std::invalid_argument);
}

TEST(BootstrapCoverage, NinetyPercentIntervalsHoldTheTrueRatioMostOfTheTime) {
  SyntheticSettings s;
  s.objects = 4;
  s.demos = 50;
  s.candidates = 30;
  BootstrapSettings b;
  b.draws = 100;
  const CoverageResult c = measure_coverage(s, loglik(), b, 40, 1);
  EXPECT_EQ(c.problems, 40);
  EXPECT_EQ(c.intervals, 120);
  // The measured share over 200 problems and 200 draws is in docs/results.md; on 40 problems the
  // binomial spread is about 3 points.
  EXPECT_GE(c.share(), 0.78);
  EXPECT_LE(c.share(), 0.99);
}

}  // namespace
}  // namespace sensei::learning
