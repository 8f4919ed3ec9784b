// Active learning with experts: the oracle's plan-to-script conversion, `sensei active` end to end
// with the oracle on cube6 (small budgets; the long one, about 2-4 minutes on a loaded 2-core
// machine, is marked Long), and the interactive expert without a display.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <regex>

#include "run_sensei.hpp"
#include "sensei/app/capture/input_device.hpp"
#include "sensei/app/method/experts.hpp"
#include "sensei/app/pipeline/active_run.hpp"
#include "sensei/app/pipeline/preference_picture.hpp"
#include "sensei/engine/png.hpp"
#include "sensei/engine/scene_loader.hpp"
#include "sensei/learning/preference_graph.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using sensei::testing::run_sensei;
using sensei::testing::scratch;

// Plays a script with the script device and apply_command, as record_demonstration does.
sensei::engine::Pose play(const sensei::engine::Scene& scene, const std::string& script,
                          const sensei::engine::Pose& start, int* steps) {
  sensei::app::capture::ScriptDevice device(script);
  sensei::engine::Pose pose = start;
  const double dt = scene.simulation.time_step;
  *steps = 0;
  for (int k = 0; k < 100000; ++k) {
    const sensei::app::capture::InputCommand c = device.poll(k * dt, dt);
    if (c.finish) break;
    pose = sensei::app::capture::apply_command(pose, c, dt, scene.probe_kind());
    ++*steps;
  }
  return pose;
}

TEST(OracleScript, PlaysThePlanThroughEveryWaypointToItsEnd) {
  const auto scene = sensei::engine::load_scene(sensei::testing::asset_path("scenes/cube6.json"));
  std::vector<sensei::engine::Pose> poses = {
      sensei::engine::pose_from_axis({0.9, 0.9, 0.0}, {-1, -1, 0}),
      sensei::engine::pose_from_axis({0.7, 0.72, 0.05}, {-1, -1.1, 0.2}),
      sensei::engine::pose_from_axis({0.7, 0.72, 0.05}, {-1, -1.0, 0.5}),  // turn in place
      sensei::engine::pose_from_axis({0.5, 0.5, 0.1}, {-1, -1.0, 0.5})};
  const json script = sensei::app::method::path_to_input_script(scene, poses, "test");
  ASSERT_EQ(script["commands"].size(), 4u);  // three segments and the finish event
  EXPECT_EQ(script["commands"].back()["event"], "finish");
  const std::string file = scratch() + "/oracle-script.json";
  std::ofstream(file) << script.dump(2);
  int steps = 0;
  double expected_steps = 0;
  for (std::size_t k = 0; k + 1 < script["commands"].size(); ++k) {
    expected_steps += script["commands"][k]["duration"].get<double>() / scene.simulation.time_step;
  }
  const auto end = play(scene, file, poses.front(), &steps);
  EXPECT_EQ(steps, static_cast<int>(std::lround(expected_steps)));
  EXPECT_LT((end.position - poses.back().position).norm(), 1e-9);
  const Eigen::Vector3d axis = end.rotation * Eigen::Vector3d::UnitZ();
  EXPECT_LT((axis - poses.back().rotation * Eigen::Vector3d::UnitZ()).norm(), 1e-9);
  // No segment is faster than the scene's probe speed (turns counted at the half length).
  for (std::size_t k = 0; k + 1 < script["commands"].size(); ++k) {
    const auto& c = script["commands"][k];
    const Eigen::Vector3d v(c["velocity"][0], c["velocity"][1], c["velocity"][2]);
    const Eigen::Vector3d w(c["angular"][0], c["angular"][1], c["angular"][2]);
    EXPECT_LE(v.norm() + 0.3 * w.norm(), scene.simulation.probe_speed * (1 + 1e-9)) << k;
  }
}

// The centres of the SVG's text elements whose text starts with '#' (the edge labels).
std::vector<cv::Point2d> edge_label_centres(const std::string& svg) {
  std::vector<cv::Point2d> out;
  const std::regex text(R"re(<text[^>]* x="([-0-9.]+)" y="([-0-9.]+)"[^>]*>#[0-9]+</text>)re");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), text); it != std::sregex_iterator();
       ++it) {
    out.emplace_back(std::stod((*it)[1]), std::stod((*it)[2]));
  }
  return out;
}

TEST(PreferencePicture, GraphvizDrawsEveryObjectAndNoTwoEdgeLabelsOverlap) {
  // An octahedron of questions (every face of a cube against its four neighbours), a layout of
  // the test's own, with a tie, and an object no question reached.
  const sensei::learning::AdjacencyGraph adjacency(7, {{0, 2},
                                                       {0, 3},
                                                       {0, 4},
                                                       {0, 5},
                                                       {1, 2},
                                                       {1, 3},
                                                       {1, 4},
                                                       {1, 5},
                                                       {2, 4},
                                                       {2, 5},
                                                       {3, 4},
                                                       {3, 5}});
  const auto collected = sensei::learning::collect_demonstrations(
      adjacency, {}, sensei::learning::sensitivity_oracle({0.1, 0.1, 0.3, 0.5, 0.7, 0.9, 1.0}));
  const std::vector<std::string> names = {"Lx", "Ly", "Ma", "Mb", "Hx", "Hy", "unreached"};
  const std::string dot = sensei::learning::preference_graph_dot(collected.graph, names, "t");
  const std::string png = scratch() + "/graph.png", svg = scratch() + "/graph.svg";
  // Drawn twice in one process, as an active run draws after every trial: under
  // AddressSanitizer a fresh Graphviz context per drawing read freed font data the second time.
  sensei::app::pipeline::render_dot(dot, png, svg);
  sensei::app::pipeline::render_dot(dot, png, svg);
  const cv::Mat image = sensei::engine::read_png(png);
  ASSERT_FALSE(image.empty());
  EXPECT_GT(image.cols, 100);
  std::ifstream in(svg);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const auto& name : names) EXPECT_NE(text.find(">" + name + "<"), std::string::npos) << name;
  const auto labels = edge_label_centres(text);
  ASSERT_EQ(labels.size(), collected.graph.edges().size());
  // A label is at most "#12": about 24 x 14 points at Graphviz's 14-point font.
  for (std::size_t a = 0; a < labels.size(); ++a) {
    for (std::size_t b = a + 1; b < labels.size(); ++b) {
      const cv::Point2d d = labels[a] - labels[b];
      EXPECT_TRUE(std::abs(d.x) >= 24 || std::abs(d.y) >= 14)
          << "labels " << a + 1 << " and " << b + 1 << " overlap";
    }
  }
  EXPECT_FALSE(std::ifstream(png + ".tmp").good());
  EXPECT_THROW(sensei::app::pipeline::render_dot("digraph {", png, svg), std::runtime_error);
}

TEST(ActiveCommand, InteractiveWithoutADisplayIsAClearError) {
  const auto r =
      run_sensei("active cube6 --expert interactive --out '" + scratch() + "/no-display'",
                 SENSEI_BINARY, ".", "env -u DISPLAY -u WAYLAND_DISPLAY -u SDL_VIDEODRIVER");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("display"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--expert oracle"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "one line: " << r.err;
}

TEST(ActiveCommand, RejectsAnUnknownExpert) {
  const auto r = run_sensei("active cube6 --expert wizard --out '" + scratch() + "/wizard'");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("oracle, person or interactive"), std::string::npos) << r.err;
}

TEST(ActiveCommand, BadPersonFlagsExitTwoWithOneLine) {
  for (const char* flags :
       {"--person-delay -1", "--person-delay nan", "--person-tremor 1", "--person-tremor -0.1",
        "--person-precision 0.005", "--person-precision 0,0.05", "--person-precision 0.005,inf",
        "--person-give-up 0", "--person-seed -3"}) {
    const std::string dir = scratch() + "/bad-person";
    const auto r =
        run_sensei(std::string("active cube6 --expert person ") + flags + " --out '" + dir + "'");
    EXPECT_EQ(r.exit_code, 2) << flags << "\n" << r.err;
    EXPECT_EQ(r.err.rfind("sensei: error: ", 0), 0u) << r.err;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "one line: " << r.err;
    EXPECT_FALSE(fs::exists(dir)) << flags;  // nothing started
  }
}

// Long (4-6 minutes on a loaded 2-core machine): the whole loop on cube6 with the oracle at small
// budgets. Runs only with SENSEI_LONG_TESTS=1 (skipped otherwise, keeping the suite short).
TEST(ActiveCommandLong, OracleOnCube6WritesEveryOutputAndACompleteRankingAndReplays) {
  if (std::getenv("SENSEI_LONG_TESTS") == nullptr) {
    GTEST_SKIP() << "long: set SENSEI_LONG_TESTS=1 to run sensei active on cube6";
  }
  const std::string dir = scratch() + "/active-cube6";
  const auto r = run_sensei(
      "active cube6 --expert oracle --seed 1 --plan-iterations 150 "
      "--samples 10 --out '" +
      dir + "'");
  ASSERT_TRUE(fs::exists(dir + "/active.json")) << r.err;
  const json a = json::parse(sensei::testing::slurp(dir + "/active.json"));
  const int n = a["demonstrations"].get<int>();
  EXPECT_GE(n, 6);   // at least one question per new object...
  EXPECT_LE(n, 12);  // ...and never more than the adjacent pairs
  EXPECT_EQ(a["pairs"].size(), static_cast<std::size_t>(n));
  EXPECT_EQ(a["questions"].size(), static_cast<std::size_t>(n));
  EXPECT_TRUE(a["ranking"]["complete"].get<bool>()) << a["ranking"].dump();
  int ranked = 0;
  for (const auto& level : a["ranking"]["levels"]) ranked += static_cast<int>(level.size());
  EXPECT_EQ(ranked, 6);
  for (const char* f : {"preference.dot", "preference.png", "sensitivities.json"}) {
    EXPECT_TRUE(fs::exists(dir + "/" + f)) << f << "\n" << r.err;
  }
  int tasks = 0, demos = 0;
  for (const auto& e : fs::directory_iterator(dir + "/tasks"))
    tasks += e.path().extension() == ".json";
  for (const auto& e : fs::directory_iterator(dir + "/demos"))
    demos += e.path().extension() == ".demo";
  EXPECT_EQ(tasks, n);
  EXPECT_EQ(demos, n);
  EXPECT_TRUE(a["seconds"].contains("expert"));
  EXPECT_EQ(a["seed"], 1);
  EXPECT_NE(r.err.find("question 1:"), std::string::npos) << r.err;
  // The oracle's first demonstration replays bit for bit, as a person's would.
  const std::string first = a["questions"][0]["demo"];
  const auto replay = run_sensei("replay '" + first + "' --check");
  EXPECT_EQ(replay.exit_code, 0) << replay.out << replay.err;
  EXPECT_NE(replay.out.find("bit for bit"), std::string::npos) << replay.out;
}

}  // namespace
