#pragma once
// Private to the pipeline library: the checks of the active run's options and its expert
// (active_run.cpp).

#include <memory>

#include "sensei/app/live/live_devices.hpp"
#include "sensei/app/method/experts.hpp"
#include "sensei/app/pipeline/active_run.hpp"
#include "sensei/engine/deformation_cost.hpp"

namespace sensei::app::pipeline {

/// The options run_active_learning checks itself: throws OptionError naming the flag.
void check_active_options(const ActiveOptions& o);

/// The oracle's settings of `o` (its RRT* budgets, seed, noise and margin).
method::OracleSettings oracle_settings(const ActiveOptions& o);

/// The person model's settings of `o`, with its seed (person_seed, else seed).
PersonModelSettings person_settings(const ActiveOptions& o);

/// The expert of `o`: the oracle (planning under the truth), the person model (following the
/// oracle's plan with keys) or the interactive expert (a live window asking at most
/// `max_questions`).
std::unique_ptr<method::Expert> make_expert(const ActiveOptions& o, const engine::Scene& scene,
                                            const engine::DeformationCost& cost,
                                            const live::LiveOptions& live, int max_questions);

/// The live window's options of an interactive run (empty for the other experts); throws
/// OptionError without a display or with a bad --controls, --input-config or --size.
live::LiveOptions live_options(const ActiveOptions& o);

}  // namespace sensei::app::pipeline
