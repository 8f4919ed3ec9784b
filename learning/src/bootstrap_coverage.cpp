#include "sensei/learning/bootstrap_coverage.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "sensei/engine/seeding.hpp"

namespace sensei::learning {
namespace {}  // namespace

SyntheticProblem synthetic_problem(const SyntheticSettings& s, std::uint64_t seed) {
  if (s.objects < 2 || s.demos < 1 || s.candidates < 2 || !(s.spread > 1.0) ||
      !(s.mean_cost > 0.0)) {
    throw std::invalid_argument(
        "synthetic problem: expected objects >= 2, demos >= 1, candidates >= 2, spread > 1, "
        "mean_cost > 0");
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
  return out;
}

CoverageResult measure_coverage(const SyntheticSettings& settings, const RecoverySettings& recovery,
                                const BootstrapSettings& bootstrap, int problems,
                                std::uint64_t seed) {
  CoverageResult out;
  std::vector<double> widths;
  for (int p = 0; p < problems; ++p) {
    const SyntheticProblem problem =
        synthetic_problem(settings, seed + static_cast<std::uint64_t>(p));
    const std::size_t n = problem.truth.size();
    const RecoveryResult point = recover(problem.sets, n, recovery);
    BootstrapSettings b = bootstrap;
    b.seed = bootstrap.seed + static_cast<std::uint64_t>(p);
    const BootstrapResult result = bootstrap_recovery(problem.sets, n, recovery, b, point);
    if (result.reference < 0) continue;
    ++out.problems;
    for (std::size_t i = 0; i < n; ++i) {
      if (static_cast<int>(i) == result.reference || !result.objects[i].ratio) continue;
      const Interval& r = *result.objects[i].ratio;
      ++out.intervals;
      if (r.contains(problem.truth[i] / problem.truth[result.reference])) ++out.covered;
      widths.push_back(r.low > 0 ? r.high / r.low : 1e300);
    }
  }
  if (!widths.empty()) out.median_width_ratio = quantile(widths, 0.5);
  return out;
}

}  // namespace sensei::learning
