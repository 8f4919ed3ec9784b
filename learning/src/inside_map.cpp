// The "inside" test of Algorithm 2's footnote (seed Sec. 4.2): a lazily labelled uphill walk on
// the environment SDF.
#include <cstdint>
#include <vector>

#include "sensei/learning/task_generation.hpp"

namespace sensei::learning {

InsideMap::InsideMap(const engine::Grid3<float>& sdf)
    : sdf_(sdf), labels_(sdf.geometry().cell_count(), 0) {}

bool InsideMap::inside(const Eigen::Vector3i& start) {
  const auto& g = sdf_.geometry();
  if (!g.in_bounds(start) || sdf_.at(start) <= 0.0f) return false;
  const Eigen::Vector3i last = g.dims() - Eigen::Vector3i::Ones();
  std::vector<std::size_t> walk;
  Eigen::Vector3i c = start;
  std::uint8_t label = 0;
  while (true) {
    const std::size_t index = g.index(c);
    if (labels_[index] != 0) {
      label = labels_[index];
      break;
    }
    walk.push_back(index);
    if ((c.array() == 0).any() || (c.array() == last.array()).any()) {
      label = 2;  // at the border: the walk leaves the grid
      break;
    }
    // Steepest neighbour (first of equals in a fixed order), strictly uphill.
    float best = sdf_[index];
    Eigen::Vector3i next = c;
    for (int dz = -1; dz <= 1; ++dz) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const Eigen::Vector3i n = c + Eigen::Vector3i(dx, dy, dz);
          const float v = sdf_.at(n);
          if (v > best) {
            best = v;
            next = n;
          }
        }
      }
    }
    if (next == c) {
      label = 1;  // flat: a local maximum inside the grid
      break;
    }
    c = next;
  }
  for (std::size_t index : walk) labels_[index] = label;
  return label == 1;
}

}  // namespace sensei::learning
