#pragma once
/// \file
/// \brief Questions by expected information (beyond the seed): which adjacent pair's answer
/// teaches the most about the ranking, given the answers so far.
///
/// Model. Before any answer every order of the objects' sensitivities is equally likely; an
/// answer keeps the orders that agree with it. The ranking Algorithm 1 needs (learning/
/// preference_graph.hpp, Ranking::complete) is the order of every adjacent pair, and an answer
/// about an adjacent pair is a function of that, so the information an answer gives is the entropy
/// of the answer: H(p) with p the share of the remaining orders in which the first object is less
/// sensitive. The selector asks the unranked, unasked adjacent pair whose p is closest to 1/2
/// (largest expected information, in bits); ties are broken at random from the caller's generator.
///
/// The remaining orders are the linear extensions of the preference graph's ranks (objects tied,
/// or on a directed cycle, form one rank; undecided answers constrain nothing). p is computed
/// exactly by dynamic programming over the subsets of ranks: O(2^r r^2) for r ranks, so at most
/// kMaxRanks ranks.

#include <optional>
#include <random>
#include <vector>

#include "sensei/learning/preference_graph.hpp"

namespace sensei::learning {

/// The largest number of ranks the exact count supports (2^20 subsets, 16 MB of counts).
inline constexpr int kMaxInformationRanks = 20;

/// \brief The orders consistent with a preference graph.
struct OrderDistribution {
  /// The number of orders of the ranks consistent with the graph (as a double: exact up to 2^53).
  double orders = 0.0;
  /// less[a][b]: share of those orders in which object a is less sensitive than object b (n x n;
  /// 0 for a == b and for a and b in one rank).
  std::vector<std::vector<double>> less;
};

/// The distribution above for `graph`. Throws std::invalid_argument when the graph has more than
/// kMaxInformationRanks ranks.
OrderDistribution order_distribution(const PreferenceGraph& graph);

/// Binary entropy of p in bits (0 at p = 0 or 1, 1 at p = 1/2).
double answer_entropy(double p);

/// \brief The selector's pick.
struct InformativePair {
  int a = 0, b = 0;          ///< a < b
  double less = 0.0;         ///< share of the orders with a less sensitive than b
  double information = 0.0;  ///< answer_entropy(less), bits
};

/// The adjacent pair of `adjacency` that is neither ranked by `graph` nor in `asked` (unordered
/// pairs) with the largest expected information; nothing when every adjacent pair is ranked or
/// asked. Ties within 1e-12 bits are broken uniformly at random from `rng`. Throws
/// std::invalid_argument as order_distribution() does.
std::optional<InformativePair> most_informative_pair(const PreferenceGraph& graph,
                                                     const AdjacencyGraph& adjacency,
                                                     const std::vector<std::pair<int, int>>& asked,
                                                     std::mt19937_64& rng);

}  // namespace sensei::learning
