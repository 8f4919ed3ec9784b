#pragma once
/// \file
/// \brief The one way choices are listed in help texts and errors: "a, b or c".

#include <string>
#include <vector>

namespace sensei::engine {

/// `names` joined by ", ", the last two by `last_separator` (", " keeps a plain list): "a, b or
/// c" with " or ". Empty for no names, the name alone for one.
std::string join_names(const std::vector<std::string>& names,
                       const std::string& last_separator = ", ");

}  // namespace sensei::engine
