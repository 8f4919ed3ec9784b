#include "person_flags.hpp"

#include <cmath>
#include <cstdlib>

#include "flag_checks.hpp"

namespace sensei::app::cli {
namespace {

// "M,RAD": two finite numbers > 0; false when the text is not that.
bool parse_precision(const std::string& text, double& metres, double& radians) {
  const std::size_t comma = text.find(',');
  if (comma == std::string::npos) return false;
  const std::string a = text.substr(0, comma), b = text.substr(comma + 1);
  char* end = nullptr;
  metres = std::strtod(a.c_str(), &end);
  if (a.empty() || *end != '\0') return false;
  radians = std::strtod(b.c_str(), &end);
  if (b.empty() || *end != '\0') return false;
  return std::isfinite(metres) && std::isfinite(radians) && metres > 0 && radians > 0;
}

CLI::Validator probability() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (text.empty() || *end != '\0' || !(v >= 0 && v < 1)) {
          return "expected a probability in [0, 1), got \"" + text + "\"";
        }
        return "";
      },
      "P");
}

CLI::Validator precision_pair() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        double m = 0, r = 0;
        if (!parse_precision(text, m, r)) {
          return "expected M,RAD (metres > 0, radians > 0), got \"" + text + "\"";
        }
        return "";
      },
      "M,RAD");
}

}  // namespace

void add_person_flags(CLI::App* c, method::PersonModelSettings& settings, PersonFlags& flags) {
  c->add_option("--person-delay", settings.delay,
                "Person: reaction delay in s; it acts on the probe it saw this long ago")
      ->capture_default_str()
      ->check(nonnegative_number());
  c->add_option("--person-tremor", settings.tremor,
                "Person: probability per simulation step that one motion key flips for that step")
      ->capture_default_str()
      ->check(probability());
  c->add_option("--person-precision", flags.precision,
                "Person: tip offset (m) and turn (rad) it does not correct [default: 0.005,0.05]")
      ->check(precision_pair());
  c->add_option("--person-give-up", settings.give_up,
                "Person: simulated seconds per take before it gives up (finishes short)")
      ->capture_default_str()
      ->check(positive_seconds());
  flags.seed_option =
      c->add_option("--person-seed", flags.seed, "Person: seed of its draws [default: --seed]")
          ->check(whole_number(0));
}

void apply_person_flags(const PersonFlags& flags, method::PersonModelSettings& settings,
                        std::optional<std::uint64_t>& seed) {
  if (!flags.precision.empty()) {
    parse_precision(flags.precision, settings.position_tolerance, settings.angle_tolerance);
  }
  if (flags.seed_option != nullptr && flags.seed_option->count() > 0) seed = flags.seed;
}

}  // namespace sensei::app::cli
