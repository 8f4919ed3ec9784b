#include "sensei/app/assets.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <vector>

#include "sensei/engine/error.hpp"

namespace sensei::app {
namespace fs = std::filesystem;

namespace {

fs::path executable_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : exe.parent_path();
}

}  // namespace

fs::path assets_dir() {
  if (const char* env = std::getenv("SENSEI_ASSETS"); env != nullptr && *env != '\0') return env;
  const fs::path installed = executable_dir() / ".." / SENSEI_INSTALL_ASSETS_RELATIVE;
  std::error_code ec;
  if (fs::is_directory(installed / "scenes", ec)) return fs::weakly_canonical(installed, ec);
  return SENSEI_SOURCE_ASSETS_DIR;
}

std::string resolve_asset(const std::string& argument, const std::string& folder,
                          const std::string& extension, const std::string& flag) {
  std::error_code ec;
  if (fs::is_regular_file(argument, ec)) return argument;
  if (fs::is_directory(argument, ec))
    throw engine::InputError(argument, flag, "expected a file, got a directory");
  if (fs::exists(argument, ec))  // a FIFO would block, a device would never end
    throw engine::InputError(argument, flag,
                             "expected a regular file, got a FIFO, socket or device");
  const fs::path bundled = assets_dir() / folder / (argument + extension);
  if (argument.find('/') == std::string::npos && fs::is_regular_file(bundled, ec)) {
    return bundled.string();
  }
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(assets_dir() / folder, ec)) {
    if (entry.path().extension() == extension) names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  std::string list;
  for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
  throw engine::InputError(
      argument, flag,
      "no such file, and no bundled " + folder + " of that name (bundled: " +
          (list.empty() ? "none found in " + (assets_dir() / folder).string() : list) + ")");
}

}  // namespace sensei::app
