// The ctest fixture of experiment_active_test.cpp, second part: once both shards of
// experiment_active_setup_test.cpp are written, `experiment merge` combines them into
// SENSEI_ACTIVE_FIXTURE/act-merged (FIXTURES_REQUIRED the shards, FIXTURES_SETUP the checks).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "run_sensei.hpp"

namespace {

namespace fs = std::filesystem;
using sensei::testing::run_sensei;
using sensei::testing::RunResult;

const std::string kFixture = SENSEI_ACTIVE_FIXTURE;

TEST(ActiveExperimentFixture, TheTwoShardsMerged) {
  fs::remove_all(kFixture + "/act-merged");
  const RunResult m = run_sensei("experiment merge '" + kFixture + "/act-all-s0' '" + kFixture +
                                 "/act-all-s1' --out '" + kFixture + "/act-merged'");
  ASSERT_EQ(m.exit_code, 0) << m.err;
}

}  // namespace
