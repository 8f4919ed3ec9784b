/// \file
/// \brief `sensei experiment`: writing a directory's outputs, and merging shards.

#include "experiment_internal.hpp"

#include <algorithm>
#include <stdexcept>

#include "sensei/app/experiment/experiment_record.hpp"
#include "sensei/app/html_report.hpp"

namespace sensei::app::experiment {

namespace {

// The report's first lines: scene, trials, seed, shards, sources, notes, margin.
void report_preamble(std::ostringstream& md, const json& header) {
  const std::string experiment = header["experiment"];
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
      md << " " << name << " = " << format_number(value);
    md << "\n\n";
  }
  for (const auto& note : header["notes"]) md << "- " << note.get<std::string>() << "\n";
  if (header["settings"].value("plan_margin_m", 0.0) > 0.0) {
    md << "\nPlans keep the oracle's margin: RRT* plans with the cylinder probe "
       << format_number(1000 * header["settings"]["plan_margin_m"].get<double>())
       << " mm thicker (`--plan-margin`); demonstrations and plans are measured with the true "
          "probe.\n\n";
  }
}

// The active experiment's report body (seed Sec. 5.2).
void active_report(std::ostringstream& md, const json& header, const Tables& t,
                   const json& timing) {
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
       << format_number(header["settings"]["time_s"])
       << (header["settings"]["conservative"].get<bool>() ? " --conservative" : "")
       << "` into `trials/TRIAL/` (seed per trial in trials.csv). Recovered values are learned "
          "within the bounds [0.1, 1000]; an object no demonstration deforms has no value "
          "(\"-\").\n\n";
  }
  md << t.markdown << "\n";
  md << "## Time\n\n| trial | seconds | of which expert (oracle planning) | learning |\n"
        "|---|---|---|---|\n";
  for (const auto& r : timing) {
    md << "| " << r["trial"] << " | " << format_number(r["seconds"].value("total", 0.0)) << " | "
       << format_number(r["seconds"].value("expert", 0.0)) << " | "
       << format_number(r["seconds"].value("learning", 0.0)) << " |\n";
  }
  md << "\nFiles: `active_summary.json`, `active_counts.csv`, `active_sensitivities.csv`, "
        "`trials.csv`, `trials.json`, `timing.json`, `active.png` and `.svg`"
     << (fixed ? "" : ", `trials/TRIAL/` (each a `sensei active` run folder)")
     << " (docs/formats.md, \"Experiment directory\").\n";
}

// How the generalize experiment's scenarios are made, and where its obstacles sit.
void generalize_report_intro(std::ostringstream& md, const json& header) {
  const std::string cm = format_number(100 * header["settings"]["offset_m"].get<double>());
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
       << (ob.contains("size_m") ? format_number(ob["size_m"]) : "-") << " | "
       << (ob.contains("path_fraction") ? format_number(ob["path_fraction"]) : "-") << " | "
       << (ob.contains("demonstration_valid")
               ? (ob["demonstration_valid"].get<bool>() ? "no" : "yes")
               : std::string("-"))
       << (ob.contains("note") ? " (" + ob["note"].get<std::string>() + ")" : "") << " |\n";
  }
}

// Mean planning time and iterations per variant.
// The plots, then every comparison picture (shown) and video (linked) in compare/, by name.
void pictures_section(std::ostringstream& md, const fs::path& dir, const std::vector<Plot>& plots) {
  md << "\n## Pictures\n\n";
  for (const auto& plot : plots)
    md << "![" << plot.name << "](" << plot.name << ".png) ([SVG](" << plot.name << ".svg))\n\n";
  std::vector<std::string> compare;
  if (fs::is_directory(dir / "compare")) {
    for (const auto& entry : fs::directory_iterator(dir / "compare")) {
      const std::string ext = entry.path().extension().string();
      if (ext == ".png" || ext == ".mp4") compare.push_back(entry.path().filename().string());
    }
  }
  std::sort(compare.begin(), compare.end());
  if (compare.empty()) return;
  md << "Demonstration (left) against plan (right), first trial of each variant and task "
        "(`compare/`):\n\n";
  for (const auto& file : compare) {
    const bool video = fs::path(file).extension() == ".mp4";
    md << (video ? "[" : "![") << "compare/" << file << "](compare/" << file << ")\n\n";
  }
}

void planning_time_section(std::ostringstream& md, const json& header, const json& timing) {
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
    md << "| " << v.label << " | " << secs.size() << " | " << format_number(mean_std(secs).first)
       << " | " << format_number(mean_std(its).first) << " |\n";
  }
}

}  // namespace

void write_outputs(const fs::path& dir, const json& header, const json& rows, const json& timing) {
  fs::create_directories(dir);
  const std::string experiment = header["experiment"];
  Tables t;
  std::string table_name, trials_text;
  std::vector<Plot> plots;
  if (experiment == "table1" || experiment == "planar") {
    const bool t1 = experiment == "table1";
    t = t1 ? table1(header, rows) : table2(header, rows);
    table_name = t1 ? "table1" : "table2";
    trials_text = trials_csv(header, rows);
    if (t1) plots.push_back(class_bar_plot(header, rows));
    plots.push_back(cost_time_plot(timing));
  } else if (experiment == "generalize") {
    t = table_generalize(header, rows);
    table_name = "generalize";
    trials_text = trials_csv(header, rows);
    plots.push_back(generalize_bar_plot(header, rows));
    plots.push_back(cost_time_plot(timing));
  } else if (experiment == "active") {
    t = table_active(header, rows);
    table_name = "active_summary";
    trials_text = active_trials_csv(header, rows);
    plots.push_back(active_plot(header, rows));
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
  for (const auto& plot : plots) write_plot(dir, plot);

  // report.md
  std::ostringstream md;
  report_preamble(md, header);
  if (experiment == "active") {
    active_report(md, header, t, timing);
    pictures_section(md, dir, plots);
    engine::write_file_atomically((dir / "report.md").string(), md.str());
    write_html_report(dir.string(), "sensei experiment " + experiment);
    return;
  }
  if (experiment == "generalize") {
    generalize_report_intro(md, header);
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
  planning_time_section(md, header, timing);
  md << "\nFiles: `" << table_name << ".csv`, `" << table_name
     << ".json`, `trials.csv`, "
        "`trials.json`, `timing.json`, `cost_vs_time.png`"
     << (experiment != "planar" ? ", `class_costs.png`" : "") << " (each also as `.svg`)"
     << ", `demos/`, `plans/`, `compare/` (docs/formats.md, \"Experiment directory\").\n";
  pictures_section(md, dir, plots);
  engine::write_file_atomically((dir / "report.md").string(), md.str());
  write_html_report(dir.string(), "sensei experiment " + experiment);
}

int finish_run(const fs::path& dir, const json& header, const json& rows, const json& timing,
               std::chrono::steady_clock::time_point t_start) {
  write_outputs(dir, header, rows, timing);
  progress("wrote " + dir.string() + "/report.md in " +
           format_number(
               std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count()) +
           " s");
  return kExitOk;
}

// Sort key of a row: variant order, task order, trial.
namespace {

// Copies a shard's plans, demonstrations, pictures, (active) trial run folders and
// sensitivities into `out`.
void copy_shard_files(const fs::path& d, const fs::path& out) {
  for (const char* sub : {"plans", "demos", "compare", "trials"}) {
    const fs::path from = d / sub;
    if (!fs::is_directory(from)) continue;
    fs::create_directories(out / sub);
    for (const auto& e : fs::recursive_directory_iterator(from)) {
      const fs::path to = out / sub / fs::relative(e.path(), from);
      if (e.is_directory()) {
        fs::create_directories(to);
        continue;
      }
      if (fs::exists(to) && fs::equivalent(e.path(), to)) continue;
      fs::create_directories(to.parent_path());
      fs::copy_file(e.path(), to, fs::copy_options::overwrite_existing);
    }
  }
  if (fs::exists(d / "sensitivities.json")) {
    fs::create_directories(out);
    if (!fs::exists(out / "sensitivities.json") ||
        !fs::equivalent(d / "sensitivities.json", out / "sensitivities.json")) {
      fs::copy_file(d / "sensitivities.json", out / "sensitivities.json",
                    fs::copy_options::overwrite_existing);
    }
  }
}

}  // namespace

int merge_directories(const std::vector<std::string>& dirs, const std::string& out) {
  if (dirs.empty()) throw std::invalid_argument("experiment merge: no shard directories given");
  json header;
  std::set<int> shards;
  int count = 0;
  std::vector<json> rows, timing;
  // Every shard is read and checked before anything is written.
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
  }
  if (static_cast<int>(shards.size()) != count) {
    std::string missing;
    for (int i = 0; i < count; ++i) {
      if (!shards.count(i)) missing += (missing.empty() ? "" : ", ") + std::to_string(i);
    }
    throw InputError(dirs.front(), "shard",
                     "shards missing of " + std::to_string(count) + ": " + missing);
  }
  pipeline::RunRecord record(merge_run_start(dirs, out));
  for (const auto& d : dirs) copy_shard_files(d, out);
  sort_rows(header, rows);
  sort_rows(header, timing);
  header["shard"] = {{"index", 0}, {"count", 1}};
  write_outputs(out, header, json(rows), json(timing));
  record.finish({}, progress);
  progress("merged " + std::to_string(dirs.size()) + " shards (" + std::to_string(rows.size()) +
           " rows) into " + out);
  return kExitOk;
}

}  // namespace sensei::app::experiment
