#include "sensei/engine/scene_loader.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <set>
#include <sstream>

#include "sensei/engine/error.hpp"
#include "sensei/engine/json_reader.hpp"

namespace sensei::engine {
namespace {

// Owner ids are stored in one byte per voxel: 0 is free space.
constexpr std::size_t kMaxBodies = 254;
// A workspace side longer than this is a unit slip (millimetres read as metres), not an anatomy.
constexpr double kMaxWorkspaceSide = 100.0;

std::string describe_box(const Eigen::AlignedBox3d& box) {
  std::ostringstream s;
  s.precision(4);
  s << "[" << box.min().x() << ", " << box.min().y() << ", " << box.min().z() << "] to ["
    << box.max().x() << ", " << box.max().y() << ", " << box.max().z() << "] m";
  return s.str();
}

// Every object lies inside the workspace (where the probe can reach it) and every obstacle meets
// it (walls may bound it from outside), and the probe fits it: a cylinder's length at most the
// workspace's diagonal and its diameter at most its narrowest side; a polygon's widest extent at
// most the narrowest side in x and y.
void check_fits_workspace(const Scene& scene, const JsonReader& root) {
  const Eigen::AlignedBox3d& ws = scene.workspace;
  auto bounds_of = [&](const Shape& shape, const Pose& pose) {
    Eigen::AlignedBox3d bounds = shape_bounds(shape, pose);
    if (scene.probe_kind() == ProbeKind::kPlanar) {  // planar scenes are one slab: x and y only
      bounds.min().z() = ws.min().z();
      bounds.max().z() = ws.max().z();
    }
    return bounds;
  };
  const auto objects = root.at("objects").array(1);
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const Eigen::AlignedBox3d bounds = bounds_of(scene.objects[i].shape, scene.objects[i].pose);
    if (ws.contains(bounds)) continue;
    std::string hint;
    if (const auto* mesh = std::get_if<MeshShape>(&scene.objects[i].shape)) {
      hint = " (its mesh's coordinates are read in shape.unit \"" + mesh->unit +
             "\" times shape.scale)";
    }
    objects[i].fail("expected the object inside the workspace " + describe_box(ws) +
                    ", but its bounding box is " + describe_box(bounds) + hint);
  }
  if (auto obstacles = root.maybe("obstacles")) {
    const auto entries = obstacles->array();
    for (std::size_t i = 0; i < scene.obstacles.size(); ++i) {
      const Eigen::AlignedBox3d bounds =
          bounds_of(scene.obstacles[i].shape, scene.obstacles[i].pose);
      if (!ws.intersects(bounds))
        entries[i].fail("expected the obstacle to meet the workspace " + describe_box(ws) +
                        ", but its bounding box is " + describe_box(bounds));
    }
  }
  const Eigen::Vector3d sides = ws.sizes();
  const JsonReader probe = root.at("probe");
  if (const auto* c = std::get_if<CylinderProbe>(&scene.probe)) {
    if (c->length > sides.norm())
      probe.at("length").fail("expected at most the workspace's diagonal " +
                              std::to_string(sides.norm()) + " m, got " +
                              probe.at("length").describe());
    if (2 * c->radius > sides.minCoeff())
      probe.at("radius").fail("expected a diameter at most the workspace's narrowest side " +
                              std::to_string(sides.minCoeff()) + " m, got " +
                              probe.at("radius").describe());
  } else if (const auto* polygon = std::get_if<PolygonProbe>(&scene.probe)) {
    Eigen::AlignedBox2d extent;
    for (const Eigen::Vector2d& v : polygon->vertices) extent.extend(v);
    if (extent.sizes().maxCoeff() > sides.head<2>().minCoeff())
      probe.fail("expected the polygon within the workspace's narrowest side " +
                 std::to_string(sides.head<2>().minCoeff()) + " m in x and y, but it spans " +
                 std::to_string(extent.sizes().maxCoeff()) + " m");
  }
}

bool valid_name(const std::string& name) {
  return !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
  });
}

// Every voxel inside a polygon's bounds tests every edge, so a polygon's vertex count multiplies
// the voxelization's time: a CAD outline needs hundreds, not hundreds of thousands.
constexpr std::size_t kMaxPolygonVertices = 10000;

std::vector<Eigen::Vector2d> read_polygon(const JsonReader& r) {
  if (r.json().is_array() && r.json().size() > kMaxPolygonVertices) {
    r.fail("expected at most " + std::to_string(kMaxPolygonVertices) + " vertices, got " +
           std::to_string(r.json().size()));
  }
  std::vector<Eigen::Vector2d> vertices;
  for (const auto& v : r.array(3)) vertices.push_back(v.vector2());
  if (std::abs(polygon_area(vertices)) <= 1e-12) r.fail("expected a polygon with non-zero area");
  if (polygon_self_intersects(vertices))
    r.fail("expected a simple polygon, got one whose edges cross");
  return vertices;
}

// A mesh shape: the file's coordinates in `unit` (default metres) times `scale`.
MeshShape read_mesh_shape(const JsonReader& r, const std::filesystem::path& scene_dir) {
  r.check_keys({"type", "file", "unit", "scale"});
  const auto file_reader = r.at("file");
  std::filesystem::path file = file_reader.string();
  if (file.is_relative()) file = scene_dir / file;
  MeshShape shape;
  if (auto s = r.maybe("scale")) {
    shape.scale = s->vector3();
    if ((shape.scale.array() <= 0).any())
      s->fail("expected 3 positive numbers, got " + s->describe());
  }
  double metres = 1.0;
  if (auto u = r.maybe("unit")) {
    shape.unit = u->string();
    const auto per_unit = metres_per_unit(shape.unit);
    if (!per_unit) {
      std::string names;
      for (const auto& n : mesh_units()) names += (names.empty() ? "\"" : ", \"") + n + "\"";
      u->fail("expected one of " + names + ", got " + u->describe());
    }
    metres = *per_unit;
  }
  if (!std::filesystem::exists(file)) {
    file_reader.fail("mesh file not found: " + file.string());
  }
  try {
    MeshFileFacts facts;
    shape.mesh = load_mesh(file.string(), metres * shape.scale, &facts);
    shape.declared_unit = facts.declared_unit;
  } catch (const InputError& e) {
    file_reader.fail(e.what());
  }
  shape.file = file.string();
  return shape;
}

Shape read_shape(const JsonReader& r, const std::filesystem::path& scene_dir) {
  const std::string type = r.at("type").string();
  if (type == "box") {
    r.check_keys({"type", "size"});
    const auto size_reader = r.at("size");
    const Eigen::Vector3d size = size_reader.vector3();
    if ((size.array() <= 0).any())
      size_reader.fail("expected 3 positive numbers, got " + size_reader.describe());
    return BoxShape{size};
  }
  if (type == "mesh") return read_mesh_shape(r, scene_dir);
  if (type == "extruded_polygon") {
    r.check_keys({"type", "vertices", "height"});
    return ExtrudedPolygonShape{read_polygon(r.at("vertices")), r.at("height").positive_number()};
  }
  if (type == "frustum") {
    r.check_keys({"type", "bottom", "top", "height"});
    auto extents = [&](const char* key) {
      const auto reader = r.at(key);
      const Eigen::Vector2d e = reader.vector2();
      if (!((e.array() > 0).all()))
        reader.fail("expected 2 positive numbers, got " + reader.describe());
      return e;
    };
    return FrustumShape{extents("bottom"), extents("top"), r.at("height").positive_number()};
  }
  r.at("type").fail("expected one of \"box\", \"mesh\", \"extruded_polygon\", \"frustum\", got \"" +
                    type + "\"");
}

Pose read_pose(const std::optional<JsonReader>& r) {
  Pose pose;
  if (!r) return pose;
  r->check_keys({"position", "rpy_deg"});
  if (auto p = r->maybe("position")) pose.position = p->vector3();
  if (auto a = r->maybe("rpy_deg"))
    pose.rotation = rotation_from_rpy(a->vector3() * kRadiansPerDegree);
  return pose;
}

Eigen::Vector3f read_color(const JsonReader& r) {
  const Eigen::Vector3d c = r.vector3();
  if ((c.array() < 0).any() || (c.array() > 1).any()) {
    r.fail("expected 3 numbers in [0, 1] (RGB), got " + r.describe());
  }
  return c.cast<float>();
}

// The probe; `width` becomes its narrowest extent (the default adjacency gap).
ProbeShape read_probe(const JsonReader& probe, double& probe_width) {
  const std::string probe_type = probe.at("type").string();
  if (probe_type == "cylinder") {
    probe.check_keys({"type", "radius", "length"});
    CylinderProbe c{probe.at("radius").positive_number(), probe.at("length").positive_number()};
    probe_width = 2.0 * c.radius;
    return c;
  } else if (probe_type == "polygon") {
    probe.check_keys({"type", "vertices"});
    PolygonProbe p{read_polygon(probe.at("vertices"))};
    Eigen::AlignedBox2d box;
    for (const auto& v : p.vertices) box.extend(v);
    probe_width = box.sizes().minCoeff();
    return p;
  } else {
    probe.at("type").fail("expected \"cylinder\" or \"polygon\", got \"" + probe_type + "\"");
  }
  return CylinderProbe{};  // not reached: fail() throws
}

// One deformable object; `claim_name` checks its name and that no other body has it.
DeformableObject read_object(const JsonReader& o,
                             const std::function<std::string(const JsonReader&)>& claim_name,
                             const std::filesystem::path& scene_dir) {
  o.check_keys(
      {"name", "class", "shape", "pose", "deformability", "sensitivity", "color", "fixed"});
  DeformableObject object;
  object.name = claim_name(o.at("name"));
  object.class_label = o.has("class") ? o.at("class").string() : object.name;
  object.shape = read_shape(o.at("shape"), scene_dir);
  object.pose = read_pose(o.maybe("pose"));
  if (auto d = o.maybe("deformability")) {
    // One range in every message: (0, 1]; a rigid object is an obstacle.
    const double value = d->number();
    if (!(value > 0.0 && value <= 1.0)) {
      d->fail("expected a number in (0, 1], got " + d->describe() +
              " (use an obstacle for rigid material)");
    }
    object.deformability = value;
  }
  if (auto s = o.maybe("sensitivity")) object.sensitivity = s->positive_number();
  if (auto c = o.maybe("color")) object.color = read_color(*c);
  if (auto f = o.maybe("fixed")) {
    for (const auto& region : f->array()) {
      region.check_keys({"min", "max", "frame"});
      FixedRegion fr{region.at("min").vector3(), region.at("max").vector3()};
      if (auto frame = region.maybe("frame")) {
        const std::string name = frame->string();
        if (name == "world") {
          fr.frame = RegionFrame::kWorld;
        } else if (name != "object") {
          frame->fail("expected \"object\" or \"world\", got " + frame->describe());
        }
      }
      if ((fr.min.array() > fr.max.array()).any()) {
        region.fail("expected min <= max on every axis, got " + region.describe());
      }
      object.fixed.push_back(fr);
    }
  }
  return object;
}

}  // namespace

Pose read_probe_pose(const JsonReader& reader, ProbeKind kind) {
  if (kind == ProbeKind::kFiveDof) {
    reader.check_keys({"position", "axis"});
    const auto axis = reader.at("axis");
    const Eigen::Vector3d a = axis.vector3();
    if (a.norm() < 1e-9) axis.fail("expected a non-zero direction, got " + axis.describe());
    return pose_from_axis(reader.at("position").vector3(), a);
  }
  reader.check_keys({"position", "theta_deg"});
  const Eigen::Vector2d p = reader.at("position").vector2();
  const double theta =
      reader.has("theta_deg") ? reader.at("theta_deg").number() * kRadiansPerDegree : 0.0;
  return planar_pose(p.x(), p.y(), theta);
}

Scene load_scene(const std::string& file) {
  const nlohmann::json document = JsonReader::parse_file(file);
  const JsonReader root(document, file);
  root.check_keys({"format", "version", "name", "description", "workspace", "voxel_size",
                   "grid_margin", "adjacency_gap", "probe", "start", "objects", "obstacles",
                   "simulation"});
  root.expect_format("sensei-scene", Scene::kFormatVersion);
  const std::filesystem::path scene_dir = std::filesystem::path(file).parent_path();

  Scene scene;
  scene.source_file = file;
  scene.name = root.at("name").string();
  if (auto d = root.maybe("description")) scene.description = d->string(false);

  const auto ws = root.at("workspace");
  ws.check_keys({"min", "max"});
  const Eigen::Vector3d ws_min = ws.at("min").vector3(), ws_max = ws.at("max").vector3();
  if ((ws_min.array() >= ws_max.array()).any()) {
    ws.fail("expected min < max on every axis, got " + ws.describe());
  }
  scene.workspace = Eigen::AlignedBox3d(ws_min, ws_max);
  if ((ws_max - ws_min).maxCoeff() > kMaxWorkspaceSide) {
    ws.fail("expected at most " + std::to_string(static_cast<int>(kMaxWorkspaceSide)) +
            " m per side (is the scene in millimetres?), got " + ws.describe());
  }
  scene.voxel_size = root.at("voxel_size").positive_number();
  if (auto m = root.maybe("grid_margin")) scene.grid_margin = m->number_in(0.0, 10.0);

  double probe_width = 0.0;
  scene.probe = read_probe(root.at("probe"), probe_width);
  scene.adjacency_gap = probe_width;
  if (auto g = root.maybe("adjacency_gap")) {
    // Objects further apart than the workspace is wide cannot be compared by one insertion; the
    // bound also keeps the gap's voxel count far from integer overflow.
    const double widest = (ws_max - ws_min).maxCoeff();
    scene.adjacency_gap = g->positive_number();
    if (scene.adjacency_gap > widest) {
      g->fail("expected at most the workspace's width " + std::to_string(widest) + " m, got " +
              g->describe());
    }
  }

  // The start pose, in the parametrisation of the probe.
  const auto start = root.at("start");
  scene.start = read_probe_pose(start, scene.probe_kind());
  // Planar probes span the whole z range, so only x and y of their start must be in bounds.
  const Eigen::Vector3d start_check =
      scene.probe_kind() == ProbeKind::kPlanar
          ? Eigen::Vector3d(scene.start.position.x(), scene.start.position.y(),
                            scene.workspace.center().z())
          : scene.start.position;
  if (!scene.workspace.contains(start_check)) {
    start.at("position")
        .fail("expected a position inside the workspace, got " + start.at("position").describe());
  }

  std::set<std::string> names;
  auto claim_name = [&](const JsonReader& r) {
    const std::string name = r.string();
    if (!valid_name(name))
      r.fail("expected a name of letters, digits, '_', '-' or '.', got " + r.describe());
    if (!names.insert(name).second) r.fail("duplicate name \"" + name + "\"");
    return name;
  };

  for (const auto& o : root.at("objects").array(1)) {
    scene.objects.push_back(read_object(o, claim_name, scene_dir));
  }
  if (auto obstacles = root.maybe("obstacles")) {
    for (const auto& o : obstacles->array()) {
      o.check_keys({"name", "shape", "pose", "color"});
      RigidObstacle obstacle;
      obstacle.name = claim_name(o.at("name"));
      obstacle.shape = read_shape(o.at("shape"), scene_dir);
      obstacle.pose = read_pose(o.maybe("pose"));
      if (auto c = o.maybe("color")) obstacle.color = read_color(*c);
      scene.obstacles.push_back(std::move(obstacle));
    }
  }
  scene.simulation = read_simulation_settings(root.maybe("simulation"));
  check_fits_workspace(scene, root);
  if (scene.objects.size() + scene.obstacles.size() > kMaxBodies) {
    root.at("objects").fail("expected at most " + std::to_string(kMaxBodies) +
                            " objects and obstacles together, got " +
                            std::to_string(scene.objects.size() + scene.obstacles.size()));
  }
  return scene;
}

}  // namespace sensei::engine
