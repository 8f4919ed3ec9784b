#pragma once
/// \file
/// \brief The `person` expert: a headless model of a person at the keyboard of the live window.
/// It follows the oracle's plan of the task (experts.hpp), but only by holding keys of the
/// probe-frame keyboard mapping (live/input_config.hpp: InputConfig::defaults(kProbe),
/// KeyboardMapping, command_from_deflection), deciding from the probe pose it saw a reaction
/// delay ago, with tremor and limited precision. It measures what human-like takes do to the
/// answers and to what is learned from them.
///
/// The model, per simulation step (dt = the scene's time step; every duration is counted in
/// whole steps, a duration d being round(d / dt) steps):
/// - **Seeing.** The person judges the pose the probe had `delay` seconds ago (the task's start
///   pose before that). The command itself is always formed at the probe's current pose, as the
///   live keyboard does.
/// - **Following the plan.** The plan's poses after the start, then the task's target, are
///   waypoints, each a tip position and (cylinder) a shaft axis or (planar) a heading (the
///   target takes the plan's last). Errors towards the current waypoint are taken in the seen
///   probe frame: sideways (slide_x, slide_y) the tip's offset from the segment that ends at the
///   waypoint (from the previous one, or from the start), along the shaft (advance) the distance
///   to the waypoint, and the turn that takes the shaft onto the waypoint's axis about local x
///   and y (pivot_x, pivot_y; roll is never used). Planar probes: sideways along local -y
///   (slide_x), ahead along local +x (advance), the heading's difference (roll). A waypoint is
///   done when every error is within the precision, or, but for the target, when the seen tip
///   has passed the plane through it perpendicular to its segment; the person then follows the
///   next one.
/// - **Moves.** A component whose error exceeds its tolerance (position_tolerance in m for
///   slide and advance, angle_tolerance in rad for pivot and roll; towards the target at most
///   half the task's tolerance) and that is idle starts a move: its key, in the error's
///   direction, is held for |error| / gain seconds (InputConfig's gains: 0.05 m/s, 0.5 rad/s), at
///   least one step and at most `move_limit`; then the component waits `delay` before it is
///   judged again (the person waits to see the move's effect). At most `max_keys` moves run at
///   once; the components with the largest error relative to their tolerance start first.
/// - **Tremor.** Every step draws a uniform u in [0, 1) and one of the motion keys of the used
///   components (cylinder: the ten keys of slide_x, slide_y, advance, pivot_x, pivot_y; planar:
///   the six of slide_x, advance, roll). When u < tremor that key is flipped for this step only:
///   pressed when it was up (an extra key frame), released when it was held (a missed one).
/// - **Ending.** The recorder stops by itself once the tip is within the task's tolerance of the
///   target; the person presses finish when the seen tip is (which the recorder normally
///   preempts), and gives up with finish after `give_up` seconds.
/// Every random draw comes from a std::mt19937_64 seeded by question_seed(seed ^ "person",
/// question): a take depends on the plan, the settings, the seed and the question only, never on
/// the thread count or the machine.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "sensei/app/capture/input_device.hpp"
#include "sensei/app/live/input_config.hpp"
#include "sensei/app/method/experts.hpp"
#include "sensei/app/method/person_settings.hpp"
#include "sensei/engine/geometry.hpp"
#include "sensei/engine/scene.hpp"
#include "sensei/engine/task.hpp"

namespace sensei::app::live {

/// \brief What a take did, for run summaries.
struct PersonTakeStats {
  int steps = 0;           ///< steps polled
  int moves = 0;           ///< moves started (key presses on purpose)
  int key_steps = 0;       ///< steps with at least one motion key down
  int slips = 0;           ///< steps with a key flipped by tremor
  int waypoints_done = 0;  ///< waypoints done (of waypoints)
  int waypoints = 0;       ///< the plan's poses after the start, plus the target
  bool gave_up = false;    ///< finished at give_up without reaching the target
};

/// \brief The person model as an input device (capture/input_device.hpp): poll() decides which
/// keys are held and returns KeyboardMapping::deflection of them through
/// command_from_deflection at the current pose (probe frame, the default config's gains).
/// `on_start` and `after_step` are where it sees the probe; it must see every step of a take.
class PersonModelDevice : public capture::InputDevice {
 public:
  /// `plan`: poses from the task's start (first) to the goal, as planning::plan returns them
  /// (at least two). `scene` and `task` must outlive the device. Throws std::invalid_argument
  /// for settings out of range or a plan of fewer than two poses.
  PersonModelDevice(const engine::Scene& scene, const engine::DemonstrationTask& task,
                    std::vector<engine::Pose> plan, method::PersonModelSettings settings,
                    int question);
  std::string name() const override { return method::person_device_name(settings_); }
  capture::InputCommand poll(double time, double dt) override;
  void on_start(const engine::SoftBodySimulation& simulation, double max_seconds) override;
  std::string after_step(const engine::SoftBodySimulation& simulation,
                         const engine::StepReport& report) override;
  /// The take so far.
  const PersonTakeStats& stats() const { return stats_; }
  /// The SDL scancodes held in the last polled step (after tremor), for tests.
  const std::vector<int>& held_keys() const { return held_; }

 private:
  struct Move {
    int sign = 0;        // key held: +1, -1, or 0 when idle
    int end_step = 0;    // the first step it is no longer held
    int judge_step = 0;  // the first step it may be judged again
  };
  struct Waypoint {
    Eigen::Vector3d tip;
    Eigen::Vector3d axis;  // cylinder: the shaft; planar: the heading (local +x)
  };
  std::array<double, 6> errors(const engine::Pose& seen) const;
  double tolerance(int component) const;
  void advance_waypoints(const engine::Pose& seen);
  void start_moves(const std::array<double, 6>& error, int step);
  void apply_tremor();

  const engine::Scene& scene_;
  const engine::DemonstrationTask& task_;
  method::PersonModelSettings settings_;
  live::InputConfig config_;
  live::KeyboardMapping mapping_;
  bool planar_ = false;
  std::vector<Waypoint> waypoints_;
  std::size_t current_ = 1;         // the waypoint followed (0 is the start)
  std::vector<engine::Pose> seen_;  // the pose at the start and after every step
  std::array<Move, 6> moves_{};
  std::vector<int> components_;  // the components the person uses
  std::vector<int> held_;
  std::mt19937_64 rng_;
  int delay_steps_ = 0, move_limit_steps_ = 1, give_up_steps_ = 0;
  int step_ = 0;
  PersonTakeStats stats_;
};

/// \brief The `person` expert: plans each task exactly as the oracle would (OracleExpert::
/// plan_task, the same seeds), writes the plan to `work_dir/<stem>.plan.csv`, and records a
/// PersonModelDevice following it. A take that does not reach the target is kept (the answer is
/// read from what was recorded) with a note saying how far the tip ended from the target.
class PersonModelExpert : public method::Expert {
 public:
  /// `cost` (and its model and scene) must outlive it. Throws as OracleExpert does, and
  /// std::invalid_argument for person settings out of range.
  PersonModelExpert(const engine::DeformationCost& cost, method::OracleSettings oracle,
                    method::PersonModelSettings person);
  std::string name() const override { return "person"; }
  method::ExpertResult demonstrate(const engine::DemonstrationTask& task, const std::string& out,
                                   const std::string& work_dir, int question) override;
  /// Reuses only takes of a person with the same settings (the recorded device name).
  bool reuses(const capture::Demonstration& demo) const override;

 private:
  method::OracleExpert oracle_;
  method::PersonModelSettings person_;
};

}  // namespace sensei::app::live
