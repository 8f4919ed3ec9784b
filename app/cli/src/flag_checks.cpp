#include "flag_checks.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "sensei/app/render_options.hpp"
#include "sensei/engine/error.hpp"
#include "sensei/engine/feature_extractor.hpp"
#include "sensei/engine/name_list.hpp"

namespace sensei::app::cli {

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

CLI::Validator seed64() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const std::string most = "18446744073709551615";  // 2^64 - 1
        const std::size_t digits = text.find_first_not_of('0');
        const std::string value = digits == std::string::npos ? "0" : text.substr(digits);
        if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos ||
            value.size() > most.size() || (value.size() == most.size() && value > most)) {
          return "expected a whole number from 0 to 2^64 - 1, got \"" + text + "\"";
        }
        return "";
      },
      "UINT64");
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

CLI::Validator positive_number() {
  return finite_number([](double v) { return v > 0; }, "a positive number", "NUMBER>0");
}

CLI::Validator frame_size() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        try {
          parse_frame_size(text, "");
          return "";
        } catch (const engine::InputError& e) {
          return e.problem();
        }
      },
      "WxH");
}

CLI::Validator finite_metres() {
  return finite_number([](double) { return true; }, "a number of metres", "METRES");
}

CLI::Validator nonnegative_number() {
  return finite_number([](double v) { return v >= 0; }, "a number >= 0", "NUMBER>=0");
}

std::string flag_for_option(const CLI::App* command, const std::string& option) {
  std::string dashed = "--" + option;
  std::replace(dashed.begin(), dashed.end(), '_', '-');
  std::string upper = option;
  std::transform(upper.begin(), upper.end(), upper.begin(),
                 [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
  std::vector<std::string> candidates = {dashed, upper};
  if (option == "relative_tie") candidates.insert(candidates.begin(), "--tie-relative");
  if (option == "absolute_tie") candidates.insert(candidates.begin(), "--tie-absolute");
  if (command != nullptr) {
    for (const auto& name : candidates) {
      if (command->get_option_no_throw(name) != nullptr) return name;
    }
  }
  return candidates.front();
}

std::string feature_extractor_choices() {
  std::vector<std::string> choices;
  for (const auto& e : engine::feature_extractors())
    choices.push_back(e.name + " (" + e.help + ")");
  return engine::join_names(choices, " or ");
}

}  // namespace sensei::app::cli
