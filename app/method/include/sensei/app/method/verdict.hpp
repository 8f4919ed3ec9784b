#pragma once
/// \file
/// \brief What a run's results contradict in a known ground truth (the verdict of `sensei demo`'s
/// report): the expert's answers, the order of the learned values, and the plans' behaviour.

#include <optional>
#include <string>
#include <vector>

#include "sensei/app/method/answers.hpp"
#include "sensei/engine/scene.hpp"

namespace sensei::app::method {

/// The answers that the ground truth `truth` (object order of `scene`) contradicts: an answer
/// "a below b" when S_a >= S_b, a tie when the two differ by more than `tie_tolerance` relative
/// (of the larger). Each as its label and the truth, e.g. "question 3: C2 below B1 (truth 0.9
/// and 0.3)". Names the scene lacks are reported as such.
std::vector<std::string> answers_against_truth(const engine::Scene& scene,
                                               const std::vector<double>& truth,
                                               const std::vector<NamedAnswer>& answers,
                                               double tie_tolerance = 1e-9);

/// The pairs of objects whose learned values (`learned`, object order; empty: not identified)
/// do not order them as `truth` does: every object of a lower truth strictly below every object
/// of a higher one. Each as "C2 0.1 not above B1 3.38 (truth 0.9 > 0.3)", or "B2 not identified".
/// At most `limit` entries, and a last one "... and N more" when there are more.
std::vector<std::string> order_against_truth(const engine::Scene& scene,
                                             const std::vector<double>& truth,
                                             const std::vector<std::optional<double>>& learned,
                                             std::size_t limit = 5);

}  // namespace sensei::app::method
