#include "experiment_command.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <set>
#include <sstream>
#include <tuple>

#include "assets.hpp"
#include "cli.hpp"
#include "compare_command.hpp"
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
  std::vector<std::string> tasks;
  int samples = 100;
  bool videos = false;
  bool pictures = true;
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
  std::string csv;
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
        << "_E_std";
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
      csv << "," << fmt(tm) << "," << fmt(ts) << "," << fmt(em) << "," << fmt(es);
      md << "; E " << fmt(em) << " [" << fmt(es) << "], " << solved.size() << "/" << n << " solved";
      entry["planned"][v.id] = {{"trials", n},
                                {"solved", solved.size()},
                                {"class_cost", per_class},
                                {"total", {{"mean", tm}, {"std", ts}}},
                                {"error", {{"mean", em}, {"std", es}}}};
    }
    csv << "\n";
    md << " |\n";
    table_rows.push_back(entry);
  }
  t.csv = csv.str();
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
  t.csv = csv.str();
  t.markdown = md.str();
  t.table = {{"format", "sensei-table"},
             {"version", kFormatVersion},
             {"table", "table2"},
             {"task", task},
             {"units", "deformation V_i in m^3 (voxel cost); cost S x m^3"},
             {"rows", table_rows}};
  return t;
}

std::string trials_csv(const json& header, const json& rows) {
  std::vector<std::string> objects;
  for (const auto& o : header["objects"]) objects.push_back(o["name"]);
  std::vector<std::string> labels = header["class_labels"];
  std::ostringstream csv;
  csv << "variant,task,trial,seed,status";
  for (const auto& o : objects) csv << ",V_" << o;
  for (const auto& c : labels) csv << ",cost_" << c;
  csv << ",true_cost\n";
  for (const auto& r : rows) {
    csv << r["variant"].get<std::string>() << "," << r["task"].get<std::string>() << ","
        << r["trial"].get<int>() << "," << r["seed"].get<std::uint32_t>() << ","
        << r["status"].get<std::string>();
    const bool solved = r["status"] == "solved";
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
// Writing a directory's outputs from its header, rows and timing.

void write_json(const fs::path& file, const json& j) {
  engine::write_file_atomically(file.string(), j.dump(2) + "\n");
}

void write_outputs(const fs::path& dir, const json& header, const json& rows, const json& timing) {
  fs::create_directories(dir);
  const std::string experiment = header["experiment"];
  const Tables t = experiment == "table1" ? table1(header, rows) : table2(header, rows);
  const std::string table_name = experiment == "table1" ? "table1" : "table2";
  write_json(dir / "experiment.json", header);
  write_json(dir / "trials.json", {{"format", "sensei-trials"},
                                   {"version", kFormatVersion},
                                   {"experiment", experiment},
                                   {"trials", rows}});
  engine::write_file_atomically((dir / "trials.csv").string(), trials_csv(header, rows));
  write_json(dir / "timing.json", {{"format", "sensei-timing"},
                                   {"version", kFormatVersion},
                                   {"experiment", experiment},
                                   {"trials", timing}});
  engine::write_file_atomically((dir / (table_name + ".csv")).string(), t.csv);
  write_json(dir / (table_name + ".json"), t.table);
  if (experiment == "table1")
    write_png((dir / "class_costs.png").string(), class_bar_plot(header, rows));
  write_png((dir / "cost_vs_time.png").string(), cost_time_plot(timing));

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
  md << "Sensitivities used for planning (" << header["sensitivities_source"].get<std::string>()
     << "):";
  for (const auto& [name, value] : header["sensitivities"].items())
    md << " " << name << " = " << fmt(value);
  md << "\n\n";
  for (const auto& note : header["notes"]) md << "- " << note.get<std::string>() << "\n";
  md << "\n## "
     << (experiment == "table1"
             ? "Table 1 (costs under the ground truth, S x m^3; mean [std] over solved trials)"
             : "Table 2 (deformation V_i in m^3; plans mean [std] over solved trials)")
     << "\n\n"
     << t.markdown << "\n";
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
     << (experiment == "table1" ? ", `class_costs.png`" : "")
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

int run_experiment(const ExperimentOptions& o) {
  if (o.name == "active" || o.name == "generalize") {
    std::cerr << "sensei: error: experiment \"" << o.name
              << "\" is not available yet (issue 9: needs `sensei active`); use table1 or planar\n";
    return kExitUsage;
  }
  if (o.name != "table1" && o.name != "planar") {
    throw CLI::ValidationError(
        "NAME", "expected table1, planar, active, generalize or merge, got \"" + o.name + "\"");
  }
  if (o.out.empty()) throw CLI::RequiredError("--out");
  if (o.trials < 1) throw CLI::ValidationError("--trials", "expected at least 1");
  if (!(o.time > 0.0)) throw CLI::ValidationError("--time", "expected a positive number");
  const Shard shard = parse_shard(o.shard);
  const bool table = o.name == "table1";
  const std::string scene_name = table ? "cube6" : "planar5";
  const double lower = table ? 0.1 : 1.0, upper = table ? 1000.0 : 200.0,
               start = table ? 500.0 : 100.0;
  const auto t_start = std::chrono::steady_clock::now();

  const engine::Scene scene =
      engine::load_scene(resolve_asset(scene_name, "scenes", ".json", "NAME"));
  const std::vector<double> truth = truth_sensitivities(scene);
  std::vector<std::string> task_names = o.tasks.empty() ? bundled_tasks(scene_name) : o.tasks;
  if (task_names.empty()) throw InputError("--tasks", "", "no tasks for scene " + scene_name);
  // Sensitivities from a file (read before the slow work, so a bad file fails at once).
  json notes = json::array();
  std::vector<double> s_hat;
  std::string source;
  if (!o.sensitivities.empty() || !o.from_active.empty()) {
    const std::string file = !o.sensitivities.empty()
                                 ? o.sensitivities
                                 : (fs::path(o.from_active) / "sensitivities.json").string();
    source =
        !o.sensitivities.empty() ? "--sensitivities " + file : "--from-active " + o.from_active;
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

  // Demonstrations: the bundled scripted ones.
  std::vector<engine::DemonstrationTask> tasks;
  std::vector<std::string> demo_files;
  std::vector<std::vector<engine::Pose>> demo_poses;
  std::vector<Demonstration> demos;
  for (const auto& name : task_names) {
    const std::string task_file = resolve_asset(name, "tasks", ".json", "--tasks");
    engine::DemonstrationTask task = engine::read_task(task_file, scene);
    const std::string input = resolve_asset(name, "inputs", ".json", "--tasks");
    auto device = open_input_device("script:" + input);
    const std::string file = (dir / "demos" / (task.name + ".demo")).string();
    progress("recording the scripted demonstration of " + task.name);
    Demonstration demo = record_demonstration(scene, task, *device, file, true);
    if (!demo.reached)
      progress("warning: the demonstration of " + task.name + " does not reach its target");
    demo_poses.push_back(demonstration_poses(demo, task));
    demo_files.push_back(file);
    demos.push_back(std::move(demo));
    tasks.push_back(std::move(task));
  }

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
    const json learned = learn_sensitivities(lo);
    write_json(dir / "sensitivities.json", learned);
    std::vector<std::optional<double>> values;
    for (const auto& obj : scene.objects) {
      values.push_back(learned["sensitivities"].contains(obj.name)
                           ? std::optional<double>(learned["sensitivities"][obj.name].get<double>())
                           : std::nullopt);
    }
    s_hat = planning_values(values, scene, upper, notes);
    source = "learned from the bundled scripted demonstrations, sensitivities.json";
  }

  progress("building the voxel model of " + scene.name);
  const engine::VoxelModel model(scene);
  const engine::DeformationCost cost(model);

  // Header.
  json header;
  header["format"] = "sensei-experiment";
  header["version"] = kFormatVersion;
  header["experiment"] = o.name;
  header["scene"] = scene.name;
  header["settings"] = {{"trials", o.trials}, {"time_s", o.time},    {"iterations", o.iterations},
                        {"seed", o.seed},     {"tasks", task_names}, {"samples", o.samples}};
  header["shard"] = {{"index", shard.index}, {"count", shard.count}};
  header["sensitivities_source"] = source;
  header["sensitivities"] = json::object();
  for (std::size_t i = 0; i < scene.objects.size(); ++i)
    header["sensitivities"][scene.objects[i].name] = s_hat[i];
  header["notes"] = notes;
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
  header["software_version"] = kVersion;

  struct PlanVariant {
    std::string id, label;
    double time;
    unsigned iterations;
    std::vector<double> sensitivities;
  };
  std::vector<PlanVariant> variants;
  if (table) {
    for (int b = 1; b <= 2; ++b) {
      std::string label = fmt(b * o.time) + " s/plan";
      if (o.iterations > 0) label += ", <= " + std::to_string(b * o.iterations) + " iterations";
      variants.push_back(
          {"budget" + std::to_string(b), label, b * o.time, b * o.iterations, s_hat});
    }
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
        ps.seed = trial_seed(o.seed, static_cast<int>(v), static_cast<int>(k), trial);
        const planning::PlanResult r =
            planning::plan(cost, tasks[k], variants[v].sensitivities, ps);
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
    // Plans, demonstrations and pictures.
    for (const char* sub : {"plans", "demos", "compare"}) {
      const fs::path from = fs::path(d) / sub;
      if (!fs::is_directory(from)) continue;
      fs::create_directories(fs::path(out) / sub);
      for (const auto& e : fs::directory_iterator(from)) {
        const fs::path to = fs::path(out) / sub / e.path().filename();
        if (fs::exists(to) && fs::equivalent(e.path(), to)) continue;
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
  // One run's order: trial, then variant, then task.
  std::vector<std::string> variant_order, task_order = header["settings"]["tasks"];
  for (const auto& v : header["variants"]) variant_order.push_back(v["id"]);
  auto key = [&](const json& r) {
    const auto vi =
        std::find(variant_order.begin(), variant_order.end(), r["variant"].get<std::string>()) -
        variant_order.begin();
    const auto ti = std::find(task_order.begin(), task_order.end(), r["task"].get<std::string>()) -
                    task_order.begin();
    return std::make_tuple(r["trial"].get<int>(), vi, ti);
  };
  auto by_key = [&](const json& a, const json& b) { return key(a) < key(b); };
  std::sort(rows.begin(), rows.end(), by_key);
  std::sort(timing.begin(), timing.end(), by_key);
  header["shard"] = {{"index", 0}, {"count", 1}};
  write_outputs(out, header, json(rows), json(timing));
  progress("merged " + std::to_string(dirs.size()) + " shards (" + std::to_string(rows.size()) +
           " plans) into " + out);
  return kExitOk;
}

}  // namespace

void add_experiment_command(CLI::App& parent, int& exit_code) {
  auto o = std::make_shared<ExperimentOptions>();
  CLI::App* e = parent.add_subcommand(
      "experiment",
      "The seed's experiments (table1, planar; active, generalize not yet) and merge");
  e->add_option("NAME", o->name, "table1, planar (active, generalize: not yet available)");
  e->add_option("--trials", o->trials, "Planning trials per task and budget")
      ->capture_default_str();
  e->add_option("--time", o->time, "Planning time per plan in seconds (table1 also runs 2x)")
      ->capture_default_str();
  e->add_option("--iterations", o->iterations,
                "Also stop each plan after this many RRT* iterations (2x for the second budget)");
  e->add_option("--seed", o->seed, "Seed of the run (trial seeds derive from it)")
      ->capture_default_str();
  e->add_option("--shard", o->shard, "Run every N-th trial starting at I (I/N)")
      ->capture_default_str();
  e->add_option("--out", o->out, "Output directory");
  e->add_option("--sensitivities", o->sensitivities,
                "Sensitivities file (or 'truth'); default: learn them from the demonstrations");
  e->add_option("--from-active", o->from_active,
                "Use DIR/sensitivities.json of a `sensei active` output directory");
  e->add_option("--tasks", o->tasks, "Bundled task names (default: all of the scene)")
      ->delimiter(',');
  e->add_option("--samples", o->samples, "Samples per demonstration when learning")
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
  e->callback([o, e, &exit_code] {
    if (e->got_subcommand("merge")) return;
    if (o->name.empty()) throw CLI::RequiredError("NAME");
    exit_code = run_experiment(*o);
  });
}

}  // namespace sensei::app
