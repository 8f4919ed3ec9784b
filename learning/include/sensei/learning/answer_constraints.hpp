#pragma once
/// \file
/// \brief The expert's answers as constraints of recovery (beyond the seed): an answer "a is less
/// sensitive than b" is the constraint S_a * (1 + margin) <= S_b, a tie answer
/// S_a / (1 + tolerance) <= S_b and S_b / (1 + tolerance) <= S_a. recover()
/// (learning/recovery.hpp) uses these helpers; they are public so that they can be tested alone.
///
/// Every constraint has the form factor * S_from <= S_to (an `Edge`), so a set of answers within
/// the bounds [lower, upper] is a system of difference constraints on log S: it is feasible
/// exactly when no cycle of edges has a factor product above 1 and the longest chain of factors
/// fits between the bounds. Feasibility and the exact repair of a point (the least point above it
/// that meets every constraint) are Bellman-Ford relaxations, a few passes over the edges.

#include <string>
#include <vector>

namespace sensei::learning {

/// \brief One answer of the expert: which of two objects is the less sensitive (the one the
/// demonstration preferred to deform), or that the two are equally sensitive.
struct Answer {
  int less = -1;  ///< object index (scene order); for a tie, one of the two
  int more = -1;  ///< object index; for a tie, the other
  bool tie = false;
  /// Names the answer in notes, e.g. "question 3: A1 less sensitive than B2"; empty: "answer k"
  /// (its index in the list given).
  std::string label;
};

/// \brief One constraint factor * S[from] <= S[to] over variable indices.
struct Edge {
  int from = 0, to = 0;
  double factor = 1.0;  ///< > 0: 1 + margin for a strict answer, 1 / (1 + tolerance) for a tie
  int answer = 0;       ///< the index of the answer it comes from
};

/// The edges of `answer` (its index `index` in the caller's list) between variables `less_var`
/// (its `less`) and `more_var` (its `more`): one for a strict answer, two for a tie.
/// margin, tolerance > 0.
std::vector<Edge> answer_edges(const Answer& answer, int index, int less_var, int more_var,
                               double margin, double tolerance);

/// Why a set of edges cannot be met.
enum class Infeasibility {
  kNone,    ///< feasible
  kCycle,   ///< a cycle of edges whose factors multiply to more than 1 (answers contradict)
  kBounds,  ///< a chain of edges needs more than upper / lower
};

/// Whether some S in [lower, upper]^n (0 < lower < upper) meets every edge (variables 0..n-1).
Infeasibility feasibility(const std::vector<Edge>& edges, int n, double lower, double upper);

/// The least point y >= clamp(x, lower, u) (componentwise, u the largest feasible values) that
/// meets every edge exactly in floating point (factor * y[from] <= y[to] as computed) and lies in
/// [lower, upper]. Points that already meet every edge within the bounds are returned unchanged.
/// Throws std::invalid_argument when the edges are infeasible (feasibility() != kNone) or x has
/// the wrong size.
std::vector<double> repair(const std::vector<double>& x, const std::vector<Edge>& edges,
                           double lower, double upper);

/// Which answers hold together when not all can: `edges[k]` are answer k's edges (none for an
/// answer left out beforehand), `support[k]` how strongly the data support it (larger first;
/// equal support: lower index first). Answers are added in that order while the edges kept stay
/// feasible in [lower, upper]^n. Returns per answer kNone when kept (or left out beforehand),
/// else why it could not join the answers kept before it. Throws std::invalid_argument when the
/// sizes of `edges` and `support` differ.
std::vector<Infeasibility> select_answers(const std::vector<std::vector<Edge>>& edges,
                                          const std::vector<double>& support, int n, double lower,
                                          double upper);

/// The rank of each of the `n` variables in the graph of the strict edges (factor > 1): the number
/// of edges on the longest chain of them that ends at the variable (the seed's depth, Sec. 4.2:
/// a chain A < B < C ranks A 0, B 1, C 2), or -1 for a variable no strict edge touches. Tie edges
/// (factor <= 1) are left out. Throws std::invalid_argument when an edge names a variable outside
/// [0, n) or the strict edges form a cycle (they are then infeasible, see feasibility()).
std::vector<int> answer_ranks(const std::vector<Edge>& edges, int n);

/// True when `s` meets every edge exactly (factor * s[from] <= s[to] in floating point).
bool satisfies(const std::vector<double>& s, const std::vector<Edge>& edges);

}  // namespace sensei::learning
