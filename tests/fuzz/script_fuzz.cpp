// libFuzzer target: the input script (sensei-input-script v1) reader, then a few polls.
#include "fuzz_input.hpp"
#include "sensei/app/capture/input_device.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return sensei::fuzz::parse_bytes("script", data, size, [](const std::string& file) {
    sensei::app::capture::ScriptDevice device(file);
    const double dt = 1.0 / 240;
    for (int k = 0; k < 16; ++k) device.poll(k * dt, dt);
    (void)device.duration();
  });
}
