#pragma once
/// \file
/// \brief Pictures of Algorithm 1's preference graph (seed Sec. 4.2), laid out by Graphviz.

#include <string>

namespace sensei::app::pipeline {

/// Lays out the DOT text `dot` with Graphviz's `dot` engine (libgvc, in-process) and writes it as
/// a PNG to `png` and as an SVG to `svg`, each through a temporary file and a rename, so neither
/// is ever half-written. Graphviz places edge labels as nodes of their own, so no two overlap.
/// Throws std::runtime_error naming the file when Graphviz cannot read the DOT text or write one.
void render_dot(const std::string& dot, const std::string& png, const std::string& svg);

}  // namespace sensei::app::pipeline
