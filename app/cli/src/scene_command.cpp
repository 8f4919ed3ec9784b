#include "commands.hpp"

#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli.hpp"
#include "flag_checks.hpp"
#include "sensei/app/assets.hpp"
#include "sensei/app/number_format.hpp"
#include "sensei/app/render_options.hpp"
#include "sensei/engine/deformation_cost.hpp"
#include "sensei/engine/error.hpp"
#include "sensei/engine/path.hpp"
#include "sensei/engine/scene_loader.hpp"
#include "sensei/engine/scene_view.hpp"
#include "sensei/engine/sensitivities.hpp"
#include "sensei/engine/voxel_model.hpp"

namespace sensei::app::cli {
namespace {

using engine::InputError;
using nlohmann::json;

json vec_json(const Eigen::Vector3d& v) {
  return json::array({v.x(), v.y(), v.z()});
}

std::string vec_text(const Eigen::Vector3d& v) {
  return "[" + format_number(v.x(), "%.4g") + ", " + format_number(v.y(), "%.4g") + ", " +
         format_number(v.z(), "%.4g") + "]";
}

json probe_json(const engine::Scene& scene) {
  if (const auto* c = std::get_if<engine::CylinderProbe>(&scene.probe)) {
    return {{"type", "cylinder"}, {"radius", c->radius}, {"length", c->length}, {"dof", 5}};
  }
  json vertices = json::array();
  for (const auto& v : std::get<engine::PolygonProbe>(scene.probe).vertices) {
    vertices.push_back({v.x(), v.y()});
  }
  return {{"type", "polygon"}, {"vertices", vertices}, {"dof", 3}};
}

json bounds_json(const Eigen::AlignedBox3d& box) {
  return {{"min", vec_json(box.min())}, {"max", vec_json(box.max())}};
}

// A mesh shape's file, unit, scale, triangle count and the unit its file states (null: none).
json mesh_json(const engine::MeshShape& m) {
  return {{"file", m.file},
          {"unit", m.unit},
          {"scale", vec_json(m.scale)},
          {"triangles", m.mesh.triangles.size()},
          {"vertices", m.mesh.vertices.size()},
          {"file_declared_unit_m", m.declared_unit ? json(*m.declared_unit) : json(nullptr)}};
}

// One line per mesh body: name, file, unit, scale, triangles and world bounding box.
std::string mesh_lines(const engine::Scene& scene) {
  std::ostringstream s;
  auto line = [&](const std::string& name, const engine::Shape& shape, const engine::Pose& pose) {
    const auto* m = std::get_if<engine::MeshShape>(&shape);
    if (m == nullptr) return;
    const Eigen::AlignedBox3d box = engine::shape_bounds(shape, pose);
    s << "  " << name << "  " << m->file << "  unit " << m->unit << ", scale " << vec_text(m->scale)
      << ", " << m->mesh.triangles.size() << " triangles, bounds " << vec_text(box.min()) << " .. "
      << vec_text(box.max()) << " m";
    if (m->declared_unit) {
      s << " (the file states " << format_number(*m->declared_unit, "%.6g")
        << " m per unit, not applied)";
    }
    s << "\n";
  };
  for (const auto& o : scene.objects) line(o.name, o.shape, o.pose);
  for (const auto& o : scene.obstacles) line(o.name, o.shape, o.pose);
  const std::string lines = s.str();
  return lines.empty() ? "" : "\nmeshes\n" + lines;
}

struct InfoOptions {
  std::string scene;
  bool as_json = false;
};

// `scene info --json` (docs/formats.md, "Command output (JSON)").
json info_json(const std::string& file, const engine::Scene& scene,
               const engine::VoxelModel& model) {
  const auto& grid = model.grid();

  json objects = json::array();
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const auto& o = scene.objects[i];
    const auto& voxels = model.object_voxels(static_cast<int>(i));
    objects.push_back({{"name", o.name},
                       {"class", o.class_label},
                       {"deformability", o.deformability},
                       {"sensitivity", o.sensitivity ? json(*o.sensitivity) : json(nullptr)},
                       {"voxels", voxels.cells.size()},
                       {"volume", voxels.volume()},
                       {"analytic_volume", engine::shape_volume(o.shape)},
                       {"bounds", bounds_json(engine::shape_bounds(o.shape, o.pose))}});
    if (const auto* m = std::get_if<engine::MeshShape>(&o.shape))
      objects.back()["mesh"] = mesh_json(*m);
  }
  json obstacles = json::array();
  for (std::size_t j = 0; j < scene.obstacles.size(); ++j) {
    const auto& voxels = model.obstacle_voxels(static_cast<int>(j));
    const auto& o = scene.obstacles[j];
    obstacles.push_back({{"name", o.name},
                         {"voxels", voxels.cells.size()},
                         {"volume", voxels.volume()},
                         {"bounds", bounds_json(engine::shape_bounds(o.shape, o.pose))}});
    if (const auto* m = std::get_if<engine::MeshShape>(&o.shape))
      obstacles.back()["mesh"] = mesh_json(*m);
  }
  json adjacency = json::array(), gaps = json::array();
  for (const auto& pair : model.adjacency()) {
    adjacency.push_back({scene.objects[pair.a].name, scene.objects[pair.b].name});
    gaps.push_back(pair.gap);
  }

  return {{"scene", scene.name},
          {"file", file},
          {"format_version", engine::Scene::kFormatVersion},
          {"probe", probe_json(scene)},
          {"bounds",
           {{"min", vec_json(scene.workspace.min())}, {"max", vec_json(scene.workspace.max())}}},
          {"resolution", scene.voxel_size},
          {"grid",
           {{"origin", vec_json(grid.origin())},
            {"dims", {grid.dims().x(), grid.dims().y(), grid.dims().z()}},
            {"cells", grid.cell_count()}}},
          {"adjacency_gap", scene.adjacency_gap},
          {"objects", objects},
          {"obstacles", obstacles},
          {"adjacency", adjacency},
          {"adjacency_distances", gaps},
          {"units", {{"length", "m"}, {"volume", "m^3"}}}};
}

// `scene info`'s text: the probe, workspace, grid, objects, meshes and adjacent pairs.
std::string info_text(const std::string& file, const engine::Scene& scene,
                      const engine::VoxelModel& model) {
  const auto& grid = model.grid();
  std::ostringstream s;
  s << "scene " << scene.name << "  (" << file << ")\n";
  if (!scene.description.empty()) s << "  " << scene.description << "\n";
  if (const auto* c = std::get_if<engine::CylinderProbe>(&scene.probe)) {
    s << "probe      cylinder, radius " << c->radius << " m, length " << c->length << " m (5DoF)\n";
  } else {
    s << "probe      polygon of " << std::get<engine::PolygonProbe>(scene.probe).vertices.size()
      << " vertices (SE(2))\n";
  }
  s << "workspace  " << vec_text(scene.workspace.min()) << " .. " << vec_text(scene.workspace.max())
    << " m\n";
  s << "voxels     " << scene.voxel_size << " m; grid " << grid.dims().x() << " x "
    << grid.dims().y() << " x " << grid.dims().z() << " = " << grid.cell_count() << " cells from "
    << vec_text(grid.origin()) << "\n\n";
  char line[256];
  std::snprintf(line, sizeof line, "%-12s %-6s %5s %8s %10s %12s %12s\n", "object", "class", "D",
                "S", "voxels", "volume m^3", "analytic m^3");
  s << line;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const auto& o = scene.objects[i];
    const auto& v = model.object_voxels(static_cast<int>(i));
    std::snprintf(line, sizeof line, "%-12s %-6s %5.2f %8s %10zu %12.6f %12.6f\n", o.name.c_str(),
                  o.class_label.c_str(), o.deformability,
                  o.sensitivity ? format_number(*o.sensitivity, "%.4g").c_str() : "-",
                  v.cells.size(), v.volume(), engine::shape_volume(o.shape));
    s << line;
  }
  for (std::size_t j = 0; j < scene.obstacles.size(); ++j) {
    const auto& v = model.obstacle_voxels(static_cast<int>(j));
    std::snprintf(line, sizeof line, "%-12s %-6s %5s %8s %10zu %12.6f %12.6f\n",
                  scene.obstacles[j].name.c_str(), "rigid", "0", "-", v.cells.size(), v.volume(),
                  engine::shape_volume(scene.obstacles[j].shape));
    s << line;
  }
  s << mesh_lines(scene);
  s << "\nadjacency  " << model.adjacency().size() << " pairs within " << scene.adjacency_gap
    << " m:\n";
  for (const auto& pair : model.adjacency()) {
    s << "  " << scene.objects[pair.a].name << " - " << scene.objects[pair.b].name << "  (gap "
      << format_number(pair.gap, "%.4f") << " m)\n";
  }
  return s.str();
}

void run_info(const InfoOptions& options) {
  const std::string file = resolve_asset(options.scene, "scenes", ".json", "SCENE");
  const engine::Scene scene = engine::load_scene(file);
  const engine::VoxelModel model(scene);
  if (options.as_json) {
    std::cout << info_json(file, scene, model).dump(2) << "\n";
  } else {
    std::cout << info_text(file, scene, model);
  }
}

struct CostOptions {
  std::string scene;
  std::string path;
  std::string sensitivities;
  bool as_json = false;
};

int run_cost(const CostOptions& options) {
  const std::string scene_file = resolve_asset(options.scene, "scenes", ".json", "SCENE");
  const std::string path_file = resolve_asset(options.path, "paths", ".csv", "--path");
  const engine::Scene scene = engine::load_scene(scene_file);
  const engine::ProbePath path = engine::read_path(path_file);
  engine::check_path_fits_scene(path, path_file, scene);

  std::vector<std::optional<double>> s;
  std::string s_source;
  if (!options.sensitivities.empty()) {
    const auto table = engine::read_sensitivities(options.sensitivities);
    s = engine::sensitivities_for_scene(table, scene);
    s_source = options.sensitivities;
  } else {
    s = engine::ground_truth_sensitivities(scene);
    s_source = "scene ground truth (" + scene_file + ")";
  }

  const engine::VoxelModel model(scene);
  const engine::DeformationCost cost_model(model);
  const engine::CostEvaluation result = cost_model.path(path.poses);

  // Cost needs S for every object the path deforms; objects it leaves alone may lack one.
  std::vector<double> s_values(scene.objects.size(), 0.0);
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    if (s[i]) {
      s_values[i] = *s[i];
    } else if (result.features[i] > 0) {
      throw InputError(options.sensitivities.empty() ? scene_file : options.sensitivities,
                       options.sensitivities.empty()
                           ? "objects[" + std::to_string(i) + "].sensitivity"
                           : "sensitivities." + scene.objects[i].name,
                       "the path deforms \"" + scene.objects[i].name +
                           "\" but no sensitivity is given for it (pass --sensitivities)");
    }
  }
  const double total = engine::weighted_cost(result.features, s_values);
  const std::string rigid_name = result.valid ? "" : scene.obstacles[result.rigid_obstacle].name;

  if (options.as_json) {
    json features = json::object(), per_object_cost = json::object(), s_json = json::object();
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
      const auto& name = scene.objects[i].name;
      features[name] = result.features[i];
      per_object_cost[name] = s_values[i] * result.features[i];
      s_json[name] = s[i] ? json(*s[i]) : json(nullptr);
    }
    json out = {{"scene", scene.name},
                {"path", path_file},
                {"poses", path.poses.size()},
                {"valid", result.valid},
                {"features", features},
                {"object_costs", per_object_cost},
                {"cost", result.valid ? json(total) : json(nullptr)},
                {"sensitivities", s_json},
                {"sensitivity_source", s_source},
                {"units", {{"features", "m^3"}, {"cost", "m^3 x sensitivity"}}}};
    if (!result.valid) out["invalid_reason"] = "overlaps rigid obstacle \"" + rigid_name + "\"";
    std::cout << out.dump(2) << "\n";
  } else {
    std::ostringstream o;
    o << "path " << path_file << ": " << path.poses.size() << " poses on scene " << scene.name
      << "\n";
    o << "sensitivities: " << s_source << "\n\n";
    char line[256];
    std::snprintf(line, sizeof line, "%-12s %-6s %10s %14s %14s\n", "object", "class", "S",
                  "feature m^3", "cost");
    o << line;
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
      std::snprintf(line, sizeof line, "%-12s %-6s %10s %14.6e %14.6e\n",
                    scene.objects[i].name.c_str(), scene.objects[i].class_label.c_str(),
                    s[i] ? format_number(*s[i], "%.4g").c_str() : "-", result.features[i],
                    s_values[i] * result.features[i]);
      o << line;
    }
    if (result.valid) {
      o << "\ntotal cost " << format_number(total, "%.6e") << "\n";
    } else {
      o << "\nINVALID: the path overlaps rigid obstacle \"" << rigid_name
        << "\" (features above count material up to that point)\n";
    }
    std::cout << o.str();
  }
  return result.valid ? kExitOk : kExitInvalidResult;
}

struct RenderOptions {
  std::string scene;
  std::string out;
  std::string camera;
  std::string size = "640x480";
};

void run_render(const RenderOptions& options) {
  const std::string file = resolve_asset(options.scene, "scenes", ".json", "SCENE");
  const cv::Size size = parse_frame_size(options.size, "--size");
  const engine::Scene scene = engine::load_scene(file);
  const engine::Camera camera = engine::make_camera(
      scene, options.camera.empty() ? engine::default_camera(scene) : options.camera);
  std::vector<engine::RenderMesh> meshes = engine::scene_meshes(scene);
  meshes.push_back(engine::probe_mesh(scene, scene.start));
  engine::OffscreenRenderer renderer(size.width, size.height);
  cv::Mat frame = renderer.render(meshes, camera);
  std::vector<std::string> lines = {"scene " + scene.name + ", probe at its start pose"};
  std::string classes;
  for (const auto& label : scene.class_labels()) classes += (classes.empty() ? "" : "  ") + label;
  if (!classes.empty()) lines.push_back("classes: " + classes);
  engine::draw_hud(frame, lines, {});
  write_png(options.out, frame);
  std::cout << "wrote " << options.out << " (" << size.width << "x" << size.height << ", camera "
            << (options.camera.empty() ? engine::default_camera(scene) : options.camera) << ")\n";
}

}  // namespace

void add_scene_command(CLI::App& parent, int& exit_code) {
  CLI::App* scene = parent.add_subcommand("scene", "Inspect scenes and evaluate deformation costs");
  scene->require_subcommand(1);

  auto info_options = std::make_shared<InfoOptions>();
  CLI::App* info = scene->add_subcommand(
      "info",
      "Objects, voxel counts and volumes, meshes (file, unit, scale, triangles, bounds), adjacency "
      "pairs, bounds and resolution");
  info->add_option("SCENE", info_options->scene, "Scene file, or the name of a bundled scene")
      ->required();
  info->add_flag("--json", info_options->as_json, "Print JSON instead of a table");
  info->callback([info_options, &exit_code] {
    run_info(*info_options);
    exit_code = kExitOk;
  });

  auto cost_options = std::make_shared<CostOptions>();
  CLI::App* cost = scene->add_subcommand(
      "cost", "Per-object deformation features and total cost of a probe path");
  cost->add_option("SCENE", cost_options->scene, "Scene file, or the name of a bundled scene")
      ->required();
  cost->add_option("--path", cost_options->path,
                   "Path CSV (docs/formats.md), or the name of a bundled path")
      ->required();
  cost->add_option("--sensitivities", cost_options->sensitivities,
                   "Sensitivities JSON (default: the scene's ground truth)");
  cost->add_flag("--json", cost_options->as_json, "Print JSON instead of a table");
  cost->callback([cost_options, &exit_code] { exit_code = run_cost(*cost_options); });

  auto render_options = std::make_shared<RenderOptions>();
  CLI::App* render =
      scene->add_subcommand("render", "Render the scene offscreen to a PNG (no display needed)");
  render->add_option("SCENE", render_options->scene, "Scene file, or the name of a bundled scene")
      ->required();
  render->add_option("--out", render_options->out, "PNG file to write")->required();
  render->add_option("--camera", render_options->camera,
                     "Camera preset (iso, front, side, top) or free camera ex,ey,ez:tx,ty,tz");
  render->add_option("--size", render_options->size, "Frame size WxH (default 640x480)")
      ->check(frame_size());
  render->callback([render_options, &exit_code] {
    run_render(*render_options);
    exit_code = kExitOk;
  });
}

}  // namespace sensei::app::cli
