#pragma once
/// \file
/// \brief `sensei active`: active learning (seed Sec. 4.2): Algorithm 1 asks for the
/// demonstrations that rank the scene's objects, Algorithm 2 generates each task, an expert
/// (oracle or a person) demonstrates it, and the sensitivities are learned from all of them
/// (`docs/formats.md`, "Active learning run").

#include <CLI/CLI.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace sensei::app {

/// Draws a preference graph with OpenCV (no Graphviz): one circle per object, columns by depth
/// (`depth[o]`, -1 for objects not in the graph, drawn grey on the right), arrows from the less to
/// the more sensitive object labelled with the question's order, ties as dashed lines. `edges`
/// holds (less, more, tie) per demonstration in order. 8-bit BGR image.
cv::Mat draw_preference_graph(const std::vector<std::string>& names, const std::vector<int>& depth,
                              const std::vector<std::tuple<int, int, bool>>& edges,
                              const std::string& title);

/// Adds `active` under `parent`; `exit_code` receives the run's result.
void add_active_command(CLI::App& parent, int& exit_code);

}  // namespace sensei::app
