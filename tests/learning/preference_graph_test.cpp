// Algorithm 1 (seed Sec. 4.2) on hand-made adjacency graphs with scripted preference oracles.

#include "sensei/learning/preference_graph.hpp"

#include <gtest/gtest.h>

#include <map>
#include <set>

namespace sensei::learning {
namespace {

// The cube6 octahedron: faces L1, L2, M1, M2, H1, H2 (0..5); every face touches all but its
// opposite (0-1, 2-3, 4-5).
AdjacencyGraph octahedron() {
  std::vector<std::pair<int, int>> pairs;
  for (int a = 0; a < 6; ++a) {
    for (int b = a + 1; b < 6; ++b) {
      if (a / 2 != b / 2) pairs.emplace_back(a, b);
    }
  }
  return AdjacencyGraph(6, pairs);
}
const std::vector<double> kCubeTruth = {0.2, 0.2, 0.4, 0.4, 0.8, 0.8};

AdjacencyGraph chain(int n) {
  std::vector<std::pair<int, int>> pairs;
  for (int i = 0; i + 1 < n; ++i) pairs.emplace_back(i, i + 1);
  return AdjacencyGraph(n, pairs);
}

// Every asked pair is adjacent, asked once, and its edge points from the less to the more
// sensitive object under `truth`.
void expect_well_formed(const CollectionResult& r, const AdjacencyGraph& adjacency,
                        const std::vector<double>& truth) {
  std::set<std::pair<int, int>> seen;
  ASSERT_EQ(r.asked.size(), r.graph.edges().size());
  for (std::size_t i = 0; i < r.asked.size(); ++i) {
    const auto& q = r.asked[i];
    EXPECT_TRUE(adjacency.adjacent(q.a, q.b)) << q.a << "-" << q.b;
    EXPECT_TRUE(seen.emplace(std::min(q.a, q.b), std::max(q.a, q.b)).second)
        << "pair asked twice: " << q.a << "-" << q.b;
    const auto& e = r.graph.edges()[i];
    if (e.outcome != Preferred::kTie) {
      EXPECT_LT(truth[e.less()], truth[e.more()]);
    }
  }
}

TEST(AdjacencyGraph, NeighboursDegreesAndBadPairs) {
  const AdjacencyGraph g(4, {{2, 0}, {0, 1}, {0, 2}});
  EXPECT_EQ(g.pairs().size(), 2u);
  EXPECT_EQ(g.degree(0), 2);
  EXPECT_EQ(g.degree(3), 0);
  EXPECT_TRUE(g.adjacent(2, 0));
  EXPECT_FALSE(g.adjacent(1, 2));
  EXPECT_THROW(AdjacencyGraph(2, {{0, 2}}), std::invalid_argument);
  EXPECT_THROW(AdjacencyGraph(2, {{1, 1}}), std::invalid_argument);
}

TEST(PreferredFromFeatures, MoreDeformedIsPreferredWithTieThresholds) {
  EXPECT_EQ(preferred_from_features({3e-5, 1e-5}, 0, 1), Preferred::kA);
  EXPECT_EQ(preferred_from_features({1e-5, 3e-5}, 0, 1), Preferred::kB);
  EXPECT_EQ(preferred_from_features({1.00e-5, 1.05e-5}, 0, 1), Preferred::kTie);  // within 10 %
  EXPECT_EQ(preferred_from_features({0.0, 0.0}, 0, 1), Preferred::kTie);
  EXPECT_EQ(preferred_from_features({1.00e-5, 1.05e-5}, 0, 1, {0.01, 0.0}), Preferred::kB);
  EXPECT_EQ(preferred_from_features({1e-9, 2e-9, 5.0}, 0, 1, {0.1, 1e-8}), Preferred::kTie);
  EXPECT_THROW(preferred_from_features({1.0}, 0, 1), std::invalid_argument);
}

TEST(PreferenceGraph, PathsDepthTiesAndCycles) {
  PreferenceGraph g(5);
  g.add(0, 1, Preferred::kA);  // 0 < 1
  g.add(2, 1, Preferred::kB);  // 1 < 2
  EXPECT_TRUE(g.path_exists(0, 2));
  EXPECT_FALSE(g.path_exists(2, 0));
  EXPECT_EQ(g.depth(0), 0);
  EXPECT_EQ(g.depth(2), 2);
  EXPECT_EQ(g.depth(4), -1);
  g.add(2, 3, Preferred::kTie);  // 2 = 3
  EXPECT_TRUE(g.ranked(3, 0));
  EXPECT_EQ(g.depth(3), 2);
  EXPECT_TRUE(g.consistent());
  g.add(3, 0, Preferred::kA);  // 3 < 0 closes a cycle
  EXPECT_FALSE(g.consistent());
  EXPECT_EQ(g.depth(0), g.depth(2));
  EXPECT_EQ(g.components().size(), 1u);
}

TEST(CollectDemonstrations, ChainAsksEveryLinkOnceAndRanksCompletely) {
  const AdjacencyGraph a = chain(5);
  const std::vector<double> truth = {0.1, 0.2, 0.3, 0.4, 0.5};
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const auto r = collect_demonstrations(a, {false, seed}, sensitivity_oracle(truth));
    expect_well_formed(r, a, truth);
    EXPECT_EQ(r.asked.size(), 4u);
    EXPECT_TRUE(r.ranking.complete);
    ASSERT_EQ(r.ranking.levels.size(), 5u);
    for (int d = 0; d < 5; ++d) EXPECT_EQ(r.ranking.levels[d], std::vector<int>{d});
  }
}

TEST(CollectDemonstrations, FirstPairIsHighestDegreeAndItsHighestDegreeNeighbour) {
  // Star-plus: 0 has degree 3, its neighbours 1 (degree 2), 2, 3 (degree 1).
  const AdjacencyGraph a(5, {{0, 1}, {0, 2}, {0, 3}, {1, 4}});
  DemonstrationCollector c(a, {false, 7});
  const auto first = c.next();
  ASSERT_TRUE(first);
  EXPECT_EQ(first->a, 0);
  EXPECT_EQ(first->b, 1);
  EXPECT_EQ(first->reason, AskReason::kFirst);
  // next() is idempotent until record().
  EXPECT_EQ(c.next()->b, 1);
  c.record(Preferred::kA);  // 0 < 1: depth(1) = 1, so 1 is the deepest frontier node
  const auto second = c.next();
  ASSERT_TRUE(second);
  EXPECT_EQ(second->a, 1);
  EXPECT_EQ(second->b, 4);
  EXPECT_EQ(second->reason, AskReason::kNewObject);
}

TEST(CollectDemonstrations, RecordWithoutPendingPairThrows) {
  DemonstrationCollector c(chain(2));
  EXPECT_THROW(c.record(Preferred::kA), std::logic_error);
  ASSERT_TRUE(c.next());
  c.record(Preferred::kA);
  EXPECT_TRUE(c.done());
  EXPECT_THROW(c.record(Preferred::kA), std::logic_error);
}

TEST(CollectDemonstrations, OctahedronAsksEightToTenAndRanksLBelowMBelowH) {
  const AdjacencyGraph a = octahedron();
  std::map<std::size_t, int> counts;
  for (std::uint64_t seed = 1; seed <= 300; ++seed) {
    const auto r = collect_demonstrations(a, {false, seed}, sensitivity_oracle(kCubeTruth));
    expect_well_formed(r, a, kCubeTruth);
    ++counts[r.asked.size()];
    ASSERT_GE(r.asked.size(), 8u);
    ASSERT_LE(r.asked.size(), 10u);
    EXPECT_TRUE(r.ranking.complete);
    EXPECT_TRUE(r.ranking.unranked.empty());
    ASSERT_EQ(r.ranking.levels.size(), 3u);
    EXPECT_EQ(r.ranking.levels[0], (std::vector<int>{0, 1}));
    EXPECT_EQ(r.ranking.levels[1], (std::vector<int>{2, 3}));
    EXPECT_EQ(r.ranking.levels[2], (std::vector<int>{4, 5}));
  }
  // The random tie-breaks reach every count the seed reports (8 to 10, mostly 10).
  EXPECT_GT(counts[8], 0);
  EXPECT_GT(counts[9], 0);
  EXPECT_GT(counts[10], counts[8]);
}

TEST(CollectDemonstrations, OctahedronConservativeAsksAllTwelvePairs) {
  const AdjacencyGraph a = octahedron();
  const auto r = collect_demonstrations(a, {true, 1}, sensitivity_oracle(kCubeTruth));
  expect_well_formed(r, a, kCubeTruth);
  EXPECT_EQ(r.asked.size(), 12u);
  for (const auto& q : r.asked) EXPECT_EQ(q.reason, AskReason::kConservative);
  EXPECT_TRUE(r.ranking.complete);
  EXPECT_EQ(r.ranking.levels.size(), 3u);
}

TEST(CollectDemonstrations, SameSeedSameQuestionsDifferentSeedsDiffer) {
  const AdjacencyGraph a = octahedron();
  auto sequence = [&](std::uint64_t seed) {
    std::vector<std::pair<int, int>> s;
    for (const auto& q :
         collect_demonstrations(a, {false, seed}, sensitivity_oracle(kCubeTruth)).asked) {
      s.emplace_back(q.a, q.b);
    }
    return s;
  };
  EXPECT_EQ(sequence(42), sequence(42));
  std::set<std::vector<std::pair<int, int>>> distinct;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) distinct.insert(sequence(seed));
  EXPECT_GT(distinct.size(), 1u);
}

TEST(CollectDemonstrations, DisconnectedPartsGiveAPartialRanking) {
  // A triangle {0, 1, 2}, an edge {3, 4} and an isolated object 5.
  const AdjacencyGraph a(6, {{0, 1}, {1, 2}, {0, 2}, {3, 4}});
  const std::vector<double> truth = {0.1, 0.2, 0.3, 0.5, 0.4, 1.0};
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const auto r = collect_demonstrations(a, {false, seed}, sensitivity_oracle(truth));
    expect_well_formed(r, a, truth);
    EXPECT_GE(r.asked.size(), 3u);
    EXPECT_LE(r.asked.size(), 4u);
    bool restarted = false;
    for (const auto& q : r.asked) restarted |= q.reason == AskReason::kNewComponent;
    EXPECT_TRUE(restarted);
    EXPECT_FALSE(r.ranking.complete);
    EXPECT_EQ(r.ranking.components.size(), 2u);
    EXPECT_EQ(r.ranking.missing, std::vector<int>{5});
    EXPECT_TRUE(r.ranking.unranked.empty());  // each part is ranked within itself
    EXPECT_TRUE(r.graph.path_exists(0, 2));
    EXPECT_TRUE(r.graph.path_exists(4, 3));
    EXPECT_FALSE(r.graph.ranked(0, 3));
  }
}

TEST(CollectDemonstrations, PathologicalStarNeedsEveryPossibleDemonstration) {
  // Leaves touch only the centre, so no path can stand in for a missing pair: Algorithm 1 asks
  // all of them, as many as the conservative mode.
  const AdjacencyGraph a(6, {{0, 1}, {0, 2}, {0, 3}, {0, 4}, {0, 5}});
  const std::vector<double> truth = {0.5, 0.1, 0.9, 0.2, 0.8, 0.3};
  const auto r = collect_demonstrations(a, {false, 3}, sensitivity_oracle(truth));
  expect_well_formed(r, a, truth);
  EXPECT_EQ(r.asked.size(), a.pairs().size());
  EXPECT_TRUE(r.ranking.complete);
  EXPECT_EQ(r.ranking.depth[0], 1);
}

TEST(CollectDemonstrations, TiesJoinRanksAndEndTheQuestions) {
  const AdjacencyGraph a = octahedron();
  const auto r = collect_demonstrations(a, {false, 5}, sensitivity_oracle({1, 1, 1, 1, 1, 1}));
  EXPECT_EQ(r.asked.size(), 5u);  // each new object ties with G at once
  EXPECT_TRUE(r.ranking.complete);
  ASSERT_EQ(r.ranking.levels.size(), 1u);
  EXPECT_EQ(r.ranking.levels[0].size(), 6u);
}

TEST(CollectDemonstrations, UndecidedPairsAreNeitherRankedNorAskedAgain) {
  // A chain 0 - 1 - 2 - 3 whose expert cannot tell 1 from 2: the pair joins G, orders nothing,
  // and is not asked twice, so the ranking ends incomplete with (1, 2) unranked.
  const AdjacencyGraph a = chain(4);
  const auto truth = sensitivity_oracle({0.1, 0.2, 0.3, 0.4});
  auto oracle = [&](int x, int y) {
    return (std::min(x, y) == 1 && std::max(x, y) == 2) ? Preferred::kUndecided : truth(x, y);
  };
  const auto r = collect_demonstrations(a, {false, 1}, oracle);
  EXPECT_EQ(r.asked.size(), 3u);
  std::set<std::pair<int, int>> seen;
  for (const auto& q : r.asked)
    EXPECT_TRUE(seen.insert({std::min(q.a, q.b), std::max(q.a, q.b)}).second);
  EXPECT_FALSE(r.graph.ranked(1, 2));
  EXPECT_TRUE(r.graph.ranked(0, 1));
  EXPECT_TRUE(r.graph.ranked(2, 3));
  EXPECT_TRUE(r.ranking.consistent);
  EXPECT_FALSE(r.ranking.complete);
  ASSERT_EQ(r.ranking.unranked.size(), 1u);
  EXPECT_EQ(r.ranking.unranked[0], std::make_pair(1, 2));
  EXPECT_EQ(r.ranking.components.size(), 2u);  // {0, 1} and {2, 3}: undecided joins nothing
  const auto json = collection_json(r, {"A", "B", "C", "D"});
  bool found = false;
  for (const auto& p : json["pairs"]) {
    if (p["preferred"] == "undecided") {
      found = true;
      EXPECT_TRUE(p["less"].is_null());
    }
  }
  EXPECT_TRUE(found);
}

TEST(CollectDemonstrations, AnUndecidedPairCanStillBeOrderedThroughOthers) {
  // A triangle: (0, 1) undecided, but 0 < 2 < 1 orders it through 2.
  const AdjacencyGraph a(3, {{0, 1}, {1, 2}, {0, 2}});
  const auto truth = sensitivity_oracle({0.1, 0.3, 0.2});
  auto oracle = [&](int x, int y) {
    return (std::min(x, y) == 0 && std::max(x, y) == 1) ? Preferred::kUndecided : truth(x, y);
  };
  const auto r = collect_demonstrations(a, {true, 1}, oracle);
  EXPECT_EQ(r.asked.size(), 3u);
  EXPECT_TRUE(r.graph.path_exists(0, 1));
  EXPECT_TRUE(r.ranking.complete);
}

TEST(CollectDemonstrations, ContradictingExpertIsFlaggedInConservativeMode) {
  // An imperfect expert on a triangle: 0 < 1, 1 < 2, but 2 < 0.
  const AdjacencyGraph a(3, {{0, 1}, {1, 2}, {0, 2}});
  auto oracle = [](int x, int y) {
    auto less = [](int p, int q) { return (p + 1) % 3 == q; };
    return less(x, y) ? Preferred::kA : (less(y, x) ? Preferred::kB : Preferred::kTie);
  };
  // Algorithm 1 asks only unranked pairs, so it can never close a cycle: two questions suffice.
  const auto active = collect_demonstrations(a, {false, 1}, oracle);
  EXPECT_EQ(active.asked.size(), 2u);
  EXPECT_TRUE(active.ranking.consistent);
  // Asking every pair exposes the contradiction; the cycle becomes one rank.
  const auto all = collect_demonstrations(a, {true, 1}, oracle);
  EXPECT_EQ(all.asked.size(), 3u);
  EXPECT_FALSE(all.ranking.consistent);
  EXPECT_EQ(all.ranking.levels.size(), 1u);
  EXPECT_TRUE(all.ranking.complete);
}

TEST(PreferenceGraphDot, EdgesPointFromLessToMoreSensitive) {
  const AdjacencyGraph a(4, {{0, 1}, {1, 2}});
  const auto r = collect_demonstrations(a, {}, sensitivity_oracle({0.3, 0.1, 0.2, 1.0}));
  const std::string dot = preference_graph_dot(r.graph, {"A", "B", "C", "D"}, "test");
  EXPECT_NE(dot.find("digraph \"test\""), std::string::npos);
  EXPECT_NE(dot.find("n1 -> n0"), std::string::npos);
  EXPECT_NE(dot.find("n1 -> n2"), std::string::npos);
  EXPECT_NE(dot.find("n3 [label=\"D\", style=dashed"), std::string::npos);
  EXPECT_THROW(preference_graph_dot(r.graph, {"A"}), std::invalid_argument);
}

TEST(CollectionJson, NamesPairsInOrderAndTheRanking) {
  const AdjacencyGraph a(4, {{0, 1}, {1, 2}});
  const auto r = collect_demonstrations(a, {}, sensitivity_oracle({0.3, 0.1, 0.1, 1.0}));
  const auto j = collection_json(r, {"A", "B", "C", "D"});
  EXPECT_EQ(j["demonstrations"], 2);
  ASSERT_EQ(j["pairs"].size(), 2u);
  EXPECT_EQ(j["pairs"][0]["reason"], "first");
  for (const auto& p : j["pairs"]) {
    if (p["preferred"] == "tie") {
      EXPECT_TRUE(p["less"].is_null());
    } else {
      EXPECT_EQ(p["less"], "B");  // B is below A and tied with C
    }
  }
  EXPECT_EQ(j["ranking"]["missing"], nlohmann::json::array({"D"}));
  EXPECT_FALSE(j["ranking"]["complete"].get<bool>());
  EXPECT_EQ(j["ranking"]["levels"][0], nlohmann::json::array({"B", "C"}));
  EXPECT_EQ(j["ranking"]["levels"][1], nlohmann::json::array({"A"}));
}

}  // namespace
}  // namespace sensei::learning
