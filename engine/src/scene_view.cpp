#include "sensei/engine/scene_view.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "sensei/engine/error.hpp"
#include "sensei/engine/task.hpp"

namespace sensei::engine {
namespace {

Eigen::Vector3f f(const Eigen::Vector3d& v) {
  return v.cast<float>();
}

Eigen::AlignedBox3d material_bounds(const Scene& scene) {
  Eigen::AlignedBox3d box;
  for (const auto& o : scene.objects) box.extend(shape_bounds(o.shape, o.pose));
  for (const auto& o : scene.obstacles) box.extend(shape_bounds(o.shape, o.pose));
  return box;
}

// A solid between the polygon `bottom` at local z0 and `top` at z1: the same vertex count,
// corresponding vertices joined by straight edges, and a shape that bottom's triangulation also
// fits (the same polygon, or a rectangle of other extents for a frustum).
RenderMesh prism(const std::vector<Eigen::Vector2d>& bottom,
                 const std::vector<Eigen::Vector2d>& top, double z0, double z1, const Pose& pose,
                 const Eigen::Vector4f& color) {
  RenderMesh mesh;
  mesh.color = color;
  const int n = static_cast<int>(bottom.size());
  for (const auto& v : bottom) mesh.positions.push_back(f(pose.apply({v.x(), v.y(), z0})));
  for (const auto& v : top) mesh.positions.push_back(f(pose.apply({v.x(), v.y(), z1})));
  for (const auto& t : triangulate_polygon(bottom)) {
    mesh.triangles.emplace_back(t[0], t[2], t[1]);              // bottom
    mesh.triangles.emplace_back(t[0] + n, t[1] + n, t[2] + n);  // top
  }
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    mesh.triangles.emplace_back(i, j, j + n);
    mesh.triangles.emplace_back(i, j + n, i + n);
  }
  return mesh;
}

// A polygon extruded from local z0 to z1.
RenderMesh prism(const std::vector<Eigen::Vector2d>& polygon, double z0, double z1,
                 const Pose& pose, const Eigen::Vector4f& color) {
  return prism(polygon, polygon, z0, z1, pose, color);
}

}  // namespace

RenderMesh shape_mesh(const Shape& shape, const Pose& pose, const Eigen::Vector4f& color) {
  if (const auto* box = std::get_if<BoxShape>(&shape)) {
    const Eigen::Vector3d h = 0.5 * box->size;
    const std::vector<Eigen::Vector2d> square = {
        {-h.x(), -h.y()}, {h.x(), -h.y()}, {h.x(), h.y()}, {-h.x(), h.y()}};
    return prism(square, square, -h.z(), h.z(), pose, color);
  }
  if (const auto* poly = std::get_if<ExtrudedPolygonShape>(&shape)) {
    return prism(poly->vertices, -0.5 * poly->height, 0.5 * poly->height, pose, color);
  }
  if (const auto* frustum = std::get_if<FrustumShape>(&shape)) {
    auto rectangle = [](const Eigen::Vector2d& size) {
      const Eigen::Vector2d h = 0.5 * size;
      return std::vector<Eigen::Vector2d>{
          {-h.x(), -h.y()}, {h.x(), -h.y()}, {h.x(), h.y()}, {-h.x(), h.y()}};
    };
    return prism(rectangle(frustum->bottom), rectangle(frustum->top), -0.5 * frustum->height,
                 0.5 * frustum->height, pose, color);
  }
  const auto& mesh = std::get<MeshShape>(shape).mesh;
  RenderMesh out;
  out.color = color;
  for (const auto& v : mesh.vertices) out.positions.push_back(f(pose.apply(v)));
  out.triangles = mesh.triangles;
  return out;
}

RenderMesh deformed_mesh(const TetMesh& mesh, const std::vector<Eigen::Vector3d>& nodes,
                         const Eigen::Vector4f& color) {
  RenderMesh out;
  out.color = color;
  for (const auto& p : nodes) out.positions.push_back(f(p));
  for (const auto& face : mesh.boundary_faces)
    out.triangles.emplace_back(face[0], face[1], face[2]);
  return out;
}

std::vector<RenderMesh> scene_meshes(const Scene& scene) {
  std::vector<RenderMesh> out;
  for (const auto& o : scene.objects) {
    out.push_back(
        shape_mesh(o.shape, o.pose, Eigen::Vector4f(o.color.x(), o.color.y(), o.color.z(), 1.0f)));
  }
  for (const auto& o : scene.obstacles) {
    out.push_back(
        shape_mesh(o.shape, o.pose, Eigen::Vector4f(o.color.x(), o.color.y(), o.color.z(), 1.0f)));
  }
  return out;
}

RenderMesh probe_mesh(const Scene& scene, const Pose& pose) {
  if (const auto* c = std::get_if<CylinderProbe>(&scene.probe)) {
    std::vector<Eigen::Vector2d> circle;
    for (int k = 0; k < 24; ++k) {
      circle.emplace_back(c->radius * std::cos(2 * M_PI * k / 24),
                          c->radius * std::sin(2 * M_PI * k / 24));
    }
    return prism(circle, -0.5 * c->length, 0.5 * c->length, pose, kProbeColor);
  }
  Pose planar = pose;
  planar.position.z() = 0;
  return prism(std::get<PolygonProbe>(scene.probe).vertices, scene.workspace.min().z(),
               scene.workspace.max().z() + 1e-3, planar, kProbeColor);
}

RenderMesh marker_mesh(const Eigen::Vector3d& point, double radius, const Eigen::Vector4f& color) {
  RenderMesh mesh;
  mesh.color = color;
  const Eigen::Vector3d axes[6] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                   {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
  for (const auto& a : axes) mesh.positions.push_back(f(point + radius * a));
  mesh.triangles = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                    {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  return mesh;
}

RenderMesh plane_mesh(const CollisionPlane& plane, double half_size, const Eigen::Vector4f& color) {
  RenderMesh mesh;
  mesh.color = color;
  const Eigen::Vector3d n = plane.normal.normalized();
  const Eigen::Vector3d u = n.unitOrthogonal(), v = n.cross(u);
  for (const double a : {-1.0, 1.0}) {
    for (const double b : {-1.0, 1.0})
      mesh.positions.push_back(f(plane.point + half_size * (a * u + b * v)));
  }
  mesh.triangles = {{0, 1, 3}, {0, 3, 2}};
  return mesh;
}

std::vector<std::string> camera_preset_names() {
  return {"iso", "front", "side", "top"};
}

std::string default_camera(const Scene& scene) {
  return scene.probe_kind() == ProbeKind::kPlanar ? "top" : "iso";
}

Camera task_camera(const Scene& scene, const Pose& start, const Eigen::Vector3d& target) {
  if (scene.probe_kind() == ProbeKind::kPlanar) return make_camera(scene, "top", "--camera");
  const Eigen::Vector3d entry = probe_tip(scene, start);
  Eigen::AlignedBox3d box = material_bounds(scene);
  box.extend(entry);
  box.extend(target);
  const Eigen::Vector3d c = box.center();
  const double radius = 0.5 * box.sizes().norm();
  const Eigen::Vector3d towards = entry - c;
  Eigen::Vector3d best(1.0, 0.85, 0.7);
  double best_dot = -2.0;
  for (const double x : {1.0, -1.0}) {
    for (const double y : {0.85, -0.85}) {
      for (const double z : {0.7, -0.7}) {  // +z first: from above on a tie
        const Eigen::Vector3d d(x, y, z);
        const double dot = d.normalized().dot(towards);
        if (dot > best_dot + 1e-9) best = d, best_dot = dot;
      }
    }
  }
  Camera camera;
  const double distance = radius / std::sin(0.5 * camera.fov_deg * M_PI / 180.0) * 1.05;
  camera.target = c;
  camera.eye = c + distance * best.normalized();
  camera.up = Eigen::Vector3d::UnitZ();
  camera.near_plane = std::max(1e-3, distance - 2 * radius);
  camera.far_plane = distance + 4 * radius;
  return camera;
}

Camera make_camera(const Scene& scene, const std::string& spec, const std::string& flag) {
  const Eigen::AlignedBox3d box = material_bounds(scene);
  const Eigen::Vector3d c = box.center();
  const double radius = 0.5 * box.sizes().norm();
  Camera camera;
  camera.target = c;
  const double distance = radius / std::sin(0.5 * camera.fov_deg * M_PI / 180.0) * 1.05;
  auto from = [&](const Eigen::Vector3d& direction, const Eigen::Vector3d& up) {
    camera.eye = c + distance * direction.normalized();
    camera.up = up;
    camera.near_plane = std::max(1e-3, distance - 2 * radius);
    camera.far_plane = distance + 4 * radius;
    return camera;
  };
  if (spec == "iso") return from({1.0, 0.85, 0.7}, Eigen::Vector3d::UnitZ());
  if (spec == "front") return from({0, -1, 0.0001}, Eigen::Vector3d::UnitZ());
  if (spec == "side") return from({1, 0, 0.0001}, Eigen::Vector3d::UnitZ());
  if (spec == "top") return from({0, 0, 1}, Eigen::Vector3d::UnitY());
  double e[3], t[3];
  char tail = 0;
  if (std::sscanf(spec.c_str(), "%lf,%lf,%lf:%lf,%lf,%lf%c", &e[0], &e[1], &e[2], &t[0], &t[1],
                  &t[2], &tail) == 6) {
    camera.eye = {e[0], e[1], e[2]};
    camera.target = {t[0], t[1], t[2]};
    if ((camera.eye - camera.target).norm() < 1e-9) {
      throw InputError(flag, "", "eye and target of the free camera coincide");
    }
    camera.near_plane = 1e-3;
    camera.far_plane = (camera.eye - camera.target).norm() + 4 * radius + 10;
    return camera;
  }
  std::string names;
  for (const auto& n : camera_preset_names()) names += (names.empty() ? "" : ", ") + n;
  throw InputError(
      flag, "",
      "expected a camera preset (" + names + ") or \"ex,ey,ez:tx,ty,tz\", got \"" + spec + "\"");
}

void draw_hud(cv::Mat& frame, const std::vector<std::string>& lines,
              const std::vector<HudBar>& bars) {
  const double scale = std::max(0.35, frame.rows / 1200.0);
  const int line_height = static_cast<int>(26 * scale + 6);
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  if (!lines.empty()) {
    int width = 0;
    for (const auto& l : lines) {
      int baseline = 0;
      width = std::max(width, cv::getTextSize(l, font, scale, 1, &baseline).width);
    }
    cv::Mat roi =
        frame(cv::Rect(0, 0, std::min(frame.cols, width + 16),
                       std::min(frame.rows, line_height * static_cast<int>(lines.size()) + 10)));
    cv::Mat panel(roi.size(), roi.type(), cv::Scalar(30, 30, 30));
    cv::addWeighted(panel, 0.6, roi, 0.4, 0, roi);
    for (std::size_t i = 0; i < lines.size(); ++i) {
      cv::putText(frame, lines[i], cv::Point(8, line_height * static_cast<int>(i + 1)), font, scale,
                  cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
    }
  }
  const int bar_width = std::max(40, frame.cols / 4);
  int label_width = 0;
  for (const auto& bar : bars) {
    int baseline = 0;
    label_width =
        std::max(label_width, cv::getTextSize(bar.label, font, scale, 1, &baseline).width);
  }
  const int x0 = 16 + label_width;
  for (std::size_t i = 0; i < bars.size(); ++i) {
    const HudBar& bar = bars[i];
    const int y = frame.rows - line_height * static_cast<int>(bars.size() - i) - 4;
    cv::putText(frame, bar.label, cv::Point(8, y + line_height - 8), font, scale,
                cv::Scalar(20, 20, 20), 1, cv::LINE_AA);
    cv::rectangle(frame, cv::Rect(x0, y + 4, bar_width, line_height - 8), cv::Scalar(200, 200, 200),
                  cv::FILLED);
    const double fraction =
        bar.full_scale > 0 ? std::clamp(bar.value / bar.full_scale, 0.0, 1.0) : 0.0;
    cv::rectangle(
        frame, cv::Rect(x0, y + 4, static_cast<int>(bar_width * fraction), line_height - 8),
        cv::Scalar(255 * bar.color.z(), 255 * bar.color.y(), 255 * bar.color.x()), cv::FILLED);
  }
}

}  // namespace sensei::engine
