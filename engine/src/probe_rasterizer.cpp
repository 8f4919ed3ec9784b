#include "sensei/engine/probe_rasterizer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sensei::engine {

Clearance::Clearance(const Grid3<float>& sdf) : fine_(sdf.geometry()) {
  const double res = fine_.resolution();
  const std::size_t n = fine_.cell_count();
  cells_.resize(n);
  const Eigen::Vector3i& dims = fine_.dims();
  block_dims_ = (dims.array() + kBlock - 1) / kBlock;
  blocks_.assign(static_cast<std::size_t>(block_dims_.prod()),
                 std::numeric_limits<float>::infinity());
  for (int z = 0; z < dims.z(); ++z) {
    for (int y = 0; y < dims.y(); ++y) {
      for (int x = 0; x < dims.x(); ++x) {
        const std::size_t c = fine_.index(x, y, z);
        // sdf + res/2 is the distance from this centre to the nearest filled centre (0 if filled).
        const double to_filled = std::max(0.0, static_cast<double>(sdf[c]) + 0.5 * res);
        cells_[c] = static_cast<std::uint8_t>(std::min(255.0, std::floor(4.0 * to_filled / res)));
        float& block =
            blocks_[x / kBlock +
                    block_dims_.x() *
                        (y / kBlock + static_cast<std::size_t>(block_dims_.y()) * (z / kBlock))];
        block = std::min(block, static_cast<float>(to_filled));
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
