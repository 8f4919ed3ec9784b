#pragma once
/// \file
/// \brief Flag checks shared by every command, with one-line messages (CLI11's own ranges print
/// the whole double range). They see the flag's text before conversion, so "-1" never wraps
/// round into an unsigned seed, and "nan" or "inf" never pass as a number.

#include <CLI/CLI.hpp>
#include <string>

namespace sensei::app::cli {

/// Digits only, at most 18 of them, with a value >= `minimum` ("INT>=minimum").
CLI::Validator whole_number(long minimum);
/// A 64-bit seed: digits only, at most 2^64 - 1 ("UINT64"), e.g. a task seed an active run
/// recorded in active.json.
CLI::Validator seed64();
/// A finite number of seconds > 0.
CLI::Validator positive_seconds();
/// A finite number (metres; negative allowed).
CLI::Validator finite_metres();
/// A finite number >= 0.
CLI::Validator nonnegative_number();
/// A finite number > 0 (CLI::PositiveNumber lets "nan" and "inf" through).
CLI::Validator positive_number();
/// A frame size "WxH", 16..4096 pixels per side (parse_frame_size), checked while the command
/// line is parsed: a bad size exits 2 before any work.
CLI::Validator frame_size();

/// The flag of `command` that sets a run's option (OptionError::option()): "--" and the option
/// with dashes for underscores ("plan_time" -> "--plan-time"), or the positional argument of
/// that name in capitals ("scene" -> "SCENE"), whichever `command` has; "relative_tie" and
/// "absolute_tie" are set by --tie-relative and --tie-absolute. Without a match (or a command):
/// the "--" form.
std::string flag_for_option(const CLI::App* command, const std::string& option);

/// The `--features` choices for a command's help, from the extractor registry
/// (engine/feature_extractor.hpp): "voxel (the voxel model's ...) or sim (...)".
std::string feature_extractor_choices();

}  // namespace sensei::app::cli
