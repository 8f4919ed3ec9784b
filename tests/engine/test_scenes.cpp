#include "test_scenes.hpp"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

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
  // A wall in its own frame: x radial (outward), y along the wall; each end stops gap / 2 short
  // of the mitre plane y = x tan 30 degrees between it and its neighbour.
  const double cut = 0.5 * gap / kCos30;
  auto half_length = [&](double radius) { return radius * kTan30 - cut; };
  const double inner = apothem, outer = apothem + thickness;
  const nlohmann::json wall_polygon = {{inner, -half_length(inner)},
                                       {outer, -half_length(outer)},
                                       {outer, half_length(outer)},
                                       {inner, half_length(inner)}};
  nlohmann::json plate_polygon = nlohmann::json::array();
  for (int k = 0; k < 6; ++k) {
    const double angle = M_PI / 6 + k * M_PI / 3, radius = outer / kCos30;
    plate_polygon.push_back({radius * std::cos(angle), radius * std::sin(angle)});
  }
  nlohmann::json list = nlohmann::json::array();
  // The simulator pins a patch of each object's inner skin (no gravity: the rest is free).
  const double a = 0.5 * half_length(inner), b = 0.5 * half_height, c = 0.5 * apothem;
  const nlohmann::json wall_fixed = {{{"min", {inner, -a, -b}}, {"max", {inner + 0.02, a, b}}}};
  const double t = 0.5 * thickness;
  const nlohmann::json lid_fixed = {{{"min", {-c, -c, -t}}, {"max", {c, c, -t + 0.02}}}};
  const nlohmann::json base_fixed = {{{"min", {-c, -c, t - 0.02}}, {"max", {c, c, t}}}};
  auto add = [&](const std::string& name, std::size_t i, const nlohmann::json& shape, double z,
                 double yaw_deg) {
    list.push_back({{"name", name},
                    {"class", objects.at(i).first},
                    {"shape", shape},
                    {"fixed", i < 6 ? wall_fixed : (i == 6 ? lid_fixed : base_fixed)},
                    {"pose", {{"position", {0, 0, z}}, {"rpy_deg", {0, 0, yaw_deg}}}},
                    {"sensitivity", objects.at(i).second}});
  };
  for (int k = 0; k < 6; ++k) {
    add("wall" + std::to_string(k), k,
        {{"type", "extruded_polygon"}, {"vertices", wall_polygon}, {"height", 2 * half_height}},
        0.0, 60.0 * k);
  }
  const nlohmann::json plate = {
      {"type", "extruded_polygon"}, {"vertices", plate_polygon}, {"height", thickness}};
  const double plate_z = half_height + gap + 0.5 * thickness;
  add("lid", 6, plate, plate_z, 0.0);
  add("base", 7, plate, -plate_z, 0.0);
  const double reach = std::max(outer / kCos30, plate_z + thickness) + 0.7;
  return {{"format", "sensei-scene"},
          {"version", 1},
          {"name", "hex-prism"},
          {"workspace", {{"min", {-reach, -reach, -reach}}, {"max", {reach, reach, reach}}}},
          {"voxel_size", 0.005},
          {"grid_margin", 0.05},
          {"adjacency_gap", 0.03},
          {"probe", {{"type", "cylinder"}, {"radius", 0.01}, {"length", 0.6}}},
          {"start", {{"position", {outer + 0.4, 0, plate_z + 0.4}}, {"axis", {-1, 0, -1}}}},
          {"objects", list}};
}

}  // namespace sensei::engine::testing
