// libFuzzer target: the scene (sensei-scene v1) reader, meshes included. A closed tetrahedron is
// written beside the inputs as "sensei-fuzz-mesh.obj", which the scenes of the corpus name, so
// mutations reach the mesh shapes' loading, scaling and checks.
#include <fstream>

#include "fuzz_input.hpp"
#include "sensei/engine/scene_loader.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  std::ofstream(sensei::fuzz::input_folder() + "/sensei-fuzz-mesh.obj")
      << "v 0 0 0\nv 0.1 0 0\nv 0 0.1 0\nv 0 0 0.1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return sensei::fuzz::parse_bytes("scene", data, size, [](const std::string& file) {
    const sensei::engine::Scene scene = sensei::engine::load_scene(file);
    (void)scene.class_labels();
  });
}
