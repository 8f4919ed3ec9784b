#pragma once
/// \file
/// \brief The learned values' uncertainty in Sensei's files: the `uncertainty` block of a
/// sensitivities file (docs/formats.md, "Sensitivities") and the values to plan with at a quantile
/// of it. Its text, Markdown and picture are in pipeline/uncertainty_report.hpp.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sensei/engine/scene.hpp"
#include "sensei/learning/bootstrap.hpp"

namespace sensei::app::method {

/// The `uncertainty` block for `result` (objects named by `scene`): method, level, draws, seed,
/// resampling, reference, per object its value and ratio intervals ([low, high]), shares at the
/// bounds and whether it is near one, the separated and not separated pairs, the pairs whose
/// learned order holds in fewer than `level` of the draws (`order_not_supported`), the shares
/// `below` (S_a < S_b) and every draw's values (`draw_values`, null where unidentifiable).
nlohmann::json uncertainty_json(const learning::BootstrapResult& result,
                                const learning::BootstrapSettings& settings,
                                const engine::Scene& scene);

/// The values to plan with at quantile `q` of a sensitivities file's bootstrap draws
/// (learning::quantile_values): per object S_base x the q-quantile of S_i / S_base, the base being
/// the least sensitive object of the file's values. Throws engine::InputError naming `file` and
/// the field when the file has no `uncertainty.draw_values`, a draw names another object or an
/// object has no value; std::invalid_argument for q outside [0, 1].
std::vector<double> quantile_planning_sensitivities(const std::string& file,
                                                    const engine::Scene& scene, double q);

}  // namespace sensei::app::method
