# libFuzzer targets, one per parser (docs/design.md, "Fuzzing"). Built only in a clang
# configuration with SENSEI_FUZZ=ON; the ordinary test suite builds that configuration in
# <build>/fuzz and runs each target for a bounded time (tests/CMakeLists.txt).
#
# The parsers live in the engine's model library and the capture's file library (and the live
# library's input configuration), so the fuzz build compiles just those (not the simulation,
# voxels, learning, planning or the rest of the app): it is part of every `./run.sh test`.

foreach(target demo task script scene mesh sensitivities path input_config)
  add_executable(${target}_fuzz ${target}_fuzz.cpp)
  target_link_libraries(${target}_fuzz PRIVATE sensei::capture_files)
  target_compile_definitions(${target}_fuzz PRIVATE SENSEI_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
  target_link_options(${target}_fuzz PRIVATE -fsanitize=fuzzer)
endforeach()
# The input configuration's reader is compiled in on its own: the rest of the live library
# (windows, the renderer) is not part of the fuzz build. It names keys through SDL2's tables.
target_sources(input_config_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/app/live/src/input_config.cpp
  ${PROJECT_SOURCE_DIR}/app/live/src/probe_controls.cpp)
target_include_directories(input_config_fuzz PRIVATE ${PROJECT_SOURCE_DIR}/app/live/include)
target_link_libraries(input_config_fuzz PRIVATE SDL2::SDL2 nlohmann_json::nlohmann_json)
