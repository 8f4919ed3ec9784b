// Runs the real `sensei` binary as a user would and checks output, JSON and exit codes.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "run_sensei.hpp"

namespace {

using sensei::testing::run_sensei;

using sensei::testing::RunResult;
using sensei::testing::scratch;
using sensei::testing::slurp;

std::string assets(const std::string& relative) {
  return sensei::testing::asset_path(relative);
}

TEST(Cli, VersionAndHelp) {
  const RunResult v = run_sensei("--version");
  EXPECT_EQ(v.exit_code, 0);
  EXPECT_NE(v.out.find("sensei 0."), std::string::npos) << v.out;
  const RunResult h = run_sensei("--help");
  EXPECT_EQ(h.exit_code, 0);
  EXPECT_NE(h.out.find("scene"), std::string::npos);
  EXPECT_NE(h.out.find("Exit codes"), std::string::npos);
  for (const std::string sub : {"scene --help", "scene info --help", "scene cost --help"}) {
    const RunResult s = run_sensei(sub);
    EXPECT_EQ(s.exit_code, 0) << sub;
    EXPECT_NE(s.out.find("Usage"), std::string::npos) << sub << ": " << s.out;
  }
}

TEST(Cli, SceneInfoJsonOnCube6) {
  const RunResult r = run_sensei("scene info cube6 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["objects"].size(), 6u);
  EXPECT_EQ(j["objects"][0]["name"], "L1");
  EXPECT_EQ(j["adjacency"].size(), 12u);
  for (const auto& pair : j["adjacency"]) {
    EXPECT_NE(pair[0].get<std::string>()[0], pair[1].get<std::string>()[0]);  // never opposite
  }
  EXPECT_DOUBLE_EQ(j["resolution"].get<double>(), 0.005);
}

TEST(Cli, SceneInfoOnPlanar5AndFromAFilePath) {
  const RunResult r = run_sensei("scene info " + assets("scenes/planar5.json") + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_GE(j["objects"].size(), 5u);
  EXPECT_EQ(j["probe"]["type"], "polygon");
  const RunResult text = run_sensei("scene info planar5");
  EXPECT_EQ(text.exit_code, 0);
  EXPECT_NE(text.out.find("adjacency"), std::string::npos);
}

// A scene whose object is a 15 cm cube mesh in millimetres, stretched 2x in y and moved.
TEST(Cli, SceneInfoListsEachMeshFileUnitScaleTrianglesAndBounds) {
  std::ostringstream obj;
  for (int i = 0; i < 8; ++i) {
    obj << "v " << (i & 1 ? 75 : -75) << " " << (i & 2 ? 75 : -75) << " " << (i & 4 ? 75 : -75)
        << "\n";
  }
  obj << "f 1 3 4\nf 1 4 2\nf 5 6 8\nf 5 8 7\nf 1 2 6\nf 1 6 5\n"
         "f 3 7 8\nf 3 8 4\nf 1 5 7\nf 1 7 3\nf 2 4 8\nf 2 8 6\n";
  std::ofstream(scratch() + "/organ.obj") << obj.str();
  const std::string scene = scratch() + "/mesh-scene.json";
  std::ofstream(scene) << R"({"format": "sensei-scene", "version": 1, "name": "meshes",
      "workspace": {"min": [-1, -1, -1], "max": [1, 1, 1]}, "voxel_size": 0.02,
      "probe": {"type": "cylinder", "radius": 0.01, "length": 0.3},
      "start": {"position": [0.5, 0, 0], "axis": [-1, 0, 0]},
      "objects": [{"name": "organ", "sensitivity": 1,
                   "shape": {"type": "mesh", "file": "organ.obj", "unit": "mm", "scale": [1, 2, 1]},
                   "pose": {"position": [0, 0.1, 0]}}]})";
  const RunResult r = run_sensei("scene info " + scene + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto& organ = j["objects"][0];
  EXPECT_EQ(organ["mesh"]["file"], scratch() + "/organ.obj");
  EXPECT_EQ(organ["mesh"]["unit"], "mm");
  EXPECT_EQ(organ["mesh"]["scale"], nlohmann::json({1.0, 2.0, 1.0}));
  EXPECT_EQ(organ["mesh"]["triangles"], 12);
  EXPECT_TRUE(organ["mesh"]["file_declared_unit_m"].is_null());
  const std::vector<double> min = organ["bounds"]["min"], max = organ["bounds"]["max"];
  EXPECT_NEAR(min[0], -0.075, 1e-12);
  EXPECT_NEAR(min[1], 0.1 - 0.15, 1e-12);
  EXPECT_NEAR(max[1], 0.1 + 0.15, 1e-12);
  EXPECT_NEAR(max[2], 0.075, 1e-12);
  EXPECT_TRUE(organ.contains("voxels"));  // the existing fields stay

  const RunResult text = run_sensei("scene info " + scene);
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("organ  " + scratch() +
                          "/organ.obj  unit mm, scale [1, 2, 1], 12 triangles, bounds "
                          "[-0.075, -0.05, -0.075] .. [0.075, 0.25, 0.075] m"),
            std::string::npos)
      << text.out;
}

// A 309-byte OFF whose header claims 3.5e12 vertices: refused from its header, within 2 GiB of
// address space, in one line naming the mesh file and the header field.
TEST(Cli, SceneInfoRefusesAMeshHeaderDeclaringMoreThanTheFileHolds) {
  std::string off = "OFF\n3500000000000 3500000000000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  off.resize(309, ' ');
  std::ofstream(scratch() + "/huge-header.off") << off;
  const std::string scene = scratch() + "/huge-header.json";
  std::ofstream(scene) << R"({"format": "sensei-scene", "version": 1, "name": "huge",
      "workspace": {"min": [-1, -1, -1], "max": [1, 1, 1]}, "voxel_size": 0.02,
      "probe": {"type": "cylinder", "radius": 0.01, "length": 0.3},
      "start": {"position": [0.5, 0, 0], "axis": [-1, 0, 0]},
      "objects": [{"name": "organ", "shape": {"type": "mesh", "file": "huge-header.off"}}]})";
#ifdef SENSEI_SANITIZED
  // AddressSanitizer reserves terabytes of shadow address space before main, which an
  // address-space limit forbids: its own resident-memory limit bounds the run instead.
  const std::string bound = "ASAN_OPTIONS=hard_rss_limit_mb=2048";
#else
  const std::string bound = "ulimit -v 2097152 &&";
#endif
  const RunResult r = run_sensei("scene info " + scene, SENSEI_BINARY, ".", bound);
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find(scene + ": objects[0].shape.file: " + scratch() +
                       "/huge-header.off: OFF header vertex count: declares 3500000000000 "
                       "vertices"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

TEST(Cli, SceneCostJsonHasFeaturesAndCost) {
  const RunResult r = run_sensei("scene cost cube6 --path cube6-face-push --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j["valid"].get<bool>());
  EXPECT_GT(j["features"]["L1"].get<double>(), 0.0);
  EXPECT_EQ(j["features"]["M1"].get<double>(), 0.0);
  EXPECT_NEAR(j["cost"].get<double>(), 0.2 * j["features"]["L1"].get<double>(), 1e-15);
}

TEST(Cli, PlanarPassagesCostAsDesigned) {
  // Under the ground truth the narrow low-sensitivity passage is cheaper; with uniform
  // sensitivities the wide one is (the seed's Sec. 5.3 situation).
  const std::string uniform = scratch() + "/uniform.json";
  std::ofstream(uniform) << R"({"format": "sensei-sensitivities", "version": 1, "sensitivities":
      {"O1": 1, "O2": 1, "O3": 1, "O4": 1, "O5": 1}})";
  auto cost = [&](const std::string& path, const std::string& extra) {
    const RunResult r = run_sensei("scene cost planar5 --path " + path + " --json " + extra);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return nlohmann::json::parse(r.out)["cost"].get<double>();
  };
  EXPECT_LT(cost("planar5-upper", ""), cost("planar5-lower", ""));
  EXPECT_GT(cost("planar5-upper", "--sensitivities " + uniform),
            cost("planar5-lower", "--sensitivities " + uniform));
}

TEST(Cli, BadCommandLineIsExitTwoWithOneLine) {
  for (const std::string args :
       {"", "scene", "scene info", "scene info cube6 --bogus", "nonsense", "scene cost cube6"}) {
    const RunResult r = run_sensei(args);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
    EXPECT_EQ(r.err.find("sensei: error: "), 0u) << args << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": " << r.err;
  }
}

// Every command checks its seed as text, so "-1" never wraps round into a huge unsigned seed;
// numbers such as "nan" are refused before any work starts.
TEST(Cli, NegativeSeedsAndNanNumbersAreRefusedByEveryCommand) {
  const std::string task = " cube6 --task cube6-M1-H1 --sensitivities truth";
  for (const std::string& args : std::vector<std::string>{
           "plan" + task + " --time 1 --out x.csv --seed -1",
           "benchmark cube6 --tasks cube6-M1-H1 --time 1 --out b --seed -1",
           "learn x.demo --out s.json --seed -1", "active --out a --seed -1",
           "demo --out d --seed -1", "experiment table1 --out e --seed -1",
           "tasks generate cube6 --pair L1,M1 --out t.json --seed -1",
           "active --out a --oracle-noise nan", "active --out a --plan-time nan"}) {
    const RunResult r = run_sensei(args);
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
    EXPECT_EQ(r.err.find("sensei: error: --"), 0u) << args << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << ": " << r.err;
  }
}

// A run checks its own options (a bad value that passes the flag's syntax) and names the option;
// the command reports it under its own flag or positional argument, exit 3, writing nothing.
TEST(Cli, OptionErrorsOfARunNameTheFlagOfTheCommand) {
  const std::string out = scratch() + "/option-errors";
  struct Case {
    std::string args, message;
  };
  for (const Case& c : std::vector<Case>{
           {"active cube6 --expert oracle --tie-relative 1.5 --out " + out,
            "sensei: error: --tie-relative: expected a fraction in [0, 1)\n"},
           {"active cube6 --expert wizard --out " + out,
            "sensei: error: --expert: expected oracle, person or interactive, got \"wizard\"\n"},
           {"demo no-such-scene --out " + out,
            "sensei: error: SCENE: \"no-such-scene\": no such file"},
           {"experiment table1 --scene no-such-scene --sensitivities truth --out " + out,
            "sensei: error: --scene: \"no-such-scene\": no such file"}}) {
    const RunResult r = run_sensei(c.args);
    EXPECT_EQ(r.exit_code, 3) << c.args << ": " << r.err;
    EXPECT_EQ(r.err.rfind(c.message, 0), 0u) << c.args << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << c.args << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << c.args;
  }
}

TEST(Cli, BadInputFileIsExitThreeNamingFileAndField) {
  const std::string bad = scratch() + "/bad-scene.json";
  std::ofstream(bad) << R"({"format": "sensei-scene", "version": 1, "name": "x"})";
  const RunResult r = run_sensei("scene info " + bad);
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_NE(r.err.find(bad + ": workspace: missing required field"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);

  const RunResult missing = run_sensei("scene info no-such-scene");
  EXPECT_EQ(missing.exit_code, 3);
  // The message lists every bundled scene, in name order.
  std::vector<std::string> bundled;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(SENSEI_ASSETS_DIR) + "/scenes")) {
    if (entry.path().extension() == ".json") bundled.push_back(entry.path().stem().string());
  }
  std::sort(bundled.begin(), bundled.end());
  std::string list;
  for (const auto& name : bundled) list += (list.empty() ? "" : ", ") + name;
  EXPECT_GE(bundled.size(), 2u);
  EXPECT_NE(missing.err.find("(bundled: " + list + ")"), std::string::npos) << missing.err;

  const RunResult wrong_kind = run_sensei("scene cost cube6 --path planar5-upper");
  EXPECT_EQ(wrong_kind.exit_code, 3);
  EXPECT_NE(wrong_kind.err.find("planar5-upper.csv: header"), std::string::npos) << wrong_kind.err;
}

TEST(Cli, PathThroughARigidObstacleIsExitFour) {
  const std::string path = scratch() + "/into-divider.csv";
  std::ofstream(path) << "# sensei-path 1\nx,y,theta\n0.2,0.4,0\n0.6,0.45,0\n";
  const RunResult r = run_sensei("scene cost planar5 --path " + path + " --json");
  EXPECT_EQ(r.exit_code, 4) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j["valid"].get<bool>());
  EXPECT_NE(j["invalid_reason"].get<std::string>().find("divider"), std::string::npos);
}

TEST(Cli, SimulateIsBitIdenticalAcrossProcessesAndReportsBothExtractors) {
  const RunResult a = run_sensei("simulate cube6 --path cube6-face-push --json");
  const RunResult b = run_sensei("simulate cube6 --path cube6-face-push --json");
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  const auto ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
  EXPECT_EQ(ja["state_hash"], jb["state_hash"]);
  EXPECT_EQ(ja["sim_features"], jb["sim_features"]);
  EXPECT_GT(ja["sim_features"]["L1"].get<double>(), 0.0);
  EXPECT_EQ(ja["sim_features"]["M1"].get<double>(), 0.0);
  EXPECT_GT(ja["voxel_features"]["L1"].get<double>(), 0.0);
  EXPECT_TRUE(ja["warnings"].is_array());
  EXPECT_TRUE(ja["axis_depth"].is_number());
  EXPECT_EQ(ja["settings"]["node_spacing"], 0.05);
}

TEST(Cli, SceneRenderWritesAPngWithoutADisplay) {
  const std::string png = scratch() + "/cube6.png";
  const RunResult r = run_sensei("scene render cube6 --out " + png + " --size 320x240",
                                 SENSEI_BINARY, ".", "env -u DISPLAY");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string bytes = slurp(png);
  ASSERT_GT(bytes.size(), 1000u);
  EXPECT_EQ(bytes.substr(1, 3), "PNG");
  const RunResult bad = run_sensei("scene render cube6 --out " + png + " --camera nowhere");
  EXPECT_EQ(bad.exit_code, 3);
  EXPECT_NE(bad.err.find("--camera"), std::string::npos) << bad.err;
  const RunResult no_gl = run_sensei("scene render cube6 --out " + scratch() + "/never.png",
                                     SENSEI_BINARY, ".", "SENSEI_OSMESA_LIBRARY=/nonexistent.so");
  EXPECT_EQ(no_gl.exit_code, 1);
  EXPECT_NE(no_gl.err.find("libosmesa6"), std::string::npos) << no_gl.err;
  EXPECT_EQ(std::count(no_gl.err.begin(), no_gl.err.end(), '\n'), 1);
  EXPECT_FALSE(std::ifstream(scratch() + "/never.png").good());
}

TEST(Cli, SimulateRendersAVideoOfTheRun) {
  const std::string mp4 = scratch() + "/push.mp4";
  const RunResult r =
      run_sensei("simulate cube6 --path cube6-face-push --json --size 160x120 --video " + mp4);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_GT(j["video_frames"].get<int>(), 10);  // 109 steps at 60 Hz (1.8 s), 30 frames/s
  EXPECT_EQ(j["video_codec"], "H.264");
  EXPECT_GT(slurp(mp4).size(), 1000u);
}

TEST(Cli, AnUnknownInputDeviceIsRefusedWithTheDevicesOfTheRegistry) {
  const std::string out = scratch() + "/joystick.demo";
  const RunResult r =
      run_sensei("record planar5 --task planar5-O1-O2 --input joystick --out " + out);
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("unknown input device \"joystick\""), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("keyboard, gamepad or spacemouse"), std::string::npos) << r.err;
  EXPECT_FALSE(std::ifstream(out).good());
  const RunResult help = run_sensei("record --help");
  EXPECT_NE(help.out.find("keyboard, gamepad, spacemouse"), std::string::npos) << help.out;
}

TEST(Cli, RecordThenReplayCheckIsBitIdentical) {
  const std::string a = scratch() + "/a.demo", b = scratch() + "/b.demo";
  const std::string record =
      "record planar5 --task planar5-O1-O2 --input script:planar5-O1-O2 --out ";
  const RunResult ra = run_sensei(record + a);
  ASSERT_EQ(ra.exit_code, 0) << ra.err;
  const RunResult again = run_sensei(record + a);  // never overwrites without --force
  EXPECT_EQ(again.exit_code, 3);
  EXPECT_NE(again.err.find("--force"), std::string::npos) << again.err;
  const RunResult rb = run_sensei(record + b + " --force");
  ASSERT_EQ(rb.exit_code, 0) << rb.err;
  // Two recordings of the same script are byte-identical apart from the date (and the end
  // record's checksum, which covers the date).
  auto without_date = [](std::string text) {
    for (const char* key : {"\"date\":\"", "\"checksum\":\""}) {
      const auto at = text.find(key);
      const std::size_t length = std::string(key).size();
      EXPECT_NE(at, std::string::npos) << key;
      if (at != std::string::npos) text.erase(at, text.find('"', at + length) - at + 1);
    }
    return text;
  };
  EXPECT_EQ(without_date(slurp(a)), without_date(slurp(b)));

  const RunResult check = run_sensei("replay " + a + " --check --json");
  ASSERT_EQ(check.exit_code, 0) << check.err;
  const auto j = nlohmann::json::parse(check.out);
  EXPECT_TRUE(j["identical"].get<bool>());
  EXPECT_EQ(j["first_divergence"], -1);
  EXPECT_GT(j["sim_features"]["O1"].get<double>(), 0.0);  // the narrow passage deforms O1 and O2
  EXPECT_GT(j["sim_features"]["O2"].get<double>(), 0.0);
  EXPECT_EQ(j["sim_features"]["O3"].get<double>(), 0.0);
}

TEST(Cli, TamperedTruncatedAndForeignRecordingsAreCaught) {
  const std::string good = scratch() + "/good.demo";
  ASSERT_EQ(
      run_sensei("record planar5 --task planar5-O1-O2 --input script:planar5-O1-O2 --out " + good)
          .exit_code,
      0);
  std::string text = slurp(good);
  // A changed pose in step 5: --check names that step.
  {
    std::istringstream lines(text);
    std::string line, out;
    int n = 0;
    while (std::getline(lines, line)) {
      if (n == 6) {  // header is line 0, so step 5 is line 6
        auto j = nlohmann::json::parse(line);
        j["p"][0] = j["p"][0].get<double>() + 1e-9;
        line = j.dump();
      }
      out += line + "\n";
      ++n;
    }
    const std::string file = scratch() + "/tampered.demo";
    std::ofstream(file) << out;
    const RunResult r = run_sensei("replay " + file + " --check");
    EXPECT_EQ(r.exit_code, 4) << r.err;
    EXPECT_NE(r.err.find("step 5"), std::string::npos) << r.err;
  }
  // Cut mid-line: a clear error that points to repair.
  {
    const std::string file = scratch() + "/cut.demo";
    std::ofstream(file) << text.substr(0, text.size() / 2);
    const RunResult r = run_sensei("replay " + file);
    EXPECT_EQ(r.exit_code, 3);
    EXPECT_NE(r.err.find("truncated"), std::string::npos) << r.err;
  }
  // Wrong version.
  {
    const std::string file = scratch() + "/v9.demo";
    std::string v9 = text;
    v9.replace(v9.find("\"version\":1"), 11, "\"version\":9");
    std::ofstream(file) << v9;
    const RunResult r = run_sensei("replay " + file);
    EXPECT_EQ(r.exit_code, 3);
    EXPECT_NE(r.err.find("version"), std::string::npos) << r.err;
  }
  // Replayed against another scene.
  {
    const RunResult r = run_sensei("replay " + good + " --scene cube6");
    EXPECT_EQ(r.exit_code, 3);
    EXPECT_NE(r.err.find("recorded in scene \"planar5\""), std::string::npos) << r.err;
  }
}

TEST(Cli, InstalledBinaryFindsItsAssetsAndVideoModuleFromAnyDirectory) {
  const std::string prefix = scratch() + "/prefix";
  const std::string install = std::string("'") + SENSEI_CMAKE_COMMAND + "' --install '" +
                              SENSEI_BUILD_DIR + "' --prefix '" + prefix + "' >/dev/null";
  ASSERT_EQ(std::system(install.c_str()), 0);
  const RunResult r =
      run_sensei("scene info cube6 --json", prefix + "/bin/sensei", "/", "env -u SENSEI_ASSETS");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["file"].get<std::string>().rfind(prefix, 0), 0u) << j["file"];  // the installed copy
  // Videos: the installed binary loads the installed video module (the loader names each file it
  // loads under LD_DEBUG=files), and only when it writes one.
  const std::string demo = scratch() + "/installed.demo", mp4 = scratch() + "/installed.mp4";
  const std::string env = "env -u SENSEI_ASSETS LD_DEBUG=files";
  const RunResult record = run_sensei(
      "record planar5 --task planar5-O1-O2 --input script:planar5-O1-O2 --out '" + demo + "'",
      prefix + "/bin/sensei", "/", env);
  ASSERT_EQ(record.exit_code, 0) << record.err;
  EXPECT_EQ(record.err.find("libsensei_video"), std::string::npos);
  EXPECT_EQ(record.err.find("libopencv_videoio"), std::string::npos);
  const RunResult video = run_sensei("replay '" + demo + "' --size 64x48 --video '" + mp4 + "'",
                                     prefix + "/bin/sensei", "/", env);
  ASSERT_EQ(video.exit_code, 0) << video.err;
  EXPECT_TRUE(std::filesystem::is_regular_file(mp4));
  const std::size_t module = video.err.find("libsensei_video.so");
  ASSERT_NE(module, std::string::npos);
  const std::size_t line = video.err.rfind('\n', module) + 1;
  EXPECT_NE(video.err.substr(line, module - line).find("file=" + prefix + "/"), std::string::npos)
      << video.err.substr(line, module - line + 20);
}

}  // namespace
