#include "output_checks.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <utility>
#include <vector>

#include "sensei/engine/error.hpp"

namespace sensei::app::cli {

namespace fs = std::filesystem;

bool is_output_flag(const std::string& flag) {
  return flag == "--out" || flag == "--video" || flag == "--png";
}

namespace {

// The name a user typed for `option`: its long flag, or its positional name.
std::string spelled(const CLI::Option& option) {
  const std::vector<std::string> names = option.get_lnames();
  if (!names.empty()) return "--" + names.front();
  return option.get_name();
}

// The commands whose --out is a folder they create (with its parents); every other output is a
// file written into a folder that must exist.
bool writes_a_folder(const CLI::App& command) {
  const std::string name = command.get_name();
  const CLI::App* parent = command.get_parent();
  return name == "demo" || name == "active" || name == "experiment" ||
         (parent != nullptr && parent->get_name() == "experiment");
}

// Longer names fail only when the work is done: NAME_MAX is 255 bytes, and a file is written
// under its name with ".tmp" added before it is renamed into place.
constexpr std::size_t kMaxOutputName = 250;

// What is wrong with writing `value` as `flag` of `command`; empty when nothing.
std::string output_place_problem(const CLI::App& command, const std::string& flag,
                                 const std::string& value) {
  const fs::path path(value);
  const std::string name = path.filename().string();
  if (name.size() > kMaxOutputName) {
    return "the name \"" + name.substr(0, 24) + "...\" is " + std::to_string(name.size()) +
           " bytes long; at most " + std::to_string(kMaxOutputName);
  }
  std::error_code error;
  if (flag == "--out" && writes_a_folder(command)) {
    if (fs::exists(path, error) && !fs::is_directory(path, error))
      return "\"" + value + "\" exists and is not a folder";
    return {};
  }
  const fs::path folder = path.parent_path().empty() ? fs::path(".") : path.parent_path();
  if (!fs::is_directory(folder, error))
    return "the folder \"" + folder.string() + "\" does not exist";
  return {};
}

// Run folders in use by this process: their lock files stay open (and locked) until it exits.
std::vector<int>& held_run_folders() {
  static std::vector<int> fds;
  return fds;
}

}  // namespace

std::string run_folder_lock_file(const std::string& dir) {
  std::error_code error;
  const std::string path = fs::weakly_canonical(fs::absolute(dir, error), error).string();
  std::uint64_t hash = 1469598103934665603ull;  // FNV-1a
  for (const unsigned char c : path) {
    hash ^= c;
    hash *= 1099511628211ull;
  }
  char name[40];
  std::snprintf(name, sizeof name, "run-%016llx.lock", static_cast<unsigned long long>(hash));
  return (fs::temp_directory_path(error) / "sensei-locks" / name).string();
}

namespace {

// Locks the run folder `dir` for this process (run_folder_lock_file), held until it exits; the
// folder itself is not touched, so a run refused later for a bad option writes nothing. Throws
// when another process holds the lock, naming that process.
void lock_run_folder(const std::string& flag, const std::string& dir) {
  const std::string file = run_folder_lock_file(dir);
  std::error_code error;
  fs::create_directories(fs::path(file).parent_path(), error);
  const int fd = ::open(file.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0666);
  if (fd < 0) return;  // no lock to be had (another user's file): the run goes on unguarded
  struct flock lock {};
  lock.l_type = F_WRLCK;
  lock.l_whence = SEEK_SET;
  if (::fcntl(fd, F_SETLK, &lock) == 0) {
    held_run_folders().push_back(fd);
    return;
  }
  struct flock holder {};
  holder.l_type = F_WRLCK;
  holder.l_whence = SEEK_SET;
  const bool known = ::fcntl(fd, F_GETLK, &holder) == 0 && holder.l_type != F_UNLCK;
  ::close(fd);
  throw engine::InputError(
      flag, "",
      "the run folder \"" + dir + "\" is in use by " +
          (known ? "process " + std::to_string(holder.l_pid) : std::string("another process")) +
          " (another run is writing it); nothing was run");
}

void check_outputs_against_inputs(const std::vector<std::pair<std::string, std::string>>& inputs,
                                  const std::vector<std::pair<std::string, std::string>>& outputs) {
  for (const auto& [out_flag, out] : outputs) {
    std::error_code error;
    if (!fs::exists(out, error)) continue;
    for (const auto& [in_flag, in] : inputs) {
      if (!fs::equivalent(out, in, error)) continue;
      throw engine::InputError(out_flag, "",
                               "\"" + out + "\" is the same file as the input " + in_flag + " \"" +
                                   in + "\"; it would be replaced, so nothing was run");
    }
  }
}

void check_one_command(const CLI::App& command) {
  std::vector<std::pair<std::string, std::string>> inputs, outputs;  // (flag, value)
  for (const CLI::Option* option : command.get_options()) {
    if (option->count() == 0) continue;
    const std::string flag = spelled(*option);
    for (const std::string& value : option->results()) {
      if (value.empty()) continue;
      (is_output_flag(flag) ? outputs : inputs).emplace_back(flag, value);
    }
  }
  for (const auto& [flag, value] : outputs) {
    const std::string problem = output_place_problem(command, flag, value);
    if (!problem.empty()) throw engine::InputError(flag, "", problem + "; nothing was run");
  }
  // Two outputs at one place: the second write would replace the first.
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    for (std::size_t j = i + 1; j < outputs.size(); ++j) {
      std::error_code error;
      const fs::path a = fs::weakly_canonical(outputs[i].second, error);
      const fs::path b = fs::weakly_canonical(outputs[j].second, error);
      if (error || a != b) continue;
      throw engine::InputError(outputs[j].first, "",
                               "\"" + outputs[j].second + "\" is also the output " +
                                   outputs[i].first + " \"" + outputs[i].second +
                                   "\"; nothing was run");
    }
  }
  check_outputs_against_inputs(inputs, outputs);
  // The checks passed: a run folder is this run's alone from here on.
  for (const auto& [flag, value] : outputs) {
    if (flag == "--out" && writes_a_folder(command)) lock_run_folder(flag, value);
  }
}

}  // namespace

void refuse_outputs_over_inputs(const CLI::App& command) {
  check_one_command(command);
  for (const CLI::App* sub : command.get_subcommands()) refuse_outputs_over_inputs(*sub);
}

std::string standard_output_problem() {
  errno = 0;
  std::cout.flush();
  const bool failed = !std::cout || std::fflush(stdout) != 0 || std::ferror(stdout) != 0;
  if (!failed) return {};
  const int code = errno;
  return code != 0 ? std::strerror(code) : "a write failed";
}

}  // namespace sensei::app::cli
