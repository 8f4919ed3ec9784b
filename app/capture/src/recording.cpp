#include "sensei/app/capture/recording.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <climits>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <nlohmann/json.hpp>

#include "record_file.hpp"
#include "recording_checks.hpp"
#include "recording_internal.hpp"
#include "sensei/app/version.hpp"
#include "sensei/engine/deformation_cost.hpp"
#include "sensei/engine/error.hpp"
#include "sensei/engine/input_file.hpp"
#include "sensei/engine/path.hpp"
#include "sensei/engine/soft_body_simulation.hpp"

namespace sensei::app::capture {
using detail::command_problem;
using detail::end_record_with_checksum;
using detail::voxel_features;

namespace {

using engine::InputError;
using nlohmann::json;

int flags_of(const InputCommand& c) {
  return (c.finish ? 1 : 0) | (c.discard ? 2 : 0) | (c.pause ? 4 : 0) | (c.speed_up ? 8 : 0) |
         (c.speed_down ? 16 : 0) | (c.reset_view ? 32 : 0);
}

json step_json(int step, const InputCommand& c, const engine::Pose& p, bool blocked) {
  json j = {{"s", step},
            {"c",
             {c.velocity.x(), c.velocity.y(), c.velocity.z(), c.angular.x(), c.angular.y(),
              c.angular.z()}},
            {"e", flags_of(c)},
            {"p",
             {p.position.x(), p.position.y(), p.position.z(), p.rotation.w(), p.rotation.x(),
              p.rotation.y(), p.rotation.z()}}};
  if (blocked) j["b"] = 1;
  return j;
}

std::map<std::string, double> by_name(const engine::Scene& scene, const std::vector<double>& f) {
  std::map<std::string, double> out;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) out[scene.objects[i].name] = f[i];
  return out;
}

// Runs the simulation over `commands` from the task's start; calls `after(step, pose)`.
template <class After>
std::vector<double> run(const engine::Scene& scene, const engine::DemonstrationTask& task,
                        const std::vector<InputCommand>& commands, After after,
                        std::vector<std::string>* physics_warnings = nullptr) {
  const auto simulation = task_simulation(scene, task);
  engine::SoftBodySimulation& sim = *simulation;
  engine::SimulatedFeatureTracker tracker(scene.objects.size());
  engine::StepWarnings warnings(scene);
  const double dt = scene.simulation.time_step;
  for (std::size_t k = 0; k < commands.size(); ++k) {
    warnings.add(sim.step(apply_command(sim.probe_pose(), commands[k], dt, scene.probe_kind())));
    tracker.update(sim);
    after(static_cast<int>(k), sim);
  }
  if (physics_warnings != nullptr) *physics_warnings = warnings.lines();
  return tracker.features();
}

}  // namespace

namespace detail {

std::vector<double> voxel_features(const engine::Scene& scene,
                                   const std::vector<RecordedStep>& steps,
                                   const engine::Pose& start) {
  std::vector<engine::Pose> poses = {start};
  for (const auto& s : steps) poses.push_back(s.pose);
  const engine::VoxelModel model(scene);
  return engine::DeformationCost(model, engine::DeformationCost::Culling::kNone)
      .path(poses)
      .features;
}

}  // namespace detail

std::unique_ptr<engine::SoftBodySimulation> task_simulation(const engine::Scene& scene,
                                                            const engine::DemonstrationTask& task) {
  engine::Scene start_here = scene;
  start_here.start = task.start;
  auto sim = std::make_unique<engine::SoftBodySimulation>(start_here);
  sim->set_collision_planes(task.planes);
  return sim;
}

namespace {

// A new recording's header fields: scene, its hash, the task as the file holds it, the device,
// the step, the versions and the date (UTC, now).
Demonstration new_demonstration(const engine::Scene& scene, const engine::DemonstrationTask& task,
                                const std::string& device, const std::string& out) {
  Demonstration demo;
  demo.file = out;
  demo.scene_name = scene.name;
  demo.scene_hash = scene_hash(scene);
  demo.task_json = engine::format_task(task, scene);
  demo.device = device;
  demo.time_step = scene.simulation.time_step;
  demo.software_version = kVersion;
  demo.simulator_version = engine::kSimulatorVersion;
  char date[32];
  const std::time_t now = std::time(nullptr);
  std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  demo.date = date;
  return demo;
}

// The file's first line (docs/formats.md, "Demonstration recording").
json header_record(const Demonstration& demo, const engine::Scene& scene, double max_seconds) {
  return {{"format", "sensei-demo"},
          {"version", Demonstration::kFormatVersion},
          {"scene", demo.scene_name},
          {"scene_hash", demo.scene_hash},
          {"task", json::parse(demo.task_json)},
          {"device", demo.device},
          {"seed", 0},
          {"time_step", demo.time_step},
          {"max_seconds", max_seconds},
          {"simulation", scene.simulation.to_json()},
          {"simulator_version", demo.simulator_version},
          {"software_version", demo.software_version},
          {"date", demo.date}};
}

}  // namespace

Demonstration record_demonstration(const engine::Scene& scene,
                                   const engine::DemonstrationTask& given_task, InputDevice& device,
                                   const std::string& out, bool force, double max_seconds) {
  if (std::filesystem::exists(out) && !force) {
    throw InputError(out, "", "a demonstration already exists here (pass --force to overwrite it)");
  }
  Demonstration demo = new_demonstration(scene, given_task, device.name(), out);
  // Simulate the task exactly as a replay will read it back from the file: reading normalises
  // axes and normals, which can change their last bits, so the task given and the task written
  // may differ in the last digit.
  const engine::DemonstrationTask task =
      engine::task_from_json(json::parse(demo.task_json), out + ": task", scene);
  if (const std::string problem = target_problem(task); !problem.empty())
    throw InputError(given_task.source_file.empty() ? out : given_task.source_file, "target",
                     problem);
  RecordFile file(out, force);
  Fnv1a written;  // every byte before the end record, for its checksum
  auto write_line = [&](const json& j) {
    file.add(j.dump() + "\n");
    written.add(j.dump() + "\n");
  };
  write_line(header_record(demo, scene, max_seconds));
  file.flush();

  const auto simulation = task_simulation(scene, task);
  engine::SoftBodySimulation& sim = *simulation;
  engine::SimulatedFeatureTracker tracker(scene.objects.size());
  engine::StepWarnings warnings(scene);
  const double dt = scene.simulation.time_step;
  auto last_flush = std::chrono::steady_clock::now();
  demo.status = TakeStatus::kFinished;
  device.on_start(sim, max_seconds);
  for (int k = 0; k * dt < max_seconds; ++k) {
    const InputCommand command = device.poll(k * dt, dt);
    if (const std::string problem = command_problem(command); !problem.empty()) {
      file.flush();
      throw InputError(device.name(), "step " + std::to_string(k), problem);
    }
    if (command.discard) {
      demo.status = TakeStatus::kDiscarded;
      break;
    }
    const engine::StepReport report =
        sim.step(apply_command(sim.probe_pose(), command, dt, scene.probe_kind()));
    warnings.add(report);
    tracker.update(sim);
    const std::string event = device.after_step(sim, report);
    demo.steps.push_back({command, sim.probe_pose(), report.blocked, event});
    json record = step_json(k, command, sim.probe_pose(), report.blocked);
    if (!event.empty()) record["t"] = event;
    write_line(record);
    // Flush at least every 100 ms of wall time: a kill loses no more than that. A pause event
    // flushes too (a live device holds the next step back while paused).
    if (command.pause ||
        std::chrono::steady_clock::now() - last_flush >= std::chrono::milliseconds(50)) {
      file.flush();
      last_flush = std::chrono::steady_clock::now();
    }
    if (command.finish || engine::target_reached(scene, task, sim.probe_pose())) break;
  }
  // Every step is on disk before the end features are computed (building the voxel model takes
  // a second): a kill during that time must not cost the last steps (found by the kill test).
  file.flush();
  demo.sim_features = by_name(scene, tracker.features());
  demo.physics_warnings = warnings.lines();
  demo.voxel_features = by_name(scene, voxel_features(scene, demo.steps, task.start));
  demo.reached = !demo.steps.empty() && engine::target_reached(scene, task, demo.steps.back().pose);
  demo.max_seconds = max_seconds;
  if (demo.status == TakeStatus::kFinished) {
    const TakeVerdict verdict = device.review(demo);
    if (verdict == TakeVerdict::kRedo) demo.status = TakeStatus::kDiscarded;
    demo.confirmed_short = verdict == TakeVerdict::kKeepConfirmed && !demo.reached;
  }
  json end = {{"status", take_status_name(demo.status)},
              {"steps", demo.steps.size()},
              {"reached", demo.reached},
              {"sim_features", demo.sim_features},
              {"voxel_features", demo.voxel_features}};
  if (demo.confirmed_short) end["confirmed_short"] = true;
  if (!demo.physics_warnings.empty()) end["warnings"] = demo.physics_warnings;
  file.add(end_record_with_checksum(written, end).dump() + "\n");
  file.finish();
  demo.complete = true;
  return demo;
}

ReplayResult replay_demonstration(const engine::Scene& scene, const Demonstration& demo,
                                  const StepObserver& observer) {
  if (demo.scene_name != scene.name || demo.scene_hash != scene_hash(scene)) {
    throw InputError(demo.file, "scene_hash",
                     "recorded in scene \"" + demo.scene_name + "\" (" + demo.scene_hash +
                         "), not in this one \"" + scene.name + "\" (" + scene_hash(scene) + ")");
  }
  if (demo.simulator_version != engine::kSimulatorVersion) {
    throw InputError(demo.file, "simulator_version",
                     "recorded with simulator version " + std::to_string(demo.simulator_version) +
                         ", and this build simulates version " +
                         std::to_string(engine::kSimulatorVersion) +
                         ", which would not reproduce it bit for bit: replay it with a build of "
                         "that version, or record it again");
  }
  const engine::DemonstrationTask task =
      engine::task_from_json(json::parse(demo.task_json), demo.file + ": task", scene);
  std::vector<InputCommand> commands;
  for (const auto& s : demo.steps) commands.push_back(s.command);
  ReplayResult result;
  std::vector<RecordedStep> replayed;
  const std::vector<double> sim = run(
      scene, task, commands,
      [&](int k, const auto& simulation) {
        const engine::Pose pose = simulation.probe_pose();
        if (observer) observer(simulation);
        replayed.push_back({commands[k], pose, false, ""});
        if (result.first_divergence < 0 && !same_pose_bits(pose, demo.steps[k].pose))
          result.first_divergence = k;
      },
      &result.physics_warnings);
  result.steps = static_cast<int>(replayed.size());
  result.sim_features = by_name(scene, sim);
  result.voxel_features = by_name(scene, voxel_features(scene, replayed, task.start));
  result.reached = !replayed.empty() && engine::target_reached(scene, task, replayed.back().pose);
  if (demo.complete) {
    result.features_match =
        result.sim_features == demo.sim_features && result.voxel_features == demo.voxel_features;
  }
  std::vector<std::string>& problems = result.problems;
  if (!demo.complete) {
    problems.push_back("no end record: the recording is incomplete (run `sensei demos repair`)");
  } else {
    if (demo.end_steps != static_cast<int>(demo.steps.size())) {
      problems.push_back("the end record says " + std::to_string(demo.end_steps) +
                         " steps, the file holds " + std::to_string(demo.steps.size()));
    }
    if (demo.reached != result.reached) {
      problems.push_back(std::string("the end record says the target was ") +
                         (demo.reached ? "" : "not ") + "reached, the replay says it was" +
                         (result.reached ? "" : " not"));
    }
    if (!result.features_match) problems.push_back("the end record's features differ");
    if (result.physics_warnings != demo.physics_warnings)
      problems.push_back("the end record's simulation warnings differ from the replay's");
    if (demo.has_checksum && !demo.checksum_matches) {
      problems.push_back(
          "the end record's checksum does not match the file: it was edited "
          "after it was recorded");
    }
    if (const std::string p = status_problem(demo, result.reached, scene.simulation.time_step);
        !p.empty())
      problems.push_back(p);
  }
  if (demo.time_step != scene.simulation.time_step) {
    problems.push_back("the header's time_step " + std::to_string(demo.time_step) +
                       " s is not the scene's " + std::to_string(scene.simulation.time_step) +
                       " s");
  }
  if (const std::string p = header_problem(scene, demo); !p.empty()) problems.push_back(p);
  if (const std::string p = task_header_problem(demo, task); !p.empty()) problems.push_back(p);
  if (const std::string p = duration_problem(demo, scene.simulation.time_step); !p.empty())
    problems.push_back(p);
  return result;
}

}  // namespace sensei::app::capture
