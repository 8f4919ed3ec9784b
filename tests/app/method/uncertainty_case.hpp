#pragma once
// A hand-made `uncertainty` block for the tests of the block (method) and of its report text
// (pipeline).

#include <nlohmann/json.hpp>
#include <vector>

#include "sensei/app/method/uncertainty.hpp"
#include "sensei/engine/scene.hpp"
#include "sensei/learning/bootstrap.hpp"

namespace sensei::app::method::testing {

using nlohmann::json;

struct Case {
  engine::Scene scene;
  learning::BootstrapSettings settings;
  json uncertainty, sensitivities;
};

// B learned at the lower bound with 40 % of its draws there and 30 % at the upper bound (so
// below A and C in only 40 % of them, and below H in 70 %: ties count against the order); A below C
// in the learned values and in only 60 % of the draws; H the reference, at the upper bound.
inline Case ring_case() {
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

}  // namespace sensei::app::method::testing
