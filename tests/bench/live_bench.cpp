// The live window's loop during a seam push on cube6, at the default window size: one frame of
// the live layout (the overview with the action inset and the HUD), and the whole loop (SDL's
// offscreen video driver, keyboard events pushed into SDL's queue as a person's keys arrive:
// Up held to advance the probe along its shaft through the L1/M1 seam, then Return twice to
// finish and keep). Reports frames per second, simulated seconds per wall second, the worst
// delay from a key event to the first frame showing its step, and the simulation's headroom
// (simulated seconds per second of stepping).
// Run through `./run.sh bench` (pinned to one core) or directly on both cores, as the live window
// runs.
#include <SDL.h>

#include <benchmark/benchmark.h>
#include "../app/live/sdl_key_events.hpp"

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <thread>

#include <unistd.h>

#include "sensei/app/capture/recording.hpp"
#include "sensei/app/live/live_devices.hpp"
#include "sensei/app/live/live_view.hpp"
#include "sensei/engine/scene_loader.hpp"
#include "sensei/engine/soft_body_simulation.hpp"

namespace {

using namespace sensei;

engine::Scene cube6() {
  return engine::load_scene(std::string(SENSEI_ASSETS_DIR) + "/scenes/cube6.json");
}

// The bundled seam push as a task: the probe's centre starts 0.2 m outside the L1/M1 seam, its
// axis along (-1, -1, 0), the target 0.45 m further on (inside the cube), no funnel.
engine::DemonstrationTask seam_task(const engine::Scene& scene) {
  engine::DemonstrationTask task;
  task.name = "cube6-seam-push";
  task.scene = scene.name;
  task.pair = {"L1", "M1"};
  const Eigen::Vector3d axis = Eigen::Vector3d(-1, -1, 0).normalized();
  task.start = engine::pose_from_axis(Eigen::Vector3d(0.965632, 0.958632, 0.0), axis);
  task.target = engine::probe_tip(scene, task.start) + 0.45 * axis;
  task.tolerance = 0.02;
  return task;
}

using sensei::testing::push_key;

void BM_LiveFrame_SeamPush_960x720(benchmark::State& state) {
  const engine::Scene scene = cube6();
  const engine::DemonstrationTask task = seam_task(scene);
  const auto sim = app::capture::task_simulation(scene, task);
  const Eigen::Vector3d axis = task.start.rotation * Eigen::Vector3d::UnitZ();
  for (int k = 0; k < 300; ++k) {  // 5 s at 0.05 m/s: the tip 0.25 m in, deforming L1 and M1
    engine::Pose next = sim->probe_pose();
    next.position += 0.05 * scene.simulation.time_step * axis;
    sim->step(next);
  }
  app::live::TaskFrameRenderer renderer(scene, task, *sim, {960, 720});
  const engine::Camera camera = engine::make_camera(scene, "iso");
  const std::vector<std::string> lines(6, "a HUD line of about the length the live window shows");
  for (auto _ : state) {
    const app::live::SimSnapshot snapshot = app::live::SimSnapshot::of(*sim);
    cv::Mat frame =
        renderer.render(snapshot, camera, lines, app::live::FrameLayout::kOverviewWithActionInset);
    benchmark::DoNotOptimize(frame.data);
  }
  state.counters["frames_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_LiveLoop_SeamPush_960x720(benchmark::State& state) {
  ::setenv("SDL_VIDEODRIVER", "offscreen", 1);
  const engine::Scene scene = cube6();
  const engine::DemonstrationTask task = seam_task(scene);
  const std::string out = (std::filesystem::temp_directory_path() /
                           ("live_bench_" + std::to_string(::getpid()) + ".demo"))
                              .string();
  app::live::LiveStats stats;
  for (auto _ : state) {
    auto device = app::live::open_live_device("keyboard", scene, task, {});
    std::thread person([] {
      std::this_thread::sleep_for(std::chrono::milliseconds(500));
      push_key(SDL_SCANCODE_UP, true);  // advance along the shaft until the target stops it
      std::this_thread::sleep_for(std::chrono::milliseconds(9500));
      push_key(SDL_SCANCODE_UP, false);
      for (int i = 0; i < 2; ++i) {  // finish, then keep at the summary
        std::this_thread::sleep_for(std::chrono::milliseconds(300));
        push_key(SDL_SCANCODE_RETURN, true);
        push_key(SDL_SCANCODE_RETURN, false);
      }
    });
    app::capture::record_demonstration(scene, task, *device, out, true);
    person.join();
    stats = device->stats();
  }
  std::filesystem::remove(out);
  state.counters["frames_per_s"] = stats.frames_per_second();
  state.counters["real_time_x"] = stats.real_time_factor();
  state.counters["worst_latency_ms"] = 1000 * stats.worst_latency;
  state.counters["sim_headroom_x"] =
      stats.step_seconds > 0 ? stats.simulated_seconds / stats.step_seconds : 0.0;
  state.counters["simulated_s"] = stats.simulated_seconds;
}

BENCHMARK(BM_LiveFrame_SeamPush_960x720)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_LiveLoop_SeamPush_960x720)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
