#include "sensei/app/method/answers.hpp"

#include <stdexcept>

#include "sensei/engine/error.hpp"

namespace sensei::app::method {
namespace {

using nlohmann::json;

json optional_number(const std::optional<double>& x) {
  return x ? json(*x) : json(nullptr);
}

}  // namespace

std::optional<NamedAnswer> named_answer(int question, const std::string& a, const std::string& b,
                                        const std::string& preferred) {
  const std::string prefix = "question " + std::to_string(question) + ": ";
  if (preferred == "A") return NamedAnswer{a, b, false, prefix + a + " below " + b};
  if (preferred == "B") return NamedAnswer{b, a, false, prefix + b + " below " + a};
  if (preferred == "tie") return NamedAnswer{a, b, true, prefix + a + " ties " + b};
  if (preferred == "undecided") return std::nullopt;
  throw std::invalid_argument("preferred: expected A, B, tie or undecided, got \"" + preferred +
                              "\"");
}

std::vector<NamedAnswer> answers_of_active_run(const json& active, const std::string& file) {
  if (!active.is_object() || !active.contains("pairs") || !active["pairs"].is_array()) {
    throw engine::InputError(file, "pairs", "expected the list of questions asked");
  }
  std::vector<NamedAnswer> answers;
  int question = 0;
  for (const auto& p : active["pairs"]) {
    ++question;
    const std::string field = "pairs[" + std::to_string(question - 1) + "]";
    if (!p.is_object() || !p.contains("a") || !p["a"].is_string() || !p.contains("b") ||
        !p["b"].is_string() || !p.contains("preferred") || !p["preferred"].is_string()) {
      throw engine::InputError(file, field, "expected strings a, b and preferred");
    }
    try {
      const auto answer =
          named_answer(question, p["a"].get<std::string>(), p["b"].get<std::string>(),
                       p["preferred"].get<std::string>());
      if (answer) answers.push_back(*answer);
    } catch (const std::invalid_argument& e) {
      throw engine::InputError(file, field + ".preferred", e.what());
    }
  }
  return answers;
}

std::vector<learning::Answer> scene_answers(const std::vector<NamedAnswer>& answers,
                                            const engine::Scene& scene) {
  std::vector<learning::Answer> out;
  for (const auto& a : answers) {
    const int less = scene.object_index(a.less), more = scene.object_index(a.more);
    for (const auto& [index, name] : {std::pair{less, a.less}, std::pair{more, a.more}}) {
      if (index < 0) {
        throw engine::InputError("answers", a.label,
                                 "scene " + scene.name + " has no object \"" + name + "\"");
      }
    }
    if (less == more) throw engine::InputError("answers", a.label, "names one object twice");
    out.push_back({less, more, a.tie, a.label});
  }
  return out;
}

json answers_json(const learning::RecoveryResult& result, const engine::Scene& scene) {
  json out = json::array();
  for (const auto& o : result.answers) {
    out.push_back({{"label", o.label},
                   {"less", scene.objects[o.answer.less].name},
                   {"more", scene.objects[o.answer.more].name},
                   {"tie", o.answer.tie},
                   {"status", learning::answer_status_name(o.status)},
                   {"data_agrees", o.data_agrees ? json(*o.data_agrees) : json(nullptr)},
                   {"data_ratio", optional_number(o.data_ratio)},
                   {"ratio", optional_number(o.ratio)},
                   {"binding", o.binding},
                   {"note", o.note}});
  }
  return out;
}

}  // namespace sensei::app::method
