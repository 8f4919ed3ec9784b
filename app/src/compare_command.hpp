#pragma once
/// \file
/// \brief `sensei compare DEMO PLAN`: a demonstration and a plan for the same task side by side
/// (seed Fig. 5), with per-object and per-class deformation cost under the scene's ground truth
/// and the seed's error E(S_hat, S) = C_S(demo) - C_S(plan). The evaluation is in
/// truth_evaluation.hpp, the pictures and videos in comparison_views.hpp.

#include <CLI/CLI.hpp>

namespace sensei::app {

/// Adds `compare` under `parent`; `exit_code` receives the run's result.
void add_compare_command(CLI::App& parent, int& exit_code);

}  // namespace sensei::app
