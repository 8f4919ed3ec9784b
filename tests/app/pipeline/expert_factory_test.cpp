// The pipeline's own expert factory: it makes the oracle and refuses, naming --expert, the
// experts of the live window, which it does not link (the CLI's factory makes them:
// tests/app/cli/live_experts_test.cpp). This program links the pipeline and the experiments
// and not the window; ctest's Layering test checks that with ldd.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "../method/two_boxes.hpp"
#include "expert_options.hpp"
#include "sensei/app/option_error.hpp"
#include "sensei/app/pipeline/active_run.hpp"

namespace sensei::app::pipeline {
namespace {

using sensei::app::testing::two_box_cost;

using sensei::app::testing::option_error_of;
using sensei::app::testing::options_of;

TEST(ExpertFactory, ThePipelinesOwnMakesTheOracleAndRefusesTheLiveWindowsExperts) {
  const ExpertFactory& factory = oracle_expert_factory();
  const auto& cost = two_box_cost();
  const std::unique_ptr<method::Expert> oracle =
      factory.make(options_of("oracle"), cost.model().scene(), cost, 1);
  ASSERT_NE(oracle, nullptr);
  EXPECT_EQ(oracle->name(), "oracle");
  for (const char* expert : {"person", "interactive"}) {
    const std::string error = option_error_of(factory, options_of(expert));
    EXPECT_NE(error.find("expert"), std::string::npos) << error;
    EXPECT_NE(error.find("oracle alone"), std::string::npos) << error;
    EXPECT_THROW(factory.make(options_of(expert), cost.model().scene(), cost, 1), OptionError);
  }
}

}  // namespace
}  // namespace sensei::app::pipeline
