#include "sensei/learning/information_selector.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "sensei/engine/seeding.hpp"

namespace sensei::learning {
namespace {

// The ranks of `graph`: objects joined by directed paths both ways share one; per rank the
// bitmask of ranks that must come before it.
struct Ranks {
  std::vector<int> of;  // per object
  std::vector<std::uint32_t> before;
  int count() const { return static_cast<int>(before.size()); }
};

Ranks ranks_of(const PreferenceGraph& graph) {
  const int n = graph.object_count();
  Ranks r;
  r.of.assign(n, -1);
  std::vector<int> first;  // a representative per rank
  for (int o = 0; o < n; ++o) {
    for (int k = 0; k < static_cast<int>(first.size()); ++k) {
      if (graph.path_exists(o, first[k]) && graph.path_exists(first[k], o)) {
        r.of[o] = k;
        break;
      }
    }
    if (r.of[o] < 0) {
      r.of[o] = static_cast<int>(first.size());
      first.push_back(o);
    }
  }
  const int ranks = static_cast<int>(first.size());
  if (ranks > kMaxInformationRanks) {
    throw std::invalid_argument("information selector: " + std::to_string(ranks) +
                                " ranks, at most " + std::to_string(kMaxInformationRanks) +
                                " are supported");
  }
  r.before.assign(ranks, 0);
  for (int a = 0; a < ranks; ++a) {
    for (int b = 0; b < ranks; ++b) {
      if (a != b && graph.path_exists(first[a], first[b])) r.before[b] |= 1u << a;
    }
  }
  return r;
}

}  // namespace

OrderDistribution order_distribution(const PreferenceGraph& graph) {
  const Ranks r = ranks_of(graph);
  const int m = r.count();
  const std::uint32_t full = m == 32 ? ~0u : (1u << m) - 1u;
  // prefix[S]: orders of S placed first (S closed under "before"); suffix[S]: orders of the rest
  // once S is placed.
  std::vector<double> prefix(std::size_t{1} << m, 0.0), suffix(std::size_t{1} << m, 0.0);
  prefix[0] = 1.0;
  for (std::uint32_t s = 0; s < full; ++s) {
    if (prefix[s] == 0.0) continue;
    for (int v = 0; v < m; ++v) {
      if (!(s >> v & 1u) && (r.before[v] & ~s) == 0) prefix[s | 1u << v] += prefix[s];
    }
  }
  suffix[full] = 1.0;
  for (std::uint32_t s = full; s-- > 0;) {
    if (prefix[s] == 0.0) continue;  // not a closed prefix
    for (int v = 0; v < m; ++v) {
      if (!(s >> v & 1u) && (r.before[v] & ~s) == 0) suffix[s] += suffix[s | 1u << v];
    }
  }
  // before[a][b]: orders in which rank a is placed while b is not yet placed.
  std::vector<std::vector<double>> before(m, std::vector<double>(m, 0.0));
  for (std::uint32_t s = 0; s < full; ++s) {
    if (prefix[s] == 0.0) continue;
    for (int a = 0; a < m; ++a) {
      if ((s >> a & 1u) || (r.before[a] & ~s) != 0) continue;
      const double ways = prefix[s] * suffix[s | 1u << a];
      for (int b = 0; b < m; ++b) {
        if (b != a && !(s >> b & 1u)) before[a][b] += ways;
      }
    }
  }
  OrderDistribution out;
  out.orders = prefix[full];
  const int n = graph.object_count();
  out.less.assign(n, std::vector<double>(n, 0.0));
  for (int a = 0; a < n; ++a) {
    for (int b = 0; b < n; ++b) {
      if (r.of[a] != r.of[b]) out.less[a][b] = before[r.of[a]][r.of[b]] / out.orders;
    }
  }
  return out;
}

double answer_entropy(double p) {
  if (!(p > 0.0 && p < 1.0)) return 0.0;
  return -(p * std::log2(p) + (1.0 - p) * std::log2(1.0 - p));
}

std::optional<InformativePair> most_informative_pair(const PreferenceGraph& graph,
                                                     const AdjacencyGraph& adjacency,
                                                     const std::vector<std::pair<int, int>>& asked,
                                                     std::mt19937_64& rng) {
  auto was_asked = [&](int a, int b) {
    return std::any_of(asked.begin(), asked.end(), [&](const std::pair<int, int>& q) {
      return (q.first == a && q.second == b) || (q.first == b && q.second == a);
    });
  };
  std::vector<std::pair<int, int>> open;
  for (const auto& [a, b] : adjacency.pairs()) {
    if (!graph.ranked(a, b) && !was_asked(a, b)) open.emplace_back(a, b);
  }
  if (open.empty()) return std::nullopt;
  const OrderDistribution d = order_distribution(graph);
  std::vector<InformativePair> best;
  for (const auto& [a, b] : open) {
    const InformativePair pair{a, b, d.less[a][b], answer_entropy(d.less[a][b])};
    if (!best.empty() && pair.information < best.front().information - 1e-12) continue;
    if (!best.empty() && pair.information > best.front().information + 1e-12) best.clear();
    best.push_back(pair);
  }
  const double u = engine::uniform01(rng);
  return best[std::min(best.size() - 1, static_cast<std::size_t>(u * best.size()))];
}

}  // namespace sensei::learning
