#pragma once
// Runs the real `sensei` binary as a user would, with stdout and stderr captured.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace sensei::testing {

struct RunResult {
  int exit_code = -1;  ///< the exit status, -1 when killed by a signal
  std::string out, err;
};

inline std::string slurp(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// A scratch folder for this test process (created on first use).
inline std::string scratch() {
  static const std::string dir = [] {
    const auto d =
        std::filesystem::temp_directory_path() / ("sensei-test-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d.string();
  }();
  return dir;
}

/// Runs `binary args` from `cwd` (with `env` assignments in front), stdin from /dev/null.
inline RunResult run_sensei(const std::string& args, const std::string& binary = SENSEI_BINARY,
                            const std::string& cwd = ".", const std::string& env = "") {
  static int counter = 0;
  const std::string base = scratch() + "/run" + std::to_string(++counter);
  const std::string command = "cd '" + cwd + "' && " + env + " '" + binary + "' " + args + " >'" +
                              base + ".out' 2>'" + base + ".err' </dev/null";
  const int status = std::system(command.c_str());
  RunResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(base + ".out");
  r.err = slurp(base + ".err");
  return r;
}

/// run_sensei with the built binary from here: the tests' usual call.
inline RunResult run(const std::string& args) {
  return run_sensei(args);
}

inline std::string asset_path(const std::string& relative) {
  return std::string(SENSEI_ASSETS_DIR) + "/" + relative;
}

}  // namespace sensei::testing
