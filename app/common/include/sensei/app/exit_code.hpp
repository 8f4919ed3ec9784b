#pragma once
/// \file
/// \brief Exit codes of `sensei`, returned by the commands and by the pipeline and experiment
/// runs they call (also in README.md, "Exit codes").

#include <stdexcept>

namespace sensei::app {

/// Exit codes of `sensei`.
enum ExitCode : int {
  kExitOk = 0,             ///< success
  kExitFailure = 1,        ///< an unexpected failure (a bug or the system: disk, memory)
  kExitUsage = 2,          ///< bad command line: unknown flag, missing argument, bad value
  kExitBadInput = 3,       ///< a bad input file or value (scene, path, sensitivities, ...)
  kExitInvalidResult = 4,  ///< the command ran, and the thing it checked is invalid
                           ///< (e.g. `scene cost` on a path through a rigid obstacle)
  kExitStopped = 5,        ///< the person quit an interactive run; what was done is kept
};

/// \brief Thrown when the person quits an interactive run (the live window's quit). Not an
/// error: `sensei` prints "sensei: " and the message and exits with kExitStopped.
class StoppedByPerson : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace sensei::app
