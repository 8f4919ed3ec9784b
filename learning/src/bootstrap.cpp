#include "sensei/learning/bootstrap.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <tuple>

#include "sensei/engine/seeding.hpp"

namespace sensei::learning {
namespace {

// Uniform in [0, n) from 53 random bits (the same on every standard library, unlike
// std::uniform_int_distribution).
std::size_t pick(std::mt19937_64& rng, std::size_t n) {
  const double u = engine::uniform01(rng);
  return std::min(n - 1, static_cast<std::size_t>(u * static_cast<double>(n)));
}

std::vector<FeatureSet> resample(const std::vector<FeatureSet>& sets, bool samples,
                                 std::mt19937_64& rng) {
  std::vector<FeatureSet> out;
  out.reserve(sets.size());
  for (std::size_t k = 0; k < sets.size(); ++k) {
    const FeatureSet& from = sets[pick(rng, sets.size())];
    FeatureSet set;
    set.demo = from.demo;
    set.alternatives = from.alternatives;
    if (samples && !from.samples.empty()) {
      set.samples.reserve(from.samples.size());
      for (std::size_t l = 0; l < from.samples.size(); ++l)
        set.samples.push_back(from.samples[pick(rng, from.samples.size())]);
    } else {
      set.samples = from.samples;
    }
    out.push_back(std::move(set));
  }
  return out;
}

bool agree(double x, double y) {
  return std::abs(std::log(x) - std::log(y)) <= kAgreement;
}

// What an interval is read from: the draws of a positive quantity, its point estimate and the
// range [floor, ceiling] its draws can take.
struct Draws {
  std::vector<double> values;  // sorted
  double point = 0.0;
  double floor = 0.0, ceiling = 0.0;
};

Interval hull(const Interval& a, const Interval& b) {
  return {std::min(a.low, b.low), std::max(a.high, b.high)};
}

// Clamps to [floor, ceiling] and snaps an end that agrees with a bound onto it (exp(log(x)) need
// not give x back).
Interval clamp_to(Interval in, const Draws& d) {
  in.low = std::clamp(in.low, d.floor, d.ceiling);
  in.high = std::clamp(in.high, d.floor, d.ceiling);
  for (double* end : {&in.low, &in.high}) {
    if (agree(*end, d.floor)) *end = d.floor;
    if (agree(*end, d.ceiling)) *end = d.ceiling;
  }
  return in;
}

// A single point only where every draw agrees: an interval whose ends agree is widened to the
// nearest draws on either side that do not agree with it.
Interval widen_point(Interval in, const Draws& d) {
  if (!agree(in.low, in.high)) return in;
  double above = in.high;
  for (auto it = d.values.rbegin(); it != d.values.rend(); ++it) {
    if (*it > in.high && !agree(*it, in.high)) above = *it;  // the smallest such draw
  }
  double below = in.low;
  for (double x : d.values) {
    if (x < in.low && !agree(x, in.low)) below = x;  // the largest such draw
  }
  return {below, above};
}

// The interval of a positive quantity from its draws (on the log scale, where ratios are
// symmetric): percentile [q_lo, q_hi], basic [2 t - q_hi, 2 t - q_lo] with t the point
// estimate's log, or as kBoundAware says with `bounded` (near a bound; IntervalMethod).
Interval read_interval(const Draws& d, double level, IntervalMethod method, bool bounded) {
  std::vector<double> logs;
  logs.reserve(d.values.size());
  for (double x : d.values) logs.push_back(std::log(x));
  const double lo = quantile(logs, 0.5 * (1.0 - level));
  const double hi = quantile(logs, 0.5 * (1.0 + level));
  const double t = std::log(d.point);
  const Interval percentile{std::exp(lo), std::exp(hi)};
  const Interval basic{std::exp(2.0 * t - hi), std::exp(2.0 * t - lo)};
  if (method == IntervalMethod::kPercentile) return clamp_to(percentile, d);
  if (method == IntervalMethod::kBasic) return clamp_to(basic, d);
  return widen_point(clamp_to(bounded ? hull(basic, percentile) : basic, d), d);
}

// Share of `values` at the lower / upper bound.
std::pair<double, double> bound_shares(const std::vector<double>& values, double lower,
                                       double upper) {
  if (values.empty()) return {0.0, 0.0};
  double at_lower = 0.0, at_upper = 0.0;
  for (double x : values) {
    if (agree(x, lower)) at_lower += 1.0;
    if (agree(x, upper)) at_upper += 1.0;
  }
  const double n = static_cast<double>(values.size());
  return {at_lower / n, at_upper / n};
}

// Whether a value is near a bound (IntervalMethod::kBoundAware): its point estimate or any of
// its draws at a bound.
bool near_bound(const ObjectSpread& o, double point, const Bounds& bounds) {
  return agree(point, bounds.lower) || agree(point, bounds.upper) || o.at_lower > 0.0 ||
         o.at_upper > 0.0;
}

// The reference: the most sensitive object of the point estimate (lowest index among equals).
int reference_of(const RecoveryResult& point) {
  int out = -1;
  for (std::size_t i = 0; i < point.sensitivities.size(); ++i) {
    if (!point.sensitivities[i]) continue;
    if (out < 0 || *point.sensitivities[i] > *point.sensitivities[out]) out = static_cast<int>(i);
  }
  return out;
}

// Fills out.objects from out.values.
void spread_objects(BootstrapResult& out, const RecoveryResult& point, const Bounds& bounds,
                    const BootstrapSettings& settings) {
  const std::size_t n = point.sensitivities.size();
  out.objects.assign(n, ObjectSpread{});
  std::vector<Draws> values(n), ratios(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (const auto& draw : out.values) {
      if (!draw[i]) continue;
      values[i].values.push_back(*draw[i]);
      if (out.reference >= 0 && draw[out.reference])
        ratios[i].values.push_back(*draw[i] / *draw[out.reference]);
    }
    std::sort(values[i].values.begin(), values[i].values.end());
    std::sort(ratios[i].values.begin(), ratios[i].values.end());
    ObjectSpread& o = out.objects[i];
    o.draws_with_value = static_cast<int>(values[i].values.size());
    std::tie(o.at_lower, o.at_upper) = bound_shares(values[i].values, bounds.lower, bounds.upper);
    if (point.sensitivities[i] && !values[i].values.empty()) {
      values[i].point = *point.sensitivities[i];
      values[i].floor = bounds.lower;
      values[i].ceiling = bounds.upper;
      o.near_bound = near_bound(o, values[i].point, bounds);
    }
  }
  const bool reference_near = out.reference >= 0 && out.objects[out.reference].near_bound;
  for (std::size_t i = 0; i < n; ++i) {
    ObjectSpread& o = out.objects[i];
    if (!point.sensitivities[i] || values[i].values.empty()) continue;
    o.value = read_interval(values[i], settings.level, settings.method, o.near_bound);
    if (out.reference < 0 || ratios[i].values.empty()) continue;
    Draws& r = ratios[i];
    r.point = *point.sensitivities[i] / *point.sensitivities[out.reference];
    r.floor = bounds.lower / bounds.upper;
    r.ceiling = bounds.upper / bounds.lower;
    o.ratio = read_interval(r, settings.level, settings.method, o.near_bound || reference_near);
  }
}

// Fills out.below and the pairs from out.values and out.objects.
void order_pairs(BootstrapResult& out, const RecoveryResult& point, double level) {
  const std::size_t n = point.sensitivities.size();
  out.below.assign(n, std::vector<double>(n, 0.0));
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      if (i == j) continue;
      int both = 0, less = 0;
      for (const auto& draw : out.values) {
        if (!draw[i] || !draw[j]) continue;
        ++both;
        if (*draw[i] < *draw[j]) ++less;
      }
      if (both > 0) out.below[i][j] = static_cast<double>(less) / both;
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      if (!point.sensitivities[i] || !point.sensitivities[j]) continue;
      const double si = *point.sensitivities[i], sj = *point.sensitivities[j];
      const auto& a = out.objects[i].ratio;
      const auto& b = out.objects[j].ratio;
      const bool tied = agree(si, sj);
      // Share of the draws in which the point estimate's order holds.
      const double support = tied ? 0.0 : (si < sj ? out.below[i][j] : out.below[j][i]);
      const bool order_held = !tied && support >= level - 1e-12;
      if (!tied && !order_held)
        out.order_not_supported.emplace_back(static_cast<int>(i), static_cast<int>(j));
      const bool apart = a && b && !a->overlaps(*b) && order_held;
      (apart ? out.separated : out.not_separated)
          .emplace_back(static_cast<int>(i), static_cast<int>(j));
    }
  }
}

}  // namespace

std::string method_name(IntervalMethod method) {
  switch (method) {
    case IntervalMethod::kBasic:
      return "basic";
    case IntervalMethod::kPercentile:
      return "percentile";
    case IntervalMethod::kBoundAware:
      break;
  }
  return "bound-aware";
}

void check_settings(const BootstrapSettings& settings) {
  if (settings.draws < 2) {
    throw std::invalid_argument("bootstrap draws: expected at least 2, got " +
                                std::to_string(settings.draws));
  }
  if (!(settings.level > 0.0 && settings.level < 1.0)) {
    throw std::invalid_argument("bootstrap level: expected a number in (0, 1)");
  }
}

double quantile(std::vector<double> values, double q) {
  if (values.empty()) throw std::invalid_argument("quantile of no values");
  if (!(q >= 0.0 && q <= 1.0)) throw std::invalid_argument("quantile: q must be in [0, 1]");
  std::sort(values.begin(), values.end());
  const double h = q * static_cast<double>(values.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(values.size() - 1, lo + 1);
  return values[lo] + (h - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

void summarize_draws(BootstrapResult& result, const RecoveryResult& point, const Bounds& bounds,
                     const BootstrapSettings& settings) {
  check_settings(settings);
  if (!(bounds.lower > 0.0 && bounds.upper > bounds.lower)) {
    throw std::invalid_argument("bootstrap bounds: expected 0 < lower < upper");
  }
  const std::size_t n = point.sensitivities.size();
  for (const auto& draw : result.values) {
    if (draw.size() != n) {
      throw std::invalid_argument("bootstrap: a draw has " + std::to_string(draw.size()) +
                                  " objects, expected " + std::to_string(n));
    }
    for (const auto& x : draw) {
      if (x && !(*x > 0.0 && std::isfinite(*x)))
        throw std::invalid_argument("bootstrap: a drawn value is not positive and finite");
    }
  }
  for (const auto& x : point.sensitivities) {
    if (x && !(*x > 0.0 && std::isfinite(*x)))
      throw std::invalid_argument("bootstrap: a point value is not positive and finite");
  }
  result.draws = static_cast<int>(result.values.size());
  result.level = settings.level;
  result.reference = reference_of(point);
  result.separated.clear();
  result.not_separated.clear();
  result.order_not_supported.clear();
  spread_objects(result, point, bounds, settings);
  order_pairs(result, point, settings.level);
}

BootstrapResult bootstrap_recovery(const std::vector<FeatureSet>& sets, std::size_t object_count,
                                   const RecoverySettings& recovery,
                                   const BootstrapSettings& settings, const RecoveryResult& point,
                                   const std::vector<Answer>& answers) {
  check_settings(settings);
  check_settings(recovery);
  if (point.sensitivities.size() != object_count) {
    throw std::invalid_argument("bootstrap: the point estimate has " +
                                std::to_string(point.sensitivities.size()) + " objects, expected " +
                                std::to_string(object_count));
  }
  BootstrapResult out;
  out.draws = settings.draws;
  out.level = settings.level;
  out.values.assign(settings.draws, std::vector<std::optional<double>>(object_count));
  tbb::parallel_for(0, settings.draws, [&](int d) {
    std::mt19937_64 rng(
        engine::splitmix64(settings.seed ^ engine::splitmix64(static_cast<std::uint64_t>(d) + 1)));
    const std::vector<FeatureSet> draw = resample(sets, settings.resample_samples, rng);
    out.values[d] = recover(draw, object_count, recovery, {}, answers).sensitivities;
  });

  summarize_draws(out, point, {recovery.lower, recovery.upper}, settings);
  return out;
}

std::vector<std::optional<double>> quantile_values(const BootstrapResult& result,
                                                   const RecoveryResult& point, double q) {
  if (!(q >= 0.0 && q <= 1.0)) throw std::invalid_argument("quantile: q must be in [0, 1]");
  const std::size_t n = point.sensitivities.size();
  std::vector<std::optional<double>> out(n);
  int base = -1;
  for (std::size_t i = 0; i < n; ++i) {
    if (point.sensitivities[i] &&
        (base < 0 || *point.sensitivities[i] < *point.sensitivities[base]))
      base = static_cast<int>(i);
  }
  if (base < 0) return out;
  const double scale = *point.sensitivities[base];
  out[base] = scale;
  for (std::size_t i = 0; i < n; ++i) {
    if (static_cast<int>(i) == base || !point.sensitivities[i]) continue;
    std::vector<double> ratios;
    for (const auto& draw : result.values) {
      if (draw[i] && draw[base]) ratios.push_back(*draw[i] / *draw[base]);
    }
    if (!ratios.empty()) out[i] = scale * quantile(std::move(ratios), q);
  }
  return out;
}

}  // namespace sensei::learning
