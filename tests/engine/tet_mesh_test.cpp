#include <gtest/gtest.h>

#include <map>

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

TEST(TetMesh, Cube6FaceAtFiveCentimetresHasTheMeasuredNodeCount) {
  const Scene scene = load_scene(testing::bundled("scenes/cube6.json"));
  const auto& face = scene.objects[0];  // L1, 0.1 x 1 x 1 m
  const TetMesh mesh = tetrahedralize(face.shape, face.pose, 0.05, face.fixed);
  EXPECT_EQ(mesh.nodes.size(), 1323u);  // 3 x 21 x 21, as REFERENCE.md measured
  EXPECT_EQ(mesh.tets.size(), 6u * 2 * 20 * 20);
  EXPECT_NEAR(mesh.volume(), 0.1, 1e-12);
  for (std::size_t t = 0; t < mesh.tets.size(); ++t) EXPECT_GT(mesh.tet_volume(t, mesh.nodes), 0);
  expect_closed_outward_surface(mesh);
}

TEST(TetMesh, Cube6FacesArePinnedAwayFromTheSeams) {
  const Scene scene = load_scene(testing::bundled("scenes/cube6.json"));
  for (const auto& face : scene.objects) {
    const TetMesh mesh = tetrahedralize(face.shape, face.pose, 0.05, face.fixed);
    std::size_t pinned = 0;
    for (std::size_t n = 0; n < mesh.nodes.size(); ++n) {
      if (!mesh.fixed[n]) continue;
      ++pinned;
      // Seams lie along the faces' rims: no pinned node within 0.1 m of a rim.
      const Eigen::Vector3d local = face.pose.inverse_apply(mesh.nodes[n]);
      const auto& size = std::get<BoxShape>(face.shape).size;
      for (int a = 0; a < 3; ++a) {
        if (size[a] > 0.5) {
          EXPECT_LT(std::abs(local[a]), 0.5 * size[a] - 0.1) << face.name;
        }
      }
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

}  // namespace
}  // namespace sensei::engine
