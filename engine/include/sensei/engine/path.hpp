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
/// a path without poses, or one of more than kMaxPathPoses poses.
ProbePath read_path(const std::string& file);

/// The most poses a path file may hold: a planned path has hundreds, a 10-minute recording at
/// 60 steps/s 36,000; simulating 100,000 takes about a minute.
inline constexpr std::size_t kMaxPathPoses = 100000;

/// Checks that `path` (read from `file`) fits `scene`'s probe; throws InputError otherwise.
void check_path_fits_scene(const ProbePath& path, const std::string& file, const Scene& scene);

/// The CSV text of a path, numbers with 17 significant digits: positions round-trip exactly
/// through read_path, axis directions to within 1e-15 (they pass through a quaternion).
std::string format_path(const ProbePath& path);

/// Writes `content` to `file` through a temporary file and a rename, so that `file` is either
/// the old or the complete new content, never half-written: the temporary (`file`.tmp) is created
/// afresh (O_EXCL, O_NOFOLLOW: a symbolic link planted there is removed, never followed), every
/// write is checked, the file and then its folder are fsync'ed. Refuses (check_output_path) to
/// replace a symbolic link or anything but a regular file. Throws std::runtime_error naming the
/// file and the reason (e.g. "No space left on device"); nothing is left behind on failure.
void write_file_atomically(const std::string& file, const std::string& content);

/// Throws std::runtime_error when `file` exists and is a symbolic link or not a regular file
/// (a folder, FIFO or device): outputs replace regular files only.
void check_output_path(const std::string& file);

/// A fresh folder (mode 0700, `.sensei-XXXXXX`) beside `file`, for a library that writes files
/// by name (PLplot, Graphviz, OpenCV's video writer): nobody else can plant a link in it. Throws
/// std::runtime_error when it cannot be made.
std::string private_folder_beside(const std::string& file);

/// Moves `written` (a file a library wrote into private_folder_beside(`file`)) into place: it
/// must be a non-empty regular file; it is fsync'ed, renamed over `file` (check_output_path
/// first) and the folder synced; the private folder is removed, also on failure. Throws
/// std::runtime_error naming `file` and the reason.
void move_into_place(const std::string& written, const std::string& file);

/// fsync()s the folder holding `file`, so that a rename into it survives a crash. Throws
/// std::runtime_error naming the folder on failure.
void sync_folder_of(const std::string& file);

}  // namespace sensei::engine
