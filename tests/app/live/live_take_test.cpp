// Takes a person makes in the live window under Xvfb, driven with X key events (xdotool) as a
// keyboard would: a tilted generated task reached with the shaft alone, a take short of the
// target that is no answer, an interactive active-learning run that answers, quits, resumes and
// redoes an answer; and the HUD's last values against the recorded features.
#include <SDL.h>

#include "sdl_key_events.hpp"
#include "sensei/engine/png.hpp"

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "live_fixture.hpp"
#include "sensei/app/capture/recording.hpp"
#include "sensei/app/live/live_devices.hpp"
#include "sensei/engine/scene_loader.hpp"
#include "sensei/engine/task.hpp"

namespace sensei::app::live {
namespace {

using capture::Demonstration;
using capture::read_demonstration;
using namespace sensei::app::live::testing;
using nlohmann::json;

// Seconds a quit run gets to exit (it saves its answers first); a sanitized build under load
// took over a minute.
constexpr double kExitWait = 300;

// Waits up to `seconds` until `file` is a JSON document with `questions` of at least `n` entries.
bool wait_for_answers(const std::string& file, std::size_t n, double seconds = 90) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < until) {
    try {
      if (std::filesystem::exists(file) && json::parse(slurp(file))["questions"].size() >= n)
        return true;
    } catch (const std::exception&) {
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return false;
}

// The newest recording in `dir` (or `dir` itself when it is a file).
std::string newest_recording(const std::string& dir) {
  if (std::filesystem::is_regular_file(dir)) return dir;
  std::string newest;
  std::filesystem::file_time_type when{};
  if (!std::filesystem::is_directory(dir)) return newest;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".demo") continue;
    if (newest.empty() || entry.last_write_time() > when) {
      newest = entry.path().string();
      when = entry.last_write_time();
    }
  }
  return newest;
}

// Waits (up to a minute) until the take being recorded in `where` (a recording, or the folder
// of recordings) has stepped and then stopped stepping for a second: the take ended by itself
// (the target) and its summary is up. Keeps working however slowly the machine runs.
bool wait_until_the_take_ends(const std::string& where) {
  std::size_t last = 0;
  auto still_since = std::chrono::steady_clock::now();
  for (int i = 0; i < 600; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    const std::string file = newest_recording(where);
    // Only a recording still being written counts (its end record comes after the summary).
    const bool recording = !file.empty() && slurp(file).find("{\"end\":") == std::string::npos;
    const std::size_t lines = recording ? line_count(file) : 0;
    if (lines != last) {
      last = lines;
      still_since = std::chrono::steady_clock::now();
    } else if (lines > 3 &&
               std::chrono::steady_clock::now() - still_since > std::chrono::milliseconds(1000)) {
      return true;
    }
  }
  return false;
}

// Waits (up to a minute) until a take is being recorded in `where` (a recording, or the folder
// of recordings): its header is on disk and no end record yet, so the window takes keys.
bool wait_for_a_take(const std::string& where) {
  for (int i = 0; i < 600; ++i) {
    const std::string file = newest_recording(where);
    if (!file.empty() && line_count(file) >= 1 &&
        slurp(file).find("{\"end\":") == std::string::npos)
      return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return false;
}

// Waits (up to five minutes) until question `question`'s take is being recorded in the run's
// folder of recordings `demos` (its recording "NN-....demo" has a header and no end record): keys
// from now on reach that take, not the summary of the one before or the run between takes.
bool wait_for_the_take_of_question(const std::string& demos, int question) {
  char prefix[8];
  std::snprintf(prefix, sizeof prefix, "%02d-", question);
  for (int i = 0; i < 3000; ++i) {
    const std::string file = newest_recording(demos);
    if (std::filesystem::path(file).filename().string().rfind(prefix, 0) == 0 &&
        line_count(file) >= 1 && slurp(file).find("{\"end\":") == std::string::npos)
      return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return false;
}

class LiveTakeTest : public LiveWindowTest {
 protected:
  // In the window whose title contains `title`: speed x4, hold Up (advance along the shaft)
  // until the take in `where` ends at the target, release, then press `then` (e.g. "Return" to
  // keep at the summary).
  void advance_in_window(const std::string& title, const std::string& where,
                         const std::string& then) {
    const std::string id = window(title);
    ASSERT_FALSE(id.empty()) << "no window " << title;
    ASSERT_TRUE(xdotool("windowfocus --sync " + id));
    ASSERT_TRUE(wait_for_a_take(where));
    ASSERT_TRUE(xdotool("key equal equal"));
    ASSERT_TRUE(xdotool("keydown Up"));
    const bool ended = wait_until_the_take_ends(where);
    ASSERT_TRUE(xdotool("keyup Up"));
    ASSERT_TRUE(ended) << "the take in " << where << " did not end";
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    if (!then.empty()) {
      ASSERT_TRUE(xdotool("key " + then));
    }
  }
};

TEST_F(LiveTakeTest, ATiltedGeneratedTaskIsReachedWithTheShaftAloneKeptAndReplayed) {
  const std::string task = scratch() + "/tilted.json", demo = scratch() + "/tilted.demo";
  ASSERT_EQ(
      run(kSensei + " tasks generate cube6 --pair L1,H1 --seed 1 --out '" + task + "'").exit_code,
      0);
  const engine::Scene scene =
      engine::load_scene(std::string(SENSEI_ASSETS_DIR) + "/scenes/cube6.json");
  const engine::DemonstrationTask t = engine::read_task(task, scene);
  const Eigen::Vector3d axis = t.start.rotation * Eigen::Vector3d::UnitZ();
  ASSERT_LT(axis.cwiseAbs().maxCoeff(), 0.9) << "not tilted";  // no world axis would do

  Child record(env() + kSensei + " record cube6 --task '" + task +
               "' --input keyboard --size 480x360 --out '" + demo + "'");
  const std::string id = window("sensei record");
  ASSERT_FALSE(id.empty()) << record.wait(5).err;
  ASSERT_TRUE(xdotool("windowfocus --sync " + id));
  ASSERT_TRUE(wait_for_steps(demo, 0));
  ASSERT_TRUE(xdotool("key equal equal"));  // 4x real time
  ASSERT_TRUE(xdotool("keydown Up"));       // advance along the shaft: nothing else
  const bool ended = wait_until_the_take_ends(demo);
  ASSERT_TRUE(xdotool("keyup Up"));
  ASSERT_TRUE(ended) << "the take did not end at the target";
  const std::string summary = scratch() + "/tilted-summary.png";
  ASSERT_EQ(std::system(
                ("'" + std::string(X11_GRAB_BINARY) + "' " + display_ + " '" + summary + "' " + id)
                    .c_str()),
            0);
  ASSERT_TRUE(xdotool("key Return"));  // keep
  const Result r = record.wait(60);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("live: "), std::string::npos) << r.err;

  const Demonstration d = read_demonstration(demo);
  ASSERT_TRUE(d.complete);
  EXPECT_EQ(d.status, capture::TakeStatus::kFinished);
  EXPECT_TRUE(d.reached);
  EXPECT_FALSE(d.confirmed_short);
  // Every step's command moved the probe along its shaft (or not at all).
  int moving = 0;
  for (const auto& step : d.steps) {
    EXPECT_EQ(step.command.angular, Eigen::Vector3d::Zero());
    if (step.command.velocity.norm() == 0) continue;
    ++moving;
    EXPECT_NEAR(step.command.velocity.normalized().dot(axis), 1.0, 1e-9);
    EXPECT_NEAR(step.command.velocity.norm(), 0.05, 1e-12);
  }
  EXPECT_GT(moving, 60);
  const Result check = run(kSensei + " replay '" + demo + "' --check");
  EXPECT_EQ(check.exit_code, 0) << check.out << check.err;
  EXPECT_TRUE(sensei::engine::read_png(summary).cols == 480);
}

TEST_F(LiveTakeTest, ATakeShortOfTheTargetIsNoAnswerAndQuittingIsExitFive) {
  const std::string dir = scratch() + "/short-run";
  Child active(env() + kSensei + " active cube6 --expert interactive --out '" + dir +
               "' --size 480x360 --samples 5 --bootstrap 0");
  const std::string id = window("sensei record");
  ASSERT_FALSE(id.empty()) << active.wait(5).err;
  ASSERT_TRUE(xdotool("windowfocus --sync " + id));
  ASSERT_TRUE(wait_for_a_take(dir + "/demos"));
  ASSERT_TRUE(xdotool("keydown Up"));
  std::this_thread::sleep_for(std::chrono::milliseconds(600));
  ASSERT_TRUE(xdotool("keyup Up"));
  ASSERT_TRUE(xdotool("key Return"));  // finish, far short of the target
  std::this_thread::sleep_for(std::chrono::milliseconds(600));
  ASSERT_TRUE(xdotool("key Return"));  // keep it as a recording only: no answer
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  ASSERT_TRUE(xdotool("key Escape"));  // quit the next take
  const Result r = active.wait(60);
  EXPECT_EQ(r.exit_code, 5) << r.err;
  EXPECT_NE(r.err.find("stopped short of the target and was not confirmed"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("sensei: stopped in the live window at question 1"), std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("error"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir + "/progress.json"));  // no answer was recorded
  EXPECT_FALSE(std::filesystem::exists(dir + "/active.json"));
}

TEST_F(LiveTakeTest, AnInteractiveRunAnswersTwoQuitsResumesAndRedoesOne) {
  const std::string dir = scratch() + "/active-run", progress = dir + "/progress.json";
  const std::string command = env() + kSensei + " active cube6 --expert interactive --out '" + dir +
                              "' --size 480x360 --samples 5 --bootstrap 0";
  {
    Child first(command);
    advance_in_window("sensei record", dir + "/demos", "Return");
    ASSERT_TRUE(wait_for_answers(progress, 1)) << first.wait(1).err;
    advance_in_window("sensei record", dir + "/demos", "Return");
    ASSERT_TRUE(wait_for_answers(progress, 2)) << first.wait(1).err;
    ASSERT_TRUE(wait_for_the_take_of_question(dir + "/demos", 3)) << first.wait(1).err;
    const std::string id = window("sensei record");
    ASSERT_FALSE(id.empty());
    ASSERT_TRUE(xdotool("windowfocus --sync " + id));
    ASSERT_TRUE(xdotool("key Escape"));
    const Result r = first.wait(kExitWait);
    EXPECT_EQ(r.exit_code, 5) << r.err;
    EXPECT_NE(r.err.find("stopped in the live window at question 3"), std::string::npos) << r.err;
  }
  const json answered = json::parse(slurp(progress))["questions"];
  ASSERT_EQ(answered.size(), 2u);
  for (const auto& q : answered) EXPECT_TRUE(q["reached"].get<bool>()) << q.dump();
  {
    Child second(command + " --redo 1");
    advance_in_window("sensei record", dir + "/demos", "Return");  // question 1 again
    // Question 2 is reused from the first run; question 3 is asked.
    ASSERT_TRUE(wait_for_the_take_of_question(dir + "/demos", 3)) << second.wait(1).err;
    ASSERT_TRUE(wait_for_answers(progress, 2)) << second.wait(1).err;
    const std::string id = window("sensei record");
    ASSERT_FALSE(id.empty());
    ASSERT_TRUE(xdotool("windowfocus --sync " + id));
    ASSERT_TRUE(xdotool("key Escape"));
    const Result r = second.wait(kExitWait);
    EXPECT_EQ(r.exit_code, 5) << r.err;
    EXPECT_NE(r.err.find("question 1: asked again (--redo)"), std::string::npos) << r.err;
  }
  const json again = json::parse(slurp(progress))["questions"];
  ASSERT_EQ(again.size(), 2u);
  EXPECT_FALSE(again[0]["reused"].get<bool>());
  EXPECT_TRUE(again[1]["reused"].get<bool>());
  EXPECT_EQ(again[1]["demo"], answered[1]["demo"]);
}

using sensei::testing::push_key;

TEST_F(LiveTakeTest, TheHudsLastValuesAreTheRecordedFeatures) {
  ::setenv("DISPLAY", display_.c_str(), 1);
  const engine::Scene scene =
      engine::load_scene(std::string(SENSEI_ASSETS_DIR) + "/scenes/cube6.json");
  const engine::DemonstrationTask task =
      engine::read_task(std::string(SENSEI_ASSETS_DIR) + "/tasks/cube6-L1-M1.json", scene);
  LiveOptions options;
  options.size = {320, 240};
  const std::string out = scratch() + "/hud.demo";
  auto device = open_live_device("keyboard", scene, task, options);
  // Up is held for 2.5 s and for 150 recorded steps (1/60 s each), so a slow machine (a
  // sanitized build under load) still sees it held and draws frames meanwhile.
  std::thread person([&out] {
    wait_for_steps(out, 0);               // the header: the take is open
    push_key(SDL_SCANCODE_EQUALS, true);  // 2x
    push_key(SDL_SCANCODE_EQUALS, false);
    push_key(SDL_SCANCODE_UP, true);  // into the L1/M1 seam
    hold_for(out, std::chrono::milliseconds(2500), 150);
    push_key(SDL_SCANCODE_UP, false);
    push_key(SDL_SCANCODE_RETURN, true);  // finish
    push_key(SDL_SCANCODE_RETURN, false);
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    push_key(SDL_SCANCODE_RETURN, true);  // keep
    push_key(SDL_SCANCODE_RETURN, false);
  });
  const Demonstration demo = capture::record_demonstration(scene, task, *device, out, true);
  person.join();
  ASSERT_TRUE(demo.complete);
  const std::vector<double>& voxel = device->shown_voxel_features();
  const std::vector<double>& sim = device->shown_sim_features();
  ASSERT_EQ(voxel.size(), scene.objects.size());
  double total = 0;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const std::string& name = scene.objects[i].name;
    EXPECT_EQ(voxel[i], demo.voxel_features.at(name)) << name;  // bit for bit
    EXPECT_EQ(sim[i], demo.sim_features.at(name)) << name;
    total += voxel[i];
  }
  EXPECT_GT(total, 0.0) << "the take deformed nothing";
  // And the file says the same as the take returned.
  const Demonstration read = read_demonstration(out);
  for (std::size_t i = 0; i < scene.objects.size(); ++i)
    EXPECT_EQ(voxel[i], read.voxel_features.at(scene.objects[i].name));
  const LiveStats stats = device->stats();
  EXPECT_GT(stats.frames, 0);
  EXPECT_GT(stats.simulated_seconds, 0.0);
}

// Straight through the middle of a face (the bundled face push, carried on): the planner's
// puncture test fires, the HUD says so and the recording marks the step.
// Up held for 3.5 s at 4x: the probe 0.4 m along -x from 1.05 towards L1 (outer surface x = 0.61,
// 10 cm thick). Returns the recording, kept at the summary.
Demonstration push_through_l1(const engine::Scene& scene, const std::string& out) {
  engine::DemonstrationTask task;
  task.name = "through-L1";
  task.scene = scene.name;
  task.pair = {"L1", "M1"};
  task.start = engine::pose_from_axis(Eigen::Vector3d(1.05, 0, 0), Eigen::Vector3d(-1, 0, 0));
  task.target = engine::probe_tip(scene, task.start) + Eigen::Vector3d(-0.4, 0, 0);
  task.tolerance = 0.02;
  LiveOptions options;
  options.size = {320, 240};
  auto device = open_live_device("keyboard", scene, task, options);
  // Up is held for 3.5 s and for 840 recorded steps (or until the take ends): 3.5 s at 4x is
  // 14 s of simulated time, 840 steps of 1/60 s at 0.05 m/s, 0.7 m of commanded travel, so a
  // machine that cannot keep 4x (a sanitized build) still pushes the probe the whole way.
  std::thread person([&out] {
    wait_for_steps(out, 0);        // the header: the take is open
    for (int i = 0; i < 2; ++i) {  // 4x
      push_key(SDL_SCANCODE_EQUALS, true);
      push_key(SDL_SCANCODE_EQUALS, false);
    }
    push_key(SDL_SCANCODE_UP, true);
    hold_for(out, std::chrono::milliseconds(3500), 840);
    push_key(SDL_SCANCODE_UP, false);
    push_key(SDL_SCANCODE_RETURN, true);  // keep (or finish, then keep)
    push_key(SDL_SCANCODE_RETURN, false);
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    push_key(SDL_SCANCODE_RETURN, true);
    push_key(SDL_SCANCODE_RETURN, false);
  });
  const Demonstration demo = capture::record_demonstration(scene, task, *device, out, true);
  person.join();
  return demo;
}

// With L1 free to move (its pins removed), the probe pushes the face along: the simulation lets
// it, and the planner's puncture test (on the rest shape) says the path went through L1.
TEST_F(LiveTakeTest, APunctureIsSaidAndMarkedInTheRecording) {
  ::setenv("DISPLAY", display_.c_str(), 1);
  std::ifstream in(std::string(SENSEI_ASSETS_DIR) + "/scenes/cube6.json");
  json j = json::parse(in);
  for (auto& o : j["objects"])
    if (o["name"] == "L1") o.erase("fixed");
  const std::string scene_file = scratch() + "/cube6-free-l1.json";
  std::ofstream(scene_file) << j.dump();
  const engine::Scene scene = engine::load_scene(scene_file);
  const std::string out = scratch() + "/puncture.demo";
  const Demonstration demo = push_through_l1(scene, out);
  const Demonstration read = read_demonstration(out);
  ASSERT_EQ(read.steps.size(), demo.steps.size());
  int marked = -1;
  for (std::size_t k = 0; k < read.steps.size(); ++k) {
    EXPECT_EQ(read.steps[k].event, demo.steps[k].event) << k;
    if (!read.steps[k].event.empty() && marked < 0) marked = static_cast<int>(k);
  }
  ASSERT_GE(marked, 0) << "no step marked";
  EXPECT_EQ(read.steps[marked].event, "puncture L1");
  // Marked once, when the tip has gone through the face (outer surface x = 0.61, 0.1 m thick).
  for (std::size_t k = marked + 1; k < read.steps.size(); ++k) EXPECT_EQ(read.steps[k].event, "");
  EXPECT_LT(engine::probe_tip(scene, read.steps[marked].pose).x(), 0.53);
  EXPECT_EQ(run(kSensei + " replay '" + out + "' --scene '" + scene_file + "' --check").exit_code,
            0);
}

// cube6's L1 as bundled, pinned over its outer layer: it cannot make way for a probe pushed
// through it, so the simulation holds the probe. The refusal is in the recording (steps marked
// b, the end record's warnings naming L1) and the replay reproduces it.
TEST_F(LiveTakeTest, APushThroughAPinnedFaceIsRefusedAndRecordedAsSuch) {
  ::setenv("DISPLAY", display_.c_str(), 1);
  const engine::Scene scene =
      engine::load_scene(std::string(SENSEI_ASSETS_DIR) + "/scenes/cube6.json");
  const std::string out = scratch() + "/refused.demo";
  push_through_l1(scene, out);
  const Demonstration read = read_demonstration(out);
  int held = 0;
  for (const auto& step : read.steps) held += step.blocked ? 1 : 0;
  EXPECT_GT(held, 0);
  ASSERT_FALSE(read.physics_warnings.empty());
  EXPECT_NE(read.physics_warnings.front().find("refused"), std::string::npos)
      << read.physics_warnings.front();
  EXPECT_NE(read.physics_warnings.front().find("\"L1\""), std::string::npos)
      << read.physics_warnings.front();
  // Held in the face: the tip never got through its 10 cm.
  for (const auto& step : read.steps) EXPECT_GT(engine::probe_tip(scene, step.pose).x(), 0.51);
  EXPECT_EQ(run(kSensei + " replay '" + out + "' --check").exit_code, 0);
}

}  // namespace
}  // namespace sensei::app::live
