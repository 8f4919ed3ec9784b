#pragma once
/// \file
/// \brief Probe paths and their CSV file format (`docs/formats.md`, "Path").

#include <string>
#include <vector>

#include "sensei/engine/geometry.hpp"
#include "sensei/engine/scene.hpp"

namespace sensei::engine {

/// \brief A discrete probe path: poses in order (seed Sec. 3, tau).
struct ProbePath {
  static constexpr int kFormatVersion = 1;
  ProbeKind kind = ProbeKind::kFiveDof;
  std::vector<Pose> poses;
};

/// Reads a path CSV. The first line is `# sensei-path 1`; further `#` lines are comments; the
/// header is `x,y,z,dx,dy,dz` (5DoF: probe centre in m and axis direction, normalised on
/// reading) or `x,y,theta` (SE(2): m and radians); then one pose per line.
/// Throws InputError naming the file and line for a missing or wrong version line, an unknown
/// header, a row with the wrong number of fields, a non-number or non-finite value, a zero axis,
/// or a path without poses.
ProbePath read_path(const std::string& file);

/// Checks that `path` (read from `file`) fits `scene`'s probe; throws InputError otherwise.
void check_path_fits_scene(const ProbePath& path, const std::string& file, const Scene& scene);

/// The CSV text of a path, numbers with 17 significant digits: positions round-trip exactly
/// through read_path, axis directions to within 1e-15 (they pass through a quaternion).
std::string format_path(const ProbePath& path);

/// Writes `content` to `file` through a temporary file and a rename, so that `file` is either
/// the old or the complete new content, never half-written. Throws std::runtime_error on I/O
/// failure.
void write_file_atomically(const std::string& file, const std::string& content);

}  // namespace sensei::engine
