#include "test_scenes.hpp"

#include <unistd.h>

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

Scene load_scene_json(const nlohmann::json& scene, const std::string& name) {
  return load_scene(write_temp_file(name, scene.dump(2)));
}

std::string bundled(const std::string& relative) {
  return std::string(SENSEI_ASSETS_DIR) + "/" + relative;
}

}  // namespace sensei::engine::testing
