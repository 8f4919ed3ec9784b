#include "commands.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli.hpp"
#include "flag_checks.hpp"
#include "sensei/app/assets.hpp"
#include "sensei/app/live/live_view.hpp"
#include "sensei/app/render_options.hpp"
#include "sensei/app/version.hpp"
#include "sensei/engine/feature_extractor.hpp"
#include "sensei/engine/path.hpp"
#include "sensei/engine/scene_loader.hpp"
#include "sensei/engine/scene_view.hpp"
#include "sensei/engine/soft_body_simulation.hpp"
#include "sensei/engine/video_recorder.hpp"

namespace sensei::app::cli {
namespace {

struct SimulateOptions {
  std::string scene;
  std::string path;
  bool as_json = false;
  std::string video;
  std::string camera;
  std::string size = "640x480";
};

// Renders a video of the run, one frame every `every` steps: by default the action view (the
// camera following the tip towards the path's last tip, cut away through the probe's axis,
// surfaces coloured by displacement, the tip's trail) with the overview inset; with --camera,
// that camera with the action view inset. The HUD has time and per-object deformation bars.
class RunVideo {
 public:
  RunVideo(const engine::Scene& scene, const SimulateOptions& options,
           const std::vector<engine::Pose>& poses)
      : scene_(scene),
        size_(parse_frame_size(options.size, "--size")),
        camera_(engine::make_camera(
            scene, options.camera.empty() ? engine::default_camera(scene) : options.camera)),
        layout_(options.camera.empty() ? live::FrameLayout::kActionWithOverviewInset
                                       : live::FrameLayout::kOverviewWithActionInset),
        every_(
            std::max(1, static_cast<int>(std::lround(1.0 / (30.0 * scene.simulation.time_step))))),
        recorder_(options.video, 1.0 / (every_ * scene.simulation.time_step), size_) {
    print_video_note(recorder_);
    // A path has no task: the view heads for where the path ends.
    focus_.name = "path";
    focus_.scene = scene.name;
    focus_.start = poses.front();
    focus_.target = engine::probe_tip(scene, poses.back());
  }

  const char* codec() const { return engine::codec_name(recorder_.codec()); }

  void on_step(const engine::SoftBodySimulation& sim) {
    if (sim.steps() % every_ != 0) return;
    if (!renderer_)
      renderer_ = std::make_unique<live::TaskFrameRenderer>(scene_, focus_, sim, size_);
    char time_line[64];
    std::snprintf(time_line, sizeof time_line, "t = %.2f s  (step %d)", sim.time(), sim.steps());
    recorder_.write(renderer_->render(
        live::SimSnapshot::of(sim), camera_,
        {scene_.name, time_line, "bars: deformation volume per object"}, layout_));
  }

  int finish() { return recorder_.finish(); }

 private:
  const engine::Scene& scene_;
  cv::Size size_;
  engine::Camera camera_;
  live::FrameLayout layout_;
  int every_;
  engine::VideoRecorder recorder_;
  engine::DemonstrationTask focus_;
  std::unique_ptr<live::TaskFrameRenderer> renderer_;
};

int run_simulate(const SimulateOptions& options) {
  const std::string scene_file = resolve_asset(options.scene, "scenes", ".json", "SCENE");
  const std::string path_file = resolve_asset(options.path, "paths", ".csv", "--path");
  const engine::Scene scene = engine::load_scene(scene_file);
  const engine::ProbePath path = engine::read_path(path_file);
  engine::check_path_fits_scene(path, path_file, scene);

  const engine::VoxelModel model(scene);
  const engine::PathFeatures voxel = engine::VoxelFeatureExtractor(model).extract(path.poses);
  std::unique_ptr<RunVideo> video;
  if (!options.video.empty()) video = std::make_unique<RunVideo>(scene, options, path.poses);
  const auto start = std::chrono::steady_clock::now();
  auto last_progress = start;
  const engine::SimulatedPath sim = engine::simulate_path(
      scene, path.poses, [&](const engine::SoftBodySimulation& s, const engine::Pose&) {
        if (video) video->on_step(s);
        // A long path says it is still running, every 5 s.
        const auto now = std::chrono::steady_clock::now();
        if (now - last_progress < std::chrono::seconds(5)) return;
        last_progress = now;
        std::cerr << "sensei simulate: " << s.steps() << " steps (" << s.time()
                  << " s of simulated time), still running\n"
                  << std::flush;
      });
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const int frames = video ? video->finish() : 0;

  std::vector<std::string> warnings = voxel.warnings;
  warnings.insert(warnings.end(), sim.warnings.begin(), sim.warnings.end());
  char hash[32];
  std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(sim.state_hash));

  if (options.as_json) {
    nlohmann::json sim_features = nlohmann::json::object(), sim_held = nlohmann::json::object(),
                   voxel_features = nlohmann::json::object();
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
      sim_features[scene.objects[i].name] = sim.features[i];
      sim_held[scene.objects[i].name] = sim.held_features[i];
      voxel_features[scene.objects[i].name] = voxel.features[i];
    }
    const nlohmann::json out = {
        {"scene", scene.name},
        {"path", path_file},
        {"sim_features", sim_features},
        {"sim_features_held", sim_held},
        {"voxel_features", voxel_features},
        {"warnings", warnings},
        {"axis_depth", sim.max_axis_depth},
        {"axis_depth_object", sim.deepest_object >= 0
                                  ? nlohmann::json(scene.objects[sim.deepest_object].name)
                                  : nlohmann::json(nullptr)},
        {"steps", sim.steps},
        {"refused_steps", sim.refused_steps},
        {"fastest_node", sim.fastest_node},
        {"simulated_seconds", sim.simulated_seconds},
        {"wall_seconds", wall},
        {"state_hash", hash},
        {"settings", scene.simulation.to_json()},
        {"software_version", kVersion},
        {"simulator_version", engine::kSimulatorVersion},
        {"video", options.video.empty() ? nlohmann::json(nullptr) : nlohmann::json(options.video)},
        {"video_frames", frames},
        {"video_codec", video ? nlohmann::json(video->codec()) : nlohmann::json(nullptr)},
        {"units",
         {{"sim_features", "m^3"},
          {"sim_features_held", "m^3"},
          {"voxel_features", "m^3"},
          {"axis_depth", "m"},
          {"fastest_node", "m/s"}}}};
    std::cout << out.dump(2) << "\n";
  } else {
    std::ostringstream o;
    o << "simulated " << path_file << " on " << scene.name << ": " << sim.steps << " steps, "
      << sim.simulated_seconds << " s simulated in " << wall << " s\n";
    o << "settings: " << scene.simulation.to_json().dump() << "\n\n";
    char line[256];
    std::snprintf(line, sizeof line, "%-12s %16s %16s %16s\n", "object", "sim feature m^3",
                  "of it held m^3", "voxel m^3");
    o << line;
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
      std::snprintf(line, sizeof line, "%-12s %16.6e %16.6e %16.6e\n",
                    scene.objects[i].name.c_str(), sim.features[i], sim.held_features[i],
                    voxel.features[i]);
      o << line;
    }
    o << "\naxis depth (deepest point of the probe axis inside material): " << sim.max_axis_depth
      << " m\nfastest node: " << sim.fastest_node << " m/s\nrefused steps (the material did not "
      << "make way; the probe was held): " << sim.refused_steps << "\nstate hash " << hash << "\n";
    if (video) {
      o << "video " << options.video << ": " << frames << " frames, " << video->codec() << "\n";
    }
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
  simulate->add_option("--video", options->video, "Also render the run to this MP4 (30 frames/s)");
  simulate->add_option("--camera", options->camera,
                       "Camera preset or ex,ey,ez:tx,ty,tz for --video");
  simulate->add_option("--size", options->size, "Video frame size WxH (default 640x480)")
      ->check(frame_size());
  simulate->callback([options, &exit_code] { exit_code = run_simulate(*options); });
}

}  // namespace sensei::app::cli
