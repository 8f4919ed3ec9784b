#include "experiment_command.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <set>
#include <sstream>
#include <tuple>

#include "active_command.hpp"
#include "assets.hpp"
#include "cli.hpp"
#include "compare_command.hpp"
#include "experts.hpp"
#include "input_device.hpp"
#include "learn_command.hpp"
#include "recording.hpp"
#include "render_options.hpp"
#include "sensei/app/version.hpp"
#include "sensei/engine/error.hpp"
#include "sensei/engine/json_reader.hpp"
#include "sensei/engine/path.hpp"
#include "sensei/engine/scene_loader.hpp"
#include "sensei/engine/sensitivities.hpp"
#include "sensei/engine/task.hpp"
#include "sensei/engine/voxel_model.hpp"
#include "sensei/learning/preference_graph.hpp"
#include "sensei/learning/task_generation.hpp"
#include "sensei/planning/planner.hpp"

namespace sensei::app {
namespace {

namespace fs = std::filesystem;
using engine::InputError;
using nlohmann::json;

constexpr int kFormatVersion = 1;

struct ExperimentOptions {
  std::string name;
  int trials = 5;
  double time = 10.0;
  unsigned iterations = 0;
  std::uint32_t seed = 1;
  std::string shard = "0/1";
  std::string out;
  std::string sensitivities;
  std::string from_active;
  std::string scene;  // empty: cube6 (planar: planar5)
  std::vector<std::string> tasks;
  int samples = 100;
  bool videos = false;
  bool pictures = true;
  bool conservative = false;           // active: ask every adjacent pair once
  double offset = 0.01;                // generalize: target offset (m)
  double plan_margin = 0.0;            // plans: probe margin (m; < 0 one voxel; 0: the true probe)
  unsigned refine = 0;                 // plans and the oracle: refinement moves (0: off)
  int plan_rounds = 0;                 // learning: plan rounds (LearnOptions::plan_rounds)
  std::vector<std::string> scenarios;  // generalize: the scenarios to plan (empty: all)
  bool time_given = false;             // --time on the command line (active's default differs)
};

struct Shard {
  int index = 0, count = 1;
};

Shard parse_shard(const std::string& text) {
  Shard s;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%d/%d%c", &s.index, &s.count, &tail) != 2 || s.count < 1 ||
      s.index < 0 || s.index >= s.count) {
    throw CLI::ValidationError("--shard", "expected I/N with 0 <= I < N, got \"" + text + "\"");
  }
  return s;
}

std::string slurp_file(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file, "", "cannot read");
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void progress(const std::string& line) {
  std::cerr << "sensei experiment: " << line << "\n" << std::flush;
}

// A trial's seed from the run's seed, the variant, the task and the trial index (splitmix64), so
// that a trial plans the same wherever and in whichever shard it runs.
std::uint32_t trial_seed(std::uint32_t seed, int variant, int task, int trial) {
  std::uint64_t z = (static_cast<std::uint64_t>(seed) << 32) ^
                    (static_cast<std::uint64_t>(variant) << 24) ^
                    (static_cast<std::uint64_t>(task) << 12) ^ static_cast<std::uint64_t>(trial);
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  const auto s = static_cast<std::uint32_t>(z);
  return s == 0 ? 1 : s;
}

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

// Mean and sample standard deviation (0 for fewer than two values).
std::pair<double, double> mean_std(const std::vector<double>& v) {
  if (v.empty()) return {0.0, 0.0};
  double m = 0.0;
  for (double x : v) m += x;
  m /= static_cast<double>(v.size());
  if (std::all_of(v.begin(), v.end(), [&](double x) { return x == v.front(); })) {
    return {v.front(), 0.0};  // no rounding residue for equal values
  }
  double s = 0.0;
  for (double x : v) s += (x - m) * (x - m);
  return {m, v.size() > 1 ? std::sqrt(s / static_cast<double>(v.size() - 1)) : 0.0};
}

json evaluation_json(const engine::Scene& scene, const TruthEvaluation& e) {
  json volumes = json::object(), costs = json::object(), classes = json::object();
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    volumes[scene.objects[i].name] = e.volumes[i];
    costs[scene.objects[i].name] = e.object_cost[i];
  }
  const auto labels = scene.class_labels();
  for (std::size_t k = 0; k < labels.size(); ++k) classes[labels[k]] = e.class_cost[k];
  return {{"valid", e.valid},
          {"volumes_m3", volumes},
          {"object_cost", costs},
          {"class_cost", classes},
          {"total", e.total}};
}

// ---------------------------------------------------------------------------------------------
// Tables from the header and the trial rows (the same code for a run and for a merge).

struct Variant {
  std::string id, label;
};

std::vector<Variant> variants_of(const json& header) {
  std::vector<Variant> out;
  for (const auto& v : header["variants"]) out.push_back({v["id"], v["label"]});
  return out;
}

// The solved rows of (variant, task).
std::vector<const json*> rows_of(const json& rows, const std::string& variant,
                                 const std::string& task) {
  std::vector<const json*> out;
  for (const auto& r : rows) {
    if (r["variant"] == variant && r["task"] == task && r["status"] == "solved") out.push_back(&r);
  }
  return out;
}

std::vector<double> column(const std::vector<const json*>& rows, const std::string& group,
                           const std::string& key) {
  std::vector<double> v;
  for (const json* r : rows) v.push_back((*r)[group][key].get<double>());
  return v;
}

std::vector<double> totals(const std::vector<const json*>& rows) {
  std::vector<double> v;
  for (const json* r : rows) v.push_back((*r)["evaluation"]["total"].get<double>());
  return v;
}

std::size_t count_rows(const json& rows, const std::string& variant, const std::string& task) {
  std::size_t n = 0;
  for (const auto& r : rows) n += r["variant"] == variant && r["task"] == task;
  return n;
}

struct Tables {
  std::vector<std::pair<std::string, std::string>> csvs;  // file name, text
  json table;
  std::string markdown;
};

// Table 1: per task the demonstrated per-class cost, per variant (budget) the planned per-class
// mean [std] and the error E = C_S(demo) - C_S(plan).
Tables table1(const json& header, const json& rows) {
  const auto variants = variants_of(header);
  std::vector<std::string> labels = header["class_labels"];
  Tables t;
  std::ostringstream csv, md;
  csv << "task,pair";
  for (const auto& c : labels) csv << ",demo_" << c;
  csv << ",demo_total";
  for (const auto& v : variants) {
    csv << "," << v.id << "_trials," << v.id << "_solved";
    for (const auto& c : labels)
      csv << "," << v.id << "_" << c << "_mean," << v.id << "_" << c << "_std";
    csv << "," << v.id << "_total_mean," << v.id << "_total_std," << v.id << "_E_mean," << v.id
        << "_E_std," << v.id << "_ratio_median," << v.id << "_ratio_max";
  }
  csv << "\n";
  md << "| task | demonstrated";
  for (const auto& v : variants) md << " | " << v.label;
  md << " |\n|---|---";
  for (std::size_t k = 0; k < variants.size(); ++k) md << "|---";
  md << "|\n";
  json table_rows = json::array();
  for (const auto& d : header["demonstrations"]) {
    const std::string task = d["task"];
    const json& demo_eval = d["evaluation"];
    csv << task << "," << d["pair"][0].get<std::string>() << "-" << d["pair"][1].get<std::string>();
    md << "| " << task << " |";
    for (const auto& c : labels) {
      csv << "," << fmt(demo_eval["class_cost"][c]);
      md << " " << c << " " << fmt(demo_eval["class_cost"][c]);
    }
    csv << "," << fmt(demo_eval["total"]);
    json entry = {{"task", task},
                  {"pair", d["pair"]},
                  {"demonstrated", demo_eval["class_cost"]},
                  {"demonstrated_total", demo_eval["total"]},
                  {"planned", json::object()}};
    for (const auto& v : variants) {
      const auto solved = rows_of(rows, v.id, task);
      const std::size_t n = count_rows(rows, v.id, task);
      csv << "," << n << "," << solved.size();
      md << " |";
      json per_class = json::object();
      for (const auto& c : labels) {
        const auto [m, s] = mean_std(column(solved, "class_cost_flat", c));
        csv << "," << fmt(m) << "," << fmt(s);
        md << " " << c << " " << fmt(m) << " [" << fmt(s) << "]";
        per_class[c] = {{"mean", m}, {"std", s}};
      }
      const auto tot = totals(solved);
      const auto [tm, ts] = mean_std(tot);
      std::vector<double> errors;
      for (double x : tot) errors.push_back(demo_eval["total"].get<double>() - x);
      const auto [em, es] = mean_std(errors);
      // Planned over demonstrated cost under the truth, per trial (undefined for a free demo).
      std::vector<double> ratios;
      const double demo_total = demo_eval["total"].get<double>();
      if (demo_total > 0) {
        for (double x : tot) ratios.push_back(x / demo_total);
      }
      std::sort(ratios.begin(), ratios.end());
      const json ratio_median =
          ratios.empty()
              ? json(nullptr)
              : json(ratios.size() % 2
                         ? ratios[ratios.size() / 2]
                         : 0.5 * (ratios[ratios.size() / 2 - 1] + ratios[ratios.size() / 2]));
      const json ratio_max = ratios.empty() ? json(nullptr) : json(ratios.back());
      auto fmt_or_na = [](const json& x) { return x.is_null() ? std::string("") : fmt(x); };
      csv << "," << fmt(tm) << "," << fmt(ts) << "," << fmt(em) << "," << fmt(es) << ","
          << fmt_or_na(ratio_median) << "," << fmt_or_na(ratio_max);
      md << "; E " << fmt(em) << " [" << fmt(es) << "]";
      if (!ratios.empty()) {
        md << ", plan/demo " << fmt(ratio_median) << " (max " << fmt(ratio_max) << ")";
      }
      md << ", " << solved.size() << "/" << n << " solved";
      entry["planned"][v.id] = {{"trials", n},
                                {"solved", solved.size()},
                                {"class_cost", per_class},
                                {"total", {{"mean", tm}, {"std", ts}}},
                                {"error", {{"mean", em}, {"std", es}}},
                                {"ratio", {{"median", ratio_median}, {"max", ratio_max}}}};
    }
    csv << "\n";
    md << " |\n";
    table_rows.push_back(entry);
  }
  t.csvs = {{"table1.csv", csv.str()}};
  t.markdown = md.str();
  t.table = {{"format", "sensei-table"}, {"version", kFormatVersion},
             {"table", "table1"},        {"units", "cost under the ground truth, S x m^3"},
             {"class_labels", labels},   {"variants", header["variants"]},
             {"rows", table_rows}};
  return t;
}

// Table 2: per object the deformation (m^3) of the uniform plan, the demonstration and the
// recovered plan (means [std] over trials for the plans), and each row's cost under the truth.
Tables table2(const json& header, const json& rows) {
  const auto variants = variants_of(header);
  std::vector<std::string> objects;
  for (const auto& o : header["objects"]) objects.push_back(o["name"]);
  const json& demo = header["demonstrations"][0];
  const std::string task = demo["task"];
  Tables t;
  std::ostringstream csv, md;
  csv << "row,trials,solved";
  md << "| row";
  for (const auto& o : objects) {
    csv << "," << o << "_mean," << o << "_std";
    md << " | " << o;
  }
  csv << ",true_cost_mean,true_cost_std\n";
  md << " | cost under the truth |\n|---";
  for (std::size_t k = 0; k <= objects.size(); ++k) md << "|---";
  md << "|\n";
  json table_rows = json::array();
  auto emit = [&](const std::string& id, const std::string& label, std::size_t n,
                  const std::vector<const json*>& solved, const json* single) {
    csv << id << "," << n << "," << (single ? 1 : solved.size());
    md << "| " << label;
    json entry = {{"row", id},
                  {"trials", n},
                  {"solved", single ? 1 : solved.size()},
                  {"volumes_m3", json::object()}};
    for (const auto& o : objects) {
      double m, s;
      if (single) {
        m = (*single)["volumes_m3"][o];
        s = 0.0;
      } else {
        std::tie(m, s) = mean_std(column(solved, "volumes_flat", o));
      }
      csv << "," << fmt(m) << "," << fmt(s);
      md << " | " << fmt(m) << (single ? "" : " [" + fmt(s) + "]");
      entry["volumes_m3"][o] = {{"mean", m}, {"std", s}};
    }
    double m, s;
    if (single) {
      m = (*single)["total"];
      s = 0.0;
    } else {
      std::tie(m, s) = mean_std(totals(solved));
    }
    csv << "," << fmt(m) << "," << fmt(s) << "\n";
    md << " | " << fmt(m) << (single ? "" : " [" + fmt(s) + "]") << " |\n";
    entry["true_cost"] = {{"mean", m}, {"std", s}};
    table_rows.push_back(entry);
  };
  emit(variants[0].id, variants[0].label, count_rows(rows, variants[0].id, task),
       rows_of(rows, variants[0].id, task), nullptr);
  emit("demonstration", "demonstration", 1, {}, &demo["evaluation"]);
  for (std::size_t k = 1; k < variants.size(); ++k) {
    emit(variants[k].id, variants[k].label, count_rows(rows, variants[k].id, task),
         rows_of(rows, variants[k].id, task), nullptr);
  }
  t.csvs = {{"table2.csv", csv.str()}};
  t.markdown = md.str();
  t.table = {{"format", "sensei-table"},
             {"version", kFormatVersion},
             {"table", "table2"},
             {"task", task},
             {"units", "deformation V_i in m^3 (voxel cost); cost S x m^3"},
             {"rows", table_rows}};
  return t;
}

// One row per plan. generalize (rows with a `scenario`) adds the scenario after the task and
// `valid`, `deformed_class`, `same_behaviour` after the status.
std::string trials_csv(const json& header, const json& rows) {
  std::vector<std::string> objects;
  for (const auto& o : header["objects"]) objects.push_back(o["name"]);
  std::vector<std::string> labels = header["class_labels"];
  const bool generalize = header["experiment"] == "generalize";
  std::ostringstream csv;
  csv << (generalize ? "variant,task,scenario,trial,seed,status,valid,deformed_class,same_behaviour"
                     : "variant,task,trial,seed,status");
  for (const auto& o : objects) csv << ",V_" << o;
  for (const auto& c : labels) csv << ",cost_" << c;
  csv << ",true_cost\n";
  for (const auto& r : rows) {
    const bool solved = r["status"] == "solved";
    csv << r["variant"].get<std::string>() << "," << r["task"].get<std::string>() << ",";
    if (generalize) csv << r["scenario"].get<std::string>() << ",";
    csv << r["trial"].get<int>() << "," << r["seed"].get<std::uint32_t>() << ","
        << r["status"].get<std::string>();
    if (generalize && solved) {
      csv << "," << (r["evaluation"]["valid"].get<bool>() ? "true" : "false") << ","
          << r["deformed_class"].get<std::string>() << ","
          << (r["same_behaviour"].get<bool>() ? "true" : "false");
    } else if (generalize) {
      csv << ",,,";
    }
    for (const auto& o : objects) csv << "," << (solved ? fmt(r["volumes_flat"][o]) : "");
    for (const auto& c : labels) csv << "," << (solved ? fmt(r["class_cost_flat"][c]) : "");
    csv << "," << (solved ? fmt(r["evaluation"]["total"]) : "") << "\n";
  }
  return csv.str();
}

// ---------------------------------------------------------------------------------------------
// Plots (OpenCV drawing).

cv::Scalar bgr(const json& rgb) {
  return cv::Scalar(255.0 * rgb[2].get<double>(), 255.0 * rgb[1].get<double>(),
                    255.0 * rgb[0].get<double>());
}

void text(cv::Mat& m, const std::string& s, cv::Point at, double scale = 0.42) {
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
  text(m, fmt(full), {5, top + 5});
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
  text(m, fmt(cmax), {5, top + 5});
  text(m, fmt(cmin), {5, top + h});
  text(m, "0", {left, top + h + 16});
  text(m, fmt(tmax) + " s", {left + w - 50, top + h + 16});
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

// ---------------------------------------------------------------------------------------------
// The header's `objects` (name, class, truth), `class_colors` (first object of each class) and
// `class_labels` (scene order).
void add_scene_objects(json& header, const engine::Scene& scene, const std::vector<double>& truth) {
  header["objects"] = json::array();
  header["class_colors"] = json::object();
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const auto& obj = scene.objects[i];
    header["objects"].push_back(
        {{"name", obj.name}, {"class", obj.class_label}, {"truth", truth[i]}});
    if (!header["class_colors"].contains(obj.class_label)) {
      header["class_colors"][obj.class_label] = {obj.color.x(), obj.color.y(), obj.color.z()};
    }
  }
  header["class_labels"] = scene.class_labels();
}

// The active experiment (seed Sec. 5.2): one row per active-learning trial.

struct ActiveSummary {
  std::vector<int> counts;                  // demonstrations per finished trial
  std::map<int, int> histogram;             // count -> trials
  std::vector<std::vector<double>> values;  // per object: recovered S over trials
  int trials = 0, finished = 0, complete = 0, ordered = 0;
};

ActiveSummary summarise_active(const json& header, const json& rows) {
  ActiveSummary s;
  s.values.resize(header["objects"].size());
  for (const auto& r : rows) {
    ++s.trials;
    if (r["status"] != "finished") continue;
    ++s.finished;
    const int n = r["demonstrations"];
    s.counts.push_back(n);
    ++s.histogram[n];
    s.complete += r["ranking_complete"].get<bool>() ? 1 : 0;
    s.ordered += r["ordered_like_truth"] == true ? 1 : 0;
    for (std::size_t i = 0; i < header["objects"].size(); ++i) {
      const json& v = r["sensitivities"][header["objects"][i]["name"].get<std::string>()];
      if (v.is_number()) s.values[i].push_back(v.get<double>());
    }
  }
  return s;
}

double median_of(std::vector<int> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Two tables: the distribution of demonstration counts and, per object, the recovered
// sensitivity mean [std] over the trials that identify it, beside the truth.
Tables table_active(const json& header, const json& rows) {
  const ActiveSummary s = summarise_active(header, rows);
  Tables t;
  std::ostringstream csv, md;
  json counts = json::array();
  for (const auto& [n, k] : s.histogram) counts.push_back({{"demonstrations", n}, {"trials", k}});
  const int lo = s.counts.empty() ? 0 : *std::min_element(s.counts.begin(), s.counts.end());
  const int hi = s.counts.empty() ? 0 : *std::max_element(s.counts.begin(), s.counts.end());
  const double med = median_of(s.counts);
  json objects = json::array();
  csv << "object,class,truth,trials_identified,mean,std,min,max\n";
  md << "| object | class | truth | recovered mean [std] | identified in | min | max |\n"
        "|---|---|---|---|---|---|---|\n";
  for (std::size_t i = 0; i < header["objects"].size(); ++i) {
    const json& o = header["objects"][i];
    const auto& v = s.values[i];
    const auto [m, sd] = mean_std(v);
    const double mn = v.empty() ? 0.0 : *std::min_element(v.begin(), v.end());
    const double mx = v.empty() ? 0.0 : *std::max_element(v.begin(), v.end());
    csv << o["name"].get<std::string>() << "," << o["class"].get<std::string>() << ","
        << fmt(o["truth"]) << "," << v.size() << "," << (v.empty() ? "" : fmt(m)) << ","
        << (v.empty() ? "" : fmt(sd)) << "," << (v.empty() ? "" : fmt(mn)) << ","
        << (v.empty() ? "" : fmt(mx)) << "\n";
    md << "| " << o["name"].get<std::string>() << " | " << o["class"].get<std::string>() << " | "
       << fmt(o["truth"]) << " | " << (v.empty() ? std::string("-") : fmt(m) + " [" + fmt(sd) + "]")
       << " | " << v.size() << "/" << s.finished << " | " << (v.empty() ? "-" : fmt(mn)) << " | "
       << (v.empty() ? "-" : fmt(mx)) << " |\n";
    json entry = {{"object", o["name"]},
                  {"class", o["class"]},
                  {"truth", o["truth"]},
                  {"trials_identified", v.size()}};
    entry["mean"] = v.empty() ? json(nullptr) : json(m);
    entry["std"] = v.empty() ? json(nullptr) : json(sd);
    entry["min"] = v.empty() ? json(nullptr) : json(mn);
    entry["max"] = v.empty() ? json(nullptr) : json(mx);
    objects.push_back(entry);
  }
  std::ostringstream counts_csv, counts_md;
  counts_csv << "demonstrations,trials\n";
  counts_md << "| demonstrations | trials |\n|---|---|\n";
  for (const auto& [n, k] : s.histogram) {
    counts_csv << n << "," << k << "\n";
    counts_md << "| " << n << " | " << k << " |\n";
  }
  std::ostringstream summary;
  summary << s.finished << " of " << s.trials << " trials finished; demonstrations min " << lo
          << ", median " << fmt(med) << ", max " << hi << " (adjacent pairs "
          << header["adjacent_pairs"].get<int>() << ", objects " << header["objects"].size()
          << "); ranking complete in " << s.complete << ", recovered "
          << "values ordered like the truth in " << s.ordered << ".";
  t.markdown = summary.str() + "\n\n" + counts_md.str() + "\n" + md.str();
  t.table = {
      {"format", "sensei-table"},
      {"version", kFormatVersion},
      {"table", "active"},
      {"trials", s.trials},
      {"finished", s.finished},
      {"ranking_complete", s.complete},
      {"ordered_like_truth", s.ordered},
      {"demonstrations", {{"min", lo}, {"median", med}, {"max", hi}, {"distribution", counts}}},
      {"adjacent_pairs", header["adjacent_pairs"]},
      {"sensitivities", objects}};
  t.csvs = {{"active_counts.csv", counts_csv.str()}, {"active_sensitivities.csv", csv.str()}};
  return t;
}

std::string active_trials_csv(const json& header, const json& rows) {
  std::ostringstream csv;
  csv << "trial,seed,status,demonstrations,ranking_complete,ordered_like_truth";
  for (const auto& o : header["objects"]) csv << ",S_" << o["name"].get<std::string>();
  csv << "\n";
  for (const auto& r : rows) {
    const bool done = r["status"] == "finished";
    csv << r["trial"].get<int>() << "," << r["seed"].get<std::uint64_t>() << ","
        << r["status"].get<std::string>() << ",";
    if (done) {
      csv << r["demonstrations"].get<int>() << ","
          << (r["ranking_complete"].get<bool>() ? "true" : "false") << ","
          << (r["ordered_like_truth"].is_null() ? "" : r["ordered_like_truth"].dump());
    } else {
      csv << ",,";
    }
    for (const auto& o : header["objects"]) {
      const json v = done ? r["sensitivities"][o["name"].get<std::string>()] : json(nullptr);
      csv << "," << (v.is_number() ? fmt(v.get<double>()) : "");
    }
    csv << "\n";
  }
  return csv.str();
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
    text(m, fmt(std::pow(10.0, l)), {x0 - 45, y + 5}, 0.38);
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

// ---------------------------------------------------------------------------------------------
// The generalize experiment (seed Fig. 6): rows per variant (sensitivities), task, scenario
// (offset target or obstacle) and trial.

std::vector<const json*> scenario_rows(const json& rows, const std::string& variant,
                                       const std::string& task, const std::string& scenario,
                                       bool solved_only) {
  std::vector<const json*> out;
  for (const auto& r : rows) {
    if (r["variant"] == variant && r["task"] == task && r["scenario"] == scenario &&
        (!solved_only || r["status"] == "solved"))
      out.push_back(&r);
  }
  return out;
}

Tables table_generalize(const json& header, const json& rows) {
  const auto variants = variants_of(header);
  std::vector<std::string> labels = header["class_labels"];
  Tables t;
  std::ostringstream csv, md;
  csv << "task,scenario,available,demo_class";
  for (const auto& c : labels) csv << ",demo_" << c;
  for (const auto& v : variants) {
    csv << "," << v.id << "_trials," << v.id << "_solved," << v.id << "_valid," << v.id
        << "_same_behaviour," << v.id << "_deformed";
    for (const auto& c : labels)
      csv << "," << v.id << "_" << c << "_mean," << v.id << "_" << c << "_std";
    csv << "," << v.id << "_total_mean," << v.id << "_total_std";
  }
  csv << "\n";
  md << "| task | scenario | demonstration";
  for (const auto& v : variants) md << " | " << v.label;
  md << " |\n|---|---|---";
  for (std::size_t k = 0; k < variants.size(); ++k) md << "|---";
  md << "|\n";
  json table_rows = json::array();
  for (const auto& d : header["demonstrations"]) {
    const std::string task = d["task"];
    const json& g = header["generalize"][task];
    for (const auto& sc : header["scenarios"]) {
      const std::string id = sc["id"];
      const json& info = g[id];
      const bool available = info["available"];
      csv << task << "," << id << "," << (available ? "true" : "false") << ","
          << d["deformed_class"].get<std::string>();
      for (const auto& c : labels) csv << "," << fmt(d["evaluation"]["class_cost"][c]);
      md << "| " << task << " | " << id << " | deforms " << d["deformed_class"].get<std::string>();
      for (const auto& c : labels) md << ", " << c << " " << fmt(d["evaluation"]["class_cost"][c]);
      json entry = {{"task", task},
                    {"scenario", id},
                    {"available", available},
                    {"demonstrated", d["evaluation"]["class_cost"]},
                    {"demonstrated_class", d["deformed_class"]},
                    {"planned", json::object()}};
      if (!available) entry["note"] = info["note"];
      for (const auto& v : variants) {
        const auto all = scenario_rows(rows, v.id, task, id, false);
        const auto solved = scenario_rows(rows, v.id, task, id, true);
        int valid = 0, same = 0;
        std::map<std::string, int> deformed;
        for (const json* r : solved) {
          valid += (*r)["evaluation"]["valid"].get<bool>() ? 1 : 0;
          same += (*r)["same_behaviour"].get<bool>() ? 1 : 0;
          ++deformed[(*r)["deformed_class"].get<std::string>()];
        }
        std::string deformed_text;
        for (const auto& [c, n] : deformed)
          deformed_text += (deformed_text.empty() ? "" : " ") + c + ":" + std::to_string(n);
        csv << "," << all.size() << "," << solved.size() << "," << valid << "," << same << ","
            << deformed_text;
        md << " | ";
        if (!available) {
          md << "n/a";
        } else {
          md << solved.size() << "/" << all.size() << " solved, " << valid << " valid, " << same
             << " same behaviour; deforms " << (deformed_text.empty() ? "-" : deformed_text);
        }
        json per_class = json::object();
        for (const auto& c : labels) {
          const auto [m, s] = mean_std(column(solved, "class_cost_flat", c));
          csv << "," << fmt(m) << "," << fmt(s);
          if (!solved.empty()) md << "; " << c << " " << fmt(m) << " [" << fmt(s) << "]";
          per_class[c] = {{"mean", m}, {"std", s}};
        }
        const auto [tm, ts] = mean_std(totals(solved));
        csv << "," << fmt(tm) << "," << fmt(ts);
        entry["planned"][v.id] = {{"trials", all.size()},
                                  {"solved", solved.size()},
                                  {"valid", valid},
                                  {"same_behaviour", same},
                                  {"deformed_class", deformed},
                                  {"class_cost", per_class},
                                  {"total", {{"mean", tm}, {"std", ts}}}};
      }
      csv << "\n";
      md << " |\n";
      table_rows.push_back(entry);
    }
  }
  t.csvs = {{"generalize.csv", csv.str()}};
  t.markdown = md.str();
  t.table = {{"format", "sensei-table"},
             {"version", kFormatVersion},
             {"table", "generalize"},
             {"units", "cost under the ground truth, S x m^3"},
             {"class_labels", labels},
             {"variants", header["variants"]},
             {"scenarios", header["scenarios"]},
             {"rows", table_rows}};
  return t;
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
  text(m, "cost under the ground truth per class (S x m^3), scale 0 .. " + fmt(full), {10, 22});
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

// Sorts rows (or timing rows) into one run's order: trial, then variant, then task, then
// scenario (generalize), each in the header's order; rows without variants or tasks (active) by
// trial alone.
template <class Rows>
void sort_rows(const json& header, Rows& rows) {
  std::vector<std::string> variant_order, task_order, scenario_order;
  if (header["settings"].contains("tasks"))
    task_order = header["settings"]["tasks"].get<std::vector<std::string>>();
  if (header.contains("variants")) {
    for (const auto& v : header["variants"]) variant_order.push_back(v["id"]);
  }
  if (header.contains("scenarios")) {
    for (const auto& v : header["scenarios"]) scenario_order.push_back(v["id"]);
  }
  auto index_in = [](const std::vector<std::string>& order, const json& r, const char* field) {
    if (!r.contains(field)) return std::ptrdiff_t{0};
    return std::find(order.begin(), order.end(), r[field].template get<std::string>()) -
           order.begin();
  };
  auto key = [&](const json& r) {
    return std::make_tuple(r["trial"].template get<int>(), index_in(variant_order, r, "variant"),
                           index_in(task_order, r, "task"),
                           index_in(scenario_order, r, "scenario"));
  };
  std::stable_sort(rows.begin(), rows.end(),
                   [&](const json& a, const json& b) { return key(a) < key(b); });
}

// ---------------------------------------------------------------------------------------------
// Writing a directory's outputs from its header, rows and timing.

void write_json(const fs::path& file, const json& j) {
  engine::write_file_atomically(file.string(), j.dump(2) + "\n");
}

void write_outputs(const fs::path& dir, const json& header, const json& rows, const json& timing) {
  fs::create_directories(dir);
  const std::string experiment = header["experiment"];
  Tables t;
  std::string table_name, trials_text;
  std::vector<std::pair<std::string, cv::Mat>> plots;  // file, image
  if (experiment == "table1" || experiment == "planar") {
    const bool t1 = experiment == "table1";
    t = t1 ? table1(header, rows) : table2(header, rows);
    table_name = t1 ? "table1" : "table2";
    trials_text = trials_csv(header, rows);
    if (t1) plots.push_back({"class_costs.png", class_bar_plot(header, rows)});
    plots.push_back({"cost_vs_time.png", cost_time_plot(timing)});
  } else if (experiment == "generalize") {
    t = table_generalize(header, rows);
    table_name = "generalize";
    trials_text = trials_csv(header, rows);
    plots.push_back({"class_costs.png", generalize_bar_plot(header, rows)});
    plots.push_back({"cost_vs_time.png", cost_time_plot(timing)});
  } else if (experiment == "active") {
    t = table_active(header, rows);
    table_name = "active_summary";
    trials_text = active_trials_csv(header, rows);
    plots.push_back({"active.png", active_plot(header, rows)});
  }
  write_json(dir / "experiment.json", header);
  write_json(dir / "trials.json", {{"format", "sensei-trials"},
                                   {"version", kFormatVersion},
                                   {"experiment", experiment},
                                   {"trials", rows}});
  engine::write_file_atomically((dir / "trials.csv").string(), trials_text);
  write_json(dir / "timing.json", {{"format", "sensei-timing"},
                                   {"version", kFormatVersion},
                                   {"experiment", experiment},
                                   {"trials", timing}});
  for (const auto& [file, text] : t.csvs)
    engine::write_file_atomically((dir / file).string(), text);
  write_json(dir / (table_name + ".json"), t.table);
  for (const auto& [file, image] : plots) write_png((dir / file).string(), image);

  // report.md
  std::ostringstream md;
  md << "# sensei experiment " << experiment << "\n\n";
  md << "Scene `" << header["scene"].get<std::string>() << "`, " << header["settings"]["trials"]
     << " trials, seed " << header["settings"]["seed"] << ", software "
     << header["software_version"].get<std::string>() << ". Shards: " << header["shard"]["count"]
     << " (this directory: "
     << (header["shard"]["count"] == 1 ? std::string("all trials")
                                       : "shard " + header["shard"]["index"].dump())
     << ").\n\n";
  if (header.contains("demonstrations_source")) {
    md << "Demonstrations: " << header["demonstrations_source"].get<std::string>() << ".\n\n";
  }
  if (header.contains("sensitivities_source")) {
    md << "Sensitivities used for planning (" << header["sensitivities_source"].get<std::string>()
       << "):";
    for (const auto& [name, value] : header["sensitivities"].items())
      md << " " << name << " = " << fmt(value);
    md << "\n\n";
  }
  for (const auto& note : header["notes"]) md << "- " << note.get<std::string>() << "\n";
  if (header["settings"].value("plan_margin_m", 0.0) > 0.0) {
    md << "\nPlans keep the oracle's margin: RRT* plans with the cylinder probe "
       << fmt(1000 * header["settings"]["plan_margin_m"].get<double>())
       << " mm thicker (`--plan-margin`); demonstrations and plans are measured with the true "
          "probe.\n\n";
  }
  if (experiment == "active") {
    const std::string answers = header["settings"].value("answers", std::string());
    const bool fixed = answers.rfind("the fixed", 0) == 0;
    md << "\n## Active learning (seed Sec. 5.2)\n\n";
    if (fixed) {
      md << "Each trial runs Algorithm 1 with its own seed (random tie-breaks; seed per trial in "
            "trials.csv) and takes every answer from "
         << answers
         << " instead of asking for a new demonstration, as the seed's Sec. 5.2 did; it then "
            "learns from the demonstrations it chose ("
         << header["settings"]["samples"]
         << " samples each, bounds [0.1, 1000]). An object no demonstration deforms has no "
            "value (\"-\").\n\n";
    } else {
      md << "Each trial is `sensei active " << header["scene"].get<std::string>()
         << " --expert oracle --seed SEED --samples " << header["settings"]["samples"]
         << " --plan-iterations " << header["settings"]["iterations"] << " --plan-time "
         << fmt(header["settings"]["time_s"])
         << (header["settings"]["conservative"].get<bool>() ? " --conservative" : "")
         << "` into `trials/TRIAL/` (seed per trial in trials.csv). Recovered values are learned "
            "within the bounds [0.1, 1000]; an object no demonstration deforms has no value "
            "(\"-\").\n\n";
    }
    md << t.markdown << "\n";
    md << "## Time\n\n| trial | seconds | of which expert (oracle planning) | learning |\n"
          "|---|---|---|---|\n";
    for (const auto& r : timing) {
      md << "| " << r["trial"] << " | " << fmt(r["seconds"].value("total", 0.0)) << " | "
         << fmt(r["seconds"].value("expert", 0.0)) << " | "
         << fmt(r["seconds"].value("learning", 0.0)) << " |\n";
    }
    md << "\nFiles: `active_summary.json`, `active_counts.csv`, `active_sensitivities.csv`, "
          "`trials.csv`, `trials.json`, `timing.json`, `active.png`"
       << (fixed ? "" : ", `trials/TRIAL/` (each a `sensei active` run folder)")
       << " (docs/formats.md, \"Experiment directory\").\n";
    engine::write_file_atomically((dir / "report.md").string(), md.str());
    return;
  }
  if (experiment == "generalize") {
    const std::string cm = fmt(100 * header["settings"]["offset_m"].get<double>());
    md << "\n## Generalisation (seed Fig. 6)\n\n"
       << "Per demonstrated task and scenario, plans with the recovered sensitivities and, as the "
          "baseline, with uniform ones (every S = 1), both under the same budget.\n\n"
       << "- `offset_u+`, `offset_u-`, `offset_v+`, `offset_v-`: the task with its target moved "
       << cm
       << " cm along u or v, the unit vectors perpendicular to the insertion direction d (from "
          "the probe tip at the task's start to the demonstrated target): u = d x z (horizontal), "
          "v = d x u. Start, tolerance and collision planes are the task's; an offset that leaves "
          "the workspace or the funnel (a collision plane closer than a voxel) is not planned "
          "(n/a).\n"
       << "- `obstacle`: the demonstrated target with a rigid cube added to a copy of the scene "
          "(its own voxel model and cost). The cube sits at the point of the demonstration's tip "
          "path, within its middle half (25% to 75% of the path's length), farthest from all "
          "material (bounding boxes), from the probe at the start and from the target's "
          "tolerance ball; half edge = half that distance, at most 1.5 cm; then it is moved "
          "sideways (perpendicular to d, towards the nearest side plane of the funnel) until it "
          "overlaps the demonstrated probe by two voxels: a rigid rod in the task's narrow funnel "
          "cannot pass a cube centred on its line, but it can move aside. The demonstration then "
          "overlaps it (invalid). `valid` counts plans that do not overlap rigid material in "
          "the scene they were planned in.\n"
       << "- `same behaviour`: the plan deforms the same class as the demonstration or a cheaper "
          "one (class ranks by the ground truth); `deforms` is the most sensitive class a plan "
          "deforms at all (\"none\": no voxel displaced).\n\n";
    md << "| task | u | v | obstacle centre (m) | edge (m) | at path fraction | demonstration "
          "blocked |\n|---|---|---|---|---|---|---|\n";
    for (const auto& [task, g] : header["generalize"].items()) {
      const json& ob = g["obstacle"];
      md << "| " << task << " | " << g["u"].dump() << " | " << g["v"].dump() << " | "
         << (ob.contains("centre") ? ob["centre"].dump() : "-") << " | "
         << (ob.contains("size_m") ? fmt(ob["size_m"]) : "-") << " | "
         << (ob.contains("path_fraction") ? fmt(ob["path_fraction"]) : "-") << " | "
         << (ob.contains("demonstration_valid")
                 ? (ob["demonstration_valid"].get<bool>() ? "no" : "yes")
                 : std::string("-"))
         << (ob.contains("note") ? " (" + ob["note"].get<std::string>() + ")" : "") << " |\n";
    }
    md << "\n## Results (costs under the ground truth, S x m^3; mean [std] over solved trials)\n\n"
       << t.markdown << "\n";
  } else {
    md << "\n## "
       << (experiment == "table1"
               ? "Table 1 (costs under the ground truth, S x m^3; mean [std] over solved trials)"
               : "Table 2 (deformation V_i in m^3; plans mean [std] over solved trials)")
       << "\n\n"
       << t.markdown << "\n";
  }
  md << "## Planning time\n\n| variant | trials | mean time (s) | mean iterations "
        "|\n|---|---|---|---|\n";
  for (const auto& v : variants_of(header)) {
    std::vector<double> secs, its;
    for (const auto& r : timing) {
      if (r["variant"] == v.id) {
        secs.push_back(r["time_s"]);
        its.push_back(r["iterations"]);
      }
    }
    md << "| " << v.label << " | " << secs.size() << " | " << fmt(mean_std(secs).first) << " | "
       << fmt(mean_std(its).first) << " |\n";
  }
  md << "\nFiles: `" << table_name << ".csv`, `" << table_name
     << ".json`, `trials.csv`, "
        "`trials.json`, `timing.json`, `cost_vs_time.png`"
     << (experiment != "planar" ? ", `class_costs.png`" : "")
     << ", `demos/`, `plans/`, `compare/` (docs/formats.md, \"Experiment directory\").\n";
  engine::write_file_atomically((dir / "report.md").string(), md.str());
}

// ---------------------------------------------------------------------------------------------
// Running an experiment.

std::vector<std::string> bundled_tasks(const std::string& scene) {
  std::vector<std::string> out;
  for (const auto& entry : fs::directory_iterator(assets_dir() / "tasks")) {
    const std::string stem = entry.path().stem().string();
    if (entry.path().extension() == ".json" && stem.rfind(scene + "-", 0) == 0) out.push_back(stem);
  }
  std::sort(out.begin(), out.end());
  return out;
}

// S per object for planning, with a note for every object the source leaves without a value.
std::vector<double> planning_values(const std::vector<std::optional<double>>& values,
                                    const engine::Scene& scene, double fill, json& notes) {
  std::vector<double> out;
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (values[i]) {
      out.push_back(*values[i]);
    } else {
      out.push_back(fill);
      notes.push_back(scene.objects[i].name +
                      " has no recovered value (no demonstration or sample "
                      "deforms it): planned with the upper bound " +
                      fmt(fill));
    }
  }
  return out;
}

// The demonstrations an experiment compares against: tasks, their demonstration files (in the
// experiment's demos/), the demonstrations and their probe poses, in task order.
struct DemonstrationSet {
  std::vector<engine::DemonstrationTask> tasks;
  std::vector<std::string> files;
  std::vector<std::vector<engine::Pose>> poses;
  std::vector<Demonstration> demos;
};

// The active-learning run in `active_dir` (its active.json), checked to be of `scene`.
json read_active_run(const fs::path& active_dir, const engine::Scene& scene) {
  const fs::path file = active_dir / "active.json";
  if (!fs::exists(file)) {
    throw InputError(file.string(), "",
                     "not a `sensei active` run folder: active.json is missing (--from-active)");
  }
  const json doc = engine::JsonReader::parse_file(file.string());
  engine::JsonReader(doc, file.string()).expect_format("sensei-active", 1);
  if (!doc.contains("scene") || doc["scene"] != scene.name) {
    throw InputError(file.string(), "scene",
                     "the active run is of scene " + doc.value("scene", std::string("?")) +
                         ", this experiment runs on " + scene.name);
  }
  if (doc.value("scene_hash", std::string()) != scene_hash(scene)) {
    throw InputError(file.string(), "scene_hash",
                     "the active run's " + scene.name +
                         " differs from the bundled scene file (another version of the scene)");
  }
  if (!doc.contains("questions") || !doc["questions"].is_array() || doc["questions"].empty()) {
    throw InputError(file.string(), "questions", "no demonstrations in the active run");
  }
  return doc;
}

// The tasks and demonstrations of an active run: per question DIR/tasks/STEM.json and
// DIR/demos/STEM.demo (STEM = NN-A-B), the task taken from the demonstration and checked against
// the task file. The experiment names each task by its STEM (the same pair may be asked twice);
// `select` (task STEMs or task names) picks some. Each demonstration is copied to
// `out/demos/STEM.demo` so the experiment directory stands alone.
DemonstrationSet active_demonstrations(const fs::path& active_dir, const json& doc,
                                       const engine::Scene& scene,
                                       const std::vector<std::string>& select,
                                       const fs::path& out) {
  DemonstrationSet set;
  std::set<std::string> matched;
  const std::string active_file = (active_dir / "active.json").string();
  for (const auto& q : doc["questions"]) {
    if (!q.contains("demo") || !q["demo"].is_string() || !q.contains("task") ||
        !q["task"].is_string()) {
      throw InputError(active_file, "questions", "a question without \"task\" and \"demo\"");
    }
    const fs::path demo_name = fs::path(q["demo"].get<std::string>()).filename();
    const std::string stem = demo_name.stem().string();
    const fs::path demo_file = active_dir / "demos" / demo_name;
    const fs::path task_file =
        active_dir / "tasks" / fs::path(q["task"].get<std::string>()).filename();
    if (!fs::exists(demo_file)) {
      throw InputError(demo_file.string(), "", "missing (active.json names it)");
    }
    if (!fs::exists(task_file)) {
      throw InputError(task_file.string(), "", "missing (active.json names it)");
    }
    Demonstration demo = read_demonstration(demo_file.string());
    if (!demo.complete || demo.status != "finished") {
      throw InputError(
          demo_file.string(), "",
          "incomplete demonstration (" +
              (demo.complete ? "status " + demo.status : std::string("no end record")) +
              "): the active run did not finish it");
    }
    if (demo.scene_hash != scene_hash(scene)) {
      throw InputError(demo_file.string(), "scene_hash",
                       "recorded in another scene than the bundled " + scene.name);
    }
    engine::DemonstrationTask task = demonstration_task(demo, scene);
    const engine::DemonstrationTask from_file = engine::read_task(task_file.string(), scene);
    if (json::parse(engine::format_task(from_file, scene)) != json::parse(demo.task_json)) {
      throw InputError(task_file.string(), "", "differs from the task in " + demo_file.string());
    }
    if (!select.empty()) {
      const bool wanted = std::find(select.begin(), select.end(), stem) != select.end() ||
                          std::find(select.begin(), select.end(), task.name) != select.end();
      if (!wanted) continue;
      matched.insert(stem);
      matched.insert(task.name);
    }
    task.name = stem;
    const std::string copy = (out / "demos" / (stem + ".demo")).string();
    engine::write_file_atomically(copy, slurp_file(demo_file.string()));
    set.poses.push_back(demonstration_poses(demo, task));
    set.files.push_back(copy);
    set.demos.push_back(std::move(demo));
    set.tasks.push_back(std::move(task));
  }
  for (const auto& name : select) {
    if (!matched.count(name)) {
      throw InputError("--tasks", "",
                       "no task \"" + name + "\" in the active run " + active_dir.string() +
                           " (names: NN-A-B stems or task names)");
    }
  }
  return set;
}

// The bundled scripted demonstrations of `names`, recorded into `out/demos/NAME.demo`.
DemonstrationSet scripted_demonstrations(const std::vector<std::string>& names,
                                         const engine::Scene& scene, const fs::path& out) {
  DemonstrationSet set;
  for (const auto& name : names) {
    const std::string task_file = resolve_asset(name, "tasks", ".json", "--tasks");
    engine::DemonstrationTask task = engine::read_task(task_file, scene);
    const std::string input = resolve_asset(name, "inputs", ".json", "--tasks");
    auto device = open_input_device("script:" + input);
    const std::string file = (out / "demos" / (task.name + ".demo")).string();
    progress("recording the scripted demonstration of " + task.name);
    Demonstration demo = record_demonstration(scene, task, *device, file, true);
    if (!demo.reached)
      progress("warning: the demonstration of " + task.name + " does not reach its target");
    set.poses.push_back(demonstration_poses(demo, task));
    set.files.push_back(file);
    set.demos.push_back(std::move(demo));
    set.tasks.push_back(std::move(task));
  }
  return set;
}

// A planning variant: its sensitivities and budget.
struct PlanVariant {
  std::string id, label;
  double time;
  unsigned iterations;
  std::vector<double> sensitivities;
};

// ---------------------------------------------------------------------------------------------
// `experiment generalize`: offset targets and a blocking obstacle (seed Fig. 6).

// Distance (m) from `p` to the segment a-b.
double segment_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                        const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / std::max(ab.squaredNorm(), 1e-300), 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

struct ObstaclePlacement {
  bool ok = false;
  std::string note;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double half = 0.0;      // half edge of the cube (m)
  double fraction = 0.0;  // where on the demonstration's tip path (arc length fraction)
};

// A cube obstacle centred on the demonstration's tip path, in its middle half (arc length 25% to
// 75%) where the tip is in free space: the point there farthest from all material (bounding
// boxes of the scene's bodies, a conservative distance), from the probe at the start and from the
// target's tolerance ball; half edge = half that distance (so even its corners keep clear), at
// most 3 cm, small enough that the probe can pass it inside the task's funnel, and at least
// two voxels.
ObstaclePlacement place_obstacle(const engine::Scene& scene, const engine::DemonstrationTask& task,
                                 const std::vector<engine::Pose>& demo) {
  ObstaclePlacement best;
  const auto* probe = std::get_if<engine::CylinderProbe>(&scene.probe);
  if (!probe) {
    best.note = "only the cylinder probe (cube6) has an obstacle scenario";
    return best;
  }
  std::vector<Eigen::Vector3d> tips;
  std::vector<double> arc = {0.0};
  for (const auto& p : demo) {
    tips.push_back(engine::probe_tip(scene, p));
    if (tips.size() > 1) arc.push_back(arc.back() + (tips.back() - tips[tips.size() - 2]).norm());
  }
  const Eigen::Vector3d start_tip = engine::probe_tip(scene, task.start);
  const Eigen::Vector3d start_tail = 2.0 * task.start.position - start_tip;
  const double length = arc.back();
  if (length <= 0.0) {
    best.note = "the demonstration does not move";
    return best;
  }
  double best_score = -1.0;
  for (int pass = 0; pass < 2 && best_score < 4.0 * scene.voxel_size; ++pass) {
    for (std::size_t k = 0; k < tips.size(); ++k) {
      const double f = arc[k] / length;
      if (pass == 0 && (f < 0.25 || f > 0.75)) continue;
      const Eigen::Vector3d& p = tips[k];
      double score = segment_distance(p, start_tail, start_tip) - probe->radius;
      score = std::min(score, (p - task.target).norm() - task.tolerance);
      for (const auto& o : scene.objects)
        score = std::min(score, engine::shape_bounds(o.shape, o.pose).exteriorDistance(p));
      for (const auto& o : scene.obstacles)
        score = std::min(score, engine::shape_bounds(o.shape, o.pose).exteriorDistance(p));
      if (score > best_score) {
        best_score = score;
        best.centre = p;
        best.fraction = f;
      }
    }
  }
  // Beside the demonstrated line rather than across it: the probe is a rigid rod in a narrow
  // funnel (its side planes tilt about 10 degrees off the insertion direction), so it cannot pass
  // a cube centred on its line; a cube that overlaps the demonstrated probe by two voxels from
  // the side of the nearest side plane blocks the demonstration and leaves the plan the other
  // side. Its near face lies at least `half` from its centre in any direction.
  const Eigen::Vector3d d = (task.target - start_tip).normalized();
  Eigen::Vector3d toward = d.cross(Eigen::Vector3d::UnitZ());
  double nearest = std::numeric_limits<double>::infinity();
  for (const auto& plane : task.planes) {
    if (std::abs(plane.normal.dot(d)) > 0.5) continue;  // a stop plane across the way
    const double w = (best.centre - plane.point).dot(plane.normal);
    if (w < nearest) {
      nearest = w;
      toward = -(plane.normal - plane.normal.dot(d) * d);
    }
  }
  if (toward.norm() < 1e-9) toward = d.cross(Eigen::Vector3d::UnitX());
  toward.normalize();
  best.half = std::min(0.5 * best_score, 0.015);
  if (best.half < 2.0 * scene.voxel_size) {
    best.note = "no free point on the demonstration's tip path leaves room for an obstacle";
    return best;
  }
  best.centre += toward * (best.half + probe->radius - 2.0 * scene.voxel_size);
  best.ok = true;
  return best;
}

// The unit vectors perpendicular to the insertion direction (start tip to target): u horizontal
// (d x z, or d x x when d is vertical), v = d x u.
std::pair<Eigen::Vector3d, Eigen::Vector3d> perpendiculars(const engine::Scene& scene,
                                                           const engine::DemonstrationTask& task) {
  const Eigen::Vector3d d = (task.target - engine::probe_tip(scene, task.start)).normalized();
  Eigen::Vector3d u = d.cross(Eigen::Vector3d::UnitZ());
  if (u.norm() < 1e-6) u = d.cross(Eigen::Vector3d::UnitX());
  u.normalize();
  return {u, d.cross(u).normalized()};
}

json vec_json(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}

int run_generalize(const ExperimentOptions& o, const Shard& shard, const engine::Scene& scene,
                   const std::vector<double>& truth, const DemonstrationSet& set,
                   const engine::DeformationCost& cost, const planning::PlanningModel& plan_model,
                   const std::vector<TruthEvaluation>& demo_evals,
                   const std::vector<PlanVariant>& variants, json header,
                   std::chrono::steady_clock::time_point t_start) {
  const fs::path dir(o.out);
  const double offset = o.offset;
  struct ScenarioSpec {
    std::string id, label;
    int axis;  // 0 u, 1 v, -1 obstacle
    double sign;
    int index;  // in the full list: trial seeds do not depend on --scenarios
  };
  const std::vector<ScenarioSpec> all_specs = {
      {"offset_u+", "target +" + fmt(100 * offset) + " cm along u", 0, 1.0, 0},
      {"offset_u-", "target -" + fmt(100 * offset) + " cm along u", 0, -1.0, 1},
      {"offset_v+", "target +" + fmt(100 * offset) + " cm along v", 1, 1.0, 2},
      {"offset_v-", "target -" + fmt(100 * offset) + " cm along v", 1, -1.0, 3},
      {"obstacle", "rigid cube beside the demonstrated line, blocking it", -1, 0.0, 4}};
  std::vector<ScenarioSpec> specs;
  for (const auto& s : all_specs) {
    if (o.scenarios.empty() ||
        std::find(o.scenarios.begin(), o.scenarios.end(), s.id) != o.scenarios.end())
      specs.push_back(s);
  }
  const bool with_obstacle = !specs.empty() && specs.back().axis < 0;
  header["settings"]["offset_m"] = offset;
  header["settings"]["scenarios"] = json::array();
  for (const auto& sc : specs) header["settings"]["scenarios"].push_back(sc.id);
  header["scenarios"] = json::array();
  for (const auto& s : specs) header["scenarios"].push_back({{"id", s.id}, {"label", s.label}});
  header["generalize"] = json::object();
  for (std::size_t k = 0; k < set.tasks.size(); ++k) {
    header["demonstrations"][k]["deformed_class"] =
        class_rank_label(scene, truth, deformed_class_rank(scene, truth, demo_evals[k]));
  }

  json rows = json::array(), timing = json::array();
  // Task by task (one obstacle model at a time), every trial, variant and scenario.
  for (std::size_t k = 0; k < set.tasks.size(); ++k) {
    const engine::DemonstrationTask& task = set.tasks[k];
    const auto [u, v] = perpendiculars(scene, task);
    json g = json::object();
    g["u"] = vec_json(u);
    g["v"] = vec_json(v);
    std::vector<std::optional<engine::DemonstrationTask>> scenario_tasks;
    for (const auto& s : specs) {
      json info = {{"available", false}};
      if (s.axis < 0) {
        scenario_tasks.push_back(task);
        g[s.id] = info;
        continue;
      }
      engine::DemonstrationTask moved = task;
      moved.target = task.target + s.sign * offset * (s.axis == 0 ? u : v);
      info["target"] = vec_json(moved.target);
      std::string why;
      if (!scene.workspace.contains(moved.target)) why = "the offset target leaves the workspace";
      for (const auto& p : task.planes) {
        if ((moved.target - p.point).dot(p.normal) < scene.voxel_size)
          why = "the offset target leaves the task's funnel (a collision plane)";
      }
      if (engine::target_reached(scene, moved, task.start))
        why = "the start already reaches the offset target";
      if (why.empty()) {
        info["available"] = true;
        scenario_tasks.push_back(moved);
      } else {
        info["note"] = why;
        scenario_tasks.push_back(std::nullopt);
      }
      g[s.id] = info;
    }
    // The obstacle scene.
    ObstaclePlacement place;
    place.note = "not asked for (--scenarios)";
    if (with_obstacle) place = place_obstacle(scene, task, set.poses[k]);
    std::unique_ptr<engine::Scene> blocked;
    std::unique_ptr<engine::VoxelModel> blocked_model;
    std::unique_ptr<engine::DeformationCost> blocked_cost;
    std::unique_ptr<MarginPlanningModel> blocked_margin;
    json& oinfo = g["obstacle"];
    if (place.ok) {
      blocked = std::make_unique<engine::Scene>(scene);
      engine::RigidObstacle obstacle;
      obstacle.name = "blocker";
      obstacle.shape = engine::BoxShape{Eigen::Vector3d::Constant(2.0 * place.half)};
      obstacle.pose.position = place.centre;
      obstacle.color = {0.85f, 0.1f, 0.1f};
      blocked->obstacles.push_back(obstacle);
      progress(task.name + ": voxelising the scene with a " + fmt(200 * place.half) +
               " cm rigid cube at " + fmt(100 * place.fraction) +
               "% of the demonstration's tip path");
      blocked_model = std::make_unique<engine::VoxelModel>(*blocked);
      blocked_cost = std::make_unique<engine::DeformationCost>(*blocked_model);
      blocked_margin =
          std::make_unique<MarginPlanningModel>(*blocked_cost, o.plan_margin, "--plan-margin");
      const bool start_free = blocked_cost->configuration(task.start).valid;
      const bool demo_valid = evaluate_under_truth(*blocked_cost, set.poses[k], truth).valid;
      oinfo = {{"available", start_free && !demo_valid},
               {"centre", vec_json(place.centre)},
               {"size_m", 2.0 * place.half},
               {"path_fraction", place.fraction},
               {"start_free", start_free},
               {"demonstration_valid", demo_valid}};
      if (!start_free) oinfo["note"] = "the obstacle overlaps the probe at the start";
      if (demo_valid) oinfo["note"] = "the demonstration passes the obstacle (not blocked)";
    } else {
      oinfo = {{"available", false}, {"note", place.note}};
    }
    header["generalize"][task.name] = g;

    for (int trial = shard.index; trial < o.trials; trial += shard.count) {
      for (std::size_t vi = 0; vi < variants.size(); ++vi) {
        for (std::size_t si = 0; si < specs.size(); ++si) {
          const ScenarioSpec& s = specs[si];
          if (!g[s.id]["available"].get<bool>()) continue;
          const engine::DemonstrationTask& t = *scenario_tasks[si];
          const engine::DeformationCost& c = s.axis < 0 ? *blocked_cost : cost;
          const planning::PlanningModel& pm = s.axis < 0 ? blocked_margin->planning() : plan_model;
          const engine::Scene& sc = s.axis < 0 ? *blocked : scene;
          planning::PlanSettings ps;
          ps.time_limit = variants[vi].time;
          ps.max_iterations = variants[vi].iterations;
          ps.refine_iterations = o.refine;
          ps.seed =
              trial_seed(o.seed, static_cast<int>(vi * 8 + s.index), static_cast<int>(k), trial);
          const planning::PlanResult r = planning::plan(pm, t, variants[vi].sensitivities, ps);
          const bool solved = r.status == planning::PlanStatus::kSolved;
          json row = {{"variant", variants[vi].id},
                      {"task", task.name},
                      {"scenario", s.id},
                      {"trial", trial},
                      {"seed", ps.seed},
                      {"status", solved ? "solved" : planning::to_string(r.status)}};
          std::string line = "trial " + std::to_string(trial) + " " + variants[vi].id + " " +
                             task.name + " " + s.id + ": " + planning::to_string(r.status);
          if (solved) {
            const TruthEvaluation e = evaluate_under_truth(c, r.path.poses, truth);
            row["evaluation"] = evaluation_json(scene, e);
            row["volumes_flat"] = row["evaluation"]["volumes_m3"];
            row["class_cost_flat"] = row["evaluation"]["class_cost"];
            row["deformed_class"] =
                class_rank_label(scene, truth, deformed_class_rank(scene, truth, e));
            row["same_behaviour"] = same_behaviour(scene, truth, demo_evals[k], e);
            const std::string plan_file = "plans/" + variants[vi].id + "-" + task.name + "-" +
                                          s.id + "-" + std::to_string(trial) + ".csv";
            row["plan"] = plan_file;
            engine::write_file_atomically((dir / plan_file).string(), engine::format_path(r.path));
            line += ", deforms " + row["deformed_class"].get<std::string>() + " (demonstration " +
                    header["demonstrations"][k]["deformed_class"].get<std::string>() + ")" +
                    (e.valid ? "" : ", INVALID");
            if (trial == 0 && o.pictures) {
              fs::create_directories(dir / "compare");
              write_png(
                  (dir / "compare" / (variants[vi].id + "-" + task.name + "-" + s.id + ".png"))
                      .string(),
                  comparison_picture(sc, t, set.poses[k], r.path.poses, demo_evals[k], e, "",
                                     cv::Size(400, 300)));
            }
            // Videos replay the recording in the scene: with the obstacle in place the recorded
            // commands would run into it, so the obstacle scenario has pictures only.
            if (trial == 0 && o.videos && s.axis >= 0) {
              fs::create_directories(dir / "compare");
              progress("rendering the side-by-side video of " + task.name + " " + s.id);
              write_comparison_video(
                  (dir / "compare" / (variants[vi].id + "-" + task.name + "-" + s.id + ".mp4"))
                      .string(),
                  scene, t, set.demos[k], r.path.poses, truth, "", cv::Size(400, 300));
            }
          }
          json trace = json::array();
          for (const auto& [ts, tc] : r.best_cost_trace) trace.push_back({ts, tc});
          timing.push_back({{"variant", variants[vi].id},
                            {"task", task.name},
                            {"scenario", s.id},
                            {"trial", trial},
                            {"time_s", r.time},
                            {"iterations", r.iterations},
                            {"trace", trace}});
          rows.push_back(row);
          progress(line + " [" + fmt(r.time) + " s, " + std::to_string(r.iterations) +
                   " iterations]");
        }
      }
    }
  }
  sort_rows(header, rows);
  sort_rows(header, timing);
  write_outputs(dir, header, rows, timing);
  progress("wrote " + dir.string() + "/report.md in " +
           fmt(std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count()) +
           " s");
  return kExitOk;
}

// `experiment active`: trial t runs `sensei active SCENE --expert oracle` with a seed derived from
// --seed and t into DIR/trials/t/.
// The answers of a fixed demonstration set (an active run, typically --conservative): per
// adjacent pair (smaller index first), the outcome its demonstrations gave for (a, b) in that
// order and the demonstration files (every try).
struct FixedAnswer {
  learning::Preferred outcome = learning::Preferred::kUndecided;
  std::vector<std::string> demos;
  int reached = 0;  // of demos, those whose tip reached the target
};
std::map<std::pair<int, int>, FixedAnswer> fixed_answers(const fs::path& active_dir,
                                                         const json& doc,
                                                         const engine::Scene& scene) {
  std::map<std::pair<int, int>, FixedAnswer> answers;
  const std::string file = (active_dir / "active.json").string();
  for (const auto& q : doc["questions"]) {
    const int a = scene.object_index(q.value("a", std::string()));
    const int b = scene.object_index(q.value("b", std::string()));
    if (a < 0 || b < 0 || a == b || !q.contains("demo") || !q["demo"].is_string()) {
      throw InputError(file, "questions", "a question without two objects of the scene and a demo");
    }
    FixedAnswer& answer = answers[{std::min(a, b), std::max(a, b)}];
    const fs::path demo = active_dir / "demos" / fs::path(q["demo"].get<std::string>()).filename();
    if (!fs::exists(demo)) throw InputError(demo.string(), "", "missing (active.json names it)");
    answer.demos.push_back(demo.string());
    answer.reached += q.value("reached", false) ? 1 : 0;
    const std::string preferred = q.value("preferred", std::string());
    if (preferred != "A" && preferred != "B") continue;
    const bool a_first = a < b;
    answer.outcome =
        (preferred == "A") == a_first ? learning::Preferred::kA : learning::Preferred::kB;
  }
  return answers;
}

// Sec. 5.2 as the seed ran it: each trial runs Algorithm 1 with its own seed (random tie-breaks)
// and takes every answer from one fixed demonstration set instead of asking for a new one, then
// learns from the demonstrations it chose.
json fixed_set_trial(const ExperimentOptions& o, const engine::Scene& scene,
                     const learning::AdjacencyGraph& adjacency,
                     const std::map<std::pair<int, int>, FixedAnswer>& answers, int trial) {
  learning::CollectionOptions options;
  options.seed = trial_seed(o.seed, 0, 0, trial);
  learning::DemonstrationCollector collector(adjacency, options);
  json row = {{"trial", trial}, {"seed", options.seed}, {"run", nullptr}};
  std::vector<std::string> demos;
  json questions = json::array();
  std::string missing;
  int reached = 0;
  while (const auto pair = collector.next()) {
    const auto it = answers.find({std::min(pair->a, pair->b), std::max(pair->a, pair->b)});
    if (it == answers.end()) {
      missing = scene.objects[pair->a].name + "-" + scene.objects[pair->b].name;
      break;
    }
    learning::Preferred outcome = it->second.outcome;
    if (pair->a > pair->b && outcome != learning::Preferred::kUndecided) {
      outcome =
          outcome == learning::Preferred::kA ? learning::Preferred::kB : learning::Preferred::kA;
    }
    collector.record(outcome);
    demos.insert(demos.end(), it->second.demos.begin(), it->second.demos.end());
    reached += it->second.reached;
    questions.push_back({{"a", scene.objects[pair->a].name},
                         {"b", scene.objects[pair->b].name},
                         {"preferred", learning::preferred_name(outcome)}});
  }
  const learning::Ranking ranking = collector.ranking();
  row["status"] = missing.empty() ? "finished" : "failed";
  if (!missing.empty()) row["error"] = "the fixed set has no demonstration of " + missing;
  row["demonstrations"] = questions.size();
  row["ranking_complete"] = missing.empty() && ranking.complete;
  row["questions"] = questions;
  row["reached"] = reached;
  LearnOptions learn;
  learn.demos = demos;
  learn.samples = o.samples;
  learn.seed = o.seed;
  learn.quiet = true;
  json values = json::object();
  row["learning_error"] = nullptr;
  try {
    const json learned = learn_sensitivities(learn);
    for (const auto& obj : scene.objects) {
      values[obj.name] = learned["sensitivities"].contains(obj.name)
                             ? learned["sensitivities"][obj.name]
                             : json(nullptr);
    }
    const auto order = ordered_like_truth(scene, learned["sensitivities"]);
    row["ordered_like_truth"] = order ? json(*order) : json(nullptr);
  } catch (const InputError& e) {
    row["learning_error"] = e.what();
    row["ordered_like_truth"] = nullptr;
  }
  row["sensitivities"] = values;
  return row;
}

int run_active_experiment(const ExperimentOptions& o, const Shard& shard) {
  const auto t_start = std::chrono::steady_clock::now();
  const std::string scene_file =
      resolve_asset(o.scene.empty() ? "cube6" : o.scene, "scenes", ".json", "--scene");
  const engine::Scene scene = engine::load_scene(scene_file);
  const std::vector<double> truth = truth_sensitivities(scene);
  const unsigned iterations = o.iterations > 0 ? o.iterations : 600;
  const double plan_time = o.time_given ? o.time : 600.0;
  progress("voxelising " + scene.name + " for its adjacent pairs");
  const engine::VoxelModel model(scene);
  const std::size_t adjacent_pairs = model.adjacency().size();
  // --from-active: every trial draws its answers from that run's fixed demonstration set.
  const bool fixed = !o.from_active.empty();
  std::map<std::pair<int, int>, FixedAnswer> answers;
  if (fixed) answers = fixed_answers(o.from_active, read_active_run(o.from_active, scene), scene);
  const learning::AdjacencyGraph adjacency = learning::adjacency_graph(model);
  const fs::path dir(o.out);
  fs::create_directories(dir / "trials");

  json header;
  header["format"] = "sensei-experiment";
  header["version"] = kFormatVersion;
  header["experiment"] = o.name;
  header["scene"] = scene.name;
  header["settings"] = {{"trials", o.trials},       {"time_s", plan_time},
                        {"iterations", iterations}, {"seed", o.seed},
                        {"samples", o.samples},     {"conservative", o.conservative},
                        {"refine", o.refine},       {"expert", "oracle"}};
  header["settings"]["answers"] =
      fixed ? "the fixed demonstration set of " + o.from_active : std::string("a new task each");
  header["shard"] = {{"index", shard.index}, {"count", shard.count}};
  header["notes"] = json::array();
  add_scene_objects(header, scene, truth);
  header["adjacent_pairs"] = adjacent_pairs;
  header["software_version"] = kVersion;

  json rows = json::array(), timing = json::array();
  const int mine = (o.trials - shard.index + shard.count - 1) / shard.count;
  int done = 0;
  for (int trial = shard.index; trial < o.trials && fixed; trial += shard.count) {
    const auto t0 = std::chrono::steady_clock::now();
    json row = fixed_set_trial(o, scene, adjacency, answers, trial);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    timing.push_back({{"trial", trial},
                      {"seconds", {{"total", seconds}, {"expert", 0.0}, {"learning", seconds}}}});
    ++done;
    progress("trial " + std::to_string(trial) + ": " +
             std::to_string(row["demonstrations"].get<int>()) + " of the fixed set's pairs, " +
             "ranking " + (row["ranking_complete"].get<bool>() ? "complete" : "incomplete") + " [" +
             fmt(seconds) + " s]; " + std::to_string(done) + " of " + std::to_string(mine) +
             " in this shard done");
    rows.push_back(std::move(row));
  }
  for (int trial = shard.index; trial < o.trials && !fixed; trial += shard.count) {
    ActiveOptions ao;
    ao.scene = scene_file;
    ao.expert = "oracle";
    ao.out = (dir / "trials" / std::to_string(trial)).string();
    ao.conservative = o.conservative;
    ao.fresh = true;
    ao.seed = trial_seed(o.seed, 0, 0, trial);
    ao.samples = o.samples;
    ao.plan_time = plan_time;
    ao.plan_iterations = iterations;
    ao.refine = o.refine;
    ao.progress_prefix = "sensei experiment: trial " + std::to_string(trial);
    json row = {{"trial", trial}, {"seed", ao.seed}, {"run", "trials/" + std::to_string(trial)}};
    const auto t0 = std::chrono::steady_clock::now();
    json seconds = json::object();
    try {
      const json d = run_active_learning(ao);
      row["status"] = "finished";
      row["demonstrations"] = d["questions"].size();
      row["ranking_complete"] = d["ranking"]["complete"];
      row["ordered_like_truth"] = d["ordered_like_truth"];
      row["learning_error"] = d["learning_error"];
      json values = json::object();
      for (const auto& obj : scene.objects) {
        values[obj.name] = d["sensitivities"].is_object() && d["sensitivities"].contains(obj.name)
                               ? d["sensitivities"][obj.name]
                               : json(nullptr);
      }
      row["sensitivities"] = values;
      json questions = json::array();
      int reached = 0;
      for (const auto& q : d["questions"]) {
        questions.push_back({{"a", q["a"]}, {"b", q["b"]}, {"preferred", q["preferred"]}});
        reached += q["reached"].get<bool>() ? 1 : 0;
      }
      row["reached"] = reached;
      row["questions"] = questions;
      seconds = d["seconds"];
    } catch (const InputError& e) {
      // The oracle could not demonstrate a task (e.g. no plan within the budget).
      row["status"] = "failed";
      row["error"] = e.what();
      progress("trial " + std::to_string(trial) + " failed: " + e.what());
    }
    seconds["total"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    rows.push_back(row);
    timing.push_back({{"trial", trial}, {"seconds", seconds}});
    ++done;
    progress("trial " + std::to_string(trial) + ": " +
             (row["status"] == "finished"
                  ? std::to_string(row["demonstrations"].get<int>()) + " demonstrations, ranking " +
                        (row["ranking_complete"].get<bool>() ? "complete" : "incomplete")
                  : std::string("failed")) +
             " [" + fmt(seconds["total"].get<double>()) + " s]; " + std::to_string(done) + " of " +
             std::to_string(mine) + " in this shard done");
  }
  write_outputs(dir, header, rows, timing);
  progress("wrote " + dir.string() + "/report.md in " +
           fmt(std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count()) +
           " s");
  return kExitOk;
}

int run_experiment(const ExperimentOptions& o) {
  if (o.name != "table1" && o.name != "planar" && o.name != "active" && o.name != "generalize") {
    throw CLI::ValidationError(
        "NAME", "expected table1, planar, active, generalize or merge, got \"" + o.name + "\"");
  }
  if (o.out.empty()) throw CLI::RequiredError("--out");
  if (o.trials < 1) throw CLI::ValidationError("--trials", "expected at least 1");
  if (!(o.time > 0.0)) throw CLI::ValidationError("--time", "expected a positive number");
  if (o.samples < 1) throw CLI::ValidationError("--samples", "expected at least 1");
  if (!std::isfinite(o.plan_margin))
    throw CLI::ValidationError("--plan-margin", "expected a number of metres");
  if (o.plan_rounds < 0) throw CLI::ValidationError("--plan-rounds", "expected 0 or more");
  if (o.plan_rounds > 0 && (!o.sensitivities.empty() || o.name == "active"))
    throw CLI::ValidationError("--plan-rounds",
                               "learns the sensitivities, so it takes neither --sensitivities nor "
                               "the active experiment");
  const Shard shard = parse_shard(o.shard);
  if (o.name == "active") return run_active_experiment(o, shard);
  if (o.name == "generalize" && !(o.offset > 0.0))
    throw CLI::ValidationError("--offset", "expected a positive number of metres");
  for (const auto& sc : o.scenarios) {
    if (sc != "offset_u+" && sc != "offset_u-" && sc != "offset_v+" && sc != "offset_v-" &&
        sc != "obstacle")
      throw CLI::ValidationError("--scenarios",
                                 "expected offset_u+, offset_u-, offset_v+, "
                                 "offset_v- or obstacle, got \"" +
                                     sc + "\"");
  }
  const bool table = o.name == "table1";
  // cube6 (planar: planar5) unless --scene names another.
  const std::string scene_name =
      !o.scene.empty() ? o.scene : (o.name == "planar" ? "planar5" : "cube6");
  const auto t_start = std::chrono::steady_clock::now();

  const engine::Scene scene =
      engine::load_scene(resolve_asset(scene_name, "scenes", ".json", "--scene"));
  // The seed's learning bounds: [0.1, 1000] from 500 for the 5DoF probe (Sec. 5.1), [1, 200]
  // from 100 for the planar one (Sec. 5.3).
  const bool cube = scene.probe_kind() == engine::ProbeKind::kFiveDof;
  const double lower = cube ? 0.1 : 1.0, upper = cube ? 1000.0 : 200.0,
               start = cube ? 500.0 : 100.0;
  const std::vector<double> truth = truth_sensitivities(scene);
  // An active run's tasks and demonstrations (checked before the slow work).
  json active_doc;
  if (!o.from_active.empty()) active_doc = read_active_run(o.from_active, scene);
  std::vector<std::string> task_names = o.tasks;
  if (active_doc.is_null() && task_names.empty()) task_names = bundled_tasks(scene.name);
  if (active_doc.is_null() && task_names.empty())
    throw InputError(
        "--tasks", "",
        "no bundled tasks for scene " + scene.name + ": give --tasks or --from-active");
  // Sensitivities from a file (read before the slow work, so a bad file fails at once).
  json notes = json::array();
  std::vector<double> s_hat;
  std::string source;
  if (!o.sensitivities.empty() || (!o.from_active.empty() && o.plan_rounds == 0)) {
    const std::string file = !o.sensitivities.empty()
                                 ? o.sensitivities
                                 : (fs::path(o.from_active) / "sensitivities.json").string();
    source = !o.sensitivities.empty()
                 ? "--sensitivities " + file
                 : "--from-active " + o.from_active + " (its sensitivities.json)";
    if (file == "truth") {
      s_hat = truth;
    } else {
      s_hat =
          planning_values(engine::sensitivities_for_scene(engine::read_sensitivities(file), scene),
                          scene, upper, notes);
    }
  }
  const fs::path dir(o.out);
  fs::create_directories(dir / "demos");
  fs::create_directories(dir / "plans");

  // Demonstrations: those of the active run, or the bundled scripted ones.
  DemonstrationSet set;
  if (!active_doc.is_null()) {
    set = active_demonstrations(o.from_active, active_doc, scene, o.tasks, dir);
    task_names.clear();
    for (const auto& t : set.tasks) task_names.push_back(t.name);
    progress("using the " + std::to_string(set.tasks.size()) +
             " demonstrations of the active run " + o.from_active);
  } else {
    set = scripted_demonstrations(task_names, scene, dir);
  }
  const std::vector<engine::DemonstrationTask>& tasks = set.tasks;
  const std::vector<std::string>& demo_files = set.files;
  const std::vector<std::vector<engine::Pose>>& demo_poses = set.poses;
  const std::vector<Demonstration>& demos = set.demos;

  // Otherwise learn them from the demonstrations.
  if (s_hat.empty()) {
    progress("learning sensitivities from the " + std::to_string(demo_files.size()) +
             " demonstrations (voxel features, " + std::to_string(o.samples) + " samples each)");
    LearnOptions lo;
    lo.demos = demo_files;
    lo.samples = o.samples;
    lo.seed = o.seed;
    lo.lower = lower;
    lo.upper = upper;
    lo.start = start;
    lo.plan_rounds = o.plan_rounds;
    const json learned = learn_sensitivities(lo);
    write_json(dir / "sensitivities.json", learned);
    std::vector<std::optional<double>> values;
    for (const auto& obj : scene.objects) {
      values.push_back(learned["sensitivities"].contains(obj.name)
                           ? std::optional<double>(learned["sensitivities"][obj.name].get<double>())
                           : std::nullopt);
    }
    s_hat = planning_values(values, scene, upper, notes);
    source = std::string("learned from the ") +
             (active_doc.is_null() ? "bundled scripted" : "active run's") + " demonstrations" +
             (o.plan_rounds > 0 ? " with --plan-rounds " + std::to_string(o.plan_rounds) : "") +
             ", sensitivities.json";
  }

  progress("building the voxel model of " + scene.name);
  const engine::VoxelModel model(scene);
  const engine::DeformationCost cost(model);
  // Plans keep the oracle's margin (a thicker cylinder probe; planar probes have none) and are
  // evaluated with the true probe, as the demonstrations are.
  const MarginPlanningModel margin_model(cost, o.plan_margin, "--plan-margin");

  // Header.
  json header;
  header["format"] = "sensei-experiment";
  header["version"] = kFormatVersion;
  header["experiment"] = o.name;
  header["scene"] = scene.name;
  header["settings"] = {{"trials", o.trials}, {"time_s", o.time},    {"iterations", o.iterations},
                        {"seed", o.seed},     {"tasks", task_names}, {"samples", o.samples}};
  header["settings"]["plan_margin_m"] = margin_model.margin();
  header["settings"]["plan_rounds"] = o.plan_rounds;
  header["settings"]["refine"] = o.refine;
  header["shard"] = {{"index", shard.index}, {"count", shard.count}};
  header["sensitivities_source"] = source;
  header["demonstrations_source"] =
      active_doc.is_null() ? std::string("the bundled scripted demonstrations")
                           : "the " + active_doc.value("expert", std::string("?")) +
                                 " expert's demonstrations of the active run " + o.from_active;
  header["sensitivities"] = json::object();
  for (std::size_t i = 0; i < scene.objects.size(); ++i)
    header["sensitivities"][scene.objects[i].name] = s_hat[i];
  header["notes"] = notes;
  add_scene_objects(header, scene, truth);
  header["software_version"] = kVersion;

  std::vector<PlanVariant> variants;
  if (table) {
    for (int b = 1; b <= 2; ++b) {
      std::string label = fmt(b * o.time) + " s/plan";
      if (o.iterations > 0) label += ", <= " + std::to_string(b * o.iterations) + " iterations";
      variants.push_back(
          {"budget" + std::to_string(b), label, b * o.time, b * o.iterations, s_hat});
    }
  } else if (o.name == "generalize") {
    variants.push_back({"recovered", "recovered", o.time, o.iterations, s_hat});
    variants.push_back({"uniform", "uniform (every S = 1)", o.time, o.iterations,
                        std::vector<double>(scene.objects.size(), 1.0)});
  } else {
    variants.push_back({"uniform", "uniform", o.time, o.iterations,
                        std::vector<double>(scene.objects.size(), 1.0)});
    variants.push_back({"recovered", "recovered", o.time, o.iterations, s_hat});
  }
  header["variants"] = json::array();
  for (const auto& v : variants) {
    header["variants"].push_back(
        {{"id", v.id}, {"label", v.label}, {"time_s", v.time}, {"iterations", v.iterations}});
  }
  header["demonstrations"] = json::array();
  std::vector<TruthEvaluation> demo_evals;
  for (std::size_t k = 0; k < tasks.size(); ++k) {
    const TruthEvaluation e = evaluate_under_truth(cost, demo_poses[k], truth);
    demo_evals.push_back(e);
    json sim = json::object();
    for (const auto& [name, v] : demos[k].sim_features) sim[name] = v;
    header["demonstrations"].push_back({{"task", tasks[k].name},
                                        {"pair", {tasks[k].pair.first, tasks[k].pair.second}},
                                        {"file", "demos/" + tasks[k].name + ".demo"},
                                        {"steps", demos[k].steps.size()},
                                        {"reached", demos[k].reached},
                                        {"evaluation", evaluation_json(scene, e)},
                                        {"sim_volumes_m3", sim}});
  }

  if (o.name == "generalize") {
    return run_generalize(o, shard, scene, truth, set, cost, margin_model.planning(), demo_evals,
                          variants, header, t_start);
  }

  // Trials.
  json rows = json::array(), timing = json::array();
  int done = 0;
  const int mine = (o.trials - shard.index + shard.count - 1) / shard.count;
  for (int trial = shard.index; trial < o.trials; trial += shard.count) {
    for (std::size_t v = 0; v < variants.size(); ++v) {
      for (std::size_t k = 0; k < tasks.size(); ++k) {
        planning::PlanSettings ps;
        ps.time_limit = variants[v].time;
        ps.max_iterations = variants[v].iterations;
        ps.refine_iterations = o.refine;
        ps.seed = trial_seed(o.seed, static_cast<int>(v), static_cast<int>(k), trial);
        const planning::PlanResult r =
            planning::plan(margin_model.planning(), tasks[k], variants[v].sensitivities, ps);
        const bool solved = r.status == planning::PlanStatus::kSolved;
        json row = {{"variant", variants[v].id},
                    {"task", tasks[k].name},
                    {"trial", trial},
                    {"seed", ps.seed},
                    {"status", solved ? "solved" : planning::to_string(r.status)}};
        std::string line = "trial " + std::to_string(trial) + " " + variants[v].id + " " +
                           tasks[k].name + ": " + planning::to_string(r.status);
        if (solved) {
          const TruthEvaluation e = evaluate_under_truth(cost, r.path.poses, truth);
          row["evaluation"] = evaluation_json(scene, e);
          row["volumes_flat"] = row["evaluation"]["volumes_m3"];
          row["class_cost_flat"] = row["evaluation"]["class_cost"];
          const std::string plan_file = "plans/" + variants[v].id + "-" + tasks[k].name + "-" +
                                        std::to_string(trial) + ".csv";
          row["plan"] = plan_file;
          engine::write_file_atomically((dir / plan_file).string(), engine::format_path(r.path));
          line +=
              ", true cost " + fmt(e.total) + " (demonstration " + fmt(demo_evals[k].total) + ")";
          if (trial == 0 && o.pictures) {
            fs::create_directories(dir / "compare");
            write_png((dir / "compare" / (variants[v].id + "-" + tasks[k].name + ".png")).string(),
                      comparison_picture(scene, tasks[k], demo_poses[k], r.path.poses,
                                         demo_evals[k], e, "", cv::Size(400, 300)));
          }
          if (trial == 0 && o.videos) {
            fs::create_directories(dir / "compare");
            progress("rendering the side-by-side video of " + tasks[k].name);
            write_comparison_video(
                (dir / "compare" / (variants[v].id + "-" + tasks[k].name + ".mp4")).string(), scene,
                tasks[k], demos[k], r.path.poses, truth, "", cv::Size(400, 300));
          }
        }
        json trace = json::array();
        for (const auto& [t, c] : r.best_cost_trace) trace.push_back({t, c});
        timing.push_back({{"variant", variants[v].id},
                          {"task", tasks[k].name},
                          {"trial", trial},
                          {"time_s", r.time},
                          {"iterations", r.iterations},
                          {"trace", trace}});
        rows.push_back(row);
        progress(line + " [" + fmt(r.time) + " s, " + std::to_string(r.iterations) +
                 " iterations]");
      }
    }
    ++done;
    progress("trial " + std::to_string(done) + " of " + std::to_string(mine) +
             " in this shard done");
  }
  write_outputs(dir, header, rows, timing);
  progress("wrote " + dir.string() + "/report.md in " +
           fmt(std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count()) +
           " s");
  return kExitOk;
}

// ---------------------------------------------------------------------------------------------
// Merging shards.

json read_json_file(const fs::path& file, const std::string& format) {
  const json j = engine::JsonReader::parse_file(file.string());
  engine::JsonReader(j, file.string()).expect_format(format, kFormatVersion);
  return j;
}

// Sort key of a row: variant order, task order, trial.
int merge_directories(const std::vector<std::string>& dirs, const std::string& out) {
  if (dirs.empty()) throw CLI::RequiredError("DIR");
  json header;
  std::set<int> shards;
  int count = 0;
  std::vector<json> rows, timing;
  for (const auto& d : dirs) {
    json h = read_json_file(fs::path(d) / "experiment.json", "sensei-experiment");
    const json t = read_json_file(fs::path(d) / "trials.json", "sensei-trials");
    const json tm = read_json_file(fs::path(d) / "timing.json", "sensei-timing");
    const int index = h["shard"]["index"], n = h["shard"]["count"];
    json comparable = h;
    comparable.erase("shard");
    if (header.is_null()) {
      header = comparable;
      count = n;
    } else if (comparable != header || n != count) {
      throw InputError((fs::path(d) / "experiment.json").string(), "",
                       "another experiment or other settings than " + dirs.front());
    }
    if (!shards.insert(index).second) {
      throw InputError((fs::path(d) / "experiment.json").string(), "shard.index",
                       "shard " + std::to_string(index) + " given twice");
    }
    for (const auto& r : t["trials"]) rows.push_back(r);
    for (const auto& r : tm["trials"]) timing.push_back(r);
    // Plans, demonstrations, pictures and (active) the trials' run folders.
    for (const char* sub : {"plans", "demos", "compare", "trials"}) {
      const fs::path from = fs::path(d) / sub;
      if (!fs::is_directory(from)) continue;
      fs::create_directories(fs::path(out) / sub);
      for (const auto& e : fs::recursive_directory_iterator(from)) {
        const fs::path to = fs::path(out) / sub / fs::relative(e.path(), from);
        if (e.is_directory()) {
          fs::create_directories(to);
          continue;
        }
        if (fs::exists(to) && fs::equivalent(e.path(), to)) continue;
        fs::create_directories(to.parent_path());
        fs::copy_file(e.path(), to, fs::copy_options::overwrite_existing);
      }
    }
    if (fs::exists(fs::path(d) / "sensitivities.json")) {
      fs::create_directories(out);
      if (!fs::exists(fs::path(out) / "sensitivities.json") ||
          !fs::equivalent(fs::path(d) / "sensitivities.json",
                          fs::path(out) / "sensitivities.json")) {
        fs::copy_file(fs::path(d) / "sensitivities.json", fs::path(out) / "sensitivities.json",
                      fs::copy_options::overwrite_existing);
      }
    }
  }
  if (static_cast<int>(shards.size()) != count) {
    std::string missing;
    for (int i = 0; i < count; ++i) {
      if (!shards.count(i)) missing += (missing.empty() ? "" : ", ") + std::to_string(i);
    }
    throw InputError(dirs.front(), "shard",
                     "shards missing of " + std::to_string(count) + ": " + missing);
  }
  sort_rows(header, rows);
  sort_rows(header, timing);
  header["shard"] = {{"index", 0}, {"count", 1}};
  write_outputs(out, header, json(rows), json(timing));
  progress("merged " + std::to_string(dirs.size()) + " shards (" + std::to_string(rows.size()) +
           " rows) into " + out);
  return kExitOk;
}

}  // namespace

void add_experiment_command(CLI::App& parent, int& exit_code) {
  auto o = std::make_shared<ExperimentOptions>();
  CLI::App* e = parent.add_subcommand(
      "experiment", "The seed's experiments (table1, active, generalize, planar) and merge");
  e->add_option("NAME", o->name, "table1, active, generalize or planar");
  e->add_option("--trials", o->trials, "Planning trials per task and budget")
      ->capture_default_str();
  CLI::Option* time_option =
      e->add_option("--time", o->time,
                    "Planning time per plan in seconds (table1 also runs 2x; active: the "
                    "oracle's RRT* seconds per task, default 600)")
          ->capture_default_str();
  e->add_option("--iterations", o->iterations,
                "Also stop each plan after this many RRT* iterations (2x for the second budget; "
                "active: the oracle's RRT* iterations per task, default 600)");
  e->add_flag("--conservative", o->conservative, "active: ask every adjacent pair once");
  e->add_option("--offset", o->offset,
                "generalize: offset of the moved targets from the demonstrated one (m)")
      ->capture_default_str();
  e->add_option("--scene", o->scene,
                "Scene file or bundled scene name (default cube6; planar: planar5)");
  e->add_option("--refine", o->refine,
                "Plans (and the oracle in active): local moves refining each path after RRT* "
                "(0: off)")
      ->capture_default_str();
  e->add_option("--plan-margin", o->plan_margin,
                "Plans: cylinder probe margin in m (< 0: one voxel, as the oracle's "
                "demonstrations; 0: the true probe); plans are evaluated with the true probe")
      ->capture_default_str();
  e->add_option("--scenarios", o->scenarios,
                "generalize: the scenarios to plan (default all: offset_u+, offset_u-, offset_v+, "
                "offset_v-, obstacle)")
      ->delimiter(',');
  e->add_option("--seed", o->seed, "Seed of the run (trial seeds derive from it)")
      ->capture_default_str();
  e->add_option("--shard", o->shard, "Run every N-th trial starting at I (I/N)")
      ->capture_default_str();
  e->add_option("--out", o->out, "Output directory");
  e->add_option("--sensitivities", o->sensitivities,
                "Sensitivities file (or 'truth'); default: learn them from the demonstrations");
  e->add_option("--from-active", o->from_active,
                "Use the tasks, demonstrations (DIR/tasks, DIR/demos) and sensitivities "
                "(DIR/sensitivities.json) of a `sensei active` run folder");
  e->add_option("--tasks", o->tasks,
                "Bundled task names (default: all of the scene); with --from-active, the run's "
                "task stems (NN-A-B) or task names")
      ->delimiter(',');
  e->add_option("--samples", o->samples, "Samples per demonstration when learning")
      ->capture_default_str();
  e->add_option("--plan-rounds", o->plan_rounds,
                "table1, generalize, planar: learn the sensitivities (with --from-active: again, "
                "from its demonstrations) with this many plan rounds (sensei learn --plan-rounds)")
      ->capture_default_str();
  e->add_flag("!--no-pictures", o->pictures, "No side-by-side pictures in compare/");
  e->add_flag("--videos", o->videos,
              "Also write side-by-side videos (trial 0 of each variant and task) to compare/");
  auto merge_dirs = std::make_shared<std::vector<std::string>>();
  auto merge_out = std::make_shared<std::string>();
  CLI::App* m = e->add_subcommand("merge", "Combine shard directories into the tables of one run");
  m->add_option("DIR", *merge_dirs, "Shard directories")->required();
  m->add_option("--out", *merge_out, "Output directory")->required();
  m->callback([merge_dirs, merge_out, &exit_code] {
    exit_code = merge_directories(*merge_dirs, *merge_out);
  });
  e->callback([o, e, time_option, &exit_code] {
    if (e->got_subcommand("merge")) return;
    if (o->name.empty()) throw CLI::RequiredError("NAME");
    o->time_given = time_option->count() > 0;
    exit_code = run_experiment(*o);
  });
}

}  // namespace sensei::app
