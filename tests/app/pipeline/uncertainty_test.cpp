// The `uncertainty` block and its report text on hand-made bootstrap draws (in-process,
// milliseconds): the shares of the draws at each bound beside the value interval, and the pairs
// whose learned order the draws do not support.
#include "sensei/app/pipeline/uncertainty.hpp"

#include <gtest/gtest.h>

namespace sensei::app::pipeline {
namespace {

using nlohmann::json;

struct Case {
  engine::Scene scene;
  learning::BootstrapSettings settings;
  json uncertainty, sensitivities;
};

// B learned at the lower bound with 40 % of its draws there and 30 % at the upper bound (so
// below A and C in only 40 % of them, and below H in 70 %: ties count against the order); A below C
// in the learned values and in only 60 % of the draws; H the reference, at the upper bound.
Case ring_case() {
  Case c;
  for (const char* name : {"A", "B", "C", "H"}) {
    c.scene.objects.emplace_back();
    c.scene.objects.back().name = name;
  }
  learning::BootstrapResult result;
  auto add = [&](int count, std::vector<double> values) {
    for (int d = 0; d < count; ++d) {
      result.values.emplace_back();
      for (double v : values) result.values.back().emplace_back(v);
    }
  };
  add(80, {2.0, 0.1, 3.0, 1000.0});
  add(40, {2.0, 1000.0, 3.0, 1000.0});
  add(20, {3.0, 1000.0, 2.0, 1000.0});
  add(60, {3.0, 5.0, 2.5, 1000.0});
  learning::RecoveryResult point;
  for (double v : {2.0, 0.1, 3.0, 1000.0}) point.sensitivities.emplace_back(v);
  learning::summarize_draws(result, point, {0.1, 1000.0}, c.settings);
  c.uncertainty = uncertainty_json(result, c.settings, c.scene);
  c.sensitivities = {{"A", 2.0}, {"B", 0.1}, {"C", 3.0}, {"H", 1000.0}};
  return c;
}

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
