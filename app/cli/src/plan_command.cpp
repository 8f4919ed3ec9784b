#include "sensei/app/method/planning_values.hpp"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "cli.hpp"
#include "flag_checks.hpp"
#include "sensei/app/assets.hpp"
#include "sensei/app/method/planning_values.hpp"
#include "sensei/app/method/uncertainty.hpp"
#include "sensei/app/number_format.hpp"
#include "sensei/app/render_options.hpp"
#include "sensei/app/version.hpp"
#include "sensei/engine/error.hpp"
#include "sensei/engine/path.hpp"
#include "sensei/engine/renderer.hpp"
#include "sensei/engine/scene_loader.hpp"
#include "sensei/engine/scene_view.hpp"
#include "sensei/engine/sensitivities.hpp"
#include "sensei/engine/task.hpp"
#include "sensei/engine/video_recorder.hpp"
#include "sensei/planning/planner.hpp"
#include "sensei/planning/planner_registry.hpp"

namespace sensei::app::cli {
using method::planning_sensitivities;
namespace {

struct PlanOptions {
  std::string scene;
  std::string task;
  std::string sensitivities;
  std::optional<double> quantile;  // plan at this quantile of the file's bootstrap draws
  double time = 10.0;
  unsigned iterations = 0;
  std::uint32_t seed = 1;
  double length_weight = planning::PlanSettings{}.length_weight;
  double range = 0.0;
  double rewire_factor = planning::PlanSettings().rewire_factor;
  std::string planner = planning::PlanSettings().planner;
  unsigned batch_samples = planning::PlanSettings().batch_samples;
  double corridor_fraction = planning::PlanSettings().corridor_fraction;
  unsigned refine = 0;
  std::string out;
  bool as_json = false;
  std::string video;
  std::string camera;
  std::string size = "640x480";
};

// Renders the plan: the probe moving along the path (about 1 cm of centre travel, or 1/60 rad of
// turn, per frame, 30 frames/s) through the objects at rest, the target and the collision planes;
// the HUD shows each object's displaced volume V_i so far. Returns the frames written.
int render_plan_video(const PlanOptions& options, const engine::DeformationCost& cost,
                      const engine::DemonstrationTask& task, const planning::PlanResult& r) {
  const engine::Scene& scene = cost.model().scene();
  const cv::Size size = parse_frame_size(options.size, "--size");
  const engine::Camera camera = engine::make_camera(
      scene, options.camera.empty() ? engine::default_camera(scene) : options.camera);
  engine::OffscreenRenderer renderer(size.width, size.height);
  engine::VideoRecorder recorder(options.video, 30.0, size);
  print_video_note(recorder);
  std::vector<engine::RenderMesh> still = engine::scene_meshes(scene);
  still.push_back(
      engine::marker_mesh(task.target, std::max(task.tolerance, 0.005), engine::kTargetColor));
  const double half = 0.5 * scene.workspace.diagonal().norm();
  for (const auto& plane : task.planes) {
    still.push_back(engine::plane_mesh(plane, 0.5 * half, engine::kPlaneColor));
  }
  engine::DisplacedVoxels displaced(cost.model().grid());
  engine::Features so_far = cost.displace(r.path.poses.front(), displaced).features;
  double full_scale = 1e-12;
  for (double v : r.features) full_scale = std::max(full_scale, v);
  auto frame_at = [&](const engine::Pose& pose, std::size_t segment) {
    std::vector<engine::RenderMesh> meshes = still;
    meshes.push_back(engine::probe_mesh(scene, pose));
    cv::Mat frame = renderer.render(meshes, camera);
    std::vector<engine::HudBar> bars;
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
      bars.push_back({scene.objects[i].name, so_far[i], full_scale, scene.objects[i].color});
    }
    char line[96];
    std::snprintf(line, sizeof line, "segment %zu of %zu, cost %.3g", segment,
                  r.path.poses.size() - 1, r.cost);
    engine::draw_hud(frame, {scene.name + " / " + task.name + " (plan)", line}, bars);
    recorder.write(frame);
  };
  frame_at(r.path.poses.front(), 0);
  for (std::size_t k = 1; k < r.path.poses.size(); ++k) {
    const engine::Pose& a = r.path.poses[k - 1];
    const engine::Pose& b = r.path.poses[k];
    const engine::CostEvaluation part = cost.motion(a, b, displaced);
    const double travel = (b.position - a.position).norm();
    const int frames =
        std::max(1, static_cast<int>(std::ceil(std::max(
                        travel / 0.01, engine::rotation_distance(a.rotation, b.rotation) * 60.0))));
    for (int f = 1; f <= frames; ++f) {
      if (f == frames) {
        for (std::size_t i = 0; i < so_far.size(); ++i) so_far[i] += part.features[i];
      }
      frame_at(engine::interpolate(a, b, static_cast<double>(f) / frames), k);
    }
  }
  return recorder.finish();
}

std::string format_plan(const planning::PlanResult& r, const engine::Scene& scene,
                        const engine::DemonstrationTask& task, const std::string& s_file) {
  std::string csv = engine::format_path(r.path);
  // Plan metadata as comment lines right after the version line (read_path skips them).
  std::ostringstream meta;
  meta << "# plan scene=" << scene.name << " task=" << task.name << " sensitivities=" << s_file
       << "\n# plan status=" << planning::to_string(r.status) << " seed=" << r.seed
       << " time_s=" << format_number(r.time, "%.9g") << " iterations=" << r.iterations
       << "\n# plan cost=" << format_number(r.cost, "%.9g")
       << " true_cost=" << (r.true_cost ? format_number(*r.true_cost, "%.9g") : "none") << "\n";
  meta << "# plan features_m3";
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    meta << " " << scene.objects[i].name << "=" << format_number(r.features[i], "%.9g");
  }
  meta << "\n# plan software=sensei " << kVersion << "\n";
  const std::size_t first_line = csv.find('\n') + 1;
  csv.insert(first_line, meta.str());
  return csv;
}

// The values to plan with: the file's, or with --quantile those at that quantile of its bootstrap
// draws (printed on stderr).
std::vector<double> plan_sensitivities(const PlanOptions& options, const engine::Scene& scene) {
  if (!options.quantile) return planning_sensitivities(options.sensitivities, scene);
  const std::vector<double> s =
      method::quantile_planning_sensitivities(options.sensitivities, scene, *options.quantile);
  std::fprintf(stderr, "plan: at quantile %g of the bootstrap draws:", *options.quantile);
  for (std::size_t i = 0; i < s.size(); ++i)
    std::fprintf(stderr, " %s=%.4g", scene.objects[i].name.c_str(), s[i]);
  std::fprintf(stderr, "\n");
  return s;
}

int run_plan(const PlanOptions& options) {
  const std::string scene_file = resolve_asset(options.scene, "scenes", ".json", "SCENE");
  const std::string task_file = resolve_asset(options.task, "tasks", ".json", "--task");
  const engine::Scene scene = engine::load_scene(scene_file);
  const engine::DemonstrationTask task = engine::read_task(task_file, scene);
  const std::vector<double> s = plan_sensitivities(options, scene);

  const engine::VoxelModel model(scene);
  const engine::DeformationCost cost(model);
  planning::PlanSettings settings;
  settings.time_limit = options.time;
  settings.seed = options.seed;
  settings.max_iterations = options.iterations;
  settings.length_weight = options.length_weight;
  settings.range = options.range;
  settings.rewire_factor = options.rewire_factor;
  settings.planner = options.planner;  // checked by CLI11
  settings.corridor_fraction = options.corridor_fraction;
  settings.batch_samples = options.batch_samples;
  settings.refine_iterations = options.refine;
  settings.progress = true;
  std::fprintf(stderr, "plan: %s on %s, %s, %.1f s, seed %u\n", task.name.c_str(),
               scene.name.c_str(), options.planner.c_str(), options.time, options.seed);
  const planning::PlanResult r = planning::plan(cost, task, s, settings);
  const bool solved = r.status == planning::PlanStatus::kSolved;
  int frames = 0;
  if (solved) {
    engine::write_file_atomically(options.out, format_plan(r, scene, task, options.sensitivities));
    if (!options.video.empty()) frames = render_plan_video(options, cost, task, r);
  }

  nlohmann::json features = nlohmann::json::object();
  for (std::size_t i = 0; i < scene.objects.size() && solved; ++i) {
    features[scene.objects[i].name] = r.features[i];
  }
  if (options.as_json) {
    const nlohmann::json out = {
        {"status", planning::to_string(r.status)},
        {"scene", scene.name},
        {"task", task.name},
        {"planner", options.planner},
        {"plan", solved ? nlohmann::json(options.out) : nlohmann::json(nullptr)},
        {"cost", solved ? nlohmann::json(r.cost) : nlohmann::json(nullptr)},
        {"planner_cost", solved ? nlohmann::json(r.planner_cost) : nlohmann::json(nullptr)},
        {"unrefined_cost", solved ? nlohmann::json(r.unrefined_cost) : nlohmann::json(nullptr)},
        {"refine_accepted", r.refine_accepted},
        {"true_cost", r.true_cost ? nlohmann::json(*r.true_cost) : nlohmann::json(nullptr)},
        {"features", features},
        {"poses", r.path.poses.size()},
        {"length_m", r.length},
        {"used_record_chain", r.used_record_chain},
        {"failure", r.failure},
        {"iterations", r.iterations},
        {"time_s", r.time},
        {"seed", r.seed},
        {"tree_nodes", r.tree_nodes},
        {"edge_records", r.edge_records},
        {"bytes_per_node", r.bytes_per_node},
        {"edges_checked", r.edges_checked},
        {"edges_rejected", r.edges_rejected},
        {"sweeps", r.sweeps},
        {"edge_costs", r.edge_costs},
        {"informed_rejections", r.informed_rejections},
        {"edge_costs_skipped", r.edge_costs_skipped},
        {"video", options.video.empty() || !solved ? nlohmann::json(nullptr)
                                                   : nlohmann::json(options.video)},
        {"video_frames", frames},
        {"software_version", kVersion},
        {"units", {{"features", "m^3"}, {"cost", "S x m^3 (+ length weight x m)"}}}};
    std::cout << out.dump(2) << "\n";
  } else {
    std::ostringstream o;
    o << "plan " << task.name << " on " << scene.name << ": " << planning::to_string(r.status)
      << " after " << r.iterations << " iterations in " << r.time << " s (seed " << r.seed << ")\n";
    if (solved) {
      o << "cost " << r.cost;
      if (r.true_cost) o << ", true cost " << *r.true_cost;
      o << "; " << r.path.poses.size() << " poses written to " << options.out << "\n";
      char line[128];
      for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        std::snprintf(line, sizeof line, "  %-12s %14.6e m^3\n", scene.objects[i].name.c_str(),
                      r.features[i]);
        o << line;
      }
    } else if (!r.failure.empty()) {
      o << "failure: " << r.failure << "\n";
    }
    if (frames > 0) o << "video " << options.video << ": " << frames << " frames\n";
    o << "tree " << r.tree_nodes << " nodes, " << r.bytes_per_node
      << " bytes of edge state per node\n";
    std::cout << o.str();
  }
  return solved ? kExitOk : kExitInvalidResult;
}

// The --planner help: every registered planner with its line of help (planner_registry.hpp).
std::string planner_help() {
  std::string out = "OMPL planner (default " + planning::PlanSettings().planner + "):";
  for (const planning::PlannerInfo& p : planning::registered_planners()) {
    out += (&p == &planning::registered_planners().front() ? " " : "; ") + p.name + ", " + p.help;
  }
  return out;
}

}  // namespace

void add_plan_command(CLI::App& parent, int& exit_code) {
  auto options = std::make_shared<PlanOptions>();
  CLI::App* plan = parent.add_subcommand(
      "plan", "Plan a task with RRT* under the deformation cost (puncture and cut checked)");
  plan->add_option("SCENE", options->scene, "Scene file, or the name of a bundled scene")
      ->required();
  plan->add_option("--task", options->task, "Task file, or the name of a bundled task")->required();
  plan->add_option("--sensitivities", options->sensitivities,
                   "Sensitivities file, or 'truth' for the scene's own values")
      ->required();
  plan->add_option("--quantile", options->quantile,
                   "Plan with this quantile (0-1) of the sensitivities file's bootstrap draws: "
                   "each object's ratio to the least sensitive one (0.95: cautious)")
      ->check(CLI::Range(0.0, 1.0));
  plan->add_option("--time", options->time, "Planning time in seconds")
      ->required()
      ->check(positive_number());
  plan->add_option("--seed", options->seed, "Random seed (default 1)")->check(whole_number(0));
  plan->add_option("--iterations", options->iterations,
                   "Also stop after this many RRT* iterations (reproducible plans)");
  plan->add_option("--length-weight", options->length_weight,
                   "Cost per metre of path length (default 1e-7)")
      ->check(CLI::NonNegativeNumber);
  plan->add_option("--range", options->range,
                   "RRT* maximum edge length (default 5% of the workspace diagonal)")
      ->check(CLI::NonNegativeNumber);
  plan->add_option("--planner", options->planner, planner_help())
      ->check(CLI::IsMember(planning::planner_names()));
  plan->add_option("--batch-samples", options->batch_samples,
                   "BIT*: samples per batch (default 100)")
      ->check(CLI::Range(1u, 1000000u));
  plan->add_option("--corridor-fraction", options->corridor_fraction,
                   "Share of samples drawn along the task's straight insertion (default 0.5)")
      ->check(CLI::Range(0.0, 1.0));
  plan->add_option("--rewire-factor", options->rewire_factor,
                   "Scale of RRT*'s k nearest neighbours, k = s * 2^(d+1) e (1 + 1/d) log n "
                   "(OMPL's; default 1.1)")
      ->check(positive_number());
  plan->add_option("--refine", options->refine,
                   "Refine the path with this many local moves after RRT* (0: off), same cost "
                   "and checks")
      ->capture_default_str();
  plan->add_option("--out", options->out, "Plan file to write (a sensei-path CSV)")->required();
  plan->add_flag("--json", options->as_json, "Print the result summary as JSON");
  plan->add_option("--video", options->video,
                   "Also render the plan to this MP4 (30 frames/s), when one is found");
  plan->add_option("--camera", options->camera, "Camera preset or ex,ey,ez:tx,ty,tz for --video");
  plan->add_option("--size", options->size, "Video frame size WxH (default 640x480)")
      ->check(frame_size());
  plan->callback([options, &exit_code] { exit_code = run_plan(*options); });
}

}  // namespace sensei::app::cli
