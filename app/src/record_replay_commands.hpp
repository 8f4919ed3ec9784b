#pragma once
/// \file
/// \brief `sensei record` and `sensei replay`: capture demonstrations and replay them headless.

#include <CLI/CLI.hpp>

namespace sensei::app {

/// Adds `record` and `replay` under `parent`; `exit_code` receives each run's result.
void add_record_and_replay_commands(CLI::App& parent, int& exit_code);

}  // namespace sensei::app
