#include "sensei/learning/bootstrap_coverage.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "sensei/engine/seeding.hpp"

namespace sensei::learning {
namespace {

// `x` within `interval`, counting a value that agrees with an end (kAgreement) as inside: the
// true values of a bounded problem sit on a bound, and a true ratio computed in other units may
// differ from the interval's end in the last bit.
bool holds(const Interval& interval, double x) {
  const auto agree = [](double a, double b) { return std::abs(std::log(a / b)) <= kAgreement; };
  return interval.contains(x) || agree(x, interval.low) || agree(x, interval.high);
}

}  // namespace
SyntheticProblem synthetic_problem(const SyntheticSettings& s, std::uint64_t seed) {
  if (s.objects < 2 || s.demos < 1 || s.candidates < 2 || !(s.spread > 1.0) ||
      !(s.mean_cost > 0.0) || !(s.bound_margin == 0.0 || s.bound_margin >= 1.0) ||
      !(s.volume_cap >= 0.0)) {
    throw std::invalid_argument(
        "synthetic problem: expected objects >= 2, demos >= 1, candidates >= 2, spread > 1, "
        "mean_cost > 0, bound_margin 0 or >= 1, volume_cap >= 0");
  }
  std::mt19937_64 rng(seed);
  SyntheticProblem out;
  if (!s.truth.empty() &&
      (static_cast<int>(s.truth.size()) != s.objects ||
       !std::all_of(s.truth.begin(), s.truth.end(), [](double t) { return t > 0.0; }))) {
    throw std::invalid_argument("synthetic problem: expected one positive truth per object");
  }
  for (int i = 0; i < s.objects; ++i) {
    const double random = std::exp(engine::uniform01(rng) * std::log(s.spread));
    out.truth.push_back(s.truth.empty() ? random : s.truth[i]);
  }
  std::vector<std::vector<std::vector<double>>> candidates(s.demos);
  double total = 0.0;
  for (auto& demo : candidates) {
    for (int c = 0; c < s.candidates; ++c) {
      std::vector<double> v(s.objects, 0.0);
      for (int i = 0; i < s.objects; ++i) {
        if (engine::uniform01(rng) < 0.5) v[i] = -std::log(1.0 - engine::uniform01(rng));
        if (s.volume_cap > 0.0) v[i] = std::min(v[i], s.volume_cap);
        out.units = std::max(out.units, v[i]);
      }
      for (int i = 0; i < s.objects; ++i) total += out.truth[i] * v[i];
      demo.push_back(std::move(v));
    }
  }
  const double scale = s.mean_cost * s.demos * s.candidates / std::max(total, 1e-300);
  for (double& t : out.truth) t *= scale;
  for (auto& demo : candidates) {
    std::vector<double> weight;
    double sum = 0.0, lowest = 1e300;
    for (const auto& v : demo) {
      double cost = 0.0;
      for (int i = 0; i < s.objects; ++i) cost += out.truth[i] * v[i];
      weight.push_back(cost);
      lowest = std::min(lowest, cost);
    }
    for (double& w : weight) sum += (w = std::exp(lowest - w));
    double u = engine::uniform01(rng) * sum;
    std::size_t chosen = 0;
    while (chosen + 1 < weight.size() && u >= weight[chosen]) u -= weight[chosen++];
    FeatureSet set;
    set.demo = demo[chosen];
    for (std::size_t c = 0; c < demo.size(); ++c)
      if (c != chosen) set.samples.push_back(demo[c]);
    out.sets.push_back(std::move(set));
  }
  if (s.bound_margin >= 1.0) {
    const auto [lo, hi] = std::minmax_element(out.truth.begin(), out.truth.end());
    out.lower = *lo * out.units / s.bound_margin;
    out.upper = *hi * out.units * s.bound_margin;
  }
  return out;
}

std::vector<CoverageResult> measure_coverage(const SyntheticSettings& settings,
                                             const RecoverySettings& recovery,
                                             const BootstrapSettings& bootstrap,
                                             const std::vector<IntervalMethod>& methods,
                                             int problems, std::uint64_t seed) {
  std::vector<CoverageResult> out(methods.size());
  std::vector<std::vector<double>> widths(methods.size());
  for (int p = 0; p < problems; ++p) {
    const SyntheticProblem problem =
        synthetic_problem(settings, seed + static_cast<std::uint64_t>(p));
    const std::size_t n = problem.truth.size();
    RecoverySettings r = recovery;
    if (problem.upper > 0.0) {
      r.lower = problem.lower;
      r.upper = problem.upper;
    }
    const RecoveryResult point = recover(problem.sets, n, r);
    BootstrapSettings b = bootstrap;
    b.seed = bootstrap.seed + static_cast<std::uint64_t>(p);
    BootstrapResult result = bootstrap_recovery(problem.sets, n, r, b, point);
    if (result.reference < 0) continue;
    for (std::size_t m = 0; m < methods.size(); ++m) {
      b.method = methods[m];
      summarize_draws(result, point, {r.lower, r.upper}, b);
      CoverageResult& c = out[m];
      ++c.problems;
      for (std::size_t i = 0; i < n; ++i) {
        const ObjectSpread& o = result.objects[i];
        if (problem.upper > 0.0 && o.value) {
          ++c.value_intervals;
          if (holds(*o.value, problem.truth[i] * problem.units)) ++c.value_covered;
        }
        if (static_cast<int>(i) == result.reference || !o.ratio) continue;
        ++c.intervals;
        if (holds(*o.ratio, problem.truth[i] / problem.truth[result.reference])) ++c.covered;
        widths[m].push_back(o.ratio->low > 0 ? o.ratio->high / o.ratio->low : 1e300);
      }
    }
  }
  for (std::size_t m = 0; m < methods.size(); ++m) {
    if (!widths[m].empty()) out[m].median_width_ratio = quantile(widths[m], 0.5);
  }
  return out;
}

CoverageResult measure_coverage(const SyntheticSettings& settings, const RecoverySettings& recovery,
                                const BootstrapSettings& bootstrap, int problems,
                                std::uint64_t seed) {
  return measure_coverage(settings, recovery, bootstrap, {bootstrap.method}, problems, seed)[0];
}

}  // namespace sensei::learning
