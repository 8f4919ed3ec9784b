// The run record DIR/run.json: a re-run whose recordings were made with other settings is
// refused (one line: folder, setting, both values, the flags), a legacy folder's recordings are
// not reused unasked, and a re-run removes the earlier run's outputs it did not write again.
#include "sensei/app/pipeline/run_record.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "sensei/app/pipeline/run_settings.hpp"
#include "sensei/engine/error.hpp"

namespace sensei::app::pipeline {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string fresh_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("sensei-run-record-" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

// Written as the runs write their outputs: a temporary file renamed into place.
void write(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  const fs::path tmp = file.string() + ".tmp";
  std::ofstream(tmp) << text;
  fs::rename(tmp, file);
}

std::string read(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// An oracle run's start as `sensei active` makes it (without a scene file on disk).
RunStart oracle_start(const std::string& dir, double noise, int samples) {
  ActiveOptions o;
  o.expert = "oracle";
  o.out = dir;
  o.oracle_noise = noise;
  o.samples = samples;
  engine::Scene scene;
  scene.name = "two";
  RunStart start = active_run_start(o, dir + "/scene.json", scene);
  return start;
}

std::string refusal(const RunStart& start) {
  try {
    check_run_record(start);
  } catch (const engine::InputError& e) {
    return e.what();
  }
  return {};
}

const auto quiet = [](const std::string&) {};

TEST(RunRecord, AReRunWithOtherOracleSettingsIsRefusedNamingSettingValuesAndFlags) {
  const std::string dir = fresh_dir("refused");
  RunRecord first(oracle_start(dir, 0.0, 100));
  write(fs::path(dir) / "demos/01-A-B.demo", "{\"device\":\"script:x\"}\n");
  first.finish({}, quiet);
  const json record = json::parse(read(fs::path(dir) / "run.json"));
  EXPECT_EQ(record["format"], "sensei-run");
  EXPECT_EQ(record["command"], "active");
  EXPECT_TRUE(record["complete"].get<bool>());
  EXPECT_EQ(record["recording_settings"]["oracle_noise"], 0.0);
  EXPECT_EQ(record["result_settings"]["samples"], 100);
  EXPECT_FALSE(record["recording_settings"].contains("samples"));

  const std::string line = refusal(oracle_start(dir, 2.0, 100));
  ASSERT_FALSE(line.empty());
  EXPECT_EQ(line.find('\n'), std::string::npos) << line;
  for (const std::string& part :
       std::vector<std::string>{dir + "/run.json", "oracle_noise", "0.0", "2.0", "--oracle-noise",
                                "--reuse-recordings", "--fresh"})
    EXPECT_NE(line.find(part), std::string::npos) << part << " in " << line;
  // The folder is untouched by a refusal.
  EXPECT_EQ(json::parse(read(fs::path(dir) / "run.json")), record);

  // Another seed and another expert are refused too; a learning setting is not.
  RunStart seed = oracle_start(dir, 0.0, 100);
  seed.recording[1].value = 2;
  EXPECT_NE(refusal(seed).find("--seed"), std::string::npos);
  ActiveOptions person;
  person.expert = "person";
  person.out = dir;
  EXPECT_NE(refusal(active_run_start(person, dir + "/s.json", engine::Scene{})).find("--expert"),
            std::string::npos);
  EXPECT_EQ(refusal(oracle_start(dir, 0.0, 7)), "");

  // --fresh records again; --reuse-recordings reuses and the record says so.
  RunStart fresh = oracle_start(dir, 2.0, 100);
  fresh.fresh = true;
  EXPECT_EQ(refusal(fresh), "");
  RunStart reuse = oracle_start(dir, 2.0, 100);
  reuse.reuse_recordings = true;
  RunRecord allowed(reuse);
  const json reused = json::parse(read(fs::path(dir) / "run.json"));
  ASSERT_EQ(reused["reused_despite"].size(), 1u) << reused.dump();
  EXPECT_EQ(reused["reused_despite"][0]["setting"], "oracle_noise");
  EXPECT_EQ(reused["reused_despite"][0]["old"], 0.0);
  EXPECT_EQ(reused["reused_despite"][0]["new"], 2.0);
  EXPECT_TRUE(reused["reuse_recordings"].get<bool>());
}

TEST(RunRecord, AFolderOfRecordingsWithoutARecordIsNotReusedUnasked) {
  const std::string dir = fresh_dir("legacy");
  write(fs::path(dir) / "demos/01-A-B.demo", "{}\n");
  const std::string line = refusal(oracle_start(dir, 0.0, 100));
  EXPECT_NE(line.find("no run record"), std::string::npos) << line;
  EXPECT_NE(line.find("--reuse-recordings"), std::string::npos) << line;
  write(fs::path(dir) / "run.json", "{not json");
  EXPECT_NE(refusal(oracle_start(dir, 0.0, 100)).find("not a readable run record"),
            std::string::npos);
  RunStart reuse = oracle_start(dir, 0.0, 100);
  reuse.reuse_recordings = true;
  EXPECT_EQ(refusal(reuse), "");
  // Without recordings there is nothing to refuse.
  EXPECT_EQ(refusal(oracle_start(fresh_dir("empty"), 1.0, 100)), "");
}

TEST(RunRecord, AReRunRemovesTheEarlierRunsOutputsItDidNotWriteAgain) {
  const fs::path dir = fresh_dir("outputs");
  write(dir / "notes.txt", "the user's own file");
  // A user's file is older than the run.
  fs::last_write_time(dir / "notes.txt", fs::file_time_type::clock::now() - std::chrono::hours(1));
  {
    RunRecord first(oracle_start(dir.string(), 0.0, 100));
    write(dir / "plans/01.csv", "plan 1");
    write(dir / "plans/02.csv", "plan 2");
    write(dir / "demos/02-A-B.demo", "{\"device\":\"script:x\"}\n");
    write(dir / "demos/02-A-B.plan.csv", "oracle plan");
    write(dir / "demos/03-A-B.demo", "{\"device\":\"keyboard\"}\n");
    write(dir / "demos/04-A-B.demo", "{\"device\":\"script:y\"}\n");
    first.finish({}, quiet);
  }
  const json first = json::parse(read(dir / "run.json"));
  EXPECT_EQ(first["outputs"].size(), 6u) << first.dump();  // not notes.txt, not run.json

  // The second run writes plan 01 again, reuses recording 02 (and its plan), writes no 02
  // plan and no recording 03 or 04. It is interrupted first: nothing is removed, and the record
  // keeps the earlier outputs to check.
  {
    RunRecord interrupted(oracle_start(dir.string(), 0.0, 50));
    write(dir / "plans/01.csv", "plan 1, again");
  }
  EXPECT_TRUE(fs::exists(dir / "plans/02.csv"));
  EXPECT_EQ(json::parse(read(dir / "run.json"))["earlier_outputs"].size(), 6u);
  EXPECT_FALSE(json::parse(read(dir / "run.json"))["complete"].get<bool>());

  RunRecord second(oracle_start(dir.string(), 0.0, 50));
  write(dir / "plans/01.csv", "plan 1, again");
  const auto removed = second.finish(
      {(dir / "demos/02-A-B.demo").string(), (dir / "demos/02-A-B.plan.csv").string()}, quiet);
  EXPECT_TRUE(fs::exists(dir / "plans/01.csv"));
  EXPECT_FALSE(fs::exists(dir / "plans/02.csv"));
  EXPECT_TRUE(fs::exists(dir / "demos/02-A-B.demo"));
  EXPECT_TRUE(fs::exists(dir / "demos/02-A-B.plan.csv"));
  EXPECT_TRUE(fs::exists(dir / "demos/03-A-B.demo"));  // a person's take is never removed
  EXPECT_FALSE(fs::exists(dir / "demos/04-A-B.demo"));
  EXPECT_TRUE(fs::exists(dir / "notes.txt"));
  EXPECT_EQ(removed.size(), 2u);
  const json record = json::parse(read(dir / "run.json"));
  EXPECT_TRUE(record["complete"].get<bool>());
  EXPECT_FALSE(record.contains("earlier_outputs"));
  std::set<std::string> outputs;
  for (const auto& f : record["outputs"]) outputs.insert(f.get<std::string>());
  EXPECT_EQ(outputs, (std::set<std::string>{"plans/01.csv", "demos/02-A-B.demo",
                                            "demos/02-A-B.plan.csv", "demos/03-A-B.demo"}));
}

TEST(RunRecord, AnotherCommandsFolderIsRefusedUnlessFresh) {
  const std::string dir = fresh_dir("other-command");
  RunRecord first(oracle_start(dir, 0.0, 100));
  write(fs::path(dir) / "tasks/01-A-B.json", "{}\n");
  first.finish({}, quiet);
  RunStart demo = oracle_start(dir, 0.0, 100);
  demo.command = "demo";
  const std::string line = refusal(demo);
  EXPECT_EQ(line.find('\n'), std::string::npos) << line;
  for (const std::string& part : {dir + "/run.json", std::string("`sensei active`"),
                                  std::string("`sensei demo`"), std::string("another --out")})
    EXPECT_NE(line.find(part), std::string::npos) << part << " in " << line;
  EXPECT_TRUE(fs::exists(fs::path(dir) / "tasks/01-A-B.json"));
  demo.fresh = true;
  EXPECT_EQ(refusal(demo), "");
}

TEST(RunRecord, RemovedOutputsTakeTheFoldersTheyLeaveEmpty) {
  const fs::path dir = fresh_dir("empty-folders");
  RunRecord first(oracle_start(dir.string(), 0.0, 100));
  write(dir / "trials/3/plans/p.csv", "x\n");
  write(dir / "trials/keep.csv", "x\n");
  first.finish({}, quiet);
  RunRecord second(oracle_start(dir.string(), 0.0, 100));
  write(dir / "trials/keep.csv", "y\n");
  EXPECT_EQ(second.finish({}, quiet), std::vector<std::string>{"trials/3/plans/p.csv"});
  EXPECT_FALSE(fs::exists(dir / "trials/3"));
  EXPECT_TRUE(fs::exists(dir / "trials/keep.csv"));
}

TEST(RunRecord, ReusedFilesAreEachReusedRecordingWithItsCompanions) {
  const fs::path dir = fresh_dir("reused");
  for (const char* f :
       {"01-A-B.demo", "01-A-B.plan.csv", "01-A-B.input.json", "01-A-B-try2.demo", "02-A-C.demo"})
    write(dir / "demos" / f, "x");
  const json questions =
      json::array({{{"demo", (dir / "demos/01-A-B.demo").string()}, {"reused", true}},
                   {{"demo", (dir / "demos/02-A-C.demo").string()}, {"reused", false}}});
  std::set<std::string> names;
  for (const auto& f : reused_files(questions)) names.insert(fs::path(f).filename().string());
  EXPECT_EQ(names, (std::set<std::string>{"01-A-B.demo", "01-A-B.plan.csv", "01-A-B.input.json"}));
}

}  // namespace
}  // namespace sensei::app::pipeline
