#include "commands.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "cli.hpp"
#include "flag_checks.hpp"
#include "sensei/app/assets.hpp"
#include "sensei/app/render_options.hpp"
#include "sensei/engine/error.hpp"
#include "sensei/engine/path.hpp"
#include "sensei/engine/scene_loader.hpp"
#include "sensei/engine/scene_view.hpp"
#include "sensei/engine/task.hpp"
#include "sensei/engine/voxel_model.hpp"
#include "sensei/learning/task_generation.hpp"
#include "sensei/planning/puncture_checker.hpp"

namespace sensei::app::cli {
namespace {

using engine::InputError;

struct GenerateOptions {
  std::string scene, pair, out, png, range, camera, size = "640x480";
  std::string target_rule = "auto", target_region;
  std::uint64_t seed = 1;
  double clearance = -1;  // < 0: the default
  learning::TaskGenerationSettings defaults;
  double balance = defaults.balance, lean_shift = defaults.lean_shift_radii,
         lean_symmetry = defaults.lean_symmetry, lean_ratio = defaults.lean_ratio;
  bool as_json = false;
};

std::vector<std::string> split_comma(const std::string& text) {
  std::vector<std::string> parts;
  std::stringstream s(text);
  std::string part;
  while (std::getline(s, part, ',')) parts.push_back(part);
  if (!text.empty() && text.back() == ',') parts.emplace_back();
  return parts;
}

// "A,B": two different objects of the scene.
std::pair<int, int> parse_pair(const std::string& text, const engine::Scene& scene) {
  const auto names = split_comma(text);
  if (names.size() != 2) {
    throw InputError("--pair", "", "expected two object names A,B, got \"" + text + "\"");
  }
  int index[2];
  for (int k = 0; k < 2; ++k) {
    index[k] = scene.object_index(names[k]);
    if (index[k] < 0) {
      std::string known;
      for (const auto& o : scene.objects) known += (known.empty() ? "" : ", ") + o.name;
      throw InputError(
          "--pair", "",
          "scene " + scene.name + " has no object \"" + names[k] + "\" (it has " + known + ")");
    }
  }
  if (index[0] == index[1]) {
    throw InputError("--pair", "", "expected two different objects, got \"" + text + "\"");
  }
  return {index[0], index[1]};
}

void parse_range(const std::string& text, learning::TaskGenerationSettings& settings) {
  const auto parts = split_comma(text);
  try {
    if (parts.size() != 2) throw std::invalid_argument("count");
    std::size_t used0 = 0, used1 = 0;
    settings.range_min = std::stod(parts[0], &used0);
    settings.range_max = std::stod(parts[1], &used1);
    if (used0 != parts[0].size() || used1 != parts[1].size()) throw std::invalid_argument("tail");
  } catch (const std::exception&) {
    throw InputError("--range", "", "expected MIN,MAX in metres, got \"" + text + "\"");
  }
  if (!(settings.range_min > 0 && settings.range_max >= settings.range_min)) {
    throw InputError("--range", "", "expected 0 < MIN <= MAX, got \"" + text + "\"");
  }
}

// "XMIN,YMIN,ZMIN,XMAX,YMAX,ZMAX" (m), min <= max.
Eigen::AlignedBox3d parse_region(const std::string& text) {
  const auto parts = split_comma(text);
  double v[6];
  try {
    if (parts.size() != 6) throw std::invalid_argument("count");
    for (int k = 0; k < 6; ++k) {
      std::size_t used = 0;
      v[k] = std::stod(parts[k], &used);
      if (used != parts[k].size() || !std::isfinite(v[k])) throw std::invalid_argument("tail");
    }
  } catch (const std::exception&) {
    throw InputError("--target-region", "",
                     "expected XMIN,YMIN,ZMIN,XMAX,YMAX,ZMAX in metres, got \"" + text + "\"");
  }
  const Eigen::AlignedBox3d box(Eigen::Vector3d(v[0], v[1], v[2]),
                                Eigen::Vector3d(v[3], v[4], v[5]));
  if (box.isEmpty()) {
    throw InputError("--target-region", "", "expected each min <= its max, got \"" + text + "\"");
  }
  return box;
}

nlohmann::json point_json(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}

void render_task(const GenerateOptions& options, const engine::Scene& scene,
                 const learning::GeneratedTask& generated) {
  const cv::Size size = parse_frame_size(options.size, "--size");
  // By default look along the insertion from outside, a little off the axis.
  engine::Camera camera;
  std::string camera_name = options.camera;
  if (camera_name.empty()) {
    const Eigen::Vector3d d = generated.direction;
    Eigen::Vector3d side = d.cross(Eigen::Vector3d::UnitZ());
    if (side.norm() < 1e-6) side = d.cross(Eigen::Vector3d::UnitX());
    const Eigen::Vector3d up = side.normalized().cross(d).normalized();
    const Eigen::Vector3d eye =
        generated.edge_point - 1.8 * d + 0.35 * up + 0.25 * side.normalized();
    const Eigen::Vector3d& t = generated.task.target;
    char spec[160];
    std::snprintf(spec, sizeof spec, "%.6f,%.6f,%.6f:%.6f,%.6f,%.6f", eye.x(), eye.y(), eye.z(),
                  t.x(), t.y(), t.z());
    camera = engine::make_camera(scene, spec);
    camera.up = up;
    camera_name = "along the insertion";
  } else {
    camera = engine::make_camera(scene, camera_name);
  }
  const auto& task = generated.task;
  std::vector<engine::RenderMesh> meshes = engine::scene_meshes(scene);
  meshes.push_back(engine::probe_mesh(scene, task.start));
  meshes.push_back(engine::marker_mesh(task.target, 0.03, engine::kTargetColor));
  meshes.push_back(
      engine::marker_mesh(generated.edge_point, 0.015, Eigen::Vector4f(1.0f, 1.0f, 1.0f, 1.0f)));
  // The side planes, drawn where they pass the entrance (the target end lies inside the hollow);
  // the cap and the back plane are left out so that they hide nothing.
  const Eigen::Vector3d entrance = generated.edge_point - 0.1 * generated.direction;
  for (std::size_t k = 0; k + 2 < task.planes.size(); ++k) {
    engine::CollisionPlane shown = task.planes[k];
    shown.point = entrance - (entrance - shown.point).dot(shown.normal) * shown.normal;
    meshes.push_back(engine::plane_mesh(shown, 0.12, engine::kPlaneColor));
  }
  engine::OffscreenRenderer renderer(size.width, size.height);
  cv::Mat frame = renderer.render(meshes, camera);
  // The target lies inside the material's hollow: circle it (and the edge point) over the image.
  Eigen::Vector2d pixel;
  if (camera.project(task.target, size.width, size.height, &pixel)) {
    cv::circle(frame, cv::Point(static_cast<int>(pixel.x()), static_cast<int>(pixel.y())), 9,
               cv::Scalar(217, 26, 217), 2, cv::LINE_AA);
  }
  if (camera.project(generated.edge_point, size.width, size.height, &pixel)) {
    cv::circle(frame, cv::Point(static_cast<int>(pixel.x()), static_cast<int>(pixel.y())), 5,
               cv::Scalar(255, 255, 255), 2, cv::LINE_AA);
  }
  engine::draw_hud(frame,
                   {"task " + task.name + " (seed " + std::to_string(options.seed) + ")",
                    "target (magenta), edge point (white), funnel side planes (grey)"},
                   {});
  write_png(options.png, frame);
}

// V_i of two insertions keyed by the pair's objects ({first: {...}, second: {...}}; null when
// the check that made them was off): the leans into either object, or the cheapest insertion
// with either the less sensitive.
nlohmann::json pair_features_json(const engine::Scene& scene, const engine::DemonstrationTask& task,
                                  const engine::Features& first_features,
                                  const engine::Features& second_features) {
  if (first_features.empty()) return nullptr;
  nlohmann::json first = nlohmann::json::object(), second = nlohmann::json::object();
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    first[scene.objects[i].name] = first_features[i];
    second[scene.objects[i].name] = second_features[i];
  }
  return {{task.pair.first, first}, {task.pair.second, second}};
}

int run_generate(const GenerateOptions& options) {
  const std::string file = resolve_asset(options.scene, "scenes", ".json", "SCENE");
  const engine::Scene scene = engine::load_scene(file);
  const auto [o1, o2] = parse_pair(options.pair, scene);
  learning::TaskGenerationSettings settings;
  if (!options.range.empty()) parse_range(options.range, settings);
  if (options.clearance >= 0) settings.clearance = options.clearance;
  // A range or clearance given applies to both rules: the free rule no longer scales them.
  if (!options.range.empty() || options.clearance >= 0) settings.free_scaled = false;
  settings.target_rule = *learning::target_rule_from_name(options.target_rule);
  if (!options.target_region.empty()) settings.target_region = parse_region(options.target_region);
  settings.balance = options.balance;
  settings.lean_shift_radii = options.lean_shift;
  settings.lean_symmetry = options.lean_symmetry;
  settings.lean_ratio = options.lean_ratio;
  if (!options.png.empty()) parse_frame_size(options.size, "--size");  // fail before the work

  std::cerr << "voxelising " << scene.name << " and computing its distance fields...\n";
  const engine::VoxelModel model(scene);
  const engine::DeformationCost cost(model);
  // As in an active run: the lean payoff weighs only insertions the planner may take.
  learning::TaskGenerator generator(model, settings, planning::straight_motion_check(cost));
  std::cerr << "generating a task for " << scene.objects[o1].name << ", " << scene.objects[o2].name
            << " (seed " << options.seed << ")...\n";
  const learning::GeneratedTask generated = generator.generate(o1, o2, options.seed);
  const learning::TaskCheck check = learning::check_task(model, generated.task);

  engine::write_file_atomically(options.out, engine::format_task(generated.task, scene));
  if (!options.png.empty()) render_task(options, scene, generated);

  const auto& task = generated.task;
  nlohmann::json features = nlohmann::json::object();
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    features[scene.objects[i].name] = check.features[i];
  }
  if (options.as_json) {
    nlohmann::json out = {
        {"task", options.out},
        {"name", task.name},
        {"scene", scene.name},
        {"pair", {task.pair.first, task.pair.second}},
        {"seed", options.seed},
        {"target", point_json(task.target)},
        {"edge_point", point_json(generated.edge_point)},
        {"direction", point_json(generated.direction)},
        {"planes", task.planes.size()},
        {"tries", generated.tries},
        {"rule", learning::target_rule_name(generated.rule)},
        {"range", {generated.range_min, generated.range_max}},
        {"clearance", generated.clearance},
        {"straight_insertion_features", features},
        {"lean_features",
         pair_features_json(scene, task, generated.lean_first, generated.lean_second)},
        {"lean_ratio", settings.lean_ratio},
        {"cheapest_features",
         pair_features_json(scene, task, generated.cheapest_first, generated.cheapest_second)},
        {"demonstrable", check.ok()},
        {"units", {{"length", "m"}, {"features", "m^3"}}}};
    if (!options.png.empty()) out["png"] = options.png;
    std::cout << out.dump(2) << "\n";
  } else {
    std::ostringstream s;
    s << "wrote " << options.out << ": task " << task.name << " (seed " << options.seed << ", "
      << generated.tries << " tries, " << learning::target_rule_name(generated.rule)
      << " rule: target " << generated.range_min << "-" << generated.range_max
      << " m from the edge point, " << generated.clearance << " m from material)\n";
    s << "  target " << point_json(task.target).dump() << " m, edge point "
      << point_json(generated.edge_point).dump() << " m, " << task.planes.size()
      << " collision planes\n";
    s << "  straight insertion deforms " << task.pair.first << " " << check.features[o1] << " m^3, "
      << task.pair.second << " " << check.features[o2] << " m^3, no other object\n";
    if (!generated.cheapest_first.empty()) {
      const auto& a = generated.cheapest_first;
      const auto& b = generated.cheapest_second;
      s << "  lean payoff (ratio " << settings.lean_ratio << "): the cheapest insertion with "
        << task.pair.first << " the less sensitive deforms " << task.pair.first << " " << a[o1]
        << ", " << task.pair.second << " " << a[o2] << " m^3; with " << task.pair.second
        << " the less sensitive, " << task.pair.first << " " << b[o1] << ", " << task.pair.second
        << " " << b[o2] << " m^3\n";
    }
    if (!options.png.empty()) s << "wrote " << options.png << "\n";
    std::cout << s.str();
  }
  return kExitOk;
}

}  // namespace

void add_tasks_command(CLI::App& parent, int& exit_code) {
  CLI::App* tasks =
      parent.add_subcommand("tasks", "Generate demonstration tasks automatically (Algorithm 2)");
  tasks->require_subcommand(1);

  auto options = std::make_shared<GenerateOptions>();
  CLI::App* generate = tasks->add_subcommand(
      "generate",
      "A task for two adjacent objects: target behind their seam, start outside, funnel planes");
  generate->add_option("SCENE", options->scene, "Scene file, or the name of a bundled scene")
      ->required();
  generate->add_option("--pair", options->pair, "The two objects A,B the task compares")
      ->required();
  generate
      ->add_option(
          "--seed", options->seed,
          "Seed of the random choices (default 1; an active run's task_seed gives its task)")
      ->check(seed64());
  generate->add_option("--out", options->out, "Task file to write (sensei-task v1)")->required();
  generate->add_option("--png", options->png, "Also render the task to this PNG");
  generate->add_option("--range", options->range,
                       "T_range MIN,MAX: target distance from the edge point (m, default "
                       "0.15,0.3)");
  generate
      ->add_option("--clearance", options->clearance,
                   "T_clearance: least distance from the target to material (m, default 0.1)")
      ->check(CLI::NonNegativeNumber);
  generate
      ->add_option("--balance", options->balance,
                   "The straight insertion's lesser volume of the pair over its greater, at least "
                   "(0: no check)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  generate
      ->add_option("--lean-shift", options->lean_shift,
                   "Lean check: shift the straight insertion this many probe radii into either "
                   "object (0: no check)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  generate
      ->add_option("--lean-symmetry", options->lean_symmetry,
                   "Lean check: the two leans' total volumes agree within this factor (>= 1)")
      ->check(CLI::Range(1.0, 1e9))
      ->capture_default_str();
  generate
      ->add_option("--lean-ratio", options->lean_ratio,
                   "Lean payoff: with either object taken as the less sensitive (1 against this "
                   "ratio), the funnel's cheapest straight insertion displaces at least twice as "
                   "much of it (0: no check)")
      ->check(CLI::Range(0.0, 1e9))
      ->capture_default_str();
  generate
      ->add_option("--target-rule", options->target_rule,
                   "Where targets lie: cavity (inside an enclosed cavity, Algorithm 2), free (free "
                   "space behind the seam, range and clearance scaled to the pair unless --range "
                   "or --clearance is given) or auto (cavity, then free when it finds nothing)")
      ->check(CLI::IsMember({"auto", "cavity", "free"}))
      ->capture_default_str();
  generate->add_option("--target-region", options->target_region,
                       "Targets only in this box XMIN,YMIN,ZMIN,XMAX,YMAX,ZMAX (m)");
  generate->add_option("--camera", options->camera, "Camera preset or free camera for --png");
  generate->add_option("--size", options->size, "Frame size WxH for --png (default 640x480)")
      ->check(frame_size());
  generate->add_flag("--json", options->as_json, "Print a JSON summary");
  generate->callback([options, &exit_code] { exit_code = run_generate(*options); });
}

}  // namespace sensei::app::cli
