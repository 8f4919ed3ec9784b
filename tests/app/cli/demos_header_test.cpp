// A recording's header is checked, not trusted: its embedded task (a target no tip kept to the
// planes can reach; in a run folder, the task the run generated for it) and its time limit.
// Each forgery here is what `demos repair` writes after the end record was cut off (status
// interrupted, signed), so only the header checks can catch it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "run_sensei.hpp"

namespace sensei::testing {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

class DemoHeaderTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = scratch() + "/header";
    fs::create_directories(dir_);
    const RunResult r = run_sensei(
        "record cube6 --task cube6-L1-M1 --input script:cube6-L1-M1 "
        "--out " +
        dir_ + "/full.demo");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    full_ = slurp(dir_ + "/full.demo");
  }

  // The recording with its header edited by `edit`, and either no end record (`signed_end`
  // false) or the end record repair would write, status interrupted, signed as the recorder
  // signs it (`reached` as given).
  static std::string forged(const std::function<void(json&)>& edit, bool signed_end,
                            bool reached = true) {
    const std::size_t header_end = full_.find('\n') + 1;
    json header = json::parse(full_.substr(0, header_end));
    edit(header);
    const std::size_t end_at = full_.rfind("{\"end\"");
    const std::string body = header.dump() + "\n" + full_.substr(header_end, end_at - header_end);
    if (!signed_end) return body;
    json end = json::parse(full_.substr(end_at))["end"];
    end.erase("checksum");
    end["status"] = "interrupted";
    end["reached"] = reached;
    std::uint64_t hash = 1469598103934665603ull;
    for (unsigned char c : body + json{{"end", end}}.dump()) {
      hash ^= c;
      hash *= 1099511628211ull;
    }
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(hash));
    end["checksum"] = hex;
    return body + json{{"end", end}}.dump() + "\n";
  }

  static std::string write(const std::string& name, const std::string& bytes) {
    const std::string file = dir_ + "/" + name;
    fs::create_directories(fs::path(file).parent_path());
    std::ofstream(file, std::ios::binary) << bytes;
    return file;
  }

  static inline std::string dir_, full_;
};

// The untouched recording and the forger's signing of an unchanged header pass: the checks
// below fail for their edit alone.
TEST_F(DemoHeaderTest, AnUneditedHeaderPassesEveryCheck) {
  EXPECT_EQ(run_sensei("replay --check " + dir_ + "/full.demo").exit_code, 0);
  const std::string same = write("same.demo", forged([](json&) {}, true));
  const RunResult r = run_sensei("replay --check " + same);
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
  const std::string cut = write("same-cut.demo", forged([](json&) {}, false));
  EXPECT_EQ(run_sensei("demos repair " + cut).exit_code, 0);
}

// The target moved out of the funnel (z 0.5, the planes keep |z| <= 0.1) is a task no tip can
// reach: refused by `record --task` (exit 3), by `replay --check` (exit 4) and by
// `demos repair` (exit 3), each naming the file and task.target.
TEST_F(DemoHeaderTest, ATargetOutsideTheCollisionPlanesIsRefused) {
  const auto move_target = [](json& h) { h["task"]["target"] = {0.366079, 0.361079, 0.5}; };
  const std::string signed_file = write("target.demo", forged(move_target, true, false));
  const RunResult check = run_sensei("replay --check " + signed_file);
  EXPECT_EQ(check.exit_code, 4) << check.out << check.err;
  EXPECT_NE(check.err.find(signed_file), std::string::npos) << check.err;
  EXPECT_NE(check.err.find("task.target"), std::string::npos) << check.err;
  EXPECT_NE(check.err.find("collision_planes[0]"), std::string::npos) << check.err;
  EXPECT_EQ(check.out.find("identical"), std::string::npos) << check.out;

  const std::string cut = write("target-cut.demo", forged(move_target, false));
  const std::string before = slurp(cut);
  const RunResult repair = run_sensei("demos repair " + cut);
  EXPECT_EQ(repair.exit_code, 3) << repair.out << repair.err;
  EXPECT_NE(repair.err.find(cut + ": line 1: task"), std::string::npos) << repair.err;
  EXPECT_NE(repair.err.find("task.target"), std::string::npos) << repair.err;
  EXPECT_EQ(slurp(cut), before);  // not written

  json task = json::parse(slurp(asset_path("tasks/cube6-L1-M1.json")));
  task["target"] = {0.366079, 0.361079, 0.5};
  const std::string task_file = write("unreachable.json", task.dump(2));
  const RunResult record = run_sensei("record cube6 --task " + task_file +
                                      " --input script:cube6-L1-M1 --out " + dir_ + "/x.demo");
  EXPECT_EQ(record.exit_code, 3) << record.err;
  EXPECT_NE(record.err.find(task_file + ": target: "), std::string::npos) << record.err;
  EXPECT_FALSE(fs::exists(dir_ + "/x.demo"));
}

// More steps than the header's max_seconds allows (258 steps of 1/60 s, 4.3 s, against 1 s):
// the time limit was edited.
TEST_F(DemoHeaderTest, MoreStepsThanTheTimeLimitAllowsAreRefused) {
  const auto shorten = [](json& h) { h["max_seconds"] = 1.0; };
  const std::string signed_file = write("limit.demo", forged(shorten, true));
  const RunResult check = run_sensei("replay --check " + signed_file);
  EXPECT_EQ(check.exit_code, 4) << check.out << check.err;
  EXPECT_NE(check.err.find("max_seconds 1.0 allows at most 60 steps"), std::string::npos)
      << check.err;

  const std::string cut = write("limit-cut.demo", forged(shorten, false));
  const RunResult repair = run_sensei("demos repair " + cut);
  EXPECT_EQ(repair.exit_code, 3) << repair.out << repair.err;
  EXPECT_NE(repair.err.find(cut + ": line 1: max_seconds: "), std::string::npos) << repair.err;

  // The recording's own limit (120 s) and one just above its steps pass.
  const double fits = 258.0 / 60.0;
  const std::string ok =
      write("limit-ok.demo", forged([&](json& h) { h["max_seconds"] = fits; }, true));
  const RunResult pass = run_sensei("replay --check " + ok);
  EXPECT_EQ(pass.exit_code, 0) << pass.out << pass.err;
}

// In a run folder (DIR/demos/NN-A-B.demo beside DIR/tasks/NN-A-B.json) the header's task must be
// the task the run generated: collision planes moved (still consistent with start and target)
// are caught there, naming the field and the task file.
TEST_F(DemoHeaderTest, InARunFolderTheHeaderTaskMustBeTheRunsTask) {
  // The task as the run wrote it: the header's own (axes normalised as read).
  const std::string task = json::parse(full_.substr(0, full_.find('\n')))["task"].dump(2);
  write("run/tasks/01-L1-M1.json", task);
  const auto widen = [](json& h) { h["task"]["collision_planes"][0]["point"] = {0, 0, 0.2}; };
  const std::string original = write("run/demos/02-L1-M1.demo", forged([](json&) {}, true));
  write("run/tasks/02-L1-M1.json", task);
  EXPECT_EQ(run_sensei("replay --check " + original).exit_code, 0);

  const std::string demo = write("run/demos/01-L1-M1.demo", forged(widen, true));
  const RunResult check = run_sensei("replay --check " + demo);
  EXPECT_EQ(check.exit_code, 4) << check.out << check.err;
  EXPECT_NE(check.err.find("task.collision_planes"), std::string::npos) << check.err;
  EXPECT_NE(check.err.find("tasks/01-L1-M1.json"), std::string::npos) << check.err;
  // Outside a run folder the same file passes: nothing tells its task from another.
  const std::string loose = write("loose.demo", forged(widen, true));
  EXPECT_EQ(run_sensei("replay --check " + loose).exit_code, 0);

  const std::string cut = write("run/demos/03-L1-M1.demo", forged(widen, false));
  write("run/tasks/03-L1-M1.json", task);
  const RunResult repair = run_sensei("demos repair " + cut);
  EXPECT_EQ(repair.exit_code, 3) << repair.out << repair.err;
  EXPECT_NE(repair.err.find("task.collision_planes"), std::string::npos) << repair.err;
}

// `demos show` of a file that is no recording says what is wrong and does not send the user to
// `demos repair`, which cannot make it one.
TEST_F(DemoHeaderTest, ShowOfANonRecordingDoesNotSuggestRepair) {
  // Without a last newline, a one-line file looked like a recording cut by a kill.
  for (const std::string& bytes :
       {std::string("{}\n"), std::string("hello"), std::string("\x89PNG\r"),
        std::string("{\"format\":\"sensei-task\""), std::string("{\"format\":\"sensei-task\"}")}) {
    const std::string file = write("not-a-demo.demo", bytes);
    const RunResult r = run_sensei("demos show " + file);
    EXPECT_EQ(r.exit_code, 3) << bytes << r.err;
    EXPECT_NE(r.err.find(file), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("repair"), std::string::npos) << r.err;
    EXPECT_EQ(run_sensei("demos repair " + file).exit_code, 3);
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
}

}  // namespace
}  // namespace sensei::testing
