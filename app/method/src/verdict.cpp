#include "sensei/app/method/verdict.hpp"

#include <algorithm>
#include <cmath>

#include "sensei/app/number_format.hpp"

namespace sensei::app::method {

std::vector<std::string> answers_against_truth(const engine::Scene& scene,
                                               const std::vector<double>& truth,
                                               const std::vector<NamedAnswer>& answers,
                                               double tie_tolerance) {
  std::vector<std::string> out;
  for (const NamedAnswer& a : answers) {
    const int less = scene.object_index(a.less), more = scene.object_index(a.more);
    if (less < 0 || more < 0) {
      out.push_back(a.label + " (an object the scene lacks)");
      continue;
    }
    const double s_less = truth[static_cast<std::size_t>(less)];
    const double s_more = truth[static_cast<std::size_t>(more)];
    const bool agrees = a.tie ? std::abs(s_less - s_more) <=
                                    tie_tolerance * std::max(std::abs(s_less), std::abs(s_more))
                              : s_less < s_more;
    if (!agrees) {
      out.push_back(a.label + " (truth " + format_number(s_less, "%.4g") + " and " +
                    format_number(s_more, "%.4g") + ")");
    }
  }
  return out;
}

std::vector<std::string> order_against_truth(const engine::Scene& scene,
                                             const std::vector<double>& truth,
                                             const std::vector<std::optional<double>>& learned,
                                             std::size_t limit) {
  std::vector<std::string> out;
  std::size_t found = 0;
  auto add = [&](std::string line) {
    if (found++ < limit) out.push_back(std::move(line));
  };
  const std::size_t n = scene.objects.size();
  for (std::size_t i = 0; i < n; ++i)
    if (!learned[i]) add(scene.objects[i].name + " not identified");
  for (std::size_t hi = 0; hi < n; ++hi) {
    for (std::size_t lo = 0; lo < n; ++lo) {
      if (!(truth[lo] < truth[hi]) || !learned[lo] || !learned[hi]) continue;
      if (*learned[lo] < *learned[hi]) continue;
      add(scene.objects[hi].name + " " + format_number(*learned[hi], "%.4g") + " not above " +
          scene.objects[lo].name + " " + format_number(*learned[lo], "%.4g") + " (truth " +
          format_number(truth[hi], "%.4g") + " > " + format_number(truth[lo], "%.4g") + ")");
    }
  }
  if (found > limit) out.push_back("... and " + std::to_string(found - limit) + " more");
  return out;
}

}  // namespace sensei::app::method
