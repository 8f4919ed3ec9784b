// SIGKILL at random points of a scripted recording, repeated: every step whose command was read
// more than 100 ms before the kill survives, `repair_demonstration` turns the rest into a valid
// demonstration, and that replays bit for bit.
//
// The recorder runs in a forked child with a device that logs, in shared memory, when it handed
// out each step's command; the parent kills the child and compares against that log. All kills
// happen before the parent touches TBB (fork and a live thread pool do not mix).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "sensei/app/capture/input_device.hpp"
#include "sensei/app/capture/recording.hpp"
#include "sensei/engine/scene_loader.hpp"
#include "sensei/engine/task.hpp"

namespace sensei::app::capture {
namespace {

constexpr int kMaxSteps = 1 << 15;

// What the child tells the parent: when it polled each step (CLOCK_MONOTONIC ns).
struct PollLog {
  std::atomic<int> polls{0};
  std::int64_t time_ns[kMaxSteps];
};

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

class LoggingDevice : public InputDevice {
 public:
  LoggingDevice(const std::string& script, PollLog* log) : script_(script), log_(log) {}
  std::string name() const override { return script_.name(); }
  InputCommand poll(double time, double dt) override {
    const int k = log_->polls.load(std::memory_order_relaxed);
    if (k < kMaxSteps) log_->time_ns[k] = now_ns();
    log_->polls.store(k + 1, std::memory_order_release);
    return script_.poll(time, dt);
  }

 private:
  ScriptDevice script_;
  PollLog* log_;
};

std::string asset(const std::string& relative) {
  return std::string(SENSEI_ASSETS_DIR) + "/" + relative;
}

struct Kill {
  std::string file;
  int polls = 0;             // steps the child had started when killed
  std::int64_t kill_ns = 0;  // when the parent sent SIGKILL
  std::vector<std::int64_t> poll_ns;
};

TEST(KillTest, SigkillLosesAtMostTheLast100msAndRepairRecoversTheRest) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("sensei-kill-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string scene_file = asset("scenes/cube6.json");
  const std::string task_file = asset("tasks/cube6-L1-M1.json");
  const std::string script = asset("inputs/cube6-L1-M1.json");

  void* memory =
      ::mmap(nullptr, sizeof(PollLog), PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  ASSERT_NE(memory, MAP_FAILED);
  auto* log = new (memory) PollLog;

  std::mt19937 random(20261213);  // the kill points are seeded, like everything else
  std::uniform_int_distribution<int> delay_ms(0, 600);  // the loop and the end features
  constexpr int kTrials = 12;
  std::vector<Kill> kills;
  for (int trial = 0; trial < kTrials; ++trial) {
    Kill kill;
    kill.file = (dir / ("trial" + std::to_string(trial) + ".demo")).string();
    log->polls.store(0);
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      try {
        const engine::Scene scene = engine::load_scene(scene_file);
        const engine::DemonstrationTask task = engine::read_task(task_file, scene);
        LoggingDevice device(script, log);
        record_demonstration(scene, task, device, kill.file, /*force=*/true);
      } catch (...) {
        ::_exit(2);
      }
      ::_exit(0);
    }
    // Wait for the recording loop to start, then kill it at a random moment.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (log->polls.load(std::memory_order_acquire) == 0 &&
           std::chrono::steady_clock::now() < deadline) {
      ::usleep(200);
    }
    ::usleep(1000 * delay_ms(random));
    kill.kill_ns = now_ns();
    ::kill(child, SIGKILL);
    int status = 0;
    ::waitpid(child, &status, 0);
    kill.polls = log->polls.load(std::memory_order_acquire);
    kill.poll_ns.assign(log->time_ns, log->time_ns + std::min(kill.polls, kMaxSteps));
    ASSERT_GT(kill.polls, 0) << "trial " << trial << ": the recorder never started";
    kills.push_back(kill);
  }
  ::munmap(memory, sizeof(PollLog));

  const engine::Scene scene = engine::load_scene(scene_file);
  int interrupted = 0;
  double worst_ms = 0;
  for (std::size_t trial = 0; trial < kills.size(); ++trial) {
    const Kill& kill = kills[trial];
    SCOPED_TRACE("trial " + std::to_string(trial) + ", " + std::to_string(kill.polls) +
                 " steps started");
    const RepairResult repaired = repair_demonstration(scene, kill.file, kill.file);
    const int kept = repaired.recovered_steps;
    ASSERT_LE(kept, kill.polls);
    if (repaired.was_complete) continue;  // the recording had finished before the kill
    ++interrupted;
    // The first lost step was started less than 100 ms before the kill.
    if (kept < kill.polls) {
      const double lost_ms = (kill.kill_ns - kill.poll_ns[kept]) * 1e-6;
      EXPECT_LE(lost_ms, 100.0) << "kept " << kept << " steps";
      worst_ms = std::max(worst_ms, lost_ms);
    }
    // The repaired file is a valid, complete demonstration that replays bit for bit.
    const Demonstration demo = read_demonstration(kill.file);
    EXPECT_TRUE(demo.complete);
    EXPECT_EQ(demo.status, capture::TakeStatus::kInterrupted);
    EXPECT_EQ(static_cast<int>(demo.steps.size()), kept);
    const ReplayResult replay = replay_demonstration(scene, demo);
    EXPECT_EQ(replay.first_divergence, -1);
    EXPECT_TRUE(replay.features_match);
  }
  std::printf("%d of %d kills landed mid-recording; the worst lost the last %.1f ms\n", interrupted,
              kTrials, worst_ms);
  EXPECT_GE(interrupted, kTrials / 2) << "too few kills landed mid-recording to mean anything";
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace sensei::app::capture
