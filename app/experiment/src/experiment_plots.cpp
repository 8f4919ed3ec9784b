/// \file
/// \brief `sensei experiment`: plots drawn with OpenCV.

#include "sensei/app/experiment/experiment.hpp"

namespace sensei::app::experiment {

// ---------------------------------------------------------------------------------------------
// Plots (OpenCV drawing).

cv::Scalar bgr(const json& rgb) {
  return cv::Scalar(255.0 * rgb[2].get<double>(), 255.0 * rgb[1].get<double>(),
                    255.0 * rgb[0].get<double>());
}

void text(cv::Mat& m, const std::string& s, cv::Point at, double scale) {
  cv::putText(m, s, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
}

// Per task: one group of bars per row (demonstration, then each variant's mean), stacked by class.
cv::Mat class_bar_plot(const json& header, const json& rows) {
  const auto variants = variants_of(header);
  std::vector<std::string> labels = header["class_labels"];
  const json& colors = header["class_colors"];
  const auto& demos = header["demonstrations"];
  const int bar = 26, gap = 14, group = static_cast<int>(variants.size() + 1) * bar + gap;
  const int left = 70, top = 40, height = 300;
  const int width = left + static_cast<int>(demos.size()) * group + 40;
  cv::Mat m(top + height + 90, std::max(width, 760), CV_8UC3, cv::Scalar(255, 255, 255));
  double full = 1e-12;
  std::vector<std::vector<std::vector<double>>> values;  // task, bar, class
  for (const auto& d : demos) {
    std::vector<std::vector<double>> task_values;
    std::vector<double> dv;
    for (const auto& c : labels) dv.push_back(d["evaluation"]["class_cost"][c]);
    task_values.push_back(dv);
    for (const auto& v : variants) {
      const auto solved = rows_of(rows, v.id, d["task"]);
      std::vector<double> pv;
      for (const auto& c : labels)
        pv.push_back(mean_std(column(solved, "class_cost_flat", c)).first);
      task_values.push_back(pv);
    }
    for (const auto& b : task_values) {
      double s = 0.0;
      for (double x : b) s += x;
      full = std::max(full, s);
    }
    values.push_back(task_values);
  }
  text(m,
       "cost under the ground truth per class (S x m^3): bar 1 demonstration, then " +
           std::to_string(variants.size()) + " planned mean(s)",
       {10, 20});
  cv::line(m, {left, top + height}, {m.cols - 10, top + height}, cv::Scalar(0, 0, 0));
  cv::line(m, {left, top}, {left, top + height}, cv::Scalar(0, 0, 0));
  text(m, format_number(full), {5, top + 5});
  text(m, "0", {50, top + height});
  for (std::size_t t = 0; t < values.size(); ++t) {
    const int x0 = left + 10 + static_cast<int>(t) * group;
    for (std::size_t b = 0; b < values[t].size(); ++b) {
      double base = 0.0;
      const int x = x0 + static_cast<int>(b) * bar;
      for (std::size_t c = 0; c < labels.size(); ++c) {
        const double v = values[t][b][c];
        const int y1 = top + height - static_cast<int>(std::lround(height * base / full));
        const int y2 = top + height - static_cast<int>(std::lround(height * (base + v) / full));
        if (y1 > y2) {
          cv::rectangle(m, {x + 2, y2}, {x + bar - 3, y1}, bgr(colors[labels[c]]), cv::FILLED);
        }
        base += v;
      }
      cv::rectangle(m, {x + 2, top + height - static_cast<int>(std::lround(height * base / full))},
                    {x + bar - 3, top + height},
                    b == 0 ? cv::Scalar(0, 0, 0) : cv::Scalar(90, 90, 90), 1);
      text(m, b == 0 ? "D" : std::to_string(b), {x + 8, top + height + 16}, 0.4);
    }
    const std::string name = demos[t]["task"];
    text(m, name.substr(name.find('-') + 1), {x0, top + height + 34}, 0.38);
  }
  int x = left;
  for (const auto& c : labels) {
    cv::rectangle(m, {x, top + height + 52}, {x + 14, top + height + 66}, bgr(colors[c]),
                  cv::FILLED);
    text(m, c, {x + 18, top + height + 64});
    x += 50;
  }
  int y = top + height + 84;
  std::string legend = "D demonstration";
  for (std::size_t k = 0; k < variants.size(); ++k) {
    legend += ", " + std::to_string(k + 1) + " " + variants[k].label;
  }
  text(m, legend, {left, y}, 0.38);
  return m;
}

// RRT*'s best objective against planning time, one polyline per trial, one colour per variant.
cv::Mat cost_time_plot(const json& timing) {
  const int left = 80, top = 40, w = 560, h = 300;
  cv::Mat m(top + h + 60, left + w + 30, CV_8UC3, cv::Scalar(255, 255, 255));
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
  text(m, "RRT* best objective (planning sensitivities) against planning time (s)", {10, 20});
  cv::rectangle(m, {left, top}, {left + w, top + h}, cv::Scalar(0, 0, 0));
  text(m, format_number(cmax), {5, top + 5});
  text(m, format_number(cmin), {5, top + h});
  text(m, "0", {left, top + h + 16});
  text(m, format_number(tmax) + " s", {left + w - 50, top + h + 16});
  const cv::Scalar palette[] = {{200, 80, 30}, {30, 30, 200}, {40, 150, 40}, {150, 40, 150}};
  for (const auto& r : timing) {
    const std::string v = r["variant"];
    const std::size_t k = static_cast<std::size_t>(
        std::find(variant_ids.begin(), variant_ids.end(), v) - variant_ids.begin());
    std::vector<cv::Point> pts;
    double last = 0.0;
    for (const auto& p : r["trace"]) {
      const int x = left + static_cast<int>(std::lround(w * p[0].get<double>() / tmax));
      const int y =
          top + h - static_cast<int>(std::lround(h * (p[1].get<double>() - cmin) / (cmax - cmin)));
      if (!pts.empty()) pts.emplace_back(x, pts.back().y);  // step function
      pts.emplace_back(x, y);
      last = p[1];
    }
    if (!pts.empty()) {
      const int xe = left + static_cast<int>(std::lround(w * r["time_s"].get<double>() / tmax));
      pts.emplace_back(xe, pts.back().y);
      cv::polylines(m, pts, false, palette[k % 4], 1, cv::LINE_AA);
    }
    (void)last;
  }
  for (std::size_t k = 0; k < variant_ids.size(); ++k) {
    const int x = left + static_cast<int>(k) * 140;
    cv::line(m, {x, top + h + 40}, {x + 20, top + h + 40}, palette[k % 4], 2);
    text(m, variant_ids[k], {x + 24, top + h + 44});
  }
  return m;
}

// Left: histogram of demonstration counts; right: per object the recovered S (mean, +-std as a
// whisker, every trial's value as a dot) on a log axis, the truth as a black tick.
cv::Mat active_plot(const json& header, const json& rows) {
  const ActiveSummary s = summarise_active(header, rows);
  const int h = 300, top = 50, left = 60;
  cv::Mat m(top + h + 70, 980, CV_8UC3, cv::Scalar(255, 255, 255));
  // Histogram.
  text(m, "demonstrations per trial", {left, 25}, 0.5);
  const int w1 = 330;
  cv::rectangle(m, {left, top}, {left + w1, top + h}, cv::Scalar(0, 0, 0));
  if (!s.histogram.empty()) {
    // The axis spans at least [objects - 1, adjacent pairs], the possible counts.
    const int lo =
        std::min(s.histogram.begin()->first, static_cast<int>(header["objects"].size()) - 1);
    const int hi = std::max(s.histogram.rbegin()->first, header["adjacent_pairs"].get<int>());
    int most = 1;
    for (const auto& [n, k] : s.histogram) most = std::max(most, k);
    const int bins = hi - lo + 1, bw = std::max(8, w1 / (bins + 1));
    for (int n = lo; n <= hi; ++n) {
      const int k = s.histogram.count(n) ? s.histogram.at(n) : 0;
      const int x = left + (n - lo) * bw + bw / 2;
      const int y = top + h - h * k / most;
      if (k > 0)
        cv::rectangle(m, {x + 2, y}, {x + bw - 3, top + h}, cv::Scalar(200, 120, 40), cv::FILLED);
      text(m, std::to_string(n), {x + bw / 2 - 6, top + h + 18}, 0.42);
      if (k > 0) text(m, std::to_string(k), {x + bw / 2 - 5, y - 4}, 0.4);
    }
  }
  text(m, "count", {left + w1 / 2 - 20, top + h + 40}, 0.42);
  // Sensitivities on a log axis.
  const int x0 = 470, w2 = 470;
  double vmin = 1e300, vmax = -1e300;
  for (std::size_t i = 0; i < s.values.size(); ++i) {
    const double truth = header["objects"][i]["truth"];
    vmin = std::min(vmin, truth);
    vmax = std::max(vmax, truth);
    for (double v : s.values[i]) vmin = std::min(vmin, v), vmax = std::max(vmax, v);
  }
  const double l0 = std::floor(std::log10(vmin)), l1 = std::ceil(std::log10(vmax)) + 1e-9;
  auto y_of = [&](double v) {
    const double l = std::log10(std::max(v, 1e-300));
    return top + h - static_cast<int>(std::lround(h * (l - l0) / std::max(l1 - l0, 1e-9)));
  };
  text(m, "recovered S per object (log axis): mean +- std, dots = trials, black = truth",
       {x0 - 30, 25}, 0.42);
  cv::rectangle(m, {x0, top}, {x0 + w2, top + h}, cv::Scalar(0, 0, 0));
  for (double l = l0; l <= l1; l += 1.0) {
    const int y = y_of(std::pow(10.0, l));
    cv::line(m, {x0, y}, {x0 + w2, y}, cv::Scalar(220, 220, 220), 1);
    text(m, format_number(std::pow(10.0, l)), {x0 - 45, y + 5}, 0.38);
  }
  const std::size_t n = s.values.size();
  const int slot = w2 / static_cast<int>(std::max<std::size_t>(n, 1));
  for (std::size_t i = 0; i < n; ++i) {
    const json& o = header["objects"][i];
    const int cx = x0 + static_cast<int>(i) * slot + slot / 2;
    const cv::Scalar color = bgr(header["class_colors"][o["class"].get<std::string>()]);
    const auto& v = s.values[i];
    if (!v.empty()) {
      const auto [mean, sd] = mean_std(v);
      const int ym = y_of(mean);
      cv::rectangle(m, {cx - slot / 4, ym}, {cx + slot / 4, top + h}, color, cv::FILLED);
      const int ya = y_of(mean + sd), yb = y_of(std::max(mean - sd, std::pow(10.0, l0)));
      cv::line(m, {cx, ya}, {cx, yb}, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
      cv::line(m, {cx - 5, ya}, {cx + 5, ya}, cv::Scalar(0, 0, 0), 1);
      cv::line(m, {cx - 5, yb}, {cx + 5, yb}, cv::Scalar(0, 0, 0), 1);
      for (double x : v)
        cv::circle(m, {cx + slot / 3, y_of(x)}, 2, cv::Scalar(60, 60, 60), cv::FILLED);
    }
    const int yt = y_of(o["truth"].get<double>());
    cv::line(m, {cx - slot / 3, yt}, {cx + slot / 3, yt}, cv::Scalar(0, 0, 0), 2);
    text(m, o["name"].get<std::string>() + (v.empty() ? " (-)" : ""), {cx - 12, top + h + 18},
         0.42);
  }
  return m;
}

// Per task and scenario one group of stacked per-class bars: the demonstration, then each
// variant's mean over solved trials.
cv::Mat generalize_bar_plot(const json& header, const json& rows) {
  const auto variants = variants_of(header);
  std::vector<std::string> labels = header["class_labels"];
  const json& colors = header["class_colors"];
  struct Group {
    std::string name;
    std::vector<std::vector<double>> bars;
  };
  std::vector<Group> groups;
  double full = 1e-12;
  for (const auto& d : header["demonstrations"]) {
    for (const auto& sc : header["scenarios"]) {
      Group g;
      g.name = d["task"].get<std::string>() + " " + sc["id"].get<std::string>();
      std::vector<double> dv;
      for (const auto& c : labels) dv.push_back(d["evaluation"]["class_cost"][c]);
      g.bars.push_back(dv);
      for (const auto& v : variants) {
        const auto solved = scenario_rows(rows, v.id, d["task"], sc["id"], true);
        std::vector<double> pv;
        for (const auto& c : labels)
          pv.push_back(mean_std(column(solved, "class_cost_flat", c)).first);
        g.bars.push_back(pv);
      }
      for (const auto& b : g.bars) {
        double s = 0.0;
        for (double x : b) s += x;
        full = std::max(full, s);
      }
      groups.push_back(g);
    }
  }
  const int bar = 18, gap = 12, group = static_cast<int>(variants.size() + 1) * bar + gap;
  const int left = 70, top = 40, height = 300;
  const int width = left + static_cast<int>(groups.size()) * group + 40;
  cv::Mat m(top + height + 185, std::max(width, 760), CV_8UC3, cv::Scalar(255, 255, 255));
  text(m, "cost under the ground truth per class (S x m^3), scale 0 .. " + format_number(full),
       {10, 22});
  for (std::size_t gi = 0; gi < groups.size(); ++gi) {
    const int x0 = left + 10 + static_cast<int>(gi) * group;
    for (std::size_t b = 0; b < groups[gi].bars.size(); ++b) {
      double base = 0.0;
      const int x = x0 + static_cast<int>(b) * bar;
      for (std::size_t c = 0; c < labels.size(); ++c) {
        const double v = groups[gi].bars[b][c];
        const int y1 = top + height - static_cast<int>(std::lround(height * base / full));
        const int y2 = top + height - static_cast<int>(std::lround(height * (base + v) / full));
        if (y1 > y2)
          cv::rectangle(m, {x + 1, y2}, {x + bar - 2, y1}, bgr(colors[labels[c]]), cv::FILLED);
        base += v;
      }
      cv::rectangle(m, {x + 1, top + height - static_cast<int>(std::lround(height * base / full))},
                    {x + bar - 2, top + height},
                    b == 0 ? cv::Scalar(0, 0, 0) : cv::Scalar(90, 90, 90), 1);
      text(m, b == 0 ? "D" : std::to_string(b), {x + 4, top + height + 14}, 0.35);
    }
    // The group's name, rotated: drawn into a strip and turned.
    cv::Mat strip(16, 130, CV_8UC3, cv::Scalar(255, 255, 255));
    cv::putText(strip, groups[gi].name.substr(groups[gi].name.find('-') + 1), {0, 12},
                cv::FONT_HERSHEY_SIMPLEX, 0.32, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    cv::Mat turned;
    cv::rotate(strip, turned, cv::ROTATE_90_COUNTERCLOCKWISE);
    const int tx = x0 + group / 2 - 8, ty = top + height + 20;
    if (tx + turned.cols <= m.cols && ty + turned.rows <= m.rows)
      turned.copyTo(m(cv::Rect(tx, ty, turned.cols, turned.rows)));
  }
  int x = left;
  const int ly = top + height + 170;
  for (const auto& c : labels) {
    cv::rectangle(m, {x, ly - 12}, {x + 14, ly + 2}, bgr(colors[c]), cv::FILLED);
    text(m, c, {x + 18, ly});
    x += 50;
  }
  std::string legend = "D demonstration";
  for (std::size_t k = 0; k < variants.size(); ++k)
    legend += ", " + std::to_string(k + 1) + " " + variants[k].label;
  text(m, legend, {x + 10, ly}, 0.38);
  return m;
}

}  // namespace sensei::app::experiment
