#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "sensei/engine/distance_transform.hpp"
#include "sensei/engine/probe_rasterizer.hpp"

namespace sensei::engine {
namespace {

const GridGeometry kGrid(Eigen::Vector3d(-0.3, -0.25, -0.2), 0.01, Eigen::Vector3i(60, 50, 40));

std::vector<std::size_t> brute_force_cylinder(const Pose& pose, double r, double length) {
  std::vector<std::size_t> out;
  const Eigen::Vector3d d = pose.rotation * Eigen::Vector3d::UnitZ();
  for (std::size_t c = 0; c < kGrid.cell_count(); ++c) {
    const Eigen::Vector3d w = kGrid.centre(kGrid.coordinates(c)) - pose.position;
    const double t = w.dot(d);
    if (std::abs(t) <= 0.5 * length && w.squaredNorm() - t * t <= r * r) out.push_back(c);
  }
  return out;
}

Pose random_pose(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-0.15, 0.15), n(-1, 1);
  Eigen::Vector3d axis(n(rng), n(rng), n(rng));
  if (axis.norm() < 1e-3) axis = Eigen::Vector3d::UnitX();
  return pose_from_axis({u(rng), u(rng), u(rng)}, axis);
}

TEST(ProbeRasterizer, CylinderVisitsExactlyTheCellsWithCentreInside) {
  const CylinderProbe probe{0.023, 0.31};
  const ProbeRasterizer rasterizer(probe, kGrid);
  std::mt19937 rng(11);
  for (int trial = 0; trial < 40; ++trial) {
    const Pose pose = random_pose(rng);
    const auto expected = brute_force_cylinder(pose, probe.radius, probe.length);
    ASSERT_EQ(rasterizer.cells(pose), expected) << "trial " << trial;
  }
  // Axis-aligned poses hit the closed-form special cases (a row parallel to the axis).
  const std::vector<Eigen::Vector3d> axes = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {-1, 0, 0}};
  for (const Eigen::Vector3d& axis : axes) {
    const Pose pose = pose_from_axis({0.0012, -0.0031, 0.0047}, axis);
    EXPECT_EQ(rasterizer.cells(pose), brute_force_cylinder(pose, probe.radius, probe.length));
  }
}

TEST(ProbeRasterizer, EveryCellIsVisitedOnce) {
  const ProbeRasterizer rasterizer(CylinderProbe{0.02, 0.4}, kGrid);
  std::vector<int> visits(kGrid.cell_count(), 0);
  rasterizer.rasterize(pose_from_axis({0.01, 0.02, 0.0}, {1, 2, 3}), nullptr,
                       [&](std::size_t c) { ++visits[c]; });
  for (int v : visits) ASSERT_LE(v, 1);
}

TEST(ProbeRasterizer, LongThinCylinderVolumeApproachesAnalytic) {
  const GridGeometry fine(Eigen::Vector3d::Constant(-0.2), 0.002, Eigen::Vector3i::Constant(200));
  const CylinderProbe probe{0.02, 0.3};
  const ProbeRasterizer rasterizer(probe, fine);
  const auto cells = rasterizer.cells(pose_from_axis({0, 0, 0}, {1, 1, 0.5}));
  const double volume = cells.size() * fine.cell_volume();
  EXPECT_NEAR(volume, M_PI * probe.radius * probe.radius * probe.length, 0.02 * volume);
}

TEST(ProbeRasterizer, CullingNeverDropsAFilledCell) {
  // Random blobs of material; with the SDF the rasterizer must still visit every filled cell
  // that lies inside the probe.
  std::mt19937 rng(5);
  std::vector<std::uint8_t> filled(kGrid.cell_count(), 0);
  std::uniform_int_distribution<std::size_t> pick(0, kGrid.cell_count() - 1);
  for (int blob = 0; blob < 30; ++blob) {
    const Eigen::Vector3d centre = kGrid.centre(kGrid.coordinates(pick(rng)));
    for (std::size_t c = 0; c < kGrid.cell_count(); ++c) {
      if ((kGrid.centre(kGrid.coordinates(c)) - centre).norm() < 0.025) filled[c] = 1;
    }
  }
  const Clearance clearance(kGrid, squared_distance_transform(kGrid.dims(), filled));
  const ProbeRasterizer rasterizer(CylinderProbe{0.015, 0.35}, kGrid);
  std::size_t culled_total = 0, full_total = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const Pose pose = random_pose(rng);
    std::vector<std::size_t> with, without;
    rasterizer.rasterize(pose, &clearance, [&](std::size_t c) {
      if (filled[c]) with.push_back(c);
      ++culled_total;
    });
    rasterizer.rasterize(pose, nullptr, [&](std::size_t c) {
      if (filled[c]) without.push_back(c);
      ++full_total;
    });
    std::sort(with.begin(), with.end());
    std::sort(without.begin(), without.end());
    ASSERT_EQ(with, without) << "trial " << trial;
  }
  EXPECT_LT(culled_total, full_total);  // culling did skip something
}

// The clearance's radius about any point holds no filled cell centre (it is a lower bound on the
// distance to the nearest one), at both levels, and is not vacuous away from material.
TEST(ProbeRasterizer, ClearanceIsALowerBoundOnTheDistanceToMaterial) {
  std::mt19937 rng(9);
  std::vector<std::uint8_t> filled(kGrid.cell_count(), 0);
  std::uniform_int_distribution<std::size_t> pick(0, kGrid.cell_count() - 1);
  std::vector<Eigen::Vector3d> centres;
  for (int seed = 0; seed < 40; ++seed) {
    const std::size_t c = pick(rng);
    filled[c] = 1;
    centres.push_back(kGrid.centre(kGrid.coordinates(c)));
  }
  const Clearance clearance(kGrid, squared_distance_transform(kGrid.dims(), filled));
  const Eigen::AlignedBox3d box = kGrid.bounds();
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int useful = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const Eigen::Vector3d p =
        box.min() + (box.sizes().array() * Eigen::Array3d(u(rng), u(rng), u(rng))).matrix();
    double nearest = std::numeric_limits<double>::infinity();
    for (const auto& c : centres) nearest = std::min(nearest, (c - p).norm());
    for (double wanted : {0.0, 0.01, 1.0}) {  // coarse level only, then the fine one too
      const double r = clearance.free_radius(p, wanted);
      ASSERT_LE(r, nearest) << "trial " << trial << " wanted " << wanted;
      useful += wanted == 1.0 && r > 0.5 * nearest;
    }
  }
  EXPECT_GT(useful, 1500);
}

TEST(ProbeRasterizer, PolygonVisitsTheCellsInsideOnEveryLayer) {
  const PolygonProbe l_block{
      {{-0.06, -0.05}, {0.08, -0.05}, {0.08, 0.0}, {-0.01, 0.0}, {-0.01, 0.07}, {-0.06, 0.07}}};
  const ProbeRasterizer rasterizer(l_block, kGrid);
  const Pose pose = planar_pose(0.031, -0.017, 0.7);
  std::vector<std::size_t> expected;
  for (std::size_t c = 0; c < kGrid.cell_count(); ++c) {
    const Eigen::Vector3d w = pose.inverse_apply(kGrid.centre(kGrid.coordinates(c)));
    if (polygon_contains(l_block.vertices, w.head<2>())) expected.push_back(c);
  }
  EXPECT_EQ(rasterizer.cells(pose), expected);
  EXPECT_EQ(expected.size() % kGrid.dims().z(), 0u);  // the same footprint on all 40 layers
}

}  // namespace
}  // namespace sensei::engine
