#pragma once
/// \file
/// \brief `sensei simulate`: execute a probe path in the soft-body simulation.

#include <CLI/CLI.hpp>

namespace sensei::app {

/// Adds `simulate` under `parent`; `exit_code` receives the run's result.
void add_simulate_command(CLI::App& parent, int& exit_code);

}  // namespace sensei::app
