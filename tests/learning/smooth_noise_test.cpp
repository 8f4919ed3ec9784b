#include <gtest/gtest.h>

#include <cmath>

#include "sensei/learning/smooth_noise.hpp"

namespace sensei::learning {
namespace {

double roughness(const Eigen::VectorXd& v) {  // sum of squared second differences
  double r = 0;
  for (int i = 1; i + 1 < v.size(); ++i) r += std::pow(v[i - 1] - 2 * v[i] + v[i + 1], 2);
  return r;
}

TEST(SmoothNoise, EndpointsStayFixedAndTheSeedDecides) {
  const SmoothNoise noise(30);
  std::mt19937_64 a(42), b(42), c(43);
  const Eigen::VectorXd va = noise.sample(a, 0.1), vb = noise.sample(b, 0.1),
                        vc = noise.sample(c, 0.1);
  EXPECT_EQ(va[0], 0.0);
  EXPECT_EQ(va[29], 0.0);
  EXPECT_EQ(va, vb);
  EXPECT_NE(va, vc);
}

TEST(SmoothNoise, CovarianceIsScaledToOneAndSamplesFollowIt) {
  const SmoothNoise noise(20);
  EXPECT_NEAR(noise.covariance().cwiseAbs().maxCoeff(), 1.0, 1e-12);
  EXPECT_TRUE(noise.covariance().isApprox(noise.covariance().transpose()));
  std::mt19937_64 rng(1);
  const int n = 20000;
  Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(18, 18);
  for (int k = 0; k < n; ++k) {
    const Eigen::VectorXd v = noise.sample(rng, 1.0).segment(1, 18);
    sum += v * v.transpose();
  }
  EXPECT_LT((sum / n - noise.covariance()).cwiseAbs().maxCoeff(), 0.05);
}

TEST(SmoothNoise, IsSmootherThanWhiteNoiseOfTheSameSize) {
  const SmoothNoise noise(50);
  std::mt19937_64 rng(3);
  double smooth = 0, white = 0;
  for (int k = 0; k < 200; ++k) {
    const Eigen::VectorXd v = noise.sample(rng, 1.0);
    Eigen::VectorXd w(50);
    for (int i = 0; i < 50; ++i) w[i] = standard_normal(rng) * v.cwiseAbs().maxCoeff() / 3;
    smooth += roughness(v);
    white += roughness(w);
  }
  EXPECT_LT(smooth, 0.1 * white);
}

TEST(SmoothNoise, RejectsTooFewWaypoints) {
  EXPECT_THROW(SmoothNoise(2), std::invalid_argument);
}

}  // namespace
}  // namespace sensei::learning
