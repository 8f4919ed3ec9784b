// libFuzzer target: the task (sensei-task v1) reader, against the bundled cube6 scene.
#include "fuzz_input.hpp"
#include "sensei/engine/scene_loader.hpp"
#include "sensei/engine/task.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const sensei::engine::Scene scene =
      sensei::engine::load_scene(SENSEI_ASSETS_DIR "/scenes/cube6.json");
  return sensei::fuzz::parse_bytes("task", data, size, [](const std::string& file) {
    const auto task = sensei::engine::read_task(file, scene);
    sensei::engine::format_task(task, scene);
  });
}
