#include "test_scenes.hpp"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "sensei/engine/scene_loader.hpp"

namespace sensei::engine::testing {

std::string temp_dir() {
  static const std::string dir = [] {
    const auto d =
        std::filesystem::temp_directory_path() / ("sensei-test-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d.string();
  }();
  return dir;
}

std::string write_temp_file(const std::string& name, const std::string& content) {
  const std::string path = temp_dir() + "/" + name;
  std::ofstream(path, std::ios::binary) << content;
  return path;
}

nlohmann::json box_object(const std::string& name, const Eigen::Vector3d& centre,
                          const Eigen::Vector3d& size, double sensitivity) {
  return {{"name", name},
          {"class", name},
          {"shape", {{"type", "box"}, {"size", {size.x(), size.y(), size.z()}}}},
          {"pose", {{"position", {centre.x(), centre.y(), centre.z()}}}},
          {"sensitivity", sensitivity}};
}

nlohmann::json minimal_scene_json() {
  return {{"format", "sensei-scene"},
          {"version", 1},
          {"name", "minimal"},
          {"workspace", {{"min", {-1, -1, -1}}, {"max", {1, 1, 1}}}},
          {"voxel_size", 0.01},
          {"probe", {{"type", "cylinder"}, {"radius", 0.01}, {"length", 0.3}}},
          {"start", {{"position", {0.5, 0, 0}}, {"axis", {-1, 0, 0}}}},
          {"objects", {box_object("A", {0, 0, 0}, {0.2, 0.2, 0.2}, 0.5)}}};
}

nlohmann::json closed_box_json(const Eigen::Vector3d& inner_half, double thickness, double gap,
                               const std::vector<std::pair<std::string, double>>& faces) {
  const double d = gap / std::sqrt(2.0);  // each mitre stops this far short of the bisector
  const Eigen::Vector3d outer_half = inner_half + Eigen::Vector3d::Constant(thickness);
  // Per face (+x, -x, +y, -y, +z, -z): the axis, its sign, the rotation taking local z to the
  // outward normal, and the world axes of the frustum's local x and y.
  struct Face {
    int axis;
    double sign;
    Eigen::Vector3d rpy;
    int local_x, local_y;
  };
  const Face kFaces[6] = {{0, 1, {0, 90, 0}, 2, 1},  {0, -1, {0, -90, 0}, 2, 1},
                          {1, 1, {-90, 0, 0}, 0, 2}, {1, -1, {90, 0, 0}, 0, 2},
                          {2, 1, {0, 0, 0}, 0, 1},   {2, -1, {180, 0, 0}, 0, 1}};
  static const char* kNames[6] = {"XP", "XN", "YP", "YN", "ZP", "ZN"};
  nlohmann::json objects = nlohmann::json::array();
  for (int f = 0; f < 6; ++f) {
    const Face& face = kFaces[f];
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    centre[face.axis] = face.sign * (inner_half[face.axis] + 0.5 * thickness);
    auto extents = [&](const Eigen::Vector3d& half) {
      return nlohmann::json{2 * (half[face.local_x] - d), 2 * (half[face.local_y] - d)};
    };
    objects.push_back({{"name", kNames[f]},
                       {"class", faces[f].first},
                       {"shape",
                        {{"type", "frustum"},
                         {"bottom", extents(inner_half)},
                         {"top", extents(outer_half)},
                         {"height", thickness}}},
                       {"pose",
                        {{"position", {centre.x(), centre.y(), centre.z()}},
                         {"rpy_deg", {face.rpy.x(), face.rpy.y(), face.rpy.z()}}}},
                       {"sensitivity", faces[f].second}});
  }
  const double reach = outer_half.maxCoeff() + 0.7;
  return {
      {"format", "sensei-scene"},
      {"version", 1},
      {"name", "closed-box"},
      {"workspace", {{"min", {-reach, -reach, -reach}}, {"max", {reach, reach, reach}}}},
      {"voxel_size", 0.005},
      {"adjacency_gap", 0.03},
      {"probe", {{"type", "cylinder"}, {"radius", 0.01}, {"length", 0.6}}},
      {"start",
       {{"position", {outer_half.x() + 0.35, outer_half.y() + 0.35, 0}}, {"axis", {-1, -1, 0}}}},
      {"objects", objects}};
}

Scene load_scene_json(const nlohmann::json& scene, const std::string& name) {
  return load_scene(write_temp_file(name, scene.dump(2)));
}

std::string bundled(const std::string& relative) {
  return std::string(SENSEI_ASSETS_DIR) + "/" + relative;
}

nlohmann::json hex_prism_json(double apothem, double half_height, double thickness, double gap,
                              const std::vector<std::pair<std::string, double>>& objects) {
  const double kTan30 = std::tan(M_PI / 6), kCos30 = std::cos(M_PI / 6);
  const double a = apothem, h = half_height, t = thickness;
  // Each mitre stops gap / 2 short of its bisecting plane: along a wall's length (30-degree
  // mitre between walls) by cut_x, across a 45-degree mitre (walls and plates) by cut_45.
  const double cut_x = 0.5 * gap / kCos30, cut_45 = gap / std::sqrt(2.0);
  // A wall: a rectangular frustum from its inner face (local z = -t/2) to its outer face, local x
  // along the wall, local y along the prism axis.
  const nlohmann::json wall = {{"type", "frustum"},
                               {"bottom", {2 * (a * kTan30 - cut_x), 2 * (h - cut_45)}},
                               {"top", {2 * ((a + t) * kTan30 - cut_x), 2 * (h + t - cut_45)}},
                               {"height", t}};
  // A plate: a hexagonal frustum (a closed OBJ mesh) from its inner hexagon (local z = -t/2,
  // apothem a - cut_45) to its outer one (apothem a + t - cut_45), vertices at 30 + 60 k degrees.
  std::ostringstream obj;
  for (int face = 0; face < 2; ++face) {
    const double radius = (a + face * t - cut_45) / kCos30, z = (face - 0.5) * t;
    for (int k = 0; k < 6; ++k) {
      const double angle = M_PI / 6 + k * M_PI / 3;
      obj << "v " << radius * std::cos(angle) << " " << radius * std::sin(angle) << " " << z
          << "\n";
    }
  }
  for (int k = 1; k < 5; ++k) obj << "f 1 " << k + 2 << " " << k + 1 << "\n";  // inner, -z
  for (int k = 1; k < 5; ++k) obj << "f 7 " << k + 7 << " " << k + 8 << "\n";  // outer, +z
  for (int k = 0; k < 6; ++k) {
    const int i0 = 1 + k, i1 = 1 + (k + 1) % 6, o0 = i0 + 6, o1 = i1 + 6;
    obj << "f " << i0 << " " << i1 << " " << o1 << "\nf " << i0 << " " << o1 << " " << o0 << "\n";
  }
  const std::string plate_file = write_temp_file("hex-plate.obj", obj.str());
  const nlohmann::json plate = {{"type", "mesh"}, {"file", plate_file}};
  // The simulator pins a patch of each object's inner skin (no gravity: the rest is free).
  const double c = 0.5 * a * kTan30, q = 0.5 * h, p = 0.5 * a;
  const nlohmann::json wall_fixed = {
      {{"min", {-c, -q, -0.5 * t}}, {"max", {c, q, -0.5 * t + 0.02}}}};
  const nlohmann::json plate_fixed = {
      {{"min", {-p, -p, -0.5 * t}}, {"max", {p, p, -0.5 * t + 0.02}}}};
  nlohmann::json list = nlohmann::json::array();
  auto add = [&](const std::string& name, std::size_t i, const nlohmann::json& shape,
                 const Eigen::Vector3d& at, const Eigen::Vector3d& rpy_deg,
                 const nlohmann::json& fixed) {
    list.push_back({{"name", name},
                    {"class", objects.at(i).first},
                    {"shape", shape},
                    {"fixed", fixed},
                    {"pose",
                     {{"position", {at.x(), at.y(), at.z()}},
                      {"rpy_deg", {rpy_deg.x(), rpy_deg.y(), rpy_deg.z()}}}},
                    {"sensitivity", objects.at(i).second}});
  };
  for (int k = 0; k < 6; ++k) {
    // Rz(90 + 60 k) Rx(90): local z to the outward normal, local y to world z.
    const double angle = k * M_PI / 3, r = a + 0.5 * t;
    add("wall" + std::to_string(k), k, wall, {r * std::cos(angle), r * std::sin(angle), 0.0},
        {90.0, 0.0, 90.0 + 60.0 * k}, wall_fixed);
  }
  add("lid", 6, plate, {0, 0, h + 0.5 * t}, {0, 0, 0}, plate_fixed);
  add("base", 7, plate, {0, 0, -h - 0.5 * t}, {180, 0, 0}, plate_fixed);
  const double reach = std::max((a + t) / kCos30, h + t) + 0.7;
  return {{"format", "sensei-scene"},
          {"version", 1},
          {"name", "hex-prism"},
          {"workspace", {{"min", {-reach, -reach, -reach}}, {"max", {reach, reach, reach}}}},
          {"voxel_size", 0.005},
          {"grid_margin", 0.05},
          {"adjacency_gap", 0.03},
          {"probe", {{"type", "cylinder"}, {"radius", 0.01}, {"length", 0.6}}},
          {"start", {{"position", {a + t + 0.4, 0, h + t + 0.4}}, {"axis", {-1, 0, -1}}}},
          {"objects", list}};
}

}  // namespace sensei::engine::testing
