#pragma once
// Private to the capture library: what a recording's header and end record claim that the
// recording or its scene does not bear out (recording.cpp's replay and repair).

#include <string>

#include "sensei/app/capture/recording.hpp"
#include "sensei/engine/scene.hpp"
#include "sensei/engine/task.hpp"

namespace sensei::app::capture {

/// What in `demo`'s header `scene` does not bear out: its simulation settings, which the replay
/// takes from the scene (the task's scene is checked as the task is read). Empty when nothing.
std::string header_problem(const engine::Scene& scene, const Demonstration& demo);

/// What makes a task's target unreachable, in one sentence naming the plane: it lies on the
/// forbidden side of collision plane K by more than the tolerance, so no tip kept to the planes
/// comes within the tolerance of it. Empty when none. record_demonstration refuses such a task.
std::string target_problem(const engine::DemonstrationTask& task);

/// What in the header's task (`task`, as read from it) the task rules or its run folder do not
/// bear out: a target no tip kept to the planes can reach (target_problem), and, for a
/// recording DIR/demos/STEM.demo of a run folder holding DIR/tasks/STEM.json (the task the run
/// generated for it), the first field that differs from that task. Empty when nothing.
std::string task_header_problem(const Demonstration& demo, const engine::DemonstrationTask& task);

/// What the header's `max_seconds` does not bear out: more steps than a recording of that time
/// limit takes with steps of `time_step` s (the recorder steps while step * time_step <
/// max_seconds). Empty when the steps fit, or when the file does not say its time limit.
std::string duration_problem(const Demonstration& demo, double time_step);

/// What contradicts `demo`'s end-record status, given whether its last pose `reached` the target
/// and the step of `time_step` s: a take ends "finished" at a finish command, at the target or at
/// the time limit, and "discarded" only before all of them (a recording stops at each). Empty when
/// the status is consistent, or when the file does not say its time limit.
std::string status_problem(const Demonstration& demo, bool reached, double time_step);

}  // namespace sensei::app::capture
