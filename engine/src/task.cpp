#include "sensei/engine/task.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "sensei/engine/error.hpp"
#include "sensei/engine/json_reader.hpp"
#include "sensei/engine/scene_loader.hpp"

namespace sensei::engine {
Eigen::Vector3d probe_tip(const Scene& scene, const Pose& pose) {
  if (const auto* c = std::get_if<CylinderProbe>(&scene.probe)) {
    return pose.apply(Eigen::Vector3d(0, 0, 0.5 * c->length));
  }
  return {pose.position.x(), pose.position.y(), scene.workspace.center().z()};
}

double distance_to_target(const Scene& scene, const DemonstrationTask& task, const Pose& pose) {
  Eigen::Vector3d d = probe_tip(scene, pose) - task.target;
  if (scene.probe_kind() == ProbeKind::kPlanar) d.z() = 0;
  return d.norm();
}

bool target_reached(const Scene& scene, const DemonstrationTask& task, const Pose& pose) {
  const Eigen::Vector3d tip = probe_tip(scene, pose);
  if (scene.probe_kind() == ProbeKind::kPlanar) {
    return (tip.head<2>() - task.target.head<2>()).norm() <= task.tolerance;
  }
  return (tip - task.target).norm() <= task.tolerance;
}

DemonstrationTask read_task(const std::string& file, const Scene& scene) {
  return task_from_json(JsonReader::parse_file(file), file, scene);
}

DemonstrationTask task_from_json(const nlohmann::json& document, const std::string& file,
                                 const Scene& scene) {
  const JsonReader root(document, file);
  root.check_keys({"format", "version", "name", "scene", "pair", "start", "target", "tolerance",
                   "collision_planes"});
  root.expect_format("sensei-task", DemonstrationTask::kFormatVersion);
  DemonstrationTask task;
  task.source_file = file;
  task.name = root.at("name").string();
  if (const auto s = root.at("scene"); s.string() != scene.name) {
    s.fail("expected the scene \"" + scene.name + "\", got " + s.describe());
  }
  task.scene = scene.name;
  const auto pair = root.at("pair");
  const auto names = pair.array(2);
  if (names.size() != 2) pair.fail("expected two object names, got " + pair.describe());
  for (const auto& n : names) {
    if (scene.object_index(n.string()) < 0) {
      n.fail("scene \"" + scene.name + "\" has no deformable object " + n.describe());
    }
  }
  task.pair = {names[0].string(), names[1].string()};
  if (task.pair.first == task.pair.second)
    pair.fail("expected two different objects, got " + pair.describe());

  const bool planar = scene.probe_kind() == ProbeKind::kPlanar;
  const auto start = root.at("start");
  task.start = read_probe_pose(start, scene.probe_kind());
  const auto target = root.at("target");
  if (planar) {
    const Eigen::Vector2d t = target.vector2();
    task.target = {t.x(), t.y(), scene.workspace.center().z()};
  } else {
    task.target = target.vector3();
  }
  if (!scene.workspace.contains(task.target)) {
    target.fail("expected a point inside the workspace, got " + target.describe());
  }
  task.tolerance = root.at("tolerance").positive_number();
  if (auto planes = root.maybe("collision_planes")) {
    for (const auto& p : planes->array()) {
      p.check_keys({"point", "normal"});
      CollisionPlane plane;
      plane.point = p.at("point").vector3();
      const auto n = p.at("normal");
      const Eigen::Vector3d normal = n.vector3();
      if (normal.norm() < 1e-9) n.fail("expected a non-zero normal, got " + n.describe());
      plane.normal = unit_direction(normal);
      task.planes.push_back(plane);
    }
  }
  if (!probe_respects_planes(scene.probe, task.start, task.planes)) {
    start.fail("the start pose crosses a collision plane (the probe must start inside the funnel)");
  }
  return task;
}

std::string format_task(const DemonstrationTask& task, const Scene& scene) {
  nlohmann::json j = {{"format", "sensei-task"},
                      {"version", DemonstrationTask::kFormatVersion},
                      {"name", task.name},
                      {"scene", task.scene},
                      {"pair", {task.pair.first, task.pair.second}},
                      {"tolerance", task.tolerance}};
  if (scene.probe_kind() == ProbeKind::kPlanar) {
    j["start"] = {{"position", {task.start.position.x(), task.start.position.y()}},
                  {"theta_deg", planar_angle(task.start) / kRadiansPerDegree}};
    j["target"] = {task.target.x(), task.target.y()};
  } else {
    const Eigen::Vector3d a = task.start.rotation * Eigen::Vector3d::UnitZ();
    j["start"] = {
        {"position", {task.start.position.x(), task.start.position.y(), task.start.position.z()}},
        {"axis", {a.x(), a.y(), a.z()}}};
    j["target"] = {task.target.x(), task.target.y(), task.target.z()};
  }
  nlohmann::json planes = nlohmann::json::array();
  for (const auto& p : task.planes) {
    planes.push_back({{"point", {p.point.x(), p.point.y(), p.point.z()}},
                      {"normal", {p.normal.x(), p.normal.y(), p.normal.z()}}});
  }
  j["collision_planes"] = planes;
  return j.dump(2) + "\n";
}

}  // namespace sensei::engine
