// The live take: pacing at real time, frames rendered on a worker thread while the simulation
// steps, the HUD (features being recorded, time left, target, blocked motion), latency and frame
// statistics, and the end-of-take summary that asks to keep or redo.
#include <SDL.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <iostream>
#include <optional>
#include <thread>

#include "frame_worker.hpp"
#include "live_sources.hpp"
#include "sensei/app/capture/recording.hpp"
#include "sensei/app/wall_clock.hpp"
#include "sensei/engine/deformation_cost.hpp"
#include "sensei/engine/scene_view.hpp"
#include "sensei/engine/soft_body_simulation.hpp"
#include "sensei/engine/task.hpp"
#include "sensei/engine/voxel_model.hpp"
#include "sensei/planning/puncture_checker.hpp"

namespace sensei::app::live {

std::string LiveStats::line() const {
  char text[160];
  std::snprintf(text, sizeof text,
                "live: %.1f frames/s, simulation %.2f x real time, worst latency %.0f ms",
                frames_per_second(), real_time_factor(), 1000 * worst_latency);
  return text;
}

namespace detail {
namespace {

using capture::InputCommand;
using capture::TakeVerdict;

std::string format(const char* pattern, double a, double b = 0, double c = 0) {
  char text[200];
  std::snprintf(text, sizeof text, pattern, a, b, c);
  return text;
}

class Live : public LiveDevice {
 public:
  Live(std::string spec, std::unique_ptr<Source> source, const engine::Scene& scene,
       const engine::DemonstrationTask& task, const LiveOptions& options)
      : spec_(std::move(spec)),
        source_(std::move(source)),
        scene_(scene),
        task_(task),
        options_(options),
        window_("sensei record " + task.name + " (" + spec_ + ")", options.size,
                options.camera.empty() ? engine::task_camera(scene, task.start, task.target)
                                       : engine::make_camera(scene, options.camera, "--camera"),
                "--input " + spec_),
        voxel_model_(scene),
        voxel_cost_(voxel_model_, engine::DeformationCost::Culling::kNone),
        path_features_(voxel_cost_),
        sim_features_(scene.objects.size()),
        topology_(voxel_cost_) {
    for (const auto& [event, key] : options.config.event_keys)
      if (!key.empty()) event_keys_.push_back({SDL_GetScancodeFromName(key.c_str()), event});
    help_ = key_help(options.config);
  }

  std::string name() const override { return spec_; }
  bool redo_requested() const override { return redo_; }
  bool quit_requested() const override { return quit_; }
  LiveStats stats() const override { return stats_; }
  const std::vector<double>& shown_voxel_features() const override { return shown_voxel_; }
  const std::vector<double>& shown_sim_features() const override { return shown_sim_; }

  void on_start(const engine::SoftBodySimulation& sim, double max_seconds) override {
    sim_ = &sim;
    max_seconds_ = max_seconds;
    if (!worker_) worker_ = std::make_unique<FrameWorker>(scene_, task_, sim, options_.size);
    path_features_.start(sim.probe_pose());
    topology_record_ = topology_.reset(sim.probe_pose());
    topology_event_.clear();
    last_pose_ = sim.probe_pose();
    sim_features_ = engine::SimulatedFeatureTracker(scene_.objects.size());
    shown_voxel_ = path_features_.features();
    shown_sim_ = sim_features_.features();
    waiting_ = true;
    paused_ = redo_ = false;
    stats_ = LiveStats{};
    behind_ = false;
    last_step_at_ = Clock::now();
    pending_inputs_.clear();
    awaiting_.clear();
    blocked_steps_ = refused_steps_ = 0;
    refused_object_.clear();
    pass_through_.clear();
    last_submit_ = {};
  }

  InputCommand poll(double time, double /*dt*/) override {
    InputCommand c;
    for (;;) {
      handle_events(c, time);
      present_ready();
      if (c.finish || c.discard || c.pause) break;
      if (paused_ || waiting_) {
        request_frame(1.0 / 15);
        std::this_thread::sleep_for(std::chrono::milliseconds(3));
        continue;
      }
      const double due = (time - anchor_sim_) / speed_, elapsed = seconds_since(anchor_wall_);
      if (elapsed < due) {
        request_frame(1.0 / 60);
        std::this_thread::sleep_for(std::chrono::duration<double>(std::min(due - elapsed, 0.003)));
        continue;
      }
      // Behind real time: frames wait (5 a second) so that the simulation catches up.
      behind_ = elapsed > due + 0.05;
      if (elapsed > due + 0.25) reanchor(time);  // fell behind: go on at real time, no rush
      break;
    }
    if (c.pause && !paused_) reanchor(time);  // resumed
    if (c.speed_up || c.speed_down) reanchor(time);
    if (c.discard) end_take();
    const Deflection d = source_->deflection();
    const InputCommand motion =
        command_from_deflection(scene_, sim_->probe_pose(), d, options_.config.linear_gain,
                                options_.config.angular_gain, options_.config.frame);
    c.velocity = motion.velocity;
    c.angular = motion.angular;
    // The inputs seen so far take effect in this step: a frame of the state after it shows them.
    for (const std::uint32_t t : pending_inputs_) awaiting_.push_back({sim_->steps() + 1, t});
    pending_inputs_.clear();
    step_began_ = Clock::now();
    return c;
  }

  std::string after_step(const engine::SoftBodySimulation& sim,
                         const engine::StepReport& report) override {
    path_features_.add(sim.probe_pose());
    sim_features_.update(sim);
    shown_voxel_ = path_features_.features();
    shown_sim_ = sim_features_.features();
    const std::string event = check_topology(sim);
    last_step_at_ = Clock::now();
    stats_.step_seconds += std::chrono::duration<double>(last_step_at_ - step_began_).count();
    if (report.blocked && !report.refused) {  // a collision plane (a refusal is counted below)
      ++blocked_steps_;
      blocked_at_ = Clock::now();
    }
    // The material did not make way: the simulation held the probe (said while it lasts, and
    // counted for the summary).
    if (report.refused) {
      ++refused_steps_;
      refused_at_ = Clock::now();
      if (report.refused_object >= 0)
        refused_object_ = object_label(static_cast<std::size_t>(report.refused_object));
    }
    // The probe's axis inside material (a take that started there): said and kept on the HUD.
    if (report.pass_through && pass_through_.empty()) {
      pass_through_ = format("the probe's axis went %.0f mm into ", 1000 * report.axis_depth) +
                      object_label(static_cast<std::size_t>(report.axis_object)) + " at step " +
                      std::to_string(report.step) + " (recorded as a warning)";
    }
    request_frame(1.0 / 60);
    present_ready();
    return event;
  }

  TakeVerdict review(const capture::Demonstration& take) override {
    end_take();
    const bool reached = take.reached;
    const double distance = engine::distance_to_target(scene_, task_, sim_->probe_pose());
    std::vector<std::string> lines = options_.banner;
    lines.push_back(std::string("take ended: target ") + (reached ? "REACHED" : "NOT REACHED") +
                    format(" (tip %.0f mm from it), %.1f s", 1000 * distance,
                           static_cast<double>(take.steps.size()) * scene_.simulation.time_step));
    lines.push_back("recorded features (cm3): " + feature_summary(shown_voxel_) + "  (voxel)");
    lines.push_back("                          " + feature_summary(shown_sim_) + "  (sim)");
    if (!topology_event_.empty()) {
      lines.push_back("WARNING: " + topology_shown_ + " at step " + std::to_string(topology_step_) +
                      " (the planner's puncture and cut test)");
    }
    if (!pass_through_.empty()) lines.push_back("WARNING: " + pass_through_);
    if (refused_steps_ > 0)
      lines.push_back(format("the material did not make way in %.0f steps: the probe was held",
                             refused_steps_));
    if (blocked_steps_ > 0)
      lines.push_back(format("a funnel wall (collision plane) blocked the motion in %.0f steps",
                             blocked_steps_));
    lines.push_back(stats_.line());
    if (reached) {
      lines.push_back(key_of("finish") + " keep this take   " + key_of("discard") +
                      " record it again   " + key_of("quit") + " keep it and stop");
    } else {
      lines.push_back("short of the target: it is no answer unless you press " + key_of("confirm"));
      lines.push_back(key_of("confirm") + " use it as an answer   " + key_of("finish") +
                      " keep it as a recording only   " + key_of("discard") +
                      " record it again   " + key_of("quit") + " stop");
    }
    for (;;) {
      pump_events();
      while (!queued_events_.empty()) {
        const std::string event = queued_events_.front();
        queued_events_.pop_front();
        if (event == "finish") return TakeVerdict::kKeep;
        if (event == "confirm") return TakeVerdict::kKeepConfirmed;
        if (event == "discard") {
          redo_ = true;
          return TakeVerdict::kRedo;
        }
        if (event == "quit") {
          quit_ = true;
          return TakeVerdict::kQuit;
        }
      }
      if (worker_->idle() && seconds_since(last_submit_) > 0.1) submit_frame(lines);
      present_ready();
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }

 private:
  // The key of `event` in `config`, or `none` when it has none.
  static std::string event_key(const InputConfig& config, const char* event,
                               const std::string& none) {
    const auto it = config.event_keys.find(event);
    return it == config.event_keys.end() || it->second.empty() ? none : it->second;
  }

  static std::vector<std::string> key_help(const InputConfig& config) {
    const auto& k = config.keys;
    auto pair = [&](int i) { return k[i][0] + "/" + k[i][1]; };
    auto key = [&](const char* e) { return event_key(config, e, "-"); };
    const bool probe = config.frame == ControlFrame::kProbe;
    const std::string move =
        probe ? "keys (probe frame): " + pair(2) + " advance/retract  " + pair(0) + " " + pair(1) +
                    " slide"
              : "keys (world frame): " + pair(0) + " x  " + pair(1) + " y  " + pair(2) + " z";
    const std::string turn =
        probe ? pair(3) + " " + pair(4) + " pivot at the tip  " + pair(5) + " roll"
              : pair(3) + " " + pair(4) + " " + pair(5) + " turn";
    return {move, turn + "  " + key("finish") + " finish  " + key("discard") + " redo",
            key("pause") + " pause  " + key("speed_up") + key("speed_down") + " speed  " +
                key("reset_view") + " view  " + key("quit") + " quit  mouse: orbit, zoom"};
  }

  std::string key_of(const char* event) const {
    return event_key(options_.config, event, "(none)");
  }

  std::string object_label(std::size_t i) const {
    const auto& o = scene_.objects[i];
    const bool probed = o.name == task_.pair.first || o.name == task_.pair.second;
    return (options_.hide_names ? "object " + std::to_string(i + 1) : o.name) +
           (probed ? " *" : "");
  }

  std::string feature_summary(const std::vector<double>& f) const {
    std::string out;
    for (std::size_t i = 0; i < f.size(); ++i)
      out += (i ? "  " : "") + object_label(i) + format(" %.2f", 1e6 * f[i]);
    return out;
  }

  // The planner's puncture and cut test (seed Sec. 4.4) on the path so far, one step at a time;
  // the first failure is the event of its step, and the HUD keeps saying it.
  std::string check_topology(const engine::SoftBodySimulation& sim) {
    std::string event;
    if (topology_event_.empty()) {
      const planning::Extension e =
          topology_.extend(topology_record_, last_pose_, sim.probe_pose());
      if (e.valid()) {
        topology_record_ = e.record;
      } else {
        const bool rigid = e.failure == planning::TopologyFailure::kRigid;
        const std::string failure = planning::to_string(e.failure);
        // The recording names the object; the HUD labels it as the window does.
        const auto name = [&](bool label) {
          if (e.object < 0) return std::string("?");
          if (rigid) return "obstacle " + std::to_string(e.object + 1);
          const auto i = static_cast<std::size_t>(e.object);
          return label ? object_label(i) : scene_.objects[i].name;
        };
        event = failure + " " + name(false);
        topology_shown_ = failure + " " + name(true);
        topology_event_ = event;
        topology_step_ = sim.steps();
      }
    }
    last_pose_ = sim.probe_pose();
    return event;
  }

  void reanchor(double time) {
    anchor_wall_ = Clock::now();
    anchor_sim_ = time;
  }

  // Key and button events as device events; key presses and releases go to the source, and
  // are remembered (their time) for the latency figure.
  // Reads the window's events: key presses and releases go to the source and are remembered
  // (their time) for the latency figure; the device events they raise join the queue, which the
  // take and the summary read one at a time, so that keys pressed in quick succession (finish,
  // then keep) each reach their own consumer.
  void pump_events() {
    std::vector<std::string> raised;
    for (const WindowEvent& e : window_.pump()) {
      if (e.kind == WindowEvent::kQuit) raised.push_back("quit");
      if (e.kind == WindowEvent::kKey) {
        for (const auto& [scancode, event] : event_keys_)
          if (scancode == e.scancode) raised.push_back(event);
      }
      if (e.kind == WindowEvent::kKey || e.kind == WindowEvent::kKeyUp) {
        if (!paused_) pending_inputs_.push_back(e.timestamp_ms);
        input_seen_ = true;
      }
      source_->on_event(e, raised);
    }
    source_->poll_device(raised);
    queued_events_.insert(queued_events_.end(), raised.begin(), raised.end());
  }

  void handle_events(InputCommand& c, double time) {
    input_seen_ = false;
    pump_events();
    bool any = false;
    // Up to and including an event that ends the take; later ones wait for the summary.
    while (!queued_events_.empty() && !(c.finish || c.discard)) {
      const std::string event = queued_events_.front();
      queued_events_.pop_front();
      any = true;
      if (event == "finish") c.finish = true;
      if (event == "discard") c.discard = redo_ = true;
      if (event == "quit") c.discard = quit_ = true, redo_ = false;
      if (event == "pause") c.pause = true, toggle_pause();
      if (event == "speed_up") c.speed_up = true, speed_ = std::min(8.0, speed_ * 2);
      if (event == "speed_down") c.speed_down = true, speed_ = std::max(0.125, speed_ / 2);
      if (event == "reset_view") c.reset_view = true, window_.reset_camera();
    }
    if (waiting_ &&
        (input_seen_ || any || any_deflection())) {  // the clock starts at the first input
      waiting_ = false;
      reanchor(time);
      take_began_ = Clock::now();
      clock_start_sim_ = time;
    }
    if (any) last_submit_ = {};  // show the new state soon
  }

  bool any_deflection() {
    if (source_->motion_from_events()) return false;  // its keys arrived as events
    const Deflection d = source_->deflection();
    return std::any_of(d.begin(), d.end(), [](double v) { return v != 0.0; });
  }

  void toggle_pause() {
    paused_ = !paused_;
    if (paused_) {
      pause_began_ = Clock::now();
      pending_inputs_.clear();
    } else if (!waiting_) {
      paused_seconds_ += seconds_since(pause_began_);
    }
  }

  void end_take() {
    if (waiting_) {
      stats_.wall_seconds = stats_.simulated_seconds = 0.0;
    } else {
      // From the first input to the last step (not the recorder's work after it).
      stats_.wall_seconds =
          std::max(0.0, std::chrono::duration<double>(last_step_at_ - take_began_).count() -
                            paused_seconds_);
      stats_.simulated_seconds = sim_->time() - clock_start_sim_;
    }
    paused_seconds_ = 0.0;
    std::cerr << stats_.line() << "\n";
  }

  std::vector<std::string> hud_lines() const {
    std::vector<std::string> lines = options_.banner;
    lines.push_back("task " + task_.name + "  (" + source_->describe() + ")");
    const double limit = max_seconds_;
    if (waiting_) {
      lines.push_back(format("READY: the clock starts at your first key (limit %.0f s)", limit));
    } else {
      const double t = sim_->time() - clock_start_sim_;
      lines.push_back(format("t = %.1f s of %.0f s, %.1f s left", t, limit,
                             std::max(0.0, limit - sim_->time())) +
                      format("  speed %gx", speed_) + (paused_ ? "  PAUSED" : ""));
    }
    lines.push_back(format("tip to target %.1f mm (reach within %.1f mm)",
                           1000 * engine::distance_to_target(scene_, task_, sim_->probe_pose()),
                           1000 * task_.tolerance));
    if (seconds_since(refused_at_) < 0.6) {
      lines.push_back("REFUSED: " + (refused_object_.empty() ? "the material" : refused_object_) +
                      " cannot make way for this motion: the probe is held");
    } else if (seconds_since(blocked_at_) < 0.6) {
      lines.push_back("BLOCKED: a funnel wall (collision plane) stops this motion");
    }
    if (!topology_event_.empty()) {
      lines.push_back("WARNING: " + topology_shown_ + " at step " + std::to_string(topology_step_) +
                      ": the planner would refuse this path (retract, or redo the take)");
    }
    if (!pass_through_.empty()) lines.push_back("WARNING: " + pass_through_);
    lines.insert(lines.end(), help_.begin(), help_.end());
    return lines;
  }

  std::vector<engine::HudBar> bars() const {
    const bool sim = options_.features == "sim";
    const std::vector<double>& main = sim ? shown_sim_ : shown_voxel_;
    const std::vector<double>& other = sim ? shown_voxel_ : shown_sim_;
    double full = 1e-9;
    for (const double v : main) full = std::max(full, v);
    std::vector<engine::HudBar> out;
    for (std::size_t i = 0; i < main.size(); ++i) {
      const std::string label = object_label(i) + format("  %.2f cm3", 1e6 * main[i]) +
                                format(sim ? " (voxel %.2f)" : " (sim %.2f)", 1e6 * other[i]);
      out.push_back({label, main[i], full, scene_.objects[i].color});
    }
    return out;
  }

  void submit_frame(const std::vector<std::string>& lines) {
    worker_->submit({SimSnapshot::of(*sim_), window_.camera(), lines, bars()});
    last_submit_ = Clock::now();
  }

  // A new frame when the worker is free and the last one is `interval` s old.
  void request_frame(double interval) {
    if (behind_) interval = std::max(interval, 0.2);
    if (!worker_ || !worker_->idle() || seconds_since(last_submit_) < interval) return;
    submit_frame(hud_lines());
  }

  void present_ready() {
    if (!worker_) return;
    std::optional<RenderedFrame> frame = worker_->take();
    if (!frame) return;
    window_.show(frame->image);
    if (waiting_ || paused_) return;
    ++stats_.frames;
    const std::uint32_t now = window_clock_ms();
    for (auto it = awaiting_.begin(); it != awaiting_.end();) {
      if (it->first <= frame->step) {
        stats_.worst_latency = std::max(stats_.worst_latency, 1e-3 * (now - it->second));
        ++stats_.latency_samples;
        it = awaiting_.erase(it);
      } else {
        ++it;
      }
    }
  }

  std::string spec_;
  std::unique_ptr<Source> source_;
  const engine::Scene& scene_;
  const engine::DemonstrationTask& task_;
  LiveOptions options_;
  LiveWindow window_;
  engine::VoxelModel voxel_model_;
  engine::DeformationCost voxel_cost_;
  engine::PathFeatureTracker path_features_;
  engine::SimulatedFeatureTracker sim_features_;
  planning::PunctureChecker topology_;
  int topology_record_ = 0, topology_step_ = 0;
  std::string topology_event_, topology_shown_;  // as recorded, as the HUD labels it
  std::string pass_through_;    // the take's first pass-through, as the HUD says it; "" for none
  std::string refused_object_;  // the object of the latest refused motion, as the HUD labels it
  int refused_steps_ = 0;
  Clock::time_point refused_at_{};
  engine::Pose last_pose_;
  std::vector<double> shown_voxel_, shown_sim_;
  std::unique_ptr<FrameWorker> worker_;
  const engine::SoftBodySimulation* sim_ = nullptr;
  std::vector<std::pair<int, std::string>> event_keys_;
  std::vector<std::string> help_;
  LiveStats stats_;
  std::deque<std::string> queued_events_;                // raised, not yet read
  std::vector<std::uint32_t> pending_inputs_;            // input times not yet stepped
  std::vector<std::pair<int, std::uint32_t>> awaiting_;  // (step that shows it, input time)
  Clock::time_point anchor_wall_ = Clock::now(), last_submit_{}, step_began_{}, take_began_{},
                    pause_began_{}, blocked_at_{}, last_step_at_{};
  double anchor_sim_ = 0.0, speed_ = 1.0, clock_start_sim_ = 0.0, paused_seconds_ = 0.0;
  double max_seconds_ = 120.0;
  int blocked_steps_ = 0;
  bool paused_ = false, redo_ = false, quit_ = false, waiting_ = true, input_seen_ = false;
  bool behind_ = false;
};

}  // namespace

std::unique_ptr<LiveDevice> make_live_device(std::string spec, std::unique_ptr<Source> source,
                                             const engine::Scene& scene,
                                             const engine::DemonstrationTask& task,
                                             const LiveOptions& options) {
  return std::make_unique<Live>(std::move(spec), std::move(source), scene, task, options);
}

}  // namespace detail
}  // namespace sensei::app::live
