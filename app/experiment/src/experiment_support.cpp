/// \file
/// \brief `sensei experiment`: shards, seeds, number formats, demonstration sets.

#include "experiment_internal.hpp"

#include <stdexcept>
#include "sensei/app/method/recording_use.hpp"
#include "sensei/engine/seeding.hpp"

namespace sensei::app::experiment {
using capture::open_input_device;
using capture::read_demonstration;
using capture::scene_hash;

Shard parse_shard(const std::string& text) {
  Shard s;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%d/%d%c", &s.index, &s.count, &tail) != 2 || s.count < 1 ||
      s.index < 0 || s.index >= s.count) {
    throw std::invalid_argument("expected I/N with 0 <= I < N, got \"" + text + "\"");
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
  const auto s = static_cast<std::uint32_t>(engine::splitmix64(z));
  return s == 0 ? 1 : s;
}

json plan_timing(const planning::PlanResult& r) {
  json trace = json::array();
  for (const auto& [t, c] : r.best_cost_trace) trace.push_back({t, c});
  return {{"time_s", r.time}, {"iterations", r.iterations}, {"trace", trace}};
}

std::string with_plan_time(const std::string& line, const planning::PlanResult& r) {
  return line + " [" + format_number(r.time) + " s, " + std::to_string(r.iterations) +
         " iterations]";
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

void write_json(const fs::path& file, const json& j) {
  engine::write_file_atomically(file.string(), j.dump(2) + "\n");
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
                      format_number(fill));
    }
  }
  return out;
}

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
    method::require_usable_recording(demo, &scene, " (active.json names it)");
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
      throw OptionError("experiment", "tasks",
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
    const std::string task_file = as_option(
        "experiment", "tasks", [&] { return resolve_asset(name, "tasks", ".json", "tasks"); });
    engine::DemonstrationTask task = engine::read_task(task_file, scene);
    const std::string input = as_option(
        "experiment", "tasks", [&] { return resolve_asset(name, "inputs", ".json", "tasks"); });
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

json read_json_file(const fs::path& file, const std::string& format) {
  const json j = engine::JsonReader::parse_file(file.string());
  engine::JsonReader(j, file.string()).expect_format(format, kFormatVersion);
  return j;
}

}  // namespace sensei::app::experiment
