// libFuzzer target: the demonstration (sensei-demo v1) reader, strict and repair modes.
#include "fuzz_input.hpp"
#include "sensei/app/capture/recording.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return sensei::fuzz::parse_bytes(
             "demo", data, size,
             [](const std::string& file) { sensei::app::capture::read_demonstration(file); }) +
         sensei::fuzz::parse_bytes("demo", data, size, [](const std::string& file) {
           sensei::app::capture::read_demonstration(file, /*allow_truncated_tail=*/true);
         });
}
