#pragma once
/// \file
/// \brief `sensei plan`: RRT* under the deformation cost with recovered sensitivities (seed
/// Sec. 4.4); writes the plan as a path file (`docs/formats.md`, "Plan").

#include <CLI/CLI.hpp>

namespace sensei::app {

/// Adds `plan` under `parent`; `exit_code` receives the run's result.
void add_plan_command(CLI::App& parent, int& exit_code);

}  // namespace sensei::app
