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
///
/// Bounded problems (`bound_margin` >= 1) come with recovery bounds around the truth: the least
/// sensitive object's true value divided by the margin and the most sensitive one's multiplied by
/// it (margin 1: both sit on a bound), in the units recover() reports (the true value times the
/// problem's largest feature, recover() dividing the features by it). There the value intervals
/// can be checked too; `volume_cap` then keeps the largest feature the same in (nearly) every
/// bootstrap draw, so a draw's values are in the point estimate's units.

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
  /// 0: no bounds; >= 1: the problem's bounds (above) lie this factor beyond its extreme values.
  double bound_margin = 0.0;
  /// 0: volumes as drawn; > 0: every volume capped at this (mean 1 before the cap).
  double volume_cap = 0.0;
};

/// \brief A synthetic problem: its true sensitivities (scaled as the expert used them) and the
/// feature sets of its demonstrations.
struct SyntheticProblem {
  std::vector<double> truth;
  std::vector<FeatureSet> sets;
  double units = 0.0;  ///< the largest feature: recover() gives truth x units
  /// The bounds of a bounded problem, in recover()'s units (both 0 without bound_margin).
  double lower = 0.0, upper = 0.0;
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
  /// Bounded problems only (0 otherwise): value intervals checked (every object) and those
  /// holding the true value (truth x units).
  int value_intervals = 0, value_covered = 0;
  double value_share() const {
    return value_intervals > 0 ? static_cast<double>(value_covered) / value_intervals : 0.0;
  }
};

/// Draws `problems` problems (seeds seed, seed + 1, ...), recovers each with `recovery`,
/// bootstraps it with `bootstrap` and counts the ratio intervals S_i / S_reference that contain
/// the true S_i / S_reference. Problems whose point estimate lacks a reference are skipped.
/// Bounded problems are recovered within their own bounds (`recovery`'s start clamped into them)
/// and their value intervals are checked as well.
CoverageResult measure_coverage(const SyntheticSettings& settings, const RecoverySettings& recovery,
                                const BootstrapSettings& bootstrap, int problems,
                                std::uint64_t seed);

/// As measure_coverage() for each of `methods` (one result each, in order) from the same draws:
/// the problems are recovered and bootstrapped once and every method reads its intervals from
/// them (`bootstrap.method` is ignored).
std::vector<CoverageResult> measure_coverage(const SyntheticSettings& settings,
                                             const RecoverySettings& recovery,
                                             const BootstrapSettings& bootstrap,
                                             const std::vector<IntervalMethod>& methods,
                                             int problems, std::uint64_t seed);

}  // namespace sensei::learning
