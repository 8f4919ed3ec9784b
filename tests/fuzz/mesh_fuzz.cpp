// libFuzzer target: mesh files (OBJ, by name) as a scene's mesh shape loads them through assimp:
// welding, triangulation, the closedness and volume checks.
#include "fuzz_input.hpp"
#include "sensei/engine/mesh.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return sensei::fuzz::parse_bytes(
      "mesh", data, size,
      [](const std::string& file) {
        const auto mesh = sensei::engine::load_mesh(file, Eigen::Vector3d(1, 2, 0.5));
        (void)mesh.signed_volume();
      },
      ".obj");
}
