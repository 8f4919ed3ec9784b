#pragma once
/// \file
/// \brief recover()'s handling of answers (learning/recovery.hpp, "Answers"), private to the
/// learning library.

#include <vector>

#include "sensei/learning/answer_constraints.hpp"
#include "sensei/learning/recovery.hpp"

namespace sensei::learning::detail {

/// Appends one outcome per answer to `result.answers` (and notes for those left out), given the
/// data-only values `free` (one per problem variable, problem.objects order): an answer naming an
/// object that is no variable has no value; the others are kept in the order the data support
/// them while they can hold together (select_answers), the rest contradicted. Returns the kept
/// answers' edges over the problem's variables.
std::vector<Edge> apply_answers(const std::vector<Answer>& answers, const RecoveryProblem& problem,
                                const RecoverySettings& settings, const std::vector<double>& free,
                                RecoveryResult& result);

/// Fills each held answer's ratio and binding flag from `full` (one value per object, the
/// result), and notes the held answers the data-only values order otherwise.
void describe_held(const std::vector<double>& full, const RecoverySettings& settings,
                   RecoveryResult& result);

}  // namespace sensei::learning::detail
