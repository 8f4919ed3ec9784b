#pragma once
/// \file
/// \brief `sensei benchmark`: planner configurations x tasks x seeds on one scene, written as
/// OMPL benchmark logs (one per task), a JSON summary and a cost-against-time picture per task
/// (`docs/formats.md`, "Planner benchmark").

#include <CLI/CLI.hpp>

namespace sensei::app {

/// Adds `benchmark` under `parent`; `exit_code` receives the run's result.
void add_benchmark_command(CLI::App& parent, int& exit_code);

}  // namespace sensei::app
