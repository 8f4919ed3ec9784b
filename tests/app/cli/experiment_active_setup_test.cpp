// The ctest fixture of experiment_active_test.cpp: `experiment active` with 2 short trials into
// SENSEI_ACTIVE_FIXTURE/act-all, and as shards 0/2 and 1/2 merged into .../act-merged. Two
// tests, so that ctest runs them side by side; the checks wait for both (FIXTURES_SETUP).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "run_sensei.hpp"

namespace {

namespace fs = std::filesystem;
using sensei::testing::run_sensei;
using sensei::testing::RunResult;

const std::string kActive = "experiment active --trials 2 --iterations 600 --samples 5 --seed 3";
const std::string kFixture = SENSEI_ACTIVE_FIXTURE;

TEST(ActiveExperimentFixture, TheWholeRun) {
  fs::remove_all(kFixture + "/act-all");
  fs::create_directories(kFixture);
  const RunResult r = run_sensei(kActive + " --out '" + kFixture + "/act-all'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
}

TEST(ActiveExperimentFixture, TwoShardsMerged) {
  for (const char* d : {"/act-all-s0", "/act-all-s1", "/act-merged"}) fs::remove_all(kFixture + d);
  fs::create_directories(kFixture);
  for (int i = 0; i < 2; ++i) {
    const std::string k = std::to_string(i);
    const RunResult r =
        run_sensei(kActive + " --shard " + k + "/2 --out '" + kFixture + "/act-all-s" + k + "'");
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  const RunResult m = run_sensei("experiment merge '" + kFixture + "/act-all-s0' '" + kFixture +
                                 "/act-all-s1' --out '" + kFixture + "/act-merged'");
  ASSERT_EQ(m.exit_code, 0) << m.err;
}

}  // namespace
