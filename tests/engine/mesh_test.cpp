#include <gtest/gtest.h>

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <cmath>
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

INSTANTIATE_TEST_SUITE_P(Formats, MeshFormats,
                         ::testing::Values(std::make_pair("stl", "stl"),
                                           std::make_pair("stlb", "stlb.stl"),
                                           std::make_pair("ply", "ply"),
                                           std::make_pair("gltf2", "gltf"),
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

}  // namespace
}  // namespace sensei::engine
