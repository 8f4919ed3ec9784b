#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "sensei/engine/distance_transform.hpp"
#include "sensei/engine/voxelizer.hpp"

namespace sensei::engine {
namespace {

TEST(DistanceTransform, MatchesBruteForceOnRandomSeeds) {
  const Eigen::Vector3i dims(13, 9, 7);
  std::mt19937 rng(7);
  for (int one_in : {23, 3}) {  // sparse (most rows without a seed) and dense
    std::vector<std::uint8_t> seeds(dims.prod(), 0);
    for (auto& s : seeds) s = (rng() % one_in) == 0;
    const auto d2 = squared_distance_transform(dims, seeds);
    for (int z = 0; z < dims.z(); ++z) {
      for (int y = 0; y < dims.y(); ++y) {
        for (int x = 0; x < dims.x(); ++x) {
          double best = kNoSeedDistance;
          for (int c = 0; c < dims.prod(); ++c) {
            if (!seeds[c]) continue;
            const int cx = c % dims.x(), cy = (c / dims.x()) % dims.y(),
                      cz = c / (dims.x() * dims.y());
            best = std::min<double>(
                best, (cx - x) * (cx - x) + (cy - y) * (cy - y) + (cz - z) * (cz - z));
          }
          ASSERT_EQ(d2[x + dims.x() * (y + dims.y() * z)], best) << x << "," << y << "," << z;
        }
      }
    }
  }
}

TEST(DistanceTransform, NoSeedsGivesTheNoSeedValue) {
  const Eigen::Vector3i dims(4, 4, 4);
  const auto d2 = squared_distance_transform(dims, std::vector<std::uint8_t>(64, 0));
  for (float v : d2) EXPECT_EQ(v, kNoSeedDistance);
}

// Distance from p to an axis-aligned box (negative inside).
double box_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& half) {
  const Eigen::Vector3d q = p.cwiseAbs() - half;
  const double outside = q.cwiseMax(0.0).norm();
  const double inside = std::min(q.maxCoeff(), 0.0);
  return outside + inside;
}

TEST(SignedDistanceField, BoxAgreesWithAnalyticDistancesWithinOneCell) {
  const double res = 0.01;
  const GridGeometry g(Eigen::Vector3d::Constant(-0.4), res, Eigen::Vector3i::Constant(80));
  const Eigen::Vector3d half(0.1, 0.15, 0.05);
  std::vector<std::uint8_t> filled(g.cell_count(), 0);
  for (auto c : voxelize(BoxShape{2 * half}, Pose{}, g)) filled[c] = 1;
  const Grid3<float> sdf = signed_distance_field(g, filled);
  double worst = 0;
  for (std::size_t c = 0; c < g.cell_count(); ++c) {
    const double exact = box_distance(g.centre(g.coordinates(c)), half);
    worst = std::max(worst, std::abs(sdf[c] - exact));
    EXPECT_EQ(sdf[c] > 0, filled[c] == 0);
  }
  EXPECT_LE(worst, res);
}

TEST(SignedDistanceField, SphereAgreesWithAnalyticDistancesWithinOneCell) {
  const double res = 0.01, radius = 0.15;
  const GridGeometry g(Eigen::Vector3d::Constant(-0.3), res, Eigen::Vector3i::Constant(60));
  std::vector<std::uint8_t> filled(g.cell_count(), 0);
  for (std::size_t c = 0; c < g.cell_count(); ++c)
    filled[c] = g.centre(g.coordinates(c)).norm() <= radius;
  const Grid3<float> sdf = signed_distance_field(g, filled);
  for (std::size_t c = 0; c < g.cell_count(); ++c) {
    ASSERT_NEAR(sdf[c], g.centre(g.coordinates(c)).norm() - radius, res) << c;
  }
}

}  // namespace
}  // namespace sensei::engine
