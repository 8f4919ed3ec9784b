#include "sensei/app/live/live_expert.hpp"

#include <cstdlib>
#include <iostream>

#include "sensei/app/capture/recording.hpp"
#include "sensei/app/exit_code.hpp"
#include "sensei/app/option_error.hpp"
#include "sensei/engine/error.hpp"

namespace sensei::app::live {
using capture::record_demonstration;
using engine::InputError;
using method::ExpertResult;
using method::is_answer;

void require_display(const std::string& run, const std::string& option, const std::string& what) {
  if (std::getenv("DISPLAY") || std::getenv("WAYLAND_DISPLAY") || std::getenv("SDL_VIDEODRIVER")) {
    return;
  }
  throw OptionError(run, option,
                    what +
                        " needs a display for the live window, and DISPLAY and WAYLAND_DISPLAY are "
                        "unset; start one (e.g. 'Xvfb :99 &' and DISPLAY=:99) or use --expert "
                        "oracle to run headless");
}

InteractiveExpert::InteractiveExpert(const engine::Scene& scene, std::string device,
                                     LiveOptions options, int max_questions, bool accept_short)
    : scene_(scene),
      device_(std::move(device)),
      options_(std::move(options)),
      max_questions_(max_questions),
      accept_short_(accept_short) {
  require_display("active", "expert", "the interactive expert");
  if (!is_live_device(device_)) {
    throw OptionError(
        "active", "input",
        "expected a live device (keyboard, gamepad, spacemouse), got \"" + device_ + "\"");
  }
}

ExpertResult InteractiveExpert::demonstrate(const engine::DemonstrationTask& task,
                                            const std::string& out, const std::string& /*work_dir*/,
                                            int question) {
  const std::string pair = options_.hide_names ? std::string("the two objects marked *")
                                               : task.pair.first + " and " + task.pair.second;
  LiveOptions options = options_;
  options.banner = {
      "question " + std::to_string(question) +
          (max_questions_ > 0 ? " of at most " + std::to_string(max_questions_) : ""),
      "reach the target between " + pair + ": push into the one you would rather deform"};
  std::cerr << "sensei active: question " << question << ": please demonstrate task " << task.name
            << " (push into the object you would rather deform) in the window\n";
  auto device = open_live_device(device_, scene_, task, options);
  ExpertResult result;
  result.demo_file = out;
  for (int take = 1;; ++take) {
    result.demo = record_demonstration(scene_, task, *device, out, true);
    if (device->quit_requested()) {
      throw StoppedByPerson("stopped in the live window at question " + std::to_string(question) +
                            " (its take is not an answer yet); the answers before it are kept: "
                            "run the same command again to go on");
    }
    if (result.demo.status == capture::TakeStatus::kDiscarded && device->redo_requested()) {
      std::cerr << "take " << take << " discarded; recording again into " << out << "\n";
      continue;
    }
    if (result.demo.status == capture::TakeStatus::kFinished &&
        !is_answer(result.demo, accept_short_)) {
      std::cerr << "take " << take << " stopped short of the target and was not confirmed as an "
                << "answer; recording again into " << out << "\n";
      continue;
    }
    break;
  }
  if (result.demo.status != capture::TakeStatus::kFinished) {
    throw InputError(out, "end.status",
                     "the demonstration of task " + task.name + " was " +
                         capture::take_status_name(result.demo.status) +
                         "; the active learning run stops here (run it again to resume)");
  }
  const engine::Pose last = result.demo.steps.empty() ? task.start : result.demo.steps.back().pose;
  result.distance_to_target = engine::distance_to_target(scene_, task, last);
  if (!result.demo.reached) {
    result.notes.push_back("finished without reaching the target (tip " +
                           std::to_string(result.distance_to_target) + " m from it), " +
                           (result.demo.confirmed_short ? "confirmed as an answer by the person"
                                                        : "accepted by --accept-short"));
  }
  result.details = {{"device", device_}};
  return result;
}

}  // namespace sensei::app::live
