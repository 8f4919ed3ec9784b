#pragma once
// Shared by the libFuzzer targets: Sensei's parsers read files, so each input is written to a
// per-process file on tmpfs first. Any exception but InputError (the one-line "file: field:
// problem" error every bad input must get) is a finding and aborts.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <string>

#include "sensei/engine/error.hpp"

namespace sensei::fuzz {

// The folder the inputs are written to: $SENSEI_FUZZ_DIR, or /dev/shm.
inline const std::string& input_folder() {
  static const std::string dir =
      std::getenv("SENSEI_FUZZ_DIR") ? std::getenv("SENSEI_FUZZ_DIR") : "/dev/shm";
  return dir;
}

// The per-process input file of `kind`, ending in `extension` (".obj": formats found by name).
inline std::string input_file(const char* kind, const char* extension = "") {
  return input_folder() + "/sensei-fuzz-" + kind + "-" + std::to_string(::getpid()) + extension;
}

template <class Parse>
int parse_bytes(const char* kind, const std::uint8_t* data, std::size_t size, Parse&& parse,
                const char* extension = "") {
  const std::string file = input_file(kind, extension);
  {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    parse(file);
  } catch (const engine::InputError&) {
    // expected for bad input
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s parser: not an InputError: %s\n", kind, e.what());
    std::abort();
  }
  return 0;
}

}  // namespace sensei::fuzz
