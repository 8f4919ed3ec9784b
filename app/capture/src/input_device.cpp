#include "sensei/app/capture/input_device.hpp"

#include <Eigen/Geometry>
#include <cmath>

#include "sensei/engine/error.hpp"
#include "sensei/engine/json_reader.hpp"

namespace sensei::app::capture {

using engine::InputError;
using engine::JsonReader;

ScriptDevice::ScriptDevice(const std::string& file) : file_(file) {
  const nlohmann::json document = JsonReader::parse_file(file);
  const JsonReader root(document, file);
  root.check_keys({"format", "version", "description", "commands"});
  root.expect_format("sensei-input-script", 1);
  double t = 0.0;
  for (const auto& c : root.at("commands").array(1)) {
    c.check_keys({"duration", "velocity", "angular", "event"});
    Segment s;
    s.start = t;
    if (auto e = c.maybe("event")) {
      s.event = e->string();
      if (s.event != "finish" && s.event != "discard" && s.event != "pause") {
        e->fail("expected \"finish\", \"discard\" or \"pause\", got " + e->describe());
      }
      if (c.has("duration") || c.has("velocity") || c.has("angular")) {
        c.fail("expected an event alone, or a duration with velocities");
      }
    } else {
      s.duration = c.at("duration").positive_number();
      if (auto v = c.maybe("velocity")) s.velocity = v->vector3();
      if (auto a = c.maybe("angular")) s.angular = a->vector3();
      t += s.duration;
    }
    segments_.push_back(s);
  }
}

double ScriptDevice::duration() const {
  double t = 0;
  for (const auto& s : segments_) t += s.duration;
  return t;
}

InputCommand ScriptDevice::poll(double time, double dt) {
  InputCommand command;
  // The segment covering the middle of the step gives the velocity; an event fires in the step
  // in which its time falls (events take no time).
  const double mid = time + 0.5 * dt;
  for (const auto& s : segments_) {
    if (s.event.empty()) {
      if (mid >= s.start && mid < s.start + s.duration) {
        command.velocity = s.velocity;
        command.angular = s.angular;
      }
    } else if (s.start >= time && s.start < time + dt) {
      command.finish = command.finish || s.event == "finish";
      command.discard = command.discard || s.event == "discard";
      command.pause = command.pause || s.event == "pause";
    } else if (s.start < time && s.event == "finish") {
      command.finish = true;  // past the end of the script: keep asking to finish
    }
  }
  return command;
}

std::unique_ptr<InputDevice> open_input_device(const std::string& spec) {
  if (spec.rfind("script:", 0) == 0) {
    const std::string file = spec.substr(7);
    if (file.empty()) throw InputError("--input", "", "expected script:FILE, got \"script:\"");
    return std::make_unique<ScriptDevice>(file);
  }
  throw InputError("--input", "",
                   "unknown input device \"" + spec +
                       "\" (expected script:FILE; the live devices open with open_live_device)");
}

engine::Pose apply_command(const engine::Pose& pose, const InputCommand& command, double dt,
                           engine::ProbeKind kind) {
  engine::Pose out = pose;
  Eigen::Vector3d velocity = command.velocity, angular = command.angular;
  if (kind == engine::ProbeKind::kPlanar) {
    velocity.z() = 0;
    angular.x() = angular.y() = 0;
  }
  out.position += velocity * dt;
  const double angle = angular.norm() * dt;
  if (angle > 0) {
    out.rotation =
        (Eigen::Quaterniond(Eigen::AngleAxisd(angle, angular.normalized())) * pose.rotation)
            .normalized();
  }
  return out;
}

}  // namespace sensei::app::capture
