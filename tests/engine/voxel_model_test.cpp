#include <gtest/gtest.h>

#include <cstring>

#include <cmath>
#include <set>

#include "sensei/engine/deformation_cost.hpp"
#include "sensei/engine/distance_transform.hpp"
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

TEST(VoxelModel, Cube6FacesMatchTheirFrustumsAtTheDefaultResolution) {
  const VoxelModel model(load_scene(testing::bundled("scenes/cube6.json")));
  for (int i = 0; i < 6; ++i) {
    const double exact = shape_volume(model.scene().objects[i].shape);
    EXPECT_NEAR(model.object_voxels(i).volume(), exact, 0.02 * exact);
  }
}

// A closed hollow box (faces on the axes, 45-degree mitres): a cylinder pushed through any edge,
// anywhere across the seam, displaces material (tens of voxels), and leaning it towards one face
// moves the displaced volume onto that face.
void expect_closed_seams(const Scene& scene, const Eigen::Vector3d& outer_half) {
  const VoxelModel model(scene);
  const DeformationCost cost(model);
  const double radius = std::get<CylinderProbe>(scene.probe).radius;
  const double half_length = 0.5 * std::get<CylinderProbe>(scene.probe).length;
  const double voxel = std::pow(scene.voxel_size, 3);
  ASSERT_EQ(model.adjacency().size(), 12u);
  for (const auto& pair : model.adjacency()) {
    // Outward normals of the two faces (their centres lie on the axes).
    const Eigen::Vector3d na = scene.objects[pair.a].pose.position.normalized();
    const Eigen::Vector3d nb = scene.objects[pair.b].pose.position.normalized();
    const Eigen::Vector3d corner = outer_half.cwiseProduct(na + nb);  // the edge's outer corner
    const Eigen::Vector3d along = -(na + nb).normalized();            // inwards through the edge
    const Eigen::Vector3d across = (na - nb).normalized();            // from b's side to a's
    const std::string name = scene.objects[pair.a].name + "-" + scene.objects[pair.b].name;
    double previous_a = -1.0;
    for (double lean = -1.5; lean <= 1.5 + 1e-9; lean += 0.25) {
      const Eigen::Vector3d offset = lean * radius * across;
      const Eigen::Vector3d tip0 = corner - 0.2 * along + offset,
                            tip1 = corner + 0.3 * along + offset;
      const CostEvaluation e = cost.path({pose_from_axis(tip0 - half_length * along, along),
                                          pose_from_axis(tip1 - half_length * along, along)});
      const double va = e.features[pair.a] / voxel, vb = e.features[pair.b] / voxel;
      EXPECT_GE(va + vb, 50.0) << name << " lean " << lean;
      // Leaning towards a moves material onto a (until the probe is wholly inside a).
      if (lean <= 1.0) {
        EXPECT_GE(va, previous_a - 1.0) << name << " lean " << lean;
      }
      previous_a = va;
      if (lean <= -1.0) {
        EXPECT_LT(va, 0.1 * vb) << name << " lean " << lean;
      }
      if (lean >= 1.0) {
        EXPECT_LT(vb, 0.1 * va) << name << " lean " << lean;
      }
    }
  }
}

TEST(VoxelModel, Cube6SeamsAreClosedAndAPushSplitsItsVolumeBetweenTheFaces) {
  expect_closed_seams(load_scene(testing::bundled("scenes/cube6.json")),
                      Eigen::Vector3d::Constant(0.61));
}

TEST(VoxelModel, AClosedBoxOfOtherProportionsAndClassesIsClosedAtEverySeam) {
  const Eigen::Vector3d inner(0.35, 0.28, 0.22);
  const Scene scene = testing::load_scene_json(
      testing::closed_box_json(
          inner, 0.08, 0.003,
          {{"H", 0.8}, {"M", 0.4}, {"L", 0.2}, {"H", 0.8}, {"M", 0.4}, {"L", 0.2}}),
      "closed-box.json");
  const VoxelModel model(scene);
  for (int i = 0; i < 6; ++i) {
    const double exact = shape_volume(scene.objects[i].shape);
    EXPECT_NEAR(model.object_voxels(i).volume(), exact, 0.03 * exact);
  }
  expect_closed_seams(scene, inner + Eigen::Vector3d::Constant(0.08));
}

TEST(VoxelModel, AHexagonalPrismHasItsEighteenSeamsAndNoOthers) {
  const Scene scene = testing::load_scene_json(testing::hex_prism_json(0.3, 0.25, 0.08, 0.002,
                                                                       {{"soft", 0.1},
                                                                        {"fat", 0.3},
                                                                        {"muscle", 0.9},
                                                                        {"soft", 0.1},
                                                                        {"fat", 0.3},
                                                                        {"muscle", 0.9},
                                                                        {"nerve", 2.7},
                                                                        {"fat", 0.3}}),
                                               "hex-prism.json");
  const VoxelModel model(scene);
  for (int i = 0; i < 8; ++i) {
    const double exact = shape_volume(scene.objects[i].shape);
    EXPECT_NEAR(model.object_voxels(i).volume(), exact, 0.05 * exact) << scene.objects[i].name;
  }
  std::set<std::pair<int, int>> expected;
  for (int k = 0; k < 6; ++k) {
    expected.insert(std::minmax(k, (k + 1) % 6));
    expected.insert({k, 6});
    expected.insert({k, 7});
  }
  std::set<std::pair<int, int>> found;
  for (const auto& p : model.adjacency()) found.insert(std::minmax(p.a, p.b));
  EXPECT_EQ(found, expected);
  // A push through a wall-wall seam along its mitre plane (between wall0 and wall1, at 30
  // degrees) displaces both walls, and one along the wall-lid mitre (45 degrees) both of those.
  const DeformationCost cost(model);
  const Eigen::Vector3d mitre(std::cos(M_PI / 6), std::sin(M_PI / 6), 0.0);
  // Probe centres 0.3 m behind the tip: the tip goes from radius 0.5 to 0.3 (the seam spans
  // 0.35 to 0.44 along the mitre).
  const auto seam =
      cost.path({pose_from_axis(0.8 * mitre, -mitre), pose_from_axis(0.6 * mitre, -mitre)});
  EXPECT_GT(seam.features[0], 20 * model.grid().cell_volume());
  EXPECT_GT(seam.features[1], 20 * model.grid().cell_volume());
  const Eigen::Vector3d down = Eigen::Vector3d(-1, 0, -1).normalized();
  const Eigen::Vector3d corner(0.34, 0.0, 0.29);  // the mitre's middle
  const auto joint = cost.path(
      {pose_from_axis(corner - 0.45 * down, down), pose_from_axis(corner - 0.22 * down, down)});
  EXPECT_GT(joint.features[0], 20 * model.grid().cell_volume());
  EXPECT_GT(joint.features[6], 20 * model.grid().cell_volume());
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
  // Object SDF: negative inside the object, positive beside it (on its own grid; the wall is
  // beyond its margin).
  const Grid3<float>& object = model.object_sdf(0);
  EXPECT_LT(object.at(object.geometry().cell_of({0.005, 0.005, 0.005})), 0);
  const Eigen::Vector3d beside =
      g.centre(model.object_voxels(0).box.max + Eigen::Vector3i(2, 0, 0));  // two cells out
  EXPECT_GT(object.at(object.geometry().cell_of(beside)), 0.5 * g.resolution());
  EXPECT_FALSE(object.geometry().in_bounds(object.geometry().cell_of({0.405, 0.005, 0.005})));
  EXPECT_LT(model.environment_sdf()[wall], 0);
}

// Each object's SDF on its own grid (its box grown by the margin) equals, cell for cell and bit
// for bit, the SDF of the object computed over the whole scene grid (cube6's slabs, organs6's
// meshes).
TEST(VoxelModel, AnObjectsSdfOnItsOwnGridIsTheWholeGridsFieldThere) {
  for (const char* name : {"cube6.json", "organs6.json"}) {
    SCOPED_TRACE(name);
    const VoxelModel model(load_scene(testing::bundled(std::string("scenes/") + name)));
    const GridGeometry& g = model.grid();
    for (int i : {0, static_cast<int>(model.object_count()) - 1}) {
      std::vector<std::uint8_t> filled(g.cell_count(), 0);
      for (std::uint32_t c : model.object_voxels(i).cells) filled[c] = 1;
      const Grid3<float> whole = signed_distance_field(g, filled);
      const Grid3<float>& own = model.object_sdf(i);
      const GridGeometry& local = own.geometry();
      const Eigen::Vector3i first = g.cell_of(local.centre(Eigen::Vector3i::Zero()));
      const CellBox expected = model.object_voxels(i).box.grown(model.object_sdf_margin(), g);
      EXPECT_EQ(first, expected.min);
      EXPECT_EQ(local.dims(), expected.sizes());
      EXPECT_LT(local.cell_count(), g.cell_count() / 2);
      std::size_t differ = 0;
      for (std::size_t k = 0; k < local.cell_count(); ++k) {
        const float a = own[k], b = whole.at(local.coordinates(k) + first);
        differ += std::memcmp(&a, &b, sizeof a) != 0;
      }
      EXPECT_EQ(differ, 0u) << "of " << local.cell_count() << " cells";
    }
  }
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

// The same 2.7e8-cell grid: within the cell limit, and the memory its fields need grows with the
// objects. One object needs 5 GiB, twenty need 25 GiB: refused before anything is allocated.
TEST(VoxelModel, AGridWhoseDistanceFieldsNeedTooMuchMemoryIsRefusedUpFront) {
  nlohmann::json j = testing::minimal_scene_json();
  j["voxel_size"] = 0.0025;
  j["objects"][0] = testing::box_object("A", {0, 0, 0}, {1.6, 1.6, 1.6}, 1.0);
  const GridGeometry one = voxel_grid_geometry(testing::load_scene_json(j, "one.json"));
  EXPECT_GT(one.cell_count(), 2.5e8);
  for (int k = 0; k < 19; ++k) {
    j["objects"].push_back(testing::box_object("B" + std::to_string(k), {-0.75 + 0.08 * k, 0.9, 0},
                                               {0.02, 0.02, 0.02}, 1.0));
  }
  try {
    voxel_grid_geometry(testing::load_scene_json(j, "twenty.json"));
    FAIL() << "20 objects at 2.7e8 cells were accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "voxel_size");
    EXPECT_NE(e.problem().find("(limit 8 GiB)"), std::string::npos) << e.what();
  }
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
