#pragma once
/// \file
/// \brief Plots drawn by PLplot, each written as PNG (pngcairo) and SVG.

#include <filesystem>
#include <functional>
#include <string>

class plstream;

namespace sensei::app {

/// \brief A plot: drawn by `draw` on a PLplot stream already set up (white background, colour 1
/// black, `width` x `height` pixels), once per output format.
struct Plot {
  std::string name;  ///< file name without extension, e.g. "class_costs"
  int width = 760, height = 440;
  std::function<void(plstream&)> draw;
};

/// Writes `dir`/NAME.png (PLplot's pngcairo) and `dir`/NAME.svg, each through a temporary file and
/// a rename. Throws std::runtime_error naming the file when it cannot be written.
void write_plot(const std::filesystem::path& dir, const Plot& plot);

}  // namespace sensei::app
