#pragma once
/// \file
/// \brief Finding the bundled assets (scenes, paths, meshes) from the build tree or an install.

#include <filesystem>
#include <string>

namespace sensei::app {

/// The assets folder: `$SENSEI_ASSETS` when set, else `<prefix>/share/sensei/assets` beside an
/// installed binary, else the source tree's `assets/` (for binaries run from the build tree).
std::filesystem::path assets_dir();

/// `argument` when it names an existing file; else the bundled `assets/<folder>/<argument><ext>`
/// when that exists; else throws InputError(argument, flag, ...) listing the bundled names, `flag`
/// being the flag or option the argument came from.
std::string resolve_asset(const std::string& argument, const std::string& folder,
                          const std::string& extension, const std::string& flag);

}  // namespace sensei::app
