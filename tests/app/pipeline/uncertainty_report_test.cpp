// The values' uncertainty for people (app/pipeline/uncertainty_report.hpp) on a hand-made
// block: the shares at the bounds beside each interval and the pairs out of order, in the
// terminal text and the report's Markdown (in-process, milliseconds).
#include "sensei/app/pipeline/uncertainty_report.hpp"

#include <gtest/gtest.h>

#include "../method/uncertainty_case.hpp"

namespace sensei::app::pipeline {
namespace {

using method::testing::Case;
using method::testing::ring_case;

TEST(UncertaintyReport, TheTextAndMarkdownShowTheSharesAndThePairsOutOfOrder) {
  const Case c = ring_case();
  const std::vector<std::string> order = {"A", "B", "C", "H"};
  const std::string text = uncertainty_text(c.uncertainty, c.sensitivities, order);
  EXPECT_NE(text.find("[0.1, 1000] (40 % at the lower bound, 30 % at the upper)"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("[1000, 1000] (100 % at the upper bound)"), std::string::npos) << text;
  EXPECT_NE(
      text.find("order held in fewer than 90 % of the draws: B < A (40 %), A < C (60 %), B < C "
                "(40 %)"),
      std::string::npos)
      << text;
  const std::string md = uncertainty_markdown(c.uncertainty, c.sensitivities, order, "");
  EXPECT_NE(md.find("| B | 0.1 | [0.1, 1000] (40 % at the lower bound, 30 % at the upper) |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("A < C (60 %)"), std::string::npos) << md;
}

}  // namespace
}  // namespace sensei::app::pipeline
