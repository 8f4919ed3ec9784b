#pragma once
/// \file
/// \brief Opening a user's input file safely: only regular files (a FIFO or a device such as
/// /dev/zero would block or never end), of a bounded size checked before reading, and JSON of a
/// bounded nesting depth checked before parsing.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

namespace sensei::engine {

/// Size limits (bytes) of Sensei's input files, checked before anything is read.
inline constexpr std::uintmax_t kMaxJsonFileBytes = 64ull << 20;      ///< scenes, tasks, ...
inline constexpr std::uintmax_t kMaxTextFileBytes = 256ull << 20;     ///< path CSVs
inline constexpr std::uintmax_t kMaxRecordingFileBytes = 1ull << 30;  ///< demonstrations
inline constexpr std::uintmax_t kMaxMeshFileBytes = 512ull << 20;     ///< meshes (assimp)
/// JSON nested deeper than this (arrays and objects) is refused before parsing; Sensei's own
/// files nest at most 6 levels.
inline constexpr int kMaxJsonDepth = 64;

/// Throws InputError naming `file` when it does not exist, is not a regular file (after
/// following symbolic links), or is larger than `max_bytes` (the limit is named).
void check_input_file(const std::string& file, std::uintmax_t max_bytes);

/// check_input_file(), then the whole file. Throws InputError when it cannot be read.
std::string read_input_file(const std::string& file, std::uintmax_t max_bytes);

/// Parses `text` (from `file`; `where`, e.g. "line 3", prefixes the position in messages) as
/// JSON after checking its nesting depth. Throws InputError naming the line and column of a
/// syntax error or of the first value nested deeper than kMaxJsonDepth.
nlohmann::json parse_json_text(const std::string& text, const std::string& file,
                               const std::string& where = "");

}  // namespace sensei::engine
