# libFuzzer targets, one per parser (docs/design.md, "Fuzzing"). Built only in a clang
# configuration with SENSEI_FUZZ=ON; the ordinary test suite builds that configuration in
# <build>/fuzz and runs each target for a bounded time (tests/CMakeLists.txt).
#
# The parsers live in the engine and the app's capture library, so the fuzz build compiles just
# those (not learning, planning or the rest of the app): it is part of every `./run.sh test`.

foreach(target demo task script)
  add_executable(${target}_fuzz ${target}_fuzz.cpp)
  target_link_libraries(${target}_fuzz PRIVATE sensei::capture)
  target_compile_definitions(${target}_fuzz PRIVATE SENSEI_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
  target_link_options(${target}_fuzz PRIVATE -fsanitize=fuzzer)
endforeach()
