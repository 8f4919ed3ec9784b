#include "sensei/app/pipeline/comparison_views.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <opencv2/imgproc.hpp>

#include "sensei/app/render_options.hpp"
#include "sensei/engine/error.hpp"
#include "sensei/engine/path.hpp"
#include "sensei/engine/renderer.hpp"
#include "sensei/engine/scene_view.hpp"
#include "sensei/engine/soft_body_simulation.hpp"

namespace sensei::app::pipeline {
using capture::task_simulation;

namespace {

cv::Scalar bgr(const Eigen::Vector3f& rgb) {
  return cv::Scalar(255.0 * rgb.z(), 255.0 * rgb.y(), 255.0 * rgb.x());
}

// The colour of a class: that of its first object.
Eigen::Vector3f class_color(const engine::Scene& scene, const std::string& label) {
  for (const auto& o : scene.objects) {
    if (o.class_label == label) return o.color;
  }
  return {0.5f, 0.5f, 0.5f};
}

void draw_polyline(cv::Mat& image, const engine::Camera& camera,
                   const std::vector<engine::Pose>& poses, const cv::Scalar& color) {
  std::vector<cv::Point> points;
  for (const auto& p : poses) {
    Eigen::Vector2d px;
    if (camera.project(p.position, image.cols, image.rows, &px)) {
      points.emplace_back(static_cast<int>(std::lround(px.x())),
                          static_cast<int>(std::lround(px.y())));
    }
  }
  if (points.size() >= 2) cv::polylines(image, points, false, color, 2, cv::LINE_AA);
  if (!points.empty()) cv::circle(image, points.front(), 4, color, cv::FILLED, cv::LINE_AA);
}

std::vector<engine::RenderMesh> still_meshes(const engine::Scene& scene,
                                             const engine::DemonstrationTask& task) {
  std::vector<engine::RenderMesh> still = engine::scene_meshes(scene);
  still.push_back(
      engine::marker_mesh(task.target, std::max(task.tolerance, 0.005), engine::kTargetColor));
  return still;
}

// Per-class bars of demonstration (solid) and plan (hatched outline) under the ground truth.
cv::Mat class_bars(const engine::Scene& scene, const TruthEvaluation& demo,
                   const TruthEvaluation& plan, int width) {
  const auto labels = scene.class_labels();
  const int row = 22;
  cv::Mat panel(static_cast<int>(labels.size()) * 2 * row + 34, width, CV_8UC3,
                cv::Scalar(255, 255, 255));
  double full = 1e-12;
  for (std::size_t k = 0; k < labels.size(); ++k) {
    full = std::max({full, demo.class_cost[k], plan.class_cost[k]});
  }
  char text[128];
  std::snprintf(text, sizeof text,
                "cost under the ground truth (S x m^3): demo %.4g, plan %.4g, E = %.4g", demo.total,
                plan.total, demo.total - plan.total);
  cv::putText(panel, text, {8, 18}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
  const int x0 = 120, bar_width = width - x0 - 130;
  for (std::size_t k = 0; k < labels.size(); ++k) {
    const cv::Scalar color = bgr(class_color(scene, labels[k]));
    for (int which = 0; which < 2; ++which) {
      const double value = which == 0 ? demo.class_cost[k] : plan.class_cost[k];
      const int y = 28 + static_cast<int>(2 * k + which) * row;
      std::snprintf(text, sizeof text, "%s %s", labels[k].c_str(), which == 0 ? "demo" : "plan");
      cv::putText(panel, text, {8, y + 15}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1,
                  cv::LINE_AA);
      const int w = static_cast<int>(std::lround(bar_width * value / full));
      const cv::Rect r(x0, y + 3, std::max(w, 1), row - 6);
      if (which == 0) {
        cv::rectangle(panel, r, color, cv::FILLED);
      } else {
        cv::rectangle(panel, r, color, 2);
      }
      std::snprintf(text, sizeof text, "%.4g", value);
      cv::putText(panel, text, {x0 + std::max(w, 1) + 6, y + 15}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
                  cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    }
  }
  return panel;
}

}  // namespace

cv::Mat comparison_picture(const engine::Scene& scene, const engine::DemonstrationTask& task,
                           const std::vector<engine::Pose>& demo,
                           const std::vector<engine::Pose>& plan, const TruthEvaluation& demo_eval,
                           const TruthEvaluation& plan_eval, const std::string& camera_spec,
                           cv::Size view) {
  const engine::Camera camera =
      engine::make_camera(scene, camera_spec.empty() ? engine::default_camera(scene) : camera_spec);
  engine::OffscreenRenderer renderer(view.width, view.height);
  const auto still = still_meshes(scene, task);
  cv::Mat halves[2];
  const std::vector<engine::Pose>* paths[2] = {&demo, &plan};
  const TruthEvaluation* evals[2] = {&demo_eval, &plan_eval};
  for (int h = 0; h < 2; ++h) {
    std::vector<engine::RenderMesh> meshes = still;
    meshes.push_back(engine::probe_mesh(scene, paths[h]->back()));
    halves[h] = renderer.render(meshes, camera);
    draw_polyline(halves[h], camera, *paths[h],
                  h == 0 ? cv::Scalar(40, 40, 200) : cv::Scalar(160, 60, 20));
    char line[96];
    std::snprintf(line, sizeof line, "true cost %.4g", evals[h]->total);
    engine::draw_hud(
        halves[h], {std::string(h == 0 ? "demonstration" : "plan") + " / " + task.name, line}, {});
  }
  cv::Mat top;
  cv::hconcat(halves[0], halves[1], top);
  cv::Mat bars = class_bars(scene, demo_eval, plan_eval, top.cols);
  cv::Mat out;
  cv::vconcat(top, bars, out);
  return out;
}

namespace {

// Frames of one half of the video, at about 30 frames per simulated second; thinned by two
// whenever they pass `kMaxFrames`.
class HalfVideo {
 public:
  static constexpr std::size_t kMaxFrames = 600;
  HalfVideo(const engine::Scene& scene, const engine::DemonstrationTask& task,
            engine::OffscreenRenderer& renderer, const engine::Camera& camera, std::string title)
      : scene_(scene),
        task_(task),
        renderer_(renderer),
        camera_(camera),
        title_(std::move(title)),
        every_(
            std::max(1, static_cast<int>(std::lround(1.0 / (30.0 * scene.simulation.time_step))))),
        tracker_(scene.objects.size()) {}

  void on_step(const engine::SoftBodySimulation& sim, const engine::Pose& pose,
               const std::vector<double>& truth) {
    tracker_.update(sim);
    if (sim.steps() % every_ != 0) return;
    std::vector<engine::RenderMesh> meshes;
    std::vector<engine::HudBar> bars;
    double cost = 0.0;
    for (std::size_t i = 0; i < scene_.objects.size(); ++i) {
      const auto& o = scene_.objects[i];
      meshes.push_back(engine::deformed_mesh(
          sim.rest_mesh(static_cast<int>(i)), sim.node_positions(static_cast<int>(i)),
          Eigen::Vector4f(o.color.x(), o.color.y(), o.color.z(), 1.0f)));
      const double v = sim.deformation_volume(static_cast<int>(i));
      full_ = std::max(full_, v);
      bars.push_back({o.name, v, 0.0, o.color});
      cost += truth[i] * tracker_.features()[i];
    }
    for (auto& b : bars) b.full_scale = std::max(full_, 1e-9);
    for (const auto& o : scene_.obstacles) {
      meshes.push_back(engine::shape_mesh(
          o.shape, o.pose, Eigen::Vector4f(o.color.x(), o.color.y(), o.color.z(), 1.0f)));
    }
    meshes.push_back(
        engine::marker_mesh(task_.target, std::max(task_.tolerance, 0.005), engine::kTargetColor));
    meshes.push_back(engine::probe_mesh(scene_, pose));
    cv::Mat frame = renderer_.render(meshes, camera_);
    char line[96];
    std::snprintf(line, sizeof line, "t = %.2f s, simulated cost %.3g", sim.time(), cost);
    engine::draw_hud(frame, {title_, line}, bars);
    frames_.push_back(frame);
    if (frames_.size() > kMaxFrames) {
      std::vector<cv::Mat> kept;
      for (std::size_t k = 0; k < frames_.size(); k += 2) kept.push_back(frames_[k]);
      frames_.swap(kept);
      every_ *= 2;
    }
  }
  std::vector<cv::Mat>& frames() { return frames_; }
  int every() const { return every_; }

 private:
  const engine::Scene& scene_;
  const engine::DemonstrationTask& task_;
  engine::OffscreenRenderer& renderer_;
  const engine::Camera& camera_;
  std::string title_;
  int every_;
  engine::SimulatedFeatureTracker tracker_;
  double full_ = 0.0;
  std::vector<cv::Mat> frames_;
};

}  // namespace

int write_comparison_video(const std::string& file, const engine::Scene& scene,
                           const engine::DemonstrationTask& task, const Demonstration& demo,
                           const std::vector<engine::Pose>& plan, const std::vector<double>& truth,
                           const std::string& camera_spec, cv::Size view) {
  const engine::Camera camera =
      engine::make_camera(scene, camera_spec.empty() ? engine::default_camera(scene) : camera_spec);
  engine::OffscreenRenderer renderer(view.width, view.height);
  HalfVideo left(scene, task, renderer, camera, "demonstration / " + task.name);
  HalfVideo right(scene, task, renderer, camera, "plan / " + task.name);
  std::cerr << "compare: replaying the demonstration (" << demo.steps.size() << " steps)\n";
  replay_demonstration(scene, demo, [&](const engine::SoftBodySimulation& sim) {
    left.on_step(sim, sim.probe_pose(), truth);
  });
  std::cerr << "compare: simulating the plan (" << plan.size() << " poses)\n";
  engine::simulate_path(scene, plan,
                        [&](const engine::SoftBodySimulation& sim, const engine::Pose& pose) {
                          right.on_step(sim, pose, truth);
                        });
  // Both halves at one rate: the slower-sampled one's.
  auto thin = [](HalfVideo& h, int every) {
    const int factor = every / h.every();
    if (factor <= 1) return;
    std::vector<cv::Mat> kept;
    for (std::size_t k = 0; k < h.frames().size(); k += factor) kept.push_back(h.frames()[k]);
    h.frames().swap(kept);
  };
  const int every = std::max(left.every(), right.every());
  thin(left, every);
  thin(right, every);
  const std::size_t count =
      std::max<std::size_t>(1, std::max(left.frames().size(), right.frames().size()));
  const double fps = 1.0 / (every * scene.simulation.time_step);
  engine::VideoRecorder recorder(file, fps, cv::Size(2 * view.width, view.height));
  const cv::Mat blank(view, CV_8UC3, cv::Scalar(255, 255, 255));
  for (std::size_t k = 0; k < count; ++k) {
    auto pick = [&](HalfVideo& h) -> const cv::Mat& {
      if (h.frames().empty()) return blank;
      return h.frames()[std::min(k, h.frames().size() - 1)];
    };
    cv::Mat frame;
    cv::hconcat(pick(left), pick(right), frame);
    recorder.write(frame);
  }
  return recorder.finish();
}

}  // namespace sensei::app::pipeline
