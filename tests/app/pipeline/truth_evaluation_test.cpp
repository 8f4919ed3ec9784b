// The class ranks and the same-behaviour rule on cube6's classes.
#include <gtest/gtest.h>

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
