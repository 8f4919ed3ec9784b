#pragma once
/// \file
/// \brief The one rule for whether a recording can stand as a demonstration to learn from, which
/// `sensei learn`, the active run's reuse of earlier answers and the experiments' reading of an
/// active run all apply.

#include <optional>
#include <string>

#include "sensei/app/capture/recording.hpp"
#include "sensei/engine/scene.hpp"

namespace sensei::app::method {

/// \brief The first rule a recording breaks: the field of the file it is about and the problem,
/// as an engine::InputError names them.
struct RecordingProblem {
  std::string field;    ///< e.g. "end.status", "end.checksum", "scene_hash"; "" for the file
  std::string problem;  ///< one line, e.g. "incomplete recording (no end record)"
};

/// Why `demo` (as read_demonstration returns it) cannot be learned from, or nothing when it can:
/// it must be complete (it has its end record), "finished" (not discarded or interrupted),
/// unedited since it was recorded (its checksum matches) and, when `scene` is given, recorded in
/// that scene (the same scene hash). Whether it is an answer of active learning (it reached the
/// target, or a short take was confirmed) is experts.hpp's is_answer, on top of this.
std::optional<RecordingProblem> recording_problem(const capture::Demonstration& demo,
                                                  const engine::Scene* scene = nullptr);

/// Throws engine::InputError(demo.file, field, problem) for recording_problem()'s problem, the
/// problem followed by `context` (e.g. ": the active run did not finish it") when not empty.
void require_usable_recording(const capture::Demonstration& demo,
                              const engine::Scene* scene = nullptr,
                              const std::string& context = "");

}  // namespace sensei::app::method
