#pragma once
/// \file
/// \brief How well the demonstrations pin each recovered sensitivity (beyond the seed): a
/// two-stage bootstrap of recover() (learning/recovery.hpp).
///
/// Resampling scheme. One draw picks K demonstrations from the K given, uniformly with
/// replacement (a demonstration drawn twice counts twice); for every demonstration picked it picks
/// L samples from its L samples, uniformly with replacement (its alternatives are kept whole);
/// then recover() runs on the draw with the point estimate's settings. Draw d uses its own
/// std::mt19937_64 seeded from (seed, d), so the draws and everything computed from them are the
/// same for any thread count.
///
/// Sensitivities are identified only up to scale (Eq. 1 is scale-free), so besides the interval
/// of each value the result gives the interval of each value divided by the reference object's
/// value in the same draw; the reference is the most sensitive object of the point estimate (the
/// least sensitive one is often at the lower bound or near 0 in some draws, and a ratio to a value
/// near 0 tells little: docs/results.md). Two objects are "separated by the data" when their
/// ratio intervals do not overlap and the point estimate's order of the two holds in at least
/// `level` of the draws; otherwise they are "not separated". Intervals are read from the (1 -
/// level) / 2 and (1 + level) / 2 quantiles of the draws (linear interpolation between order
/// statistics) as IntervalMethod says.

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "sensei/learning/demonstration_samples.hpp"
#include "sensei/learning/recovery.hpp"

namespace sensei::learning {

/// How an interval is read from the draws (on the log scale, where a ratio and its inverse are
/// symmetric; t is the point estimate's log, q_lo and q_hi the draws' quantiles):
/// - kBasic: [2 t - q_hi, 2 t - q_lo], the "basic" bootstrap interval, which corrects for the
///   estimator's bias. Next to a bound it reflects the draws about a point estimate sitting on
///   the bound and the clamp then shrinks it to that point: a value at the lower bound with a
///   third of its draws at the upper bound gets [lower, lower].
/// - kPercentile: [q_lo, q_hi].
/// - kBoundAware (default): kBasic for a value whose point estimate and draws all stay off the
///   bounds; for a value "near a bound" (its point estimate or any of its draws at a bound,
///   kAgreement) the hull of the kBasic and kPercentile intervals, and the same for its ratio
///   when the value or the reference's value is near a bound. An interval is a single point only
///   when all its draws agree (kAgreement): one whose ends agree while some draws do not is
///   widened to the nearest such draw on either side.
///   Why (90 % intervals on synthetic problems, bootstrap_coverage.hpp, 200 problems per
///   configuration, docs/results.md): with the extreme true values on the bounds kBasic held the
///   true ratio 63-75 % of the time and the true value 66-72 %; kPercentile 83-90 % and 86-91 %;
///   the hull 87-93 % and 86-92 %. With the bounds far off kBasic holds 87-93 % and kPercentile
///   only 78-84 % (it does not correct the bias towards small values), and the rule 89-93 %, so
///   the hull is taken only near a bound. Its cost there: wider intervals (median high / low 3.1
///   against kBasic's 2.2 at 4 objects and 50 demonstrations), and at 20 demonstrations with far
///   bounds, where some draws reach them, 4,800 against 750.
/// Every interval is clamped to the range the draws can take: the recovery bounds for a value,
/// [lower / upper, upper / lower] for a ratio.
enum class IntervalMethod { kBasic, kPercentile, kBoundAware };

/// "basic", "percentile", "bound-aware".
std::string method_name(IntervalMethod method);

/// Two positive values agree when their logs differ by at most this (a relative difference of
/// 1e-6); a value is at a bound when it agrees with it.
inline constexpr double kAgreement = 1e-6;

/// \brief Settings of bootstrap_recovery().
struct BootstrapSettings {
  int draws = 200;               ///< bootstrap draws, >= 2
  double level = 0.9;            ///< coverage of every interval, in (0, 1)
  std::uint64_t seed = 1;        ///< seed of the resampling
  bool resample_samples = true;  ///< second stage on (false: demonstrations only)
  IntervalMethod method = IntervalMethod::kBoundAware;
};

/// Throws std::invalid_argument naming the setting when `settings` are out of range.
void check_settings(const BootstrapSettings& settings);

/// \brief The recovery bounds the draws were recovered within (RecoverySettings::lower, upper).
struct Bounds {
  double lower = 0.1, upper = 1000;  ///< 0 < lower < upper
};

/// \brief A closed interval [low, high].
struct Interval {
  double low = 0.0, high = 0.0;
  bool contains(double x) const { return low <= x && x <= high; }
  bool overlaps(const Interval& o) const { return low <= o.high && o.low <= high; }
};

/// \brief What the draws say about one object.
struct ObjectSpread {
  int draws_with_value = 0;               ///< draws in which the object was identifiable
  std::optional<Interval> value;          ///< interval of S_i (same units as the bounds)
  std::optional<Interval> ratio;          ///< interval of S_i / S_reference
  double at_lower = 0.0, at_upper = 0.0;  ///< share of its draws at the lower / upper bound
  /// Near a bound (IntervalMethod::kBoundAware): its point estimate or any of its draws at a
  /// bound. False for an object without a value in the point estimate or in every draw.
  bool near_bound = false;
};

/// \brief The outcome of bootstrap_recovery().
struct BootstrapResult {
  int draws = 0;
  double level = 0.0;
  /// The most sensitive object of the point estimate (lowest index among equals); -1 when the
  /// point estimate has no value.
  int reference = -1;
  std::vector<ObjectSpread> objects;  ///< one per object
  /// Per draw, per object: the recovered value, or empty when unidentifiable in that draw.
  std::vector<std::vector<std::optional<double>>> values;
  /// Pairs (i < j) of objects with a value in the point estimate: separated when their ratio
  /// intervals do not overlap (the reference's ratio is exactly 1) and their order holds in at
  /// least `level` of the draws; every other pair is not separated.
  std::vector<std::pair<int, int>> separated, not_separated;
  /// Pairs (i < j) whose order in the point estimate (S_i < S_j or S_i > S_j) holds in fewer
  /// than `level` of the draws with both values (`below`); each is also in not_separated. Pairs
  /// tied in the point estimate (their values agree, kAgreement) are in not_separated only.
  std::vector<std::pair<int, int>> order_not_supported;
  /// below[i][j]: share of the draws with both values in which S_i < S_j (n x n; 0 on the
  /// diagonal and where no draw has both).
  std::vector<std::vector<double>> below;
};

/// The q-quantile (q in [0, 1]) of `values` with linear interpolation between order statistics
/// (Hyndman and Fan's type 7, R's default). Throws std::invalid_argument for no values or q out of
/// range.
double quantile(std::vector<double> values, double q);

/// Resamples `sets` (one per demonstration, `object_count` features each) as above and recovers
/// every draw with `recovery`; `point` is recover()'s result on the original sets (for the
/// reference and the separated pairs). `answers` are constraints of every draw's recovery, as
/// in recover(), so every draw orders the answered pairs as the answers do (unless the draw's
/// demonstrations contradict one). Throws std::invalid_argument for bad settings, features or
/// answers.
BootstrapResult bootstrap_recovery(const std::vector<FeatureSet>& sets, std::size_t object_count,
                                   const RecoverySettings& recovery,
                                   const BootstrapSettings& settings, const RecoveryResult& point,
                                   const std::vector<Answer>& answers = {});

/// Everything of `result` but its draws from its draws: reads `result.values` (per draw, per
/// object: a value within `bounds`, or empty) and fills draws, level, reference, objects, below and
/// the pairs, with `point` (recover()'s result on the original sets, one value per object of
/// every draw) as in bootstrap_recovery(), which calls it. Throws std::invalid_argument for bad
/// settings or bounds, a draw of another size or a value that is not positive and finite.
void summarize_draws(BootstrapResult& result, const RecoveryResult& point, const Bounds& bounds,
                     const BootstrapSettings& settings);

/// Values to plan with under the uncertainty: per object, S_base x the q-quantile of S_i / S_base
/// over the draws, where the base is the least sensitive object of the point estimate (lowest
/// index among equals) and S_base its point value, so the scale is the point estimate's and the
/// base keeps its value. q = 0.95 is cautious: every object costs as much, relative to the least
/// sensitive one, as 95 % of the draws allow. Empty for an object without a value in the point
/// estimate or in every draw. Throws std::invalid_argument for q outside [0, 1].
std::vector<std::optional<double>> quantile_values(const BootstrapResult& result,
                                                   const RecoveryResult& point, double q);

}  // namespace sensei::learning
