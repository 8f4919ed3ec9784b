#pragma once
/// \file
/// \brief Active learning, stage 1 of the seed (Sec. 4.2, Algorithm 1): which demonstrations to
/// ask for so that they rank the scene's objects by sensitivity.
///
/// The directed preference graph G has the objects as nodes and one edge per demonstration, from
/// the less sensitive object (the one the demonstration preferred to deform) to the more
/// sensitive one. Algorithm 1 grows G over the scene's adjacency graph A until every two adjacent
/// objects in G are ranked (a directed path joins them) and no object can be added.
///
/// The asker (DemonstrationCollector) never runs a demonstration itself: it names the next pair,
/// and the caller reports the outcome (a scripted oracle, a person, or a planner). Objects are
/// indices 0..n-1 (Scene::objects order); nothing here knows geometry.

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace sensei::learning {

/// \brief The scene's object adjacency graph A: which pairs of objects one demonstration can
/// compare (engine::VoxelModel::adjacency()). Undirected, no self loops, no repeated pairs.
class AdjacencyGraph {
 public:
  AdjacencyGraph() = default;
  /// \param objects n >= 0
  /// \param pairs object index pairs, each in [0, n), a != b; duplicates are ignored
  /// Throws std::invalid_argument for an index out of range or a self loop.
  AdjacencyGraph(int objects, const std::vector<std::pair<int, int>>& pairs);

  int size() const { return static_cast<int>(neighbours_.size()); }
  /// Neighbours of `o`, ascending.
  const std::vector<int>& neighbours(int o) const { return neighbours_[o]; }
  int degree(int o) const { return static_cast<int>(neighbours_[o].size()); }
  bool adjacent(int a, int b) const;
  /// Every pair once, (a < b), sorted.
  const std::vector<std::pair<int, int>>& pairs() const { return pairs_; }

 private:
  std::vector<std::vector<int>> neighbours_;
  std::vector<std::pair<int, int>> pairs_;
};

/// Which object of an asked pair (a, b) the demonstration preferred to deform, i.e. which one
/// the expert treats as less sensitive; kTie when it deformed neither or both about equally, so
/// the two share a rank. kUndecided when every demonstration of the pair tied and the caller
/// does not take that as equal sensitivity: both objects join G, but the pair stays unranked
/// (and so the ranking incomplete) unless other demonstrations order it.
enum class Preferred { kA, kB, kTie, kUndecided };

/// "A", "B", "tie" or "undecided".
const char* preferred_name(Preferred outcome);

/// \brief Thresholds for reading a demonstration's preference from its features.
struct PreferenceThresholds {
  /// A tie when |V_a - V_b| <= relative * max(V_a, V_b) (default 10 %: the two objects were
  /// deformed "about equally").
  double relative = 0.1;
  /// A tie when both V_a and V_b are <= absolute (m^3; default 0: neither was deformed at all).
  double absolute = 0.0;
};

/// The preferred object of a demonstration from its per-object features V (m^3, one per object):
/// the more deformed of a and b is the less sensitive one (seed Sec. 4.2). Throws
/// std::invalid_argument when a or b is out of range of `features`.
Preferred preferred_from_features(const std::vector<double>& features, int a, int b,
                                  const PreferenceThresholds& thresholds = {});

/// \brief One demonstration of G: the pair asked and its outcome.
struct PreferenceEdge {
  int a = 0, b = 0;  ///< the pair in the order it was asked
  Preferred outcome = Preferred::kTie;
  /// The less sensitive object (edge tail) and the more sensitive one (head); for a tie or an
  /// undecided pair, a and b.
  int less() const { return outcome == Preferred::kB ? b : a; }
  int more() const { return outcome == Preferred::kB ? a : b; }
};

/// \brief The directed preference graph G (seed Algorithm 1). Ties join their two objects into
/// one rank; so does a directed cycle (an expert who contradicted itself), which also marks the
/// graph inconsistent. Undecided edges add their objects to G and relate nothing (no path, no
/// component, no depth). Depth, paths and ranks are computed on the graph of these ranks, which is
/// acyclic.
class PreferenceGraph {
 public:
  /// \param objects n, the number of objects (nodes that may join)
  explicit PreferenceGraph(int objects = 0);

  int object_count() const { return static_cast<int>(in_graph_.size()); }
  /// Adds one demonstration (and its 0, 1 or 2 new nodes). a != b, both in [0, n).
  void add(int a, int b, Preferred outcome);

  /// G_v in the order the nodes joined.
  const std::vector<int>& nodes() const { return nodes_; }
  bool contains(int o) const { return in_graph_[o] != 0; }
  /// The demonstrations in the order they were added.
  const std::vector<PreferenceEdge>& edges() const { return edges_; }

  /// True when a directed path leads from `from` to `to` (following ties both ways); true for
  /// from == to.
  bool path_exists(int from, int to) const;
  /// True when a and b are ranked: a directed path joins them in either direction.
  bool ranked(int a, int b) const { return path_exists(a, b) || path_exists(b, a); }
  /// depth(o): the length (edges) of the longest directed path in G that ends at o, counted over
  /// ranks (tied objects share a depth); 0 for a source, -1 when o is not in G.
  int depth(int o) const;
  /// False when the demonstrations contain a directed cycle (A < B < ... < A).
  bool consistent() const;
  /// Weakly connected components of G (each ascending; components ordered by smallest member).
  std::vector<std::vector<int>> components() const;

 private:
  void update() const;

  std::vector<std::uint8_t> in_graph_;
  std::vector<int> nodes_;
  std::vector<PreferenceEdge> edges_;
  // Derived, rebuilt lazily after add(): reachability (n x n, row = from), depth, consistency.
  mutable bool stale_ = true;
  mutable std::vector<std::uint8_t> reach_;
  mutable std::vector<int> depth_;
  mutable bool consistent_ = true;
};

/// \brief The sensitivity ranking G gives (complete or partial).
struct Ranking {
  /// Objects by rank: levels[d] holds the objects of depth d, ascending. Ranks compare only
  /// within one component.
  std::vector<std::vector<int>> levels;
  std::vector<int> depth;                     ///< per object; -1 when not in G
  std::vector<std::vector<int>> components;   ///< weakly connected components of G
  std::vector<int> missing;                   ///< objects not in G (e.g. isolated, degree 0)
  std::vector<std::pair<int, int>> unranked;  ///< adjacent pairs in G that no path orders
  bool consistent = true;                     ///< see PreferenceGraph::consistent()
  /// Every object is in G, G is one component and every adjacent pair is ranked: the seed's
  /// "ranking of the objects". Objects that are neither adjacent nor joined by a path (cube6's
  /// opposite faces) stay unordered, as in the seed.
  bool complete = false;
};

/// The ranking of `graph` over `adjacency` (same object count).
Ranking ranking_of(const PreferenceGraph& graph, const AdjacencyGraph& adjacency);

/// How the next pair is chosen: Algorithm 1's graph heuristics (the seed's), or by expected
/// information (learning/information_selector.hpp; beyond the seed).
enum class QuestionSelector { kHeuristic, kInformation };

/// "heuristic" / "information".
const char* selector_name(QuestionSelector selector);
/// The selector named `name`; throws std::invalid_argument for another name.
QuestionSelector selector_from_name(const std::string& name);

/// \brief Options of Algorithm 1.
struct CollectionOptions {
  /// Ask every adjacent pair once, in AdjacencyGraph::pairs() order (the seed's conservative
  /// approach: 12 demonstrations on cube6).
  bool conservative = false;
  /// Seed of the random tie-breaks among equally good objects (argmax of degree or depth) or
  /// equally informative pairs.
  std::uint64_t seed = 1;
  /// Ignored when `conservative`.
  QuestionSelector selector = QuestionSelector::kHeuristic;
};

/// Why a pair was asked.
enum class AskReason {
  kFirst,          ///< the first demonstration (highest degree, its highest-degree neighbour)
  kNewObject,      ///< adds a new object to G (deepest frontier node, highest-degree newcomer)
  kEnsureRanking,  ///< EnsureRanking: two adjacent objects of G that no path ranks yet
  kNewComponent,   ///< G cannot grow but objects remain: start again in another part of A
  kConservative,   ///< conservative mode
  kInformation,    ///< the information selector: the unranked adjacent pair of most information
};
const char* ask_reason_name(AskReason reason);

/// \brief One pair asked and, once recorded, its outcome.
struct AskedPair {
  int a = 0, b = 0;
  AskReason reason = AskReason::kFirst;
  Preferred outcome = Preferred::kTie;
};

/// \brief Algorithm 1 as a question-and-answer loop: next() names the pair (a, b) to demonstrate,
/// record() takes its outcome, until next() returns nothing.
///
/// The order of questions is exactly the seed's COLLECTDEMONSTRATIONS: the first pair is the
/// highest-degree object and its highest-degree neighbour; then, while objects with neighbours are
/// missing from G, the deepest node of G with a neighbour outside G and that neighbour of highest
/// degree, each followed by ENSURERANKING (for O1 in G_v, for O2 in G_v with depth(O2) >=
/// depth(O1): when NODIRECTEDPATHEXISTS(O1, O2) and DIRECTLYCOMPARABLE(O1, O2), i.e. adjacent in
/// A, ask (O1, O2) and restart). G_v is scanned in the order nodes joined. Ties among equally good
/// objects are broken uniformly at random from a std::mt19937_64 seeded with options.seed.
/// Extension: when G has no node with a neighbour outside G but objects with neighbours remain
/// (A is disconnected), the first-pair rule starts again on the remaining objects (kNewComponent).
///
/// With QuestionSelector::kInformation, every pair is instead the unranked, unasked adjacent
/// pair whose answer carries the most expected information (most_informative_pair), until every
/// adjacent pair is ranked or asked.
///
/// Ends after at most |A| pairs (a pair is never asked twice).
class DemonstrationCollector {
 public:
  DemonstrationCollector(AdjacencyGraph adjacency, CollectionOptions options = {});

  /// The pair to demonstrate next, or nothing when done. Repeated calls without record() return
  /// the same pair.
  std::optional<AskedPair> next();
  /// Records the outcome of the pair next() returned. Throws std::logic_error when none is
  /// pending.
  void record(Preferred outcome);

  bool done() { return !next().has_value(); }
  const AdjacencyGraph& adjacency() const { return adjacency_; }
  const PreferenceGraph& graph() const { return graph_; }
  /// The pairs asked and answered, in order.
  const std::vector<AskedPair>& asked() const { return asked_; }
  Ranking ranking() const { return ranking_of(graph_, adjacency_); }

 private:
  std::optional<AskedPair> choose();
  bool was_asked(int a, int b) const;
  int argmax(const std::vector<int>& candidates, const std::function<int(int)>& key);

  AdjacencyGraph adjacency_;
  CollectionOptions options_;
  std::mt19937_64 rng_;
  PreferenceGraph graph_;
  std::vector<AskedPair> asked_;
  std::optional<AskedPair> pending_;
  bool finished_ = false;
};

/// \brief The result of a whole collection.
struct CollectionResult {
  std::vector<AskedPair> asked;  ///< in order, with outcomes
  PreferenceGraph graph;
  Ranking ranking;
};

/// Runs Algorithm 1 to the end, asking `oracle(a, b)` for each pair's outcome.
CollectionResult collect_demonstrations(const AdjacencyGraph& adjacency,
                                        const CollectionOptions& options,
                                        const std::function<Preferred(int a, int b)>& oracle);

/// An oracle from known sensitivities (one per object): the less sensitive object is preferred;
/// equal values (within relative 1e-12) are a tie. For tests and for scripted experts.
std::function<Preferred(int, int)> sensitivity_oracle(std::vector<double> sensitivities);

/// G as Graphviz DOT: one node per object (named by `names`, dashed when not in G), one edge per
/// demonstration from the less to the more sensitive object, labelled with its order (#1, #2,
/// ...); ties dashed and undirected; objects of one depth on one rank; `title` names the graph
/// and is drawn above it. `names` has one entry per object.
std::string preference_graph_dot(const PreferenceGraph& graph,
                                 const std::vector<std::string>& names,
                                 const std::string& title = "preferences");

/// The collection as JSON for run summaries (e.g. `active.json`), objects named by `names` (one per
/// object): `demonstrations` (count); `pairs` in the order asked, each `{a, b, reason,
/// preferred ("A", "B" or "tie"), less, more}` (less/more null for a tie); `ranking` with `levels`
/// (lists of names by depth), `complete`, `consistent`, `components`, `missing`, `unranked`
/// (name pairs).
nlohmann::json collection_json(const CollectionResult& result,
                               const std::vector<std::string>& names);

}  // namespace sensei::learning
