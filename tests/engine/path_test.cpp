#include <gtest/gtest.h>

#include <fstream>

#include "sensei/engine/error.hpp"
#include "sensei/engine/path.hpp"
#include "sensei/engine/scene_loader.hpp"
#include "test_scenes.hpp"

namespace sensei::engine {
namespace {

TEST(Path, FiveDofRoundTrips) {
  ProbePath path;
  path.poses = {pose_from_axis({0.1, 0.2, 0.3}, {1, 2, 3}),
                pose_from_axis({-1e-3, 0, 7}, {0, 0, -1})};
  const std::string file = testing::write_temp_file("rt.csv", format_path(path));
  const ProbePath back = read_path(file);
  ASSERT_EQ(back.poses.size(), 2u);
  EXPECT_EQ(back.kind, ProbeKind::kFiveDof);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(back.poses[i].position, path.poses[i].position);
    EXPECT_NEAR((back.poses[i].rotation * Eigen::Vector3d::UnitZ() -
                 path.poses[i].rotation * Eigen::Vector3d::UnitZ())
                    .norm(),
                0, 1e-15);
  }
}

TEST(Path, PlanarRoundTrips) {
  ProbePath path;
  path.kind = ProbeKind::kPlanar;
  path.poses = {planar_pose(0.1, 0.2, 0.3), planar_pose(1, 2, -3)};
  const ProbePath back = read_path(testing::write_temp_file("planar.csv", format_path(path)));
  ASSERT_EQ(back.kind, ProbeKind::kPlanar);
  EXPECT_NEAR(planar_angle(back.poses[1]), -3, 1e-12);
}

// A path of more poses than the limit (a 100 MB CSV ran for minutes) is refused as it is read.
TEST(Path, MorePosesThanTheLimitAreRefused) {
  std::string text = "# sensei-path 1\nx,y,theta\n";
  for (std::size_t k = 0; k <= kMaxPathPoses; ++k) text += "0.5,0.5,0\n";
  const std::string file = testing::write_temp_file("long.csv", text);
  try {
    read_path(file);
    FAIL() << "accepted " << kMaxPathPoses + 1 << " poses";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("line 100003: more than 100000 poses"), std::string::npos)
        << e.what();
  }
  text.resize(text.size() - std::string("0.5,0.5,0\n").size());
  EXPECT_EQ(read_path(testing::write_temp_file("long-enough.csv", text)).poses.size(),
            kMaxPathPoses);
}

TEST(Path, BundledPathsFitTheirScenes) {
  for (const auto& [scene, path] :
       std::vector<std::pair<std::string, std::string>>{{"cube6", "cube6-seam-push"},
                                                        {"cube6", "cube6-face-push"},
                                                        {"planar5", "planar5-upper"},
                                                        {"planar5", "planar5-lower"}}) {
    const std::string file = testing::bundled("paths/" + path + ".csv");
    EXPECT_NO_THROW(check_path_fits_scene(
        read_path(file), file, load_scene(testing::bundled("scenes/" + scene + ".json"))))
        << path;
  }
}

struct BadPath {
  std::string label, content, expected;
};

void PrintTo(const BadPath& c, std::ostream* os) {
  *os << c.label;
}

class PathRejects : public ::testing::TestWithParam<BadPath> {};

TEST_P(PathRejects, NamingFileLineAndProblem) {
  const std::string file =
      testing::write_temp_file("bad-" + GetParam().label + ".csv", GetParam().content);
  try {
    read_path(file);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(GetParam().expected), std::string::npos) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    BadPaths, PathRejects,
    ::testing::Values(
        BadPath{"empty", "", "empty file"},
        BadPath{"version", "# sensei-path 9\nx,y,theta\n0,0,0\n", "version 1, got 9"},
        BadPath{"noversion", "x,y,theta\n0,0,0\n", "line 1: expected the version line"},
        BadPath{"header", "# sensei-path 1\na,b,c\n", "line 2: expected the header"},
        BadPath{"fields", "# sensei-path 1\nx,y,theta\n0,0\n",
                "line 3: expected 3 comma-separated numbers, got 2"},
        BadPath{"number", "# sensei-path 1\nx,y,theta\n0,zero,0\n",
                "line 3 column 2: expected a finite number, got \"zero\""},
        BadPath{"nan", "# sensei-path 1\nx,y,theta\n0,nan,0\n", "expected a finite number"},
        BadPath{"axis", "# sensei-path 1\nx,y,z,dx,dy,dz\n0,0,0,0,0,0\n", "non-zero axis"},
        BadPath{"noposes", "# sensei-path 1\nx,y,theta\n", "no poses"},
        BadPath{"far", "# sensei-path 1\nx,y,z,dx,dy,dz\n1e308,0,0,1,0,0\n",
                "line 3 column 1: expected a position within 1 km of the origin"}),
    [](const auto& info) { return info.param.label; });

// An axis of huge components is a direction like any other, not a zero vector.
TEST(Path, AxesOfHugeComponentsKeepTheirDirection) {
  const ProbePath path = read_path(testing::write_temp_file(
      "huge-axis.csv", "# sensei-path 1\nx,y,z,dx,dy,dz\n0,0,0,1e308,1e308,0\n"));
  const Eigen::Vector3d huge = path.poses[0].rotation * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR((huge - Eigen::Vector3d(1, 1, 0).normalized()).norm(), 0, 1e-15);
  EXPECT_NEAR((unit_direction({1e-160, 0, 1e-160}) - Eigen::Vector3d(1, 0, 1).normalized()).norm(),
              0, 1e-15);
  // Ordinary vectors keep normalized()'s bits, which recordings replay against.
  const Eigen::Vector3d v(0.3, -0.7, 0.2);
  EXPECT_EQ(unit_direction(v), v.normalized());
}

TEST(Path, WrongKindForTheSceneIsRejected) {
  ProbePath planar;
  planar.kind = ProbeKind::kPlanar;
  planar.poses = {planar_pose(0, 0, 0)};
  const Scene cube = load_scene(testing::bundled("scenes/cube6.json"));
  EXPECT_THROW(check_path_fits_scene(planar, "p.csv", cube), InputError);
}

TEST(Path, AtomicWriteLeavesNoTemporary) {
  const std::string file = testing::temp_dir() + "/atomic.txt";
  write_file_atomically(file, "one");
  write_file_atomically(file, "two");
  std::ifstream in(file);
  std::string text;
  in >> text;
  EXPECT_EQ(text, "two");
  EXPECT_FALSE(std::ifstream(file + ".tmp").good());
}

}  // namespace
}  // namespace sensei::engine
