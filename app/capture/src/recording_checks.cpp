#include "recording_checks.hpp"

#include <nlohmann/json.hpp>

namespace sensei::app::capture {

using nlohmann::json;

std::string header_problem(const engine::Scene& scene, const Demonstration& demo) {
  if (!demo.simulation_json.empty()) {
    const json recorded = json::parse(demo.simulation_json), now = scene.simulation.to_json();
    for (const auto& [key, value] : now.items()) {
      if (recorded.contains(key) && recorded.at(key) == value) continue;
      return "the header's simulation." + key + " " +
             (recorded.contains(key) ? recorded.at(key).dump() : std::string("(missing)")) +
             " is not the scene's " + value.dump() + ": the header was changed, or the scene";
    }
  }
  return {};
}

std::string status_problem(const Demonstration& demo, bool reached, double time_step) {
  const bool finish_command = !demo.steps.empty() && demo.steps.back().command.finish;
  const bool time_limit = demo.max_seconds > 0.0 &&
                          static_cast<double>(demo.steps.size()) * time_step >= demo.max_seconds;
  const bool stopped = finish_command || reached || time_limit;
  if (demo.status == "finished" && !stopped && demo.max_seconds > 0.0) {
    return "the end record says \"finished\", but the take stops short of the target, without "
           "a finish command, before its time limit: it was discarded";
  }
  if (demo.status == "discarded" && stopped) {
    return "the end record says \"discarded\", but the take stopped by itself (finish "
           "command, target or time limit)";
  }
  return "";
}

}  // namespace sensei::app::capture
