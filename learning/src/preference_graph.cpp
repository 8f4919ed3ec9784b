#include "sensei/learning/preference_graph.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include "sensei/learning/information_selector.hpp"

namespace sensei::learning {

// ---------------------------------------------------------------------------------------------
// AdjacencyGraph

AdjacencyGraph::AdjacencyGraph(int objects, const std::vector<std::pair<int, int>>& pairs)
    : neighbours_(static_cast<std::size_t>(std::max(objects, 0))) {
  for (const auto& [a, b] : pairs) {
    if (a < 0 || b < 0 || a >= objects || b >= objects) {
      throw std::invalid_argument("adjacency pair (" + std::to_string(a) + ", " +
                                  std::to_string(b) + ") is out of range for " +
                                  std::to_string(objects) + " objects");
    }
    if (a == b)
      throw std::invalid_argument("adjacency pair joins object " + std::to_string(a) +
                                  " to itself");
    pairs_.emplace_back(std::min(a, b), std::max(a, b));
  }
  std::sort(pairs_.begin(), pairs_.end());
  pairs_.erase(std::unique(pairs_.begin(), pairs_.end()), pairs_.end());
  for (const auto& [a, b] : pairs_) {
    neighbours_[a].push_back(b);
    neighbours_[b].push_back(a);
  }
  for (auto& list : neighbours_) std::sort(list.begin(), list.end());
}

bool AdjacencyGraph::adjacent(int a, int b) const {
  const auto& list = neighbours_[a];
  return std::binary_search(list.begin(), list.end(), b);
}

// ---------------------------------------------------------------------------------------------
// Outcomes

const char* preferred_name(Preferred outcome) {
  switch (outcome) {
    case Preferred::kA:
      return "A";
    case Preferred::kB:
      return "B";
    case Preferred::kTie:
      return "tie";
    case Preferred::kUndecided:
      return "undecided";
  }
  return "?";
}

Preferred preferred_from_features(const std::vector<double>& features, int a, int b,
                                  const PreferenceThresholds& thresholds) {
  const int n = static_cast<int>(features.size());
  if (a < 0 || b < 0 || a >= n || b >= n) {
    throw std::invalid_argument("object index out of range of the feature vector");
  }
  const double va = features[a], vb = features[b];
  if (va <= thresholds.absolute && vb <= thresholds.absolute) return Preferred::kTie;
  if (std::abs(va - vb) <= thresholds.relative * std::max(va, vb)) return Preferred::kTie;
  return va > vb ? Preferred::kA : Preferred::kB;  // more deformed = less sensitive = preferred
}

// ---------------------------------------------------------------------------------------------
// PreferenceGraph

PreferenceGraph::PreferenceGraph(int objects)
    : in_graph_(static_cast<std::size_t>(std::max(objects, 0)), 0) {}

void PreferenceGraph::add(int a, int b, Preferred outcome) {
  const int n = object_count();
  if (a < 0 || b < 0 || a >= n || b >= n || a == b) {
    throw std::invalid_argument("preference between objects " + std::to_string(a) + " and " +
                                std::to_string(b) + " is not a pair of distinct objects of " +
                                std::to_string(n));
  }
  for (int o : {a, b}) {
    if (!in_graph_[o]) {
      in_graph_[o] = 1;
      nodes_.push_back(o);
    }
  }
  edges_.push_back({a, b, outcome});
  stale_ = true;
}

void PreferenceGraph::update() const {
  if (!stale_) return;
  const int n = object_count();
  // Successors: less -> more; a tie both ways.
  std::vector<std::vector<int>> next(n);
  for (const auto& e : edges_) {
    if (e.outcome == Preferred::kUndecided) continue;  // orders nothing
    next[e.less()].push_back(e.more());
    if (e.outcome == Preferred::kTie) next[e.more()].push_back(e.less());
  }
  // Reachability by a search from every node (n <= 255, a few dozen edges).
  reach_.assign(static_cast<std::size_t>(n) * n, 0);
  std::vector<int> stack;
  for (int s = 0; s < n; ++s) {
    std::uint8_t* row = &reach_[static_cast<std::size_t>(s) * n];
    row[s] = 1;
    stack.assign(1, s);
    while (!stack.empty()) {
      const int x = stack.back();
      stack.pop_back();
      for (int y : next[x]) {
        if (!row[y]) {
          row[y] = 1;
          stack.push_back(y);
        }
      }
    }
  }
  auto reaches = [&](int from, int to) { return reach_[static_cast<std::size_t>(from) * n + to]; };
  // A strict cycle (not only ties) makes the graph inconsistent.
  consistent_ = true;
  for (const auto& e : edges_) {
    if (e.outcome != Preferred::kTie && e.outcome != Preferred::kUndecided &&
        reaches(e.more(), e.less())) {
      consistent_ = false;
    }
  }
  // Depth over ranks (strongly connected classes): process ranks in topological order, which is
  // the order of their number of ancestors (an ancestor has strictly fewer).
  std::vector<int> ancestors(n, 0);
  for (int v = 0; v < n; ++v) {
    for (int u = 0; u < n; ++u) {
      if (reaches(u, v) && !reaches(v, u)) ++ancestors[v];
    }
  }
  // rep[v]: the smallest object of v's rank (the objects reachable both ways from v).
  std::vector<int> rep(n);
  for (int v = 0; v < n; ++v) {
    rep[v] = v;
    for (int u = 0; u < v; ++u) {
      if (reaches(u, v) && reaches(v, u)) {
        rep[v] = u;
        break;
      }
    }
  }
  std::vector<int> order(nodes_);
  std::stable_sort(order.begin(), order.end(),
                   [&](int x, int y) { return ancestors[x] < ancestors[y]; });
  depth_.assign(n, -1);
  for (int v : order) {
    int d = 0;
    for (const auto& e : edges_) {
      // A strict edge from another rank into v's rank.
      if (e.outcome == Preferred::kUndecided) continue;
      if (rep[e.more()] == rep[v] && rep[e.less()] != rep[v]) d = std::max(d, depth_[e.less()] + 1);
    }
    depth_[v] = d;
  }
  stale_ = false;
}

bool PreferenceGraph::path_exists(int from, int to) const {
  if (from == to) return true;
  update();
  return reach_[static_cast<std::size_t>(from) * object_count() + to] != 0;
}

int PreferenceGraph::depth(int o) const {
  if (!contains(o)) return -1;
  update();
  return depth_[o];
}

bool PreferenceGraph::consistent() const {
  update();
  return consistent_;
}

std::vector<std::vector<int>> PreferenceGraph::components() const {
  const int n = object_count();
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  std::function<int(int)> find = [&](int x) {
    return parent[x] == x ? x : parent[x] = find(parent[x]);
  };
  for (const auto& e : edges_) {
    if (e.outcome != Preferred::kUndecided) parent[find(e.a)] = find(e.b);
  }
  std::vector<std::vector<int>> out;
  std::vector<int> slot(n, -1);
  for (int o = 0; o < n; ++o) {
    if (!contains(o)) continue;
    const int root = find(o);
    if (slot[root] < 0) {
      slot[root] = static_cast<int>(out.size());
      out.emplace_back();
    }
    out[slot[root]].push_back(o);
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Ranking

Ranking ranking_of(const PreferenceGraph& graph, const AdjacencyGraph& adjacency) {
  if (graph.object_count() != adjacency.size()) {
    throw std::invalid_argument("preference graph and adjacency graph have different sizes");
  }
  Ranking r;
  const int n = graph.object_count();
  r.depth.assign(n, -1);
  for (int o = 0; o < n; ++o) {
    if (!graph.contains(o)) {
      r.missing.push_back(o);
      continue;
    }
    const int d = graph.depth(o);
    r.depth[o] = d;
    if (static_cast<int>(r.levels.size()) <= d) r.levels.resize(d + 1);
    r.levels[d].push_back(o);
  }
  r.components = graph.components();
  for (const auto& [a, b] : adjacency.pairs()) {
    if (graph.contains(a) && graph.contains(b) && !graph.ranked(a, b))
      r.unranked.emplace_back(a, b);
  }
  r.consistent = graph.consistent();
  r.complete = n > 0 && r.missing.empty() && r.components.size() == 1 && r.unranked.empty();
  return r;
}

// ---------------------------------------------------------------------------------------------
// DemonstrationCollector

const char* ask_reason_name(AskReason reason) {
  switch (reason) {
    case AskReason::kFirst:
      return "first";
    case AskReason::kNewObject:
      return "new object";
    case AskReason::kEnsureRanking:
      return "ensure ranking";
    case AskReason::kNewComponent:
      return "new component";
    case AskReason::kConservative:
      return "conservative";
    case AskReason::kInformation:
      return "information";
  }
  return "?";
}

const char* selector_name(QuestionSelector selector) {
  return selector == QuestionSelector::kInformation ? "information" : "heuristic";
}

QuestionSelector selector_from_name(const std::string& name) {
  if (name == "heuristic") return QuestionSelector::kHeuristic;
  if (name == "information") return QuestionSelector::kInformation;
  throw std::invalid_argument("expected heuristic or information, got \"" + name + "\"");
}

DemonstrationCollector::DemonstrationCollector(AdjacencyGraph adjacency, CollectionOptions options)
    : adjacency_(std::move(adjacency)),
      options_(options),
      rng_(options.seed),
      graph_(adjacency_.size()) {}

int DemonstrationCollector::argmax(const std::vector<int>& candidates,
                                   const std::function<int(int)>& key) {
  if (candidates.empty()) throw std::logic_error("DemonstrationCollector: argmax over nothing");
  int best = std::numeric_limits<int>::min();
  std::vector<int> ties;
  for (int o : candidates) {
    const int k = key(o);
    if (k > best) {
      best = k;
      ties.assign(1, o);
    } else if (k == best) {
      ties.push_back(o);
    }
  }
  if (ties.size() == 1) return ties.front();
  // A uniform pick from the raw 64-bit draw (the same on every platform).
  return ties[static_cast<std::size_t>(rng_() % ties.size())];
}

std::optional<AskedPair> DemonstrationCollector::choose() {
  const int n = adjacency_.size();
  auto degree = [this](int o) { return adjacency_.degree(o); };

  if (options_.conservative) {
    const auto& pairs = adjacency_.pairs();
    if (asked_.size() >= pairs.size()) return std::nullopt;
    const auto& [a, b] = pairs[asked_.size()];
    return AskedPair{a, b, AskReason::kConservative, Preferred::kTie};
  }

  if (options_.selector == QuestionSelector::kInformation) {
    std::vector<std::pair<int, int>> asked;
    for (const AskedPair& q : asked_) asked.emplace_back(q.a, q.b);
    const auto pick = most_informative_pair(graph_, adjacency_, asked, rng_);
    if (!pick) return std::nullopt;
    return AskedPair{pick->a, pick->b, AskReason::kInformation, Preferred::kTie};
  }

  // First pair, or a restart in another component: the object of highest degree among those not
  // in G, and its neighbour of highest degree.
  auto start = [&](AskReason reason) -> std::optional<AskedPair> {
    std::vector<int> remaining;
    for (int o = 0; o < n; ++o) {
      if (!graph_.contains(o) && degree(o) > 0) remaining.push_back(o);
    }
    if (remaining.empty()) return std::nullopt;
    const int o1 = argmax(remaining, degree);
    const int o2 = argmax(adjacency_.neighbours(o1), degree);
    return AskedPair{o1, o2, reason, Preferred::kTie};
  };
  if (graph_.nodes().empty()) return start(AskReason::kFirst);

  // ENSURERANKING: the first (O1, O2) in join order with depth(O2) >= depth(O1), no directed
  // path between them, and adjacent in A.
  const auto& nodes = graph_.nodes();
  for (int o1 : nodes) {
    for (int o2 : nodes) {
      if (o2 == o1 || graph_.depth(o2) < graph_.depth(o1)) continue;
      if (graph_.ranked(o1, o2) || was_asked(o1, o2)) continue;
      if (adjacency_.adjacent(o1, o2)) {
        return AskedPair{o1, o2, AskReason::kEnsureRanking, Preferred::kTie};
      }
    }
  }

  // A new object: O1 = the deepest node of G with a neighbour outside G, O2 = its neighbour
  // outside G of highest degree.
  std::vector<int> frontier;
  for (int o : nodes) {
    for (int m : adjacency_.neighbours(o)) {
      if (!graph_.contains(m)) {
        frontier.push_back(o);
        break;
      }
    }
  }
  if (!frontier.empty()) {
    const int o1 = argmax(frontier, [this](int o) { return graph_.depth(o); });
    std::vector<int> outside;
    for (int m : adjacency_.neighbours(o1)) {
      if (!graph_.contains(m)) outside.push_back(m);
    }
    const int o2 = argmax(outside, degree);
    return AskedPair{o1, o2, AskReason::kNewObject, Preferred::kTie};
  }
  return start(AskReason::kNewComponent);
}

bool DemonstrationCollector::was_asked(int a, int b) const {
  return std::any_of(asked_.begin(), asked_.end(), [&](const AskedPair& q) {
    return (q.a == a && q.b == b) || (q.a == b && q.b == a);
  });
}

std::optional<AskedPair> DemonstrationCollector::next() {
  if (pending_) return pending_;
  if (finished_) return std::nullopt;
  pending_ = choose();
  if (!pending_) finished_ = true;
  return pending_;
}

void DemonstrationCollector::record(Preferred outcome) {
  if (!pending_) throw std::logic_error("DemonstrationCollector::record: no pair is pending");
  AskedPair asked = *pending_;
  asked.outcome = outcome;
  pending_.reset();
  graph_.add(asked.a, asked.b, outcome);
  asked_.push_back(asked);
}

CollectionResult collect_demonstrations(const AdjacencyGraph& adjacency,
                                        const CollectionOptions& options,
                                        const std::function<Preferred(int, int)>& oracle) {
  DemonstrationCollector collector(adjacency, options);
  while (const auto pair = collector.next()) collector.record(oracle(pair->a, pair->b));
  return {collector.asked(), collector.graph(), collector.ranking()};
}

std::function<Preferred(int, int)> sensitivity_oracle(std::vector<double> sensitivities) {
  return [s = std::move(sensitivities)](int a, int b) {
    const double sa = s.at(a), sb = s.at(b);
    if (std::abs(sa - sb) <= 1e-12 * std::max(std::abs(sa), std::abs(sb))) return Preferred::kTie;
    return sa < sb ? Preferred::kA : Preferred::kB;
  };
}

// ---------------------------------------------------------------------------------------------
// DOT

namespace {
std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}
}  // namespace

std::string preference_graph_dot(const PreferenceGraph& graph,
                                 const std::vector<std::string>& names, const std::string& title) {
  const int n = graph.object_count();
  if (static_cast<int>(names.size()) != n) {
    throw std::invalid_argument("preference_graph_dot: one name per object expected");
  }
  std::ostringstream dot;
  dot << "// Sensei preference graph: edges point from the less to the more sensitive object.\n";
  dot << "digraph " << quoted(title) << " {\n  rankdir=LR;\n  label=" << quoted(title)
      << ";\n  labelloc=t;\n  node [shape=ellipse];\n";
  for (int o = 0; o < n; ++o) {
    dot << "  n" << o << " [label=" << quoted(names[o]);
    if (!graph.contains(o)) dot << ", style=dashed, color=gray, fontcolor=gray";
    dot << "];\n";
  }
  int max_depth = -1;
  for (int o : graph.nodes()) max_depth = std::max(max_depth, graph.depth(o));
  for (int d = 0; d <= max_depth; ++d) {
    dot << "  { rank=same;";
    for (int o = 0; o < n; ++o) {
      if (graph.contains(o) && graph.depth(o) == d) dot << " n" << o << ";";
    }
    dot << " }\n";
  }
  const auto& edges = graph.edges();
  for (std::size_t i = 0; i < edges.size(); ++i) {
    const auto& e = edges[i];
    dot << "  n" << e.less() << " -> n" << e.more() << " [label=\"#" << (i + 1) << "\"";
    if (e.outcome == Preferred::kTie) dot << ", dir=none, style=dashed";
    if (e.outcome == Preferred::kUndecided) dot << ", dir=none, style=dotted, color=gray";
    dot << "];\n";
  }
  dot << "}\n";
  return dot.str();
}

// ---------------------------------------------------------------------------------------------
// JSON

nlohmann::json collection_json(const CollectionResult& result,
                               const std::vector<std::string>& names) {
  if (static_cast<int>(names.size()) != result.graph.object_count()) {
    throw std::invalid_argument("collection_json: one name per object expected");
  }
  using nlohmann::json;
  auto name_list = [&](const std::vector<int>& objects) {
    json out = json::array();
    for (int o : objects) out.push_back(names[o]);
    return out;
  };
  json pairs = json::array();
  for (const auto& q : result.asked) {
    const PreferenceEdge e{q.a, q.b, q.outcome};
    const bool tie = q.outcome == Preferred::kTie || q.outcome == Preferred::kUndecided;
    pairs.push_back({{"a", names[q.a]},
                     {"b", names[q.b]},
                     {"reason", ask_reason_name(q.reason)},
                     {"preferred", preferred_name(q.outcome)},
                     {"less", tie ? json(nullptr) : json(names[e.less()])},
                     {"more", tie ? json(nullptr) : json(names[e.more()])}});
  }
  const Ranking& r = result.ranking;
  json levels = json::array(), components = json::array(), unranked = json::array();
  for (const auto& level : r.levels) levels.push_back(name_list(level));
  for (const auto& c : r.components) components.push_back(name_list(c));
  for (const auto& [a, b] : r.unranked) unranked.push_back({names[a], names[b]});
  return {{"demonstrations", result.asked.size()},
          {"pairs", pairs},
          {"ranking",
           {{"levels", levels},
            {"complete", r.complete},
            {"consistent", r.consistent},
            {"components", components},
            {"missing", name_list(r.missing)},
            {"unranked", unranked}}}};
}

}  // namespace sensei::learning
