#include "sensei/engine/probe_rasterizer.hpp"

#include <algorithm>

namespace sensei::engine {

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
