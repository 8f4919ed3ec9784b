#pragma once
/// \file
/// \brief The learned values' uncertainty in Sensei's files and reports: the `uncertainty` block
/// of a sensitivities file (docs/formats.md, "Sensitivities"), plans at a quantile of it, and its
/// picture.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sensei/engine/scene.hpp"
#include "sensei/learning/bootstrap.hpp"

namespace sensei::app::pipeline {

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

/// One line per object of `order` (names) for a terminal: "name  value  [low, high] (40 % at the
/// lower bound, 30 % at the upper)  ratio [low, high]" (the shares only where not 0), after a line
/// naming the level, draws and reference; below them the not separated pairs and, when the block
/// has `order_not_supported`, those pairs with the learned order and the share of the draws
/// holding it ("B2 < C2 (60 %)").
std::string uncertainty_text(const nlohmann::json& uncertainty, const nlohmann::json& sensitivities,
                             const std::vector<std::string>& order);

/// A Markdown section ("How sure are the values") with the table of intervals (one row per object
/// of `order`, the value interval with its shares at the bounds as in uncertainty_text()), the
/// pairs not separated, those whose order the draws do not support, and `picture` (relative path,
/// may be empty) below it.
std::string uncertainty_markdown(const nlohmann::json& uncertainty,
                                 const nlohmann::json& sensitivities,
                                 const std::vector<std::string>& order, const std::string& picture);

/// Draws the ratio intervals (log scale, one bar per object with its point value, coloured as
/// the scene colours the object) to `dir`/`name`.png and .svg. Throws std::runtime_error naming
/// the file when it cannot be written.
void write_uncertainty_plot(const std::string& dir, const std::string& name,
                            const nlohmann::json& uncertainty, const nlohmann::json& sensitivities,
                            const engine::Scene& scene);

}  // namespace sensei::app::pipeline
