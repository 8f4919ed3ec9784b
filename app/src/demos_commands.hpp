#pragma once
/// \file
/// \brief `sensei demos list|show|repair`: review a folder of demonstrations, inspect one, and
/// recover an interrupted recording.

#include <CLI/CLI.hpp>

namespace sensei::app {

/// Adds `demos` and its subcommands under `parent`; `exit_code` receives each run's result.
void add_demos_commands(CLI::App& parent, int& exit_code);

}  // namespace sensei::app
