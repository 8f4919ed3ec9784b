/// \file
/// \brief `sensei experiment`: plots drawn by PLplot, each written as PNG (pngcairo) and SVG.

#include <plplot/plstream.h>

#include "experiment_internal.hpp"

namespace sensei::app::experiment {
namespace {

// PLplot's colour map 0 entries, set one per colour used.
class Palette {
 public:
  explicit Palette(plstream& pls) : pls_(pls) { pls_.scmap0n(64); }
  // Selects an RGB colour in [0, 1] for what is drawn next.
  void use(double r, double g, double b) {
    const int i = next_++ % 60 + 2;
    pls_.scol0(i, static_cast<int>(255 * r), static_cast<int>(255 * g), static_cast<int>(255 * b));
    pls_.col0(i);
  }
  void use(const json& rgb) {
    use(rgb[0].get<double>(), rgb[1].get<double>(), rgb[2].get<double>());
  }
  void black() { pls_.col0(1); }

 private:
  plstream& pls_;
  int next_ = 0;
};

void rectangle(plstream& pls, double x0, double x1, double y0, double y1) {
  PLFLT x[] = {x0, x1, x1, x0}, y[] = {y0, y0, y1, y1};
  pls.fill(4, x, y);
}

void outline(plstream& pls, double x0, double x1, double y0, double y1) {
  PLFLT x[] = {x0, x1, x1, x0, x0}, y[] = {y0, y0, y1, y1, y0};
  pls.line(5, x, y);
}

// Groups of stacked per-class bars, the groups named below the axis, the bars "D", "1", "2", ...
// and a class and variant legend.
struct StackedBars {
  std::string title;
  std::vector<std::vector<std::vector<double>>> bars;  // [group][bar][class], S x m^3
  std::vector<std::string> group_names;
  bool vertical_names = false;      // the group names written upwards
  std::vector<std::string> labels;  // the classes, in the bars' order
  json colors;                      // class label -> colour
  std::vector<Variant> variants;    // the bars after "D", in order
};
void stacked_bars(plstream& pls, const StackedBars& chart) {
  const std::string& title = chart.title;
  const auto& bars = chart.bars;
  const std::vector<std::string>& group_names = chart.group_names;
  const bool vertical_names = chart.vertical_names;
  const std::vector<std::string>& labels = chart.labels;
  const json& colors = chart.colors;
  const std::vector<Variant>& variants = chart.variants;
  Palette palette(pls);
  double full = 1e-12;
  std::size_t per_group = 1;
  for (const auto& g : bars) {
    per_group = std::max(per_group, g.size());
    for (const auto& b : g) {
      double sum = 0.0;
      for (double v : b) sum += v;
      full = std::max(full, sum);
    }
  }
  const double slot = static_cast<double>(per_group) + 1.0;  // a bar's gap per group
  const double width = slot * static_cast<double>(bars.size());
  pls.adv(0);
  pls.vpor(0.11, 0.98, vertical_names ? 0.36 : 0.26, 0.9);
  pls.wind(0.0, width, 0.0, 1.05 * full);
  palette.black();
  pls.box("bc", 0.0, 0, "bcnstv", 0.0, 0);
  pls.mtex("t", 2.0, 0.5, 0.5, title.c_str());
  pls.mtex("l", 6.0, 0.5, 0.5, "S x m^3");
  pls.schr(0, 0.7);
  // Labels below the axis go through mtex (outside the window, where ptex would be clipped);
  // `at` is a world x.
  auto below = [&](double at, double disp, const std::string& text, bool vertical) {
    pls.mtex(vertical ? "bv" : "b", disp, at / width, vertical ? 1.0 : 0.5, text.c_str());
  };
  for (std::size_t g = 0; g < bars.size(); ++g) {
    const double x0 = slot * static_cast<double>(g) + 0.5;
    for (std::size_t b = 0; b < bars[g].size(); ++b) {
      double base = 0.0;
      const double x = x0 + static_cast<double>(b);
      for (std::size_t c = 0; c < labels.size(); ++c) {
        const double v = bars[g][b][c];
        if (v > 0) {
          palette.use(colors[labels[c]]);
          rectangle(pls, x + 0.08, x + 0.92, base, base + v);
        }
        base += v;
      }
      palette.black();
      outline(pls, x + 0.08, x + 0.92, 0.0, base);
      below(x + 0.5, 1.2, b == 0 ? "D" : std::to_string(b), false);
    }
    below(x0 + 0.5 * static_cast<double>(bars[g].size()), vertical_names ? 2.6 : 2.8,
          group_names[g], vertical_names);
  }
  // Legend: a square per class, then what the bars are.
  pls.schr(0, 0.8);
  pls.vpor(0.08, 0.98, 0.02, vertical_names ? 0.08 : 0.12);
  pls.wind(0.0, 1.0, 0.0, 1.0);
  double x = 0.0;
  for (const auto& c : labels) {
    palette.use(colors[c]);
    rectangle(pls, x, x + 0.015, 0.35, 0.75);
    palette.black();
    pls.ptex(x + 0.02, 0.45, 1.0, 0.0, 0.0, c.c_str());
    x += 0.06;
  }
  std::string legend = "D demonstration";
  for (std::size_t k = 0; k < variants.size(); ++k) {
    legend += ", " + std::to_string(k + 1) + " " + variants[k].label;
  }
  pls.ptex(x + 0.02, 0.45, 1.0, 0.0, 0.0, legend.c_str());
}

}  // namespace

Plot class_bar_plot(const json& header, const json& rows) {
  const auto variants = variants_of(header);
  const std::vector<std::string> labels = header["class_labels"];
  std::vector<std::vector<std::vector<double>>> bars;  // task, bar, class
  std::vector<std::string> names;
  for (const auto& d : header["demonstrations"]) {
    std::vector<std::vector<double>> task_bars;
    std::vector<double> dv;
    for (const auto& c : labels) dv.push_back(d["evaluation"]["class_cost"][c]);
    task_bars.push_back(dv);
    for (const auto& v : variants) {
      const auto solved = rows_of(rows, v.id, d["task"]);
      std::vector<double> pv;
      for (const auto& c : labels)
        pv.push_back(mean_std(column(solved, "class_cost_flat", c)).first);
      task_bars.push_back(pv);
    }
    bars.push_back(task_bars);
    const std::string name = d["task"];
    names.push_back(name.substr(name.find('-') + 1));
  }
  const json colors = header["class_colors"];
  const std::string title = "cost under the ground truth per class: D demonstration, then " +
                            std::to_string(variants.size()) + " planned mean(s)";
  const int width = std::max(760, 110 + 30 * static_cast<int>(bars.size() * (variants.size() + 2)));
  const StackedBars chart{title, bars, names, false, labels, colors, variants};
  return {"class_costs", width, 460, [chart](plstream& pls) { stacked_bars(pls, chart); }};
}

Plot cost_time_plot(const json& timing) {
  return {"cost_vs_time", 760, 440, [timing](plstream& pls) {
            Palette palette(pls);
            double tmax = 1e-9, cmin = 1e300, cmax = -1e300;
            std::vector<std::string> variant_ids;
            for (const auto& r : timing) {
              const std::string v = r["variant"];
              if (std::find(variant_ids.begin(), variant_ids.end(), v) == variant_ids.end())
                variant_ids.push_back(v);
              for (const auto& p : r["trace"]) {
                tmax = std::max(tmax, p[0].get<double>());
                cmin = std::min(cmin, p[1].get<double>());
                cmax = std::max(cmax, p[1].get<double>());
              }
              tmax = std::max(tmax, r["time_s"].get<double>());
            }
            if (cmin > cmax) cmin = 0.0, cmax = 1.0;
            if (cmax - cmin < 1e-12) cmax = cmin + 1.0;
            const double pad = 0.05 * (cmax - cmin);
            pls.env(0.0, tmax, cmin - pad, cmax + pad, 0, 0);
            pls.lab("planning time (s)", "best objective",
                    "RRT*'s best objective (planning sensitivities) against planning time");
            static const double kColours[4][3] = {
                {0.12, 0.31, 0.78}, {0.78, 0.12, 0.12}, {0.16, 0.59, 0.16}, {0.59, 0.16, 0.59}};
            for (const auto& r : timing) {
              const std::size_t k =
                  static_cast<std::size_t>(std::find(variant_ids.begin(), variant_ids.end(),
                                                     r["variant"].get<std::string>()) -
                                           variant_ids.begin());
              std::vector<PLFLT> x, y;
              for (const auto& p : r["trace"]) {
                if (!y.empty()) x.push_back(p[0].get<double>()), y.push_back(y.back());  // steps
                x.push_back(p[0].get<double>());
                y.push_back(p[1].get<double>());
              }
              if (x.empty()) continue;
              x.push_back(r["time_s"].get<double>());
              y.push_back(y.back());
              palette.use(kColours[k % 4][0], kColours[k % 4][1], kColours[k % 4][2]);
              pls.line(static_cast<PLINT>(x.size()), x.data(), y.data());
            }
            for (std::size_t k = 0; k < variant_ids.size(); ++k) {
              palette.use(kColours[k % 4][0], kColours[k % 4][1], kColours[k % 4][2]);
              pls.mtex("t", 0.6, 0.02 + 0.2 * static_cast<double>(k), 0.0,
                       ("- " + variant_ids[k]).c_str());
            }
          }};
}

Plot active_plot(const json& header, const json& rows) {
  const ActiveSummary s = summarise_active(header, rows);
  return {"active", 980, 440, [s, header](plstream& pls) {
            Palette palette(pls);
            // Left: demonstrations per trial. The axis spans at least [objects - 1, adjacent
            // pairs], the possible counts.
            pls.adv(0);
            pls.vpor(0.07, 0.42, 0.15, 0.88);
            int lo = static_cast<int>(header["objects"].size()) - 1;
            int hi = header["adjacent_pairs"].get<int>();
            int most = 1;
            for (const auto& [n, k] : s.histogram) {
              lo = std::min(lo, n), hi = std::max(hi, n), most = std::max(most, k);
            }
            pls.wind(lo - 0.6, hi + 0.6, 0.0, 1.1 * most);
            palette.black();
            pls.box("bcnt", 1.0, 0, "bcnstv", 0.0, 0);
            pls.lab("demonstrations", "trials", "demonstrations per trial");
            for (const auto& [n, k] : s.histogram) {
              palette.use(0.16, 0.47, 0.78);
              rectangle(pls, n - 0.4, n + 0.4, 0.0, k);
              palette.black();
              pls.ptex(n, k + 0.03 * most, 1.0, 0.0, 0.5, std::to_string(k).c_str());
            }
            // Right: recovered S per object on a log axis.
            double vmin = 1e300, vmax = -1e300;
            for (std::size_t i = 0; i < s.values.size(); ++i) {
              const double truth = header["objects"][i]["truth"];
              vmin = std::min(vmin, truth), vmax = std::max(vmax, truth);
              for (double v : s.values[i]) vmin = std::min(vmin, v), vmax = std::max(vmax, v);
            }
            const double l0 = std::floor(std::log10(vmin)), l1 = std::ceil(std::log10(vmax) + 1e-9);
            const std::size_t n = s.values.size();
            pls.vpor(0.52, 0.98, 0.15, 0.88);
            pls.wind(-0.5, static_cast<double>(n) - 0.5, l0, std::max(l1, l0 + 1));
            palette.black();
            pls.box("bc", 0.0, 0, "bcnstvl", 0.0, 0);
            pls.lab("", "S", "recovered S per object: mean +- std, dots trials, black truth");
            pls.schr(0, 0.8);
            for (std::size_t i = 0; i < n; ++i) {
              const json& o = header["objects"][i];
              const double x = static_cast<double>(i);
              const auto& v = s.values[i];
              if (!v.empty()) {
                const auto [mean, sd] = mean_std(v);
                palette.use(header["class_colors"][o["class"].get<std::string>()]);
                rectangle(pls, x - 0.25, x + 0.25, l0, std::log10(mean));
                palette.black();
                const double top = std::log10(mean + sd);
                const double bottom = std::log10(std::max(mean - sd, std::pow(10.0, l0)));
                pls.join(x, bottom, x, top);
                pls.join(x - 0.08, top, x + 0.08, top);
                pls.join(x - 0.08, bottom, x + 0.08, bottom);
                std::vector<PLFLT> px(v.size(), x + 0.33), py;
                for (double value : v) py.push_back(std::log10(value));
                pls.poin(static_cast<PLINT>(px.size()), px.data(), py.data(), 17);
              }
              palette.black();
              pls.width(2.0);
              const double t = std::log10(o["truth"].get<double>());
              pls.join(x - 0.35, t, x + 0.35, t);
              pls.width(1.0);
              pls.mtex("b", 1.2, (x + 0.5) / static_cast<double>(n), 0.5,
                       (o["name"].get<std::string>() + (v.empty() ? " (-)" : "")).c_str());
            }
          }};
}

Plot generalize_bar_plot(const json& header, const json& rows) {
  const auto variants = variants_of(header);
  const std::vector<std::string> labels = header["class_labels"];
  std::vector<std::vector<std::vector<double>>> bars;
  std::vector<std::string> names;
  for (const auto& d : header["demonstrations"]) {
    for (const auto& sc : header["scenarios"]) {
      std::vector<std::vector<double>> group;
      std::vector<double> dv;
      for (const auto& c : labels) dv.push_back(d["evaluation"]["class_cost"][c]);
      group.push_back(dv);
      for (const auto& v : variants) {
        const auto solved = scenario_rows(rows, v.id, d["task"], sc["id"], true);
        std::vector<double> pv;
        for (const auto& c : labels)
          pv.push_back(mean_std(column(solved, "class_cost_flat", c)).first);
        group.push_back(pv);
      }
      bars.push_back(group);
      const std::string name = d["task"].get<std::string>();
      names.push_back(name.substr(name.find('-') + 1) + " " + sc["id"].get<std::string>());
    }
  }
  const json colors = header["class_colors"];
  const int width = std::max(760, 110 + 22 * static_cast<int>(bars.size() * (variants.size() + 2)));
  const StackedBars chart{"cost under the ground truth per class, per task and scenario",
                          bars,
                          names,
                          true,
                          labels,
                          colors,
                          variants};
  return {"class_costs", width, 520, [chart](plstream& pls) { stacked_bars(pls, chart); }};
}

}  // namespace sensei::app::experiment
