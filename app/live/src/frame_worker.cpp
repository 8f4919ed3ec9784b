#include "frame_worker.hpp"

#include <future>

namespace sensei::app::live::detail {

FrameWorker::FrameWorker(const engine::Scene& scene, const engine::DemonstrationTask& task,
                         const engine::SoftBodySimulation& sim, cv::Size size) {
  std::promise<void> ready;
  std::future<void> built = ready.get_future();
  thread_ = std::thread([&, this] {
    try {
      renderer_ = std::make_unique<TaskFrameRenderer>(scene, task, sim, size);
      ready.set_value();
    } catch (...) {
      ready.set_exception(std::current_exception());
      return;
    }
    loop();
  });
  try {
    built.get();  // the rest meshes are copied before the simulation steps on
  } catch (...) {
    thread_.join();
    throw;
  }
}

FrameWorker::~FrameWorker() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  thread_.join();
}

bool FrameWorker::idle() {
  std::lock_guard<std::mutex> lock(mutex_);
  return !job_ && !busy_;
}

void FrameWorker::submit(FrameJob job) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    job_ = std::move(job);
  }
  wake_.notify_all();
}

std::optional<RenderedFrame> FrameWorker::take() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (error_) std::rethrow_exception(error_);
  std::optional<RenderedFrame> out = std::move(done_);
  done_.reset();
  return out;
}

void FrameWorker::loop() {
  for (;;) {
    FrameJob job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return stop_ || job_.has_value(); });
      if (stop_) return;
      job = std::move(*job_);
      job_.reset();
      busy_ = true;
    }
    RenderedFrame out;
    std::exception_ptr error;
    try {
      out.image = renderer_->render(job.state, job.camera, job.lines, job.bars,
                                    FrameLayout::kOverviewWithActionInset);
      out.step = job.state.step;
    } catch (...) {
      error = std::current_exception();
    }
    std::lock_guard<std::mutex> lock(mutex_);
    if (error) {
      error_ = error;
    } else {
      done_ = std::move(out);
    }
    busy_ = false;
  }
}

}  // namespace sensei::app::live::detail
