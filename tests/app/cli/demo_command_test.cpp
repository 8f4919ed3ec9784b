// `sensei demo` (the main job) run as a user would on small budgets, on cube6 and on a scene of
// our own (a closed hexagonal prism: 8 objects, 4 classes, another layout): the summary's shape
// and invariants, the files it names, the same-behaviour rule recomputed from its costs, and bad
// flags. Nothing here knows an object's name: objects and classes come from the scene file.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "../../engine/test_scenes.hpp"
#include "../common/browser_check.hpp"
#include "run_sensei.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using sensei::testing::run_sensei;
using sensei::testing::RunResult;
using sensei::testing::scratch;

// The scene under test, read from its file: object names, each object's class and truth, and the
// class labels from the least sensitive class to the most.
std::set<std::string> objects_;
std::map<std::string, std::string> class_of_;
std::map<std::string, double> truth_;
std::vector<std::string> classes_;

void read_scene(const std::string& file) {
  const json scene = json::parse(sensei::testing::slurp(file));
  std::map<std::string, double> class_truth;
  for (const auto& o : scene["objects"]) {
    const std::string name = o["name"];
    objects_.insert(name);
    class_of_[name] = o["class"];
    truth_[name] = o["sensitivity"];
    class_truth[o["class"]] = o["sensitivity"];
  }
  for (const auto& [label, s] : class_truth) classes_.push_back(label);
  std::sort(classes_.begin(), classes_.end(), [&](const std::string& a, const std::string& b) {
    return class_truth[a] < class_truth[b];
  });
}

// Small budgets (about a minute on the 2-core machine). On the closed cube RRT* needs a few
// hundred iterations to find a first plan through a seam, so a plan may run to 500 but stops 100
// iterations after its cost stops improving; the checks are of consistency, not of quality.
const std::string kArgs =
    "demo --seed 2 --plan-iterations 500 --plan-plateau 100 --samples 4 --iterations 300 "
    "--size 160x120";
// The plan rounds of learning (the default method, 5 rounds of 1,000 RRT* iterations per task)
// on cube6, one round only; the seed's Eq. 1 alone on the prism.
// The prism's intervals from 50 bootstrap draws (200, the default, on cube6), which keeps that
// test under 2 minutes on 2 idle cores (the rank prior's constrained solve runs in every draw).
const std::string kCube6Rounds = " --plan-rounds 1";
const std::string kPrismRounds = " --plan-rounds 0 --bootstrap 50";

// ctest runs every TEST in its own process, so the one run and all its checks are one TEST; the
// checks are functions (ASSERT_NO_FATAL_FAILURE) that see the run through these.
std::string dir_;
RunResult result_;
json summary_;

// The rank of the most sensitive class a per-class cost map deforms (costs > 0), 0 for none.
int deepest(const json& costs) {
  int rank = 0;
  for (std::size_t k = 0; k < classes_.size(); ++k) {
    if (costs.at(classes_[k]).get<double>() > 0.0) rank = static_cast<int>(k) + 1;
  }
  return rank;
}

void exit_code_agrees_with_the_summary() {
  const json& s = summary_;
  ASSERT_TRUE(s["ok"].is_boolean());
  EXPECT_EQ(result_.exit_code, s["ok"].get<bool>() ? 0 : 4) << result_.err;
  // ok: a complete ranking, learning, a plan of every task, and, with the truth known, every
  // answer, the learned values' order and every plan's behaviour (strict rule) agree with it.
  int strict = 0;
  for (const auto& t : s["tasks"]) {
    if (t["plan"].is_null()) continue;
    ASSERT_TRUE(t["strict_behaviour"].is_object()) << t;
    strict += t["strict_behaviour"]["ok"].get<bool>() ? 1 : 0;
  }
  EXPECT_EQ(s["strict_behaviour_count"], strict);
  const bool answers_agree = [&] {
    for (const auto& a : s["answers"]) {
      const double less = truth_[a["less"]], more = truth_[a["more"]];
      if (a["tie"].get<bool>() ? less != more : !(less < more)) return false;
    }
    return true;
  }();
  const bool expected_ok = s["ranking"]["complete"].get<bool>() && s["learning_error"].is_null() &&
                           answers_agree && s["ordered_like_truth"] == true &&
                           strict == static_cast<int>(s["tasks"].size());
  EXPECT_EQ(s["ok"].get<bool>(), expected_ok) << s["problems"].dump();
  EXPECT_EQ(s["problems"].empty(), expected_ok);
  // The report's first line is the verdict, and says what disagrees.
  const std::string report = sensei::testing::slurp(dir_ + "/report.md");
  const std::string first = report.substr(0, report.find('\n'));
  const std::string title = "# sensei demo on " + s["scene"].get<std::string>() + ": ";
  if (expected_ok) {
    EXPECT_EQ(first, title + "ok");
  } else {
    EXPECT_EQ(first.rfind(title + "NOT ok: " + s["problems"][0].get<std::string>(), 0), 0u)
        << first;
  }
  // Progress per stage on stderr.
  for (const char* stage : {"[1/4]", "[2/4]", "[3/4]", "[4/4]"}) {
    EXPECT_NE(result_.err.find(std::string("sensei demo: ") + stage), std::string::npos) << stage;
  }
  EXPECT_NE(result_.out.find("sensei demo on " + summary_["scene"].get<std::string>()),
            std::string::npos)
      << result_.out;
}

void summary_has_every_field_with_its_type() {
  const json& s = summary_;
  EXPECT_EQ(s["format"], "sensei-demo-summary");
  EXPECT_EQ(s["version"], 1);
  EXPECT_EQ(s["seed"], 2);
  ASSERT_TRUE(s["sensitivities"].is_object());
  for (const auto& [name, value] : s["sensitivities"].items()) {
    EXPECT_TRUE(objects_.count(name)) << name;
    ASSERT_TRUE(value.is_number()) << name;
    EXPECT_GT(value.get<double>(), 0.0) << name;
  }
  // Every object is either learned or listed unidentified (and then planned with 1000).
  ASSERT_TRUE(s["unidentified"].is_array());
  EXPECT_EQ(s["sensitivities"].size() + s["unidentified"].size(), objects_.size());
  for (const auto& name : s["unidentified"]) {
    EXPECT_EQ(s["planning_sensitivities"][name.get<std::string>()], 1000.0);
  }
  // The expert's answers are constraints of learning: the values meet every one that holds,
  // S_less * 1.1 <= S_more, and the others are named.
  ASSERT_TRUE(s["answers"].is_array());
  ASSERT_TRUE(s["contradicted_answers"].is_array());
  for (const auto& a : s["answers"]) {
    const std::string status = a["status"];
    if (status != "held") {
      EXPECT_TRUE(status == "no value" || status == "contradicted") << a.dump();
      continue;
    }
    const double less = s["sensitivities"][a["less"].get<std::string>()];
    const double more = s["sensitivities"][a["more"].get<std::string>()];
    if (a["tie"].get<bool>()) continue;
    EXPECT_LE(less * 1.1, more) << a.dump();
  }
  EXPECT_EQ(s["ok"].get<bool>() && !s["contradicted_answers"].empty(), false);
  ASSERT_TRUE(s["demonstrations"].is_number_integer());
  ASSERT_TRUE(s["tasks"].is_array());
  ASSERT_TRUE(s["seconds"].is_object());
  for (const char* stage : {"active", "learning", "planning", "comparison", "report", "total"}) {
    ASSERT_TRUE(s["seconds"].contains(stage)) << stage;
    ASSERT_TRUE(s["seconds"][stage].is_number()) << stage;
    EXPECT_GE(s["seconds"][stage].get<double>(), 0.0) << stage;
  }
  double parts = 0.0;
  for (const auto& [stage, value] : s["seconds"].items()) {
    if (stage != "total") parts += value.get<double>();
  }
  EXPECT_GE(s["seconds"]["total"].get<double>(), parts - 0.5);
  EXPECT_LE(s["seconds"]["total"].get<double>(), parts + 30.0);  // the stages cover the run
  // The report links (Markdown, relative to DIR) every picture and the preference graph.
  const std::string report = sensei::testing::slurp(dir_ + "/report.md");
  EXPECT_NE(report.find("](active/preference.png)"), std::string::npos) << report;
  EXPECT_NE(report.find("answers are constraints of learning"), std::string::npos) << report;
  int links = 0;
  for (std::size_t at = report.find("]("); at != std::string::npos;
       at = report.find("](", at + 2)) {
    const std::string target = report.substr(at + 2, report.find(')', at) - at - 2);
    EXPECT_TRUE(fs::exists(dir_ + "/" + target)) << target;
    ++links;
  }
  int pictures = 0, videos = 0;
  for (const auto& t : s["tasks"]) {
    pictures += t["picture"].is_null() ? 0 : 1;
    videos += t.contains("video") && !t["video"].is_null() ? 1 : 0;
  }
  // The table links each picture, the section below it shows it (and the first two tasks'
  // videos, --videos 2 by default), the preference graph, and the values' intervals (from the
  // run's bootstrap draws).
  EXPECT_EQ(videos, std::min(2, pictures));
  const int intervals = s["uncertainty"].is_null() ? 0 : 1;
  EXPECT_EQ(intervals, s["sensitivities"].empty() ? 0 : 1);
  EXPECT_EQ(links, 2 * pictures + videos + 1 + intervals);
  if (intervals == 1) {
    EXPECT_NE(report.find("](active/intervals.png)"), std::string::npos) << report;
    EXPECT_NE(report.find("## How sure are the values"), std::string::npos);
    EXPECT_EQ(s["uncertainty"]["draws"], s["settings"]["bootstrap"]);
    EXPECT_FALSE(s["uncertainty"].contains("draw_values"));  // those stay in the file
  }
  EXPECT_TRUE(fs::exists(dir_ + "/active/preference.png"));
  EXPECT_NE(sensei::testing::slurp(dir_ + "/active/preference.svg").find("<svg"),
            std::string::npos);
  // report.html: the same report, every picture an image with the same relative link.
  const std::string html = sensei::testing::slurp(dir_ + "/report.html");
  EXPECT_NE(html.find("<img src=\"active/preference.png\""), std::string::npos);
  int images = 0;
  for (std::size_t at = html.find("<img src=\"compare/"); at != std::string::npos;
       at = html.find("<img src=\"compare/", at + 1))
    ++images;
  EXPECT_EQ(images, pictures);
  int players = 0;
  for (std::size_t at = html.find("<video controls"); at != std::string::npos;
       at = html.find("<video controls", at + 1))
    ++players;
  EXPECT_EQ(players, videos);
  // And in a real browser, from its folder: every picture loads, every video plays.
  const nlohmann::json loaded = sensei::app::testing::open_in_chromium(dir_ + "/report.html");
  ASSERT_TRUE(loaded.is_object());
  EXPECT_EQ(loaded["images"].size(), static_cast<std::size_t>(pictures + 1 + intervals));
  for (const auto& image : loaded["images"]) EXPECT_TRUE(image["ok"].get<bool>()) << image;
  EXPECT_EQ(loaded["videos"].size(), static_cast<std::size_t>(videos));
  for (const auto& video : loaded["videos"]) EXPECT_TRUE(video["ok"].get<bool>()) << video;
}

void one_task_per_demonstration_with_scene_objects_and_non_negative_costs() {
  const json& s = summary_;
  const int n = s["demonstrations"].get<int>();
  EXPECT_GE(n, 1);
  ASSERT_EQ(s["tasks"].size(), static_cast<std::size_t>(n));
  int demos = 0;
  for (const auto& e : fs::directory_iterator(dir_ + "/active/demos"))
    demos += e.path().extension() == ".demo";
  EXPECT_EQ(demos, n);
  std::set<std::string> ids;
  for (const auto& t : s["tasks"]) {
    ASSERT_TRUE(t["id"].is_string());
    EXPECT_TRUE(ids.insert(t["id"].get<std::string>()).second) << t["id"];
    ASSERT_TRUE(t["pair"].is_array());
    ASSERT_EQ(t["pair"].size(), 2u);
    EXPECT_TRUE(objects_.count(t["pair"][0].get<std::string>())) << t["pair"];
    EXPECT_TRUE(objects_.count(t["pair"][1].get<std::string>())) << t["pair"];
    EXPECT_NE(t["pair"][0], t["pair"][1]);
    ASSERT_TRUE(t["same_behaviour"].is_boolean());
    ASSERT_TRUE(t["demonstrated"].is_object());
    for (const auto& which : {"demonstrated", "planned"}) {
      if (t[which].is_null()) continue;  // no plan: the summary says so (ok false)
      ASSERT_EQ(t[which].size(), classes_.size()) << t[which];
      for (const auto& c : classes_) {
        ASSERT_TRUE(t[which][c].is_number()) << which << " " << c;
        EXPECT_GE(t[which][c].get<double>(), 0.0) << which << " " << c;
      }
    }
    EXPECT_TRUE(fs::exists(t["demo"].get<std::string>()));
    for (const char* file : {"plan", "picture"}) {
      if (t[file].is_null()) continue;
      EXPECT_TRUE(fs::exists(t[file].get<std::string>())) << t[file];
    }
    if (!t["planned"].is_null()) {
      EXPECT_EQ(t["plan"], dir_ + "/plans/" + t["id"].get<std::string>() + ".csv");
      EXPECT_EQ(t["picture"], dir_ + "/compare/" + t["id"].get<std::string>() + ".png");
    }
  }
}

void same_behaviour_is_the_plan_deforming_the_demonstrated_class_or_a_cheaper_one() {
  // The summary counts a class as deformed when its objects displace more than min_volume_m3
  // (half a voxel): on cube6 every object of a class has the class's S, so that is a class cost
  // above S times min_volume_m3.
  const double min_volume = summary_["min_volume_m3"].get<double>();
  ASSERT_GT(min_volume, 0.0);
  std::map<std::string, double> class_s;
  for (const auto& [name, c] : summary_["object_class"].items()) {
    class_s[c.get<std::string>()] = summary_["truth"][name].get<double>();
  }
  ASSERT_EQ(class_s.size(), classes_.size());
  for (const auto& [name, label] : class_of_) {
    EXPECT_EQ(summary_["object_class"][name], label) << name;
    EXPECT_EQ(summary_["truth"][name], truth_[name]) << name;
  }
  for (const auto& t : summary_["tasks"]) {
    if (t["planned"].is_null()) {
      EXPECT_FALSE(t["same_behaviour"].get<bool>()) << t["id"];
      continue;
    }
    json demo = t["demonstrated"], plan = t["planned"];
    for (auto* m : {&demo, &plan}) {
      for (auto& [c, v] : m->items()) {
        if (v.get<double>() <= class_s[c] * min_volume) v = 0.0;
      }
    }
    EXPECT_EQ(t["same_behaviour"].get<bool>(), deepest(plan) <= deepest(demo))
        << t["id"] << ": demo " << t["demonstrated"] << ", plan " << t["planned"];
  }
}

// Runs `sensei demo SCENE_ARG` on the small budgets into scratch()/name and checks everything.
void run_demo_and_check(const std::string& scene_file, const std::string& scene_arg,
                        const std::string& name) {
  ASSERT_NO_FATAL_FAILURE(read_scene(scene_file));
  dir_ = scratch() + "/" + name;
  result_ = run_sensei(kArgs + " " + scene_arg + " --out '" + dir_ + "'");
  ASSERT_TRUE(fs::exists(dir_ + "/summary.json"))
      << "no summary.json; exit " << result_.exit_code << "\n"
      << result_.err;
  summary_ = json::parse(sensei::testing::slurp(dir_ + "/summary.json"));
  ASSERT_TRUE(summary_.is_object());
  {
    SCOPED_TRACE("exit code");
    ASSERT_NO_FATAL_FAILURE(exit_code_agrees_with_the_summary());
  }
  {
    SCOPED_TRACE("fields");
    ASSERT_NO_FATAL_FAILURE(summary_has_every_field_with_its_type());
  }
  {
    SCOPED_TRACE("tasks");
    ASSERT_NO_FATAL_FAILURE(one_task_per_demonstration_with_scene_objects_and_non_negative_costs());
  }
  {
    SCOPED_TRACE("same behaviour");
    ASSERT_NO_FATAL_FAILURE(
        same_behaviour_is_the_plan_deforming_the_demonstrated_class_or_a_cheaper_one());
  }
}

TEST(PipelineCommand, DemoOnSmallBudgetsWritesAConsistentSummaryAndEveryFileItNames) {
  run_demo_and_check(sensei::testing::asset_path("scenes/cube6.json"), kCube6Rounds, "demo");
  EXPECT_EQ(summary_["settings"]["plan_rounds"], 1);
  EXPECT_EQ(summary_["settings"]["bootstrap"], 200);  // the default
}

TEST(PipelineCommand, DemoOnAHexagonalPrismOfEightObjectsAndFourClasses) {
  // Another enclosure, more objects and classes, names and class labels unlike cube6's: walls of
  // classes soft, fat, muscle twice round, a nerve lid, a fat base.
  const nlohmann::json scene = sensei::engine::testing::hex_prism_json(0.45, 0.4, 0.08, 0.002,
                                                                       {{"soft", 0.1},
                                                                        {"fat", 0.3},
                                                                        {"muscle", 0.9},
                                                                        {"soft", 0.1},
                                                                        {"fat", 0.3},
                                                                        {"muscle", 0.9},
                                                                        {"nerve", 2.7},
                                                                        {"fat", 0.3}});
  const std::string file =
      sensei::engine::testing::write_temp_file("hex-prism.json", scene.dump(1));
  ASSERT_NO_FATAL_FAILURE(run_demo_and_check(file, "'" + file + "'" + kPrismRounds, "hex-demo"));
  EXPECT_EQ(summary_["scene"], "hex-prism");
  EXPECT_TRUE(summary_["ranking"]["complete"].get<bool>()) << summary_["ranking"];
  // The oracle's answers (on these small budgets, before its plans converge) mostly agree with
  // the truth: the less sensitive object of a pair is the one deformed more.
  const json active = json::parse(sensei::testing::slurp(dir_ + "/active/active.json"));
  int decided = 0, right = 0;
  for (const auto& q : active["questions"]) {
    const std::string a = q["a"], b = q["b"], preferred = q["preferred"];
    if (truth_[a] == truth_[b] || (preferred != "A" && preferred != "B")) continue;
    ++decided;
    right += (preferred == "A") == (truth_[a] < truth_[b]);
  }
  EXPECT_GE(decided, 7);  // 18 adjacent pairs, a complete ranking needs at least 7 answers
  EXPECT_GE(4 * right, 3 * decided) << right << " of " << decided;
}

TEST(PipelineCommand, BadFlagsExitTwoWithOneLineAndNoSummary) {
  for (const char* flags : {"--seed -1", "--iterations abc", "--samples 0", "--plan-margin nan",
                            "--bogus", "--expert wizard", "--expert person --person-tremor 2",
                            "--expert person --person-precision 1,-1"}) {
    const std::string dir = scratch() + "/bad-demo";
    const RunResult r = run_sensei(std::string("demo ") + flags + " --out '" + dir + "'");
    EXPECT_EQ(r.exit_code, 2) << flags << "\n" << r.err;
    EXPECT_EQ(r.err.rfind("sensei: error: ", 0), 0u) << r.err;
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;  // one line
    EXPECT_FALSE(fs::exists(dir + "/summary.json")) << flags;
    EXPECT_FALSE(fs::exists(dir)) << flags;  // nothing started
  }
}

}  // namespace
