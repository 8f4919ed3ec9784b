#pragma once
/// \file
/// \brief Smooth noise for sampling paths around a demonstration (STOMP, Kalakrishnan et al.,
/// ICRA 2011, as the seed's Sec. 5.1 uses it; recipe in docs/design.md, "Smooth noise").

#include <Eigen/Core>
#include <cstdint>
#include <random>

namespace sensei::learning {

/// \brief Draws noise vectors over N waypoints whose covariance is the inverse of the
/// finite-difference acceleration metric R = A^T A, so that samples are smooth. The first and last
/// waypoints get zero noise (start and target do not move).
///
/// A is the 5-point acceleration stencil [-1/12, 16/12, -30/12, 16/12, -1/12] over the N - 2 free
/// waypoints, padded by two fixed (zero) waypoints at both ends; the covariance R^-1 is scaled so
/// that its largest entry is 1, so `stddev` is the largest per-waypoint standard deviation.
class SmoothNoise {
 public:
  /// \param waypoints N >= 3
  explicit SmoothNoise(int waypoints);

  int waypoints() const { return waypoints_; }
  /// Covariance of the free waypoints ((N-2) x (N-2)), largest entry 1.
  const Eigen::MatrixXd& covariance() const { return covariance_; }

  /// One noise vector of N values: 0 at both ends, chol(covariance) * z * stddev inside, with
  /// z ~ N(0, I) drawn from `rng`. The same rng state gives the same vector on every machine
  /// (normals come from a portable Box-Muller on the raw 64-bit draws).
  Eigen::VectorXd sample(std::mt19937_64& rng, double stddev) const;

 private:
  int waypoints_;
  Eigen::MatrixXd covariance_;
  Eigen::MatrixXd cholesky_;  // lower triangular
};

/// A standard normal draw from the raw output of `rng` (Box-Muller; two uniform draws each call).
double standard_normal(std::mt19937_64& rng);

}  // namespace sensei::learning
