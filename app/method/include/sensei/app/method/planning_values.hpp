#pragma once
/// \file
/// \brief The sensitivities a plan is made under: from a sensitivities file (docs/formats.md,
/// "Sensitivities") or the scene's own ground truth.

#include <string>
#include <vector>

#include "sensei/engine/scene.hpp"

namespace sensei::app::method {

/// S per object in scene order: from a sensitivities file, or the scene's own ground truth for
/// the word `truth`. Throws engine::InputError naming the file and object when one has none.
std::vector<double> planning_sensitivities(const std::string& argument, const engine::Scene& scene);

}  // namespace sensei::app::method
