#pragma once
/// \file
/// \brief `sensei tasks ...` subcommands: automatic demonstration tasks (seed Sec. 4.2,
/// Algorithm 2).

#include <CLI/CLI.hpp>

namespace sensei::app {

/// Adds `tasks generate` under `parent`; `exit_code` receives each run's result.
void add_task_commands(CLI::App& parent, int& exit_code);

}  // namespace sensei::app
