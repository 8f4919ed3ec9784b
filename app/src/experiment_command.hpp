#pragma once
/// \file
/// \brief `sensei experiment NAME ... --out DIR` and `sensei experiment merge DIR... --out DIR`:
/// the seed's experiments (Table 1 on cube6, Table 2 on planar5) with independent trials that
/// can be sharded across machines and merged into exactly the tables of one run
/// (docs/formats.md, "Experiment directory").

#include <CLI/CLI.hpp>

namespace sensei::app {

/// Adds `experiment` (with its `merge` subcommand) under `parent`.
void add_experiment_command(CLI::App& parent, int& exit_code);

}  // namespace sensei::app
