#pragma once
/// \file
/// \brief Demonstration recordings (`docs/formats.md`, "Demonstration"): capture a task with an
/// input device in the soft-body simulation, written append-only and flushed at least every
/// 100 ms, and replay them headless, bit for bit.

#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "sensei/app/capture/input_device.hpp"
#include "sensei/engine/scene.hpp"
#include "sensei/engine/task.hpp"

namespace sensei::app::capture {

/// Physical bounds on a device command, checked when recording (the device's command is refused
/// with an InputError naming the device and step) and when reading a recording.
inline constexpr double kMaxProbeSpeed = 10.0;         ///< m/s
inline constexpr double kMaxProbeAngularSpeed = 50.0;  ///< rad/s

/// \brief One recorded simulation step: the raw device command and the probe pose after it.
struct RecordedStep {
  InputCommand command;
  engine::Pose pose;
  /// A collision plane stopped the commanded motion short in this step (step field `b`).
  bool blocked = false;
  /// What the device marked at this step (step field `t`), e.g. "puncture L1"; "" for none.
  std::string event;
};

/// \brief How a take ended (the end record's `status`).
enum class TakeStatus {
  kNone,         ///< no end record yet (an incomplete recording): "" in files and messages
  kFinished,     ///< "finished": a finish command, the target or the time limit
  kDiscarded,    ///< "discarded": the person threw the take away
  kInterrupted,  ///< "interrupted": cut off, and repaired by `sensei demos repair`
};

/// The status as the file spells it: "finished", "discarded", "interrupted"; "" for kNone.
const char* take_status_name(TakeStatus status);

/// The status a file's `name` spells; nothing for any other text (and for "").
std::optional<TakeStatus> parse_take_status(const std::string& name);

/// \brief A demonstration as read from its file.
struct Demonstration {
  static constexpr int kFormatVersion = 1;
  std::string file;
  std::string scene_name;
  std::string scene_hash;  ///< FNV-1a of the scene's JSON as loaded (16 hex digits)
  std::string task_json;   ///< the task, embedded
  /// the header's simulation settings (SimulationSettings::to_json), compact; empty when absent
  std::string simulation_json;
  std::string device;
  double time_step = 0.0;
  std::string software_version;
  /// The physics it was recorded with (engine::kSimulatorVersion of the recording build); files
  /// without the field were written before it existed, by simulator version 1.
  int simulator_version = 1;
  std::string date;
  std::vector<RecordedStep> steps;
  bool complete = false;                  ///< has its end record
  TakeStatus status = TakeStatus::kNone;  ///< how it ended; kNone when not complete
  bool reached = false;                   ///< the end record says the tip reached the target
  /// The person kept a take that stopped short of the target and confirmed it as an answer
  /// (end field `confirmed_short`; absent: false). Active learning takes a take as an answer
  /// only when it reached the target or carries this confirmation.
  bool confirmed_short = false;
  int end_steps = -1;  ///< the step count the end record gives (-1 without one)
  /// The recording's time limit in simulated seconds (header `max_seconds`); 0 for files
  /// written before the field existed.
  double max_seconds = 0.0;
  /// The end record carries a checksum (FNV-1a over the file's bytes; files written before it
  /// existed have none), and whether it matches: false means the file was edited after recording.
  bool has_checksum = false;
  bool checksum_matches = true;
  std::map<std::string, double> sim_features, voxel_features;  ///< object -> value, when complete
  /// What the simulation reported wrong during the take (end field `warnings`, absent: none):
  /// blow-ups and the first pass-through of each object (engine::StepWarnings), one line each.
  std::vector<std::string> physics_warnings;
};

/// The features `demo` recorded with the extractor called `extractor` (object -> m^3):
/// voxel_features for "voxel", sim_features for "sim". Throws InputError naming the recording
/// for an extractor a recording does not store.
const std::map<std::string, double>& recorded_features(const Demonstration& demo,
                                                       const std::string& extractor);

/// True when the two poses are the same bit for bit (position and quaternion components), the
/// comparison `replay --check` makes.
bool same_pose_bits(const engine::Pose& a, const engine::Pose& b);

/// The hash Sensei records for a scene (FNV-1a over the scene file's bytes, 16 hex digits).
std::string scene_hash(const engine::Scene& scene);

/// Records `task` in `scene` from `device` into `out` (append-only, flushed every 100 ms of wall
/// time and at the end) until the device finishes or discards, or the tip reaches the target
/// (`max_seconds` of simulated time at most). Steps whose motion a collision plane stopped short
/// are marked (`b`). A take that ended without a discard goes to device.review() before its end
/// record is written: kRedo writes it as discarded, kKeepConfirmed on a take short of the target
/// writes `confirmed_short`. Refuses to overwrite an existing file unless `force`. Returns the
/// demonstration as written.
Demonstration record_demonstration(const engine::Scene& scene,
                                   const engine::DemonstrationTask& task, InputDevice& device,
                                   const std::string& out, bool force, double max_seconds = 120.0);

/// Reads a demonstration; a missing end record leaves `complete` false. Throws InputError naming
/// file and line for a wrong format or version and for any malformed line but a truncated last one
/// (which `allow_truncated_tail` tolerates, for repair).
Demonstration read_demonstration(const std::string& file, bool allow_truncated_tail = false);

/// \brief The outcome of `repair_demonstration`.
struct RepairResult {
  bool was_complete = false;      ///< the file had its end record: nothing was written
  int recovered_steps = 0;        ///< steps kept (every complete step record)
  std::size_t dropped_bytes = 0;  ///< bytes of a cut last record that were dropped
  Demonstration demo;             ///< the demonstration as written (or as read, if complete)
};

/// Recovers an interrupted recording (killed, crashed, out of disk): keeps the header and every
/// complete step record byte for byte, drops a cut last record, re-runs the recovered commands in
/// `scene` to check every pose bit for bit and compute both extractors' features, and appends an
/// end record with status "interrupted". Writes `out` atomically (`out` may be `file`). Throws
/// InputError for anything but an interrupted tail: a recording still being written (its writer
/// holds the file's lock; the message names its process id), no header, a corrupt record in the
/// middle, a pose the replay does not reproduce, or another scene.
RepairResult repair_demonstration(const engine::Scene& scene, const std::string& file,
                                  const std::string& out);

/// \brief The outcome of replaying a demonstration.
struct ReplayResult {
  int steps = 0;
  int first_divergence = -1;  ///< first step whose pose differs bit for bit, -1 when none
  bool features_match = true;
  bool reached = false;  ///< the replayed tip ends at the task's target
  /// What the file claims and the replay does not bear out, one sentence each: no end record,
  /// the end record's step count, `reached`, features or checksum, a status the take contradicts
  /// (a "finished" take that stops short of every stopping reason), a header `time_step` other
  /// than the scene's. Empty for a complete recording the replay reproduces. `replay --check` fails
  /// on any.
  std::vector<std::string> problems;
  std::map<std::string, double> sim_features, voxel_features;
  std::vector<std::string> physics_warnings;  ///< the replay's, as the recorder writes them
};

/// Called after every replayed step with the simulation (e.g. to render a video).
using StepObserver = std::function<void(const engine::SoftBodySimulation&)>;

/// Re-runs the recorded commands headless in `scene` and compares every pose bit for bit and the
/// final features; `observer`, when set, sees the simulation after every step. Throws InputError
/// when the demonstration was recorded in another scene, or by another simulator version than
/// engine::kSimulatorVersion (field `simulator_version`): it is never replayed with other physics.
ReplayResult replay_demonstration(const engine::Scene& scene, const Demonstration& demo,
                                  const StepObserver& observer = {});

/// A simulation of `scene` with the probe at the task's start, constrained by the task's planes:
/// the one set-up that record and replay share.
std::unique_ptr<engine::SoftBodySimulation> task_simulation(const engine::Scene& scene,
                                                            const engine::DemonstrationTask& task);

}  // namespace sensei::app::capture
