// The run record of `sensei experiment --out DIR`: a re-run with fewer trials removes the earlier
// run's plans it did not write again, another experiment into the folder is refused before any
// work, and a merge checks every shard before it writes, then records what it wrote.
#include "sensei/app/experiment/experiment_record.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "sensei/app/experiment/experiment.hpp"
#include "sensei/engine/error.hpp"

namespace sensei::app::experiment {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("sensei-experiment-record-" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  return d;
}

// The seed's planar experiment (Table 2) on planar5 at a tiny budget, capped by iterations so
// that every plan is solved however slow the build: seconds.
ExperimentOptions planar(const fs::path& out, int trials, const std::string& shard = "0/1") {
  ExperimentOptions o;
  o.name = "planar";
  o.trials = trials;
  o.time = 600;
  o.iterations = 300;
  o.samples = 5;
  o.pictures = false;
  o.shard = shard;
  o.out = out.string();
  return o;
}

nlohmann::json record_of(const fs::path& dir) {
  std::ifstream in(dir / "run.json");
  return nlohmann::json::parse(in);
}

TEST(ExperimentRecord, AReRunWithFewerTrialsRemovesTheEarlierRunsPlans) {
  const fs::path dir = fresh_dir("fewer");
  ASSERT_EQ(run_experiment(planar(dir, 2)), 0);
  const fs::path second_trial = dir / "plans" / "uniform-planar5-O1-O2-1.csv";
  ASSERT_TRUE(fs::exists(second_trial));
  nlohmann::json record = record_of(dir);
  EXPECT_TRUE(record["complete"].get<bool>());
  EXPECT_EQ(record["command"], "experiment planar");
  EXPECT_EQ(record["scene"], "planar5");
  EXPECT_EQ(record["result_settings"]["trials"], 2);

  ASSERT_EQ(run_experiment(planar(dir, 1)), 0);
  EXPECT_FALSE(fs::exists(second_trial)) << "the 2-trial run's second plans were left";
  EXPECT_TRUE(fs::exists(dir / "plans" / "uniform-planar5-O1-O2-0.csv"));
  record = record_of(dir);
  EXPECT_TRUE(record["complete"].get<bool>());
  EXPECT_EQ(record["result_settings"]["trials"], 1);
  const auto& removed = record["removed"];
  EXPECT_NE(std::find(removed.begin(), removed.end(), "plans/uniform-planar5-O1-O2-1.csv"),
            removed.end());
  for (const auto& f : record["outputs"]) EXPECT_TRUE(fs::exists(dir / f.get<std::string>())) << f;
}

TEST(ExperimentRecord, AnotherExperimentIntoTheFolderIsRefusedBeforeAnyWork) {
  const fs::path dir = fresh_dir("other");
  ASSERT_EQ(run_experiment(planar(dir, 1)), 0);
  const auto before = fs::last_write_time(dir / "table2.json");
  ExperimentOptions coverage;
  coverage.name = "coverage";
  coverage.problems = 2;
  coverage.draws = 2;
  coverage.out = dir.string();
  try {
    run_experiment(coverage);
    FAIL() << "the coverage experiment ran into the planar experiment's folder";
  } catch (const engine::InputError& e) {
    EXPECT_EQ(e.field(), "command");
    EXPECT_NE(std::string(e.what()).find("experiment planar"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("run.json"), std::string::npos) << e.what();
  }
  EXPECT_EQ(fs::last_write_time(dir / "table2.json"), before);
  EXPECT_EQ(record_of(dir)["command"], "experiment planar");
}

TEST(ExperimentRecord, AMergeChecksEveryShardBeforeItWritesThenRecordsItsOutputs) {
  const fs::path base = fresh_dir("merge");
  const fs::path s0 = base / "s0", s1 = base / "s1", merged = base / "m";
  ASSERT_EQ(run_experiment(planar(s0, 2, "0/2")), 0);
  ASSERT_EQ(run_experiment(planar(s1, 2, "1/2")), 0);
  // Shard 0 twice: refused, and nothing is written.
  EXPECT_THROW(merge_directories({s0.string(), s0.string()}, merged.string()), engine::InputError);
  EXPECT_FALSE(fs::exists(merged));
  ASSERT_EQ(merge_directories({s0.string(), s1.string()}, merged.string()), 0);
  const nlohmann::json record = record_of(merged);
  EXPECT_EQ(record["command"], "experiment merge");
  EXPECT_TRUE(record["complete"].get<bool>());
  EXPECT_TRUE(fs::exists(merged / "plans" / "uniform-planar5-O1-O2-1.csv"));
  const auto& outputs = record["outputs"];
  EXPECT_NE(std::find(outputs.begin(), outputs.end(), "table2.json"), outputs.end());
}

}  // namespace
}  // namespace sensei::app::experiment
