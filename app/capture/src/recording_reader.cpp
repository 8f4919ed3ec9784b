// Reading recordings (docs/formats.md, "Recording"): the header, the step records and the end
// record with its checksum, and the helpers the recording and reading sides share. Needs the
// scene model only (sensei::capture_files): no simulation, so the fuzz build compiles this alone.
#include <climits>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "record_file.hpp"
#include "recording_internal.hpp"
#include "sensei/app/capture/recording.hpp"
#include "sensei/engine/error.hpp"
#include "sensei/engine/input_file.hpp"

namespace sensei::app::capture {

using engine::InputError;
using nlohmann::json;

namespace detail {

// The end record with its checksum: FNV-1a over every byte before the end record, then over the
// end record as written without the checksum. An edit anywhere in the file changes it.
json end_record_with_checksum(Fnv1a preceding, const json& end) {
  preceding.add(json{{"end", end}}.dump());
  json with = end;
  with["checksum"] = preceding.hex();
  return {{"end", with}};
}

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

}  // namespace detail

using detail::command_problem;
using detail::end_record_with_checksum;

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

// Physical bounds on a command: beyond them the probe would cross the workspace in a step and the
// simulation would take minutes per step (found by hand: 1e5 m/s took 51 s a step).
constexpr double kMaxPoseCoordinate = 1000.0;  // m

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

}  // namespace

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

}  // namespace sensei::app::capture
