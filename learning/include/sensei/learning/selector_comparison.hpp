#pragma once
/// \file
/// \brief Random environments for comparing question selectors (learning/preference_graph.hpp,
/// QuestionSelector) against a ground-truth oracle, as the seed's Algorithm 1 simulation does.
///
/// An environment is an adjacency graph and a true order of sensitivities (a uniformly random
/// permutation: distinct values, so no answer is a tie). Families of graphs:
/// - "octahedron": cube6's adjacency (6 faces, each touching the 4 it is not opposite);
/// - "random": Erdos-Renyi G(n, p), n uniform in [5, 10], p uniform in [0.3, 0.7], drawn again
///   until connected;
/// - "tree": a random recursive tree, n uniform in [5, 12] (each new object touches one earlier);
/// - "grid": an r x c lattice, r in [2, 3], c in [2, 4];
/// - "complete": every pair adjacent, n uniform in [4, 8];
/// - "cycle": a ring, n uniform in [4, 10].

#include <cstdint>
#include <string>
#include <vector>

#include "sensei/learning/preference_graph.hpp"

namespace sensei::learning {

/// The family names above, in that order.
const std::vector<std::string>& graph_families();

/// \brief One environment: where demonstrations can compare, and the truth the oracle answers by.
struct SelectorEnvironment {
  std::string family;
  AdjacencyGraph adjacency;
  std::vector<double> truth;  ///< one sensitivity per object
};

/// A random environment of `family` from `seed`. Throws std::invalid_argument for an unknown
/// family.
SelectorEnvironment random_environment(const std::string& family, std::uint64_t seed);

/// The same adjacency with a uniformly random order of sensitivities from `seed` (for a scene's
/// own adjacency graph).
SelectorEnvironment with_random_truth(const std::string& family, const AdjacencyGraph& adjacency,
                                      std::uint64_t seed);

/// \brief One collection's outcome.
struct SelectorOutcome {
  int questions = 0;      ///< demonstrations asked
  bool complete = false;  ///< Ranking::complete at the end
  /// Every adjacent pair ordered by G as the truth orders it (ties in the truth: either).
  bool correct = false;
};

/// Runs a collection with `selector` (tie-break seed `seed`) and the truth's oracle.
SelectorOutcome run_selector(const SelectorEnvironment& environment, QuestionSelector selector,
                             std::uint64_t seed);

}  // namespace sensei::learning
