#pragma once
// What the benchmarks share: the demonstrations they sample around (straight insertions of
// bundled or generated tasks) and a rank correlation.

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "sensei/engine/scene.hpp"
#include "sensei/engine/task.hpp"
#include "sensei/learning/demonstration_samples.hpp"
#include "sensei/learning/path_sampler.hpp"

namespace sensei::bench {

/// The straight insertion of `task`: from its start along the start axis until the tip is on the
/// target (what the bundled input scripts do), resampled to `waypoints` poses.
inline learning::DemonstrationPath straight_insertion(const engine::Scene& scene,
                                                      const engine::DemonstrationTask& task,
                                                      int waypoints) {
  const double half = 0.5 * std::get<engine::CylinderProbe>(scene.probe).length;
  const Eigen::Vector3d axis = task.start.rotation * Eigen::Vector3d::UnitZ();
  const engine::Pose end = engine::pose_from_axis(task.target - half * axis, axis);
  learning::DemonstrationPath d;
  d.name = task.name;
  d.waypoints = learning::resample_path({task.start, end}, waypoints, half);
  d.planes = task.planes;
  return d;
}

/// The three bundled cube6 tasks as straight insertions, each used `copies` times.
inline std::vector<learning::DemonstrationPath> cube6_demos(const engine::Scene& scene, int copies,
                                                            int waypoints) {
  std::vector<learning::DemonstrationPath> out;
  for (int c = 0; c < copies; ++c) {
    for (const char* name : {"cube6-L1-M1", "cube6-M1-H1", "cube6-L1-H1"}) {
      const engine::DemonstrationTask task =
          engine::read_task(std::string(SENSEI_ASSETS_DIR) + "/tasks/" + name + ".json", scene);
      out.push_back(straight_insertion(scene, task, waypoints));
    }
  }
  return out;
}

// Spearman's rank correlation of two equally long series (ties get their average rank); NaN when
// either is constant.
inline double rank_correlation(const std::vector<double>& a, const std::vector<double>& b) {
  auto ranks = [](const std::vector<double>& v) {
    std::vector<std::size_t> order(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(),
              [&](std::size_t x, std::size_t y) { return v[x] < v[y]; });
    std::vector<double> r(v.size());
    for (std::size_t i = 0; i < order.size();) {
      std::size_t j = i;
      while (j + 1 < order.size() && v[order[j + 1]] == v[order[i]]) ++j;
      for (std::size_t k = i; k <= j; ++k) r[order[k]] = 0.5 * (i + j);
      i = j + 1;
    }
    return r;
  };
  const std::vector<double> ra = ranks(a), rb = ranks(b);
  const double n = static_cast<double>(a.size());
  double ma = 0, mb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) ma += ra[i] / n, mb += rb[i] / n;
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sab += (ra[i] - ma) * (rb[i] - mb);
    saa += (ra[i] - ma) * (ra[i] - ma);
    sbb += (rb[i] - mb) * (rb[i] - mb);
  }
  return saa > 0 && sbb > 0 ? sab / std::sqrt(saa * sbb) : std::nan("");
}

}  // namespace sensei::bench
