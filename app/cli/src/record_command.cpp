#include "commands.hpp"

#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "flag_checks.hpp"
#include "sensei/app/assets.hpp"
#include "sensei/app/capture/input_device.hpp"
#include "sensei/app/capture/recording.hpp"
#include "sensei/app/live/live_devices.hpp"
#include "sensei/app/render_options.hpp"
#include "sensei/engine/error.hpp"
#include "sensei/engine/scene_loader.hpp"
#include "sensei/engine/task.hpp"

namespace sensei::app::cli {
using capture::Demonstration;
using capture::open_input_device;
using capture::record_demonstration;
using live::is_live_device;
using live::LiveOptions;
using live::open_live_device;
using live::read_input_config;

namespace {

struct RecordOptions {
  std::string scene, task, input, out;
  bool force = false, as_json = false;
  std::string input_config, camera, size = "960x720";  // live devices only
  std::string controls = "probe";
};

// "script:NAME" may name a bundled input script.
std::string resolve_device(const std::string& spec) {
  if (spec.rfind("script:", 0) != 0) {
    throw engine::InputError(
        "--input", "",
        "unknown input device \"" + spec +
            "\" (expected script:FILE or a live device: " + live::live_device_names() + ")");
  }
  return "script:" + resolve_asset(spec.substr(7), "inputs", ".json", "--input");
}

nlohmann::json summary(const Demonstration& demo) {
  return {{"file", demo.file},
          {"scene", demo.scene_name},
          {"device", demo.device},
          {"steps", demo.steps.size()},
          {"seconds", demo.steps.size() * demo.time_step},
          {"status", capture::take_status_name(demo.status)},
          {"sim_features", demo.sim_features},
          {"voxel_features", demo.voxel_features},
          {"warnings", demo.physics_warnings}};
}

int run_record(const RecordOptions& options) {
  const engine::Scene scene =
      engine::load_scene(resolve_asset(options.scene, "scenes", ".json", "SCENE"));
  const engine::DemonstrationTask task =
      engine::read_task(resolve_asset(options.task, "tasks", ".json", "--task"), scene);
  Demonstration demo;
  if (is_live_device(options.input)) {
    LiveOptions live;
    live::ControlFrame frame = live::ControlFrame::kProbe;
    live::parse_control_frame(options.controls, frame);  // checked by the flag
    live.config = options.input_config.empty() ? live::InputConfig::defaults(frame)
                                               : read_input_config(options.input_config, frame);
    live.camera = options.camera;
    live.size = parse_frame_size(options.size, "--size");
    auto device = open_live_device(options.input, scene, task, live);
    // Discard (and redo) records the take again into the same file.
    for (int take = 1;; ++take) {
      demo = record_demonstration(scene, task, *device, options.out, options.force || take > 1);
      if (demo.status != capture::TakeStatus::kDiscarded || !device->redo_requested()) break;
      std::cerr << "take " << take << " discarded; recording again into " << options.out << "\n";
    }
    if (demo.status == capture::TakeStatus::kFinished && !demo.reached) {
      std::cerr << "note: the take stopped short of the target"
                << (demo.confirmed_short ? " (confirmed as an answer)"
                                         : "; active learning would not take it as an answer")
                << "\n";
    }
  } else {
    if (!options.input_config.empty()) {
      throw engine::InputError(
          "--input-config", "",
          "only the live devices (" + live::live_device_names(", ") + ") read an input config");
    }
    auto device = open_input_device(resolve_device(options.input));
    demo = record_demonstration(scene, task, *device, options.out, options.force);
  }
  for (const std::string& w : demo.physics_warnings) std::cerr << "warning: " << w << "\n";
  if (options.as_json) {
    std::cout << summary(demo).dump(2) << "\n";
  } else {
    std::cout << "recorded " << demo.file << ": task " << task.name << ", " << demo.steps.size()
              << " steps (" << demo.steps.size() * demo.time_step << " s), "
              << capture::take_status_name(demo.status) << "\n";
  }
  return kExitOk;
}

}  // namespace

void add_record_command(CLI::App& parent, int& exit_code) {
  auto record_options = std::make_shared<RecordOptions>();
  CLI::App* record =
      parent.add_subcommand("record", "Record a demonstration of a task with an input device");
  record->add_option("SCENE", record_options->scene, "Scene file, or the name of a bundled scene")
      ->required();
  record->add_option("--task", record_options->task, "Task file, or the name of a bundled task")
      ->required();
  record
      ->add_option("--input", record_options->input,
                   "Input device: script:FILE (or script:NAME of a bundled script), or a live "
                   "device in a window: " +
                       live::live_device_names(", "))
      ->required();
  record->add_option("--input-config", record_options->input_config,
                     "Gains and mappings of the live devices (sensei-input-config JSON)");
  record
      ->add_option("--controls", record_options->controls,
                   "Live devices move the probe in its own frame (probe: advance along the shaft, "
                   "slide, pivot about the tip) or along the world's axes (world)")
      ->capture_default_str()
      ->check(CLI::IsMember({"probe", "world"}));
  record->add_option("--camera", record_options->camera,
                     "Live window camera: preset or ex,ey,ez:tx,ty,tz");
  record->add_option("--size", record_options->size, "Live window size WxH (default 960x720)")
      ->check(frame_size());
  record->add_option("--out", record_options->out, "Demonstration file to write")->required();
  record->add_flag("--force", record_options->force, "Overwrite an existing demonstration");
  record->add_flag("--json", record_options->as_json, "Print a JSON summary");
  record->callback([record_options, &exit_code] { exit_code = run_record(*record_options); });
}

}  // namespace sensei::app::cli
