#include "sensei/app/pipeline/run_settings.hpp"

#include "sensei/app/capture/recording.hpp"
#include "sensei/app/method/person_settings.hpp"

namespace sensei::app::pipeline {

namespace {

void add(std::vector<RunSetting>& list, const std::string& name, const nlohmann::json& value) {
  std::string flag = "--" + name;
  for (char& c : flag)
    if (c == '_') c = '-';
  list.push_back({name, value, flag});
}

}  // namespace

RunStart active_run_start(const ActiveOptions& o, const std::string& scene_file,
                          const engine::Scene& scene) {
  RunStart start;
  start.command = "active";
  start.dir = o.out;
  start.scene_file = scene_file;
  start.scene_name = scene.name;
  start.scene_hash = capture::scene_hash(scene);
  start.seed = o.seed;
  start.recordings = "demos";
  start.fresh = o.fresh;
  start.reuse_recordings = o.reuse_recordings;
  std::vector<RunSetting>& rec = start.recording;
  add(rec, "expert", o.expert);
  add(rec, "seed", o.seed);
  if (o.expert == "oracle" || o.expert == "person") {
    add(rec, "plan_time", o.plan_time);
    add(rec, "plan_iterations", o.plan_iterations);
    add(rec, "plan_plateau", o.plan_plateau);
    add(rec, "oracle_restarts", o.oracle_restarts);
    add(rec, "refine", o.refine);
    add(rec, "oracle_noise", o.oracle_noise);
    add(rec, "oracle_margin", o.oracle_margin);
  }
  if (o.expert == "person") {
    method::PersonModelSettings person = o.person;
    person.seed = o.person_seed.value_or(o.seed);
    // The device name holds every setting of the person model and its seed.
    rec.push_back({"person", method::person_device_name(person),
                   "--person-delay, --person-tremor, --person-precision, --person-give-up or "
                   "--person-seed"});
  }
  std::vector<RunSetting>& res = start.result;
  add(res, "features", o.features);
  add(res, "samples", o.samples);
  add(res, "plan_rounds", o.plan_rounds);
  add(res, "rank_weight", o.rank_weight);
  add(res, "selector", o.conservative ? "conservative" : o.selector);
  add(res, "bootstrap", o.bootstrap);
  add(res, "tie_relative", o.relative_tie);
  add(res, "tie_absolute", o.absolute_tie);
  add(res, "tie_tries", o.tie_tries);
  add(res, "target_rule", learning::target_rule_name(o.tasks.target_rule));
  add(res, "lean_ratio", o.tasks.lean_ratio);
  if (o.expert == "interactive") add(res, "accept_short", o.accept_short);
  return start;
}

RunStart demo_run_start(const PipelineOptions& o, const ActiveOptions& active,
                        const std::string& scene_file, const engine::Scene& scene) {
  RunStart start = active_run_start(active, scene_file, scene);
  start.command = "demo";
  start.dir = o.out;
  start.recordings.clear();  // DIR/active/run.json checks them
  start.owned_elsewhere = {"active"};
  add(start.result, "iterations", o.iterations);
  add(start.result, "time", o.time);
  add(start.result, "plan_margin", o.plan_margin);
  add(start.result, "min_voxels", o.min_voxels);
  add(start.result, "size", o.size);
  add(start.result, "videos", o.videos);
  add(start.result, "behaviour_share_distance", o.behaviour_share_distance);
  add(start.result, "behaviour_volume_factor", o.behaviour_volume_factor);
  add(start.result, "behaviour_cost_factor", o.behaviour_cost_factor);
  return start;
}

}  // namespace sensei::app::pipeline
