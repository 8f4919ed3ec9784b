#pragma once
/// \file
/// \brief The expert's answers by object names, as the learning run takes them
/// (LearnOptions::answers): read from an active run, turned into learning::Answer constraints,
/// and their outcomes written into the sensitivities document (docs/formats.md, "Sensitivities",
/// `answers`).

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sensei/engine/scene.hpp"
#include "sensei/learning/recovery.hpp"

namespace sensei::app::method {

/// \brief One answer of the expert by object names (learning::Answer): `less` is less sensitive
/// than `more`, or the two are equally sensitive (`tie`).
struct NamedAnswer {
  std::string less, more;
  bool tie = false;
  std::string label;  ///< names it in notes and reports, e.g. "question 3: C2 below D1"
};

/// The answer of question `question` (numbers from 1) on objects a, b: `preferred` is "A" (a is
/// the less sensitive), "B", "tie" or "undecided" (nothing: an undecided pair says nothing).
/// Labels read "question 3: C2 below D1" or "question 3: A1 ties A2". Throws
/// std::invalid_argument for another `preferred`.
std::optional<NamedAnswer> named_answer(int question, const std::string& a, const std::string& b,
                                        const std::string& preferred);

/// The answers of an active run's `active.json` document (its `pairs`, one per question, in the
/// order asked; docs/formats.md, "Active learning run"). `file` names it in errors: InputError
/// when `pairs` is missing or an entry lacks `a`, `b` or a known `preferred`.
std::vector<NamedAnswer> answers_of_active_run(const nlohmann::json& active,
                                               const std::string& file);

/// The answers as object indices of `scene`. Throws engine::InputError ("answers") naming an
/// object the scene lacks, or an answer on one object twice.
std::vector<learning::Answer> scene_answers(const std::vector<NamedAnswer>& answers,
                                            const engine::Scene& scene);

/// The sensitivities document's `answers` entries, one per outcome of `result`: `label`, `less`,
/// `more` (names), `tie`, `status` ("held", "no value", "contradicted"), `data_agrees`,
/// `data_ratio` (S_more / S_less without answers), `ratio` (in the result), `binding`, `note`.
nlohmann::json answers_json(const learning::RecoveryResult& result, const engine::Scene& scene);

}  // namespace sensei::app::method
