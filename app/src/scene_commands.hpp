#pragma once
/// \file
/// \brief `sensei scene ...` subcommands.

#include <CLI/CLI.hpp>

namespace sensei::app {

/// Adds `scene info` and `scene cost` under `parent`; `exit_code` receives each run's result.
void add_scene_commands(CLI::App& parent, int& exit_code);

}  // namespace sensei::app
