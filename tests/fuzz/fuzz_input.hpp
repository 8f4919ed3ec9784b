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

inline std::string input_file(const char* kind) {
  static const std::string dir =
      std::getenv("SENSEI_FUZZ_DIR") ? std::getenv("SENSEI_FUZZ_DIR") : "/dev/shm";
  return dir + "/sensei-fuzz-" + kind + "-" + std::to_string(::getpid());
}

template <class Parse>
int parse_bytes(const char* kind, const std::uint8_t* data, std::size_t size, Parse&& parse) {
  const std::string file = input_file(kind);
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
