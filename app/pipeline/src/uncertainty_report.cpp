#include "sensei/app/pipeline/uncertainty_report.hpp"

#include <plplot/plstream.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

#include "sensei/app/number_format.hpp"
#include "sensei/app/plot.hpp"

namespace sensei::app::pipeline {
namespace {

using nlohmann::json;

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
