#pragma once
// Helpers shared by the engine tests: temporary files and small scenes built from JSON.

#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "sensei/engine/scene.hpp"

namespace sensei::engine::testing {

/// A fresh temporary folder for this test process (created on first use).
std::string temp_dir();
/// Writes `content` to `temp_dir()/name` and returns the full path.
std::string write_temp_file(const std::string& name, const std::string& content);
/// A minimal valid scene document: one 0.2 m box object "A" at the origin, a cylinder probe of
/// radius 0.01 and length 0.3, workspace [-1, 1]^3, 1 cm voxels.
nlohmann::json minimal_scene_json();
/// Writes `scene` as JSON to a temporary file and loads it.
Scene load_scene_json(const nlohmann::json& scene, const std::string& name = "scene.json");
/// The path of a bundled asset, e.g. bundled("scenes/cube6.json").
std::string bundled(const std::string& relative);
/// A box object entry for scene JSON.
nlohmann::json box_object(const std::string& name, const Eigen::Vector3d& centre,
                          const Eigen::Vector3d& size, double sensitivity);

/// A closed hollow box like cube6, of other proportions and classes: six faces "XP", "XN", "YP",
/// "YN", "ZP", "ZN" (outward normals +x, -x, +y, -y, +z, -z), each a frustum `thickness` thick
/// whose sides are mitred at 45 degrees, `gap` (m) between adjacent faces, the hollow
/// 2 * inner_half across. `faces[f]` = (class label, ground-truth sensitivity) in that order.
/// 5 mm voxels, 2 cm probe 0.6 m long.
nlohmann::json closed_box_json(const Eigen::Vector3d& inner_half, double thickness, double gap,
                               const std::vector<std::pair<std::string, double>>& faces);

/// Another shape of enclosure: a closed hexagonal prism along z, every joint mitred. Six side
/// walls "wall0".."wall5" (wall k's outward normal at k * 60 degrees about z), each a rectangular
/// frustum `thickness` thick whose ends meet the neighbouring walls at 30-degree mitres and whose
/// top and bottom meet the plates at 45-degree mitres; a "lid" (z > 0) and a "base", each a
/// hexagonal frustum (a closed OBJ mesh written to temp_dir()). Adjacent bodies are `gap` (m)
/// apart across every mitre. The hollow has apothem `apothem` and height 2 * half_height.
/// `objects[i]` = (class label, ground-truth sensitivity) for wall0..wall5, lid, base. 18 adjacent
/// pairs (6 wall-wall, 12 wall-plate). 5 mm voxels, 2 cm probe 0.6 m long.
nlohmann::json hex_prism_json(double apothem, double half_height, double thickness, double gap,
                              const std::vector<std::pair<std::string, double>>& objects);

}  // namespace sensei::engine::testing
