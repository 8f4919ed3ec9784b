#include "commands.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <limits>
#include <memory>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "cli.hpp"
#include "flag_checks.hpp"
#include "sensei/app/assets.hpp"
#include "sensei/app/pipeline/comparison_views.hpp"
#include "sensei/app/render_options.hpp"
#include "sensei/app/version.hpp"
#include "sensei/engine/error.hpp"
#include "sensei/engine/path.hpp"
#include "sensei/engine/renderer.hpp"
#include "sensei/engine/scene_loader.hpp"
#include "sensei/engine/scene_view.hpp"
#include "sensei/engine/sensitivities.hpp"
#include "sensei/engine/soft_body_simulation.hpp"
#include "sensei/engine/voxel_model.hpp"

namespace sensei::app::cli {
using namespace pipeline;  // comparison views
using capture::Demonstration;
using capture::read_demonstration;
using capture::scene_hash;
using method::demonstration_poses;
using method::demonstration_task;
using method::evaluate_under_truth;
using method::truth_sensitivities;
using method::TruthEvaluation;

using nlohmann::json;

namespace {

struct CompareOptions {
  std::string demo, plan, scene, png, video, camera, size = "480x360";
  bool as_json = false;
};

json evaluation_json(const engine::Scene& scene, const TruthEvaluation& e) {
  json objects = json::object(), classes = json::object();
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    objects[scene.objects[i].name] = {{"volume_m3", e.volumes[i]}, {"cost", e.object_cost[i]}};
  }
  const auto labels = scene.class_labels();
  for (std::size_t k = 0; k < labels.size(); ++k) classes[labels[k]] = e.class_cost[k];
  return {{"valid", e.valid}, {"objects", objects}, {"classes", classes}, {"total", e.total}};
}

// The comparison as a table on stdout: per object and class the cost of each, the totals and
// E = C_S(demo) - C_S(plan).
void print_comparison(const engine::Scene& scene, const engine::DemonstrationTask& task,
                      const TruthEvaluation& d, const TruthEvaluation& p,
                      const CompareOptions& options, int frames) {
  const double error = d.total - p.total;
  std::ostringstream o;
  char line[160];
  o << "compare " << task.name << " on " << scene.name
    << " (costs under the ground truth, S x m^3)\n";
  std::snprintf(line, sizeof line, "  %-12s %-5s %14s %14s\n", "object", "class", "demo", "plan");
  o << line;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    std::snprintf(line, sizeof line, "  %-12s %-5s %14.6g %14.6g\n", scene.objects[i].name.c_str(),
                  scene.objects[i].class_label.c_str(), d.object_cost[i], p.object_cost[i]);
    o << line;
  }
  const auto labels = scene.class_labels();
  for (std::size_t k = 0; k < labels.size(); ++k) {
    std::snprintf(line, sizeof line, "  class %-6s       %14.6g %14.6g\n", labels[k].c_str(),
                  d.class_cost[k], p.class_cost[k]);
    o << line;
  }
  std::snprintf(line, sizeof line,
                "  total              %14.6g %14.6g\nE = C_S(demo) - C_S(plan) = %.6g\n", d.total,
                p.total, error);
  o << line;
  if (!options.png.empty()) o << "picture " << options.png << "\n";
  if (frames > 0) o << "video " << options.video << ": " << frames << " frames\n";
  std::cout << o.str();
}

int run_compare(const CompareOptions& options) {
  const Demonstration demo = read_demonstration(options.demo);
  if (demo.steps.empty()) throw engine::InputError(options.demo, "steps", "no recorded steps");
  const std::string scene_file = resolve_asset(
      options.scene.empty() ? demo.scene_name : options.scene, "scenes", ".json", "--scene");
  const engine::Scene scene = engine::load_scene(scene_file);
  if (demo.scene_name != scene.name || demo.scene_hash != scene_hash(scene)) {
    throw engine::InputError(options.demo, "scene_hash",
                             "recorded in scene \"" + demo.scene_name + "\" (" + demo.scene_hash +
                                 "), not in this one \"" + scene.name + "\"");
  }
  const engine::DemonstrationTask task = demonstration_task(demo, scene);
  const engine::ProbePath plan = engine::read_path(options.plan);
  engine::check_path_fits_scene(plan, options.plan, scene);
  const std::vector<double> truth = truth_sensitivities(scene);
  const std::vector<engine::Pose> demo_poses = demonstration_poses(demo, task);

  std::cerr << "compare: " << task.name << " on " << scene.name << ", building the voxel model\n";
  const engine::VoxelModel model(scene);
  const engine::DeformationCost cost(model);
  const TruthEvaluation d = evaluate_under_truth(cost, demo_poses, truth);
  const TruthEvaluation p = evaluate_under_truth(cost, plan.poses, truth);
  const double error = d.total - p.total;
  const double reach = (plan.poses.back().position - task.target).norm();

  const cv::Size view = parse_frame_size(options.size, "--size");
  if (!options.png.empty()) {
    write_png(options.png, comparison_picture({cost, task}, {demo_poses, d}, {plan.poses, p},
                                              {options.camera, view}));
  }
  int frames = 0;
  if (!options.video.empty()) {
    frames = write_comparison_video(options.video, {cost, task}, demo, plan.poses, truth,
                                    {options.camera, view});
  }

  json sim = json::object();
  double sim_total = 0.0;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const auto it = demo.sim_features.find(scene.objects[i].name);
    if (it == demo.sim_features.end()) continue;
    sim[scene.objects[i].name] = {{"volume_m3", it->second}, {"cost", truth[i] * it->second}};
    sim_total += truth[i] * it->second;
  }
  if (options.as_json) {
    json truth_json = json::object(), classes = json::object();
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
      truth_json[scene.objects[i].name] = truth[i];
      classes[scene.objects[i].name] = scene.objects[i].class_label;
    }
    const json out = {{"format", "sensei-compare"},
                      {"version", 1},
                      {"scene", scene.name},
                      {"task", task.name},
                      {"demo", options.demo},
                      {"plan", options.plan},
                      {"truth", truth_json},
                      {"object_class", classes},
                      {"class_labels", scene.class_labels()},
                      {"demonstration", evaluation_json(scene, d)},
                      {"planned", evaluation_json(scene, p)},
                      {"error", error},
                      {"demonstration_sim",
                       sim.empty() ? json(nullptr) : json{{"objects", sim}, {"total", sim_total}}},
                      {"plan_end_distance_m", reach},
                      {"plan_reaches_target", reach <= task.tolerance + 1e-9},
                      {"png", options.png.empty() ? json(nullptr) : json(options.png)},
                      {"video", options.video.empty() ? json(nullptr) : json(options.video)},
                      {"video_frames", frames},
                      {"units", {{"volume", "m^3"}, {"cost", "S x m^3"}}},
                      {"software_version", kVersion}};
    std::cout << out.dump(2) << "\n";
  } else {
    print_comparison(scene, task, d, p, options, frames);
  }
  return d.valid && p.valid ? kExitOk : kExitInvalidResult;
}

}  // namespace

void add_compare_command(CLI::App& parent, int& exit_code) {
  auto options = std::make_shared<CompareOptions>();
  CLI::App* c = parent.add_subcommand(
      "compare", "A demonstration and a plan side by side, costs under the ground truth (Fig. 5)");
  c->add_option("DEMO", options->demo, "Demonstration file (sensei-demo)")->required();
  c->add_option("PLAN", options->plan, "Plan file (sensei-path) for the same task")->required();
  c->add_option("--scene", options->scene, "Scene (default: the one the demonstration names)");
  c->add_option("--png", options->png, "Write the side-by-side picture to this PNG");
  c->add_option("--video", options->video, "Write both executions side by side to this MP4");
  c->add_option("--camera", options->camera, "Camera preset or ex,ey,ez:tx,ty,tz");
  c->add_option("--size", options->size, "Size WxH of each half (default 480x360)")
      ->check(frame_size());
  c->add_flag("--json", options->as_json, "Print the comparison as JSON");
  c->callback([options, &exit_code] { exit_code = run_compare(*options); });
}

}  // namespace sensei::app::cli
