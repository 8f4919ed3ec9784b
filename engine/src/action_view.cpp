#include "sensei/engine/action_view.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "sensei/engine/task.hpp"

namespace sensei::engine {
namespace {

// How much of the probe behind its tip the action view keeps in frame (m).
constexpr double kFramedShaft = 0.3;

}  // namespace

ActionView action_view(const Scene& scene, const Pose& probe, const Eigen::Vector3d& focus,
                       double fov_deg) {
  const Eigen::Vector3d tip = probe_tip(scene, probe);
  const Eigen::Vector3d axis = (probe.rotation * Eigen::Vector3d::UnitZ()).normalized();
  const bool planar = scene.probe_kind() == ProbeKind::kPlanar;
  Eigen::Vector3d side = Eigen::Vector3d::UnitZ();
  if (!planar) {
    side -= side.dot(axis) * axis;
    if (side.norm() < 1e-6) side = axis.unitOrthogonal();  // a vertical probe: any side
    side.normalize();
  }
  // Frame the tip, the focus and the stretch of probe behind the tip, where it presses material.
  Eigen::AlignedBox3d framed(tip);
  framed.extend(focus);
  framed.extend(tip - kFramedShaft * axis);
  const Eigen::Vector3d centre = framed.center();
  const double radius = std::max(0.12, 0.5 * framed.diagonal().norm() + 0.04);
  const double distance = radius / std::sin(0.5 * fov_deg * M_PI / 180.0);
  ActionView view;
  view.camera.fov_deg = fov_deg;
  view.camera.target = centre;
  if (planar) {
    view.camera.eye = centre + distance * side;
    view.camera.up = axis - axis.dot(side) * side;
    if (view.camera.up.norm() < 1e-6) view.camera.up = Eigen::Vector3d::UnitY();
  } else {
    view.camera.eye = centre + distance * (side - 0.35 * axis).normalized();
    view.camera.up = axis;
    view.cut = Eigen::Vector4f(static_cast<float>(-side.x()), static_cast<float>(-side.y()),
                               static_cast<float>(-side.z()), static_cast<float>(side.dot(tip)));
  }
  view.camera.near_plane = std::max(1e-3, 0.02 * distance);
  view.camera.far_plane = 20.0 * distance + scene.workspace.diagonal().norm();
  return view;
}

double displacement_full_scale(const Scene& scene) {
  if (const auto* cylinder = std::get_if<CylinderProbe>(&scene.probe))
    return 5.0 * cylinder->radius;
  return 0.05;
}

std::vector<RenderMesh> displacement_meshes(const TetMesh& mesh,
                                            const std::vector<Eigen::Vector3d>& nodes,
                                            const Eigen::Vector4f& color, double full_scale,
                                            const Eigen::Vector4f& cut) {
  constexpr int kSteps = 6;
  const Eigen::Vector4f red(0.9f, 0.05f, 0.05f, color[3]);
  std::array<RenderMesh, kSteps> steps;
  for (int k = 0; k < kSteps; ++k) {
    const float share = static_cast<float>(k) / (kSteps - 1);
    steps[k].color = (1.0f - share) * color + share * red;
    steps[k].cut = cut;
  }
  std::vector<int> index(nodes.size(), -1);
  for (const auto& face : mesh.boundary_faces) {
    double moved = 0.0;
    for (int n : face) moved = std::max(moved, (nodes[n] - mesh.nodes[n]).norm());
    const int k =
        std::clamp(static_cast<int>(std::ceil((kSteps - 1) * moved / full_scale)), 0, kSteps - 1);
    RenderMesh& out = steps[k];
    Eigen::Vector3i triangle;
    for (int c = 0; c < 3; ++c) {
      // One copy of a node per step mesh: positions are per mesh.
      const int n = face[c];
      out.positions.push_back(nodes[n].cast<float>());
      triangle[c] = static_cast<int>(out.positions.size()) - 1;
    }
    out.triangles.push_back(triangle);
  }
  std::vector<RenderMesh> out;
  for (auto& step : steps) {
    if (!step.triangles.empty()) out.push_back(std::move(step));
  }
  return out;
}

void draw_trail(cv::Mat& frame, const Camera& camera, const std::vector<Eigen::Vector3d>& points,
                const cv::Scalar& bgr, int thickness) {
  std::vector<cv::Point> pixels;
  auto flush = [&] {
    if (pixels.size() >= 2) cv::polylines(frame, pixels, false, bgr, thickness, cv::LINE_AA);
    pixels.clear();
  };
  for (const Eigen::Vector3d& p : points) {
    Eigen::Vector2d pixel;
    if (!camera.project(p, frame.cols, frame.rows, &pixel) || std::abs(pixel.x()) > 1e5 ||
        std::abs(pixel.y()) > 1e5) {
      flush();
      continue;
    }
    pixels.emplace_back(static_cast<int>(std::lround(pixel.x())),
                        static_cast<int>(std::lround(pixel.y())));
  }
  flush();
}

}  // namespace sensei::engine
