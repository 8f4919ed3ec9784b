#pragma once
// Private to the live library: renders the live window's frames on a thread of its own.

#include <condition_variable>
#include <exception>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "sensei/app/live/live_view.hpp"

namespace sensei::app::live::detail {

// What one frame shows: a copy of the state, the camera, the HUD's lines and bars.
struct FrameJob {
  SimSnapshot state;
  engine::Camera camera;
  std::vector<std::string> lines;
  std::vector<engine::HudBar> bars;
};

struct RenderedFrame {
  cv::Mat image;  // 8-bit BGR, the live layout (overview with the action inset)
  int step = 0;   // the simulation step it shows
};

// Renders frames on a thread of its own (its own OSMesa context), one at a time: the simulation
// hands it a job when it is idle and goes on stepping; the window shows what comes back.
class FrameWorker {
 public:
  // Copies the rest meshes of `sim` before returning (the caller may step it afterwards).
  // Throws RenderError when OSMesa is missing.
  FrameWorker(const engine::Scene& scene, const engine::DemonstrationTask& task,
              const engine::SoftBodySimulation& sim, cv::Size size);
  ~FrameWorker();
  FrameWorker(const FrameWorker&) = delete;
  FrameWorker& operator=(const FrameWorker&) = delete;

  // True when no job is queued or being rendered.
  bool idle();
  // Queues `job` (replacing one not yet started).
  void submit(FrameJob job);
  // A finished frame, once; rethrows a rendering error.
  std::optional<RenderedFrame> take();

 private:
  void loop();

  std::unique_ptr<TaskFrameRenderer> renderer_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::optional<FrameJob> job_;
  std::optional<RenderedFrame> done_;
  std::exception_ptr error_;
  bool busy_ = false, stop_ = false;
  std::thread thread_;
};

}  // namespace sensei::app::live::detail
