#pragma once
/// \file
/// \brief Sensitivity files: one S per object, by name (`docs/formats.md`, "Sensitivities").

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "sensei/engine/scene.hpp"

namespace sensei::engine {

/// \brief Sensitivities by object name, as read from a file or produced by learning.
struct SensitivityTable {
  static constexpr int kFormatVersion = 1;
  std::map<std::string, double> values;  ///< object name -> S > 0
  std::string source_file;
};

/// Reads a sensitivities file (JSON, `"format": "sensei-sensitivities"`, `"version": 1`, a
/// `sensitivities` object of name -> positive number; other top-level fields are kept by writers
/// such as `sensei learn` and ignored here). Throws InputError naming file and field.
SensitivityTable read_sensitivities(const std::string& file);

/// The table in scene object order; objects the table does not name are empty. Throws
/// InputError when the table names an object the scene does not have.
std::vector<std::optional<double>> sensitivities_for_scene(const SensitivityTable& table,
                                                           const Scene& scene);

/// The scene's own ground-truth sensitivities in object order (empty where the scene has none).
std::vector<std::optional<double>> ground_truth_sensitivities(const Scene& scene);

}  // namespace sensei::engine
