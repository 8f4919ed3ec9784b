#include "sensei/learning/selector_comparison.hpp"

#include <algorithm>
#include <numeric>
#include <random>
#include <stdexcept>

#include "sensei/engine/seeding.hpp"

namespace sensei::learning {
namespace {

// Uniform integer in [lo, hi] and uniform real in [0, 1) from raw 64-bit draws (the same on every
// standard library).
int uniform_int(std::mt19937_64& rng, int lo, int hi) {
  return lo + static_cast<int>(rng() % static_cast<std::uint64_t>(hi - lo + 1));
}

bool connected(int n, const std::vector<std::pair<int, int>>& pairs) {
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  int parts = n;
  for (const auto& [a, b] : pairs) {
    const int ra = find(a), rb = find(b);
    if (ra != rb) parent[ra] = rb, --parts;
  }
  return parts == 1;
}

std::vector<std::pair<int, int>> family_pairs(const std::string& family, std::mt19937_64& rng,
                                              int& n) {
  std::vector<std::pair<int, int>> pairs;
  if (family == "octahedron") {
    n = 6;
    for (int a = 0; a < 6; ++a)
      for (int b = a + 1; b < 6; ++b)
        if (a / 2 != b / 2) pairs.emplace_back(a, b);
  } else if (family == "random") {
    n = uniform_int(rng, 5, 10);
    const double p = 0.3 + 0.4 * engine::uniform01(rng);
    do {
      pairs.clear();
      for (int a = 0; a < n; ++a)
        for (int b = a + 1; b < n; ++b)
          if (engine::uniform01(rng) < p) pairs.emplace_back(a, b);
    } while (!connected(n, pairs));
  } else if (family == "tree") {
    n = uniform_int(rng, 5, 12);
    for (int b = 1; b < n; ++b) pairs.emplace_back(uniform_int(rng, 0, b - 1), b);
  } else if (family == "grid") {
    const int rows = uniform_int(rng, 2, 3), cols = uniform_int(rng, 2, 4);
    n = rows * cols;
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < cols; ++c) {
        if (c + 1 < cols) pairs.emplace_back(r * cols + c, r * cols + c + 1);
        if (r + 1 < rows) pairs.emplace_back(r * cols + c, (r + 1) * cols + c);
      }
  } else if (family == "complete") {
    n = uniform_int(rng, 4, 8);
    for (int a = 0; a < n; ++a)
      for (int b = a + 1; b < n; ++b) pairs.emplace_back(a, b);
  } else if (family == "cycle") {
    n = uniform_int(rng, 4, 10);
    for (int a = 0; a < n; ++a)
      pairs.emplace_back(std::min(a, (a + 1) % n), std::max(a, (a + 1) % n));
  } else {
    throw std::invalid_argument("unknown graph family \"" + family + "\"");
  }
  return pairs;
}

std::vector<double> random_order(int n, std::mt19937_64& rng) {
  std::vector<double> truth(n);
  std::iota(truth.begin(), truth.end(), 1.0);
  for (int i = n - 1; i > 0; --i) std::swap(truth[i], truth[uniform_int(rng, 0, i)]);
  return truth;
}

}  // namespace

const std::vector<std::string>& graph_families() {
  static const std::vector<std::string> families = {"octahedron", "random",   "tree",
                                                    "grid",       "complete", "cycle"};
  return families;
}

SelectorEnvironment random_environment(const std::string& family, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  int n = 0;
  const auto pairs = family_pairs(family, rng, n);
  return {family, AdjacencyGraph(n, pairs), random_order(n, rng)};
}

SelectorEnvironment with_random_truth(const std::string& family, const AdjacencyGraph& adjacency,
                                      std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  return {family, adjacency, random_order(adjacency.size(), rng)};
}

SelectorOutcome run_selector(const SelectorEnvironment& environment, QuestionSelector selector,
                             std::uint64_t seed) {
  CollectionOptions options;
  options.seed = seed;
  options.selector = selector;
  const CollectionResult result =
      collect_demonstrations(environment.adjacency, options, sensitivity_oracle(environment.truth));
  SelectorOutcome out;
  out.questions = static_cast<int>(result.asked.size());
  out.complete = result.ranking.complete;
  out.correct = true;
  for (const auto& [a, b] : environment.adjacency.pairs()) {
    const double ta = environment.truth[a], tb = environment.truth[b];
    if (ta == tb) continue;
    const int less = ta < tb ? a : b, more = ta < tb ? b : a;
    if (!result.graph.path_exists(less, more) || result.graph.path_exists(more, less))
      out.correct = false;
  }
  return out;
}

}  // namespace sensei::learning
