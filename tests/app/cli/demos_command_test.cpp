// `sensei demos list|show|repair` on real recordings: a table, the details, and recovery of cut,
// corrupt and foreign files with one-line errors.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "run_sensei.hpp"

namespace sensei::testing {
namespace {

class DemosTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = scratch() + "/demos";
    std::filesystem::create_directories(dir_);
    const RunResult r = run_sensei(
        "record cube6 --task cube6-L1-M1 --input script:cube6-L1-M1 --out " + dir_ + "/full.demo");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    full_ = slurp(dir_ + "/full.demo");
  }
  static void write(const std::string& name, const std::string& bytes) {
    std::ofstream(dir_ + "/" + name, std::ios::binary) << bytes;
  }
  static inline std::string dir_, full_;
};

TEST_F(DemosTest, RepairRecoversACutRecordingThatThenReplaysBitForBit) {
  // Cut in the middle of a step record, as a kill would.
  // Cut inside a record, 5 bytes before a line's end, wherever the recording's lines fall.
  const std::size_t cut = full_.find('\n', full_.size() / 2) - 5;
  ASSERT_NE(full_[cut - 1], '\n');
  write("cut.demo", full_.substr(0, cut));
  const RunResult replay_cut = run_sensei("replay " + dir_ + "/cut.demo");
  EXPECT_EQ(replay_cut.exit_code, 3);
  EXPECT_NE(replay_cut.err.find("demos repair"), std::string::npos) << replay_cut.err;

  const RunResult r = run_sensei("demos repair " + dir_ + "/cut.demo --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "interrupted");
  EXPECT_FALSE(j["was_complete"].get<bool>());
  EXPECT_GT(j["dropped_bytes"].get<int>(), 0);
  const std::string repaired = slurp(dir_ + "/cut.demo");
  // Everything before the cut record is kept byte for byte.
  const std::size_t kept = full_.rfind('\n', cut - 1) + 1;
  EXPECT_EQ(repaired.substr(0, kept), full_.substr(0, kept));
  EXPECT_NE(repaired.find("\"status\":\"interrupted\""), std::string::npos);
  const RunResult check = run_sensei("replay " + dir_ + "/cut.demo --check");
  EXPECT_EQ(check.exit_code, 0) << check.err;

  // A complete file is left alone.
  write("whole.demo", full_);
  const RunResult again = run_sensei("demos repair " + dir_ + "/whole.demo");
  EXPECT_EQ(again.exit_code, 0);
  EXPECT_NE(again.out.find("nothing to repair"), std::string::npos);
  EXPECT_EQ(slurp(dir_ + "/whole.demo"), full_);
}

TEST_F(DemosTest, RepairRefusesCorruptionAndSaysWhere) {
  // A tampered pose in the middle: not an interruption, so no repair.
  std::string tampered = full_.substr(0, full_.size() / 2);
  tampered = tampered.substr(0, tampered.rfind('\n') + 1);
  const std::size_t at = tampered.find("\"p\":[", tampered.size() / 2) + 5;
  tampered.replace(at, 1, tampered[at] == '0' ? "1" : "0");
  write("tampered.demo", tampered);
  const RunResult r =
      run_sensei("demos repair " + dir_ + "/tampered.demo --out " + dir_ + "/never.demo");
  EXPECT_EQ(r.exit_code, 3) << r.out;
  EXPECT_NE(r.err.find("tampered.demo: line "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("corrupt"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir_ + "/never.demo"));

  write("garbage.demo", "not json\n");
  const RunResult g = run_sensei("demos repair " + dir_ + "/garbage.demo");
  EXPECT_EQ(g.exit_code, 3);
  EXPECT_NE(g.err.find("garbage.demo: line 1: invalid JSON record"), std::string::npos) << g.err;

  write("header.demo", full_.substr(0, 40));
  const RunResult h = run_sensei("demos repair " + dir_ + "/header.demo");
  EXPECT_EQ(h.exit_code, 3);
  EXPECT_NE(h.err.find("header was cut off"), std::string::npos) << h.err;
  // Another scene: named, refused.
  const RunResult s = run_sensei("demos repair " + dir_ + "/tampered.demo --scene planar5");
  EXPECT_EQ(s.exit_code, 3);
  EXPECT_NE(s.err.find("scene_hash"), std::string::npos) << s.err;
}

TEST_F(DemosTest, AnIntegerFieldThatIsNotAnIntegerIsRefusedNamingTheField) {
  // 1e300 where the step index, the event flags or the version belong: converting it to int
  // would be undefined, so the reader must refuse it as a malformed field.
  const std::size_t second_line = full_.find('\n') + 1;
  const std::size_t third_line = full_.find('\n', second_line) + 1;
  const std::string header = full_.substr(0, second_line);
  const std::string step = full_.substr(second_line, third_line - second_line);
  struct Case {
    std::string name, bytes, field;
  };
  auto replaced = [](std::string text, const std::string& from, const std::string& to) {
    const std::size_t at = text.rfind(from);  // the header's own version comes after the task's
    EXPECT_NE(at, std::string::npos) << from;
    return text.replace(at, from.size(), to);
  };
  const Case cases[] = {
      {"step_index.demo", header + replaced(step, "\"s\":0", "\"s\":1e300"), "line 2: s"},
      {"flags.demo", header + replaced(step, "\"e\":0", "\"e\":-1e300"), "line 2: e"},
      {"version.demo", replaced(header, "\"version\":1", "\"version\":1e300") + step,
       "line 1: version"},
  };
  for (const Case& c : cases) {
    write(c.name, c.bytes);
    const RunResult r = run_sensei("demos show " + dir_ + "/" + c.name);
    EXPECT_EQ(r.exit_code, 3) << c.name << r.out;
    EXPECT_NE(r.err.find(c.name + ": " + c.field + ": expected an integer"), std::string::npos)
        << r.err;
  }
}

TEST(Recording, ATaskWhoseAxesReadBackDifferentlyStillReplaysBitForBit) {
  // Reading a task normalises its axis and normals, so the task as given and as written to the
  // recording can differ in the last bits; the recorder must simulate the one a replay reads.
  auto task = nlohmann::json::parse(slurp(asset_path("tasks/cube6-L1-M1.json")));
  task["name"] = "awkward";
  task["start"]["axis"] = {-0.3, -0.29999999999999993, 0.0012345678901234567};
  task["collision_planes"][0]["normal"] = {1.234567e-7, 9.87e-8, -0.3333333333333333};
  const std::string dir = scratch() + "/awkward";
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/task.json") << task.dump();
  const RunResult r = run_sensei("record cube6 --task " + dir + "/task.json --input " +
                                 "script:cube6-L1-M1 --out " + dir + "/a.demo");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const RunResult check = run_sensei("replay " + dir + "/a.demo --check");
  EXPECT_EQ(check.exit_code, 0) << check.out << check.err;
}

TEST_F(DemosTest, ListAndShowDescribeEveryFile) {
  const std::string list_dir = dir_ + "/list";
  std::filesystem::create_directories(list_dir);
  std::ofstream(list_dir + "/a.demo", std::ios::binary) << full_;
  // Cut inside a record (5 bytes before a line's end), wherever the recording's lines fall: a cut
  // on a line's end would be a clean, incomplete prefix instead.
  const std::size_t cut = full_.find('\n', full_.size() / 3) - 5;
  std::ofstream(list_dir + "/b.demo", std::ios::binary) << full_.substr(0, cut);
  std::ofstream(list_dir + "/c.demo", std::ios::binary) << "{}\n";
  std::ofstream(list_dir + "/notes.txt") << "ignored";
  const RunResult r = run_sensei("demos list " + list_dir + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto rows = nlohmann::json::parse(r.out)["demonstrations"];
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0]["status"], "finished");
  EXPECT_EQ(rows[0]["task"], "cube6-L1-M1");
  EXPECT_EQ(rows[0]["pair"], nlohmann::json({"L1", "M1"}));
  EXPECT_TRUE(rows[0]["reached"].get<bool>());
  EXPECT_GT(rows[0]["sim_features"]["L1"].get<double>(), 0);
  EXPECT_EQ(rows[1]["status"], "truncated");
  EXPECT_EQ(rows[2]["status"], "unreadable");

  const RunResult table = run_sensei("demos list " + list_dir);
  ASSERT_EQ(table.exit_code, 0);
  EXPECT_NE(table.out.find("cube6-L1-M1"), std::string::npos);
  EXPECT_NE(table.out.find("3 demonstrations"), std::string::npos) << table.out;
  // The table says whether each take reached its target.
  EXPECT_NE(table.out.find(" target "), std::string::npos) << table.out;
  const std::size_t a_row = table.out.find("a.demo");
  ASSERT_NE(a_row, std::string::npos);
  const std::string a_line = table.out.substr(a_row, table.out.find('\n', a_row) - a_row);
  EXPECT_NE(a_line.find(" reached "), std::string::npos) << a_line;

  const RunResult show = run_sensei("demos show " + list_dir + "/a.demo");
  ASSERT_EQ(show.exit_code, 0) << show.err;
  EXPECT_NE(show.out.find("target reached"), std::string::npos) << show.out;
  EXPECT_NE(show.out.find("L1"), std::string::npos);
  const RunResult missing = run_sensei("demos list " + list_dir + "/nope");
  EXPECT_EQ(missing.exit_code, 3);
  EXPECT_NE(missing.err.find("not a directory"), std::string::npos);
}

}  // namespace
}  // namespace sensei::testing

namespace sensei::testing {
namespace {

// A recording of the earlier cube6 (faces stopping 1 cm short of each other, scene hash
// 06d868ff55d3922c) must not replay against the closed cube: the scene hash names the version.
TEST(Recording, ARecordingOfTheOldCube6IsRefusedNamingTheSceneHash) {
  const std::string old_demo = std::string(SENSEI_TEST_DATA_DIR) + "/fuzz/corpus/demo/short.demo";
  for (const std::string command : {"replay --check ", "replay "}) {
    const RunResult r = run_sensei(command + old_demo);
    EXPECT_EQ(r.exit_code, 3) << command << r.out;
    EXPECT_NE(r.err.find("scene_hash"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("06d868ff55d3922c"), std::string::npos) << r.err;
  }
}

}  // namespace
}  // namespace sensei::testing
