#pragma once
/// \file
/// \brief The run record `DIR/run.json` of `sensei experiment NAME --out DIR` and of
/// `sensei experiment merge ... --out DIR` (pipeline/run_record.hpp; docs/formats.md, "Run
/// record"): the command, the scene, the seed and every option, written when the run starts and
/// again, with the files it wrote, when it ends. A re-run into the folder removes at its end the
/// earlier run's outputs it did not write again (a run of fewer trials, or of another
/// experiment). An experiment reuses no recording (an active experiment's trials are fresh
/// `sensei active` runs, each with its own record), so no re-run is refused for its settings.

#include <string>
#include <vector>

#include "sensei/app/pipeline/run_record.hpp"

namespace sensei::app::experiment {

struct ExperimentOptions;  // experiment.hpp

/// What a run of `options` (checked by the CLI) says about itself: command "experiment NAME",
/// the folder options.out, the scene the experiment uses (its file, name and hash; none for
/// selectors and coverage, which build their own problems), the seed and every option as a
/// result setting. Throws InputError when the scene cannot be read (the experiment would).
pipeline::RunStart experiment_run_start(const ExperimentOptions& options);

/// The same for `sensei experiment merge DIRS --out OUT`: command "experiment merge", the shard
/// folders as its one setting.
pipeline::RunStart merge_run_start(const std::vector<std::string>& dirs, const std::string& out);

}  // namespace sensei::app::experiment
