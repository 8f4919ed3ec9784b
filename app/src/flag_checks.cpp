#include "flag_checks.hpp"

#include <cmath>
#include <cstdlib>
#include <string>

namespace sensei::app {

CLI::Validator whole_number(long minimum) {
  return CLI::Validator(
      [minimum](std::string& text) -> std::string {
        if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos ||
            text.size() > 18 || std::stol(text) < minimum) {
          return "expected a whole number >= " + std::to_string(minimum) + ", got \"" + text + "\"";
        }
        return "";
      },
      "INT>=" + std::to_string(minimum));
}

CLI::Validator positive_seconds() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (text.empty() || *end != '\0' || !(v > 0) || !std::isfinite(v)) {
          return "expected seconds > 0, got \"" + text + "\"";
        }
        return "";
      },
      "SECONDS>0");
}

CLI::Validator finite_metres() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (text.empty() || *end != '\0' || !std::isfinite(v)) {
          return "expected a number of metres, got \"" + text + "\"";
        }
        return "";
      },
      "METRES");
}

CLI::Validator nonnegative_number() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (text.empty() || *end != '\0' || !(v >= 0) || !std::isfinite(v)) {
          return "expected a number >= 0, got \"" + text + "\"";
        }
        return "";
      },
      "NUMBER>=0");
}

}  // namespace sensei::app
