/// \file
/// \brief `sensei demos repair`: an interrupted recording's steps re-simulated and checked, and a
/// complete file written with a new end record.

#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "record_file.hpp"
#include "recording_checks.hpp"
#include "recording_internal.hpp"
#include "sensei/app/capture/recording.hpp"
#include "sensei/engine/error.hpp"
#include "sensei/engine/input_file.hpp"
#include "sensei/engine/path.hpp"

namespace sensei::app::capture {

using detail::end_record_with_checksum;
using detail::voxel_features;
using engine::InputError;
using nlohmann::json;

RepairResult repair_demonstration(const engine::Scene& scene, const std::string& file,
                                  const std::string& out) {
  RepairResult result;
  if (const pid_t pid = recording_writer(file); pid > 0) {
    throw InputError(file, "",
                     "is still being recorded by process " + std::to_string(pid) +
                         " (it is not interrupted); not repaired");
  }
  result.demo = read_demonstration(file, /*allow_truncated_tail=*/true);
  Demonstration& demo = result.demo;
  if (demo.complete) {
    result.was_complete = true;
    result.recovered_steps = static_cast<int>(demo.steps.size());
    return result;
  }
  if (const std::string p = header_problem(scene, demo); !p.empty())
    throw InputError(file, "line 1", p + "; not repaired");
  if (const std::string p = duration_problem(demo, scene.simulation.time_step); !p.empty())
    throw InputError(file, "line 1: max_seconds", p + "; not repaired");
  if (demo.scene_name == scene.name && demo.scene_hash == scene_hash(scene)) {
    const engine::DemonstrationTask header_task =
        engine::task_from_json(json::parse(demo.task_json), file + ": task", scene);
    if (const std::string p = task_header_problem(demo, header_task); !p.empty())
      throw InputError(file, "line 1: task", p + "; not repaired");
  }
  const ReplayResult replay = replay_demonstration(scene, demo);
  if (replay.first_divergence >= 0) {
    throw InputError(file, "line " + std::to_string(replay.first_divergence + 2) + ": p",
                     "the replay does not reproduce this pose: the recording is corrupt, not "
                     "just interrupted");
  }
  // Keep the header and the complete step records byte for byte.
  std::ifstream in(file, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::size_t keep = 0;
  std::string newline;  // a last record cut exactly before its newline is whole: it gets one
  for (std::size_t line = 0; line < demo.steps.size() + 1; ++line) {
    keep = bytes.find('\n', keep);
    if (keep == std::string::npos && line == demo.steps.size()) {
      keep = bytes.size();
      newline = "\n";
      break;
    }
    if (keep == std::string::npos) {
      throw InputError(file, "line " + std::to_string(line + 1), "record without its newline");
    }
    ++keep;
  }
  result.dropped_bytes = bytes.size() - keep;
  result.recovered_steps = static_cast<int>(demo.steps.size());
  const engine::DemonstrationTask task =
      engine::task_from_json(json::parse(demo.task_json), file + ": task", scene);
  demo.complete = true;
  demo.status = TakeStatus::kInterrupted;
  demo.reached = !demo.steps.empty() && engine::target_reached(scene, task, demo.steps.back().pose);
  demo.sim_features = replay.sim_features;
  demo.voxel_features = replay.voxel_features;
  demo.physics_warnings = replay.physics_warnings;
  demo.file = out;
  Fnv1a kept;
  kept.add(bytes.substr(0, keep) + newline);
  json unsigned_end = {{"status", take_status_name(demo.status)},
                       {"steps", demo.steps.size()},
                       {"reached", demo.reached},
                       {"sim_features", demo.sim_features},
                       {"voxel_features", demo.voxel_features}};
  if (!demo.physics_warnings.empty()) unsigned_end["warnings"] = demo.physics_warnings;
  const json end = end_record_with_checksum(kept, unsigned_end);
  demo.has_checksum = true;
  engine::write_file_atomically(out, bytes.substr(0, keep) + newline + end.dump() + "\n");
  return result;
}

}  // namespace sensei::app::capture
