#pragma once
/// \file
/// \brief The interactive expert of active learning (seed Sec. 4.2): a person demonstrates each
/// task in the live window (keyboard, gamepad or 3D mouse), through the Expert interface of
/// method/experts.hpp.

#include <string>

#include "sensei/app/live/live_devices.hpp"
#include "sensei/app/method/experts.hpp"
#include "sensei/engine/scene.hpp"
#include "sensei/engine/task.hpp"

namespace sensei::app::live {

/// The interactive expert: opens the live window with `device` (keyboard, gamepad, spacemouse)
/// on each task, its HUD naming the question (of at most `max_questions`, 0: not shown) and the
/// instruction; discard records the take again, and so does a take that stopped short of the
/// target unless the person confirmed it at the summary (or `accept_short`); quit throws
/// StoppedByPerson. Throws InputError (flag `--expert`) at construction when there is no display.
class InteractiveExpert : public method::Expert {
 public:
  InteractiveExpert(const engine::Scene& scene, std::string device, LiveOptions options,
                    int max_questions = 0, bool accept_short = false);
  std::string name() const override { return "interactive"; }
  method::ExpertResult demonstrate(const engine::DemonstrationTask& task, const std::string& out,
                                   const std::string& work_dir, int question) override;

 private:
  const engine::Scene& scene_;
  std::string device_;
  LiveOptions options_;
  int max_questions_ = 0;
  bool accept_short_ = false;
};

/// Throws OptionError(run, option, ...) when no display is available for the live window
/// (DISPLAY, WAYLAND_DISPLAY and SDL_VIDEODRIVER all unset), saying how to get one or what to use
/// instead; `option` is the option that asked for the window.
void require_display(const std::string& run, const std::string& option, const std::string& what);

}  // namespace sensei::app::live
