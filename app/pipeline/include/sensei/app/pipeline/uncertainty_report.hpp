#pragma once
/// \file
/// \brief The learned values' uncertainty (method/uncertainty.hpp's `uncertainty` block) for
/// people: lines for a terminal, a Markdown section for report.md and a picture of the ratio
/// intervals.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "sensei/engine/scene.hpp"

namespace sensei::app::pipeline {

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
