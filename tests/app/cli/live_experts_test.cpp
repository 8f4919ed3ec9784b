// The CLI's expert factory (`sensei active` and `sensei demo`): besides the oracle it makes the
// person model, refuses an unknown expert, and checks the interactive expert's display before
// any work, naming --expert.
#include "live_experts.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "../method/two_boxes.hpp"
#include "../pipeline/expert_options.hpp"
#include "sensei/app/option_error.hpp"

namespace sensei::app::cli {
namespace {

using pipeline::ExpertFactory;
using sensei::app::testing::two_box_cost;

using sensei::app::testing::option_error_of;
using sensei::app::testing::options_of;

TEST(LiveExperts, TheCommandsFactoryMakesThePersonModelAndChecksTheInteractiveExpertsDisplay) {
  const ExpertFactory& factory = live_expert_factory();
  const auto& cost = two_box_cost();
  for (const char* expert : {"oracle", "person"}) {
    const auto made = factory.make(options_of(expert), cost.model().scene(), cost, 1);
    ASSERT_NE(made, nullptr) << expert;
    EXPECT_EQ(made->name(), expert);
  }
  EXPECT_NE(option_error_of(factory, options_of("nobody"))
                .find("expected oracle, person or "
                      "interactive"),
            std::string::npos);
  // No display: the interactive expert is refused before any work, naming --expert.
  for (const char* v : {"DISPLAY", "WAYLAND_DISPLAY", "SDL_VIDEODRIVER"}) ::unsetenv(v);
  const std::string error = option_error_of(factory, options_of("interactive"));
  EXPECT_NE(error.find("expert"), std::string::npos) << error;
  EXPECT_NE(error.find("display"), std::string::npos) << error;
}

TEST(LiveExperts, TheCommandsChoicesComeFromTheFactory) {
  EXPECT_EQ(expert_names(true), (std::vector<std::string>{"oracle", "person", "interactive"}));
  // sensei demo runs headless: no expert that needs the live window.
  EXPECT_EQ(expert_names(false), (std::vector<std::string>{"oracle", "person"}));
  const std::string help = expert_choices(true);
  EXPECT_EQ(help.rfind("oracle (", 0), 0u) << help;
  EXPECT_NE(help.find(" or interactive ("), std::string::npos) << help;
  EXPECT_EQ(expert_choices(false).find("interactive"), std::string::npos);
}

}  // namespace
}  // namespace sensei::app::cli
