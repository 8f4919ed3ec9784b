// `sensei active` and `sensei demo` into a folder an earlier run made: a re-run whose recordings
// were made with other settings is refused at once (exit 3, one line naming the folder's
// run.json, the setting, both values and the flags), before anything is written. The earlier
// run's record is made here as that run writes it (run_settings.hpp), so no run is needed.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "run_sensei.hpp"
#include "sensei/app/assets.hpp"
#include "sensei/app/pipeline/main_job_stages.hpp"

#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "sensei/app/assets.hpp"
#include "sensei/app/capture/recording.hpp"
#include "sensei/app/exit_code.hpp"
#include "sensei/app/method/experts.hpp"
#include "sensei/app/method/learning_run.hpp"
#include "sensei/app/method/truth_evaluation.hpp"
#include "sensei/app/number_format.hpp"
#include "sensei/app/pipeline/active_run.hpp"
#include "sensei/app/pipeline/comparison_views.hpp"
#include "sensei/app/render_options.hpp"
#include "sensei/app/version.hpp"
#include "sensei/app/wall_clock.hpp"
#include "sensei/engine/deformation_cost.hpp"
#include "sensei/engine/error.hpp"
#include "sensei/engine/path.hpp"
#include "sensei/engine/scene_loader.hpp"
#include "sensei/engine/sensitivities.hpp"
#include "sensei/engine/task.hpp"
#include "sensei/engine/voxel_model.hpp"
#include "sensei/planning/planner.hpp"

#include "sensei/app/pipeline/run_settings.hpp"
#include "sensei/engine/scene_loader.hpp"

namespace sensei::testing {
namespace {

namespace fs = std::filesystem;
using app::pipeline::ActiveOptions;
using app::pipeline::RunRecord;

// A folder as `sensei active cube6 --expert oracle --out DIR` (with `o`'s settings) leaves it:
// its record and one recording.
void earlier_active_run(const ActiveOptions& o) {
  fs::remove_all(o.out);
  const std::string scene_file = asset_path("scenes/cube6.json");
  RunRecord record(app::pipeline::active_run_start(o, scene_file, engine::load_scene(scene_file)));
  fs::create_directories(o.out + "/demos");
  std::ofstream(o.out + "/demos/01-L1-M1.demo") << "{\"device\":\"script:x\"}\n";
  record.finish({}, [](const std::string&) {});
}

std::string listing(const std::string& dir) {
  std::string out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    out += e.path().string() + (e.is_regular_file() ? ":" + slurp(e.path().string()) : "") + "\n";
  return out;
}

TEST(RunFolder, ActiveWithOtherOracleSettingsIsRefusedBeforeAnyWork) {
  ActiveOptions o;
  o.expert = "oracle";
  o.out = scratch() + "/rerun-active";
  earlier_active_run(o);
  const std::string before = listing(o.out);
  const RunResult r = run_sensei("active cube6 --expert oracle --oracle-noise 2.0 --out " + o.out);
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  for (const std::string& part :
       std::vector<std::string>{"sensei: error: " + o.out + "/run.json: ", "oracle_noise 0.0",
                                "this run has 2.0 (--oracle-noise)", "--reuse-recordings"})
    EXPECT_NE(r.err.find(part), std::string::npos) << part << " in " << r.err;
  EXPECT_EQ(listing(o.out), before);  // nothing written, no tasks/ created

  const RunResult seed = run_sensei("active cube6 --expert oracle --seed 3 --out " + o.out);
  EXPECT_EQ(seed.exit_code, 3);
  EXPECT_NE(seed.err.find("seed 1, and this run has 3 (--seed)"), std::string::npos) << seed.err;
}

TEST(RunFolder, DemoWithAnotherSeedIsRefusedAndTheEarlierSummaryStays) {
  app::pipeline::PipelineOptions p;
  p.out = scratch() + "/rerun-demo";
  const ActiveOptions o = app::pipeline::active_options(p, fs::path(p.out) / "active");
  earlier_active_run(o);
  std::ofstream(p.out + "/summary.json") << "{\"of\": \"the seed-1 run\"}\n";
  const std::string before = listing(p.out);
  const RunResult r = run_sensei("demo --seed 2 --out " + p.out);
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find(p.out + "/active/run.json: recording_settings.seed: "), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("--reuse-recordings"), std::string::npos) << r.err;
  EXPECT_EQ(listing(p.out), before);
}

// A folder of recordings written before run records existed: their settings are unknown.
TEST(RunFolder, RecordingsWithoutARunRecordAreNotReusedUnasked) {
  const std::string dir = scratch() + "/legacy";
  fs::create_directories(dir + "/demos");
  std::ofstream(dir + "/demos/01-L1-M1.demo") << "{}\n";
  const RunResult r = run_sensei("active cube6 --expert oracle --out " + dir);
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("no run record"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--reuse-recordings to reuse them anyway, --fresh to record again"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir + "/run.json"));
}

}  // namespace
}  // namespace sensei::testing
