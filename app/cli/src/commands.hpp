#pragma once
/// \file
/// \brief The commands of `sensei`, one source file each (`<name>_command.cpp`). Each adds itself
/// under `parent` and stores its run's ExitCode in `exit_code`; it parses its flags, calls the
/// libraries and prints.

#include <CLI/CLI.hpp>

namespace sensei::app::cli {

void add_scene_command(CLI::App& parent, int& exit_code);       ///< scene info | cost | render
void add_simulate_command(CLI::App& parent, int& exit_code);    ///< simulate
void add_record_command(CLI::App& parent, int& exit_code);      ///< record
void add_replay_command(CLI::App& parent, int& exit_code);      ///< replay
void add_demos_command(CLI::App& parent, int& exit_code);       ///< demos list | show | repair
void add_tasks_command(CLI::App& parent, int& exit_code);       ///< tasks generate
void add_learn_command(CLI::App& parent, int& exit_code);       ///< learn
void add_plan_command(CLI::App& parent, int& exit_code);        ///< plan
void add_benchmark_command(CLI::App& parent, int& exit_code);   ///< benchmark
void add_active_command(CLI::App& parent, int& exit_code);      ///< active
void add_compare_command(CLI::App& parent, int& exit_code);     ///< compare
void add_experiment_command(CLI::App& parent, int& exit_code);  ///< experiment NAME | merge
void add_demo_command(CLI::App& parent, int& exit_code);        ///< demo (the main job)

}  // namespace sensei::app::cli
