#pragma once
// Private to the pipeline library: the checks of the active run's options (active_run.cpp).

#include "sensei/app/pipeline/active_run.hpp"

namespace sensei::app::pipeline {

/// The options run_active_learning checks itself: throws OptionError naming the flag.
void check_active_options(const ActiveOptions& o);

}  // namespace sensei::app::pipeline
