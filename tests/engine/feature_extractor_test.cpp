#include <gtest/gtest.h>

#include "sensei/engine/error.hpp"
#include "sensei/engine/feature_extractor.hpp"
#include "sensei/engine/path.hpp"
#include "sensei/engine/scene_loader.hpp"
#include "test_scenes.hpp"

namespace sensei::engine {
namespace {

TEST(FeatureExtractor, VoxelExtractorIsThePathCostFeatures) {
  const VoxelModel model(load_scene(testing::bundled("scenes/cube6.json")));
  const auto extractor = make_feature_extractor("voxel", model);
  EXPECT_EQ(extractor->name(), "voxel");
  const ProbePath path = read_path(testing::bundled("paths/cube6-face-push.csv"));
  const PathFeatures f = extractor->extract(path.poses);
  EXPECT_TRUE(f.valid);
  EXPECT_TRUE(f.warnings.empty());
  EXPECT_EQ(f.features, DeformationCost(model).path(path.poses).features);
  EXPECT_GT(f.features[0], 0.0);
}

TEST(FeatureExtractor, UnknownNameIsAnInputError) {
  const VoxelModel model(testing::load_scene_json(testing::minimal_scene_json()));
  try {
    make_feature_extractor("magic", model);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--features"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("this build has: voxel, sim"), std::string::npos);
  }
}

TEST(FeatureExtractor, EveryRegisteredNameMakesAnExtractorOfThatName) {
  const VoxelModel model(testing::load_scene_json(testing::minimal_scene_json()));
  ASSERT_FALSE(feature_extractors().empty());
  EXPECT_EQ(feature_extractors().front().name, "voxel");  // the default comes first
  for (const FeatureExtractorInfo& info : feature_extractors()) {
    EXPECT_TRUE(is_feature_extractor(info.name));
    EXPECT_FALSE(info.help.empty()) << info.name;
    EXPECT_EQ(make_feature_extractor(info.name, model)->name(), info.name);
  }
  EXPECT_FALSE(is_feature_extractor("Voxel"));
  EXPECT_EQ(unknown_feature_extractor("x"),
            "unknown feature extractor \"x\" (this build has: voxel, sim)");
}

}  // namespace
}  // namespace sensei::engine
