#include "commands.hpp"

#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli.hpp"
#include "flag_checks.hpp"
#include "sensei/app/assets.hpp"
#include "sensei/app/capture/recording.hpp"
#include "sensei/app/live/live_view.hpp"
#include "sensei/app/render_options.hpp"
#include "sensei/engine/scene_loader.hpp"

namespace sensei::app::cli {
using capture::Demonstration;
using capture::read_demonstration;
using capture::replay_demonstration;
using capture::ReplayResult;
using live::replay_to_video;
using live::ReplayViewOptions;
using live::view_replay;

namespace {

// Every problem the replay found, in one line.
std::string joined(const std::vector<std::string>& problems) {
  std::string out;
  for (const auto& p : problems) out += (out.empty() ? "" : "; ") + p;
  return out;
}

struct ReplayOptions {
  std::string demo, scene;
  bool check = false, as_json = false, view = false;
  std::string video, camera, size;
};

int run_replay(const ReplayOptions& options) {
  const Demonstration demo = read_demonstration(options.demo);
  const std::string scene_file = resolve_asset(
      options.scene.empty() ? demo.scene_name : options.scene, "scenes", ".json", "--scene");
  const engine::Scene scene = engine::load_scene(scene_file);
  ReplayViewOptions view;
  view.camera = options.camera;
  if (!options.size.empty()) view.size = parse_frame_size(options.size, "--size");
  if (options.view) {
    const int step = view_replay(scene, demo, view);
    std::cout << "viewed " << demo.file << ": closed at step " << step << " of "
              << demo.steps.size() << "\n";
    if (!options.check && options.video.empty()) return kExitOk;
  }
  int frames = 0;
  const ReplayResult r = options.video.empty()
                             ? replay_demonstration(scene, demo)
                             : replay_to_video(scene, demo, options.video, view, &frames);
  const bool ok = r.first_divergence < 0 && r.features_match && r.problems.empty() &&
                  static_cast<std::size_t>(r.steps) == demo.steps.size();
  if (options.as_json) {
    std::cout << nlohmann::json({{"demo", demo.file},
                                 {"steps", r.steps},
                                 {"first_divergence", r.first_divergence},
                                 {"features_match", r.features_match},
                                 {"identical", ok},
                                 {"problems", r.problems},
                                 {"video", options.video.empty() ? nlohmann::json(nullptr)
                                                                 : nlohmann::json(options.video)},
                                 {"video_frames", frames},
                                 {"sim_features", r.sim_features},
                                 {"voxel_features", r.voxel_features}})
                     .dump(2)
              << "\n";
  } else {
    std::cout << "replayed " << demo.file << ": " << r.steps << " steps; "
              << (ok ? "identical to the recording, bit for bit"
                  : r.first_divergence >= 0
                      ? "first diverges at step " + std::to_string(r.first_divergence)
                  : r.problems.empty() ? std::string("poses match, final features differ")
                                       : "poses match; " + joined(r.problems))
              << "\n";
    if (!options.video.empty())
      std::cout << "video " << options.video << ": " << frames << " frames\n";
  }
  if (options.check && !ok) {
    std::cerr << "sensei: error: " << demo.file << ": "
              << (r.first_divergence >= 0
                      ? "replay diverges at step " + std::to_string(r.first_divergence)
                  : r.problems.empty() ? std::string("replay diverges in its features")
                                       : joined(r.problems))
              << "\n";
    return kExitInvalidResult;
  }
  return kExitOk;
}

}  // namespace

void add_replay_command(CLI::App& parent, int& exit_code) {
  auto replay_options = std::make_shared<ReplayOptions>();
  CLI::App* replay =
      parent.add_subcommand("replay", "Re-run a demonstration headless from its raw commands");
  replay->add_option("DEMO", replay_options->demo, "Demonstration file")->required();
  replay->add_option("--scene", replay_options->scene, "Scene (default: the one it names)");
  replay->add_flag("--check", replay_options->check,
                   "Exit 4 unless every pose and the features match the recording bit for bit");
  replay->add_flag("--json", replay_options->as_json, "Print JSON");
  replay->add_flag("--view", replay_options->view,
                   "Play it in the live window: pause, single frame, scrub, speed");
  replay->add_option("--video", replay_options->video,
                     "Also render the replay to this MP4 (30 frames per simulated second)");
  replay->add_option("--camera", replay_options->camera,
                     "Camera preset or ex,ey,ez:tx,ty,tz for --view and --video");
  replay
      ->add_option("--size", replay_options->size,
                   "Frame size WxH for --view and --video (default 960x720)")
      ->check(frame_size());
  replay->callback([replay_options, &exit_code] { exit_code = run_replay(*replay_options); });
}

}  // namespace sensei::app::cli
