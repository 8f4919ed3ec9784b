// Outputs that are inputs, and standard output that cannot be written: every command refuses to
// replace a file or folder it reads (same device and inode, any spelling, links included), and a
// command whose printed output did not reach standard output does not exit 0.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "run_sensei.hpp"

namespace {

using sensei::testing::run;

namespace fs = std::filesystem;
using sensei::testing::RunResult;
using sensei::testing::scratch;
using sensei::testing::slurp;

std::string listing_of(const std::string& dir) {
  std::string out;
  for (const auto& e : fs::directory_iterator(dir)) out += e.path().filename().string() + " ";
  return out;
}

// A fresh folder with a file `name` holding `content`; returns the file's path.
std::string input_file(const std::string& folder, const std::string& name,
                       const std::string& content) {
  const std::string dir = scratch() + "/" + folder;
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir + "/" + name) << content;
  return dir + "/" + name;
}

// The command is refused with exit 3 before it runs, naming the output and the input, and the
// input is left as it was.
void expect_refused(const std::string& args, const std::string& input, const std::string& flag) {
  const std::string before = slurp(input);
  const RunResult r = run(args);
  EXPECT_EQ(r.exit_code, 3) << args << "\n" << r.err;
  EXPECT_NE(r.err.find(flag), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("is the same file as the input"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "one line:\n" << r.err;
  EXPECT_EQ(slurp(input), before) << input << " was changed by: " << args;
}

TEST(OutputOverInput, AReplayVideoOverItsRecordingIsRefused) {
  const std::string demo = input_file("ooi-replay", "v.demo", "{\"not\": \"read\"}\n");
  expect_refused("replay " + demo + " --video " + demo, demo, "--video");
}

TEST(OutputOverInput, AComparePictureOverItsDemonstrationIsRefused) {
  const std::string demo = input_file("ooi-compare", "c.demo", "recording\n");
  std::ofstream(scratch() + "/ooi-compare/c.csv") << "x,y,z\n";
  expect_refused("compare " + demo + " " + scratch() + "/ooi-compare/c.csv --png " + demo, demo,
                 "--png");
}

TEST(OutputOverInput, APlanOverItsTaskOrItsSensitivitiesIsRefused) {
  const std::string task = input_file("ooi-plan", "t.json", "{}\n");
  expect_refused("plan cube6 --time 1 --sensitivities truth --task " + task + " --out " + task,
                 task, "--out");
  const std::string values = input_file("ooi-plan2", "s.json", "{}\n");
  expect_refused(
      "plan cube6 --time 1 --task cube6-L1-M1 --sensitivities " + values + " --out " + values,
      values, "--out");
}

TEST(OutputOverInput, ATaskOverItsSceneIsRefusedUnderAnySpellingOrLink) {
  const std::string scene = input_file("ooi-tasks", "scene.json",
                                       slurp(sensei::testing::asset_path("scenes/cube6.json")));
  const std::string dir = scratch() + "/ooi-tasks";
  expect_refused("tasks generate " + scene + " --pair L1,M1 --out " + scene, scene, "--out");
  expect_refused(
      "tasks generate " + scene + " --pair L1,M1 --out " + dir + "/../ooi-tasks/./scene.json",
      scene, "--out");
  fs::create_symlink(scene, dir + "/link.json");
  expect_refused("tasks generate " + scene + " --pair L1,M1 --out " + dir + "/link.json", scene,
                 "--out");
  fs::create_hard_link(scene, dir + "/hard.json");
  expect_refused("tasks generate " + dir + "/hard.json --pair L1,M1 --out " + scene, scene,
                 "--out");
}

TEST(OutputOverInput, AMergeIntoOneOfItsShardsIsRefused) {
  const std::string marker = input_file("ooi-merge/s0", "trials.json", "[]\n");
  fs::create_directories(scratch() + "/ooi-merge/s1");
  const std::string s0 = scratch() + "/ooi-merge/s0";
  expect_refused("experiment merge " + s0 + " " + scratch() + "/ooi-merge/s1 --out " + s0, marker,
                 "--out");
  EXPECT_TRUE(fs::exists(marker));
}

TEST(OutputOverInput, TwoOutputsAtOnePlaceAreRefused) {
  const std::string dir = scratch() + "/ooi-two";
  fs::create_directories(dir);
  const RunResult r =
      run("tasks generate cube6 --pair L1,M1 --out " + dir + "/t.json --png " + dir + "/./t.json");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("is also the output --out"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/t.json"));
}

// Output names and folders are checked before the work, not when it is done.
TEST(OutputPlace, AMissingFolderALongNameOrAFileAsRunFolderIsRefusedAtOnce) {
  const std::string dir = scratch() + "/place";
  fs::create_directories(dir);
  RunResult r = run("tasks generate cube6 --pair L1,M1 --out " + dir + "/missing/t.json");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("--out: the folder \"" + dir + "/missing\" does not exist"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("voxelising"), std::string::npos) << "the work started:\n" << r.err;
  r = run("plan cube6 --time 1 --sensitivities truth --task cube6-L1-M1 --out " + dir + "/" +
          std::string(251, 'p'));
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("is 251 bytes long; at most 250"), std::string::npos) << r.err;
  std::ofstream(dir + "/a-file") << "x";
  r = run("demo --out " + dir + "/a-file");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("exists and is not a folder"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(dir + "/a-file"), "x");
}

// The lock file of a run folder as docs/design.md gives it: TMPDIR/sensei-locks/run-H.lock, H
// the FNV-1a hash of the folder's absolute, weakly canonical path.
std::string lock_file_of(const std::string& dir) {
  const std::string path = fs::weakly_canonical(fs::absolute(dir)).string();
  std::uint64_t hash = 1469598103934665603ull;
  for (const unsigned char c : path) {
    hash ^= c;
    hash *= 1099511628211ull;
  }
  char name[40];
  std::snprintf(name, sizeof name, "run-%016llx.lock", static_cast<unsigned long long>(hash));
  fs::create_directories(fs::temp_directory_path() / "sensei-locks");
  return (fs::temp_directory_path() / "sensei-locks" / name).string();
}

// Two runs into one folder: the second is refused at once, naming the process writing it, and
// the folder is left as it was (a run refused for a bad option creates nothing either).
TEST(RunFolder, ASecondRunIntoAFolderInUseIsRefused) {
  const std::string dir = scratch() + "/in-use-run";
  fs::create_directories(dir);
  std::ofstream(dir + "/kept") << "x";
  const int fd = ::open(lock_file_of(dir).c_str(), O_RDWR | O_CREAT, 0666);
  ASSERT_GE(fd, 0);
  struct flock lock {};
  lock.l_type = F_WRLCK;
  lock.l_whence = SEEK_SET;
  ASSERT_EQ(::fcntl(fd, F_SETLK, &lock), 0);
  const std::string in_use = "is in use by process " + std::to_string(::getpid());
  for (const std::string& args :
       {"active cube6 --expert oracle --seed 2 --out " + dir, "demo --out " + dir + "/",
        "experiment active --trials 1 --out " + scratch() + "/./in-use-run"}) {
    const RunResult r = run(args);
    EXPECT_EQ(r.exit_code, 3) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(in_use), std::string::npos) << r.err;
  }
  EXPECT_EQ(listing_of(dir), "kept ");
  ::close(fd);
}

// `command > target` through the shell; the exit status.
int exit_status_writing_to(const std::string& args, const std::string& target) {
  const std::string command = "'" + std::string(SENSEI_BINARY) + "' " + args + " >" + target +
                              " 2>" + scratch() + "/stdout-err";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(StandardOutput, AFullDiskIsAnErrorForEveryCommandThatPrints) {
  const std::string folder = scratch() + "/listed";
  fs::create_directories(folder);
  for (const std::string& args :
       {std::string("scene info cube6 --json"),
        std::string("scene cost cube6 --path cube6-face-push --json"), "demos list " + folder}) {
    EXPECT_EQ(exit_status_writing_to(args, "/dev/null"), 0) << args;
    EXPECT_NE(exit_status_writing_to(args, "/dev/full"), 0) << args;
    const std::string err = slurp(scratch() + "/stdout-err");
    EXPECT_NE(err.find("standard output: No space left on device"), std::string::npos)
        << args << ": " << err;
  }
}

}  // namespace
