#include "recording_checks.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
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

std::string target_problem(const engine::DemonstrationTask& task) {
  for (std::size_t k = 0; k < task.planes.size(); ++k) {
    const engine::CollisionPlane& plane = task.planes[k];
    const double outside = -(task.target - plane.point).dot(plane.normal);
    if (outside > task.tolerance) {
      return "the target lies " + json(outside).dump() +
             " m on the forbidden side of collision_planes[" + std::to_string(k) +
             "], more than the tolerance " + json(task.tolerance).dump() +
             " m: no tip kept to the planes can reach it";
    }
  }
  return {};
}

std::string task_header_problem(const Demonstration& demo, const engine::DemonstrationTask& task) {
  if (const std::string p = target_problem(task); !p.empty())
    return "the header's task.target: " + p + ": the header was changed, or the task";
  namespace fs = std::filesystem;
  const fs::path file(demo.file);
  if (file.parent_path().filename() != "demos") return {};
  const fs::path task_file =
      file.parent_path().parent_path() / "tasks" / (file.stem().string() + ".json");
  std::error_code error;
  if (!fs::is_regular_file(task_file, error)) return {};
  json run_task;
  try {
    std::ifstream in(task_file, std::ios::binary);
    run_task = json::parse(in);
  } catch (const std::exception&) {
    return "the run folder's task " + task_file.string() +
           " is not readable JSON, so the header's task cannot be checked against it";
  }
  const json header = json::parse(demo.task_json);
  if (header == run_task) return {};
  std::string field = "(its fields)";
  if (run_task.is_object() && header.is_object()) {
    for (const auto& [key, value] : run_task.items()) {
      if (!header.contains(key) || header.at(key) != value) {
        field = key;
        break;
      }
    }
    for (const auto& [key, value] : header.items())
      if (field == "(its fields)" && !run_task.contains(key)) field = key;
  }
  return "the header's task." + field + " is not that of the run folder's task " +
         task_file.string() + " (" +
         (run_task.contains(field) ? run_task.at(field).dump() : std::string("absent")) +
         "): the header was changed, or the task file";
}

std::string duration_problem(const Demonstration& demo, double time_step) {
  if (!(demo.max_seconds > 0.0) || !(time_step > 0.0)) return {};
  // The recorder's loop: step k is taken while k * time_step < max_seconds.
  long allowed = static_cast<long>(std::ceil(demo.max_seconds / time_step));
  while (allowed > 0 && static_cast<double>(allowed - 1) * time_step >= demo.max_seconds) --allowed;
  while (static_cast<double>(allowed) * time_step < demo.max_seconds) ++allowed;
  if (static_cast<long>(demo.steps.size()) <= allowed) return {};
  return "the header's max_seconds " + json(demo.max_seconds).dump() + " allows at most " +
         std::to_string(allowed) + " steps of " + json(time_step).dump() +
         " s, and the file holds " + std::to_string(demo.steps.size()) + ": the header was changed";
}

std::string status_problem(const Demonstration& demo, bool reached, double time_step) {
  const bool finish_command = !demo.steps.empty() && demo.steps.back().command.finish;
  const bool time_limit = demo.max_seconds > 0.0 &&
                          static_cast<double>(demo.steps.size()) * time_step >= demo.max_seconds;
  const bool stopped = finish_command || reached || time_limit;
  if (demo.status == TakeStatus::kFinished && !stopped && demo.max_seconds > 0.0) {
    return "the end record says \"finished\", but the take stops short of the target, without "
           "a finish command, before its time limit: it was discarded";
  }
  if (demo.status == TakeStatus::kDiscarded && stopped) {
    return "the end record says \"discarded\", but the take stopped by itself (finish "
           "command, target or time limit)";
  }
  return "";
}

}  // namespace sensei::app::capture
