// The `uncertainty` block on hand-made bootstrap draws (in-process, milliseconds): the shares
// of the draws at each bound beside the value interval, and the pairs whose learned order the
// draws do not support.
#include "sensei/app/method/uncertainty.hpp"

#include <gtest/gtest.h>

#include "uncertainty_case.hpp"

namespace sensei::app::method {
namespace {

using nlohmann::json;
using testing::Case;
using testing::ring_case;

TEST(UncertaintyReport, TheJsonGivesTheBoundSharesAndThePairsOutOfOrder) {
  const Case c = ring_case();
  const json& b = c.uncertainty["objects"]["B"];
  EXPECT_DOUBLE_EQ(b["at_lower"].get<double>(), 0.4);
  EXPECT_DOUBLE_EQ(b["at_upper"].get<double>(), 0.3);
  EXPECT_EQ(b["near_bound"], true);
  EXPECT_EQ(b["value"], json::array({0.1, 1000.0}));
  EXPECT_EQ(c.uncertainty["method"], "bound-aware");
  EXPECT_EQ(c.uncertainty["order_not_supported"],
            json::parse(R"([["A", "B"], ["A", "C"], ["B", "C"], ["B", "H"]])"));
  bool listed = false;
  for (const auto& p : c.uncertainty["not_separated"]) listed |= p == json::array({"A", "C"});
  EXPECT_TRUE(listed);
  EXPECT_DOUBLE_EQ(c.uncertainty["below"]["A"]["C"].get<double>(), 0.6);
}

}  // namespace
}  // namespace sensei::app::method
