#include "sensei/app/pipeline/uncertainty.hpp"

#include <plplot/plstream.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

#include "sensei/app/number_format.hpp"
#include "sensei/app/plot.hpp"
#include "sensei/engine/error.hpp"
#include "sensei/engine/json_reader.hpp"

namespace sensei::app::pipeline {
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

std::string number(double x) {
  return format_number(x, "%.4g");
}

std::string interval_text(const json& interval) {
  if (interval.is_null()) return "-";
  return "[" + number(interval[0].get<double>()) + ", " + number(interval[1].get<double>()) + "]";
}

std::string percent(double share) {
  return format_number(100 * share, "%.3g") + " %";
}

// The value interval of `object` (an entry of `objects`) with the shares of its draws at the
// bounds: "[0.1, 1000] (40 % at the lower bound, 30 % at the upper)".
std::string value_text(const json& object) {
  std::string out = interval_text(object["value"]);
  const double lower = object["at_lower"].get<double>(), upper = object["at_upper"].get<double>();
  if (lower > 0.0 && upper > 0.0) {
    out += " (" + percent(lower) + " at the lower bound, " + percent(upper) + " at the upper)";
  } else if (lower > 0.0) {
    out += " (" + percent(lower) + " at the lower bound)";
  } else if (upper > 0.0) {
    out += " (" + percent(upper) + " at the upper bound)";
  }
  return out;
}

// "B2 < C2 (60 %), ..." for the `order_not_supported` pairs: the order `sensitivities` give and
// the share of the draws holding it (`below`); "none" when there are none.
std::string unsupported_text(const json& uncertainty, const json& sensitivities) {
  const json& pairs = uncertainty["order_not_supported"];
  if (pairs.empty()) return "none";
  std::string out;
  for (const auto& p : pairs) {
    std::string a = p[0].get<std::string>(), b = p[1].get<std::string>();
    if (sensitivities[a].get<double>() > sensitivities[b].get<double>()) std::swap(a, b);
    if (!out.empty()) out += ", ";
    out += a + " < " + b + " (" + percent(uncertainty["below"][a][b].get<double>()) + ")";
  }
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

std::string uncertainty_text(const json& uncertainty, const json& sensitivities,
                             const std::vector<std::string>& order) {
  std::ostringstream s;
  const std::string reference = uncertainty["reference"].is_null()
                                    ? std::string("-")
                                    : uncertainty["reference"].get<std::string>();
  s << number(100 * uncertainty["level"].get<double>()) << " % intervals ("
    << uncertainty["draws"].get<int>() << " bootstrap draws, "
    << uncertainty["method"].get<std::string>() << "); ratio to " << reference << ":\n";
  for (const std::string& name : order) {
    const json& o = uncertainty["objects"][name];
    s << "  " << name << "  "
      << (sensitivities.contains(name) ? number(sensitivities[name].get<double>()) : "-") << "  "
      << value_text(o) << "  ratio " << interval_text(o["ratio"]) << "\n";
  }
  s << "not separated by the data:";
  if (uncertainty["not_separated"].empty()) s << " none";
  for (const auto& p : uncertainty["not_separated"])
    s << " " << p[0].get<std::string>() << "-" << p[1].get<std::string>();
  s << "\n";
  if (uncertainty.contains("order_not_supported")) {
    s << "order held in fewer than " << percent(uncertainty["level"].get<double>())
      << " of the draws: " << unsupported_text(uncertainty, sensitivities) << "\n";
  }
  return s.str();
}

std::string uncertainty_markdown(const json& uncertainty, const json& sensitivities,
                                 const std::vector<std::string>& order,
                                 const std::string& picture) {
  std::ostringstream md;
  const std::string reference = uncertainty["reference"].is_null()
                                    ? std::string("-")
                                    : uncertainty["reference"].get<std::string>();
  md << "## How sure are the values\n\n"
     << number(100 * uncertainty["level"].get<double>()) << " % intervals from "
     << uncertainty["draws"].get<int>()
     << " bootstrap draws (resampling: " << uncertainty["resampling"].get<std::string>() << "; "
     << uncertainty["method"].get<std::string>()
     << " intervals on the log scale). Values are identified only up to scale, so each is also "
        "given as a ratio to the most sensitive object, "
     << reference << ".\n\n"
     << "| object | value | interval (draws at a bound) | ratio to " << reference
     << " |\n|---|---|---|---|\n";
  for (const std::string& name : order) {
    const json& o = uncertainty["objects"][name];
    md << "| " << name << " | "
       << (sensitivities.contains(name) ? number(sensitivities[name].get<double>()) : "-") << " | "
       << value_text(o) << " | " << interval_text(o["ratio"]) << " |\n";
  }
  md << "\nNot separated by the data (ratio intervals overlap, or the order holds in fewer than "
     << percent(uncertainty["level"].get<double>()) << " of the draws):";
  if (uncertainty["not_separated"].empty()) md << " none";
  bool first = true;
  for (const auto& p : uncertainty["not_separated"]) {
    md << (first ? " " : ", ") << p[0].get<std::string>() << " and " << p[1].get<std::string>();
    first = false;
  }
  md << ".\n\n";
  if (uncertainty.contains("order_not_supported")) {
    md << "Order held in fewer than " << percent(uncertainty["level"].get<double>())
       << " of the draws (the learned order, the share of the draws holding it): "
       << unsupported_text(uncertainty, sensitivities) << ".\n\n";
  }
  if (!picture.empty()) md << "![ratio intervals](" << picture << ")\n\n";
  return md.str();
}

void write_uncertainty_plot(const std::string& dir, const std::string& name,
                            const json& uncertainty, const json& sensitivities,
                            const engine::Scene& scene) {
  struct Bar {
    std::string name;
    double low, high, point;
    Eigen::Vector3f color;
  };
  std::vector<Bar> bars;
  const std::string reference = uncertainty["reference"].is_null()
                                    ? std::string()
                                    : uncertainty["reference"].get<std::string>();
  const double ref_value =
      sensitivities.contains(reference) ? sensitivities[reference].get<double>() : 1.0;
  for (const auto& object : scene.objects) {
    const json& o = uncertainty["objects"][object.name];
    if (o["ratio"].is_null() || !sensitivities.contains(object.name)) continue;
    bars.push_back({object.name, o["ratio"][0].get<double>(), o["ratio"][1].get<double>(),
                    sensitivities[object.name].get<double>() / ref_value, object.color});
  }
  Plot plot;
  plot.name = name;
  plot.width = 640;
  plot.height = 400;
  plot.draw = [bars, reference, uncertainty](plstream& pls) {
    double lo = 0.0, hi = 0.0;
    bool any = false;
    for (const auto& b : bars) {
      const double l = std::log10(std::max(b.low, 1e-12)), h = std::log10(std::max(b.high, 1e-12));
      lo = any ? std::min(lo, l) : l;
      hi = any ? std::max(hi, h) : h;
      any = true;
    }
    if (!any) lo = -1, hi = 1;
    if (hi - lo < 1.0) lo -= 0.5, hi += 0.5;
    const double pad = 0.08 * (hi - lo);
    pls.adv(0);
    pls.vpor(0.14, 0.96, 0.14, 0.88);
    pls.wind(-0.5, static_cast<double>(bars.size()) - 0.5, lo - pad, hi + pad);
    pls.col0(1);
    pls.box("bc", 0.0, 0, "bcnstvl", 0.0, 0);
    const std::string title = format_number(100 * uncertainty["level"].get<double>(), "%.3g") +
                              " % intervals of S / S(" + reference + "), dot: the learned value";
    pls.lab("", ("S / S(" + reference + ")").c_str(), title.c_str());
    pls.scmap0n(64);
    for (std::size_t k = 0; k < bars.size(); ++k) {
      const Bar& b = bars[k];
      const int colour = static_cast<int>(k % 60) + 2;
      pls.scol0(colour, static_cast<int>(255 * b.color.x()), static_cast<int>(255 * b.color.y()),
                static_cast<int>(255 * b.color.z()));
      const double x = static_cast<double>(k);
      const double y0 = std::log10(std::max(b.low, 1e-12)),
                   y1 = std::log10(std::max(b.high, 1e-12));
      PLFLT rx[] = {x - 0.25, x + 0.25, x + 0.25, x - 0.25};
      PLFLT ry[] = {y0, y0, std::max(y1, y0 + 0.004 * (hi - lo)),
                    std::max(y1, y0 + 0.004 * (hi - lo))};
      pls.col0(colour);
      pls.fill(4, rx, ry);
      pls.col0(1);
      PLFLT px[] = {x}, py[] = {std::log10(std::max(b.point, 1e-12))};
      pls.poin(1, px, py, 17);
      pls.mtex("b", 1.2, (x + 0.5) / static_cast<double>(bars.size()), 0.5, b.name.c_str());
    }
  };
  write_plot(dir, plot);
}

}  // namespace sensei::app::pipeline
