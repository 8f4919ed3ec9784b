#include "sensei/engine/mesh.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <map>
#include <utility>

#include "sensei/engine/error.hpp"
#include "sensei/engine/input_file.hpp"

namespace sensei::engine {

double TriangleMesh::signed_volume() const {
  double six_volume = 0.0;
  for (const auto& t : triangles) {
    six_volume += vertices[t[0]].dot(vertices[t[1]].cross(vertices[t[2]]));
  }
  return six_volume / 6.0;
}

std::size_t TriangleMesh::open_edge_count() const {
  std::map<std::pair<int, int>, int> uses;
  for (const auto& t : triangles) {
    for (int e = 0; e < 3; ++e) {
      const int a = t[e], b = t[(e + 1) % 3];
      ++uses[{std::min(a, b), std::max(a, b)}];
    }
  }
  return static_cast<std::size_t>(
      std::count_if(uses.begin(), uses.end(), [](const auto& kv) { return kv.second != 2; }));
}

TriangleMesh load_mesh(const std::string& file, const Eigen::Vector3d& scale) {
  check_input_file(file, kMaxMeshFileBytes);  // a FIFO would block assimp for ever
  Assimp::Importer importer;
  // Drop normals and UVs before welding so that vertices split only for shading are joined again.
  importer.SetPropertyInteger(AI_CONFIG_PP_RVC_FLAGS, aiComponent_NORMALS | aiComponent_TEXCOORDS |
                                                          aiComponent_COLORS |
                                                          aiComponent_TANGENTS_AND_BITANGENTS);
  const aiScene* scene = importer.ReadFile(
      file, aiProcess_RemoveComponent | aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                aiProcess_PreTransformVertices | aiProcess_SortByPType);
  if (scene == nullptr) {
    throw InputError(file, "", std::string("cannot load mesh: ") + importer.GetErrorString());
  }
  TriangleMesh mesh;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* part = scene->mMeshes[m];
    const int base = static_cast<int>(mesh.vertices.size());
    for (unsigned v = 0; v < part->mNumVertices; ++v) {
      const aiVector3D& p = part->mVertices[v];
      mesh.vertices.emplace_back(p.x * scale.x(), p.y * scale.y(), p.z * scale.z());
    }
    for (unsigned f = 0; f < part->mNumFaces; ++f) {
      const aiFace& face = part->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines carry no volume
      mesh.triangles.emplace_back(base + static_cast<int>(face.mIndices[0]),
                                  base + static_cast<int>(face.mIndices[1]),
                                  base + static_cast<int>(face.mIndices[2]));
    }
  }
  // Formats such as STL store each triangle's corners separately; weld exactly equal positions
  // across parts too so that closedness is judged on the surface, not on the file layout.
  std::map<std::tuple<double, double, double>, int> index_of;
  std::vector<int> remap(mesh.vertices.size());
  std::vector<Eigen::Vector3d> welded;
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const auto& p = mesh.vertices[i];
    auto [it, inserted] =
        index_of.emplace(std::make_tuple(p.x(), p.y(), p.z()), static_cast<int>(welded.size()));
    if (inserted) welded.push_back(p);
    remap[i] = it->second;
  }
  mesh.vertices = std::move(welded);
  for (auto& t : mesh.triangles) t = Eigen::Vector3i(remap[t[0]], remap[t[1]], remap[t[2]]);

  if (mesh.triangles.empty()) throw InputError(file, "", "mesh holds no triangles");
  if (const std::size_t open = mesh.open_edge_count(); open != 0) {
    throw InputError(file, "",
                     "mesh is not closed (" + std::to_string(open) +
                         " edges not shared by exactly two triangles); a deformable or rigid "
                         "object needs a watertight surface");
  }
  // A mesh with inward-facing triangles still has an inside; flip it so volumes are positive.
  if (mesh.signed_volume() < 0) {
    for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
  }
  return mesh;
}

}  // namespace sensei::engine
