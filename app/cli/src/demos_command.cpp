#include "commands.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli.hpp"
#include "sensei/app/assets.hpp"
#include "sensei/app/capture/recording.hpp"
#include "sensei/engine/error.hpp"
#include "sensei/engine/scene_loader.hpp"

namespace sensei::app::cli {
using capture::Demonstration;
using capture::read_demonstration;
using capture::repair_demonstration;
using capture::RepairResult;
using capture::scene_hash;

namespace {

using nlohmann::json;

// What `demos list` and `demos show` print of one demonstration.
json describe(const Demonstration& demo) {
  // The embedded task is checked only against its scene (on replay): here, what it says, shown
  // only when it has the right types.
  const json task = json::parse(demo.task_json);
  const json name = task.is_object() && task.contains("name") && task["name"].is_string()
                        ? task["name"]
                        : json("");
  const json pair = task.is_object() && task.contains("pair") && task["pair"].is_array()
                        ? task["pair"]
                        : json::array();
  json j = {{"file", demo.file},
            {"scene", demo.scene_name},
            {"scene_hash", demo.scene_hash},
            {"task", name},
            {"pair", pair},
            {"device", demo.device},
            {"date", demo.date},
            {"software_version", demo.software_version},
            {"simulator_version", demo.simulator_version},
            {"time_step", demo.time_step},
            {"steps", demo.steps.size()},
            {"seconds", static_cast<double>(demo.steps.size()) * demo.time_step},
            {"status", demo.complete ? capture::take_status_name(demo.status) : "incomplete"},
            {"reached", demo.complete ? json(demo.reached) : json(nullptr)},
            {"confirmed_short", demo.confirmed_short},
            {"sim_features", demo.sim_features},
            {"voxel_features", demo.voxel_features},
            {"warnings", demo.physics_warnings}};
  if (!demo.steps.empty()) {
    const engine::Pose& last = demo.steps.back().pose;
    j["final_position"] = {last.position.x(), last.position.y(), last.position.z()};
  }
  return j;
}

// "L1 2.1e-06, M1 3.0e-07": the objects with a feature, largest first.
std::string feature_summary(const std::map<std::string, double>& features) {
  std::vector<std::pair<std::string, double>> nonzero;
  for (const auto& [name, value] : features)
    if (value > 0) nonzero.emplace_back(name, value);
  std::sort(nonzero.begin(), nonzero.end(),
            [](const auto& a, const auto& b) { return a.second > b.second; });
  std::ostringstream s;
  for (std::size_t i = 0; i < nonzero.size(); ++i) {
    char number[32];
    std::snprintf(number, sizeof number, "%.2e", nonzero[i].second);
    s << (i ? ", " : "") << nonzero[i].first << " " << number;
  }
  return nonzero.empty() ? (features.empty() ? "-" : "none") : s.str();
}

struct ListOptions {
  std::string dir;
  bool as_json = false;
};

int run_list(const ListOptions& options) {
  namespace fs = std::filesystem;
  std::error_code error;
  if (!fs::is_directory(options.dir, error)) {
    throw engine::InputError(options.dir, "DIR", "not a directory");
  }
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(options.dir)) {
    if (entry.is_regular_file() && entry.path().extension() == ".demo") {
      files.push_back(entry.path().string());
    }
  }
  std::sort(files.begin(), files.end());
  json rows = json::array();
  for (const std::string& file : files) {
    try {
      rows.push_back(describe(read_demonstration(file)));
    } catch (const engine::InputError& e) {
      // A cut last record: say so and point at repair; anything else: say what is wrong.
      json row = {{"file", file}, {"status", "unreadable"}, {"error", e.what()}};
      try {
        const Demonstration partial = read_demonstration(file, /*allow_truncated_tail=*/true);
        row = describe(partial);
        row["status"] = "truncated";
      } catch (const engine::InputError&) {
      }
      rows.push_back(row);
    }
  }
  if (options.as_json) {
    std::cout << json({{"dir", options.dir}, {"demonstrations", rows}}).dump(2) << "\n";
    return kExitOk;
  }
  std::printf("%-28s %-14s %-7s %8s %-11s %-11s %s\n", "file", "task", "pair", "seconds", "status",
              "target", "sim features (m^3)");
  for (const json& row : rows) {
    const std::string name = fs::path(row["file"].get<std::string>()).filename().string();
    if (row["status"] == "unreadable") {
      std::printf("%-28s %s\n", name.c_str(), row["error"].get<std::string>().c_str());
      continue;
    }
    std::string pair = "-";
    if (row["pair"].size() == 2) {
      pair = row["pair"][0].get<std::string>() + "," + row["pair"][1].get<std::string>();
    }
    std::map<std::string, double> features = row["sim_features"];
    // "short*": short of the target, confirmed as an answer by the person.
    const std::string target = row["reached"].is_null()              ? "-"
                               : row["reached"].get<bool>()          ? "reached"
                               : row.value("confirmed_short", false) ? "short*"
                                                                     : "not reached";
    std::printf("%-28s %-14s %-7s %8.2f %-11s %-11s %s\n", name.c_str(),
                row["task"].get<std::string>().c_str(), pair.c_str(), row["seconds"].get<double>(),
                row["status"].get<std::string>().c_str(), target.c_str(),
                feature_summary(features).c_str());
  }
  std::printf("%zu demonstration%s in %s\n", rows.size(), rows.size() == 1 ? "" : "s",
              options.dir.c_str());
  return kExitOk;
}

struct ShowOptions {
  std::string demo;
  bool as_json = false;
};

int run_show(const ShowOptions& options) {
  const Demonstration demo = read_demonstration(options.demo);
  const json j = describe(demo);
  if (options.as_json) {
    std::cout << j.dump(2) << "\n";
    return kExitOk;
  }
  std::cout << demo.file << "\n"
            << "  scene     " << demo.scene_name << " (hash " << demo.scene_hash << ")\n"
            << "  task      " << j["task"].get<std::string>() << ", pair " << j["pair"].dump()
            << "\n"
            << "  device    " << demo.device << "\n"
            << "  recorded  " << demo.date << " by sensei " << demo.software_version << "\n"
            << "  steps     " << demo.steps.size() << " of " << demo.time_step << " s ("
            << j["seconds"].get<double>() << " s)\n"
            << "  status    " << j["status"].get<std::string>()
            << (demo.complete ? (demo.reached ? ", target reached" : ", target not reached")
                              : " (run 'sensei demos repair')")
            << "\n";
  if (demo.complete) {
    std::cout << "  features  object      sim (m^3)     voxel (m^3)\n";
    for (const auto& [name, value] : demo.sim_features) {
      const auto voxel = demo.voxel_features.find(name);
      char line[96];
      std::snprintf(line, sizeof line, "            %-10s %12.4e %14.4e\n", name.c_str(), value,
                    voxel == demo.voxel_features.end() ? 0.0 : voxel->second);
      std::cout << line;
    }
  }
  for (const std::string& w : demo.physics_warnings) std::cout << "  warning   " << w << "\n";
  return kExitOk;
}

struct RepairOptions {
  std::string demo, scene, out;
  bool as_json = false;
};

int run_repair(const RepairOptions& options) {
  const Demonstration header = read_demonstration(options.demo, /*allow_truncated_tail=*/true);
  const engine::Scene scene = engine::load_scene(resolve_asset(
      options.scene.empty() ? header.scene_name : options.scene, "scenes", ".json", "--scene"));
  const std::string out = options.out.empty() ? options.demo : options.out;
  const RepairResult r = repair_demonstration(scene, options.demo, out);
  if (options.as_json) {
    json j = describe(r.demo);
    j["was_complete"] = r.was_complete;
    j["recovered_steps"] = r.recovered_steps;
    j["dropped_bytes"] = r.dropped_bytes;
    j["written"] = r.was_complete ? json(nullptr) : json(out);
    std::cout << j.dump(2) << "\n";
  } else if (r.was_complete) {
    std::cout << options.demo << " is complete (" << r.recovered_steps << " steps, status "
              << capture::take_status_name(r.demo.status) << "): nothing to repair\n";
  } else {
    std::cout << "repaired " << options.demo << " -> " << out << ": " << r.recovered_steps
              << " steps (" << r.recovered_steps * r.demo.time_step << " s) recovered, "
              << r.dropped_bytes << " bytes of a cut record dropped, every pose re-simulated bit "
              << "for bit; status interrupted\n";
  }
  return kExitOk;
}

}  // namespace

void add_demos_command(CLI::App& parent, int& exit_code) {
  CLI::App* demos = parent.add_subcommand("demos", "Review and repair demonstration files");
  demos->require_subcommand(1);

  auto list_options = std::make_shared<ListOptions>();
  CLI::App* list = demos->add_subcommand(
      "list", "A table of the demonstrations (*.demo) in a folder: task, pair, duration, status");
  list->add_option("DIR", list_options->dir, "Folder to list")->required();
  list->add_flag("--json", list_options->as_json, "Print JSON");
  list->callback([list_options, &exit_code] { exit_code = run_list(*list_options); });

  auto show_options = std::make_shared<ShowOptions>();
  CLI::App* show = demos->add_subcommand("show", "One demonstration's metadata and features");
  show->add_option("DEMO", show_options->demo, "Demonstration file")->required();
  show->add_flag("--json", show_options->as_json, "Print JSON");
  show->callback([show_options, &exit_code] { exit_code = run_show(*show_options); });

  auto repair_options = std::make_shared<RepairOptions>();
  CLI::App* repair = demos->add_subcommand(
      "repair", "Recover an interrupted recording into a valid demonstration (status interrupted)");
  repair->add_option("DEMO", repair_options->demo, "Demonstration file")->required();
  repair->add_option("--out", repair_options->out, "Write here instead of in place");
  repair->add_option("--scene", repair_options->scene, "Scene (default: the one it names)");
  repair->add_flag("--json", repair_options->as_json, "Print JSON");
  repair->callback([repair_options, &exit_code] { exit_code = run_repair(*repair_options); });
}

}  // namespace sensei::app::cli
