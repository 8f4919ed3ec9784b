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

namespace {

// A finite number (the whole text, as strtod reads it) for which `ok` holds; otherwise
// "expected <what>, got "<text>"".
CLI::Validator finite_number(bool (*ok)(double), const std::string& what, const std::string& name) {
  return CLI::Validator(
      [ok, what](std::string& text) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (text.empty() || *end != '\0' || !std::isfinite(v) || !ok(v)) {
          return "expected " + what + ", got \"" + text + "\"";
        }
        return "";
      },
      name);
}

}  // namespace

CLI::Validator positive_seconds() {
  return finite_number([](double v) { return v > 0; }, "seconds > 0", "SECONDS>0");
}

CLI::Validator finite_metres() {
  return finite_number([](double) { return true; }, "a number of metres", "METRES");
}

CLI::Validator nonnegative_number() {
  return finite_number([](double v) { return v >= 0; }, "a number >= 0", "NUMBER>=0");
}

}  // namespace sensei::app
