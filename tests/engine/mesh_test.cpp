#include <gtest/gtest.h>

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <cmath>
#include <fstream>
#include <sstream>

#include "sensei/engine/error.hpp"
#include "sensei/engine/mesh.hpp"
#include "test_scenes.hpp"

namespace sensei::engine {
namespace {

// A closed UV sphere of `radius` as OBJ text (single vertices at the poles).
std::string sphere_obj(double radius, int rings, int segments) {
  std::ostringstream s;
  s << "v 0 0 " << radius << "\n";
  for (int r = 1; r < rings; ++r) {
    const double phi = M_PI * r / rings;
    for (int k = 0; k < segments; ++k) {
      const double theta = 2 * M_PI * k / segments;
      s << "v " << radius * std::sin(phi) * std::cos(theta) << " "
        << radius * std::sin(phi) * std::sin(theta) << " " << radius * std::cos(phi) << "\n";
    }
  }
  s << "v 0 0 " << -radius << "\n";
  auto ring_vertex = [&](int r, int k) { return 2 + (r - 1) * segments + (k % segments); };
  const int south = 2 + (rings - 1) * segments;
  for (int k = 0; k < segments; ++k)
    s << "f 1 " << ring_vertex(1, k) << " " << ring_vertex(1, k + 1) << "\n";
  for (int r = 1; r < rings - 1; ++r) {
    for (int k = 0; k < segments; ++k) {
      s << "f " << ring_vertex(r, k) << " " << ring_vertex(r + 1, k) << " "
        << ring_vertex(r + 1, k + 1) << "\n";
      s << "f " << ring_vertex(r, k) << " " << ring_vertex(r + 1, k + 1) << " "
        << ring_vertex(r, k + 1) << "\n";
    }
  }
  for (int k = 0; k < segments; ++k) {
    s << "f " << south << " " << ring_vertex(rings - 1, k + 1) << " " << ring_vertex(rings - 1, k)
      << "\n";
  }
  return s.str();
}

TEST(Mesh, LoadsAClosedObjWithItsPolyhedronVolume) {
  const std::string file = testing::write_temp_file("sphere.obj", sphere_obj(0.1, 24, 48));
  const TriangleMesh mesh = load_mesh(file, Eigen::Vector3d::Ones());
  EXPECT_EQ(mesh.open_edge_count(), 0u);
  const double sphere = 4.0 / 3.0 * M_PI * 1e-3;
  EXPECT_GT(mesh.signed_volume(), 0.97 * sphere);
  EXPECT_LT(mesh.signed_volume(), sphere);
  const TriangleMesh scaled = load_mesh(file, Eigen::Vector3d(2, 1, 1));
  EXPECT_NEAR(scaled.signed_volume(), 2 * mesh.signed_volume(), 1e-12);
}

// The same sphere converted by assimp into each format the scene format promises.
class MeshFormats : public ::testing::TestWithParam<std::pair<std::string, std::string>> {};

TEST_P(MeshFormats, LoadClosedWithTheSameVolume) {
  const auto& [format_id, extension] = GetParam();
  const std::string obj = testing::write_temp_file("sphere-src.obj", sphere_obj(0.1, 12, 24));
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(obj, aiProcess_Triangulate);
  ASSERT_NE(scene, nullptr);
  const std::string out = testing::temp_dir() + "/sphere." + extension;
  Assimp::Exporter exporter;
  ASSERT_EQ(exporter.Export(scene, format_id, out), aiReturn_SUCCESS) << exporter.GetErrorString();
  const TriangleMesh reference = load_mesh(obj, Eigen::Vector3d::Ones());
  const TriangleMesh mesh = load_mesh(out, Eigen::Vector3d::Ones());
  EXPECT_EQ(mesh.open_edge_count(), 0u);
  EXPECT_NEAR(mesh.signed_volume(), reference.signed_volume(), 1e-6);
}

INSTANTIATE_TEST_SUITE_P(
    Formats, MeshFormats,
    ::testing::Values(std::make_pair("stl", "stl"), std::make_pair("stlb", "stlb.stl"),
                      std::make_pair("ply", "ply"), std::make_pair("plyb", "plyb.ply"),
                      std::make_pair("collada", "dae"), std::make_pair("gltf2", "gltf"),
                      std::make_pair("glb2", "glb")),
    [](const auto& info) { return info.param.first; });

TEST(Mesh, RejectsAnOpenSurfaceNamingTheFile) {
  const std::string file = testing::write_temp_file(
      "open.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\n");
  try {
    load_mesh(file, Eigen::Vector3d::Ones());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(file), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("not closed"), std::string::npos);
  }
}

TEST(Mesh, RejectsAFileAssimpCannotRead) {
  const std::string file = testing::write_temp_file("garbage.obj", "this is not a mesh\n");
  EXPECT_THROW(load_mesh(file, Eigen::Vector3d::Ones()), InputError);
}

// A cube of edge `edge` centred on the origin: 8 corners, 12 outward triangles (0-based).
const double kCubeCorners[8][3] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                                   {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};
const int kCubeTriangles[12][3] = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7},
                                   {0, 1, 5}, {0, 5, 4}, {2, 3, 7}, {2, 7, 6},
                                   {1, 2, 6}, {1, 6, 5}, {0, 4, 7}, {0, 7, 3}};

std::string cube_off(double edge) {
  std::ostringstream s;
  s << "OFF\n8 12 0\n";
  for (const auto& c : kCubeCorners)
    s << 0.5 * edge * c[0] << " " << 0.5 * edge * c[1] << " " << 0.5 * edge * c[2] << "\n";
  for (const auto& t : kCubeTriangles) s << "3 " << t[0] << " " << t[1] << " " << t[2] << "\n";
  return s.str();
}

// The cube as Collada stating `meter` metres per unit and Z_UP, placed by a node translated
// by (tx, 0, 0) in file units.
std::string cube_dae(double edge, double meter, double tx) {
  std::ostringstream s;
  s << "<?xml version=\"1.0\"?>\n<COLLADA xmlns=\"http://www.collada.org/2005/11/"
       "COLLADASchema\" version=\"1.4.1\">\n<asset><unit meter=\""
    << meter << "\" name=\"u\"/><up_axis>Z_UP</up_axis></asset>\n"
    << "<library_geometries><geometry id=\"g\"><mesh>\n<source id=\"p\"><float_array id=\"pa\" "
       "count=\"24\">";
  for (const auto& c : kCubeCorners)
    s << 0.5 * edge * c[0] << " " << 0.5 * edge * c[1] << " " << 0.5 * edge * c[2] << " ";
  s << "</float_array>\n<technique_common><accessor source=\"#pa\" count=\"8\" stride=\"3\">"
       "<param name=\"X\" type=\"float\"/><param name=\"Y\" type=\"float\"/>"
       "<param name=\"Z\" type=\"float\"/></accessor></technique_common></source>\n"
       "<vertices id=\"v\"><input semantic=\"POSITION\" source=\"#p\"/></vertices>\n"
       "<triangles count=\"12\"><input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/><p>";
  for (const auto& t : kCubeTriangles) s << t[0] << " " << t[1] << " " << t[2] << " ";
  s << "</p></triangles>\n</mesh></geometry></library_geometries>\n"
       "<library_visual_scenes><visual_scene id=\"s\"><node id=\"n\"><matrix>1 0 0 "
    << tx
    << " 0 1 0 0 0 0 1 0 0 0 0 1</matrix><instance_geometry url=\"#g\"/></node>"
       "</visual_scene></library_visual_scenes>\n<scene><instance_visual_scene url=\"#s\"/>"
       "</scene></COLLADA>\n";
  return s.str();
}

Eigen::AlignedBox3d bounds_of(const TriangleMesh& mesh) {
  Eigen::AlignedBox3d box;
  for (const auto& v : mesh.vertices) box.extend(v);
  return box;
}

TEST(Mesh, ColladaUnitAndUpAxisAreNotAppliedButReported) {
  // The file states centimetres and Z_UP: assimp would scale by 0.01 and turn z into y.
  const std::string file = testing::write_temp_file("cube-cm.dae", cube_dae(0.5, 0.01, 2.0));
  MeshFileFacts facts;
  const TriangleMesh mesh = load_mesh(file, Eigen::Vector3d::Ones(), &facts);
  EXPECT_EQ(facts.format, "dae");
  ASSERT_TRUE(facts.declared_unit.has_value());
  EXPECT_DOUBLE_EQ(*facts.declared_unit, 0.01);
  const Eigen::AlignedBox3d box = bounds_of(mesh);
  // As written: edge 0.5, the node's translation of 2 in x kept, axes unturned.
  EXPECT_NEAR((box.min() - Eigen::Vector3d(1.75, -0.25, -0.25)).norm(), 0, 1e-6);
  EXPECT_NEAR((box.max() - Eigen::Vector3d(2.25, 0.25, 0.25)).norm(), 0, 1e-6);
  EXPECT_NEAR(mesh.signed_volume(), 0.125, 1e-6);
  // A file stating metres gives the same mesh.
  const std::string metres = testing::write_temp_file("cube-m.dae", cube_dae(0.5, 1.0, 2.0));
  EXPECT_NEAR(load_mesh(metres, Eigen::Vector3d::Ones()).signed_volume(), 0.125, 1e-6);
}

TEST(Mesh, RefusesAFormatWithoutHeaderChecksListingTheReadOnes) {
  const std::string file = testing::write_temp_file("cube.x", "xof 0303txt 0032\n");
  try {
    load_mesh(file, Eigen::Vector3d::Ones());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("expected a mesh file ending in .obj, .stl, .ply, .off"),
              std::string::npos)
        << e.what();
  }
  // Upper-case extensions are the same formats.
  const std::string upper = testing::write_temp_file("CUBE.OFF", cube_off(0.2));
  EXPECT_NEAR(load_mesh(upper, Eigen::Vector3d::Ones()).signed_volume(), 0.008, 1e-9);
}

TEST(Mesh, GltfBuffersInOtherFilesAreCheckedLikeTheMeshFile) {
  const std::string file = testing::write_temp_file(
      "missing-buffer.gltf",
      R"({"asset": {"version": "2.0"}, "buffers": [{"byteLength": 36, "uri": "nowhere.bin"}]})");
  try {
    load_mesh(file, Eigen::Vector3d::Ones());
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(file + ": buffers[0].uri: "), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("nowhere.bin"), std::string::npos) << e.what();
  }
}

TEST(Mesh, TriangleCountIsCappedAfterImport) {
  const std::string file = testing::write_temp_file("capped.obj", sphere_obj(0.1, 12, 24));
  EXPECT_NO_THROW(load_mesh(file, Eigen::Vector3d::Ones(), nullptr, 12 * 24 * 2));
  try {
    load_mesh(file, Eigen::Vector3d::Ones(), nullptr, 100);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("faces, expected at most 100 triangles"),
              std::string::npos)
        << e.what();
  }
}

// A malformed header and what the message must name.
struct BadHeader {
  std::string label;
  std::string file;     // name, whose extension picks the format
  std::string content;  // the whole file
  std::string field;    // expected in the message
};

void PrintTo(const BadHeader& c, std::ostream* os) {
  *os << c.label;
}

std::string binary_ply_header(const std::string& format) {
  return "ply\nformat " + format +
         " 1.0\nelement vertex 200000000\nproperty float x\nproperty float y\nproperty float "
         "z\nelement face 200000000\nproperty list uchar int vertex_indices\nend_header\n" +
         std::string(100, '\0');
}

class MeshHeaderBound : public ::testing::TestWithParam<BadHeader> {};

// Loads the file in a child process whose address space may grow by at most 512 MiB: an import
// that believes the header allocates gigabytes and fails with bad_alloc (or is killed). The child
// reports the message through a pipe.
TEST_P(MeshHeaderBound, RefusedBeforeAllocatingNamingTheField) {
  const BadHeader& c = GetParam();
  const std::string file = testing::write_temp_file(c.file, c.content);
  long pages = 0;
  std::ifstream("/proc/self/statm") >> pages;
  const rlim_t limit = static_cast<rlim_t>(pages) * sysconf(_SC_PAGESIZE) + (512ull << 20);
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    close(fds[0]);
    const rlimit bound{limit, limit};
    setrlimit(RLIMIT_AS, &bound);
    std::string message = "loaded without an error";
    int code = 1;
    try {
      load_mesh(file, Eigen::Vector3d::Ones());
    } catch (const InputError& e) {
      message = e.what();
      code = 0;
    } catch (const std::exception& e) {
      message = std::string("not an InputError: ") + e.what();
    }
    if (write(fds[1], message.data(), message.size()) < 0) code = 2;
    _exit(code);
  }
  close(fds[1]);
  std::string message;
  char buffer[512];
  for (ssize_t n; (n = read(fds[0], buffer, sizeof buffer)) > 0;) message.append(buffer, n);
  close(fds[0]);
  int status = 0;
  waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << "the child was killed: " << message;
  EXPECT_EQ(WEXITSTATUS(status), 0) << message;
  EXPECT_NE(message.find(file), std::string::npos) << message;
  EXPECT_NE(message.find(c.field), std::string::npos) << message;
  EXPECT_EQ(message.find("bad_alloc"), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

INSTANTIATE_TEST_SUITE_P(
    Headers, MeshHeaderBound,
    ::testing::Values(
        // 309 bytes claiming 3.5e12 vertices, as a segmentation tool's truncated output.
        BadHeader{"off_huge", "huge.off",
                  [] {
                    std::string s = cube_off(1.0);  // "OFF\n8 12 0\n..."
                    s.replace(4, 6, "3500000000000 3500000000000");
                    s.resize(309, ' ');
                    return s;
                  }(),
                  "OFF header vertex count: declares 3500000000000 vertices"},
        BadHeader{"off_faces", "faces.off", "OFF 3 200000000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
                  "OFF header face count"},
        BadHeader{"off_no_keyword", "bare.off", "200000000 1 0\n0 0 0\n",
                  "OFF header vertex count"},
        BadHeader{"ply_ascii", "ascii.ply",
                  "ply\nformat ascii 1.0\nelement vertex 200000000\nproperty float x\nproperty "
                  "float y\nproperty float z\nelement face 1\nproperty list uchar int "
                  "vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
                  "PLY header element vertex: declares 200000000 vertex instances, which needs"},
        BadHeader{"ply_binary_le", "binary.ply", binary_ply_header("binary_little_endian"),
                  "PLY header element vertex"},
        BadHeader{"ply_binary_be", "big.ply", binary_ply_header("binary_big_endian"),
                  "PLY header element vertex"},
        BadHeader{"ply_cap", "cap.ply",
                  "ply\nformat ascii 1.0\nelement vertex 99999999999999999999999\nproperty "
                  "float x\nend_header\n",
                  "PLY header element vertex: declares 18446744073709551615 vertex instances, "
                  "expected at most"},
        BadHeader{"collada_array", "array.dae",
                  [] {
                    std::string s = cube_dae(1.0, 1.0, 0.0);
                    const std::string count = "count=\"24\"";
                    return s.replace(s.find(count), count.size(), "count=\"200000000\"");
                  }(),
                  "<float_array> count: declares count=\"200000000\""},
        BadHeader{"collada_offset", "offset.dae",
                  [] {
                    std::string s = cube_dae(1.0, 1.0, 0.0);
                    const std::string offset = "offset=\"0\"";
                    return s.replace(s.find(offset), offset.size(), "offset=\"900000000\"");
                  }(),
                  "<input> offset"}),
    [](const auto& info) { return info.param.label; });

}  // namespace
}  // namespace sensei::engine
