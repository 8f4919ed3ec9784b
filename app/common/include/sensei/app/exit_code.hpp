#pragma once
/// \file
/// \brief Exit codes of `sensei`, returned by the commands and by the pipeline and experiment
/// runs they call (also in README.md, "Exit codes").

namespace sensei::app {

/// Exit codes of `sensei`.
enum ExitCode : int {
  kExitOk = 0,             ///< success
  kExitFailure = 1,        ///< an unexpected failure (a bug or the system: disk, memory)
  kExitUsage = 2,          ///< bad command line: unknown flag, missing argument, bad value
  kExitBadInput = 3,       ///< a bad input file or value (scene, path, sensitivities, ...)
  kExitInvalidResult = 4,  ///< the command ran, and the thing it checked is invalid
                           ///< (e.g. `scene cost` on a path through a rigid obstacle)
};

}  // namespace sensei::app
