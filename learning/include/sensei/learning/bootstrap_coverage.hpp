#pragma once
/// \file
/// \brief Synthetic recovery problems with known sensitivities, and how often bootstrap intervals
/// (learning/bootstrap.hpp) contain the true ratios.
///
/// A synthetic problem draws per object a true sensitivity S_i = exp(u), u uniform in
/// [0, ln(spread)], and per demonstration `candidates` feature vectors: each object is deformed by
/// a candidate with probability 1/2, by an exponentially distributed volume (mean 1). The
/// demonstration is the candidate an expert picks with the probability PIIRL assumes (seed Eq. 1,
/// the loglik form of learning/recovery.hpp): P(c) proportional to exp(-S.V_c), with S scaled so
/// that the mean cost of a candidate is `mean_cost`; the other candidates are its samples.

#include <cstdint>
#include <vector>

#include "sensei/learning/bootstrap.hpp"

namespace sensei::learning {

/// \brief One synthetic problem's shape.
struct SyntheticSettings {
  int objects = 4;         ///< >= 2
  int demos = 10;          ///< >= 1
  int candidates = 30;     ///< per demonstration, >= 2 (the demonstration and its samples)
  double spread = 20.0;    ///< largest over smallest true sensitivity, > 1
  double mean_cost = 3.0;  ///< mean S.V of a candidate, > 0
  /// Relative true sensitivities (one per object, > 0) instead of random ones; still scaled to
  /// `mean_cost`.
  std::vector<double> truth;
};

/// \brief A synthetic problem: its true sensitivities (scaled as the expert used them) and the
/// feature sets of its demonstrations.
struct SyntheticProblem {
  std::vector<double> truth;
  std::vector<FeatureSet> sets;
};

/// Draws one problem from `seed`. Throws std::invalid_argument for settings out of range.
SyntheticProblem synthetic_problem(const SyntheticSettings& settings, std::uint64_t seed);

/// \brief Coverage over many problems.
struct CoverageResult {
  int problems = 0;
  int intervals = 0;  ///< ratio intervals checked (objects other than the reference)
  int covered = 0;    ///< of which contain the true ratio
  double share() const { return intervals > 0 ? static_cast<double>(covered) / intervals : 0.0; }
  /// Median over the intervals of high / low (how wide a typical interval is).
  double median_width_ratio = 0.0;
};

/// Draws `problems` problems (seeds seed, seed + 1, ...), recovers each with `recovery`,
/// bootstraps it with `bootstrap` and counts the ratio intervals S_i / S_reference that contain
/// the true S_i / S_reference. Problems whose point estimate lacks a reference are skipped.
CoverageResult measure_coverage(const SyntheticSettings& settings, const RecoverySettings& recovery,
                                const BootstrapSettings& bootstrap, int problems,
                                std::uint64_t seed);

}  // namespace sensei::learning
