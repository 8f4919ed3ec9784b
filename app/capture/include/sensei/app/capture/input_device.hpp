#pragma once
/// \file
/// \brief Input devices for teleoperating the probe: one interface that yields, per simulation
/// step, a probe velocity command and events (finish, discard, pause, speed, view).

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "sensei/engine/geometry.hpp"
#include "sensei/engine/scene.hpp"

namespace sensei::engine {
class SoftBodySimulation;
struct StepReport;
}  // namespace sensei::engine

namespace sensei::app::capture {
struct Demonstration;

/// \brief What a device asks for during one simulation step.
struct InputCommand {
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  ///< probe centre, m/s, world frame
  Eigen::Vector3d angular = Eigen::Vector3d::Zero();   ///< rad/s, world frame (SE(2): z only)
  bool finish = false;                                 ///< the demonstration is done
  bool discard = false;                                ///< throw this take away and start again
  bool pause = false;                                  ///< toggle pause
  bool speed_up = false;                               ///< replay/teleoperation speed up
  bool speed_down = false;                             ///< ... and down
  bool reset_view = false;                             ///< camera back to its preset
};

/// \brief What the person decides when a take has ended (InputDevice::review).
enum class TakeVerdict {
  kKeep,           ///< keep the take as recorded
  kKeepConfirmed,  ///< keep it, and confirm a take that stopped short of the target as an answer
  kRedo,           ///< throw it away and record the task again (the file is written as discarded)
  kQuit,           ///< keep it as recorded and stop: no more takes or questions after it
};

/// \brief A source of probe commands, polled once per simulation step.
class InputDevice {
 public:
  virtual ~InputDevice() = default;
  /// The spec it was opened with, e.g. "script:assets/inputs/cube6-L1-M1.json".
  virtual std::string name() const = 0;
  /// The command for the step that starts at simulated time `time` (s) and lasts `dt` (s).
  virtual InputCommand poll(double time, double dt) = 0;
  /// Called once per take before its first poll, with the simulation at the task's start and
  /// the take's time limit in simulated seconds (live devices show the first frame and the time
  /// left); the default does nothing.
  virtual void on_start(const engine::SoftBodySimulation& /*simulation*/, double /*max_seconds*/) {}
  /// Called after every simulation step with the simulation and the step's report (live devices
  /// draw the window from it and say when a collision plane blocked the motion). Returns an event
  /// the recording marks at this step (its `t` field), e.g. "puncture L1" when the path so far
  /// punctures an object by the planner's test; "" for none (the default).
  virtual std::string after_step(const engine::SoftBodySimulation& /*simulation*/,
                                 const engine::StepReport& /*report*/) {
    return "";
  }
  /// Called when a take has ended by itself or by a finish event (not after a discard), with the
  /// take as it will be written (steps, status, reached, both features; no end record yet).
  /// Live devices show a summary and ask; the default keeps the take.
  virtual TakeVerdict review(const Demonstration& /*take*/) { return TakeVerdict::kKeep; }
};

/// Opens a device by spec: `script:FILE` (docs/formats.md, "Input script"). The live devices
/// `keyboard`, `gamepad` and `spacemouse` need a scene and a window: open them with
/// open_live_device (live_devices.hpp); here they, and unknown specs, throw InputError naming the
/// spec (flag `--input`).
std::unique_ptr<InputDevice> open_input_device(const std::string& spec);

/// The pose after applying `command` for `dt` seconds: position += velocity dt, rotation turned by
/// angular dt (world frame). SE(2) probes keep z = 0 and turn about +z only.
engine::Pose apply_command(const engine::Pose& pose, const InputCommand& command, double dt,
                           engine::ProbeKind kind);

/// \brief The scripted device: timed segments of constant velocity, then events.
class ScriptDevice : public InputDevice {
 public:
  /// Reads a script file (`"format": "sensei-input-script"`, `"version": 1`). Throws InputError
  /// naming file and field.
  explicit ScriptDevice(const std::string& file);
  std::string name() const override { return "script:" + file_; }
  InputCommand poll(double time, double dt) override;
  /// Total duration of the timed segments (s).
  double duration() const;

 private:
  struct Segment {
    double start = 0, duration = 0;
    Eigen::Vector3d velocity = Eigen::Vector3d::Zero(), angular = Eigen::Vector3d::Zero();
    std::string event;  // "" or "finish", "discard", "pause"
  };
  std::string file_;
  std::vector<Segment> segments_;
};

}  // namespace sensei::app::capture
