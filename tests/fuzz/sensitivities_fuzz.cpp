// libFuzzer target: the sensitivities (sensei-sensitivities v1) reader, then the table in the
// bundled cube6 scene's object order.
#include "fuzz_input.hpp"
#include "sensei/engine/scene_loader.hpp"
#include "sensei/engine/sensitivities.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const sensei::engine::Scene scene =
      sensei::engine::load_scene(SENSEI_ASSETS_DIR "/scenes/cube6.json");
  return sensei::fuzz::parse_bytes("sensitivities", data, size, [](const std::string& file) {
    const auto table = sensei::engine::read_sensitivities(file);
    (void)sensei::engine::sensitivities_for_scene(table, scene);
  });
}
