#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "sensei/engine/error.hpp"
#include "sensei/engine/scene_loader.hpp"
#include "test_scenes.hpp"

namespace sensei::engine {
namespace {

using testing::bundled;
using testing::load_scene_json;
using testing::minimal_scene_json;
using testing::write_temp_file;

TEST(SceneLoader, Cube6HasSixFacesInThreeClassesWithTheSeedSensitivities) {
  const Scene scene = load_scene(bundled("scenes/cube6.json"));
  EXPECT_EQ(scene.name, "cube6");
  ASSERT_EQ(scene.objects.size(), 6u);
  EXPECT_EQ(scene.probe_kind(), ProbeKind::kFiveDof);
  const std::vector<std::pair<std::string, double>> expected = {
      {"L1", 0.2}, {"L2", 0.2}, {"M1", 0.4}, {"M2", 0.4}, {"H1", 0.8}, {"H2", 0.8}};
  for (const auto& [name, s] : expected) {
    const int i = scene.object_index(name);
    ASSERT_GE(i, 0) << name;
    EXPECT_EQ(scene.objects[i].class_label, name.substr(0, 1));
    ASSERT_TRUE(scene.objects[i].sensitivity.has_value());
    EXPECT_DOUBLE_EQ(*scene.objects[i].sensitivity, s);
    EXPECT_FALSE(scene.objects[i].fixed.empty());
  }
  EXPECT_EQ(scene.class_labels(), (std::vector<std::string>{"L", "M", "H"}));
}

TEST(SceneLoader, Planar5HasAnLBlockFiveObjectsAndRigidWalls) {
  const Scene scene = load_scene(bundled("scenes/planar5.json"));
  EXPECT_EQ(scene.probe_kind(), ProbeKind::kPlanar);
  EXPECT_GE(scene.objects.size(), 5u);
  EXPECT_GE(scene.obstacles.size(), 4u);
  EXPECT_EQ(std::get<PolygonProbe>(scene.probe).vertices.size(), 6u);  // an L has 6 corners
}

TEST(SceneLoader, ReadsEveryShapeKindPoseAndDefaults) {
  nlohmann::json j = minimal_scene_json();
  j["objects"].push_back({{"name", "P"},
                          {"shape",
                           {{"type", "extruded_polygon"},
                            {"height", 0.1},
                            {"vertices", {{0, 0}, {0.1, 0}, {0, 0.1}}}}},
                          {"pose", {{"position", {0.5, 0.5, 0}}, {"rpy_deg", {0, 0, 90}}}},
                          {"deformability", 0.5},
                          {"color", {1, 0, 0}}});
  const Scene scene = load_scene_json(j);
  ASSERT_EQ(scene.objects.size(), 2u);
  const auto& p = scene.objects[1];
  EXPECT_EQ(p.class_label, "P");  // defaults to the name
  EXPECT_FALSE(p.sensitivity.has_value());
  EXPECT_DOUBLE_EQ(p.deformability, 0.5);
  EXPECT_NEAR((p.pose.rotation * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 0,
              1e-12);
  EXPECT_NEAR(shape_volume(p.shape), 0.5 * 0.1 * 0.1 * 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(scene.adjacency_gap, 0.02);  // defaults to the probe's diameter
}

struct BadCase {
  std::string label;
  std::function<void(nlohmann::json&)> mutate;
  std::string field;    // expected in the message
  std::string problem;  // expected in the message
};

void PrintTo(const BadCase& c, std::ostream* os) {
  *os << c.label;
}

class SceneLoaderRejects : public ::testing::TestWithParam<BadCase> {};

TEST_P(SceneLoaderRejects, WithOneLineNamingFileFieldAndProblem) {
  const BadCase& c = GetParam();
  nlohmann::json j = minimal_scene_json();
  c.mutate(j);
  const std::string file = write_temp_file("bad-" + c.label + ".json", j.dump(2));
  try {
    load_scene(file);
    FAIL() << "accepted a bad scene: " << c.label;
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(file), std::string::npos) << message;
    EXPECT_NE(message.find(c.field), std::string::npos) << message;
    EXPECT_NE(message.find(c.problem), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

INSTANTIATE_TEST_SUITE_P(
    BadScenes, SceneLoaderRejects,
    ::testing::Values(
        BadCase{"format", [](auto& j) { j["format"] = "other"; }, "format",
                "expected \"sensei-scene\""},
        BadCase{"version", [](auto& j) { j["version"] = 2; }, "version", "got 2"},
        BadCase{"missing", [](auto& j) { j.erase("voxel_size"); }, "voxel_size",
                "missing required field"},
        BadCase{"unknown", [](auto& j) { j["voxel_sise"] = 1; }, "voxel_sise", "unknown field"},
        BadCase{"type", [](auto& j) { j["voxel_size"] = "fine"; }, "voxel_size",
                "expected a number, got \"fine\""},
        BadCase{"negative", [](auto& j) { j["voxel_size"] = -0.1; }, "voxel_size",
                "expected a positive number"},
        BadCase{"size",
                [](auto& j) {
                  j["objects"][0]["shape"]["size"] = {0.1, -1, 1};
                },
                "objects[0].shape.size", "expected 3 positive numbers"},
        BadCase{"size_count",
                [](auto& j) {
                  j["objects"][0]["shape"]["size"] = {0.1, 1};
                },
                "objects[0].shape.size", "expected an array of 3 numbers"},
        BadCase{"shape", [](auto& j) { j["objects"][0]["shape"]["type"] = "sphere"; },
                "objects[0].shape.type", "expected one of"},
        BadCase{"duplicate", [](auto& j) { j["objects"].push_back(j["objects"][0]); },
                "objects[1].name", "duplicate name \"A\""},
        BadCase{"color",
                [](auto& j) {
                  j["objects"][0]["color"] = {2, 0, 0};
                },
                "objects[0].color", "expected 3 numbers in [0, 1]"},
        BadCase{"deformability", [](auto& j) { j["objects"][0]["deformability"] = 0; },
                "objects[0].deformability", "expected a number in (0, 1], got 0 (use an obstacle"},
        BadCase{"deformability_negative", [](auto& j) { j["objects"][0]["deformability"] = -1; },
                "objects[0].deformability", "expected a number in (0, 1], got -1 (use an obstacle"},
        BadCase{"deformability_big", [](auto& j) { j["objects"][0]["deformability"] = 1.5; },
                "objects[0].deformability", "expected a number in (0, 1], got 1.5"},
        BadCase{"sensitivity", [](auto& j) { j["objects"][0]["sensitivity"] = -1; },
                "objects[0].sensitivity", "expected a positive number"},
        BadCase{"no_objects", [](auto& j) { j["objects"] = nlohmann::json::array(); }, "objects",
                "at least 1"},
        BadCase{"probe", [](auto& j) { j["probe"]["type"] = "sphere"; }, "probe.type",
                "expected \"cylinder\" or \"polygon\""},
        BadCase{"start",
                [](auto& j) {
                  j["start"]["position"] = {5, 0, 0};
                },
                "start.position", "inside the workspace"},
        BadCase{"axis",
                [](auto& j) {
                  j["start"]["axis"] = {0, 0, 0};
                },
                "start.axis", "non-zero direction"},
        BadCase{"workspace",
                [](auto& j) {
                  j["workspace"]["max"] = {1, -2, 1};
                },
                "workspace", "min < max"},
        BadCase{"polygon",
                [](auto& j) {
                  j["objects"][0]["shape"] = {{"type", "extruded_polygon"},
                                              {"height", 0.1},
                                              {"vertices", {{0, 0}, {2, 0}, {0, 1}, {1, 3}}}};
                },
                "objects[0].shape.vertices", "edges cross"},
        BadCase{"polygon_vertices",
                [](auto& j) {
                  nlohmann::json vertices = nlohmann::json::array();
                  for (int k = 0; k < 10001; ++k)
                    vertices.push_back(
                        {std::cos(k * 2 * M_PI / 10001), std::sin(k * 2 * M_PI / 10001)});
                  j["objects"][0]["shape"] = {
                      {"type", "extruded_polygon"}, {"height", 0.1}, {"vertices", vertices}};
                },
                "objects[0].shape.vertices", "at most 10000 vertices, got 10001"},
        BadCase{"mesh_missing",
                [](auto& j) {
                  j["objects"][0]["shape"] = {{"type", "mesh"}, {"file", "no-such-mesh.obj"}};
                },
                "objects[0].shape.file", "mesh file not found"},
        BadCase{"fixed",
                [](auto& j) {
                  j["objects"][0]["fixed"] = {{{"min", {1, 0, 0}}, {"max", {0, 1, 1}}}};
                },
                "objects[0].fixed[0]", "min <= max"},
        BadCase{"mesh_unit",
                [](auto& j) {
                  j["objects"][0]["shape"] = {
                      {"type", "mesh"}, {"file", "no-such-mesh.obj"}, {"unit", "inch"}};
                },
                "objects[0].shape.unit",
                "expected one of \"m\", \"cm\", \"mm\", \"um\", got \"inch\""},
        BadCase{"fixed_frame",
                [](auto& j) {
                  j["objects"][0]["fixed"] = {
                      {{"min", {0, 0, 0}}, {"max", {1, 1, 1}}, {"frame", "mesh"}}};
                },
                "objects[0].fixed[0].frame", "expected \"object\" or \"world\", got \"mesh\""},
        BadCase{"object_outside",
                [](auto& j) {
                  j["objects"][0]["pose"] = {{"position", {50, 0, 0}}};
                },
                "objects[0]", "but its bounding box is [49.9, -0.1, -0.1] to [50.1, 0.1, 0.1] m"},
        BadCase{"object_across",
                [](auto& j) {
                  j["objects"][0]["pose"] = {{"position", {0.95, 0, 0}}};
                },
                "objects[0]",
                "expected the object inside the workspace [-1, -1, -1] to [1, 1, 1] m"},
        BadCase{"obstacle_outside",
                [](auto& j) {
                  j["obstacles"] = {{{"name", "wall"},
                                     {"shape", {{"type", "box"}, {"size", {0.1, 0.1, 0.1}}}},
                                     {"pose", {{"position", {0, 0, 9}}}}}};
                },
                "obstacles[0]", "expected the obstacle to meet the workspace"},
        BadCase{"long_probe", [](auto& j) { j["probe"]["length"] = 5.0; }, "probe.length",
                "expected at most the workspace's diagonal 3.46"},
        BadCase{"thick_probe", [](auto& j) { j["probe"]["radius"] = 1.5; }, "probe.radius",
                "expected a diameter at most the workspace's narrowest side 2"},
        BadCase{"huge_workspace",
                [](auto& j) {
                  j["workspace"] = {{"min", {-5e5, -5e5, -5e5}}, {"max", {5e5, 5e5, 5e5}}};
                },
                "workspace", "expected at most 100 m per side"}),
    [](const auto& info) { return info.param.label; });

// A cube of edge `edge` (file units) centred on the origin, as OBJ.
std::string cube_obj(double edge) {
  std::ostringstream s;
  for (int i = 0; i < 8; ++i) {
    s << "v " << (i & 1 ? 0.5 : -0.5) * edge << " " << (i & 2 ? 0.5 : -0.5) * edge << " "
      << (i & 4 ? 0.5 : -0.5) * edge << "\n";
  }
  // Two triangles per face, outward: -z, +z, -y, +y, -x, +x (1-based corner indices).
  s << "f 1 3 4\nf 1 4 2\nf 5 6 8\nf 5 8 7\nf 1 2 6\nf 1 6 5\n"
       "f 3 7 8\nf 3 8 4\nf 1 5 7\nf 1 7 3\nf 2 4 8\nf 2 8 6\n";
  return s.str();
}

// The minimal scene with object A replaced by the mesh `file` in `unit` (absent: none given).
nlohmann::json mesh_scene(const std::string& file, const std::string& unit) {
  nlohmann::json j = minimal_scene_json();
  j["objects"][0]["shape"] = {{"type", "mesh"}, {"file", file}, {"scale", {1, 2, 1}}};
  if (!unit.empty()) j["objects"][0]["shape"]["unit"] = unit;
  return j;
}

TEST(SceneLoader, MeshUnitScalesTheFileOnTopOfScale) {
  for (const std::string name : {"unit-cube.obj", "unit-cube.off"}) {
    const std::string obj = cube_obj(0.5);
    std::string text = obj;
    if (name == "unit-cube.off") {  // the same cube as OFF, 0-based
      std::ostringstream off;
      off << "OFF\n8 12 0\n";
      std::istringstream lines(obj);
      std::vector<std::string> faces;
      for (std::string line; std::getline(lines, line);) {
        std::istringstream w(line.substr(2));
        if (line[0] == 'v') {
          off << line.substr(2) << "\n";
        } else {
          int a, b, c;
          w >> a >> b >> c;
          faces.push_back("3 " + std::to_string(a - 1) + " " + std::to_string(b - 1) + " " +
                          std::to_string(c - 1));
        }
      }
      for (const auto& f : faces) off << f << "\n";
      text = off.str();
    }
    const std::string file = write_temp_file(name, text);
    auto bounds = [&](const std::string& unit) {
      const Scene scene = load_scene_json(mesh_scene(file, unit), "unit-" + unit + ".json");
      const auto& mesh = std::get<MeshShape>(scene.objects[0].shape);
      EXPECT_EQ(mesh.unit, unit.empty() ? "m" : unit);
      EXPECT_EQ(mesh.scale, Eigen::Vector3d(1, 2, 1));
      EXPECT_FALSE(mesh.declared_unit.has_value());
      return shape_bounds(scene.objects[0].shape, scene.objects[0].pose);
    };
    const Eigen::AlignedBox3d m = bounds(""), metres = bounds("m"), mm = bounds("mm"),
                              cm = bounds("cm");
    EXPECT_NEAR((m.sizes() - Eigen::Vector3d(0.5, 1.0, 0.5)).norm(), 0, 1e-12) << name;
    EXPECT_NEAR((metres.sizes() - m.sizes()).norm(), 0, 1e-15) << name;
    EXPECT_NEAR((mm.sizes() * 1000 - m.sizes()).norm(), 0, 1e-12) << name;
    EXPECT_NEAR((cm.sizes() * 100 - m.sizes()).norm(), 0, 1e-12) << name;
  }
}

TEST(SceneLoader, AMillimetreMeshReadAsMetresIsOutsideTheWorkspaceNamingItsBox) {
  const std::string file = write_temp_file("organ-mm.obj", cube_obj(150.0));  // 15 cm, in mm
  EXPECT_NO_THROW(load_scene_json(mesh_scene(file, "mm"), "organ-mm.json"));
  const std::string scene = write_temp_file("organ-m.json", mesh_scene(file, "").dump());
  try {
    load_scene(scene);
    FAIL();
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(scene + ": objects[0]: expected the object inside the workspace "
                                   "[-1, -1, -1] to [1, 1, 1] m, but its bounding box is "
                                   "[-75, -150, -75] to [75, 150, 75] m"),
              std::string::npos)
        << message;
    EXPECT_NE(message.find("shape.unit \"m\""), std::string::npos) << message;
  }
}

TEST(SceneLoader, MalformedMeshHeaderNamesTheSceneFieldAndTheHeader) {
  const std::string file = write_temp_file("bad-header.off", "OFF\n3500000000000 1 0\n0 0 0\n");
  nlohmann::json j = mesh_scene(file, "mm");
  const std::string scene = write_temp_file("bad-header.json", j.dump());
  try {
    load_scene(scene);
    FAIL();
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(scene + ": objects[0].shape.file: " + file +
                           ": OFF header vertex count: declares 3500000000000 vertices"),
              std::string::npos)
        << message;
  }
}

TEST(SceneLoader, SyntaxErrorNamesLineAndColumn) {
  const std::string file =
      write_temp_file("syntax.json", "{\n  \"format\": \"sensei-scene\",\n  oops\n}");
  try {
    load_scene(file);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("line 3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("invalid JSON"), std::string::npos) << e.what();
  }
}

// The binned check agrees with testing every pair, on outlines with thousands of vertices
// (circles, with one crossing made by swapping neighbours or far vertices) and on small ones.
TEST(Polygon, SelfIntersectionFoundAmongThousandsOfEdges) {
  auto circle = [](int n) {
    std::vector<Eigen::Vector2d> v;
    for (int k = 0; k < n; ++k)
      v.emplace_back(std::cos(k * 2 * M_PI / n), std::sin(k * 2 * M_PI / n));
    return v;
  };
  EXPECT_FALSE(polygon_self_intersects(circle(10000)));
  std::vector<Eigen::Vector2d> swapped = circle(10000);
  std::swap(swapped[5000], swapped[5001]);
  EXPECT_TRUE(polygon_self_intersects(swapped));
  std::vector<Eigen::Vector2d> far = circle(10000);
  std::swap(far[10], far[7000]);  // two long edges across the whole circle
  EXPECT_TRUE(polygon_self_intersects(far));
  EXPECT_FALSE(polygon_self_intersects({{0, 0}, {2, 0}, {2, 1}, {0, 1}}));
  EXPECT_TRUE(polygon_self_intersects({{0, 0}, {2, 0}, {0, 1}, {2, 1}}));  // a bow tie
  // a vertex touching a non-adjacent edge counts as touching
  EXPECT_TRUE(polygon_self_intersects({{0, 0}, {4, 0}, {4, 4}, {2, 0}, {0, 4}}));
  // a comb: long thin teeth whose bounding boxes share cells, and none cross
  std::vector<Eigen::Vector2d> comb;
  for (int t = 0; t < 2000; ++t) {
    comb.emplace_back(2.0 * t, 0.0);
    comb.emplace_back(2.0 * t, 100.0);
    comb.emplace_back(2.0 * t + 1.0, 100.0);
    comb.emplace_back(2.0 * t + 1.0, 0.0);
  }
  comb.emplace_back(4000.0, -1.0);
  comb.emplace_back(0.0, -1.0);
  EXPECT_FALSE(polygon_self_intersects(comb));
}

TEST(SceneLoader, MissingFileIsAnInputError) {
  EXPECT_THROW(load_scene("/nonexistent/scene.json"), InputError);
}

}  // namespace
}  // namespace sensei::engine
