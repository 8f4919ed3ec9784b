// sensei_organ_scene: writes a generated organ scene (learning/organ_scene.hpp) as a sensei-scene
// file and one OBJ mesh per organ. The bundled organ scenes were made with it (see
// docs/results.md, "Organ scenes").

#include <CLI/CLI.hpp>
#include <filesystem>
#include <iostream>
#include <stdexcept>

#include "sensei/app/exit_code.hpp"
#include "sensei/engine/path.hpp"
#include "sensei/learning/organ_scene.hpp"

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  using sensei::learning::OrganLayout;
  sensei::learning::OrganSceneSettings settings;
  std::string assets = "assets", layout = "ring";
  CLI::App app("Write a generated organ scene: ASSETS/scenes/NAME.json, ASSETS/meshes/NAME-*.obj");
  app.add_option("--assets", assets, "Assets folder (holds scenes/ and meshes/)")
      ->capture_default_str();
  app.add_option("--name", settings.name, "Scene name")->capture_default_str();
  app.add_option("--seed", settings.seed, "Seed of every random choice")->capture_default_str();
  app.add_option("--organs", settings.organs, "Number of organs (3..12)")->capture_default_str();
  app.add_option("--layout", layout, "ring or arc")
      ->check(CLI::IsMember({"ring", "arc"}))
      ->capture_default_str();
  app.add_option("--size-min", settings.size_min, "Least organ diameter (m)")
      ->capture_default_str();
  app.add_option("--size-max", settings.size_max, "Largest organ diameter (m)")
      ->capture_default_str();
  app.add_option("--subdivisions", settings.subdivisions, "Icosphere subdivisions per mesh")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  settings.layout = layout == "arc" ? OrganLayout::kArc : OrganLayout::kRing;
  try {
    const auto scene = sensei::learning::generate_organ_scene(settings);
    const fs::path scenes = fs::path(assets) / "scenes", meshes = fs::path(assets) / "meshes";
    if (!fs::is_directory(assets)) {
      throw std::invalid_argument("--assets: \"" + assets + "\" is not a folder");
    }
    fs::create_directories(scenes);
    fs::create_directories(meshes);
    for (const auto& organ : scene.organs) {
      const fs::path file = meshes / sensei::learning::organ_mesh_file(scene, organ);
      sensei::engine::write_file_atomically(file.string(), sensei::learning::organ_obj(organ));
    }
    const fs::path file = scenes / (settings.name + ".json");
    sensei::engine::write_file_atomically(
        file.string(), sensei::learning::organ_scene_json(scene, "../meshes").dump(2) + "\n");
    std::cout << "wrote " << file.string() << " and " << scene.organs.size() << " meshes in "
              << meshes.string() << " (" << scene.contacts.size() << " contacts)\n";
  } catch (const std::invalid_argument& e) {
    std::cerr << "sensei_organ_scene: " << e.what() << "\n";
    return sensei::app::kExitBadInput;
  }
  return sensei::app::kExitOk;
}
