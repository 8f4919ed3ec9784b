// libFuzzer target: the path CSV (sensei-path v1) reader, then the check against the scene and
// a round trip through the writer.
#include "fuzz_input.hpp"
#include "sensei/engine/path.hpp"
#include "sensei/engine/scene_loader.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const sensei::engine::Scene scene =
      sensei::engine::load_scene(SENSEI_ASSETS_DIR "/scenes/cube6.json");
  return sensei::fuzz::parse_bytes("path", data, size, [](const std::string& file) {
    const sensei::engine::ProbePath path = sensei::engine::read_path(file);
    sensei::engine::check_path_fits_scene(path, file, scene);
    (void)sensei::engine::format_path(path);
  });
}
