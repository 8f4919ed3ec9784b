#include "sensei/learning/smooth_noise.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <stdexcept>

namespace sensei::learning {

SmoothNoise::SmoothNoise(int waypoints) : waypoints_(waypoints) {
  if (waypoints < 3) throw std::invalid_argument("SmoothNoise needs at least 3 waypoints");
  const int n = waypoints - 2;
  static constexpr double kStencil[5] = {-1.0 / 12, 16.0 / 12, -30.0 / 12, 16.0 / 12, -1.0 / 12};
  // Row r of A is the acceleration at padded waypoint r - 2 (r = 0 .. n + 3); column c is free
  // waypoint c. Padding waypoints are fixed at zero, so they contribute no columns.
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n + 4, n);
  for (int r = 0; r < n + 4; ++r) {
    for (int k = 0; k < 5; ++k) {
      const int c = r - 4 + k;
      if (c >= 0 && c < n) a(r, c) = kStencil[k];
    }
  }
  const Eigen::MatrixXd metric = a.transpose() * a;
  covariance_ = metric.inverse();
  covariance_ /= covariance_.cwiseAbs().maxCoeff();
  cholesky_ = covariance_.llt().matrixL();
}

double standard_normal(std::mt19937_64& rng) {
  // Uniforms in (0, 1] from the top 53 bits; log(0) cannot occur.
  const double u1 = (static_cast<double>(rng() >> 11) + 1.0) * 0x1.0p-53;
  const double u2 = static_cast<double>(rng() >> 11) * 0x1.0p-53;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

Eigen::VectorXd SmoothNoise::sample(std::mt19937_64& rng, double stddev) const {
  const int n = waypoints_ - 2;
  Eigen::VectorXd z(n);
  for (int i = 0; i < n; ++i) z[i] = standard_normal(rng);
  Eigen::VectorXd out = Eigen::VectorXd::Zero(waypoints_);
  out.segment(1, n) = stddev * (cholesky_ * z);
  return out;
}

}  // namespace sensei::learning
