# Tests mirror the source folders; pipeline tests live in integration/, benchmarks in bench/.
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
include(GoogleTest)

set(SENSEI_TEST_DATA_DEFS
  SENSEI_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets"
  SENSEI_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
  SENSEI_BINARY="$<TARGET_FILE:sensei>"
  SENSEI_BUILD_DIR="${PROJECT_BINARY_DIR}"
  SENSEI_CMAKE_COMMAND="${CMAKE_COMMAND}")

function(sensei_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE ${SENSEI_TEST_DATA_DEFS})
  # LSAN_OPTIONS matters only in `./run.sh test asan`: it names Mesa's own process-lifetime
  # allocations (tests/lsan.supp), nothing of Sensei's.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
endfunction()

sensei_test(engine_tests
  SOURCES
    engine/scene_loader_test.cpp
    engine/mesh_test.cpp
    engine/voxelizer_test.cpp
    engine/distance_transform_test.cpp
    engine/voxel_model_test.cpp
    engine/probe_rasterizer_test.cpp
    engine/deformation_cost_test.cpp
    engine/path_test.cpp
    engine/sensitivities_test.cpp
    engine/simulation_settings_test.cpp
    engine/tet_mesh_test.cpp
    engine/feature_extractor_test.cpp
    engine/soft_body_simulation_test.cpp
    engine/collision_planes_test.cpp
    engine/renderer_test.cpp
    engine/task_test.cpp
    engine/test_scenes.cpp
  LIBS sensei::engine assimp::assimp)

sensei_test(learning_tests SOURCES learning/smooth_noise_test.cpp LIBS sensei::learning)
sensei_test(planning_tests SOURCES planning/topology_test.cpp planning/incremental_topology_test.cpp
  planning/planner_test.cpp engine/test_scenes.cpp LIBS sensei::planning)
sensei_test(app_tests SOURCES app/cli_test.cpp app/input_device_test.cpp app/plan_command_test.cpp
  LIBS sensei_app_lib nlohmann_json::nlohmann_json)
add_dependencies(app_tests sensei)

add_subdirectory(bench)
