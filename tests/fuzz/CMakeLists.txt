# libFuzzer targets, one per parser (docs/design.md, "Fuzzing"). Built only in a clang
# configuration with SENSEI_FUZZ=ON; the ordinary test suite builds that configuration in
# <build>/fuzz and runs each target for a bounded time (tests/CMakeLists.txt).
#
# The parsers need the engine and two app sources only, so the fuzz build compiles just those
# (not learning, planning or the rest of the app): it is part of every `./run.sh test`.
add_library(sensei_fuzz_parsers STATIC
  ${PROJECT_SOURCE_DIR}/app/src/recording.cpp
  ${PROJECT_SOURCE_DIR}/app/src/input_device.cpp)
target_include_directories(sensei_fuzz_parsers
  PUBLIC ${PROJECT_SOURCE_DIR}/app/src ${PROJECT_BINARY_DIR}/app/generated)
target_link_libraries(sensei_fuzz_parsers PUBLIC sensei::engine nlohmann_json::nlohmann_json)

foreach(target demo task script)
  add_executable(${target}_fuzz ${target}_fuzz.cpp)
  target_link_libraries(${target}_fuzz PRIVATE sensei_fuzz_parsers)
  target_compile_definitions(${target}_fuzz PRIVATE SENSEI_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
  target_link_options(${target}_fuzz PRIVATE -fsanitize=fuzzer)
endforeach()
