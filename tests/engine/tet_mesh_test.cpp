#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <sstream>

#include "sensei/engine/scene_loader.hpp"
#include "sensei/engine/tet_mesh.hpp"
#include "test_scenes.hpp"

namespace sensei::engine {
namespace {

// Every edge of a closed, consistently wound surface is used once in each direction.
void expect_closed_outward_surface(const TetMesh& mesh) {
  std::map<std::pair<int, int>, int> directed;
  for (const auto& f : mesh.boundary_faces) {
    for (int e = 0; e < 3; ++e) ++directed[{f[e], f[(e + 1) % 3]}];
  }
  for (const auto& [edge, count] : directed) {
    EXPECT_EQ(count, 1);
    EXPECT_EQ(directed.count({edge.second, edge.first}), 1u);
  }
  // Outward winding: the divergence theorem gives the enclosed volume with a positive sign.
  double six_volume = 0;
  for (const auto& f : mesh.boundary_faces) {
    six_volume += mesh.nodes[f[0]].dot(mesh.nodes[f[1]].cross(mesh.nodes[f[2]]));
  }
  EXPECT_NEAR(six_volume / 6.0, mesh.volume(), 1e-9);
}

TEST(TetMesh, Cube6FaceIsAFrustumMeshedExactlyAtFiveCentimetres) {
  const Scene scene = load_scene(testing::bundled("scenes/cube6.json"));
  const auto& face = scene.objects[0];  // L1: 0.1 m thick, mitred sides
  const auto& frustum = std::get<FrustumShape>(face.shape);
  const TetMesh mesh = tetrahedralize(face.shape, face.pose, 0.05, face.fixed);
  EXPECT_EQ(mesh.nodes.size(), 25u * 25u * 3u);  // round(1.217 / 0.05) = 24 cubes across, 2 deep
  EXPECT_EQ(mesh.tets.size(), 6u * 24 * 24 * 2);
  // The squeezed lattice fills the frustum exactly: no staircase at the mitres.
  EXPECT_NEAR(mesh.volume(), shape_volume(face.shape), 1e-9);
  for (std::size_t t = 0; t < mesh.tets.size(); ++t) EXPECT_GT(mesh.tet_volume(t, mesh.nodes), 0);
  for (const auto& node : mesh.nodes) {
    const Eigen::Vector3d local = face.pose.inverse_apply(node);
    const Eigen::Vector2d half = 0.5 * frustum.extents_at(local.z());
    EXPECT_LE(std::abs(local.x()), half.x() + 1e-12);
    EXPECT_LE(std::abs(local.y()), half.y() + 1e-12);
  }
  expect_closed_outward_surface(mesh);
}

TEST(TetMesh, FrustumVolumeMatchesThePrismatoidFormulaForUnequalSides) {
  const FrustumShape frustum{{0.4, 0.2}, {0.1, 0.3}, 0.2};
  // Cross-section area (0.4 - 0.3 s)(0.2 + 0.1 s) over s in [0, 1], times the height.
  const double exact = 0.2 * (0.08 + 0.5 * (0.04 - 0.06) - 0.03 / 3.0);
  EXPECT_NEAR(shape_volume(frustum), exact, 1e-15);
  const TetMesh mesh = tetrahedralize(frustum, Pose{}, 0.03, {});
  EXPECT_NEAR(mesh.volume(), exact, 1e-12);
  expect_closed_outward_surface(mesh);
}

TEST(TetMesh, Cube6FacesArePinnedAwayFromTheSeams) {
  const Scene scene = load_scene(testing::bundled("scenes/cube6.json"));
  for (const auto& face : scene.objects) {
    const TetMesh mesh = tetrahedralize(face.shape, face.pose, 0.05, face.fixed);
    const auto& frustum = std::get<FrustumShape>(face.shape);
    std::size_t pinned = 0;
    for (std::size_t n = 0; n < mesh.nodes.size(); ++n) {
      if (!mesh.fixed[n]) continue;
      ++pinned;
      // Seams lie along the faces' rims: no pinned node within 0.1 m of a rim.
      const Eigen::Vector3d local = face.pose.inverse_apply(mesh.nodes[n]);
      const Eigen::Vector2d extents = frustum.extents_at(local.z());
      for (int a = 0; a < 2; ++a)
        EXPECT_LT(std::abs(local[a]), 0.5 * extents[a] - 0.1) << face.name;
    }
    EXPECT_GT(pinned, 0u) << face.name;
  }
}

TEST(TetMesh, RotatedPolygonMeshesWithinTheShape) {
  ExtrudedPolygonShape l_shape{{{0, 0}, {0.3, 0}, {0.3, 0.1}, {0.1, 0.1}, {0.1, 0.3}, {0, 0.3}},
                               0.1};
  Pose pose;
  pose.position = {1, 2, 3};
  pose.rotation = rotation_from_rpy({0.2, 0.3, 0.4});
  const TetMesh mesh = tetrahedralize(l_shape, pose, 0.05, {});
  EXPECT_NEAR(mesh.volume(), shape_volume(l_shape), 1e-9);  // the L is made of 5 cm squares
  expect_closed_outward_surface(mesh);
  for (auto f : mesh.fixed) EXPECT_EQ(f, 0);
}

// A fixed region given in world coordinates pins the nodes of the equivalent region in the
// object's (scaled mesh) frame: a 20 cm cube mesh in millimetres, turned 90 degrees about z and
// moved, pinned on its local +x side (local x > 0.07 m, world y > 0.17 m).
TEST(TetMesh, WorldFrameFixedRegionPinsTheSameNodesAsTheObjectFrameOne) {
  std::ostringstream obj;
  for (int i = 0; i < 8; ++i) {
    obj << "v " << (i & 1 ? 100 : -100) << " " << (i & 2 ? 100 : -100) << " "
        << (i & 4 ? 100 : -100) << "\n";
  }
  obj << "f 1 3 4\nf 1 4 2\nf 5 6 8\nf 5 8 7\nf 1 2 6\nf 1 6 5\n"
         "f 3 7 8\nf 3 8 4\nf 1 5 7\nf 1 7 3\nf 2 4 8\nf 2 8 6\n";
  const std::string file = testing::write_temp_file("pinned-cube-mm.obj", obj.str());
  Pose pose;
  auto pinned = [&](const nlohmann::json& region, const std::string& name) {
    nlohmann::json j = testing::minimal_scene_json();
    j["objects"][0]["shape"] = {{"type", "mesh"}, {"file", file}, {"unit", "mm"}};
    j["objects"][0]["pose"] = {{"position", {0.3, 0.1, 0.05}}, {"rpy_deg", {0, 0, 90}}};
    j["objects"][0]["fixed"] = {region};
    const Scene scene = testing::load_scene_json(j, name);
    const auto& o = scene.objects[0];
    pose = o.pose;
    return tetrahedralize(o.shape, o.pose, 0.05, o.fixed);
  };
  const TetMesh object = pinned({{"min", {0.07, -1, -1}}, {"max", {1, 1, 1}}}, "pin-object.json");
  const TetMesh world =
      pinned({{"min", {-1, 0.17, -1}}, {"max", {1, 1, 1}}, {"frame", "world"}}, "pin-world.json");
  EXPECT_EQ(object.fixed, world.fixed);
  std::size_t count = 0;
  for (std::size_t n = 0; n < object.nodes.size(); ++n) {
    const bool on_side = pose.inverse_apply(object.nodes[n]).x() > 0.07;  // the nodes at x = 0.1
    EXPECT_EQ(object.fixed[n] == 1, on_side) << n;
    count += object.fixed[n];
  }
  EXPECT_GT(count, 0u);
  // The same numbers in the object's frame pin other nodes: the frame matters.
  const TetMesh misread = pinned({{"min", {-1, 0.17, -1}}, {"max", {1, 1, 1}}}, "pin-misread.json");
  EXPECT_EQ(std::count(misread.fixed.begin(), misread.fixed.end(), 1), 0);
}

}  // namespace
}  // namespace sensei::engine
