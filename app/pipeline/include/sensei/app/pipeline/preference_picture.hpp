#pragma once
/// \file
/// \brief Pictures of Algorithm 1's preference graph (seed Sec. 4.2): Graphviz's rendering of the
/// DOT file when `dot` is installed, else Sensei's own OpenCV drawing.

#include <opencv2/core.hpp>
#include <string>
#include <tuple>
#include <vector>

namespace sensei::app::pipeline {

/// Draws a preference graph with OpenCV (no Graphviz): one circle per object, columns by depth
/// (`depth[o]`, -1 for objects not in the graph, drawn grey on the right), arrows from the less to
/// the more sensitive object labelled with the question's order, ties as dashed lines. `edges`
/// holds (less, more, tie) per demonstration in order. 8-bit BGR image.
cv::Mat draw_preference_graph(const std::vector<std::string>& names, const std::vector<int>& depth,
                              const std::vector<std::tuple<int, int, bool>>& edges,
                              const std::string& title);

/// Writes `png` (atomically) from `dot_file` with Graphviz's `dot` when it is installed and
/// succeeds, else writes `own`. Throws what write_png throws when the file cannot be written.
void write_png_via_dot(const std::string& dot_file, const std::string& png, const cv::Mat& own);

}  // namespace sensei::app::pipeline
