#pragma once
/// \file
/// \brief Pairs of an active-learning run that got no task (Algorithm 2 found none in its draws):
/// recorded in active.json's "untestable" with the generator's reason, left undecided, and named
/// in the report's ranking text (docs/formats.md, "Active learning run").

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace sensei::app::method {

/// \brief A pair (scene object indices) Algorithm 2 found no task for, and why.
struct UntestablePair {
  int a = 0, b = 0;
  std::string reason;  ///< the generator's one-line error
};

/// active.json's "untestable": [{"a": name, "b": name, "reason": text}] (`names`: object names in
/// scene order).
nlohmann::json untestable_json(const std::vector<UntestablePair>& untestable,
                               const std::vector<std::string>& names);

/// The untestable pairs of an active.json document as report text: "" when there are none (or no
/// "untestable" field), else " Untestable (no task, not ranked): A-B (reason); C-D (reason).".
std::string untestable_text(const nlohmann::json& active);

}  // namespace sensei::app::method
