#include "sensei/engine/mesh.hpp"

#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <utility>

#include "mesh_checks.hpp"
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

const std::vector<std::string>& mesh_file_extensions() {
  static const std::vector<std::string> kExtensions = {"obj",  "stl", "ply", "off",
                                                       "gltf", "glb", "dae"};
  return kExtensions;
}

const std::vector<std::string>& mesh_units() {
  static const std::vector<std::string> kUnits = {"m", "cm", "mm", "um"};
  return kUnits;
}

std::optional<double> metres_per_unit(const std::string& unit) {
  if (unit == "m") return 1.0;
  if (unit == "cm") return 1e-2;
  if (unit == "mm") return 1e-3;
  if (unit == "um") return 1e-6;
  return std::nullopt;
}

namespace {

std::string file_format(const std::string& file) {
  std::string extension = std::filesystem::path(file).extension().string();
  if (!extension.empty()) extension.erase(0, 1);
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  const auto& known = mesh_file_extensions();
  if (std::find(known.begin(), known.end(), extension) == known.end()) {
    std::string list;
    for (const auto& e : known) list += (list.empty() ? "." : ", .") + e;
    throw InputError(file, "",
                     "expected a mesh file ending in " + list + ", got \"" +
                         std::filesystem::path(file).filename().string() + "\"");
  }
  return extension;
}

// Appends every mesh instance under `node` with its accumulated transform (as assimp's
// PreTransformVertices would), scaled per axis.
void collect(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent,
             const Eigen::Vector3d& scale, TriangleMesh& mesh) {
  const aiMatrix4x4 transform = parent * node.mTransformation;
  for (unsigned k = 0; k < node.mNumMeshes; ++k) {
    const aiMesh* part = scene.mMeshes[node.mMeshes[k]];
    const int base = static_cast<int>(mesh.vertices.size());
    for (unsigned v = 0; v < part->mNumVertices; ++v) {
      const aiVector3D p = transform * part->mVertices[v];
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
  for (unsigned c = 0; c < node.mNumChildren; ++c)
    collect(scene, *node.mChildren[c], transform, scale, mesh);
}

// Triangles of every mesh instance under `node`, counted before any is copied.
std::size_t instanced_faces(const aiScene& scene, const aiNode& node) {
  std::size_t faces = 0;
  for (unsigned k = 0; k < node.mNumMeshes; ++k) faces += scene.mMeshes[node.mMeshes[k]]->mNumFaces;
  for (unsigned c = 0; c < node.mNumChildren; ++c)
    faces += instanced_faces(scene, *node.mChildren[c]);
  return faces;
}

}  // namespace

TriangleMesh load_mesh(const std::string& file, const Eigen::Vector3d& scale, MeshFileFacts* facts,
                       std::size_t max_triangles) {
  check_input_file(file, kMaxMeshFileBytes);  // a FIFO would block assimp for ever
  const std::string format = file_format(file);
  detail::check_declared_counts(file, format, std::filesystem::file_size(file),
                                detail::kMaxDeclaredCount);
  Assimp::Importer importer;
  // Drop normals and UVs before welding so that vertices split only for shading are joined again.
  importer.SetPropertyInteger(AI_CONFIG_PP_RVC_FLAGS, aiComponent_NORMALS | aiComponent_TEXCOORDS |
                                                          aiComponent_COLORS |
                                                          aiComponent_TANGENTS_AND_BITANGENTS);
  // Coordinates as written: Collada's up axis would rotate them (its unit is undone below).
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  const aiScene* scene =
      importer.ReadFile(file, aiProcess_RemoveComponent | aiProcess_Triangulate |
                                  aiProcess_JoinIdenticalVertices | aiProcess_SortByPType);
  if (scene == nullptr || scene->mRootNode == nullptr) {
    throw InputError(file, "", std::string("cannot load mesh: ") + importer.GetErrorString());
  }
  if (const std::size_t faces = instanced_faces(*scene, *scene->mRootNode); faces > max_triangles) {
    throw InputError(file, "",
                     "holds " + std::to_string(faces) + " faces, expected at most " +
                         std::to_string(max_triangles) + " triangles (decimate the mesh)");
  }
  aiMatrix4x4 root;  // identity
  std::optional<double> declared_unit;
  if (format == "dae") {
    // assimp puts the Collada unit on the root node alone (the visual scene, which has no
    // transform of its own): read it and leave it out.
    // assimp keeps it as a float: report the decimal the file most likely wrote (7 digits).
    char digits[32];
    std::snprintf(digits, sizeof digits, "%.7g", scene->mRootNode->mTransformation.a1);
    declared_unit = std::strtod(digits, nullptr);
    if (!(*declared_unit > 0.0)) {
      throw InputError(file, "<unit meter>",
                       "expected a positive number, got " + std::to_string(*declared_unit));
    }
    root = scene->mRootNode->mTransformation;
    root.Inverse();
  }
  TriangleMesh mesh;
  collect(*scene, *scene->mRootNode, root, scale, mesh);
  if (facts) *facts = MeshFileFacts{format, declared_unit};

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
