// The class ranks and the same-behaviour rule on cube6's classes.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "../../engine/test_scenes.hpp"
#include "sensei/app/method/truth_evaluation.hpp"
#include "sensei/engine/scene_loader.hpp"

namespace {

using sensei::app::method::TruthEvaluation;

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
  const auto truth = sensei::app::method::truth_sensitivities(cube6());
  const auto labels = cube6().class_labels();
  const auto ranks = sensei::app::method::class_ranks(cube6(), truth);
  ASSERT_EQ(ranks.size(), labels.size());
  for (std::size_t k = 0; k < labels.size(); ++k) {
    const int expected = labels[k] == "L" ? 1 : labels[k] == "M" ? 2 : 3;
    EXPECT_EQ(ranks[k], expected) << labels[k];
  }
  EXPECT_EQ(sensei::app::method::class_rank_label(cube6(), truth, 0), "none");
  EXPECT_EQ(sensei::app::method::class_rank_label(cube6(), truth, 2), "M");
}

TEST(OrderedLikeTruth, EveryTwoObjectsOfDifferentTruthInTheTruthsOrder) {
  // cube6: L1, L2 0.1 < M1, M2 < H1, H2 in the truth; equal truths may come out in any order.
  nlohmann::json values = {{"L1", 1.0}, {"L2", 0.5}, {"M1", 3.0},
                           {"M2", 2.0}, {"H1", 9.0}, {"H2", 10.0}};
  EXPECT_EQ(sensei::app::method::ordered_like_truth(cube6(), values), std::optional<bool>(true));
  values["M2"] = 0.9;  // below L1
  EXPECT_EQ(sensei::app::method::ordered_like_truth(cube6(), values), std::optional<bool>(false));
  values.erase("H2");  // a missing value counts as wrong
  values["M2"] = 2.0;
  EXPECT_EQ(sensei::app::method::ordered_like_truth(cube6(), values), std::optional<bool>(false));
  nlohmann::json scene = sensei::engine::testing::minimal_scene_json();
  scene["objects"][0].erase("sensitivity");
  const auto unknown = sensei::engine::testing::load_scene_json(scene, "no_truth.json");
  EXPECT_EQ(sensei::app::method::ordered_like_truth(unknown, {{"A", 1.0}}), std::nullopt);
}

TEST(SameBehaviour, APlanMayDeformTheDemonstratedClassOrACheaperOneButNotAPricierOne) {
  const auto truth = sensei::app::method::truth_sensitivities(cube6());
  const auto& s = cube6();
  const TruthEvaluation none = deforming({}, 0.0), l = deforming({"L1"}, 1e-6),
                        m = deforming({"M2"}, 1e-6), h = deforming({"H1"}, 1e-7),
                        lm = deforming({"L2", "M1"}, 1e-6);
  EXPECT_EQ(sensei::app::method::deformed_class_rank(s, truth, none), 0);
  EXPECT_EQ(sensei::app::method::deformed_class_rank(s, truth, lm), 2);
  EXPECT_EQ(sensei::app::method::deformed_class_rank(s, truth, h), 3);
  EXPECT_TRUE(sensei::app::method::same_behaviour(s, truth, m, m));
  EXPECT_TRUE(sensei::app::method::same_behaviour(s, truth, m, l));
  EXPECT_TRUE(sensei::app::method::same_behaviour(s, truth, l, none));
  EXPECT_FALSE(sensei::app::method::same_behaviour(s, truth, l, m));
  EXPECT_FALSE(sensei::app::method::same_behaviour(s, truth, none, l));
  EXPECT_FALSE(sensei::app::method::same_behaviour(s, truth, lm, h));
  // A sliver below the tolerance does not count as deforming H.
  EXPECT_TRUE(sensei::app::method::same_behaviour(s, truth, l, h, 2e-7));
}

}  // namespace

namespace {

using sensei::app::method::BehaviourRule;
using sensei::app::method::strict_behaviour;

// `e` with its total cost under cube6's truth.
TruthEvaluation priced(TruthEvaluation e) {
  const auto truth = sensei::app::method::truth_sensitivities(cube6());
  e.total = 0.0;
  for (std::size_t i = 0; i < truth.size(); ++i) e.total += truth[i] * e.volumes[i];
  return e;
}

TEST(StrictBehaviour, TheSameObjectsBySimilarAmountsAtASimilarCost) {
  const BehaviourRule rule{0.1, 2.0, 1.5};
  const TruthEvaluation demo = priced(deforming({"L1", "M2"}, 1e-6));
  const auto same = strict_behaviour(cube6(), demo, demo, rule);
  EXPECT_TRUE(same.ok) << same.problem;
  EXPECT_FALSE(same.superior);
  EXPECT_DOUBLE_EQ(same.cost_ratio, 1.0);
  EXPECT_DOUBLE_EQ(same.volume_ratio, 1.0);
  EXPECT_DOUBLE_EQ(same.share_distance, 0.0);

  // Another object takes a third of the plan's volume: the shares move by 1/3.
  TruthEvaluation extra = demo;
  extra.volumes[cube6().object_index("L2")] = 1e-6;
  const auto more = strict_behaviour(cube6(), demo, priced(extra), rule);
  EXPECT_FALSE(more.ok);
  EXPECT_NEAR(more.share_distance, 1.0 / 3.0, 1e-12);
  EXPECT_EQ(more.most_changed, "L2");
  EXPECT_EQ(more.problem,
            "the plan deforms other objects: shares differ by 0.33 (at most 0.10), L2 0 % of the "
            "demonstration's volume, 33 % of the plan's");

  // A graze of another object (a twentieth of the volume) is the same behaviour.
  TruthEvaluation graze = demo;
  graze.volumes[cube6().object_index("H1")] = 0.105e-6;
  const auto grazed = strict_behaviour(cube6(), demo, priced(graze), rule);
  EXPECT_TRUE(grazed.ok) << grazed.problem;
  EXPECT_NEAR(grazed.share_distance, 0.105 / 2.105, 1e-12);

  // The same split at three times the volume: beyond the volume factor.
  const auto far = strict_behaviour(cube6(), demo, priced(deforming({"L1", "M2"}, 3e-6)), rule);
  EXPECT_DOUBLE_EQ(far.share_distance, 0.0);
  EXPECT_NEAR(far.volume_ratio, 3.0, 1e-12);
  EXPECT_FALSE(far.ok);
  EXPECT_EQ(far.problem, "the plan displaces 3x the demonstration's volume (within 2x either way)");

  // The same split at 1.9x: within the volume factor, but dearer than the cost factor allows.
  const auto cost = strict_behaviour(cube6(), demo, priced(deforming({"L1", "M2"}, 1.9e-6)), rule);
  EXPECT_NEAR(cost.cost_ratio, 1.9, 1e-9);
  EXPECT_FALSE(cost.ok);
  EXPECT_EQ(cost.problem, "the plan costs 1.9x its demonstration (at most 1.5x)");
  EXPECT_TRUE(
      strict_behaviour(cube6(), demo, priced(deforming({"L1", "M2"}, 1.9e-6)), {0.1, 2.0, 2.0}).ok);
}

TEST(StrictBehaviour, APlanCheaperThanItsDemonstrationIsSuperiorWhateverItDeforms) {
  const BehaviourRule rule{0.1, 2.0, 1.5};
  // The demonstration pushes H1 and M2 alike; the plan only L1 and L2: cheaper under the truth.
  const TruthEvaluation demo = priced(deforming({"H1", "M2"}, 1e-6));
  const auto m = strict_behaviour(cube6(), demo, priced(deforming({"L1", "L2"}, 1e-6)), rule);
  EXPECT_DOUBLE_EQ(m.share_distance, 1.0);
  EXPECT_TRUE(m.superior);
  EXPECT_TRUE(m.ok);
  EXPECT_EQ(m.problem, "");
  // The other way round it is neither.
  const auto back = strict_behaviour(cube6(), priced(deforming({"L1", "L2"}, 1e-6)), demo, rule);
  EXPECT_FALSE(back.superior);
  EXPECT_FALSE(back.ok);
}

TEST(StrictBehaviour, ADemonstrationThatDeformsNothingAdmitsOnlyAPlanThatDeformsNothing) {
  const BehaviourRule rule{0.1, 2.0, 1.5};
  const TruthEvaluation none = priced(deforming({}, 0.0));
  EXPECT_TRUE(strict_behaviour(cube6(), none, none, rule).ok);
  const auto pushed = strict_behaviour(cube6(), none, priced(deforming({"L1"}, 1e-6)), rule);
  EXPECT_FALSE(pushed.ok);
  EXPECT_DOUBLE_EQ(pushed.share_distance, 1.0);
  EXPECT_TRUE(std::isinf(pushed.cost_ratio));
}

TEST(ClassRatios, TheLearnedRatioOfEveryPairOfClassesBesideTheTruths) {
  const auto truth = sensei::app::method::truth_sensitivities(cube6());
  std::vector<std::optional<double>> learned(truth.size());
  // Learned: L 1 and 4 (geometric mean 2), M 8, H 800.
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const std::string& label = cube6().objects[i].class_label;
    learned[i] = label == "L"   ? (cube6().objects[i].name == "L1" ? 1.0 : 4.0)
                 : label == "M" ? 8.0
                                : 800.0;
  }
  const auto ratios = sensei::app::method::class_ratios(cube6(), truth, learned);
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
  const auto partial = sensei::app::method::class_ratios(cube6(), truth, learned);
  EXPECT_FALSE(partial[0].learned);
  EXPECT_TRUE(partial[1].learned);
}

}  // namespace
