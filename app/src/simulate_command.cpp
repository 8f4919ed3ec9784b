#include "simulate_command.hpp"

#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "assets.hpp"
#include "cli.hpp"
#include "sensei/app/version.hpp"
#include "sensei/engine/feature_extractor.hpp"
#include "sensei/engine/path.hpp"
#include "sensei/engine/scene_loader.hpp"
#include "sensei/engine/soft_body_simulation.hpp"

namespace sensei::app {
namespace {

struct SimulateOptions {
  std::string scene;
  std::string path;
  bool as_json = false;
};

int run_simulate(const SimulateOptions& options) {
  const std::string scene_file = resolve_asset(options.scene, "scenes", ".json", "SCENE");
  const std::string path_file = resolve_asset(options.path, "paths", ".csv", "--path");
  const engine::Scene scene = engine::load_scene(scene_file);
  const engine::ProbePath path = engine::read_path(path_file);
  engine::check_path_fits_scene(path, path_file, scene);

  const engine::VoxelModel model(scene);
  const engine::PathFeatures voxel = engine::VoxelFeatureExtractor(model).extract(path.poses);
  const auto start = std::chrono::steady_clock::now();
  const engine::SimulatedPath sim = engine::simulate_path(scene, path.poses);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  std::vector<std::string> warnings = voxel.warnings;
  warnings.insert(warnings.end(), sim.warnings.begin(), sim.warnings.end());
  char hash[32];
  std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(sim.state_hash));

  if (options.as_json) {
    nlohmann::json sim_features = nlohmann::json::object(),
                   voxel_features = nlohmann::json::object();
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
      sim_features[scene.objects[i].name] = sim.features[i];
      voxel_features[scene.objects[i].name] = voxel.features[i];
    }
    const nlohmann::json out = {
        {"scene", scene.name},
        {"path", path_file},
        {"sim_features", sim_features},
        {"voxel_features", voxel_features},
        {"warnings", warnings},
        {"axis_depth", sim.max_axis_depth},
        {"axis_depth_object", sim.deepest_object >= 0
                                  ? nlohmann::json(scene.objects[sim.deepest_object].name)
                                  : nlohmann::json(nullptr)},
        {"steps", sim.steps},
        {"simulated_seconds", sim.simulated_seconds},
        {"wall_seconds", wall},
        {"state_hash", hash},
        {"settings", scene.simulation.to_json()},
        {"software_version", kVersion},
        {"units", {{"sim_features", "m^3"}, {"voxel_features", "m^3"}, {"axis_depth", "m"}}}};
    std::cout << out.dump(2) << "\n";
  } else {
    std::ostringstream o;
    o << "simulated " << path_file << " on " << scene.name << ": " << sim.steps << " steps, "
      << sim.simulated_seconds << " s simulated in " << wall << " s\n";
    o << "settings: " << scene.simulation.to_json().dump() << "\n\n";
    char line[256];
    std::snprintf(line, sizeof line, "%-12s %16s %16s\n", "object", "sim feature m^3", "voxel m^3");
    o << line;
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
      std::snprintf(line, sizeof line, "%-12s %16.6e %16.6e\n", scene.objects[i].name.c_str(),
                    sim.features[i], voxel.features[i]);
      o << line;
    }
    o << "\naxis depth (deepest point of the probe axis inside material): " << sim.max_axis_depth
      << " m\nstate hash " << hash << "\n";
    for (const auto& w : warnings) o << "WARNING: " << w << "\n";
    std::cout << o.str();
  }
  return kExitOk;
}

}  // namespace

void add_simulate_command(CLI::App& parent, int& exit_code) {
  auto options = std::make_shared<SimulateOptions>();
  CLI::App* simulate = parent.add_subcommand(
      "simulate",
      "Execute a probe path in the soft-body simulation; features from both extractors");
  simulate->add_option("SCENE", options->scene, "Scene file, or the name of a bundled scene")
      ->required();
  simulate->add_option("--path", options->path, "Path CSV, or the name of a bundled path")
      ->required();
  simulate->add_flag("--json", options->as_json, "Print JSON instead of a table");
  simulate->callback([options, &exit_code] { exit_code = run_simulate(*options); });
}

}  // namespace sensei::app
