#include "sensei/app/method/uncertainty.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

#include "sensei/app/number_format.hpp"
#include "sensei/engine/error.hpp"
#include "sensei/engine/json_reader.hpp"

namespace sensei::app::method {
namespace {

using nlohmann::json;

json interval_json(const std::optional<learning::Interval>& interval) {
  if (!interval) return nullptr;
  return json::array({interval->low, interval->high});
}

json name_pairs(const std::vector<std::pair<int, int>>& pairs, const engine::Scene& scene) {
  json out = json::array();
  for (const auto& [a, b] : pairs) out.push_back({scene.objects[a].name, scene.objects[b].name});
  return out;
}

}  // namespace

json uncertainty_json(const learning::BootstrapResult& result,
                      const learning::BootstrapSettings& settings, const engine::Scene& scene) {
  json objects = json::object();
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const learning::ObjectSpread& o = result.objects[i];
    objects[scene.objects[i].name] = {
        {"value", interval_json(o.value)}, {"ratio", interval_json(o.ratio)},
        {"at_lower", o.at_lower},          {"at_upper", o.at_upper},
        {"near_bound", o.near_bound},      {"draws_with_value", o.draws_with_value}};
  }
  json below = json::object();
  for (std::size_t a = 0; a < scene.objects.size(); ++a) {
    json row = json::object();
    for (std::size_t b = 0; b < scene.objects.size(); ++b) {
      if (a != b) row[scene.objects[b].name] = result.below[a][b];
    }
    below[scene.objects[a].name] = row;
  }
  json draws = json::array();
  for (const auto& draw : result.values) {
    json d = json::object();
    for (std::size_t i = 0; i < scene.objects.size(); ++i)
      d[scene.objects[i].name] = draw[i] ? json(*draw[i]) : json(nullptr);
    draws.push_back(d);
  }
  return {{"method", learning::method_name(settings.method)},
          {"level", settings.level},
          {"draws", settings.draws},
          {"seed", settings.seed},
          {"resampling",
           settings.resample_samples ? "demonstrations, then samples of each" : "demonstrations"},
          {"reference",
           result.reference >= 0 ? json(scene.objects[result.reference].name) : json(nullptr)},
          {"objects", objects},
          {"separated", name_pairs(result.separated, scene)},
          {"not_separated", name_pairs(result.not_separated, scene)},
          {"order_not_supported", name_pairs(result.order_not_supported, scene)},
          {"below", below},
          {"draw_values", draws}};
}

std::vector<double> quantile_planning_sensitivities(const std::string& file,
                                                    const engine::Scene& scene, double q) {
  const json document = engine::JsonReader::parse_file(file);
  const engine::JsonReader root(document, file);
  root.expect_format("sensei-sensitivities", 1);
  const auto block = root.maybe("uncertainty");
  if (!block) {
    root.fail(
        "no \"uncertainty\" block: learn the values with --bootstrap N (N >= 2) to plan at "
        "a quantile");
  }
  const std::size_t n = scene.objects.size();
  learning::RecoveryResult point;
  point.sensitivities.assign(n, std::nullopt);
  const auto values = root.at("sensitivities");
  for (std::size_t i = 0; i < n; ++i) {
    if (auto v = values.maybe(scene.objects[i].name)) point.sensitivities[i] = v->positive_number();
  }
  learning::BootstrapResult result;
  result.objects.resize(n);
  for (const auto& draw : block->at("draw_values").array(2)) {
    if (!draw.json().is_object()) draw.fail("expected an object of name -> number or null");
    std::vector<std::optional<double>> d(n);
    for (auto it = draw.json().begin(); it != draw.json().end(); ++it) {
      const int index = scene.object_index(it.key());
      if (index < 0) draw.at(it.key()).fail("scene \"" + scene.name + "\" has no such object");
      if (!it.value().is_null()) d[index] = draw.at(it.key()).positive_number();
    }
    result.values.push_back(std::move(d));
  }
  const auto quantiles = learning::quantile_values(result, point, q);
  std::vector<double> out;
  for (std::size_t i = 0; i < n; ++i) {
    if (!quantiles[i]) {
      throw engine::InputError(file, "sensitivities." + scene.objects[i].name,
                               "no value at this quantile; planning needs one per object");
    }
    out.push_back(*quantiles[i]);
  }
  return out;
}

}  // namespace sensei::app::method
