#pragma once
/// \file
/// \brief The `sensei` command line: subcommands, error reporting and exit codes.

#include "sensei/app/exit_code.hpp"

namespace sensei::app::cli {

/// Runs `sensei` with the given arguments; prints to stdout/stderr and returns an ExitCode.
/// Errors are printed as one line on stderr starting with "sensei: error: ".
int run_cli(int argc, char** argv);

}  // namespace sensei::app::cli
