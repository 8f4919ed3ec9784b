#include "sensei/app/experiment/experiment_record.hpp"

#include <filesystem>

#include "sensei/app/assets.hpp"
#include "sensei/app/capture/recording.hpp"
#include "sensei/app/experiment/experiment.hpp"
#include "sensei/app/option_error.hpp"
#include "sensei/engine/scene_loader.hpp"

namespace sensei::app::experiment {

namespace {

void add(std::vector<pipeline::RunSetting>& list, const std::string& name,
         const nlohmann::json& value) {
  std::string flag = "--" + name;
  for (char& c : flag)
    if (c == '_') c = '-';
  list.push_back({name, value, flag});
}

// The scene an experiment plans in: --scene, else cube6 (planar: planar5); none for the
// experiments that build synthetic problems.
std::string scene_argument(const ExperimentOptions& o) {
  if (o.name == "selectors" || o.name == "coverage") return {};
  if (!o.scene.empty()) return o.scene;
  return o.name == "planar" ? "planar5" : "cube6";
}

}  // namespace

pipeline::RunStart experiment_run_start(const ExperimentOptions& o) {
  pipeline::RunStart start;
  start.command = "experiment " + o.name;
  start.dir = o.out;
  start.seed = o.seed;
  if (const std::string scene = scene_argument(o); !scene.empty()) {
    start.scene_file = as_option("experiment", "scene",
                                 [&] { return resolve_asset(scene, "scenes", ".json", "scene"); });
    const engine::Scene loaded = engine::load_scene(start.scene_file);
    start.scene_name = loaded.name;
    start.scene_hash = capture::scene_hash(loaded);
  }
  std::vector<pipeline::RunSetting>& res = start.result;
  add(res, "trials", o.trials);
  add(res, "time", o.time);
  add(res, "time_given", o.time_given);
  add(res, "iterations", o.iterations);
  add(res, "shard", o.shard);
  add(res, "sensitivities", o.sensitivities);
  add(res, "from_active", o.from_active);
  add(res, "tasks", o.tasks);
  add(res, "samples", o.samples);
  add(res, "videos", o.videos);
  add(res, "pictures", o.pictures);
  add(res, "conservative", o.conservative);
  add(res, "offset", o.offset);
  add(res, "plan_margin", o.plan_margin);
  add(res, "refine", o.refine);
  add(res, "plan_rounds", o.plan_rounds);
  add(res, "scenarios", o.scenarios);
  add(res, "environments", o.environments);
  add(res, "problems", o.problems);
  add(res, "draws", o.draws);
  add(res, "level", o.level);
  add(res, "planned_draws", o.planned_draws);
  add(res, "quantile", o.quantile);
  return start;
}

pipeline::RunStart merge_run_start(const std::vector<std::string>& dirs, const std::string& out) {
  pipeline::RunStart start;
  start.command = "experiment merge";
  start.dir = out;
  std::vector<std::string> absolute;
  for (const auto& d : dirs)
    absolute.push_back(std::filesystem::absolute(d).lexically_normal().string());
  add(start.result, "shards", absolute);
  return start;
}

}  // namespace sensei::app::experiment
