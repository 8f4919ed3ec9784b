#include "sensei/engine/probe_rasterizer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sensei/engine/distance_transform.hpp"

namespace sensei::engine {

Clearance::Clearance(const GridGeometry& grid, const std::vector<float>& squared_cells)
    : fine_(grid) {
  const double res = fine_.resolution();
  const std::size_t n = fine_.cell_count();
  cells_.resize(n);
  const Eigen::Vector3i& dims = fine_.dims();
  block_dims_ = (dims.array() + kBlock - 1) / kBlock;
  blocks_.assign(static_cast<std::size_t>(block_dims_.prod()),
                 std::numeric_limits<float>::infinity());
  constexpr float kNone = 0.5f * kNoSeedDistance;
  for (int z = 0; z < dims.z(); ++z) {
    for (int y = 0; y < dims.y(); ++y) {
      for (int x = 0; x < dims.x(); ++x) {
        const std::size_t c = fine_.index(x, y, z);
        // The distance (in cells) from this centre to the nearest filled centre; sqrt is
        // correctly rounded and 4 * sqrt(integer) is a multiple of 1/4 only at perfect squares,
        // where it is exact, so the floor never rounds a bound up.
        const float squared = squared_cells[c];
        const double cells_away =
            squared >= kNone ? std::numeric_limits<double>::infinity() : std::sqrt(double(squared));
        cells_[c] = static_cast<std::uint8_t>(std::min(255.0, std::floor(4.0 * cells_away)));
        float& block =
            blocks_[x / kBlock +
                    block_dims_.x() *
                        (y / kBlock + static_cast<std::size_t>(block_dims_.y()) * (z / kBlock))];
        block = std::min(block, static_cast<float>(cells_away * res));
      }
    }
  }
  // Float rounding must not make a bound optimistic.
  for (float& b : blocks_) b = std::nextafter(b, 0.0f);
}

ProbeRasterizer::ProbeRasterizer(const ProbeShape& probe, const GridGeometry& grid) : grid_(grid) {
  if (const auto* cylinder = std::get_if<CylinderProbe>(&probe)) {
    is_cylinder_ = true;
    radius_ = cylinder->radius;
    length_ = cylinder->length;
    // Segments about one diameter long (at least two cells) keep each segment's bounding sphere
    // tight, so culling skips most of a probe that only touches material near its tip.
    const double target = std::max(2.0 * radius_, 2.0 * grid.resolution());
    segments_ = std::max(1, static_cast<int>(std::ceil(length_ / target)));
    bounding_radius_ = probe_bounding_radius(probe, 0.0);
  } else {
    is_cylinder_ = false;
    polygon_ = std::get<PolygonProbe>(probe).vertices;
    bounding_radius_ = probe_bounding_radius(probe, grid.bounds().sizes().z());
  }
}

std::vector<std::size_t> ProbeRasterizer::cells(const Pose& pose) const {
  std::vector<std::size_t> out;
  rasterize(pose, nullptr, [&](std::size_t c) { out.push_back(c); });
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace sensei::engine
