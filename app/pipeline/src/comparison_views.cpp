#include "sensei/app/pipeline/comparison_views.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <opencv2/imgproc.hpp>

#include "sensei/app/render_options.hpp"
#include "sensei/engine/action_view.hpp"
#include "sensei/engine/error.hpp"
#include "sensei/engine/path.hpp"
#include "sensei/engine/renderer.hpp"
#include "sensei/engine/scene_view.hpp"
#include "sensei/engine/soft_body_simulation.hpp"
#include "sensei/engine/video_recorder.hpp"

namespace sensei::app::pipeline {
using capture::Demonstration;
using capture::task_simulation;
using method::append_displaced_cells;
using method::displaced_cells;
using method::DisplacedCells;
using method::TruthEvaluation;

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

namespace {

// Source colours of the comparison picture: the demonstration red, the plan blue (RGBA).
const Eigen::Vector4f kDemoColor{0.85f, 0.12f, 0.12f, 1.0f};
const Eigen::Vector4f kPlanColor{0.12f, 0.3f, 0.9f, 1.0f};

cv::Scalar bgr4(const Eigen::Vector4f& rgba) {
  return cv::Scalar(255.0 * rgba[2], 255.0 * rgba[1], 255.0 * rgba[0]);
}

// One cube of edge `size` per displaced cell, per object, shaded halfway to `source`.
void add_cell_cubes(std::vector<engine::RenderMesh>& meshes, const engine::Scene& scene,
                    const DisplacedCells& cells, double size, const Eigen::Vector4f& source) {
  std::vector<engine::RenderMesh> per_object(scene.objects.size());
  for (std::size_t i = 0; i < per_object.size(); ++i) {
    const Eigen::Vector3f c = scene.objects[i].color;
    per_object[i].color = 0.5f * Eigen::Vector4f(c.x(), c.y(), c.z(), 1.0f) + 0.5f * source;
  }
  const float h = static_cast<float>(0.5 * size);
  static const int kFaces[12][3] = {{0, 1, 3}, {0, 3, 2}, {4, 6, 7}, {4, 7, 5},
                                    {0, 4, 5}, {0, 5, 1}, {2, 3, 7}, {2, 7, 6},
                                    {0, 2, 6}, {0, 6, 4}, {1, 5, 7}, {1, 7, 3}};
  for (std::size_t k = 0; k < cells.centres.size(); ++k) {
    engine::RenderMesh& m = per_object[static_cast<std::size_t>(cells.objects[k])];
    const int base = static_cast<int>(m.positions.size());
    const Eigen::Vector3f c = cells.centres[k].cast<float>();
    for (int corner = 0; corner < 8; ++corner) {
      m.positions.push_back(
          c + Eigen::Vector3f(corner & 1 ? h : -h, corner & 2 ? h : -h, corner & 4 ? h : -h));
    }
    for (const auto& f : kFaces) m.triangles.emplace_back(base + f[0], base + f[1], base + f[2]);
  }
  for (auto& m : per_object) {
    if (!m.triangles.empty()) meshes.push_back(std::move(m));
  }
}

std::vector<Eigen::Vector3d> tips_of(const engine::Scene& scene,
                                     const std::vector<engine::Pose>& poses) {
  std::vector<Eigen::Vector3d> tips;
  for (const auto& p : poses) tips.push_back(engine::probe_tip(scene, p));
  return tips;
}

}  // namespace

cv::Mat comparison_picture(const ComparisonScene& where, const EvaluatedPath& demo_path,
                           const EvaluatedPath& plan_path, const ComparisonLook& look) {
  const engine::DeformationCost& cost = where.cost;
  const engine::DemonstrationTask& task = where.task;
  const std::vector<engine::Pose>& demo = demo_path.poses;
  const std::vector<engine::Pose>& plan = plan_path.poses;
  const TruthEvaluation& demo_eval = demo_path.evaluation;
  const TruthEvaluation& plan_eval = plan_path.evaluation;
  const std::string& camera_spec = look.camera;
  const cv::Size view = look.view;
  const engine::Scene& scene = cost.model().scene();
  const DisplacedCells cells[2] = {displaced_cells(cost, demo), displaced_cells(cost, plan)};
  const std::vector<engine::Pose>* paths[2] = {&demo, &plan};
  const Eigen::Vector4f colors[2] = {kDemoColor, kPlanColor};
  // The action view of the demonstration's last pose, framing the cells both paths displaced (the
  // target when they displaced none).
  Eigen::Vector3d focus = task.target;
  const std::size_t displaced = cells[0].centres.size() + cells[1].centres.size();
  if (displaced > 0) {
    focus.setZero();
    for (const auto& c : cells)
      for (const auto& p : c.centres) focus += p / static_cast<double>(displaced);
  }
  const engine::ActionView action = engine::action_view(scene, demo.back(), focus);
  const engine::Camera overview =
      engine::make_camera(scene, camera_spec.empty() ? engine::default_camera(scene) : camera_spec);
  engine::OffscreenRenderer renderer(view.width, view.height);
  cv::Mat halves[2];
  for (int h = 0; h < 2; ++h) {
    const bool cut = h == 0 && scene.probe_kind() != engine::ProbeKind::kPlanar;
    const engine::Camera& camera = h == 0 ? action.camera : overview;
    std::vector<engine::RenderMesh> meshes = engine::scene_meshes(scene);
    for (auto& m : meshes) {
      if (cut) m.cut = action.cut;
    }
    meshes.push_back(
        engine::marker_mesh(task.target, std::max(task.tolerance, 0.005), engine::kTargetColor));
    for (int s = 0; s < 2; ++s) {
      meshes.push_back(engine::probe_mesh(scene, paths[s]->back()));
      meshes.back().color = colors[s];
      // In the action view the probes are translucent: the cells they displaced lie inside them.
      if (h == 0) meshes.back().color[3] = 0.3f;
      add_cell_cubes(meshes, scene, cells[s], (s == 0 ? 1.0 : 0.6) * cells[s].cell_size, colors[s]);
    }
    halves[h] = renderer.render(meshes, camera);
    for (int s = 0; s < 2; ++s) {
      engine::draw_trail(halves[h], camera, tips_of(scene, *paths[s]), bgr4(colors[s]), 2);
    }
    char line[128];
    std::snprintf(line, sizeof line, "demonstration (red) %.4g, plan (blue) %.4g", demo_eval.total,
                  plan_eval.total);
    engine::draw_hud(
        halves[h],
        {task.name + (h == 0 ? ": around the displaced voxels, cut away" : ": overview"),
         std::string("true cost: ") + line, "cubes: displaced voxels (demo large, plan small)"},
        {});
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
// whenever they pass `kMaxFrames`. With `follow`, the action view (following this half's tip
// towards the target, cut away, coloured by displacement), else `camera`. Each frame shows this
// half's probe in `color` with its tip's path so far, and the other half's whole path (`other`,
// tips) as a thin line in `other_color`.
class HalfVideo {
 public:
  static constexpr std::size_t kMaxFrames = 600;
  HalfVideo(const engine::DeformationCost& cost, const engine::DemonstrationTask& task,
            engine::OffscreenRenderer& renderer, const engine::Camera& camera, bool follow,
            std::string title, const Eigen::Vector4f& color, std::vector<Eigen::Vector3d> other,
            const Eigen::Vector4f& other_color)
      : cost_(cost),
        scene_(cost.model().scene()),
        displaced_(cost.model().grid()),
        task_(task),
        renderer_(renderer),
        camera_(camera),
        follow_(follow),
        title_(std::move(title)),
        color_(color),
        other_(std::move(other)),
        other_color_(other_color),
        every_(
            std::max(1, static_cast<int>(std::lround(1.0 / (30.0 * scene_.simulation.time_step))))),
        tracker_(scene_.objects.size()) {}

  void on_step(const engine::SoftBodySimulation& sim, const engine::Pose& pose,
               const std::vector<double>& truth) {
    tracker_.update(sim);
    tips_.push_back(engine::probe_tip(scene_, pose));
    // The voxel cells displaced so far, as the voxel cost counts them along the poses executed.
    if (tips_.size() == 1) {
      cost_.displace(pose, displaced_);
    } else {
      cost_.motion(last_, pose, displaced_);
    }
    last_ = pose;
    if (sim.steps() % every_ != 0) return;
    const engine::ActionView action = engine::action_view(scene_, pose, task_.target);
    const engine::Camera& camera = follow_ ? action.camera : camera_;
    const bool cut = follow_ && scene_.probe_kind() != engine::ProbeKind::kPlanar;
    const double full_displacement = engine::displacement_full_scale(scene_);
    std::vector<engine::RenderMesh> meshes;
    std::vector<engine::HudBar> bars;
    double cost = 0.0;
    for (std::size_t i = 0; i < scene_.objects.size(); ++i) {
      const auto& o = scene_.objects[i];
      for (auto& m : engine::displacement_meshes(
               sim.rest_mesh(static_cast<int>(i)), sim.node_positions(static_cast<int>(i)),
               Eigen::Vector4f(o.color.x(), o.color.y(), o.color.z(), 1.0f), full_displacement,
               cut ? action.cut : Eigen::Vector4f(0, 0, 0, 1)))
        meshes.push_back(std::move(m));
      const double v = sim.deformation_volume(static_cast<int>(i));
      full_ = std::max(full_, v);
      bars.push_back({o.name, v, 0.0, o.color});
      cost += truth[i] * tracker_.features()[i];
    }
    for (auto& b : bars) b.full_scale = std::max(full_, 1e-9);
    for (const auto& o : scene_.obstacles) {
      meshes.push_back(engine::shape_mesh(
          o.shape, o.pose, Eigen::Vector4f(o.color.x(), o.color.y(), o.color.z(), 1.0f)));
      if (cut) meshes.back().cut = action.cut;
    }
    meshes.push_back(
        engine::marker_mesh(task_.target, std::max(task_.tolerance, 0.005), engine::kTargetColor));
    meshes.push_back(engine::probe_mesh(scene_, pose));
    meshes.back().color = color_;
    meshes.back().color[3] = 0.3f;  // translucent: the displaced cells lie inside it
    add_cell_cubes(meshes, scene_, cells_so_far(), cost_.model().grid().resolution(), color_);
    cv::Mat frame = renderer_.render(meshes, camera);
    engine::draw_trail(frame, camera, other_, bgr4(other_color_), 1);
    engine::draw_trail(frame, camera, tips_, bgr4(color_), 2);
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
  // The displaced cells as centres and objects, converting only the cells new since last time.
  const DisplacedCells& cells_so_far() {
    converted_ = append_displaced_cells(cost_.model(), displaced_, converted_, cells_);
    return cells_;
  }

  const engine::DeformationCost& cost_;
  const engine::Scene& scene_;
  engine::DisplacedVoxels displaced_;
  DisplacedCells cells_;
  std::size_t converted_ = 0;
  engine::Pose last_;
  const engine::DemonstrationTask& task_;
  engine::OffscreenRenderer& renderer_;
  const engine::Camera& camera_;
  bool follow_;
  std::string title_;
  Eigen::Vector4f color_;
  std::vector<Eigen::Vector3d> other_, tips_;
  Eigen::Vector4f other_color_;
  int every_;
  engine::SimulatedFeatureTracker tracker_;
  double full_ = 0.0;
  std::vector<cv::Mat> frames_;
};

}  // namespace

int write_comparison_video(const std::string& file, const ComparisonScene& where,
                           const Demonstration& demo, const std::vector<engine::Pose>& plan,
                           const std::vector<double>& truth, const ComparisonLook& look) {
  const engine::DeformationCost& cost = where.cost;
  const engine::DemonstrationTask& task = where.task;
  const std::string& camera_spec = look.camera;
  const cv::Size view = look.view;
  const engine::Scene& scene = cost.model().scene();
  const engine::Camera camera =
      engine::make_camera(scene, camera_spec.empty() ? engine::default_camera(scene) : camera_spec);
  engine::OffscreenRenderer renderer(view.width, view.height);
  std::vector<engine::Pose> demo_poses;
  for (const auto& step : demo.steps) demo_poses.push_back(step.pose);
  const bool follow = camera_spec.empty();
  HalfVideo left(cost, task, renderer, camera, follow, "demonstration (red) / " + task.name,
                 kDemoColor, tips_of(scene, plan), kPlanColor);
  HalfVideo right(cost, task, renderer, camera, follow, "plan (blue) / " + task.name, kPlanColor,
                  tips_of(scene, demo_poses), kDemoColor);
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
  print_video_note(recorder);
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
