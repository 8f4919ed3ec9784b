#pragma once
/// \file
/// \brief `sensei plan`: RRT* under the deformation cost with recovered sensitivities (seed
/// Sec. 4.4); writes the plan as a path file (`docs/formats.md`, "Plan").

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "sensei/engine/scene.hpp"

namespace sensei::app {

/// S per object in scene order: from a sensitivities file, or the scene's own ground truth for
/// the word `truth`. Throws engine::InputError naming the file and object when one has none.
std::vector<double> planning_sensitivities(const std::string& argument, const engine::Scene& scene);

/// Adds `plan` under `parent`; `exit_code` receives the run's result.
void add_plan_command(CLI::App& parent, int& exit_code);

}  // namespace sensei::app
