// Hostile and clumsy inputs and outputs, as a user's shell produces them: a disk that fills
// (RLIMIT_FSIZE, set by `ulimit -f` with SIGXFSZ ignored, so writes fail with EFBIG as on a full
// disk), symbolic links at outputs, JSON nested 100,000 deep, FIFOs and devices as inputs.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "run_sensei.hpp"

namespace {

namespace fs = std::filesystem;
using sensei::testing::RunResult;
using sensei::testing::scratch;
using sensei::testing::slurp;

RunResult run_with_env(const std::string& args, const std::string& env = "") {
  return sensei::testing::run_sensei(args, SENSEI_BINARY, ".", env);
}

// A shell prefix limiting the files the command writes to `kilobytes`.
std::string disk_of(int kilobytes) {
  return "trap '' XFSZ; ulimit -f " + std::to_string(2 * kilobytes) + ";";
}

// Every entry of `dir` (names), to see that nothing was left behind.
std::string listing(const std::string& dir) {
  std::string out;
  for (const auto& e : fs::directory_iterator(dir)) out += e.path().filename().string() + " ";
  return out;
}

TEST(FullDisk, ARecordingKeepsItsCompleteRecordsAndSaysWhereItStopped) {
  const std::string dir = scratch() + "/full-record";
  fs::create_directories(dir);
  const std::string out = dir + "/x.demo";
  const RunResult r = run_with_env(
      "record cube6 --task cube6-L1-M1 --input script:cube6-L1-M1 --out " + out, disk_of(16));
  EXPECT_NE(r.exit_code, 0) << r.out;
  EXPECT_NE(r.err.find("write failed"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("complete records"), std::string::npos) << r.err;
  EXPECT_EQ(r.out.find("finished"), std::string::npos) << r.out;
  ASSERT_TRUE(fs::exists(out));
  // Every line is a whole record: the file is an exact prefix, which repair ends.
  std::istringstream lines(slurp(out));
  std::string line;
  int records = 0;
  while (std::getline(lines, line)) {
    EXPECT_NO_THROW(nlohmann::json::parse(line)) << "line " << records + 1;
    ++records;
  }
  EXPECT_GT(records, 10);
  EXPECT_EQ(slurp(out).back(), '\n');
  const RunResult repaired = run_with_env("demos repair " + out);
  ASSERT_EQ(repaired.exit_code, 0) << repaired.err;
  const RunResult check = run_with_env("replay --check " + out);
  EXPECT_EQ(check.exit_code, 0) << check.err;
}

// A shell prefix running the command with a tmpfs of `bytes` mounted at `mount` (an empty
// folder), in a mount namespace of its own: the disk really fills (ENOSPC). Afterwards the
// tmpfs's files are copied to `save` and their names listed in `save`/listing.
std::string on_tmpfs(int bytes, const std::string& mount, const std::string& save) {
  return "unshare -m sh -c 'mount -t tmpfs -o size=" + std::to_string(bytes) + " tmpfs " + mount +
         " && \"$0\" \"$@\"; rc=$?; ls -A " + mount + " > " + save + "/listing; cp -a " + mount +
         "/. " + save + "/; exit $rc'";
}

// Mounting needs root (CAP_SYS_ADMIN), which `./run.sh test` has on the machines it targets.
bool can_mount_tmpfs() {
  const std::string dir = scratch() + "/mount-probe";
  fs::create_directories(dir);
  return std::system(
             ("unshare -m sh -c 'mount -t tmpfs -o size=65536 tmpfs " + dir + "' >/dev/null 2>&1")
                 .c_str()) == 0;
}

TEST(FullDisk, OnARealSmallTmpfsRecordingsAndVideosFailLoudlyAndLoseNothing) {
  if (!can_mount_tmpfs()) GTEST_SKIP() << "cannot mount a tmpfs here (needs root)";
  const std::string mount = scratch() + "/tmpfs", save = scratch() + "/tmpfs-saved";
  fs::create_directories(mount);
  fs::create_directories(save);
  // A recording that needs about 60 KB, on 32 KB.
  const RunResult r = run_with_env(
      "record cube6 --task cube6-L1-M1 --input script:cube6-L1-M1 --out " + mount + "/x.demo",
      on_tmpfs(32768, mount, save));
  EXPECT_NE(r.exit_code, 0) << r.out;
  EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("complete records"), std::string::npos) << r.err;
  EXPECT_EQ(r.out.find("finished"), std::string::npos) << r.out;
  const std::string kept = save + "/x.demo";
  ASSERT_TRUE(fs::exists(kept)) << slurp(save + "/listing");
  EXPECT_EQ(slurp(kept).back(), '\n');  // cut back to its last complete record
  ASSERT_EQ(run_with_env("demos repair " + kept).exit_code, 0);
  EXPECT_EQ(run_with_env("replay --check " + kept).exit_code, 0);
  // A video (20 KB when there is room) on 16 KB: refused, and nothing is left on the tmpfs.
  fs::remove_all(save);
  fs::create_directories(save);
  const RunResult video = run_with_env(
      "simulate cube6 --path cube6-face-push --video " + mount + "/v.mp4 --size 320x240",
      on_tmpfs(16384, mount, save));
  EXPECT_NE(video.exit_code, 0) << video.out;
  EXPECT_NE(video.err.find("v.mp4"), std::string::npos) << video.err;
  EXPECT_EQ(slurp(save + "/listing"), "");
  // A picture on 8 KB: the same.
  const RunResult png = run_with_env("scene render cube6 --out " + mount + "/r.png --size 800x600",
                                     on_tmpfs(8192, mount, save));
  EXPECT_NE(png.exit_code, 0);
  EXPECT_NE(png.err.find("r.png"), std::string::npos) << png.err;
  EXPECT_EQ(slurp(save + "/listing"), "");
}

TEST(FullDisk, AtomicOutputsAndVideosFailWithoutLeavingAnythingBehind) {
  const std::string dir = scratch() + "/full-out";
  fs::create_directories(dir);
  const RunResult png =
      run_with_env("scene render cube6 --out " + dir + "/r.png --size 800x600", disk_of(8));
  EXPECT_NE(png.exit_code, 0);
  EXPECT_NE(png.err.find("r.png"), std::string::npos) << png.err;
  const RunResult video =
      run_with_env("simulate cube6 --path cube6-face-push --video " + dir + "/v.mp4 --size 320x240",
                   disk_of(16));
  EXPECT_NE(video.exit_code, 0) << video.out;
  EXPECT_NE(video.err.find("v.mp4"), std::string::npos) << video.err;
  EXPECT_EQ(listing(dir), "");
  // With room, both are written.
  EXPECT_EQ(run_with_env("scene render cube6 --out " + dir + "/r.png --size 320x240").exit_code, 0);
  EXPECT_TRUE(fs::exists(dir + "/r.png"));
}

TEST(Outputs, SymbolicLinksAtAnOutputOrItsTemporaryAreNeverFollowed) {
  const std::string dir = scratch() + "/links";
  fs::create_directories(dir);
  const std::string precious = dir + "/precious.txt";
  std::ofstream(precious) << "keep me\n";
  fs::create_symlink(precious, dir + "/link.demo");
  const RunResult forced = run_with_env(
      "record cube6 --task cube6-L1-M1 --input script:cube6-L1-M1 --force "
      "--out " +
      dir + "/link.demo");
  EXPECT_NE(forced.exit_code, 0);
  EXPECT_NE(forced.err.find("symbolic link"), std::string::npos) << forced.err;
  fs::create_symlink(dir + "/nowhere.txt", dir + "/dangling.demo");
  EXPECT_NE(run_with_env("record cube6 --task cube6-L1-M1 --input script:cube6-L1-M1 --out " + dir +
                         "/dangling.demo")
                .exit_code,
            0);
  EXPECT_FALSE(fs::exists(dir + "/nowhere.txt"));
  // A link planted at OUT.tmp is removed, not written through.
  fs::create_symlink(precious, dir + "/r.png.tmp");
  ASSERT_EQ(run_with_env("scene render cube6 --out " + dir + "/r.png --size 160x120").exit_code, 0);
  EXPECT_EQ(slurp(precious), "keep me\n");
  EXPECT_FALSE(fs::is_symlink(dir + "/r.png"));
  // A link at OUT itself is not replaced.
  const RunResult at_out =
      run_with_env("scene render cube6 --out " + dir + "/link.demo --size 160x120");
  EXPECT_NE(at_out.exit_code, 0);
  EXPECT_EQ(slurp(precious), "keep me\n");
}

TEST(Inputs, DeepJsonFifosAndDevicesGetOneLineErrors) {
  const std::string dir = scratch() + "/inputs";
  fs::create_directories(dir);
  const std::string deep = dir + "/deep.json";
  std::ofstream(deep) << std::string(100000, '[') << std::string(100000, ']');
  const RunResult r = run_with_env("scene info " + deep);
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("nested deeper than 64 levels"), std::string::npos) << r.err;
  EXPECT_LT(r.err.size(), 300u);
  // A demonstration header nested too deep.
  const std::string demo = dir + "/deep.demo";
  std::ofstream(demo) << "{\"format\": \"sensei-demo\", \"task\": " << std::string(100000, '[')
                      << std::string(100000, ']') << "}\n";
  const RunResult d = run_with_env("replay --check " + demo);
  EXPECT_EQ(d.exit_code, 3);
  EXPECT_NE(d.err.find("nested deeper"), std::string::npos) << d.err;
  // Devices and FIFOs are not read (they would never end, or block).
  const RunResult zero = run_with_env("replay /dev/zero");
  EXPECT_EQ(zero.exit_code, 3);
  EXPECT_NE(zero.err.find("regular file"), std::string::npos) << zero.err;
  const std::string fifo = dir + "/fifo.csv";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const RunResult f = run_with_env("scene cost cube6 --path " + fifo, "timeout 20");
  EXPECT_EQ(f.exit_code, 3);
  EXPECT_NE(f.err.find("regular file"), std::string::npos) << f.err;
}

TEST(Inputs, HugeSpeedsAreRefusedAndLearnNeverReplacesItsInput) {
  const std::string dir = scratch() + "/speeds";
  fs::create_directories(dir);
  const std::string good = dir + "/good.demo";
  ASSERT_EQ(run_with_env("record cube6 --task cube6-L1-M1 --input script:cube6-L1-M1 --out " + good)
                .exit_code,
            0);
  const std::string header = slurp(good).substr(0, slurp(good).find('\n') + 1);
  const std::string fast = dir + "/fast.demo";
  std::ofstream(fast) << header << R"({"s":0,"c":[-1e6,-1e6,0,0,0,0],"e":0,"p":[0,0,0,1,0,0,0]})"
                      << "\n";
  const RunResult r = run_with_env("replay --check " + fast, "timeout 20");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find("above the limit of 10"), std::string::npos) << r.err;
  const std::string before = slurp(good);
  const RunResult same = run_with_env("learn " + good + " --samples 5 --out " + good);
  EXPECT_EQ(same.exit_code, 3);
  EXPECT_NE(same.err.find("is the same file as the input"), std::string::npos) << same.err;
  EXPECT_EQ(slurp(good), before);
  // Flags: not-a-number and overflowing sizes are refused before any work.
  const RunResult nan = run_with_env(
      "plan cube6 --task cube6-L1-M1 --sensitivities truth --time nan --out " + dir + "/p.csv");
  EXPECT_EQ(nan.exit_code, 2);
  EXPECT_NE(nan.err.find("--time"), std::string::npos) << nan.err;
  const RunResult size = run_with_env("simulate cube6 --path cube6-face-push --video " + dir +
                                      "/v.mp4 --size 4294967312x16");
  EXPECT_EQ(size.exit_code, 2);
  EXPECT_NE(size.err.find("16..4096"), std::string::npos) << size.err;
  // A size too large for a video is refused while parsing, not after the planning it follows.
  const RunResult huge =
      run_with_env("plan cube6 --task cube6-L1-M1 --sensitivities truth --time 30 --out " + dir +
                   "/p.csv --video " + dir + "/p.mp4 --size 100000x100000");
  EXPECT_EQ(huge.exit_code, 2);
  EXPECT_NE(huge.err.find("--size"), std::string::npos) << huge.err;
  EXPECT_FALSE(fs::exists(dir + "/p.csv"));
  // A header-only recording, and an end record that lies about the target, fail the check.
  const std::string header_only = dir + "/header.demo";
  std::ofstream(header_only) << header;
  const RunResult h = run_with_env("replay --check " + header_only);
  EXPECT_EQ(h.exit_code, 4);
  EXPECT_NE(h.err.find("no end record"), std::string::npos) << h.err;
  std::string lie = slurp(good);
  const std::size_t at = lie.find("\"reached\":true");
  if (at != std::string::npos) {
    lie.replace(at, 14, "\"reached\":false");
    const std::string lying = dir + "/lying.demo";
    std::ofstream(lying) << lie;
    const RunResult l = run_with_env("replay --check " + lying);
    EXPECT_EQ(l.exit_code, 4);
    EXPECT_NE(l.err.find("reached"), std::string::npos) << l.err;
  }
}

TEST(Recordings, ReplayAndRepairAgreeOnEveryTailAndListShowsOddHeaders) {
  const std::string dir = scratch() + "/tails";
  fs::create_directories(dir);
  const std::string good = dir + "/good.demo";
  ASSERT_EQ(run_with_env("record cube6 --task cube6-L1-M1 --input script:cube6-L1-M1 --out " + good)
                .exit_code,
            0);
  const std::string text = slurp(good);
  // A kill right before a step record's newline: the record is whole, repair keeps it.
  const std::size_t end = text.rfind("{\"end\"");
  ASSERT_NE(end, std::string::npos);
  const std::string cut = dir + "/cut.demo";
  std::ofstream(cut) << text.substr(0, end - 1);  // without the last step's newline
  const RunResult repaired = run_with_env("demos repair " + cut);
  ASSERT_EQ(repaired.exit_code, 0) << repaired.err;
  EXPECT_EQ(run_with_env("replay --check " + cut).exit_code, 0);
  // Bytes after a complete recording's end record: both refuse, naming the line.
  const std::string garbage = dir + "/garbage.demo";
  std::ofstream(garbage) << text << "garbage";
  const RunResult replay = run_with_env("replay " + garbage),
                  repair = run_with_env("demos repair " + garbage);
  EXPECT_EQ(replay.exit_code, 3);
  EXPECT_EQ(repair.exit_code, 3);
  EXPECT_NE(replay.err.find("after the end record"), std::string::npos) << replay.err;
  EXPECT_NE(repair.err.find("after the end record"), std::string::npos) << repair.err;
  // A header whose task name is a number: listed, and refused by replay naming the field.
  nlohmann::json header = nlohmann::json::parse(text.substr(0, text.find('\n')));
  header["task"]["name"] = 5;
  const std::string odd = dir + "/odd.demo";
  std::ofstream(odd) << header.dump() << text.substr(text.find('\n'));
  fs::remove(cut);
  fs::remove(garbage);
  const RunResult list = run_with_env("demos list " + dir);
  EXPECT_EQ(list.exit_code, 0) << list.err;
  EXPECT_NE(list.out.find("odd.demo"), std::string::npos) << list.out;
  const RunResult refused = run_with_env("replay " + odd);
  EXPECT_EQ(refused.exit_code, 3);
  EXPECT_NE(refused.err.find("task: name"), std::string::npos) << refused.err;
}

// `text` (a recording) with its end record replaced by `end`, signed as the recorder signs it:
// what a careful forger writes.
std::string with_signed_end(const std::string& text, nlohmann::json end) {
  const std::string before = text.substr(0, text.rfind("{\"end\""));
  end.erase("checksum");
  std::uint64_t hash = 1469598103934665603ull;
  for (unsigned char c : before + nlohmann::json{{"end", end}}.dump()) {
    hash ^= c;
    hash *= 1099511628211ull;
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(hash));
  end["checksum"] = hex;
  return before + nlohmann::json{{"end", end}}.dump() + "\n";
}

TEST(Recordings, EditsAfterRecordingFailTheCheckAndLearnRefusesThem) {
  const std::string dir = scratch() + "/edits";
  fs::create_directories(dir);
  const std::string good = dir + "/good.demo";
  ASSERT_EQ(run_with_env("record cube6 --task cube6-L1-M1 --input script:cube6-L1-M1 --out " + good)
                .exit_code,
            0);
  ASSERT_EQ(run_with_env("replay --check " + good).exit_code, 0);
  const std::string text = slurp(good);
  const std::pair<std::string, std::string> edits[] = {
      {"\"status\":\"finished\"", "\"status\":\"discarded\""},
      {"\"reached\":true", "\"reached\":false"},
      {"\"steps\":258", "\"steps\":257"},
      {"\"pair\":[\"L1\",\"M1\"]", "\"pair\":[\"M1\",\"L1\"]"},
      {"\"time_step\":0.016666666666666666", "\"time_step\":0.01666666666666667"}};
  for (const auto& [from, to] : edits) {
    std::string edited = text;
    const std::size_t at = edited.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    edited.replace(at, from.size(), to);
    const std::string file = dir + "/edited.demo";
    std::ofstream(file) << edited;
    const RunResult check = run_with_env("replay --check " + file);
    EXPECT_EQ(check.exit_code, 4) << to << "\n" << check.out << check.err;
    EXPECT_NE(check.out.find("checksum does not match"), std::string::npos) << to << check.out;
    if (to.find("finished") != std::string::npos || to.find("discarded") != std::string::npos)
      continue;
    const RunResult learn = run_with_env("learn " + file + " --out " + dir + "/s.json");
    EXPECT_EQ(learn.exit_code, 3) << to << learn.err;
    EXPECT_NE(learn.err.find("end.checksum"), std::string::npos) << learn.err;
    EXPECT_FALSE(fs::exists(dir + "/s.json"));
  }
  // A discarded take relabelled "finished" and signed again: the take itself says otherwise.
  const std::string script = dir + "/discard.json";
  std::ofstream(script) << R"({"format": "sensei-input-script", "version": 1, "commands": [
      {"duration": 1.0, "velocity": [-0.07, -0.07, 0.0]}, {"event": "discard"}]})";
  const std::string discarded = dir + "/discarded.demo";
  ASSERT_EQ(run_with_env("record cube6 --task cube6-L1-M1 --input script:" + script + " --out " +
                         discarded)
                .exit_code,
            0);
  const std::string taken = slurp(discarded);
  nlohmann::json end = nlohmann::json::parse(taken.substr(taken.rfind("{\"end\"")))["end"];
  ASSERT_EQ(end["status"], "discarded");
  end["status"] = "finished";
  const std::string relabelled = dir + "/relabelled.demo";
  std::ofstream(relabelled) << with_signed_end(taken, end);
  const RunResult check = run_with_env("replay --check " + relabelled);
  EXPECT_EQ(check.exit_code, 4) << check.out << check.err;
  EXPECT_EQ(check.out.find("checksum"), std::string::npos) << check.out;  // signed again
  EXPECT_NE(check.out.find("it was discarded"), std::string::npos) << check.out;
  // The same signing of the untouched end record is the recorder's own: the check passes.
  const std::string resigned = dir + "/resigned.demo";
  std::ofstream(resigned) << with_signed_end(
      text, nlohmann::json::parse(text.substr(text.rfind("{\"end\"")))["end"]);
  EXPECT_EQ(slurp(resigned), text);
}

// A scene of one object has no pair to ask about: the main job says so in words, not with the
// placeholder of an empty list of recordings.
TEST(Scenes, AOneObjectSceneSaysThereIsNoPairToAskAbout) {
  nlohmann::json scene =
      nlohmann::json::parse(slurp(sensei::testing::asset_path("scenes/cube6.json")));
  scene["objects"] = nlohmann::json::array({scene["objects"][0]});
  scene["name"] = "one";
  const std::string dir = scratch() + "/one-object";
  fs::create_directories(dir);
  std::ofstream(dir + "/one.json") << scene.dump(2);
  const RunResult r = run_with_env("demo " + dir + "/one.json --out " + dir + "/run");
  EXPECT_NE(r.err.find("no demonstration to learn from (the scene has no adjacent pair"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("DEMO:"), std::string::npos) << r.err;
}

// A recording still being written holds its write lock: `demos repair` (which would end it as
// "interrupted" under the recorder) and a second recorder with --force are refused, naming the
// writer's process; once the lock is gone, the repair goes ahead.
TEST(Recording, AFileStillBeingRecordedIsNeitherRepairedNorReplaced) {
  const std::string dir = scratch() + "/in-use";
  fs::create_directories(dir);
  const std::string demo = dir + "/take.demo";
  ASSERT_EQ(run_with_env("record cube6 --task cube6-L1-M1 --input script:cube6-L1-M1 --out " + demo)
                .exit_code,
            0);
  std::string text = slurp(demo);
  text.resize(text.rfind('\n', text.size() - 2) + 1);  // the end record gone: interrupted
  std::ofstream(demo, std::ios::trunc) << text;
  const int fd = ::open(demo.c_str(), O_WRONLY);
  ASSERT_GE(fd, 0);
  struct flock lock {};
  lock.l_type = F_WRLCK;
  lock.l_whence = SEEK_SET;
  ASSERT_EQ(::fcntl(fd, F_SETLK, &lock), 0);
  const std::string pid = std::to_string(::getpid());
  RunResult r = run_with_env("demos repair " + demo);
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("is still being recorded by process " + pid), std::string::npos) << r.err;
  r = run_with_env("record cube6 --task cube6-L1-M1 --input script:cube6-L1-M1 --force --out " +
                   demo);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("is being recorded by process " + pid), std::string::npos) << r.err;
  EXPECT_EQ(slurp(demo), text);
  ::close(fd);  // the recorder is gone
  r = run_with_env("demos repair " + demo);
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

// A header edited after the recording (its simulation settings, which the replay takes from the
// scene) is no longer trusted: `replay --check` names the field, and `demos repair` of the same
// file without its end record refuses it instead of writing "identical, bit for bit".
TEST(Recording, AnEditedHeaderIsNeitherCheckedNorRepairedAsTheScenes) {
  const std::string dir = scratch() + "/edited-header";
  fs::create_directories(dir);
  const std::string demo = dir + "/take.demo";
  ASSERT_EQ(run_with_env("record cube6 --task cube6-L1-M1 --input script:cube6-L1-M1 --out " + demo)
                .exit_code,
            0);
  const std::string text = slurp(demo);
  const std::size_t first = text.find('\n');
  for (const auto& [field, edit] :
       std::vector<std::pair<std::string, std::function<void(nlohmann::json&)>>>{
           {"simulation.stiffness", [](nlohmann::json& h) { h["simulation"]["stiffness"] = 0.9; }},
           {"simulation.node_spacing",
            [](nlohmann::json& h) { h["simulation"]["node_spacing"] = 0.04; }}}) {
    nlohmann::json header = nlohmann::json::parse(text.substr(0, first));
    edit(header);
    const std::string edited = header.dump() + text.substr(first);
    std::ofstream(demo, std::ios::trunc) << edited;
    const RunResult check = run_with_env("replay --check " + demo);
    EXPECT_EQ(check.exit_code, 4) << field << "\n" << check.out << check.err;
    EXPECT_NE((check.out + check.err).find(field), std::string::npos) << check.out << check.err;
    std::string cut = edited;
    cut.resize(cut.rfind('\n', cut.size() - 2) + 1);
    std::ofstream(demo, std::ios::trunc) << cut;
    const RunResult repair = run_with_env("demos repair " + demo);
    EXPECT_EQ(repair.exit_code, 3) << field << "\n" << repair.err;
    EXPECT_NE(repair.err.find("not repaired"), std::string::npos) << repair.err;
    EXPECT_EQ(slurp(demo), cut);
  }
}

}  // namespace
