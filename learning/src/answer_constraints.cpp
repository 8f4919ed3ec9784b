#include "sensei/learning/answer_constraints.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace sensei::learning {
namespace {

// Each bound U[from] <= U[to] / factor is taken this much lower, so that the rounded product
// factor * U[from] never exceeds U[to] (three roundings of at most half an ulp each).
constexpr double kSafety = 1.0 - 4.0 * std::numeric_limits<double>::epsilon();

int variable_count(const std::vector<Edge>& edges) {
  int n = 0;
  for (const auto& e : edges) n = std::max({n, e.from + 1, e.to + 1});
  return n;
}

// The largest values meeting every edge below `upper` (Bellman-Ford from above); `cycle` tells
// whether the relaxation still changed a value after n passes (a cycle of factor product > 1).
std::vector<double> largest_values(const std::vector<Edge>& edges, int n, double upper,
                                   bool* cycle) {
  std::vector<double> u(n, upper);
  bool changed = true;
  for (int pass = 0; pass <= n && changed; ++pass) {
    changed = false;
    for (const auto& e : edges) {
      const double bound = u[e.to] / e.factor * kSafety;
      if (bound < u[e.from]) {
        u[e.from] = bound;
        changed = true;
      }
    }
  }
  *cycle = changed;
  return u;
}

}  // namespace

std::vector<Edge> answer_edges(const Answer& answer, int index, int less_var, int more_var,
                               double margin, double tolerance) {
  if (!(margin > 0.0) || !(tolerance > 0.0)) {
    throw std::invalid_argument("answer margin and tie tolerance must be > 0");
  }
  if (!answer.tie) return {{less_var, more_var, 1.0 + margin, index}};
  const double f = 1.0 / (1.0 + tolerance);
  return {{less_var, more_var, f, index}, {more_var, less_var, f, index}};
}

Infeasibility feasibility(const std::vector<Edge>& edges, int n, double lower, double upper) {
  n = std::max(n, variable_count(edges));
  bool cycle = false;
  const std::vector<double> u = largest_values(edges, n, upper, &cycle);
  if (cycle) return Infeasibility::kCycle;
  for (double v : u) {
    if (v < lower) return Infeasibility::kBounds;
  }
  return Infeasibility::kNone;
}

std::vector<Infeasibility> select_answers(const std::vector<std::vector<Edge>>& edges,
                                          const std::vector<double>& support, int n, double lower,
                                          double upper) {
  if (edges.size() != support.size()) {
    throw std::invalid_argument("select_answers: one support value per answer expected");
  }
  std::vector<int> order(edges.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = static_cast<int>(k);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return support[a] > support[b]; });
  std::vector<Infeasibility> out(edges.size(), Infeasibility::kNone);
  std::vector<Edge> kept;
  for (int k : order) {
    std::vector<Edge> trial = kept;
    trial.insert(trial.end(), edges[k].begin(), edges[k].end());
    out[k] = feasibility(trial, n, lower, upper);
    if (out[k] == Infeasibility::kNone) kept = std::move(trial);
  }
  return out;
}

bool satisfies(const std::vector<double>& s, const std::vector<Edge>& edges) {
  return std::all_of(edges.begin(), edges.end(),
                     [&](const Edge& e) { return e.factor * s[e.from] <= s[e.to]; });
}

std::vector<double> repair(const std::vector<double>& x, const std::vector<Edge>& edges,
                           double lower, double upper) {
  const int n = static_cast<int>(x.size());
  if (variable_count(edges) > n) throw std::invalid_argument("repair: an edge names no variable");
  const bool inside =
      std::all_of(x.begin(), x.end(), [&](double v) { return v >= lower && v <= upper; });
  if (inside && satisfies(x, edges)) return x;
  bool cycle = false;
  const std::vector<double> u = largest_values(edges, n, upper, &cycle);
  if (cycle || std::any_of(u.begin(), u.end(), [&](double v) { return v < lower; })) {
    throw std::invalid_argument("repair: the constraints cannot be met within the bounds");
  }
  std::vector<double> y(n);
  for (int i = 0; i < n; ++i) y[i] = std::min(std::max(x[i], lower), u[i]);
  // Raise each edge's head to its tail's factor until every edge holds: the least such point
  // above y, which stays below u (u meets every edge), so within the bounds.
  bool changed = true;
  for (int pass = 0; pass <= n && changed; ++pass) {
    changed = false;
    for (const auto& e : edges) {
      const double need = e.factor * y[e.from];
      if (need > y[e.to]) {
        y[e.to] = need;
        changed = true;
      }
    }
  }
  if (changed || !satisfies(y, edges) ||
      std::any_of(y.begin(), y.end(), [&](double v) { return v < lower || v > upper; })) {
    throw std::logic_error("repair: the relaxation did not settle");
  }
  return y;
}

std::vector<int> answer_ranks(const std::vector<Edge>& edges, int n) {
  std::vector<int> rank(static_cast<std::size_t>(n), -1);
  std::vector<const Edge*> strict;
  for (const auto& e : edges) {
    if (e.from < 0 || e.from >= n || e.to < 0 || e.to >= n) {
      throw std::invalid_argument("answer_ranks: an edge names a variable outside [0, n)");
    }
    if (e.factor <= 1.0) continue;
    strict.push_back(&e);
    rank[e.from] = std::max(rank[e.from], 0);
    rank[e.to] = std::max(rank[e.to], 0);
  }
  // Longest-path relaxation: in a graph without cycles every rank settles within n passes.
  bool changed = true;
  for (int pass = 0; pass <= n && changed; ++pass) {
    changed = false;
    for (const Edge* e : strict) {
      if (rank[e->from] + 1 > rank[e->to]) {
        rank[e->to] = rank[e->from] + 1;
        changed = true;
      }
    }
  }
  if (changed) throw std::invalid_argument("answer_ranks: the strict edges form a cycle");
  return rank;
}

}  // namespace sensei::learning
