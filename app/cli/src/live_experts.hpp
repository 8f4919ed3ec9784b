#pragma once
// The experts `sensei active` and `sensei demo` offer: the oracle, and those of the live window
// (the person model of live/person_model.hpp, the interactive expert of live/live_expert.hpp).
// The pipeline library makes the oracle alone; this factory links the window's library.

#include <string>
#include <vector>

#include "sensei/app/pipeline/active_run.hpp"

namespace sensei::app::cli {

/// The factory of the `sensei` CLI (pipeline::ExpertFactory): "oracle", "person" and
/// "interactive"; for the last, `check` throws OptionError without a display or with a bad
/// --controls, --input-config or --size.
const pipeline::ExpertFactory& live_expert_factory();

/// The names of live_expert_factory()'s experts, without those that need the live window unless
/// `with_window` (the CLI's --expert choices).
std::vector<std::string> expert_names(bool with_window);

/// The same experts as "name (help), ... or name (help)", for --expert's help.
std::string expert_choices(bool with_window);

}  // namespace sensei::app::cli
