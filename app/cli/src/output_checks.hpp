#pragma once
/// \file
/// \brief Checks every command gets before it runs, on what it will write: an output (--out,
/// --video, --png) that is one of the command's inputs is refused, so that no command replaces
/// the file or folder it reads; and the process's standard output is checked when the command
/// ends, so that a full disk or a closed pipe is an error, not an exit 0 with a short file.

#include <CLI/CLI.hpp>
#include <string>

namespace sensei::app::cli {

/// The flags whose values a command writes.
bool is_output_flag(const std::string& flag);

/// Throws engine::InputError naming the output flag, both spellings and the input's flag when an
/// output of `command` (is_output_flag, any of its values) is the same file or folder as one of
/// its other option or positional values: the same device and inode (std::filesystem::equivalent),
/// so another spelling, a hard link or a symbolic link to the input is caught. Values that name no
/// existing file are not inputs. Also refuses, before any work, an output whose name is longer
/// than 250 bytes, a file output whose folder does not exist, and a run folder (`--out` of `demo`,
/// `active` and the experiments, created with its parents) that exists as a file. Then locks each
/// run folder for this process (a POSIX write lock on run_folder_lock_file(DIR), held until it
/// exits; the folder itself is not created here): another process's lock refuses the run, naming
/// that process. Walks the subcommands `command`
/// selected.
void refuse_outputs_over_inputs(const CLI::App& command);

/// The lock file of run folder `dir`: TMPDIR/sensei-locks/run-H.lock, H the 16 hex digits of the
/// FNV-1a hash (64 bit) of the folder's absolute, weakly canonical path.
std::string run_folder_lock_file(const std::string& dir);

/// Flushes standard output (C++ and C streams) and returns the problem when a write to it failed
/// (for example "No space left on device"); empty when all was written.
std::string standard_output_problem();

}  // namespace sensei::app::cli
