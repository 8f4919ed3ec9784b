#include "sensei/app/method/recording_use.hpp"

#include "sensei/engine/error.hpp"

namespace sensei::app::method {

std::optional<RecordingProblem> recording_problem(const capture::Demonstration& demo,
                                                  const engine::Scene* scene) {
  if (!demo.complete) return RecordingProblem{"", "incomplete recording (no end record)"};
  if (demo.status != capture::TakeStatus::kFinished) {
    return RecordingProblem{"end.status", std::string("expected \"finished\", got \"") +
                                              capture::take_status_name(demo.status) + "\""};
  }
  if (!demo.checksum_matches) {
    return RecordingProblem{"end.checksum",
                            "does not match the file: it was edited after it was recorded "
                            "(`sensei replay --check` says what no longer holds)"};
  }
  if (scene != nullptr && demo.scene_hash != capture::scene_hash(*scene)) {
    return RecordingProblem{"scene_hash", "recorded in another scene than " + scene->name +
                                              " (its hash " + demo.scene_hash + ", the scene's " +
                                              capture::scene_hash(*scene) + ")"};
  }
  return std::nullopt;
}

void require_usable_recording(const capture::Demonstration& demo, const engine::Scene* scene,
                              const std::string& context) {
  if (const auto problem = recording_problem(demo, scene))
    throw engine::InputError(demo.file, problem->field, problem->problem + context);
}

}  // namespace sensei::app::method
