#pragma once
/// \file
/// \brief Numbers as text for tables, reports and plan files, in one place.

#include <cstdio>
#include <string>

namespace sensei::app {

/// `value` printed by the printf conversion `format`, which takes exactly one double (e.g.
/// "%.6g", six significant digits, the experiment tables' format; "%.9g" for plan files). At
/// most 63 characters are kept.
inline std::string format_number(double value, const char* format = "%.6g") {
  char text[64];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

}  // namespace sensei::app
