// How intervals are read from bootstrap draws next to the recovery bounds, and which pairs the
// draws separate: summarize_draws() on hand-made draws (milliseconds), and coverage on synthetic
// problems whose true values sit on the bounds (seconds).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "sensei/learning/bootstrap.hpp"
#include "sensei/learning/bootstrap_coverage.hpp"

namespace sensei::learning {
namespace {

using Draws = std::vector<std::vector<std::optional<double>>>;

constexpr double kLower = 0.1, kUpper = 1000.0;

RecoveryResult point_of(const std::vector<double>& values) {
  RecoveryResult point;
  for (double v : values) point.sensitivities.emplace_back(v);
  return point;
}

// `count` draws of `values` (one per object) appended to `draws`.
void add(Draws& draws, int count, const std::vector<double>& values) {
  for (int d = 0; d < count; ++d) {
    draws.emplace_back();
    for (double v : values) draws.back().emplace_back(v);
  }
}

BootstrapResult summarize(const Draws& draws, const RecoveryResult& point,
                          IntervalMethod method = IntervalMethod::kBoundAware) {
  BootstrapResult result;
  result.values = draws;
  BootstrapSettings settings;
  settings.method = method;
  summarize_draws(result, point, {kLower, kUpper}, settings);
  return result;
}

bool is_point(const Interval& i) {
  return std::abs(std::log(i.high / i.low)) <= kAgreement;
}

bool has(const std::vector<std::pair<int, int>>& pairs, int a, int b) {
  return std::find(pairs.begin(), pairs.end(), std::make_pair(a, b)) != pairs.end();
}

// The reported case: object 0 learned at the lower bound, a third of its draws at the upper
// bound; object 1 (the reference) at the upper bound throughout.
Draws a_third_at_the_other_bound() {
  Draws draws;
  add(draws, 134, {kLower, kUpper});
  add(draws, 66, {kUpper, kUpper});
  return draws;
}

TEST(BootstrapIntervals, AThirdOfTheDrawsAtTheOtherBoundGiveNoPointInterval) {
  const Draws draws = a_third_at_the_other_bound();
  const RecoveryResult point = point_of({kLower, kUpper});
  // The cause: the basic interval reflects the draws about the point estimate on the bound and
  // the clamp shrinks it to that point.
  const BootstrapResult basic = summarize(draws, point, IntervalMethod::kBasic);
  EXPECT_TRUE(is_point(*basic.objects[0].value));
  const BootstrapResult r = summarize(draws, point);
  ASSERT_EQ(r.reference, 1);
  ASSERT_TRUE(r.objects[0].value && r.objects[0].ratio);
  EXPECT_TRUE(r.objects[0].near_bound);
  EXPECT_DOUBLE_EQ(r.objects[0].value->low, kLower);
  EXPECT_DOUBLE_EQ(r.objects[0].value->high, kUpper);
  EXPECT_FALSE(is_point(*r.objects[0].ratio));
  EXPECT_TRUE(r.objects[0].ratio->contains(1.0));
  // The mirror image: learned at the upper bound, a third of the draws at the lower.
  Draws mirrored;
  add(mirrored, 134, {kUpper, kUpper});
  add(mirrored, 66, {kLower, kUpper});
  const BootstrapResult m = summarize(mirrored, point_of({kUpper, kUpper}));
  EXPECT_DOUBLE_EQ(m.objects[0].value->low, kLower);
  EXPECT_DOUBLE_EQ(m.objects[0].value->high, kUpper);
}

TEST(BootstrapIntervals, DrawsThatAllAgreeGiveAPoint) {
  // All at the lower bound, and all at 5 within the agreement tolerance (one part in 10^8).
  Draws draws;
  for (int d = 0; d < 200; ++d) draws.push_back({kLower, 5.0 * (1.0 + 1e-8 * (d % 3)), kUpper});
  const BootstrapResult r = summarize(draws, point_of({kLower, 5.0, kUpper}));
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(r.objects[i].value) << i;
    EXPECT_TRUE(is_point(*r.objects[i].value)) << i;
    EXPECT_TRUE(is_point(*r.objects[i].ratio)) << i;
  }
  EXPECT_DOUBLE_EQ(r.objects[0].value->low, kLower);
  EXPECT_NEAR(r.objects[1].value->low, 5.0, 1e-6);
  // One draw of 200 that does not agree: the quantiles still coincide, the interval reaches it.
  draws[17][1] = 5.5;
  const BootstrapResult one = summarize(draws, point_of({kLower, 5.0, kUpper}));
  EXPECT_FALSE(is_point(*one.objects[1].value));
  EXPECT_NEAR(one.objects[1].value->high, 5.5, 1e-12);
  EXPECT_NEAR(one.objects[1].value->low, 5.0, 1e-6);
}

TEST(BootstrapIntervals, TheSharesAtEachBoundAreReported) {
  // 40 % of the draws at the lower bound, 30 % at the upper, the rest in between.
  Draws draws;
  add(draws, 80, {kLower, kUpper});
  add(draws, 60, {kUpper, kUpper});
  add(draws, 60, {3.0, kUpper});
  const BootstrapResult r = summarize(draws, point_of({kLower, kUpper}));
  EXPECT_DOUBLE_EQ(r.objects[0].at_lower, 0.4);
  EXPECT_DOUBLE_EQ(r.objects[0].at_upper, 0.3);
  EXPECT_DOUBLE_EQ(r.objects[1].at_lower, 0.0);
  EXPECT_DOUBLE_EQ(r.objects[1].at_upper, 1.0);
  EXPECT_EQ(r.objects[0].draws_with_value, 200);
}

TEST(BootstrapIntervals, APairWhoseOrderHoldsInSixtyPercentOfTheDrawsIsNotSeparated) {
  // S_0 < S_1 in the point estimate and in 60 % of the draws, S_0 > S_1 in the other 40 %;
  // object 2, the reference, far above both in every draw.
  Draws draws;
  add(draws, 120, {2.0, 3.0, 100.0});
  add(draws, 80, {3.0, 2.0, 100.0});
  const BootstrapResult r = summarize(draws, point_of({2.0, 3.0, 100.0}));
  EXPECT_DOUBLE_EQ(r.below[0][1], 0.6);
  // The basic intervals of the two ratios do not overlap ([2/3, 1] x 2 / 100 and [1, 3/2] x 3 /
  // 100): only the order of the draws says the pair is not separated.
  ASSERT_FALSE(r.objects[0].ratio->overlaps(*r.objects[1].ratio));
  EXPECT_TRUE(has(r.order_not_supported, 0, 1));
  EXPECT_TRUE(has(r.not_separated, 0, 1));
  EXPECT_FALSE(has(r.separated, 0, 1));
  // Ordered in every draw: separated.
  EXPECT_TRUE(has(r.separated, 0, 2));
  EXPECT_TRUE(has(r.separated, 1, 2));
  EXPECT_FALSE(has(r.order_not_supported, 0, 2));
}

TEST(BootstrapIntervals, BadDrawsAreRefused) {
  BootstrapResult r;
  r.values = {{1.0, 2.0}, {1.0}};
  EXPECT_THROW(summarize_draws(r, point_of({1.0, 2.0}), {kLower, kUpper}, {}),
               std::invalid_argument);
  r.values = {{1.0, -2.0}};
  EXPECT_THROW(summarize_draws(r, point_of({1.0, 2.0}), {kLower, kUpper}, {}),
               std::invalid_argument);
  r.values = {{1.0, 2.0}};
  EXPECT_THROW(summarize_draws(r, point_of({1.0, 2.0}), {kUpper, kLower}, {}),
               std::invalid_argument);
}

TEST(BootstrapCoverage, NinetyPercentIntervalsHoldValuesOnTheBounds) {
  // The least and the most sensitive object's true values on the recovery bounds.
  SyntheticSettings s;
  s.objects = 4;
  s.demos = 50;
  s.bound_margin = 1.0;
  s.volume_cap = 3.0;
  RecoverySettings r;
  r.form = RecoveryForm::kLogLikelihood;
  r.algorithm = "LD_LBFGS";
  r.start = 1.0;
  BootstrapSettings b;
  b.draws = 100;
  const auto c =
      measure_coverage(s, r, b, {IntervalMethod::kBasic, IntervalMethod::kBoundAware}, 40, 1);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[1].problems, 40);
  EXPECT_EQ(c[1].value_intervals, 160);
  // docs/results.md has the figures over 200 problems and 200 draws; on 40 problems the binomial
  // spread is about 3 points.
  EXPECT_GE(c[1].share(), 0.8);
  EXPECT_LE(c[1].share(), 0.99);
  EXPECT_GE(c[1].value_share(), 0.8);
  EXPECT_LE(c[1].value_share(), 0.99);
  // The basic intervals alone fall well short there.
  EXPECT_LT(c[0].value_share(), c[1].value_share() - 0.1);
}

}  // namespace
}  // namespace sensei::learning
