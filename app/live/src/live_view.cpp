#include "sensei/app/live/live_view.hpp"

#include <SDL.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <opencv2/imgproc.hpp>
#include <thread>

#include "sensei/app/render_options.hpp"
#include "sensei/app/wall_clock.hpp"
#include "sensei/engine/action_view.hpp"
#include "sensei/engine/error.hpp"
#include "sensei/engine/scene_view.hpp"
#include "sensei/engine/soft_body_simulation.hpp"
#include "sensei/engine/video_recorder.hpp"

namespace sensei::app::live {
using capture::same_pose_bits;
using capture::scene_hash;
using capture::task_simulation;

namespace {

using engine::InputError;

std::string format(const char* pattern, double a, double b = 0, double c = 0) {
  char text[160];
  std::snprintf(text, sizeof text, pattern, a, b, c);
  return text;
}

engine::DemonstrationTask task_of(const engine::Scene& scene, const Demonstration& demo) {
  if (demo.scene_name != scene.name || demo.scene_hash != scene_hash(scene)) {
    throw InputError(demo.file, "scene_hash",
                     "recorded in scene \"" + demo.scene_name + "\" (" + demo.scene_hash +
                         "), not in this one \"" + scene.name + "\" (" + scene_hash(scene) + ")");
  }
  return engine::task_from_json(nlohmann::json::parse(demo.task_json), demo.file + ": task", scene);
}

engine::Camera camera_of(const engine::Scene& scene, const std::string& spec) {
  return engine::make_camera(scene, spec.empty() ? engine::default_camera(scene) : spec,
                             "--camera");
}

// Simulation steps per frame for 30 frames per simulated second.
int steps_per_frame(double dt) {
  return std::max(1, static_cast<int>(std::lround(1.0 / (30 * dt))));
}

}  // namespace

SimSnapshot SimSnapshot::of(const engine::SoftBodySimulation& simulation) {
  SimSnapshot s;
  s.step = simulation.steps();
  s.time = simulation.time();
  s.probe = simulation.probe_pose();
  s.volumes = simulation.deformation_volumes();
  for (std::size_t i = 0; i < s.volumes.size(); ++i)
    s.nodes.push_back(simulation.node_positions(static_cast<int>(i)));
  return s;
}

TaskFrameRenderer::TaskFrameRenderer(const engine::Scene& scene,
                                     const engine::DemonstrationTask& task,
                                     const engine::SoftBodySimulation& simulation, cv::Size size)
    : scene_(scene), task_(task), size_(size), renderer_(size.width, size.height) {
  for (std::size_t i = 0; i < scene.objects.size(); ++i)
    rest_.push_back(simulation.rest_mesh(static_cast<int>(i)));
}

double TaskFrameRenderer::distance_to_target(const engine::Pose& pose) const {
  return engine::distance_to_target(scene_, task_, pose);
}

cv::Mat TaskFrameRenderer::draw(const SimSnapshot& state, const engine::Camera& camera,
                                engine::OffscreenRenderer& r, const Eigen::Vector4f& cut,
                                bool action) {
  std::vector<engine::RenderMesh> meshes;
  const double full_displacement = engine::displacement_full_scale(scene_);
  for (std::size_t i = 0; i < scene_.objects.size(); ++i) {
    const auto& o = scene_.objects[i];
    const Eigen::Vector4f color(o.color.x(), o.color.y(), o.color.z(), 1.0f);
    if (action) {
      for (auto& m :
           engine::displacement_meshes(rest_[i], state.nodes[i], color, full_displacement, cut))
        meshes.push_back(std::move(m));
    } else {
      meshes.push_back(engine::deformed_mesh(rest_[i], state.nodes[i], color));
    }
  }
  for (const auto& o : scene_.obstacles) {
    meshes.push_back(engine::shape_mesh(
        o.shape, o.pose, Eigen::Vector4f(o.color.x(), o.color.y(), o.color.z(), 1.0f)));
    meshes.back().cut = cut;
  }
  meshes.push_back(engine::probe_mesh(scene_, state.probe));
  meshes.push_back(
      engine::marker_mesh(task_.target, std::max(task_.tolerance, 0.01), engine::kTargetColor));
  if (!action) {
    Eigen::Vector4f faint = engine::kPlaneColor;
    faint.w() = std::min(faint.w(), 0.12f);
    for (const auto& plane : task_.planes)
      meshes.push_back(engine::plane_mesh(plane_square(plane), plane_half_size(), faint));
  }
  cv::Mat frame = r.render(meshes, camera);
  std::vector<Eigen::Vector3d> tips;
  for (const auto& [step, tip] : trail_) tips.push_back(tip);
  engine::draw_trail(frame, camera, tips, cv::Scalar(20, 20, 20), action ? 2 : 1);
  return frame;
}

cv::Mat TaskFrameRenderer::render(const SimSnapshot& state, const engine::Camera& camera,
                                  const std::vector<std::string>& hud_lines, FrameLayout layout) {
  std::vector<engine::HudBar> bars;
  for (std::size_t i = 0; i < scene_.objects.size(); ++i) {
    const auto& o = scene_.objects[i];
    full_scale_ = std::max(full_scale_, state.volumes[i]);
    const bool probed = o.name == task_.pair.first || o.name == task_.pair.second;
    bars.push_back({o.name + (probed ? " *" : ""), state.volumes[i], 0.0, o.color});
  }
  for (auto& bar : bars) bar.full_scale = std::max(full_scale_, 1e-9);
  return render(state, camera, hud_lines, bars, layout);
}

cv::Mat TaskFrameRenderer::render(const SimSnapshot& state, const engine::Camera& camera,
                                  const std::vector<std::string>& hud_lines,
                                  const std::vector<engine::HudBar>& bars, FrameLayout layout) {
  while (!trail_.empty() && trail_.back().first > state.step) trail_.pop_back();
  if (trail_.empty() || trail_.back().first < state.step)
    trail_.emplace_back(state.step, engine::probe_tip(scene_, state.probe));
  // The action view only when the layout shows it.
  const engine::ActionView action = layout == FrameLayout::kOverview
                                        ? engine::ActionView{}
                                        : engine::action_view(scene_, state.probe, task_.target);
  const bool action_main = layout == FrameLayout::kActionWithOverviewInset;
  cv::Mat frame = action_main ? draw(state, action.camera, renderer_, action.cut, true)
                              : draw(state, camera, renderer_, Eigen::Vector4f(0, 0, 0, 1), false);
  draw_overlay(frame, state, action_main ? action.camera : camera, action_main);
  if (layout != FrameLayout::kOverview) {
    const cv::Size inset(std::max(16, size_.width / 3), std::max(16, size_.height / 3));
    if (!inset_renderer_)
      inset_renderer_ = std::make_unique<engine::OffscreenRenderer>(inset.width, inset.height);
    const cv::Mat small =
        action_main ? draw(state, camera, *inset_renderer_, Eigen::Vector4f(0, 0, 0, 1), false)
                    : draw(state, action.camera, *inset_renderer_, action.cut, true);
    // Bottom right: the HUD's text is top left, its bars bottom left, the timeline along the
    // bottom edge.
    const cv::Rect where(frame.cols - small.cols - 4, frame.rows - small.rows - 12, small.cols,
                         small.rows);
    small.copyTo(frame(where));
    cv::rectangle(frame, where, cv::Scalar(60, 60, 60), 1);
  }
  engine::draw_hud(frame, hud_lines, bars);
  return frame;
}

double TaskFrameRenderer::plane_half_size() const {
  // Large enough to show the funnel between the start and the target, not the whole workspace.
  const double reach = (task_.target - engine::probe_tip(scene_, task_.start)).norm();
  return std::clamp(0.6 * reach, 0.05, 0.6 * scene_.workspace.sizes().maxCoeff());
}

engine::CollisionPlane TaskFrameRenderer::plane_square(const engine::CollisionPlane& plane) const {
  // Centred where the start-to-target segment's midpoint projects onto the plane.
  const Eigen::Vector3d mid = 0.5 * (task_.target + engine::probe_tip(scene_, task_.start));
  const Eigen::Vector3d n = plane.normal.normalized();
  return {mid - n.dot(mid - plane.point) * n, plane.normal};
}

void TaskFrameRenderer::draw_overlay(cv::Mat& frame, const SimSnapshot& state,
                                     const engine::Camera& camera, bool action) const {
  const double scale = std::max(0.35, frame.rows / 1200.0);
  if (!action) {
    for (const auto& plane : task_.planes) {
      const engine::CollisionPlane square = plane_square(plane);
      const Eigen::Vector3d n = square.normal.normalized();
      const Eigen::Vector3d u = n.unitOrthogonal(), v = n.cross(u);
      const double h = plane_half_size();
      const Eigen::Vector3d corners[4] = {square.point + h * (u + v), square.point + h * (u - v),
                                          square.point + h * (-u - v), square.point + h * (v - u)};
      for (int i = 0; i < 4; ++i) {
        Eigen::Vector2d a, b;
        if (camera.project(corners[i], frame.cols, frame.rows, &a) &&
            camera.project(corners[(i + 1) % 4], frame.cols, frame.rows, &b)) {
          cv::line(frame, cv::Point(static_cast<int>(a.x()), static_cast<int>(a.y())),
                   cv::Point(static_cast<int>(b.x()), static_cast<int>(b.y())),
                   cv::Scalar(150, 150, 150), 1, cv::LINE_AA);
        }
      }
    }
  }
  Eigen::Vector2d px;
  if (!camera.project(task_.target, frame.cols, frame.rows, &px)) return;
  const cv::Point c(static_cast<int>(std::lround(px.x())), static_cast<int>(std::lround(px.y())));
  const int r = std::max(6, static_cast<int>(12 * scale * 2));
  const cv::Scalar ring(0, 0, 230);
  cv::circle(frame, c, r, cv::Scalar(255, 255, 255), 3, cv::LINE_AA);
  cv::circle(frame, c, r, ring, 2, cv::LINE_AA);
  cv::line(frame, c - cv::Point(r + 4, 0), c - cv::Point(r / 2, 0), ring, 2, cv::LINE_AA);
  cv::line(frame, c + cv::Point(r / 2, 0), c + cv::Point(r + 4, 0), ring, 2, cv::LINE_AA);
  cv::line(frame, c - cv::Point(0, r + 4), c - cv::Point(0, r / 2), ring, 2, cv::LINE_AA);
  cv::line(frame, c + cv::Point(0, r / 2), c + cv::Point(0, r + 4), ring, 2, cv::LINE_AA);
  const std::string text = format("target %.0f mm", 1000 * distance_to_target(state.probe));
  const cv::Point at = c + cv::Point(r + 6, -r / 2);
  cv::putText(frame, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(255, 255, 255), 3,
              cv::LINE_AA);
  cv::putText(frame, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, ring, 1, cv::LINE_AA);
}

struct LiveWindow::Impl {
  SDL_Window* window = nullptr;
  SDL_Renderer* renderer = nullptr;
  SDL_Texture* texture = nullptr;
  cv::Size texture_size;
  bool dragging = false, dragged = false;
  double click = -1;
};

LiveWindow::LiveWindow(const std::string& title, cv::Size size, const engine::Camera& camera,
                       const std::string& device)
    : impl_(std::make_unique<Impl>()), camera_(camera), preset_(camera) {
  const char* display = std::getenv("DISPLAY");
  const char* wayland = std::getenv("WAYLAND_DISPLAY");
  const char* driver = std::getenv("SDL_VIDEODRIVER");
  auto no_display = [&](const std::string& why) {
    return InputError(device, "",
                      "cannot open the live window (" + why + "); check that DISPLAY (now " +
                          (display ? display : "unset") + ") or WAYLAND_DISPLAY (now " +
                          (wayland ? wayland : "unset") +
                          ") names a running display, e.g. 'Xvfb :99 &' and DISPLAY=:99; "
                          "without a display use --input script:FILE or replay without --view");
  };
  if (!display && !wayland && !driver) throw no_display("no display: DISPLAY is not set");
  // Plain software blits: no OpenGL in the window, so GLX never meets the OSMesa context.
  SDL_SetHint(SDL_HINT_FRAMEBUFFER_ACCELERATION, "0");
  SDL_SetHint(SDL_HINT_RENDER_DRIVER, "software");
  if (SDL_InitSubSystem(SDL_INIT_VIDEO) != 0) {
    throw no_display(std::string("SDL: ") + SDL_GetError());
  }
  const std::string used = SDL_GetCurrentVideoDriver() ? SDL_GetCurrentVideoDriver() : "";
  if (!driver && (used == "offscreen" || used == "dummy")) {
    SDL_QuitSubSystem(SDL_INIT_VIDEO);
    throw no_display("SDL found only its " + used + " video driver");
  }
  impl_->window =
      SDL_CreateWindow(title.c_str(), SDL_WINDOWPOS_CENTERED, SDL_WINDOWPOS_CENTERED, size.width,
                       size.height, SDL_WINDOW_SHOWN | SDL_WINDOW_RESIZABLE);
  if (impl_->window != nullptr) {
    impl_->renderer = SDL_CreateRenderer(impl_->window, -1, SDL_RENDERER_SOFTWARE);
  }
  if (impl_->renderer == nullptr) {
    const std::string error = SDL_GetError();
    if (impl_->window) SDL_DestroyWindow(impl_->window);
    SDL_QuitSubSystem(SDL_INIT_VIDEO);
    throw InputError(device, "",
                     "cannot create the live window (SDL: " + error +
                         "); check the display named by DISPLAY accepts windows");
  }
  SDL_RaiseWindow(impl_->window);
  SDL_SetWindowInputFocus(impl_->window);
}

LiveWindow::~LiveWindow() {
  if (impl_->texture) SDL_DestroyTexture(impl_->texture);
  SDL_DestroyRenderer(impl_->renderer);
  SDL_DestroyWindow(impl_->window);
  SDL_QuitSubSystem(SDL_INIT_VIDEO);
}

std::vector<WindowEvent> LiveWindow::pump() {
  std::vector<WindowEvent> events;
  SDL_Event e;
  while (SDL_PollEvent(&e)) {
    switch (e.type) {
      case SDL_QUIT:
        events.push_back({WindowEvent::kQuit, 0});
        break;
      case SDL_WINDOWEVENT:
        if (e.window.event == SDL_WINDOWEVENT_CLOSE) events.push_back({WindowEvent::kQuit, 0});
        if (e.window.event == SDL_WINDOWEVENT_FOCUS_LOST)
          events.push_back({WindowEvent::kFocusLost, 0, 0, e.window.timestamp});
        break;
      case SDL_KEYDOWN:
      case SDL_KEYUP:
        if (!e.key.repeat) {
          events.push_back({e.type == SDL_KEYDOWN ? WindowEvent::kKey : WindowEvent::kKeyUp,
                            static_cast<int>(e.key.keysym.sym),
                            static_cast<int>(e.key.keysym.scancode), e.key.timestamp});
        }
        break;
      case SDL_CONTROLLERBUTTONDOWN:
        events.push_back(
            {WindowEvent::kControllerButton, e.cbutton.button, 0, e.cbutton.timestamp});
        break;
      case SDL_MOUSEBUTTONDOWN:
        if (e.button.button == SDL_BUTTON_LEFT) impl_->dragging = true, impl_->dragged = false;
        break;
      case SDL_MOUSEBUTTONUP:
        if (e.button.button == SDL_BUTTON_LEFT) {
          if (impl_->dragging && !impl_->dragged) {
            int w = 1, h = 1;
            SDL_GetWindowSize(impl_->window, &w, &h);
            impl_->click = std::clamp(static_cast<double>(e.button.x) / std::max(1, w), 0.0, 1.0);
          }
          impl_->dragging = false;
        }
        break;
      case SDL_MOUSEMOTION:
        if (impl_->dragging && (e.motion.state & SDL_BUTTON_LMASK) &&
            (std::abs(e.motion.xrel) + std::abs(e.motion.yrel) > 0)) {
          impl_->dragged = true;
          const Eigen::Vector3d v = camera_.eye - camera_.target;
          const double r = v.norm();
          double yaw = std::atan2(v.y(), v.x()) - 0.01 * e.motion.xrel;
          double pitch = std::clamp(
              std::asin(std::clamp(v.z() / r, -1.0, 1.0)) + 0.01 * e.motion.yrel, -1.5, 1.5);
          camera_.eye = camera_.target + r * Eigen::Vector3d(std::cos(pitch) * std::cos(yaw),
                                                             std::cos(pitch) * std::sin(yaw),
                                                             std::sin(pitch));
          camera_.up = Eigen::Vector3d::UnitZ();
        }
        break;
      case SDL_MOUSEWHEEL: {
        const double factor = std::pow(0.9, e.wheel.y);
        camera_.eye = camera_.target + factor * (camera_.eye - camera_.target);
        camera_.far_plane *= std::max(1.0, factor);
        break;
      }
      default:
        break;
    }
  }
  return events;
}

std::uint32_t window_clock_ms() {
  return SDL_GetTicks();
}

bool LiveWindow::key_held(int scancode) const {
  int count = 0;
  const Uint8* state = SDL_GetKeyboardState(&count);
  return scancode > 0 && scancode < count && state[scancode] != 0;
}

double LiveWindow::take_click() {
  const double c = impl_->click;
  impl_->click = -1;
  return c;
}

void LiveWindow::show(const cv::Mat& frame) {
  if (impl_->texture == nullptr || impl_->texture_size != frame.size()) {
    if (impl_->texture) SDL_DestroyTexture(impl_->texture);
    impl_->texture = SDL_CreateTexture(impl_->renderer, SDL_PIXELFORMAT_BGR24,
                                       SDL_TEXTUREACCESS_STREAMING, frame.cols, frame.rows);
    impl_->texture_size = frame.size();
    if (impl_->texture == nullptr) {
      throw std::runtime_error(std::string("live window: cannot create a texture (SDL: ") +
                               SDL_GetError() + ")");
    }
  }
  const cv::Mat continuous = frame.isContinuous() ? frame : frame.clone();
  SDL_UpdateTexture(impl_->texture, nullptr, continuous.data, static_cast<int>(continuous.step));
  SDL_RenderClear(impl_->renderer);
  SDL_RenderCopy(impl_->renderer, impl_->texture, nullptr, nullptr);
  SDL_RenderPresent(impl_->renderer);
}

namespace {

// Where the replay viewer is and what it does.
struct ReplayCursor {
  double position = 0;  // frame, fractional while playing
  double speed = 1;     // x real time
  bool playing = true, quit = false;
};

// One key of the replay viewer (the keys its status line lists).
void handle_replay_key(int code, int last_frame, ReplayCursor& c, LiveWindow& window) {
  switch (code) {
    case SDLK_ESCAPE:
    case SDLK_q:
      c.quit = true;
      break;
    case SDLK_SPACE:
      c.playing = !c.playing;
      if (c.playing && c.position >= last_frame) c.position = 0;
      break;
    case SDLK_PERIOD:
    case SDLK_RIGHT:
      c.playing = false;
      c.position = std::min<double>(last_frame, std::floor(c.position) + 1);
      break;
    case SDLK_COMMA:
    case SDLK_LEFT:
      c.playing = false;
      c.position = std::max(0.0, std::ceil(c.position) - 1);
      break;
    case SDLK_PAGEDOWN:
      c.position = std::min<double>(last_frame, c.position + 30);
      break;
    case SDLK_PAGEUP:
      c.position = std::max(0.0, c.position - 30);
      break;
    case SDLK_HOME:
      c.position = 0;
      break;
    case SDLK_END:
      c.position = last_frame;
      break;
    case SDLK_EQUALS:
    case SDLK_PLUS:
    case SDLK_KP_PLUS:
      c.speed = std::min(16.0, c.speed * 2);
      break;
    case SDLK_MINUS:
    case SDLK_KP_MINUS:
      c.speed = std::max(1.0 / 16, c.speed / 2);
      break;
    case SDLK_r:
      window.reset_camera();
      break;
    default:
      break;
  }
}

}  // namespace

int view_replay(const engine::Scene& scene, const Demonstration& demo,
                const ReplayViewOptions& options) {
  const engine::DemonstrationTask task = task_of(scene, demo);
  LiveWindow window("sensei replay " + demo.file, options.size, camera_of(scene, options.camera),
                    "--view");
  const auto simulation = task_simulation(scene, task);
  engine::SoftBodySimulation& sim = *simulation;
  TaskFrameRenderer renderer(scene, task, sim, options.size);
  const double dt = demo.time_step;
  const int every = steps_per_frame(dt);
  const int total_steps = static_cast<int>(demo.steps.size());
  const int last_frame = (total_steps + every - 1) / every;
  std::vector<SimSnapshot> frames = {SimSnapshot::of(sim)};
  int diverged_at = -1;
  // Frame k shows the state after min(k * every, total) steps; computed on demand, then kept.
  auto ensure = [&](int k) {
    while (static_cast<int>(frames.size()) <= k) {
      const int until = std::min(static_cast<int>(frames.size()) * every, total_steps);
      for (int j = sim.steps(); j < until; ++j) {
        sim.step(apply_command(sim.probe_pose(), demo.steps[j].command, dt, scene.probe_kind()));
        if (diverged_at < 0 && !same_pose_bits(sim.probe_pose(), demo.steps[j].pose))
          diverged_at = j;
      }
      frames.push_back(SimSnapshot::of(sim));
    }
  };
  ReplayCursor cursor;
  double& position = cursor.position;
  double& speed = cursor.speed;
  bool& playing = cursor.playing;
  bool& quit = cursor.quit;
  int shown = -1;
  engine::Camera shown_camera;
  std::string shown_status;
  auto last = Clock::now();
  while (!quit) {
    for (const WindowEvent& e : window.pump()) {
      if (e.kind == WindowEvent::kQuit) quit = true;
      if (e.kind != WindowEvent::kKey) continue;
      handle_replay_key(e.code, last_frame, cursor, window);
    }
    const double click = window.take_click();
    if (click >= 0) position = std::round(click * last_frame);
    const double elapsed = seconds_since(last);
    last = Clock::now();
    if (playing) {
      position += elapsed * 30 * speed;
      if (position >= last_frame) position = last_frame, playing = false;
    }
    const int k = static_cast<int>(position);
    ensure(k);
    const SimSnapshot& state = frames[k];
    const std::string status = std::string(playing ? "playing" : "PAUSED") + format(" %gx", speed);
    const bool camera_moved = !(shown_camera.eye == window.camera().eye);
    if (k != shown || status != shown_status || camera_moved) {
      std::vector<std::string> lines = {
          "replay " + demo.file + "  (task " + task.name + ", " + demo.device + ")",
          format("t = %.2f / %.2f s", state.time, total_steps * dt) + "  step " +
              std::to_string(state.step) + " / " + std::to_string(total_steps) + "  " + status,
          format("tip to target %.1f mm", 1000 * renderer.distance_to_target(state.probe)) +
              (diverged_at >= 0
                   ? "  DIVERGES from the recording at step " + std::to_string(diverged_at)
                   : "  poses match the recording so far"),
          "Space pause  , . frame  PgUp PgDn 1 s  Home End  click: scrub  = - speed  R view  "
          "Esc quit"};
      cv::Mat frame =
          renderer.render(state, window.camera(), lines, FrameLayout::kOverviewWithActionInset);
      const int x = static_cast<int>(frame.cols * (last_frame ? position / last_frame : 1.0));
      cv::rectangle(frame, cv::Rect(0, frame.rows - 6, frame.cols, 6), cv::Scalar(90, 90, 90),
                    cv::FILLED);
      cv::rectangle(frame, cv::Rect(0, frame.rows - 6, std::max(1, x), 6), cv::Scalar(40, 160, 240),
                    cv::FILLED);
      window.show(frame);
      shown = k;
      shown_status = status;
      shown_camera = window.camera();
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  return frames[std::max(shown, 0)].step;
}

ReplayResult replay_to_video(const engine::Scene& scene, const Demonstration& demo,
                             const std::string& video, const ReplayViewOptions& options,
                             int* frames) {
  const engine::DemonstrationTask task = task_of(scene, demo);
  const engine::Camera camera = camera_of(scene, options.camera);
  const int every = steps_per_frame(demo.time_step);
  const int total = static_cast<int>(demo.steps.size());
  std::unique_ptr<TaskFrameRenderer> renderer;
  std::unique_ptr<engine::VideoRecorder> recorder;
  const ReplayResult result =
      replay_demonstration(scene, demo, [&](const engine::SoftBodySimulation& sim) {
        if ((sim.steps() - 1) % every != 0 && sim.steps() != total) return;
        if (!renderer) {
          renderer = std::make_unique<TaskFrameRenderer>(scene, task, sim, options.size);
          recorder = std::make_unique<engine::VideoRecorder>(video, 1.0 / (every * demo.time_step),
                                                             options.size);
          print_video_note(*recorder);
        }
        const SimSnapshot state = SimSnapshot::of(sim);
        recorder->write(renderer->render(
            state, camera,
            {"replay " + demo.file + "  (task " + task.name + ")",
             format("t = %.2f s  step %.0f", state.time, state.step),
             format("tip to target %.1f mm", 1000 * renderer->distance_to_target(state.probe))},
            // The action view unless a camera was asked for; then that camera, with the inset.
            options.camera.empty() ? FrameLayout::kActionWithOverviewInset
                                   : FrameLayout::kOverviewWithActionInset));
      });
  *frames = recorder ? recorder->finish() : 0;
  return result;
}

}  // namespace sensei::app::live
