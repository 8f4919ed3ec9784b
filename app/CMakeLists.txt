# The `sensei` command-line application.
configure_file(src/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/sensei/app/version.hpp @ONLY)

# Capture: the demonstration file format (write, read, repair, replay) and the scripted input
# device. Needs the engine only, so readers of .demo files (the fuzzers, tests) need neither the
# CLI nor SDL2 or libspnav.
add_library(sensei_capture
  capture/src/recording.cpp
  capture/src/input_device.cpp
)
add_library(sensei::capture ALIAS sensei_capture)
target_include_directories(sensei_capture
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/capture/include ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(sensei_capture PUBLIC sensei::engine PRIVATE nlohmann_json::nlohmann_json)

add_library(sensei_app_lib
  src/assets.cpp
  src/cli.cpp
  src/flag_checks.cpp
  src/scene_commands.cpp
  src/simulate_command.cpp
  src/render_options.cpp
  src/demo_commands.cpp
  src/demos_commands.cpp
  src/task_commands.cpp
  src/input_config.cpp
  src/live_view.cpp
  src/live_devices.cpp
  src/learn_command.cpp
  src/plan_command.cpp
  src/benchmark_command.cpp
  src/experts.cpp
  src/active_command.cpp
  src/preference_picture.cpp
  src/compare_command.cpp
  src/experiment_command.cpp
  src/experiment_support.cpp
  src/experiment_tables.cpp
  src/experiment_plots.cpp
  src/experiment_outputs.cpp
  src/generalize_experiment.cpp
  src/active_experiment.cpp
  src/pipeline_command.cpp
  src/pipeline_stages.cpp
)
target_include_directories(sensei_app_lib
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_compile_definitions(sensei_app_lib PRIVATE
  SENSEI_SOURCE_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets"
  SENSEI_INSTALL_ASSETS_RELATIVE="${SENSEI_INSTALL_ASSETS_DIR}")
target_link_libraries(sensei_app_lib PUBLIC sensei::capture sensei::engine sensei::engine_render sensei::learning sensei::planning CLI11::CLI11)
# The live window, game controllers (SDL2) and 3D mice (libspnav, through spacenavd).
target_link_libraries(sensei_app_lib PRIVATE SDL2::SDL2 PkgConfig::SPNAV TBB::tbb)

add_executable(sensei src/main.cpp)
target_link_libraries(sensei PRIVATE sensei_app_lib)
install(TARGETS sensei RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
