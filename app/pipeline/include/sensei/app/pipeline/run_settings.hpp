#pragma once
/// \file
/// \brief What `sensei active` and `sensei demo` write into their run records (run_record.hpp,
/// docs/formats.md, "Run record"): which of their settings a recording depends on, which change
/// only a result, under the flags' names.

#include <string>

#include "sensei/app/pipeline/active_run.hpp"
#include "sensei/app/pipeline/main_job.hpp"
#include "sensei/app/pipeline/run_record.hpp"
#include "sensei/engine/scene.hpp"

namespace sensei::app::pipeline {

/// The record of an active run into `o.out`: its recordings (DIR/demos) depend on the expert,
/// the seed (the tasks and the plans), the oracle's settings (oracle and person) and the person
/// model's (person); learning's, the ties' and the selector's settings change only results.
RunStart active_run_start(const ActiveOptions& o, const std::string& scene_file,
                          const engine::Scene& scene);

/// The record of a demo run into `o.out`: every setting of its active stage `active` (whose own
/// record, DIR/active/run.json, checks the recordings) and the plans', comparisons' and pictures'
/// settings; --threads changes only the speed and is not recorded.
RunStart demo_run_start(const PipelineOptions& o, const ActiveOptions& active,
                        const std::string& scene_file, const engine::Scene& scene);

}  // namespace sensei::app::pipeline
