// The oracle expert's settings and the sensitivities it plans under (in-process, no planning).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "sensei/app/method/experts.hpp"
#include "sensei/app/option_error.hpp"
#include "sensei/engine/deformation_cost.hpp"
#include "sensei/engine/voxel_model.hpp"
#include "two_boxes.hpp"

namespace sensei::app::method {
namespace {

using sensei::app::testing::two_box_cost;

TEST(OracleExpert, PlansUnderTheExactTruthWithoutNoise) {
  const OracleExpert oracle(two_box_cost(), OracleSettings{});
  EXPECT_EQ(oracle.planning_sensitivities(1), (std::vector<double>{2.0, 50.0}));
  EXPECT_EQ(oracle.planning_sensitivities(7), (std::vector<double>{2.0, 50.0}));
}

TEST(OracleExpert, NoiseIsLogNormalRepeatableAndPerQuestion) {
  OracleSettings settings;
  settings.noise = 0.5;
  settings.seed = 3;
  const OracleExpert oracle(two_box_cost(), settings);
  EXPECT_EQ(oracle.planning_sensitivities(4), oracle.planning_sensitivities(4));
  EXPECT_NE(oracle.planning_sensitivities(4), oracle.planning_sensitivities(5));
  settings.seed = 4;
  EXPECT_NE(OracleExpert(two_box_cost(), settings).planning_sensitivities(4),
            oracle.planning_sensitivities(4));
  // log(s / truth) = noise * z with z standard normal: mean 0, standard deviation 0.5.
  const std::vector<double> truth = {2.0, 50.0};
  double sum = 0.0, sum2 = 0.0;
  const int questions = 4000;
  for (int q = 1; q <= questions; ++q) {
    const std::vector<double> s = oracle.planning_sensitivities(q);
    for (std::size_t i = 0; i < s.size(); ++i) {
      ASSERT_GT(s[i], 0.0);
      const double x = std::log(s[i] / truth[i]);
      sum += x;
      sum2 += x * x;
    }
  }
  const double n = 2.0 * questions;
  const double mean = sum / n;
  const double sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.03);
  EXPECT_NEAR(sd, 0.5, 0.02);
}

TEST(OracleExpert, RefusesBadSettingsNamingThem) {
  OracleSettings settings;
  settings.noise = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(OracleExpert(two_box_cost(), settings), std::invalid_argument);
  settings = OracleSettings{};
  settings.restarts = 0;
  EXPECT_THROW(OracleExpert(two_box_cost(), settings), std::invalid_argument);
  settings = OracleSettings{};
  settings.margin = std::numeric_limits<double>::infinity();
  try {
    OracleExpert oracle(two_box_cost(), settings);
    FAIL() << "an infinite margin was accepted";
  } catch (const OptionError& e) {
    EXPECT_EQ(e.option(), "oracle_margin");
    EXPECT_STREQ(e.what(), "active options: oracle_margin: expected metres");
  }
}

TEST(OptionError, AsOptionNamesTheOptionOfAHelperError) {
  try {
    as_option("demo", "size",
              []() -> int { throw engine::InputError("size", "", "expected WxH"); });
    FAIL();
  } catch (const OptionError& e) {
    EXPECT_EQ(e.option(), "size");
    EXPECT_EQ(e.problem(), "expected WxH");
    EXPECT_STREQ(e.what(), "demo options: size: expected WxH");
  }
  try {
    as_option("learn", "scene",
              []() -> int { throw engine::InputError("cube7", "scene", "no such file"); });
    FAIL();
  } catch (const OptionError& e) {
    EXPECT_EQ(e.problem(), "\"cube7\": no such file");
  }
  // An error about something else passes unchanged.
  try {
    as_option("learn", "scene",
              []() -> int { throw engine::InputError("a.json", "objects[0]", "bad"); });
    FAIL();
  } catch (const OptionError&) {
    FAIL() << "converted an unrelated error";
  } catch (const engine::InputError& e) {
    EXPECT_STREQ(e.what(), "a.json: objects[0]: bad");
  }
  EXPECT_EQ(as_option("learn", "scene", [] { return 3; }), 3);
}

}  // namespace
}  // namespace sensei::app::method
