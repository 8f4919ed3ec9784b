#pragma once
/// \file
/// \brief Organ-like test scenes: smooth closed meshes (deformed ellipsoids) side by side, each
/// flattened where it meets a neighbour so that neighbours touch along a patch across a narrow
/// seam, without an enclosed cavity. Seeded and deterministic: the same settings give the same
/// meshes and scene byte for byte. Task generation on such scenes needs the free target rule
/// (task_generation.hpp, TargetRule::kFree).

#include <Eigen/Core>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace sensei::learning {

/// \brief How the organs are laid out, all centres in the plane z = 0.
enum class OrganLayout {
  kRing,  ///< on a closed ring: organ i touches i - 1 and i + 1 (n pairs), a free hole inside
  kArc,   ///< on an open 240-degree arc: organ i touches i - 1 and i + 1 only (n - 1 pairs)
};

/// \brief Settings of an organ scene. Lengths in metres.
struct OrganSceneSettings {
  std::string name = "organs6";  ///< scene name; mesh files are NAME-OBJECT.obj
  std::uint64_t seed = 1;        ///< every random choice (sizes, shapes, orientations)
  int organs = 6;                ///< 3..12
  OrganLayout layout = OrganLayout::kRing;
  double size_min = 0.30, size_max = 0.50;  ///< each organ's largest diameter, uniform in this
  /// Neighbours' centres lie this fraction of the sum of their radii apart (< 1: they would
  /// overlap, so each is cut back to a flat patch, the contact).
  double overlap = 0.85;
  double seam = 0.004;        ///< width of the slot between two touching patches (> 0)
  double roundness = 0.015;   ///< patch rims are rounded over about this length
  double bumpiness = 0.05;    ///< relative amplitude of the smooth bumps on each organ
  int subdivisions = 4;       ///< icosphere subdivisions of each mesh (4: 2,562 vertices)
  double voxel_size = 0.005;  ///< the scene's voxel edge
  double probe_radius = 0.01, probe_length = 0.5;
  /// Ground-truth classes in ring order, cycled: (label, sensitivity).
  std::vector<std::pair<std::string, double>> classes = {{"L", 0.2}, {"M", 0.4}, {"H", 0.8}};
};

/// \brief One organ: a closed, consistently wound (outward) triangle mesh in world coordinates.
struct Organ {
  std::string name, class_label;
  double sensitivity = 0;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< m
  std::vector<Eigen::Vector3d> vertices;             ///< m, world frame
  std::vector<Eigen::Vector3i> triangles;            ///< vertex indices, counter-clockwise outside
};

/// \brief A generated scene: the organs and which pairs were made to touch.
struct OrganScene {
  OrganSceneSettings settings;
  std::vector<Organ> organs;
  std::vector<std::pair<int, int>> contacts;  ///< organ index pairs cut to a shared patch
};

/// Generates the scene. Throws std::invalid_argument naming the setting when one is out of range.
OrganScene generate_organ_scene(const OrganSceneSettings& settings);

/// The mesh as Wavefront OBJ text (v and f lines, 1-based, 6 decimals: micrometres).
std::string organ_obj(const Organ& organ);

/// The sensei-scene document: each organ a mesh shape `mesh_dir/NAME-OBJECT.obj` (relative to the
/// scene file, scale 1, identity pose: the vertices are in world coordinates), its class,
/// sensitivity and colour, a material box the simulator pins on the side away from the layout's
/// centre; a workspace around everything with room for the probe, a start above the layout.
nlohmann::json organ_scene_json(const OrganScene& scene, const std::string& mesh_dir);

/// The file name of organ `organ`'s mesh: NAME-OBJECT.obj.
std::string organ_mesh_file(const OrganScene& scene, const Organ& organ);

}  // namespace sensei::learning
