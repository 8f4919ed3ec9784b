#include "recovery_answers.hpp"

#include <cmath>
#include <cstdio>
#include <string>

namespace sensei::learning::detail {
namespace {

std::string number(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", x);
  return b;
}

// What the data-only values say of an answer.
std::string data_ratio_text(const AnswerOutcome& o) {
  return std::string("without answers the demonstrations give ") +
         (o.answer.tie ? "S_b / S_a" : "S_more / S_less") + " = " + number(*o.data_ratio);
}

}  // namespace

// The answers' outcomes and the edges of those that hold, given the data-only values `free`
// (over the problem's variables); notes go to `result`.
std::vector<Edge> apply_answers(const std::vector<Answer>& answers, const RecoveryProblem& problem,
                                const RecoverySettings& settings, const std::vector<double>& free,
                                RecoveryResult& result) {
  std::vector<int> var(result.sensitivities.size(), -1);
  for (std::size_t j = 0; j < problem.objects.size(); ++j) {
    var[problem.objects[j]] = static_cast<int>(j);
  }
  const double log_margin = std::log1p(settings.answer_margin);
  const double log_tolerance = std::log1p(settings.tie_tolerance);
  std::vector<std::vector<Edge>> edges(answers.size());
  std::vector<double> support(answers.size(), 0.0);
  for (std::size_t k = 0; k < answers.size(); ++k) {
    const Answer& a = answers[k];
    AnswerOutcome& o = result.answers.emplace_back();
    o.answer = a;
    o.label = a.label.empty() ? "answer " + std::to_string(k) : a.label;
    const int lv = var[a.less], mv = var[a.more];
    if (lv < 0 || mv < 0) {
      o.status = AnswerStatus::kNoValue;
      const std::string which = a.tie    ? "one of its objects"
                                : lv < 0 ? "its less sensitive object"
                                         : "its more sensitive object";
      o.note = "answer \"" + o.label + "\" left out: " + which +
               " has no value (no kept demonstration or sample deforms it)";
      result.notes.push_back(o.note);
      continue;
    }
    const double log_ratio = std::log(free[mv] / free[lv]);
    o.data_ratio = free[mv] / free[lv];
    o.data_agrees = a.tie ? std::abs(log_ratio) <= log_tolerance : log_ratio > 0.0;
    support[k] = a.tie ? log_tolerance - std::abs(log_ratio) : log_ratio - log_margin;
    edges[k] = answer_edges(a, static_cast<int>(k), lv, mv, settings.answer_margin,
                            settings.tie_tolerance);
  }
  const std::vector<Infeasibility> why = select_answers(
      edges, support, static_cast<int>(problem.objects.size()), settings.lower, settings.upper);
  std::vector<Edge> kept;
  for (std::size_t k = 0; k < answers.size(); ++k) {
    AnswerOutcome& o = result.answers[k];
    if (why[k] == Infeasibility::kNone) {
      kept.insert(kept.end(), edges[k].begin(), edges[k].end());
      continue;
    }
    o.status = AnswerStatus::kContradicted;
    result.contradicted.push_back(static_cast<int>(k));
    o.note = "answer \"" + o.label + "\" is contradicted by the demonstrations and left out: " +
             (why[k] == Infeasibility::kCycle
                  ? std::string("with the answers the data support more it closes a cycle, so "
                                "no values meet them all")
                  : std::string("with the answers the data support more it needs values "
                                "beyond the bounds at the margin")) +
             "; " + data_ratio_text(o);
    result.notes.push_back(o.note);
  }
  return kept;
}

// Each held answer's ratio and whether it binds, and a note for those the data alone order
// otherwise.
void describe_held(const std::vector<double>& full, const RecoverySettings& settings,
                   RecoveryResult& result) {
  for (AnswerOutcome& o : result.answers) {
    if (o.status != AnswerStatus::kHeld) continue;
    const double less = full[o.answer.less], more = full[o.answer.more];
    o.ratio = more / less;
    const double slack = o.answer.tie
                             ? std::log1p(settings.tie_tolerance) - std::abs(std::log(*o.ratio))
                             : std::log(*o.ratio) - std::log1p(settings.answer_margin);
    o.binding = slack <= 1e-9;
    if (o.data_agrees == false) {
      result.notes.push_back(
          "answer \"" + o.label +
          "\" holds as a constraint, against the demonstrations alone: " + data_ratio_text(o));
    }
  }
}

}  // namespace sensei::learning::detail
