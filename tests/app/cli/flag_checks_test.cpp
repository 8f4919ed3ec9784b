// The command line's names for the options of a run (in-process).
#include <gtest/gtest.h>

#include <CLI/CLI.hpp>
#include <string>

#include "flag_checks.hpp"

namespace sensei::app::cli {
namespace {

TEST(FlagForOption, NamesTheFlagOrPositionalOfTheCommandThatRan) {
  CLI::App app;
  std::string scene, size;
  double tie = 0, time = 0;
  CLI::App* active = app.add_subcommand("active");
  active->add_option("SCENE", scene);
  active->add_option("--size", size);
  active->add_option("--tie-relative", tie);
  active->add_option("--plan-time", time);
  EXPECT_EQ(flag_for_option(active, "scene"), "SCENE");
  EXPECT_EQ(flag_for_option(active, "size"), "--size");
  EXPECT_EQ(flag_for_option(active, "plan_time"), "--plan-time");
  EXPECT_EQ(flag_for_option(active, "relative_tie"), "--tie-relative");
  CLI::App* learn = app.add_subcommand("learn");
  learn->add_option("--scene", scene);
  EXPECT_EQ(flag_for_option(learn, "scene"), "--scene");
  // Unknown to the command (an option of a run it called), or no command: the "--" form.
  EXPECT_EQ(flag_for_option(learn, "oracle_margin"), "--oracle-margin");
  EXPECT_EQ(flag_for_option(nullptr, "absolute_tie"), "--tie-absolute");
}

TEST(Seed64, TakesEverySixtyFourBitSeedAndNothingElse) {
  auto check = [](std::string text) { return seed64()(text); };
  EXPECT_EQ(check("0"), "");
  EXPECT_EQ(check("13178381060996042321"), "");  // a task seed an active run recorded
  EXPECT_EQ(check("18446744073709551615"), "");  // 2^64 - 1
  EXPECT_EQ(check("0018446744073709551615"), "");
  for (const char* bad : {"18446744073709551616", "99999999999999999999", "-1", "1e3", "", "+5"})
    EXPECT_NE(check(bad), "") << bad;
}

}  // namespace
}  // namespace sensei::app::cli
