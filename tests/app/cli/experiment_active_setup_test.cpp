// The ctest fixture of experiment_active_test.cpp, first part: `experiment active` with 2 short
// trials into SENSEI_ACTIVE_FIXTURE/act-all, and as shards 0/2 and 1/2 into .../act-all-s0 and
// .../act-all-s1. Three tests, so that ctest runs them side by side (a shard is one trial, the
// whole run two); experiment_active_merge_test.cpp merges the shards once both are done.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "run_sensei.hpp"

namespace {

namespace fs = std::filesystem;
using sensei::testing::run_sensei;
using sensei::testing::RunResult;

const std::string kActive = "experiment active --trials 2 --iterations 300 --samples 5 --seed 3";
const std::string kFixture = SENSEI_ACTIVE_FIXTURE;

TEST(ActiveExperimentFixture, TheWholeRun) {
  fs::remove_all(kFixture + "/act-all");
  fs::create_directories(kFixture);
  const RunResult r = run_sensei(kActive + " --out '" + kFixture + "/act-all'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
}

void run_shard(int index) {
  const std::string k = std::to_string(index), out = kFixture + "/act-all-s" + k;
  fs::remove_all(out);
  fs::create_directories(kFixture);
  const RunResult r = run_sensei(kActive + " --shard " + k + "/2 --out '" + out + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
}

TEST(ActiveExperimentFixture, ShardZeroOfTwo) {
  run_shard(0);
}

TEST(ActiveExperimentFixture, ShardOneOfTwo) {
  run_shard(1);
}

}  // namespace
