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
using detail::end_record_with_checksum;
using detail::voxel_features;

namespace {

// Physical bounds on a command: beyond them the probe would cross the workspace in a step and the
// simulation would take minutes per step (found by hand: 1e5 m/s took 51 s a step).
constexpr double kMaxPoseCoordinate = 1000.0;  // m

std::string command_problem(const InputCommand& c) {
  if (!c.velocity.allFinite() || !c.angular.allFinite()) return "expected finite velocities";
  if (c.velocity.norm() > kMaxProbeSpeed) {
    return "probe speed " + std::to_string(c.velocity.norm()) + " m/s is above the limit of " +
           std::to_string(kMaxProbeSpeed) + " m/s";
  }
  if (c.angular.norm() > kMaxProbeAngularSpeed) {
    return "angular speed " + std::to_string(c.angular.norm()) + " rad/s is above the limit of " +
           std::to_string(kMaxProbeAngularSpeed) + " rad/s";
  }
  return "";
}

using engine::InputError;
using nlohmann::json;

int flags_of(const InputCommand& c) {
  return (c.finish ? 1 : 0) | (c.discard ? 2 : 0) | (c.pause ? 4 : 0) | (c.speed_up ? 8 : 0) |
         (c.speed_down ? 16 : 0) | (c.reset_view ? 32 : 0);
}

// An integer field of a record, read without the undefined float-to-int conversion that
// json::get<int>() performs on a number like 1e300: anything but an integer in int's range is
// an InputError naming the field.
int integer_field(const json& record, const char* key, const std::string& file,
                  const std::string& where) {
  const json& value = record.at(key);
  const bool in_range =
      (value.is_number_unsigned() &&
       value.get<std::uint64_t>() <= static_cast<std::uint64_t>(INT_MAX)) ||
      (value.is_number_integer() && !value.is_number_unsigned() &&
       value.get<std::int64_t>() >= INT_MIN && value.get<std::int64_t>() <= INT_MAX);
  if (!in_range) {
    throw InputError(file, where + ": " + key, "expected an integer, got " + value.dump());
  }
  return value.get<int>();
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

// The end record with its checksum: FNV-1a over every byte before the end record, then over the
// end record as written without the checksum. An edit anywhere in the file changes it.
json end_record_with_checksum(Fnv1a preceding, const json& end) {
  preceding.add(json{{"end", end}}.dump());
  json with = end;
  with["checksum"] = preceding.hex();
  return {{"end", with}};
}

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

const char* take_status_name(TakeStatus status) {
  switch (status) {
    case TakeStatus::kFinished:
      return "finished";
    case TakeStatus::kDiscarded:
      return "discarded";
    case TakeStatus::kInterrupted:
      return "interrupted";
    case TakeStatus::kNone:
      break;
  }
  return "";
}

std::optional<TakeStatus> parse_take_status(const std::string& name) {
  for (const TakeStatus s :
       {TakeStatus::kFinished, TakeStatus::kDiscarded, TakeStatus::kInterrupted})
    if (name == take_status_name(s)) return s;
  return std::nullopt;
}

const std::map<std::string, double>& recorded_features(const Demonstration& demo,
                                                       const std::string& extractor) {
  if (extractor == "voxel") return demo.voxel_features;
  if (extractor == "sim") return demo.sim_features;
  throw InputError(demo.file, "end", "a recording holds no \"" + extractor + "\" features");
}

bool same_pose_bits(const engine::Pose& a, const engine::Pose& b) {
  const double x[7] = {a.position.x(), a.position.y(), a.position.z(), a.rotation.w(),
                       a.rotation.x(), a.rotation.y(), a.rotation.z()};
  const double y[7] = {b.position.x(), b.position.y(), b.position.z(), b.rotation.w(),
                       b.rotation.x(), b.rotation.y(), b.rotation.z()};
  return std::memcmp(x, y, sizeof x) == 0;
}

std::string scene_hash(const engine::Scene& scene) {
  std::ifstream in(scene.source_file, std::ios::binary);
  Fnv1a hash;
  hash.add(std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>()));
  return hash.hex();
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

namespace {

// A step record's command and pose (`where`: "line N"); throws InputError for a malformed one, a
// command beyond the physical bounds or a pose that is not finite or far away, and
// json::exception for a value of the wrong type.
RecordedStep parse_step_record(const json& j, const std::string& file, const std::string& where) {
  const auto& c = j.at("c");
  const auto& p = j.at("p");
  if (c.size() != 6 || p.size() != 7)
    throw InputError(file, where, "expected 6 command and 7 pose numbers");
  RecordedStep step;
  step.command.velocity = {c[0].get<double>(), c[1].get<double>(), c[2].get<double>()};
  step.command.angular = {c[3].get<double>(), c[4].get<double>(), c[5].get<double>()};
  const int e = integer_field(j, "e", file, where);
  step.command.finish = e & 1;
  step.command.discard = e & 2;
  step.command.pause = e & 4;
  step.command.speed_up = e & 8;
  step.command.speed_down = e & 16;
  step.command.reset_view = e & 32;
  if (j.contains("b")) step.blocked = integer_field(j, "b", file, where) != 0;
  if (j.contains("t")) step.event = j.at("t").get<std::string>();
  step.pose.position = {p[0].get<double>(), p[1].get<double>(), p[2].get<double>()};
  step.pose.rotation = Eigen::Quaterniond(p[3].get<double>(), p[4].get<double>(),
                                          p[5].get<double>(), p[6].get<double>());
  if (const std::string problem = command_problem(step.command); !problem.empty())
    throw InputError(file, where + ": c", problem);
  if (!step.pose.position.allFinite() || !step.pose.rotation.coeffs().allFinite() ||
      step.pose.position.cwiseAbs().maxCoeff() > kMaxPoseCoordinate)
    throw InputError(file, where + ": p", "expected a finite pose within 1 km of the origin");
  return step;
}

// The header record's fields into `demo` (`where`: "line N"); throws InputError for a wrong
// format, version or field, and json::exception for a value of the wrong type.
void read_header(const json& j, const std::string& file, const std::string& where,
                 Demonstration& demo) {
  if (j.value("format", "") != "sensei-demo") {
    throw InputError(file, where + ": format", "expected \"sensei-demo\"");
  }
  if (!j.contains("version") ||
      integer_field(j, "version", file, where) != Demonstration::kFormatVersion) {
    // j is const: operator[] on a missing key would be undefined (found by the fuzzer)
    throw InputError(file, where + ": version",
                     "expected 1, got " +
                         (j.contains("version") ? j.at("version").dump() : std::string("nothing")));
  }
  demo.scene_name = j.at("scene").get<std::string>();
  demo.scene_hash = j.at("scene_hash").get<std::string>();
  demo.task_json = j.at("task").dump(2) + "\n";
  if (j.contains("simulation")) demo.simulation_json = j.at("simulation").dump();
  demo.device = j.at("device").get<std::string>();
  demo.time_step = j.at("time_step").get<double>();
  demo.software_version = j.at("software_version").get<std::string>();
  if (j.contains("simulator_version")) {
    demo.simulator_version = integer_field(j, "simulator_version", file, where);
    if (demo.simulator_version < 1) {
      throw InputError(file, where + ": simulator_version",
                       "expected a version >= 1, got " + j.at("simulator_version").dump());
    }
  }
  demo.date = j.at("date").get<std::string>();
  if (j.contains("max_seconds")) {
    demo.max_seconds = j.at("max_seconds").get<double>();
    if (!(demo.max_seconds > 0.0 && demo.max_seconds <= 1e7)) {
      throw InputError(file, where + ": max_seconds",
                       "expected a time limit in (0, 1e7] s, got " + j.at("max_seconds").dump());
    }
  }
}

// The end record `e` into `demo`, its checksum checked against `preceding` (the bytes before it).
void read_end_record(const json& e, const std::string& file, const std::string& where,
                     const Fnv1a& preceding, Demonstration& demo) {
  demo.complete = true;
  if (e.contains("checksum")) {
    json unsigned_end = e;
    unsigned_end.erase("checksum");
    demo.has_checksum = true;
    demo.checksum_matches =
        e.at("checksum") == end_record_with_checksum(preceding, unsigned_end)["end"]["checksum"];
  }
  const std::optional<TakeStatus> status = parse_take_status(e.at("status").get<std::string>());
  if (!status) {
    throw InputError(file, where + ": end.status",
                     "expected \"finished\", \"discarded\" or \"interrupted\"");
  }
  demo.status = *status;
  demo.reached = e.at("reached").get<bool>();
  if (e.contains("confirmed_short")) demo.confirmed_short = e.at("confirmed_short").get<bool>();
  demo.end_steps = integer_field(e, "steps", file, where + ": end");
  for (const auto& [name, value] : e.at("sim_features").items())
    demo.sim_features[name] = value.get<double>();
  for (const auto& [name, value] : e.at("voxel_features").items())
    demo.voxel_features[name] = value.get<double>();
  if (e.contains("warnings")) {
    if (!e.at("warnings").is_array())
      throw InputError(file, where + ": end.warnings", "expected an array of strings");
    for (const auto& w : e.at("warnings")) {
      if (!w.is_string())
        throw InputError(file, where + ": end.warnings", "expected an array of strings");
      demo.physics_warnings.push_back(w.get<std::string>());
    }
  }
}

}  // namespace

Demonstration read_demonstration(const std::string& file, bool allow_truncated_tail) {
  engine::check_input_file(file, engine::kMaxRecordingFileBytes);
  std::ifstream in(file);
  if (!in) throw InputError(file, "", "cannot open file for reading");
  Demonstration demo;
  demo.file = file;
  std::string line;
  int line_no = 0;
  std::vector<std::string> lines;
  while (std::getline(in, line)) lines.push_back(line);
  Fnv1a preceding;  // the bytes before the end record, for its checksum
  const bool ends_with_newline = [&] {
    std::ifstream raw(file, std::ios::binary | std::ios::ate);
    if (raw.tellg() <= 0) return true;
    raw.seekg(-1, std::ios::end);
    char c = 0;
    raw.get(c);
    return c == '\n';
  }();
  for (std::size_t i = 0; i < lines.size(); ++i) {
    line_no = static_cast<int>(i + 1);
    const std::string where = "line " + std::to_string(line_no);
    json j;
    try {
      j = engine::parse_json_text(lines[i], file, where);
    } catch (const InputError& e) {  // bad JSON, a huge number, or nested too deep
      // A kill cuts the last record before its newline; a bad line that ends in one is corrupt.
      const bool cut = i + 1 == lines.size() && !ends_with_newline;
      if (cut && demo.complete) {  // after the end record: no recording's tail, repair or not
        throw InputError(file, where,
                         "data after the end record (remove it; the recording "
                         "itself is complete)");
      }
      // A first line cut is no recording's tail: there is no header, so nothing to repair.
      if (cut && i == 0 && !allow_truncated_tail) {
        throw InputError(file, where,
                         "no complete sensei-demo header (" + e.problem() +
                             "): not a recording, or one cut off in its header, from which "
                             "nothing can be recovered");
      }
      if (cut && allow_truncated_tail) break;
      if (cut) {
        throw InputError(
            file, where,
            "truncated record (the recording was interrupted; run 'sensei demos repair')");
      }
      throw InputError(file, where, "invalid JSON record (" + e.problem() + ")");
    }
    try {
      if (i == 0) {
        read_header(j, file, where, demo);
        preceding.add(lines[i] + "\n");
        continue;
      }
      if (j.contains("end")) {
        read_end_record(j["end"], file, where, preceding, demo);
        continue;
      }
      if (demo.complete) throw InputError(file, where, "record after the end record");
      if (integer_field(j, "s", file, where) != static_cast<int>(demo.steps.size())) {
        throw InputError(file, where + ": s", "expected step " + std::to_string(demo.steps.size()));
      }
      const RecordedStep step = parse_step_record(j, file, where);
      demo.steps.push_back(step);
      preceding.add(lines[i] + "\n");
    } catch (const json::exception& ex) {
      throw InputError(file, where, std::string("malformed record: ") + ex.what());
    }
  }
  if (lines.empty()) throw InputError(file, "", "empty file (expected a sensei-demo header)");
  if (demo.scene_hash.empty()) {
    throw InputError(file, "line 1", "the header was cut off: nothing to recover");
  }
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
