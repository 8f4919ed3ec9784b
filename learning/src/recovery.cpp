#include "sensei/learning/recovery.hpp"

#include "recovery_answers.hpp"

#include <nlopt.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace sensei::learning {
namespace {

double dot(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
  return s;
}

bool all_zero(const std::vector<double>& v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return x == 0.0; });
}

void check_features(const std::vector<double>& f, std::size_t n, const std::string& what) {
  if (f.size() != n) {
    throw std::invalid_argument(what + ": expected " + std::to_string(n) + " features, got " +
                                std::to_string(f.size()));
  }
  for (double x : f) {
    if (!std::isfinite(x) || x < 0.0) {
      throw std::invalid_argument(what + ": features must be finite and >= 0");
    }
  }
}

struct Callback {
  const RecoveryProblem* problem;
  const RecoverySettings* settings;
  int evaluations = 0;
};

double nlopt_objective(unsigned n, const double* x, double* grad, void* data) {
  auto* c = static_cast<Callback*>(data);
  ++c->evaluations;
  const std::vector<double> s(x, x + n);
  std::vector<double> g;
  const double f = c->settings->form == RecoveryForm::kRatio
                       ? ratio_objective(*c->problem, s, grad ? &g : nullptr)
                       : loglik_objective(*c->problem, s, c->settings->l1, grad ? &g : nullptr);
  const double penalty =
      alternative_penalty(*c->problem, s, c->settings->alternative_weight, grad ? &g : nullptr);
  const double prior = rank_penalty(*c->problem, s, c->settings->rank_weight, grad ? &g : nullptr);
  if (grad) std::copy(g.begin(), g.end(), grad);
  return f + penalty + prior;
}

}  // namespace

std::string form_name(RecoveryForm form) {
  return form == RecoveryForm::kRatio ? "ratio" : "loglik";
}

RecoveryProblem make_problem(const std::vector<FeatureSet>& sets, std::size_t object_count) {
  RecoveryProblem p;
  // The largest feature value over everything given.
  for (std::size_t k = 0; k < sets.size(); ++k) {
    check_features(sets[k].demo, object_count, "demonstration " + std::to_string(k));
    for (const auto& s : sets[k].samples) {
      check_features(s, object_count, "demonstration " + std::to_string(k) + " sample");
      for (double x : s) p.normalisation = std::max(p.normalisation, x);
    }
    for (double x : sets[k].demo) p.normalisation = std::max(p.normalisation, x);
    for (const auto& a : sets[k].alternatives) {
      check_features(a, object_count, "demonstration " + std::to_string(k) + " alternative");
    }
  }
  // Keep the demonstrations that carry information.
  std::vector<int> kept;
  for (std::size_t k = 0; k < sets.size(); ++k) {
    const std::string name = "demonstration " + std::to_string(k);
    if (all_zero(sets[k].demo)) {
      p.notes.push_back(name + " dropped: it deforms nothing (V_k = 0 carries no information)");
      continue;
    }
    if (sets[k].samples.empty()) {
      p.notes.push_back(name + " dropped: it has no valid samples");
      continue;
    }
    const bool samples_free = std::all_of(sets[k].samples.begin(), sets[k].samples.end(),
                                          [](const std::vector<double>& s) { return all_zero(s); });
    if (samples_free) {
      p.notes.push_back(name +
                        " dropped: none of its samples deforms anything, so it is no optimum");
      continue;
    }
    kept.push_back(static_cast<int>(k));
  }
  // Identifiable objects: a feature somewhere in a kept demonstration or its samples.
  std::vector<bool> seen(object_count, false);
  for (int k : kept) {
    for (std::size_t i = 0; i < object_count; ++i) seen[i] = seen[i] || sets[k].demo[i] > 0.0;
    for (const auto& s : sets[k].samples) {
      for (std::size_t i = 0; i < object_count; ++i) seen[i] = seen[i] || s[i] > 0.0;
    }
  }
  for (std::size_t i = 0; i < object_count; ++i) {
    if (seen[i]) p.objects.push_back(static_cast<int>(i));
  }
  auto restrict = [&](const std::vector<double>& f) {
    std::vector<double> out;
    out.reserve(p.objects.size());
    for (int i : p.objects) out.push_back(f[i] / p.normalisation);
    return out;
  };
  for (int k : kept) {
    p.demos.push_back(k);
    p.demo.push_back(restrict(sets[k].demo));
    std::vector<std::vector<double>> samples;
    samples.reserve(sets[k].samples.size());
    for (const auto& s : sets[k].samples) samples.push_back(restrict(s));
    p.samples.push_back(std::move(samples));
    std::vector<std::vector<double>> alternatives;
    for (std::size_t a = 0; a < sets[k].alternatives.size(); ++a) {
      std::vector<double> v = restrict(sets[k].alternatives[a]);
      const std::string name =
          "demonstration " + std::to_string(k) + " alternative " + std::to_string(a);
      if (all_zero(v)) {
        p.notes.push_back(name + " left out: it deforms nothing");
      } else if (strictly_dominates(v, p.demo.back())) {
        p.notes.push_back(name + " left out: it strictly dominates the demonstration");
      } else {
        alternatives.push_back(std::move(v));
      }
    }
    p.alternatives.push_back(std::move(alternatives));
  }
  return p;
}

double ratio_objective(const RecoveryProblem& problem, const std::vector<double>& s,
                       std::vector<double>* gradient) {
  const std::size_t n = problem.objects.size();
  if (gradient) gradient->assign(n, 0.0);
  double f = 0.0;
  std::vector<double> w(n);
  for (std::size_t k = 0; k < problem.demo.size(); ++k) {
    // sum_l S.V_kl = S.W_k with W_k = sum_l V_kl.
    std::fill(w.begin(), w.end(), 0.0);
    for (const auto& v : problem.samples[k]) {
      for (std::size_t i = 0; i < n; ++i) w[i] += v[i];
    }
    const double num = dot(s, problem.demo[k]);
    const double den = dot(s, w);
    f += num / den;
    if (gradient) {
      for (std::size_t i = 0; i < n; ++i) {
        (*gradient)[i] += (problem.demo[k][i] * den - num * w[i]) / (den * den);
      }
    }
  }
  return f;
}

double loglik_objective(const RecoveryProblem& problem, const std::vector<double>& s, double l1,
                        std::vector<double>* gradient) {
  const std::size_t n = problem.objects.size();
  if (gradient) gradient->assign(n, 0.0);
  double f = 0.0;
  std::vector<double> costs;
  for (std::size_t k = 0; k < problem.demo.size(); ++k) {
    // Alternatives: the demonstration itself (j = 0) and its samples.
    const auto& samples = problem.samples[k];
    costs.assign(samples.size() + 1, 0.0);
    costs[0] = dot(s, problem.demo[k]);
    for (std::size_t l = 0; l < samples.size(); ++l) costs[l + 1] = dot(s, samples[l]);
    // -log P_k = c_0 + log sum_j exp(-c_j), stably about the smallest cost.
    const double c_min = *std::min_element(costs.begin(), costs.end());
    double z = 0.0;
    for (double c : costs) z += std::exp(-(c - c_min));
    f += costs[0] - c_min + std::log(z);
    if (gradient) {
      for (std::size_t i = 0; i < n; ++i) (*gradient)[i] += problem.demo[k][i];
      for (std::size_t j = 0; j < costs.size(); ++j) {
        const double p = std::exp(-(costs[j] - c_min)) / z;
        const auto& v = j == 0 ? problem.demo[k] : samples[j - 1];
        for (std::size_t i = 0; i < n; ++i) (*gradient)[i] -= p * v[i];
      }
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    f += l1 * s[i];
    if (gradient) (*gradient)[i] += l1;
  }
  return f;
}

double alternative_penalty(const RecoveryProblem& problem, const std::vector<double>& s,
                           double weight, std::vector<double>* gradient) {
  const std::size_t n = problem.objects.size();
  double f = 0.0;
  if (weight == 0.0) return f;
  for (std::size_t k = 0; k < problem.alternatives.size(); ++k) {
    const double num = dot(s, problem.demo[k]);
    for (const auto& v : problem.alternatives[k]) {
      const double den = dot(s, v);
      const double excess = num / den - 1.0;
      if (!(excess > 0.0)) continue;
      f += weight * excess * excess;
      if (gradient) {
        const double scale = 2.0 * weight * excess / (den * den);
        for (std::size_t i = 0; i < n; ++i) {
          (*gradient)[i] += scale * (problem.demo[k][i] * den - num * v[i]);
        }
      }
    }
  }
  return f;
}

double rank_penalty(const RecoveryProblem& problem, const std::vector<double>& s, double weight,
                    std::vector<double>* gradient) {
  if (weight == 0.0 || problem.rank_groups.empty()) return 0.0;
  const double n = static_cast<double>(s.size());
  double f = 0.0;
  for (const auto& group : problem.rank_groups) {
    double mean = 0.0;
    for (int i : group) mean += std::log(s[i]);
    mean /= static_cast<double>(group.size());
    for (int i : group) {
      const double d = std::log(s[i]) - mean;
      f += d * d;
      // The group mean's own derivative cancels: its deviations sum to 0.
      if (gradient) (*gradient)[i] += 2.0 * weight * d / (n * s[i]);
    }
  }
  return weight * f / n;
}

void check_settings(const RecoverySettings& settings) {
  if (!(settings.lower > 0.0) || !(settings.upper > settings.lower) ||
      !std::isfinite(settings.upper)) {
    throw std::invalid_argument("bounds must satisfy 0 < lower < upper < infinity");
  }
  if (!std::isfinite(settings.start)) throw std::invalid_argument("start must be finite");
  if (!(settings.l1 >= 0.0)) throw std::invalid_argument("l1 must be >= 0");
  if (!(settings.alternative_weight >= 0.0) || !std::isfinite(settings.alternative_weight)) {
    throw std::invalid_argument("alternative_weight must be finite and >= 0");
  }
  if (!(settings.rank_weight >= 0.0) || !std::isfinite(settings.rank_weight)) {
    throw std::invalid_argument("rank_weight must be finite and >= 0");
  }
  if (settings.max_evaluations < 1) throw std::invalid_argument("max_evaluations must be >= 1");
  if (!(settings.answer_margin > 0.0) || !std::isfinite(settings.answer_margin)) {
    throw std::invalid_argument("answer_margin must be finite and > 0");
  }
  if (!(settings.tie_tolerance > 0.0) || !std::isfinite(settings.tie_tolerance)) {
    throw std::invalid_argument("tie_tolerance must be finite and > 0");
  }
  const nlopt_algorithm algorithm = nlopt_algorithm_from_string(settings.algorithm.c_str());
  if (static_cast<int>(algorithm) < 0 || settings.algorithm.rfind("LD_", 0) != 0) {
    throw std::invalid_argument("unknown NLopt gradient algorithm \"" + settings.algorithm +
                                "\" (e.g. LD_SLSQP, LD_MMA, LD_LBFGS)");
  }
}

const char* answer_status_name(AnswerStatus status) {
  switch (status) {
    case AnswerStatus::kHeld:
      return "held";
    case AnswerStatus::kNoValue:
      return "no value";
    case AnswerStatus::kContradicted:
      return "contradicted";
  }
  return "?";
}

namespace {

// One NLopt run from `s` (updated to the point reached, clamped to the bounds), with `edges` as
// linear inequality constraints when not empty.
struct SolveOutcome {
  double objective = 0.0;  // recomputed at the clamped point
  int code = 0;
  int evaluations = 0;
};

struct ConstraintData {
  const std::vector<Edge>* edges;
  double scale;  // constraints are divided by the upper bound, so they are O(1)
};

void nlopt_constraints(unsigned m, double* result, unsigned n, const double* x, double* grad,
                       void* data) {
  const auto* c = static_cast<const ConstraintData*>(data);
  if (grad) std::fill(grad, grad + static_cast<std::size_t>(m) * n, 0.0);
  for (unsigned i = 0; i < m; ++i) {
    const Edge& e = (*c->edges)[i];
    result[i] = (e.factor * x[e.from] - x[e.to]) / c->scale;
    if (grad) {
      grad[static_cast<std::size_t>(i) * n + e.from] += e.factor / c->scale;
      grad[static_cast<std::size_t>(i) * n + e.to] -= 1.0 / c->scale;
    }
  }
}

SolveOutcome solve(const RecoveryProblem& problem, const RecoverySettings& settings,
                   nlopt_algorithm algorithm, const std::vector<Edge>& edges,
                   std::vector<double>& s) {
  const unsigned n = static_cast<unsigned>(s.size());
  Callback callback{&problem, &settings};
  nlopt_opt opt = nlopt_create(algorithm, n);
  if (opt == nullptr) throw std::runtime_error("NLopt: cannot create the optimiser");
  nlopt_set_lower_bounds1(opt, settings.lower);
  nlopt_set_upper_bounds1(opt, settings.upper);
  nlopt_set_min_objective(opt, nlopt_objective, &callback);
  nlopt_set_xtol_rel(opt, settings.xtol_rel);
  nlopt_set_ftol_rel(opt, settings.ftol_rel);
  nlopt_set_maxeval(opt, settings.max_evaluations);
  ConstraintData data{&edges, settings.upper};
  if (!edges.empty()) {
    const std::vector<double> tolerances(edges.size(), 1e-12);
    if (nlopt_add_inequality_mconstraint(opt, static_cast<unsigned>(edges.size()),
                                         nlopt_constraints, &data,
                                         tolerances.data()) != NLOPT_SUCCESS) {
      nlopt_destroy(opt);
      throw std::logic_error("NLopt: the algorithm takes no inequality constraints");
    }
  }
  double f = 0.0;
  const nlopt_result code = nlopt_optimize(opt, s.data(), &f);
  nlopt_destroy(opt);
  SolveOutcome out;
  out.code = static_cast<int>(code);
  out.evaluations = callback.evaluations;
  // NLopt keeps the best point it found, also on roundoff-limited stops; recompute f there and
  // hold the bounds exactly.
  for (double& x : s) x = std::clamp(x, settings.lower, settings.upper);
  out.objective = nlopt_objective(n, s.data(), nullptr, &callback);
  return out;
}

bool takes_constraints(nlopt_algorithm algorithm) {
  return algorithm == NLOPT_LD_MMA || algorithm == NLOPT_LD_CCSAQ || algorithm == NLOPT_LD_SLSQP;
}

void check_answers(const std::vector<Answer>& answers, std::size_t object_count) {
  const int n = static_cast<int>(object_count);
  for (std::size_t k = 0; k < answers.size(); ++k) {
    const Answer& a = answers[k];
    if (a.less < 0 || a.less >= n || a.more < 0 || a.more >= n || a.less == a.more) {
      throw std::invalid_argument("answer " + std::to_string(k) +
                                  ": expected two different objects of the " + std::to_string(n) +
                                  " given");
    }
  }
}

// The constrained solve: from the repaired data-only values and from the repaired start, the
// lower objective wins (the first on equal ones); `s` becomes the winner, repaired exactly.
SolveOutcome solve_with_answers(const RecoveryProblem& problem, const RecoverySettings& settings,
                                nlopt_algorithm algorithm, const std::vector<Edge>& edges,
                                std::vector<double>& s, RecoveryResult& result) {
  if (!takes_constraints(algorithm)) {
    result.notes.push_back(settings.algorithm +
                           " takes no constraints: the solve with the answers used LD_MMA");
    algorithm = NLOPT_LD_MMA;
  }
  const std::vector<double> start(s.size(),
                                  std::clamp(settings.start, settings.lower, settings.upper));
  SolveOutcome best;
  std::vector<double> best_s;
  int evaluations = 0;
  for (const auto& from : {s, start}) {
    std::vector<double> x = repair(from, edges, settings.lower, settings.upper);
    SolveOutcome o = solve(problem, settings, algorithm, edges, x);
    evaluations += o.evaluations;
    x = repair(x, edges, settings.lower, settings.upper);
    Callback callback{&problem, &settings};
    o.objective = nlopt_objective(static_cast<unsigned>(x.size()), x.data(), nullptr, &callback);
    if (best_s.empty() || o.objective < best.objective) {
      best = o;
      best_s = std::move(x);
    }
  }
  best.evaluations = evaluations;
  s = std::move(best_s);
  return best;
}

// Variables of equal rank under `edges` (answer_ranks), two or more per group, ascending rank.
std::vector<std::vector<int>> rank_groups(const std::vector<Edge>& edges, unsigned n) {
  const std::vector<int> rank = answer_ranks(edges, static_cast<int>(n));
  std::vector<std::vector<int>> by_rank;
  for (unsigned i = 0; i < n; ++i) {
    if (rank[i] < 0) continue;
    if (by_rank.size() <= static_cast<std::size_t>(rank[i])) by_rank.resize(rank[i] + 1);
    by_rank[rank[i]].push_back(static_cast<int>(i));
  }
  std::vector<std::vector<int>> groups;
  for (auto& g : by_rank) {
    if (g.size() >= 2) groups.push_back(std::move(g));
  }
  return groups;
}

void fill_margins(const std::vector<FeatureSet>& sets, const RecoveryProblem& problem,
                  RecoveryResult& result) {
  const std::size_t object_count = result.sensitivities.size();
  std::vector<double> full(object_count, 0.0);
  for (std::size_t i = 0; i < object_count; ++i) full[i] = result.sensitivities[i].value_or(0.0);
  const double scale = problem.normalisation > 0.0 ? problem.normalisation : 1.0;
  std::size_t next_kept = 0;
  for (std::size_t k = 0; k < sets.size(); ++k) {
    DemoMargin m;
    m.demo = static_cast<int>(k);
    m.used = next_kept < problem.demos.size() && problem.demos[next_kept] == static_cast<int>(k);
    if (m.used) ++next_kept;
    for (const auto& note : problem.notes) {
      if (note.rfind("demonstration " + std::to_string(k) + " ", 0) == 0) m.note = note;
    }
    m.samples = static_cast<int>(sets[k].samples.size());
    m.demo_cost = dot(full, sets[k].demo) / scale;
    m.min_sample_cost = std::numeric_limits<double>::infinity();
    double total = 0.0;
    for (const auto& v : sets[k].samples) {
      const double c = dot(full, v) / scale;
      m.min_sample_cost = std::min(m.min_sample_cost, c);
      total += c;
      if (c < m.demo_cost) ++m.cheaper_samples;
    }
    if (sets[k].samples.empty()) m.min_sample_cost = 0.0;
    m.mean_sample_cost = sets[k].samples.empty() ? 0.0 : total / sets[k].samples.size();
    m.margin = m.min_sample_cost - m.demo_cost;
    if (m.used) {
      const auto& alternatives = problem.alternatives[next_kept - 1];
      const auto& demo = problem.demo[next_kept - 1];
      std::vector<double> kept_s(problem.objects.size());
      for (std::size_t j = 0; j < problem.objects.size(); ++j) {
        kept_s[j] = full[problem.objects[j]];
      }
      m.alternatives = static_cast<int>(alternatives.size());
      double lowest = std::numeric_limits<double>::infinity();
      for (const auto& v : alternatives)
        lowest = std::min(lowest, dot(kept_s, v) / dot(kept_s, demo));
      m.min_alternative_ratio = alternatives.empty() ? 0.0 : lowest;
    }
    result.margins.push_back(m);
  }
}

// Preferences the demonstrations show between their pair.
void fill_preferences(const std::vector<FeatureSet>& sets,
                      const std::vector<std::pair<int, int>>& pairs, RecoveryResult& result) {
  const int object_count = static_cast<int>(result.sensitivities.size());
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const auto [a, b] = pairs[k];
    if (a < 0 || b < 0 || a >= object_count || b >= object_count ||
        sets[k].demo[a] == sets[k].demo[b]) {
      continue;
    }
    Preference p;
    p.demo = static_cast<int>(k);
    p.deformed = sets[k].demo[a] > sets[k].demo[b] ? a : b;
    p.avoided = p.deformed == a ? b : a;
    if (result.sensitivities[p.deformed] && result.sensitivities[p.avoided]) {
      p.consistent = *result.sensitivities[p.deformed] < *result.sensitivities[p.avoided];
    }
    result.preferences.push_back(p);
  }
}

}  // namespace

RecoveryResult recover(const std::vector<FeatureSet>& sets, std::size_t object_count,
                       const RecoverySettings& settings,
                       const std::vector<std::pair<int, int>>& pairs,
                       const std::vector<Answer>& answers) {
  check_settings(settings);
  check_answers(answers, object_count);
  const nlopt_algorithm algorithm = nlopt_algorithm_from_string(settings.algorithm.c_str());
  if (!pairs.empty() && pairs.size() != sets.size()) {
    throw std::invalid_argument("pairs: expected one per demonstration");
  }

  RecoveryProblem problem = make_problem(sets, object_count);
  RecoveryResult result;
  result.normalisation = problem.normalisation;
  result.notes = problem.notes;
  result.sensitivities.assign(object_count, std::nullopt);
  const unsigned n = static_cast<unsigned>(problem.objects.size());
  std::vector<double> s(n, std::clamp(settings.start, settings.lower, settings.upper));

  if (n == 0 || problem.demos.empty()) {
    result.status = "not run";
    result.notes.push_back("nothing to optimise: no demonstration deforms any object");
    if (!answers.empty()) detail::apply_answers(answers, problem, settings, s, result);
  } else {
    Callback callback{&problem, &settings};
    result.start_objective = nlopt_objective(n, s.data(), nullptr, &callback);
    SolveOutcome outcome = solve(problem, settings, algorithm, {}, s);
    int evaluations = outcome.evaluations;
    if (!answers.empty()) {
      result.data_only.assign(object_count, std::nullopt);
      for (unsigned j = 0; j < n; ++j) result.data_only[problem.objects[j]] = s[j];
      const std::vector<Edge> edges = detail::apply_answers(answers, problem, settings, s, result);
      if (settings.rank_weight > 0.0) problem.rank_groups = rank_groups(edges, n);
      if (!satisfies(s, edges) || !problem.rank_groups.empty()) {
        outcome = solve_with_answers(problem, settings, algorithm, edges, s, result);
        evaluations += outcome.evaluations;
      }
    }
    result.nlopt_code = outcome.code;
    result.status =
        std::string("NLOPT_") + nlopt_result_to_string(static_cast<nlopt_result>(outcome.code));
    result.evaluations = evaluations;
    result.objective = outcome.objective;
    for (unsigned j = 0; j < n; ++j) result.sensitivities[problem.objects[j]] = s[j];
    // Every value the same (often all on a bound, or all at the start where the objective is
    // flat): the objective did not tell the objects apart.
    const auto [lo, hi] = std::minmax_element(s.begin(), s.end());
    if (n > 1 && *hi - *lo <= 1e-6 * *hi) {
      result.notes.push_back("every sensitivity came out equal (" + std::to_string(*lo) +
                             "): under this form and these bounds the demonstrations do not rank "
                             "the objects");
    }
    std::vector<double> full(object_count, 0.0);
    for (std::size_t i = 0; i < object_count; ++i) {
      full[i] = result.sensitivities[i].value_or(0.0);
    }
    detail::describe_held(full, settings, result);
  }
  for (std::size_t i = 0; i < object_count; ++i) {
    if (!result.sensitivities[i]) result.unidentifiable.push_back(static_cast<int>(i));
  }
  result.ranking = problem.objects;
  std::stable_sort(result.ranking.begin(), result.ranking.end(), [&](int a, int b) {
    return *result.sensitivities[a] < *result.sensitivities[b];
  });
  fill_margins(sets, problem, result);
  fill_preferences(sets, pairs, result);
  return result;
}

}  // namespace sensei::learning
