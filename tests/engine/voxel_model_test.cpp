#include <gtest/gtest.h>

#include <set>

#include "sensei/engine/error.hpp"
#include "sensei/engine/scene_loader.hpp"
#include "sensei/engine/voxel_model.hpp"
#include "test_scenes.hpp"

namespace sensei::engine {
namespace {

TEST(VoxelModel, Cube6AdjacencyIsTheOctahedronGraph) {
  const VoxelModel model(load_scene(testing::bundled("scenes/cube6.json")));
  const Scene& scene = model.scene();
  std::set<std::pair<std::string, std::string>> pairs;
  std::map<std::string, int> degree;
  for (const auto& p : model.adjacency()) {
    const std::string a = scene.objects[p.a].name, b = scene.objects[p.b].name;
    pairs.insert({a, b});
    ++degree[a];
    ++degree[b];
    EXPECT_LE(p.gap, scene.adjacency_gap);
  }
  EXPECT_EQ(pairs.size(), 12u);
  for (const auto& [name, d] : degree) EXPECT_EQ(d, 4) << name;  // every face meets 4 others
  // Opposite faces (same class, e.g. L1 and L2) are never adjacent.
  for (const auto& [a, b] : pairs) EXPECT_NE(a[0], b[0]) << a << " - " << b;
}

TEST(VoxelModel, Cube6FacesAreExactAtTheDefaultResolution) {
  const VoxelModel model(load_scene(testing::bundled("scenes/cube6.json")));
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(model.object_voxels(i).volume(), 0.1, 1e-9);  // 1 m x 1 m x 0.1 m, cell-aligned
  }
}

TEST(VoxelModel, CellsKnowTheirOwnerDeformabilityAndSensitivity) {
  nlohmann::json j = testing::minimal_scene_json();
  j["objects"][0]["deformability"] = 0.25;
  j["obstacles"] = {{{"name", "wall"},
                     {"shape", {{"type", "box"}, {"size", {0.1, 0.1, 0.1}}}},
                     {"pose", {{"position", {0.4, 0, 0}}}}}};
  const VoxelModel model(testing::load_scene_json(j));
  const auto& g = model.grid();
  const std::size_t inside = g.index(g.cell_of({0.005, 0.005, 0.005}));
  const std::size_t wall = g.index(g.cell_of({0.405, 0.005, 0.005}));
  const std::size_t free_cell = g.index(g.cell_of({0.25, 0.005, 0.005}));
  EXPECT_EQ(model.material_of_owner(model.owners()[inside]), Material::kDeformable);
  EXPECT_EQ(model.object_of_owner(model.owners()[inside]), 0);
  EXPECT_DOUBLE_EQ(model.deformability_at(inside), 0.25);
  EXPECT_DOUBLE_EQ(*model.sensitivity_at(inside), 0.5);
  EXPECT_EQ(model.material_of_owner(model.owners()[wall]), Material::kRigid);
  EXPECT_DOUBLE_EQ(model.deformability_at(wall), 0.0);
  EXPECT_FALSE(model.sensitivity_at(wall).has_value());
  EXPECT_EQ(model.material_of_owner(model.owners()[free_cell]), Material::kFree);
  EXPECT_DOUBLE_EQ(model.deformability_at(free_cell), 1.0);
  EXPECT_DOUBLE_EQ(*model.sensitivity_at(free_cell), 0.0);
  // Object SDF: negative inside the object, positive at the wall.
  EXPECT_LT(model.object_sdf(0)[inside], 0);
  EXPECT_GT(model.object_sdf(0)[wall], 0.25);
  EXPECT_LT(model.environment_sdf()[wall], 0);
}

TEST(VoxelModel, OverlappingBodiesAreRejectedByName) {
  nlohmann::json j = testing::minimal_scene_json();
  j["objects"].push_back(testing::box_object("B", {0.05, 0, 0}, {0.2, 0.2, 0.2}, 1.0));
  try {
    VoxelModel model(testing::load_scene_json(j, "overlap.json"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("\"B\" overlaps \"A\""), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("overlap.json"), std::string::npos) << e.what();
  }
}

TEST(VoxelModel, ABodyThinnerThanAVoxelIsRejected) {
  nlohmann::json j = testing::minimal_scene_json();
  j["objects"].push_back(testing::box_object("thin", {0.5, 0, 0.003}, {0.2, 0.2, 0.001}, 1.0));
  EXPECT_THROW(VoxelModel(testing::load_scene_json(j)), InputError);
}

TEST(VoxelModel, AdjacencyFollowsTheGap) {
  nlohmann::json j = testing::minimal_scene_json();
  j["objects"].push_back(testing::box_object("near", {0.13, 0, 0}, {0.04, 0.2, 0.2}, 1.0));
  j["objects"].push_back(testing::box_object("far", {-0.5, 0, 0}, {0.04, 0.2, 0.2}, 1.0));
  j["adjacency_gap"] = 0.05;
  const VoxelModel model(testing::load_scene_json(j));
  ASSERT_EQ(model.adjacency().size(), 1u);
  EXPECT_EQ(model.adjacency()[0].a, 0);
  EXPECT_EQ(model.adjacency()[0].b, 1);
  EXPECT_NEAR(model.adjacency()[0].gap, 0.02, 1e-9);  // nearest cell centres: x = 0.095 and 0.115
}

}  // namespace
}  // namespace sensei::engine
