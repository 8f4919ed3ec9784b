// libFuzzer target: the live devices' input configuration (sensei-input-config v1) reader. It
// checks key, axis and button names against SDL's tables, which need no SDL_Init.
#include "fuzz_input.hpp"
#include "sensei/app/live/input_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return sensei::fuzz::parse_bytes("input_config", data, size, [](const std::string& file) {
    (void)sensei::app::live::read_input_config(file);
  });
}
