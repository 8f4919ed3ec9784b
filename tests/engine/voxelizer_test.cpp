#include <gtest/gtest.h>

#include <cmath>

#include "sensei/engine/geometry.hpp"
#include "sensei/engine/scene_loader.hpp"
#include "sensei/engine/voxelizer.hpp"
#include "test_scenes.hpp"

namespace sensei::engine {
namespace {

constexpr double kRes = 0.01;

GridGeometry grid_around(double half_extent) {
  const int n = static_cast<int>(std::ceil(2 * half_extent / kRes));
  return GridGeometry(Eigen::Vector3d::Constant(-half_extent), kRes, Eigen::Vector3i::Constant(n));
}

// "Within one voxel layer": |voxel volume - analytic volume| <= surface area * resolution.
void expect_within_one_layer(double voxel_volume, double volume, double area) {
  EXPECT_LE(std::abs(voxel_volume - volume), area * kRes)
      << "voxels " << voxel_volume << " analytic " << volume << " layer " << area * kRes;
}

TEST(Voxelizer, AxisAlignedBoxOnCellBoundariesIsExact) {
  const GridGeometry g = grid_around(0.5);
  const auto cells = voxelize(BoxShape{{0.2, 0.3, 0.4}}, Pose{}, g);
  EXPECT_EQ(cells.size(), 20u * 30u * 40u);
  EXPECT_TRUE(std::is_sorted(cells.begin(), cells.end()));
}

TEST(Voxelizer, RotatedBoxIsWithinOneLayer) {
  const GridGeometry g = grid_around(0.5);
  Pose pose;
  pose.position = {0.013, -0.021, 0.007};
  pose.rotation = rotation_from_rpy({0.3, -0.5, 0.9});
  const Eigen::Vector3d size(0.3, 0.2, 0.25);
  const auto cells = voxelize(BoxShape{size}, pose, g);
  const double area = 2 * (size.x() * size.y() + size.y() * size.z() + size.x() * size.z());
  expect_within_one_layer(cells.size() * g.cell_volume(), size.prod(), area);
}

TEST(Voxelizer, ExtrudedPolygonIsWithinOneLayer) {
  const GridGeometry g = grid_around(0.5);
  ExtrudedPolygonShape l_shape{{{0, 0}, {0.3, 0}, {0.3, 0.1}, {0.1, 0.1}, {0.1, 0.3}, {0, 0.3}},
                               0.2};
  Pose pose;
  pose.rotation = rotation_from_rpy({0.0, 0.0, 0.4});
  const auto cells = voxelize(l_shape, pose, g);
  const double area = 2 * 0.05 + 1.2 * 0.2;  // two caps + perimeter x height
  expect_within_one_layer(cells.size() * g.cell_volume(), 0.05 * 0.2, area);
}

TEST(Voxelizer, MeshSphereIsWithinOneLayerOfItsPolyhedron) {
  // An octahedron-refined sphere written as OBJ, placed off-centre.
  nlohmann::json j = testing::minimal_scene_json();
  std::string obj;
  const int rings = 32, segments = 64;
  const double radius = 0.2;
  obj += "v 0 0 " + std::to_string(radius) + "\n";
  for (int r = 1; r < rings; ++r) {
    for (int k = 0; k < segments; ++k) {
      const double phi = M_PI * r / rings, theta = 2 * M_PI * k / segments;
      obj += "v " + std::to_string(radius * std::sin(phi) * std::cos(theta)) + " " +
             std::to_string(radius * std::sin(phi) * std::sin(theta)) + " " +
             std::to_string(radius * std::cos(phi)) + "\n";
    }
  }
  obj += "v 0 0 " + std::to_string(-radius) + "\n";
  auto v = [&](int r, int k) { return std::to_string(2 + (r - 1) * segments + (k % segments)); };
  const std::string south = std::to_string(2 + (rings - 1) * segments);
  for (int k = 0; k < segments; ++k) obj += "f 1 " + v(1, k) + " " + v(1, k + 1) + "\n";
  for (int r = 1; r < rings - 1; ++r) {
    for (int k = 0; k < segments; ++k) {
      obj += "f " + v(r, k) + " " + v(r + 1, k) + " " + v(r + 1, k + 1) + "\n";
      obj += "f " + v(r, k) + " " + v(r + 1, k + 1) + " " + v(r, k + 1) + "\n";
    }
  }
  for (int k = 0; k < segments; ++k)
    obj += "f " + south + " " + v(rings - 1, k + 1) + " " + v(rings - 1, k) + "\n";
  const std::string file = testing::write_temp_file("ball.obj", obj);
  j["objects"][0]["shape"] = {{"type", "mesh"}, {"file", file}};
  j["objects"][0]["pose"] = {{"position", {0.0123, 0.0456, -0.0078}}, {"rpy_deg", {10, 20, 30}}};
  const Scene scene = testing::load_scene_json(j, "ball-scene.json");
  const auto& mesh = std::get<MeshShape>(scene.objects[0].shape);
  const auto cells = voxelize(mesh, scene.objects[0].pose, grid_around(0.5));
  expect_within_one_layer(cells.size() * kRes * kRes * kRes, mesh.mesh.signed_volume(),
                          4 * M_PI * radius * radius);
  // And it agrees with the per-point even-odd test on every cell near the surface.
  const GridGeometry g = grid_around(0.5);
  std::size_t disagreements = 0, checked = 0;
  std::vector<bool> in(g.cell_count(), false);
  for (auto c : cells) in[c] = true;
  for (std::size_t c = 0; c < g.cell_count(); c += 97) {
    const Eigen::Vector3d local = scene.objects[0].pose.inverse_apply(g.centre(g.coordinates(c)));
    if (std::abs(local.norm() - radius) > 0.03) continue;
    ++checked;
    disagreements += shape_contains(mesh, local) != in[c];
  }
  EXPECT_GT(checked, 100u);
  EXPECT_EQ(disagreements, 0u);
}

TEST(Voxelizer, ShapeOutsideTheGridFillsNothing) {
  Pose far;
  far.position = {10, 10, 10};
  EXPECT_TRUE(voxelize(BoxShape{{0.2, 0.2, 0.2}}, far, grid_around(0.5)).empty());
}

}  // namespace
}  // namespace sensei::engine
