#pragma once
/// \file
/// \brief Demonstration tasks (seed Sec. 4.1): a start pose, a target point the probe tip must
/// reach within a tolerance, and the collision planes that funnel the probe towards it
/// (`docs/formats.md`, "Task").

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "sensei/engine/collision_planes.hpp"
#include "sensei/engine/geometry.hpp"
#include "sensei/engine/scene.hpp"

namespace sensei::engine {

/// \brief One demonstration task in one scene.
struct DemonstrationTask {
  static constexpr int kFormatVersion = 1;
  std::string name;
  std::string scene;                                 ///< the scene's name
  std::pair<std::string, std::string> pair;          ///< the two objects the task probes
  Pose start;                                        ///< the probe's start pose
  Eigen::Vector3d target = Eigen::Vector3d::Zero();  ///< point the tip must reach (m)
  double tolerance = 0.01;                           ///< how close the tip must come (m, > 0)
  std::vector<CollisionPlane> planes;                ///< the funnel; normals unit length
  std::string source_file;
};

/// Reads a task file (JSON, `"format": "sensei-task"`, `"version": 1`) for `scene`. Throws
/// InputError naming file and field when it is malformed, names another scene or objects the scene
/// lacks, has a zero normal or axis, a non-positive tolerance, a target outside the workspace, or a
/// start pose on the wrong side of a collision plane.
DemonstrationTask read_task(const std::string& file, const Scene& scene);

/// The same from an already parsed document; `origin` names it in messages.
DemonstrationTask task_from_json(const nlohmann::json& document, const std::string& origin,
                                 const Scene& scene);

/// The task as JSON text in the task format (planar tasks in x, y, theta_deg).
std::string format_task(const DemonstrationTask& task, const Scene& scene);

/// The probe's tip at `pose`: pose * (0, 0, length / 2) for the cylinder; the pose's position for
/// a polygon probe (in the workspace's mid-plane).
Eigen::Vector3d probe_tip(const Scene& scene, const Pose& pose);

/// Distance (m) from the probe tip at `pose` to the task's target (for planar scenes, in x and y).
double distance_to_target(const Scene& scene, const DemonstrationTask& task, const Pose& pose);

/// True when the probe tip at `pose` is within the task's tolerance of its target (for planar
/// scenes, measured in x and y).
bool target_reached(const Scene& scene, const DemonstrationTask& task, const Pose& pose);

}  // namespace sensei::engine
