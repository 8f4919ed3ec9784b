#pragma once
/// \file
/// \brief The `sensei` command line: subcommands, error reporting and exit codes.

namespace sensei::app {

/// Exit codes of `sensei` (also in README.md, "Exit codes").
enum ExitCode : int {
  kExitOk = 0,             ///< success
  kExitFailure = 1,        ///< an unexpected failure (a bug or the system: disk, memory)
  kExitUsage = 2,          ///< bad command line: unknown flag, missing argument, bad value
  kExitBadInput = 3,       ///< a bad input file or value (scene, path, sensitivities, ...)
  kExitInvalidResult = 4,  ///< the command ran, and the thing it checked is invalid
                           ///< (e.g. `scene cost` on a path through a rigid obstacle)
};

/// Runs `sensei` with the given arguments; prints to stdout/stderr and returns an ExitCode.
/// Errors are printed as one line on stderr starting with "sensei: error: ".
int run_cli(int argc, char** argv);

}  // namespace sensei::app
