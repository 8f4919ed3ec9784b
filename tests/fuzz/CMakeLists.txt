# libFuzzer targets, one per parser (docs/design.md, "Fuzzing"). Built only in a clang
# configuration with SENSEI_FUZZ=ON; the ordinary test suite builds that configuration in
# <build>/fuzz and runs each target for a bounded time (tests/CMakeLists.txt).
foreach(target demo task script)
  add_executable(${target}_fuzz ${target}_fuzz.cpp)
  target_link_libraries(${target}_fuzz PRIVATE sensei_app_lib)
  target_compile_definitions(${target}_fuzz PRIVATE SENSEI_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
  target_link_options(${target}_fuzz PRIVATE -fsanitize=fuzzer)
endforeach()
