#include "sensei/app/method/person_settings.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "sensei/app/option_error.hpp"

namespace sensei::app::method {
namespace {

std::string number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

void check_person_settings(const PersonModelSettings& s) {
  auto fail = [](const std::string& what) { throw std::invalid_argument("person model: " + what); };
  if (!(s.delay >= 0) || !std::isfinite(s.delay)) fail("delay must be a number of seconds >= 0");
  if (!(s.tremor >= 0 && s.tremor < 1)) fail("tremor must be a probability in [0, 1)");
  if (!(s.position_tolerance > 0) || !std::isfinite(s.position_tolerance))
    fail("position_tolerance must be a number of metres > 0");
  if (!(s.angle_tolerance > 0) || !std::isfinite(s.angle_tolerance))
    fail("angle_tolerance must be a number of radians > 0");
  if (!(s.move_limit > 0) || !std::isfinite(s.move_limit))
    fail("move_limit must be a number of seconds > 0");
  if (s.max_keys < 1 || s.max_keys > 6) fail("max_keys must be 1 to 6");
  if (!(s.give_up > 0) || !std::isfinite(s.give_up)) fail("give_up must be seconds > 0");
}

void check_person_options(const PersonModelSettings& s, const std::string& run) {
  if (!(s.delay >= 0) || !std::isfinite(s.delay))
    throw OptionError(run, "person_delay", "expected seconds >= 0");
  if (!(s.tremor >= 0 && s.tremor < 1))
    throw OptionError(run, "person_tremor", "expected a probability in [0, 1)");
  if (!(s.position_tolerance > 0) || !std::isfinite(s.position_tolerance) ||
      !(s.angle_tolerance > 0) || !std::isfinite(s.angle_tolerance))
    throw OptionError(run, "person_precision", "expected metres > 0 and radians > 0");
  if (!(s.move_limit > 0) || !std::isfinite(s.move_limit))
    throw OptionError(run, "person_move_limit", "expected seconds > 0");
  if (s.max_keys < 1 || s.max_keys > 6)
    throw OptionError(run, "person_max_keys", "expected 1 to 6 keys");
  if (!(s.give_up > 0) || !std::isfinite(s.give_up))
    throw OptionError(run, "person_give_up", "expected seconds > 0");
}

std::string person_device_name(const PersonModelSettings& s) {
  return "person(delay=" + number(s.delay) + " s, tremor=" + number(s.tremor) +
         ", precision=" + number(s.position_tolerance) + " m/" + number(s.angle_tolerance) +
         " rad, move_limit=" + number(s.move_limit) + " s, max_keys=" + std::to_string(s.max_keys) +
         ", give_up=" + number(s.give_up) + " s, seed=" + std::to_string(s.seed) + ")";
}

}  // namespace sensei::app::method
