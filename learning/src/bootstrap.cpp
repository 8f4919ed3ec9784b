#include "sensei/learning/bootstrap.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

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

// The interval of a positive quantity from its draws and its point estimate, on the log scale
// (where ratios are symmetric): percentile [q_lo, q_hi], or basic [2 t - q_hi, 2 t - q_lo] with
// t the point estimate's log.
// Both are clamped to [floor, ceiling], the range the draws can take.
std::optional<Interval> log_interval(const std::vector<double>& draws, double point,
                                     const BootstrapSettings& settings, double floor,
                                     double ceiling) {
  if (draws.empty() || !(point > 0.0)) return std::nullopt;
  std::vector<double> logs;
  logs.reserve(draws.size());
  for (double x : draws) logs.push_back(std::log(x));
  const double lo = quantile(logs, 0.5 * (1.0 - settings.level));
  const double hi = quantile(logs, 0.5 * (1.0 + settings.level));
  if (settings.method == IntervalMethod::kPercentile) return Interval{std::exp(lo), std::exp(hi)};
  const double t = std::log(point);
  return Interval{std::clamp(std::exp(2.0 * t - hi), floor, ceiling),
                  std::clamp(std::exp(2.0 * t - lo), floor, ceiling)};
}

}  // namespace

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

  for (std::size_t i = 0; i < object_count; ++i) {
    if (!point.sensitivities[i]) continue;
    if (out.reference < 0 || *point.sensitivities[i] > *point.sensitivities[out.reference])
      out.reference = static_cast<int>(i);
  }
  const double tolerance = 1e-9 * (recovery.upper - recovery.lower);
  out.objects.resize(object_count);
  for (std::size_t i = 0; i < object_count; ++i) {
    ObjectSpread& o = out.objects[i];
    std::vector<double> values, ratios;
    for (const auto& draw : out.values) {
      if (!draw[i]) continue;
      values.push_back(*draw[i]);
      if (*draw[i] <= recovery.lower + tolerance) o.at_lower += 1.0;
      if (*draw[i] >= recovery.upper - tolerance) o.at_upper += 1.0;
      if (out.reference >= 0 && draw[out.reference])
        ratios.push_back(*draw[i] / *draw[out.reference]);
    }
    o.draws_with_value = static_cast<int>(values.size());
    if (!values.empty()) {
      o.at_lower /= static_cast<double>(values.size());
      o.at_upper /= static_cast<double>(values.size());
    }
    if (point.sensitivities[i]) {
      o.value =
          log_interval(values, *point.sensitivities[i], settings, recovery.lower, recovery.upper);
      if (out.reference >= 0) {
        o.ratio = log_interval(
            ratios, *point.sensitivities[i] / *point.sensitivities[out.reference], settings,
            recovery.lower / recovery.upper, recovery.upper / recovery.lower);
      }
    }
  }

  out.below.assign(object_count, std::vector<double>(object_count, 0.0));
  for (std::size_t i = 0; i < object_count; ++i) {
    for (std::size_t j = 0; j < object_count; ++j) {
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
  for (std::size_t i = 0; i < object_count; ++i) {
    for (std::size_t j = i + 1; j < object_count; ++j) {
      if (!point.sensitivities[i] || !point.sensitivities[j]) continue;
      const auto& a = out.objects[i].ratio;
      const auto& b = out.objects[j].ratio;
      const bool apart = a && b && !a->overlaps(*b);
      (apart ? out.separated : out.not_separated)
          .emplace_back(static_cast<int>(i), static_cast<int>(j));
    }
  }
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
