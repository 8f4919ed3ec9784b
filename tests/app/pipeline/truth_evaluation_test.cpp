// The class ranks and the same-behaviour rule on cube6's classes.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "../../engine/test_scenes.hpp"
#include "sensei/app/pipeline/truth_evaluation.hpp"
#include "sensei/engine/scene_loader.hpp"

namespace {

using sensei::app::pipeline::TruthEvaluation;

const sensei::engine::Scene& cube6() {
  static const sensei::engine::Scene scene =
      sensei::engine::load_scene(sensei::engine::testing::bundled("scenes/cube6.json"));
  return scene;
}

// An evaluation deforming the named objects by `volume` m^3 each.
TruthEvaluation deforming(const std::vector<std::string>& names, double volume) {
  TruthEvaluation e;
  e.volumes.assign(cube6().objects.size(), 0.0);
  for (const auto& n : names) e.volumes[cube6().object_index(n)] = volume;
  return e;
}

TEST(ClassRanks, OrderCube6ClassesByTheirTrueSensitivity) {
  const auto truth = sensei::app::pipeline::truth_sensitivities(cube6());
  const auto labels = cube6().class_labels();
  const auto ranks = sensei::app::pipeline::class_ranks(cube6(), truth);
  ASSERT_EQ(ranks.size(), labels.size());
  for (std::size_t k = 0; k < labels.size(); ++k) {
    const int expected = labels[k] == "L" ? 1 : labels[k] == "M" ? 2 : 3;
    EXPECT_EQ(ranks[k], expected) << labels[k];
  }
  EXPECT_EQ(sensei::app::pipeline::class_rank_label(cube6(), truth, 0), "none");
  EXPECT_EQ(sensei::app::pipeline::class_rank_label(cube6(), truth, 2), "M");
}

TEST(SameBehaviour, APlanMayDeformTheDemonstratedClassOrACheaperOneButNotAPricierOne) {
  const auto truth = sensei::app::pipeline::truth_sensitivities(cube6());
  const auto& s = cube6();
  const TruthEvaluation none = deforming({}, 0.0), l = deforming({"L1"}, 1e-6),
                        m = deforming({"M2"}, 1e-6), h = deforming({"H1"}, 1e-7),
                        lm = deforming({"L2", "M1"}, 1e-6);
  EXPECT_EQ(sensei::app::pipeline::deformed_class_rank(s, truth, none), 0);
  EXPECT_EQ(sensei::app::pipeline::deformed_class_rank(s, truth, lm), 2);
  EXPECT_EQ(sensei::app::pipeline::deformed_class_rank(s, truth, h), 3);
  EXPECT_TRUE(sensei::app::pipeline::same_behaviour(s, truth, m, m));
  EXPECT_TRUE(sensei::app::pipeline::same_behaviour(s, truth, m, l));
  EXPECT_TRUE(sensei::app::pipeline::same_behaviour(s, truth, l, none));
  EXPECT_FALSE(sensei::app::pipeline::same_behaviour(s, truth, l, m));
  EXPECT_FALSE(sensei::app::pipeline::same_behaviour(s, truth, none, l));
  EXPECT_FALSE(sensei::app::pipeline::same_behaviour(s, truth, lm, h));
  // A sliver below the tolerance does not count as deforming H.
  EXPECT_TRUE(sensei::app::pipeline::same_behaviour(s, truth, l, h, 2e-7));
}

}  // namespace

namespace {

using sensei::app::pipeline::BehaviourRule;
using sensei::app::pipeline::strict_behaviour;

// `e` with its total cost under cube6's truth.
TruthEvaluation priced(TruthEvaluation e) {
  const auto truth = sensei::app::pipeline::truth_sensitivities(cube6());
  e.total = 0.0;
  for (std::size_t i = 0; i < truth.size(); ++i) e.total += truth[i] * e.volumes[i];
  return e;
}

TEST(StrictBehaviour, TheSameObjectsBySimilarAmountsAtASimilarCost) {
  const BehaviourRule rule{1e-8, 0.1, 2.0, 1.5};
  const TruthEvaluation demo = priced(deforming({"L1", "M2"}, 1e-6));
  const auto same = strict_behaviour(cube6(), demo, demo, rule);
  EXPECT_TRUE(same.ok) << same.problem;
  EXPECT_DOUBLE_EQ(same.cost_ratio, 1.0);
  EXPECT_DOUBLE_EQ(same.volume_factor, 1.0);

  // Another object deformed, though cheaper under the lenient rule's classes.
  TruthEvaluation extra = demo;
  extra.volumes[cube6().object_index("L2")] = 1e-6;
  const auto more = strict_behaviour(cube6(), demo, priced(extra), rule);
  EXPECT_FALSE(more.ok);
  EXPECT_FALSE(more.same_objects);
  EXPECT_EQ(more.problem, "the plan deforms L2 (33 % of its volume), the demonstration does not");

  // An object left alone.
  TruthEvaluation fewer_plan = deforming({"L1"}, 4e-6);
  fewer_plan.volumes[cube6().object_index("M2")] = 1e-9;
  const auto fewer = strict_behaviour(cube6(), demo, priced(fewer_plan), rule);
  EXPECT_FALSE(fewer.ok);
  EXPECT_EQ(fewer.problem, "the demonstration deforms M2 (50 % of its volume), the plan does not");

  // The same objects, one 3x the demonstration's volume: beyond the volume factor.
  TruthEvaluation thrice = demo;
  thrice.volumes[cube6().object_index("L1")] = 3e-6;
  const auto far = strict_behaviour(cube6(), demo, priced(thrice), rule);
  EXPECT_TRUE(far.same_objects);
  EXPECT_NEAR(far.volume_factor, 3.0, 1e-12);
  EXPECT_FALSE(far.ok);

  // Within the volume factor, but dearer than the cost factor allows: M2 1.9x and L1 1.9x.
  TruthEvaluation dearer = demo;
  for (const char* n : {"L1", "M2"}) dearer.volumes[cube6().object_index(n)] = 1.9e-6;
  const auto cost = strict_behaviour(cube6(), demo, priced(dearer), rule);
  EXPECT_TRUE(cost.same_objects);
  EXPECT_NEAR(cost.cost_ratio, 1.9, 1e-9);
  EXPECT_FALSE(cost.ok);
  EXPECT_TRUE(strict_behaviour(cube6(), demo, priced(dearer), {1e-8, 0.1, 2.0, 2.0}).ok);

  // A sliver under min_volume does not count as deforming, nor a graze under a tenth of the
  // path's volume; a tenth does.
  TruthEvaluation sliver = demo;
  sliver.volumes[cube6().object_index("H1")] = 5e-9;
  EXPECT_TRUE(strict_behaviour(cube6(), demo, priced(sliver), rule).same_objects);
  TruthEvaluation graze = demo;
  graze.volumes[cube6().object_index("H1")] = 0.2e-6;  // 9 % of 2.2e-6
  EXPECT_TRUE(strict_behaviour(cube6(), priced(graze), demo, rule).same_objects);
  graze.volumes[cube6().object_index("H1")] = 0.25e-6;  // 11 %
  TruthEvaluation around = demo;  // leaves H1, pushes M2 further: dearer than the demonstration
  around.volumes[cube6().object_index("M2")] = 1.6e-6;
  const auto left = strict_behaviour(cube6(), priced(graze), priced(around), rule);
  EXPECT_FALSE(left.superior);
  EXPECT_FALSE(left.same_objects);
  EXPECT_EQ(left.problem, "the demonstration deforms H1 (11 % of its volume), the plan does not");

  // A plan cheaper than its demonstration under the truth is superior, whatever it deforms.
  const auto cheaper = strict_behaviour(cube6(), priced(graze), demo, rule);
  EXPECT_TRUE(cheaper.superior);
  EXPECT_TRUE(cheaper.ok);
  EXPECT_EQ(cheaper.problem, "");
}

TEST(StrictBehaviour, ADemonstrationThatDeformsNothingAdmitsOnlyAPlanThatDeformsNothing) {
  const BehaviourRule rule{1e-8, 0.1, 2.0, 1.5};
  const TruthEvaluation none = priced(deforming({}, 0.0));
  EXPECT_TRUE(strict_behaviour(cube6(), none, none, rule).ok);
  const auto pushed = strict_behaviour(cube6(), none, priced(deforming({"L1"}, 1e-6)), rule);
  EXPECT_FALSE(pushed.ok);
  EXPECT_TRUE(std::isinf(pushed.cost_ratio));
}

TEST(ClassRatios, TheLearnedRatioOfEveryPairOfClassesBesideTheTruths) {
  const auto truth = sensei::app::pipeline::truth_sensitivities(cube6());
  std::vector<std::optional<double>> learned(truth.size());
  // Learned: L 1 and 4 (geometric mean 2), M 8, H 800.
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const std::string& label = cube6().objects[i].class_label;
    learned[i] = label == "L"   ? (cube6().objects[i].name == "L1" ? 1.0 : 4.0)
                 : label == "M" ? 8.0
                                : 800.0;
  }
  const auto ratios = sensei::app::pipeline::class_ratios(cube6(), truth, learned);
  ASSERT_EQ(ratios.size(), 3u);
  EXPECT_EQ(ratios[0].lower, "L");
  EXPECT_EQ(ratios[0].higher, "M");
  EXPECT_NEAR(ratios[0].truth, 2.0, 1e-12);
  ASSERT_TRUE(ratios[0].learned);
  EXPECT_NEAR(*ratios[0].learned, 4.0, 1e-12);
  EXPECT_EQ(ratios[1].higher, "H");  // then H / L
  EXPECT_NEAR(ratios[1].truth, 4.0, 1e-12);
  EXPECT_NEAR(*ratios[1].learned, 400.0, 1e-9);
  EXPECT_EQ(ratios[2].lower, "M");
  EXPECT_NEAR(*ratios[2].learned, 100.0, 1e-9);
  // A class with an object without a value has no learned ratio.
  learned[cube6().object_index("M1")].reset();
  const auto partial = sensei::app::pipeline::class_ratios(cube6(), truth, learned);
  EXPECT_FALSE(partial[0].learned);
  EXPECT_TRUE(partial[1].learned);
}

}  // namespace
